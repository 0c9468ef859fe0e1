#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>

#include <cmath>

#include "draco_encoder.hpp"
#include "isokit/error.hpp"

namespace isokit {

TriangleMesh decode_draco(const std::string& path, const std::uint8_t* data, std::size_t size, int position_id,
                          int normal_id) {
    draco::DecoderBuffer buf;
    buf.Init(reinterpret_cast<const char*>(data), size);
    draco::Decoder dec;
    auto result = dec.DecodeMeshFromBuffer(&buf);
    if (!result.ok()) throw Error(path + ": bad Draco data: " + result.status().error_msg_string());
    const std::unique_ptr<draco::Mesh> dm = std::move(result).value();
    auto attribute = [&](int id, const char* what) {
        const draco::PointAttribute* a = dm->GetAttributeByUniqueId(static_cast<std::uint32_t>(id));
        if (!a) throw Error(path + ": the Draco data has no attribute " + std::to_string(id) + " (" + what + ")");
        if (a->num_components() != 3) throw Error(path + ": Draco attribute " + std::string(what) + " is not 3-component");
        return a;
    };
    TriangleMesh m;
    const std::uint32_t n = dm->num_points();
    auto read = [&](const draco::PointAttribute* a, std::vector<Vec3f>& out, const char* what) {
        out.resize(n);
        for (draco::PointIndex i(0); i < n; ++i) {
            float v[3];
            if (!a->ConvertValue<float>(a->mapped_index(i), 3, v))
                throw Error(path + ": Draco attribute " + std::string(what) + " cannot be read as float");
            for (int k = 0; k < 3; ++k)
                if (!std::isfinite(v[k])) throw Error(path + ": Draco " + std::string(what) + " is not finite");
            out[i.value()] = {v[0], v[1], v[2]};
        }
    };
    read(attribute(position_id, "POSITION"), m.positions, "POSITION");
    if (normal_id >= 0) read(attribute(normal_id, "NORMAL"), m.normals, "NORMAL");
    m.indices.reserve(static_cast<std::size_t>(dm->num_faces()) * 3);
    for (draco::FaceIndex f(0); f < dm->num_faces(); ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = dm->face(f)[k].value();
            if (v >= n) throw Error(path + ": Draco face refers to a missing vertex");
            m.indices.push_back(v);
        }
    return m;
}

}  // namespace isokit
