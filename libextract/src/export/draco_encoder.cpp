#include "isokit/export/draco_encoder.hpp"

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "isokit/error.hpp"

namespace isokit {

DracoPayload encode_draco(const std::string& path, const GeometryView& g, const std::vector<Vec2f>* texcoords,
                          const std::vector<Vec4f>* tangents, const DracoOptions& o) {
    if (g.points() || g.vertex_count() == 0 || g.triangle_count() == 0)
        throw Error(path + ": Draco needs a non-empty triangle mesh");
    const auto& p = *g.positions;
    const auto& idx = *g.indices;
    draco::Mesh dm;
    dm.set_num_points(static_cast<std::uint32_t>(p.size()));
    auto add = [&](draco::GeometryAttribute::Type type, const auto& values) {
        constexpr int n = std::tuple_size_v<typename std::decay_t<decltype(values)>::value_type>;
        draco::GeometryAttribute ga;
        ga.Init(type, nullptr, n, draco::DT_FLOAT32, false, sizeof(float) * n, 0);
        const int id = dm.AddAttribute(ga, true, static_cast<std::uint32_t>(values.size()));
        draco::PointAttribute* a = dm.attribute(id);
        for (std::size_t i = 0; i < values.size(); ++i)
            a->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(i)), values[i].data());
        return static_cast<int>(a->unique_id());
    };
    DracoPayload out;
    out.ids.position = add(draco::GeometryAttribute::POSITION, p);
    out.ids.normal = add(draco::GeometryAttribute::NORMAL, *g.normals);
    if (texcoords) out.ids.texcoord = add(draco::GeometryAttribute::TEX_COORD, *texcoords);
    if (tangents) out.ids.tangent = add(draco::GeometryAttribute::GENERIC, *tangents);
    dm.SetNumFaces(idx.size() / 3);
    for (std::size_t t = 0; t < idx.size() / 3; ++t) {
        draco::Mesh::Face f;
        for (int k = 0; k < 3; ++k) f[k] = draco::PointIndex(idx[3 * t + k]);
        dm.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(t)), f);
    }
    draco::Encoder enc;
    enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, o.position_bits);
    enc.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, o.normal_bits);
    enc.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, o.texcoord_bits);
    // GENERIC (the tangents) is left unquantised: Draco then stores the floats losslessly.
    enc.SetSpeedOptions(o.speed, o.speed);
    enc.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
    draco::EncoderBuffer buf;
    const draco::Status status = enc.EncodeMeshToBuffer(dm, &buf);
    if (!status.ok()) throw Error(path + ": Draco encoding failed: " + status.error_msg_string());
    out.bytes.assign(buf.data(), buf.data() + buf.size());
    out.decoded = decode_draco(path, out.bytes.data(), out.bytes.size(), out.ids);
    return out;
}

}  // namespace isokit
