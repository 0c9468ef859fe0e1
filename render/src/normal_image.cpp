#include "isokit/render/normal_image.hpp"

#include <bit>
#include <cstring>

#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"

namespace isokit::render {

namespace {

bool covered(const Vec3f& n) { return n[0] != 0 || n[1] != 0 || n[2] != 0; }

}  // namespace

NormalImageDifference compare_normal_images(const NormalImage& a, const NormalImage& b) {
    if (a.width != b.width || a.height != b.height || a.normals.size() != b.normals.size())
        throw Error("render: normal images of " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
                    std::to_string(b.width) + "x" + std::to_string(b.height) + " pixels do not compare");
    std::vector<double> angles;
    NormalImageDifference d;
    for (std::size_t i = 0; i < a.normals.size(); ++i) {
        const bool ca = covered(a.normals[i]), cb = covered(b.normals[i]);
        if (ca && cb) angles.push_back(angle_degrees(to_double(a.normals[i]), to_double(b.normals[i])));
        else if (ca != cb) ++d.only_one;
    }
    d.angle = summarize(std::move(angles));
    return d;
}

void write_pfm(const NormalImage& image, const std::string& path) {
    if (image.width <= 0 || image.height <= 0) throw Error(path + ": cannot write an empty normal image");
    static_assert(std::endian::native == std::endian::little, "PFM with scale -1 is little-endian");
    AtomicFile out(path);
    out.write("PF\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n-1.0\n");
    const std::size_t row = static_cast<std::size_t>(image.width);
    for (int y = image.height - 1; y >= 0; --y)
        out.write(image.normals.data() + static_cast<std::size_t>(y) * row, row * sizeof(Vec3f));
    out.commit();
}

}  // namespace isokit::render
