#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>

#include <cmath>

#include "draco_encoder.hpp"
#include "isokit/error.hpp"

namespace isokit {

DracoMesh decode_draco(const std::string& path, const std::uint8_t* data, std::size_t size,
                       const DracoAttributeIds& ids) {
    draco::DecoderBuffer buf;
    buf.Init(reinterpret_cast<const char*>(data), size);
    draco::Decoder dec;
    auto result = dec.DecodeMeshFromBuffer(&buf);
    if (!result.ok()) throw Error(path + ": bad Draco data: " + result.status().error_msg_string());
    const std::unique_ptr<draco::Mesh> dm = std::move(result).value();
    DracoMesh out;
    const std::uint32_t n = dm->num_points();
    // Reads attribute `id` (N components) into `values`, one per point.
    auto read = [&](int id, const char* what, auto& values) {
        constexpr int N = std::tuple_size_v<typename std::decay_t<decltype(values)>::value_type>;
        const draco::PointAttribute* a = dm->GetAttributeByUniqueId(static_cast<std::uint32_t>(id));
        if (!a) throw Error(path + ": the Draco data has no attribute " + std::to_string(id) + " (" + what + ")");
        if (a->num_components() != N)
            throw Error(path + ": Draco attribute " + std::string(what) + " has " +
                        std::to_string(a->num_components()) + " components, expected " + std::to_string(N));
        values.resize(n);
        for (draco::PointIndex i(0); i < n; ++i) {
            float v[N];
            if (!a->ConvertValue<float>(a->mapped_index(i), N, v))
                throw Error(path + ": Draco attribute " + std::string(what) + " cannot be read as float");
            for (int k = 0; k < N; ++k) {
                if (!std::isfinite(v[k])) throw Error(path + ": Draco " + std::string(what) + " is not finite");
                values[i.value()][k] = v[k];
            }
        }
    };
    read(ids.position, "POSITION", out.mesh.positions);
    if (ids.normal >= 0) read(ids.normal, "NORMAL", out.mesh.normals);
    if (ids.texcoord >= 0) read(ids.texcoord, "TEXCOORD_0", out.texcoords);
    if (ids.tangent >= 0) read(ids.tangent, "TANGENT", out.tangents);
    out.mesh.indices.reserve(static_cast<std::size_t>(dm->num_faces()) * 3);
    for (draco::FaceIndex f(0); f < dm->num_faces(); ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = dm->face(f)[k].value();
            if (v >= n) throw Error(path + ": Draco face refers to a missing vertex");
            out.mesh.indices.push_back(v);
        }
    return out;
}

}  // namespace isokit
