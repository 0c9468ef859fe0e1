// The `isokit` Python module: numpy arrays in and out, each function one library call.
//
// Axis mapping. isokit indexes voxels x fastest, then y, then z. A C-order numpy array of shape
// (nz, ny, nx) has its last axis fastest, so it is the volume as it lies in memory, with array axis
// 0 = z, 1 = y, 2 = x; an F-order array of shape (nx, ny, nz) is too, with axis 0 = x. Both are
// used in place (no copy). Everything the module takes or returns per axis (spacing, vertex
// coordinates, normals, origin, directions) is in array-axis order, as scikit-image does: for a
// C-order volume, (z, y, x). Other layouts (strided views) are copied once into C order.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "isokit/bake/bake_figures.hpp"
#include "isokit/bake/bake_pipeline.hpp"
#include "isokit/export/gltf_frame.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/export/scene.hpp"
#include "isokit/gradient/auto_filter.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/frequency_response.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/io/read_volume.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/dividing_cubes.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "isokit/surface/triangle_cells.hpp"
#include "isokit/volume.hpp"

namespace py = pybind11;

namespace isokit::python {
namespace {

using Triple = std::array<double, 3>;

// A numpy array seen as a Volume, and how its axes map to isokit's.
struct ArrayVolume {
    Volume volume;
    bool reversed = true;  // C order: array axis a is isokit axis 2 - a
    py::array array;       // the array the volume reads (the input, or its C-order copy)
};

std::string text_of(py::handle h) { return py::str(h).cast<std::string>(); }

template <class T>
Volume view_array(const py::array& a, const Dims& dims, const char* what) {
    // The caller holds `a` for the whole call, so the volume needs no owner of its own.
    return external_volume(static_cast<const T*>(a.data()), dims, std::shared_ptr<const void>(), what);
}

Volume view_as_volume(const py::array& a, const Dims& dims, const char* what) {
    const py::dtype dt = a.dtype();
    const char kind = dt.kind();
    const auto size = dt.itemsize();
    if (kind == 'b' || (kind == 'u' && size == 1)) return view_array<std::uint8_t>(a, dims, what);
    if (kind == 'i' && size == 1) return view_array<std::int8_t>(a, dims, what);
    if (kind == 'u' && size == 2) return view_array<std::uint16_t>(a, dims, what);
    if (kind == 'i' && size == 2) return view_array<std::int16_t>(a, dims, what);
    if (kind == 'u' && size == 4) return view_array<std::uint32_t>(a, dims, what);
    if (kind == 'i' && size == 4) return view_array<std::int32_t>(a, dims, what);
    if (kind == 'f' && size == 4) return view_array<float>(a, dims, what);
    if (kind == 'f' && size == 8) return view_array<double>(a, dims, what);
    throw py::type_error(std::string(what) + ": dtype " + text_of(dt) +
                         " is not one isokit reads (bool, uint8, int8, uint16, int16, uint32, int32, float32, "
                         "float64); convert with .astype()");
}

bool native_order(const py::dtype& dt) {
    const char order = dt.attr("byteorder").cast<std::string>()[0];
    return order == '=' || order == '|' ||
           (order == '<') == (py::module_::import("sys").attr("byteorder").cast<std::string>() == "little");
}

// `spacing` in array-axis order; `min_size` the smallest extent along every axis.
ArrayVolume array_volume(const py::handle& obj, const Triple& spacing, const char* what, std::size_t min_size) {
    if (!py::isinstance<py::array>(obj))
        throw py::type_error(std::string(what) + ": expected a numpy array, got " + text_of(py::type::of(obj)));
    py::array a = py::reinterpret_borrow<py::array>(obj);
    if (a.ndim() != 3)
        throw py::value_error(std::string(what) + ": expected a 3-D array, got " + std::to_string(a.ndim()) + "-D");
    if (!native_order(a.dtype()))
        throw py::type_error(std::string(what) +
                             ": byte order is not native; convert with .astype(a.dtype.newbyteorder('='))");
    for (int d = 0; d < 3; ++d)
        if (static_cast<std::size_t>(a.shape(d)) < min_size) {
            std::ostringstream m;
            m << what << ": shape (" << a.shape(0) << ", " << a.shape(1) << ", " << a.shape(2) << ") must be at least "
              << min_size << " along every axis";
            throw py::value_error(m.str());
        }
    const bool aligned = reinterpret_cast<std::uintptr_t>(a.data()) %
                             static_cast<std::uintptr_t>(a.dtype().attr("alignment").cast<int>()) ==
                         0;
    const bool c_order = (a.flags() & py::array::c_style) != 0;
    const bool f_order = (a.flags() & py::array::f_style) != 0;
    ArrayVolume out;
    if (!aligned || (!c_order && !f_order)) {
        a = py::module_::import("numpy").attr("array")(a, py::arg("order") = "C", py::arg("copy") = true);
    }
    out.reversed = !(f_order && !c_order && aligned);
    const Dims dims = out.reversed ? Dims{std::size_t(a.shape(2)), std::size_t(a.shape(1)), std::size_t(a.shape(0))}
                                   : Dims{std::size_t(a.shape(0)), std::size_t(a.shape(1)), std::size_t(a.shape(2))};
    out.volume = view_as_volume(a, dims, what);
    out.volume.spacing =
        out.reversed ? Vec3{spacing[2], spacing[1], spacing[0]} : Vec3{spacing[0], spacing[1], spacing[2]};
    validate_geometry(out.volume.dims, out.volume.spacing, what);
    out.array = std::move(a);
    return out;
}

// The mask as a volume over the same voxels: bool (or integer) array of the volume's shape,
// brought to the volume's memory order (no copy when it already has it).
ArrayVolume mask_volume(const py::handle& obj, const ArrayVolume& vol) {
    const py::module_ np = py::module_::import("numpy");
    py::array m = np.attr("asarray")(obj);
    if (m.ndim() != 3 || !m.attr("shape").equal(vol.array.attr("shape")))
        throw py::value_error("mask: shape " + text_of(m.attr("shape")) + " differs from the volume's " +
                              text_of(vol.array.attr("shape")));
    if (m.dtype().kind() != 'b') throw py::type_error("mask: expected a bool array, got " + text_of(m.dtype()));
    m = np.attr(vol.reversed ? "ascontiguousarray" : "asfortranarray")(m);
    ArrayVolume out;
    out.reversed = vol.reversed;
    out.volume = view_as_volume(m, vol.volume.dims, "mask");
    out.array = std::move(m);
    return out;
}

// A numpy array that owns a moved-in vector (no copy): shape (n, 3) of T for arrays of 3-vectors.
template <class T, class V>
py::array_t<T> rows_of_three(std::vector<V>&& data) {
    static_assert(sizeof(V) == 3 * sizeof(T));
    auto* owned = new std::vector<V>(std::move(data));
    py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<V>*>(p); });
    return py::array_t<T>({static_cast<py::ssize_t>(owned->size()), py::ssize_t(3)},
                          reinterpret_cast<const T*>(owned->data()), free_it);
}

template <class T>
py::array_t<T> flat_array(std::vector<T>&& data) {
    auto* owned = new std::vector<T>(std::move(data));
    py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
    return py::array_t<T>({static_cast<py::ssize_t>(owned->size())}, owned->data(), free_it);
}

// (F, 3) int32 faces over the moved-in indices: the caller checked that they are below 2^31, so the
// u32 words read as the same int32 values.
py::array_t<std::int32_t> face_rows(std::vector<std::uint32_t>&& indices) {
    auto* owned = new std::vector<std::uint32_t>(std::move(indices));
    py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<std::uint32_t>*>(p); });
    return py::array_t<std::int32_t>({static_cast<py::ssize_t>(owned->size() / 3), py::ssize_t(3)},
                                     reinterpret_cast<const std::int32_t*>(owned->data()), free_it);
}

// isokit (x, y, z) to array-axis order, in place.
void to_array_axes(std::vector<Vec3f>& v, bool reversed) {
    if (reversed)
        for (Vec3f& p : v) std::swap(p[0], p[2]);
}

double resolve_level(const Volume& v, const std::optional<double>& level) {
    const auto range = value_range(v, "volume");  // also refuses NaN/Inf voxels
    if (!level) return 0.5 * (range[0] + range[1]);
    if (!std::isfinite(*level)) throw py::value_error("level: " + std::to_string(*level) + " is not finite");
    if (*level < range[0] || *level > range[1]) {
        std::ostringstream m;
        m << "level: " << *level << " is outside the volume's value range [" << range[0] << ", " << range[1] << "]";
        throw py::value_error(m.str());
    }
    return *level;
}

// "auto" is chosen for the voxels at the level; every other spec is parsed as the CLI does.
GradientFilter filter_for(const Volume& v, const std::string& gradient, double level) {
    if (gradient == "auto") return make_filter(choose_filter(v, level).spec);
    return make_filter(parse_filter(gradient));
}

void check_threads(int threads) {
    if (threads < 0) throw py::value_error("threads: " + std::to_string(threads) + " must be >= 0 (0: all cores)");
}

py::tuple marching_cubes_py(const py::handle& volume, std::optional<double> level, const Triple& spacing,
                            const std::string& gradient, const std::string& gradient_direction,
                            bool /*allow_degenerate*/, const py::object& mask, int threads) {
    if (gradient_direction != "descent" && gradient_direction != "ascent")
        throw py::value_error("gradient_direction: '" + gradient_direction + "' (expected 'descent' or 'ascent')");
    check_threads(threads);
    const ArrayVolume in = array_volume(volume, spacing, "volume", 2);
    std::optional<ArrayVolume> masked;
    if (!mask.is_none()) masked = mask_volume(mask, in);
    TriangleMesh mesh;
    std::vector<float> values;
    {
        py::gil_scoped_release release;
        const double iso = resolve_level(in.volume, level);
        const GradientField field(in.volume, filter_for(in.volume, gradient, iso));
        MarchingCubesOptions options;
        options.threads = threads;
        mesh = marching_cubes(in.volume, iso, field, options);
        if (masked) mesh = keep_masked_cells(mesh, in.volume, masked->volume);
        if (mesh.vertex_count() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
            throw Error("volume: the mesh has more vertices than int32 face indices address");
        values = cell_value_spread(mesh, in.volume, threads);
        to_array_axes(mesh.positions, in.reversed);
        to_array_axes(mesh.normals, in.reversed);
        // isokit's triangles are counter-clockwise seen from the normal's side in (x, y, z);
        // scikit-image's "descent" ones are that in (z, y, x), its "ascent" ones the opposite.
        const bool flip = in.reversed == (gradient_direction == "ascent");
        if (flip)
            for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
                std::swap(mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]);
    }
    return py::make_tuple(rows_of_three<float>(std::move(mesh.positions)), face_rows(std::move(mesh.indices)),
                          rows_of_three<float>(std::move(mesh.normals)), flat_array(std::move(values)));
}

py::tuple dividing_cubes_py(const py::handle& volume, std::optional<double> level, const Triple& spacing,
                            const std::string& gradient, double point_spacing, int image_size, bool project,
                            int threads) {
    check_threads(threads);
    const ArrayVolume in = array_volume(volume, spacing, "volume", 2);
    PointCloud cloud;
    {
        py::gil_scoped_release release;
        const double iso = resolve_level(in.volume, level);
        const GradientField field(in.volume, filter_for(in.volume, gradient, iso));
        DividingCubesOptions options;
        options.spacing = point_spacing;
        options.image_size = image_size;
        options.project = project;
        options.threads = threads;
        cloud = dividing_cubes(in.volume, iso, field, options);
        to_array_axes(cloud.positions, in.reversed);
        to_array_axes(cloud.normals, in.reversed);
    }
    return py::make_tuple(rows_of_three<float>(std::move(cloud.positions)),
                          rows_of_three<float>(std::move(cloud.normals)));
}

// Reverses a 3-vector (x, y, z) into array-axis order (z, y, x).
py::tuple reversed3(const Vec3& v) { return py::make_tuple(v[2], v[1], v[0]); }

py::object read_volume_py(const std::string& path, const std::optional<std::array<std::size_t, 3>>& dims,
                          const std::optional<std::string>& type, const std::string& endian,
                          const std::optional<Triple>& spacing, std::size_t header_bytes) {
    Volume v;
    std::optional<double> natural_iso;
    std::vector<std::string> notes;
    {
        py::gil_scoped_release release;
        if (is_sample_spec(path)) {
            if (dims || type || spacing) throw Error(path + ": a sample takes no dims, type or spacing");
            Sample s = make_sample(parse_sample_spec(path));
            v = std::move(s.volume);
            natural_iso = s.iso;
        } else {
            std::optional<RawOptions> raw;
            if (dims || type) {
                if (!dims || !type) throw Error(path + ": a raw file needs both dims and type");
                RawOptions r;
                r.dims = *dims;
                r.type = parse_voxel_type(*type, "type");
                if (endian != "little" && endian != "big")
                    throw Error("endian: '" + endian + "' (expected 'little' or 'big')");
                r.endian = endian == "big" ? Endian::big : Endian::little;
                if (spacing) r.spacing = *spacing;
                r.header_bytes = header_bytes;
                raw = r;
            }
            ReadOptions options;
            options.notes = &notes;
            v = read_volume(path, raw, options);
        }
    }
    const Dims d = v.dims;
    const VoxelType t = v.type();
    const double scale = v.scale, offset = v.offset;
    const Vec3 sp = v.spacing, origin = v.origin;
    const Mat3 dir = v.directions;
    const std::string space = v.space, unit = v.unit, source = v.source;
    const bool read_only = v.external != nullptr;
    auto* owned = new Volume(std::move(v));
    py::capsule free_it(owned, [](void* p) { delete static_cast<Volume*>(p); });
    static const char* formats[] = {"u1", "i1", "<u2", "<i2", "<u4", "<i4", "<f4", "<f8"};
    const py::dtype dtype(formats[static_cast<int>(t)]);
    const py::ssize_t item = static_cast<py::ssize_t>(type_size(t));
    const std::vector<py::ssize_t> shape{py::ssize_t(d[2]), py::ssize_t(d[1]), py::ssize_t(d[0])};
    const std::vector<py::ssize_t> strides{py::ssize_t(d[0] * d[1]) * item, py::ssize_t(d[0]) * item, item};
    py::array array(dtype, shape, strides, static_cast<const Volume*>(owned)->data(), free_it);
    // Voxels a reader produced are a read-only mapping of the file (or its buffer, treated alike):
    // writing through numpy would fault, so the array says so; copy() gives a writable one.
    if (read_only) array.attr("flags").attr("writeable") = false;
    // directions in array-axis order on both sides: row r = world axis 2 - r, column c = index axis 2 - c.
    py::array_t<double> directions({3, 3});
    auto m = directions.mutable_unchecked<2>();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m(r, c) = dir[2 - r][2 - c];
    py::dict fields;
    fields["array"] = array;
    fields["spacing"] = reversed3(sp);
    fields["origin"] = reversed3(origin);
    fields["directions"] = directions;
    fields["space"] = space;
    fields["unit"] = unit;
    fields["scale"] = scale;
    fields["offset"] = offset;
    fields["source"] = source;
    fields["iso"] = natural_iso ? py::object(py::float_(*natural_iso)) : py::object(py::none());
    fields["notes"] = notes;
    return py::module_::import("types").attr("SimpleNamespace")(**fields);
}

// The spec with the paper's unnormalised taps when `raw` (Goss only, as the CLI's --raw).
FilterSpec spec_of(const std::string& text, bool raw) {
    FilterSpec spec = parse_filter(text);
    if (raw && spec.kind != FilterKind::goss)
        throw py::value_error("raw: only the goss filter has raw (unnormalised) taps");
    spec.raw = raw;
    return spec;
}

py::dict filter_taps_py(const std::string& spec, bool raw) {
    const GradientFilter f = make_filter(spec_of(spec, raw));
    const Kernel k = derivative_kernel(f);
    std::vector<int> offsets;
    for (int n = -k.radius(); n <= k.radius(); ++n) offsets.push_back(n);
    py::dict d;
    d["name"] = f.name;
    d["offsets"] = py::array_t<int>(static_cast<py::ssize_t>(offsets.size()), offsets.data());
    d["taps"] = py::array_t<double>(static_cast<py::ssize_t>(k.taps.size()), k.taps.data());
    d["normalized"] = !raw;
    return d;
}

py::tuple frequency_response_py(const std::string& spec, int n, bool raw) {
    if (n < 1) throw py::value_error("n: " + std::to_string(n) + " must be >= 1");
    const auto samples = frequency_response(derivative_kernel(make_filter(spec_of(spec, raw))), n);
    py::array_t<double> f(static_cast<py::ssize_t>(samples.size())), mag(f.size()), ideal(f.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
        f.mutable_at(i) = samples[i].frequency;
        mag.mutable_at(i) = samples[i].magnitude;
        ideal.mutable_at(i) = samples[i].ideal;
    }
    return py::make_tuple(f, mag, ideal);
}

ExportFormat format_named(const std::optional<std::string>& name) {
    if (!name) return ExportFormat::automatic;
    static const std::pair<const char*, ExportFormat> names[] = {{"ply", ExportFormat::ply},
                                                                 {"gltf", ExportFormat::gltf},
                                                                 {"glb", ExportFormat::glb},
                                                                 {"obj", ExportFormat::obj},
                                                                 {"off", ExportFormat::off}};
    for (const auto& [n, f] : names)
        if (*name == n) return f;
    throw py::value_error("format: '" + *name + "' (expected ply, gltf, glb, obj or off)");
}

// (n, 3) float rows in array-axis order to isokit's (x, y, z) when `reverse`.
std::vector<Vec3f> rows_from(const py::handle& obj, const char* what, bool reverse) {
    const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a || a.ndim() != 2 || a.shape(1) != 3) throw py::value_error(std::string(what) + ": expected an (n, 3) array");
    std::vector<Vec3f> v(static_cast<std::size_t>(a.shape(0)));
    const float* p = a.data();
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = reverse ? Vec3f{p[3 * i + 2], p[3 * i + 1], p[3 * i]} : Vec3f{p[3 * i], p[3 * i + 1], p[3 * i + 2]};
    return v;
}

void write_mesh_py(const std::string& path, const py::handle& verts, const py::object& faces, const py::handle& normals,
                   const std::string& axes, const std::optional<std::string>& format, bool ascii, bool draco,
                   bool meshopt, int position_bits, int normal_bits, bool sync) {
    if (axes != "zyx" && axes != "xyz") throw py::value_error("axes: '" + axes + "' (expected 'zyx' or 'xyz')");
    const bool reverse = axes == "zyx";
    ExportOptions options;
    options.format = format_named(format);
    options.ascii = ascii;
    options.draco.enabled = draco;
    options.meshopt.enabled = meshopt;
    options.durable = sync;
    if (position_bits > 0) options.draco.position_bits = options.meshopt.position_bits = position_bits;
    if (normal_bits > 0) options.draco.normal_bits = options.meshopt.normal_bits = normal_bits;
    TriangleMesh mesh;
    mesh.positions = rows_from(verts, "verts", reverse);
    mesh.normals = rows_from(normals, "normals", reverse);
    if (faces.is_none()) {
        PointCloud points{std::move(mesh.positions), std::move(mesh.normals), 0.0};
        py::gil_scoped_release release;
        write_points(path, points, options);
        return;
    }
    const auto f = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(faces);
    if (!f || f.ndim() != 2 || f.shape(1) != 3) throw py::value_error("faces: expected an (n, 3) integer array");
    if (py::array(faces).dtype().kind() != 'i' && py::array(faces).dtype().kind() != 'u')
        throw py::type_error("faces: expected integer indices, got " +
                             py::str(py::array(faces).dtype()).cast<std::string>());
    mesh.indices.reserve(static_cast<std::size_t>(f.size()));
    for (py::ssize_t i = 0; i < f.size(); ++i) {
        const std::int64_t index = f.data()[i];
        if (index < 0 || static_cast<std::size_t>(index) >= mesh.positions.size())
            throw py::value_error("faces: index " + std::to_string(index) + " is outside the " +
                                  std::to_string(mesh.positions.size()) + " vertices");
        mesh.indices.push_back(static_cast<std::uint32_t>(index));
    }
    py::gil_scoped_release release;
    write_mesh(path, mesh, options);
}

// The bake of one surface, as the library returns it (isokit's x, y, z), with what the module needs
// to hand it out in array-axis order and to write it.
struct Baked {
    BakeResult result;
    bool reversed = true;
    double iso = 0;
    std::string filter;
};

// `figures` as a dict, "group.key" names nested as dicts, unmeasured values None.
py::dict figures_dict(const std::vector<Figure>& figures) {
    py::dict d;
    for (const Figure& f : figures) {
        py::dict at = d;
        std::string_view name = f.name;
        for (std::size_t dot = name.find('.'); dot != std::string_view::npos; dot = name.find('.')) {
            const py::str group(std::string(name.substr(0, dot)));
            if (!at.contains(group)) at[group] = py::dict();
            at = at[group].cast<py::dict>();
            name.remove_prefix(dot + 1);
        }
        at[py::str(std::string(name))] = std::visit(
            [](const auto& v) -> py::object {
                if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::monostate>) return py::none();
                else return py::cast(v);
            },
            f.value);
    }
    return d;
}

// The report figures of `isokit bake --json` for one surface (components as (before, after)).
py::dict baked_figures(const Baked& b) {
    const BakeResult& r = b.result;
    py::dict d = figures_dict(bake_figures(r));
    d["iso"] = b.iso;
    d["filter"] = b.filter;
    d["components"] = py::make_tuple(r.components_before, r.components_after);
    return d;
}

Baked bake_py(const py::handle& volume, std::optional<double> level, const Triple& spacing, const std::string& gradient,
              const py::object& faces, const std::string& decimator, const py::object& texture_size, int supersample,
              bool largest, std::size_t min_triangles, int threads) {
    check_threads(threads);
    const ArrayVolume in = array_volume(volume, spacing, "volume", 2);
    BakePipelineOptions o;
    o.faces = parse_face_target(text_of(faces), "faces");
    o.decimate.decimator = parse_decimator(decimator, "decimator");
    o.texture_size = parse_texture_size(text_of(texture_size), "texture_size");
    o.supersample = supersample;
    o.threads = threads;
    o.components.largest = largest;
    o.components.min_triangles = min_triangles;
    Baked b;
    b.reversed = in.reversed;
    {
        py::gil_scoped_release release;
        b.iso = resolve_level(in.volume, level);
        const GradientFilter filter = filter_for(in.volume, gradient, b.iso);
        b.filter = filter.name;
        const GradientField field(in.volume, filter);
        b.result = bake_surface(in.volume, b.iso, field, o);
    }
    return b;
}

// The coarse mesh in array-axis order: a C-order volume's (z, y, x) mirrors isokit's (x, y, z), so
// the winding turns to stay counter-clockwise seen from the normal, and the tangents' w changes
// sign so that cross(N, T) * w is still the bitangent the map was baked in.
py::tuple baked_mesh(const Baked& b) {
    const AtlasMesh& a = b.result.atlas;
    std::vector<Vec3f> positions = a.mesh.positions, normals = a.mesh.normals;
    std::vector<std::uint32_t> indices = a.mesh.indices;
    std::vector<Vec4f> tangents = b.result.tangents;
    to_array_axes(positions, b.reversed);
    to_array_axes(normals, b.reversed);
    if (b.reversed) {
        for (std::size_t t = 0; t < indices.size() / 3; ++t) std::swap(indices[3 * t + 1], indices[3 * t + 2]);
        for (Vec4f& t : tangents) t = {t[2], t[1], t[0], -t[3]};
    }
    std::vector<float> uv(2 * a.uvs.size()), tg(4 * tangents.size());
    for (std::size_t i = 0; i < a.uvs.size(); ++i) uv[2 * i] = a.uvs[i][0], uv[2 * i + 1] = a.uvs[i][1];
    for (std::size_t i = 0; i < tangents.size(); ++i)
        for (int c = 0; c < 4; ++c) tg[4 * i + std::size_t(c)] = tangents[i][c];
    const auto n = static_cast<py::ssize_t>(positions.size());
    return py::make_tuple(rows_of_three<float>(std::move(positions)), face_rows(std::move(indices)),
                          rows_of_three<float>(std::move(normals)),
                          flat_array(std::move(uv)).reshape({n, py::ssize_t(2)}),
                          flat_array(std::move(tg)).reshape({n, py::ssize_t(4)}));
}

// The map as (H, W, 3) uint8, row 0 at v = 0 (the first row of the PNG, as glTF samples it).
py::array baked_map(const Baked& b) {
    const NormalMap& m = b.result.map;
    std::vector<std::uint8_t> rgb = m.rgb;
    return flat_array(std::move(rgb)).reshape({py::ssize_t(m.size), py::ssize_t(m.size), py::ssize_t(3)});
}

void write_baked_py(const Baked& b, const std::string& path, bool draco, bool meshopt, const std::string& unit) {
    const BakeResult& r = b.result;
    ExportOptions options;
    options.draco.enabled = draco;
    options.meshopt.enabled = meshopt;
    options.metadata.iso = b.iso;
    options.metadata.filter = b.filter;
    options.metadata.unit = unit;
    options.metadata.figures = bake_file_figures(r);
    Scene scene;
    const Vec3 up{0, 0, 1};
    scene.root = gltf_root(metres_per_unit(unit), up, forward_axis(up, ""));
    SceneMesh sm;
    sm.name = "iso " + py::str(py::float_(b.iso)).cast<std::string>();
    sm.mesh = &r.atlas.mesh;
    sm.iso = b.iso;
    if (r.atlas.mesh.triangle_count()) {
        sm.texcoords = &r.atlas.uvs;
        sm.tangents = &r.tangents;
        sm.material = surface_material(r.atlas.mesh, palette_color(0), "baked normals");
        sm.material.normal_texture_png = r.png;
    }
    scene.meshes.push_back(sm);
    py::gil_scoped_release release;
    write_scene(path, scene, options);
}

}  // namespace
}  // namespace isokit::python

PYBIND11_MODULE(isokit, m) {
    using namespace isokit::python;
    namespace py = pybind11;
    m.doc() =
        "isokit: iso-surfaces from numpy volumes with normals from a chosen gradient filter.\n\n"
        "Volumes are 3-D arrays of bool, (u)int8/16/32, float32 or float64, used without a copy when\n"
        "C- or F-contiguous. Per-axis values (spacing, coordinates, normals) are in array-axis order,\n"
        "as in scikit-image: (z, y, x) for a C-order (nz, ny, nx) array.";
    m.attr("__version__") = "0.1.0";
    py::register_exception<isokit::Error>(m, "Error", PyExc_ValueError);

    m.def("marching_cubes", &marching_cubes_py, py::arg("volume"), py::arg("level") = py::none(), py::kw_only(),
          py::arg("spacing") = Triple{1, 1, 1}, py::arg("gradient") = "central",
          py::arg("gradient_direction") = "descent", py::arg("allow_degenerate") = false, py::arg("mask") = py::none(),
          py::arg("threads") = 0,
          R"(Iso-surface of `volume` at `level`, as skimage.measure.marching_cubes returns it.

Returns (verts (V, 3) float32, faces (F, 3) int32, normals (V, 3) float32, values (V,) float32).
verts are in array-axis order with `spacing` (array-axis order) applied; normals are
-grad f / |grad f| (toward lower values) from the trilinearly interpolated gradient of the
`gradient` filter ("central", "goss:4", "goss:4:9", "sobel", "zucker-hummel", "farid5", "farid7",
"auto"), divided by the spacing; values are the largest value spread (max - min) of the cells
around each vertex. Faces: "descent" (object above level) as skimage orders them, "ascent" the
opposite. level None: the middle of the value range; outside the range: ValueError; no surface
at a level inside it: empty (0, 3) arrays (skimage raises RuntimeError there). mask: bool
array of the volume's shape; only triangles of cells whose lower corner is True are kept.
isokit never makes zero-area triangles, so allow_degenerate changes nothing. threads 0: all cores
(the output does not depend on it). The GIL is released while the surface is extracted.)");

    m.def("dividing_cubes", &dividing_cubes_py, py::arg("volume"), py::arg("level") = py::none(), py::kw_only(),
          py::arg("spacing") = Triple{1, 1, 1}, py::arg("gradient") = "central", py::arg("point_spacing") = 0.0,
          py::arg("image_size") = 0, py::arg("project") = false, py::arg("threads") = 0,
          R"(Oriented points on the iso-surface (dividing cubes): (points (N, 3) float32, normals (N, 3) float32),
in array-axis order. point_spacing: wanted distance between points (physical units; 0: one per voxel
edge); image_size > 0: dense enough for a preview of that many pixels; project: Newton steps onto the
trilinear surface. level, spacing, gradient and threads as for marching_cubes.)");

    m.def("read_volume", &read_volume_py, py::arg("path"), py::kw_only(), py::arg("dims") = py::none(),
          py::arg("type") = py::none(), py::arg("endian") = "little", py::arg("spacing") = py::none(),
          py::arg("header_bytes") = 0,
          R"(Reads NRRD, MetaImage, NIfTI-1, a raw file (dims and type given) or a sample spec
("sample:torus:256x256x256"). Returns a namespace with `array` (C-order (nz, ny, nx), the stored
voxels without a copy: a read-only view of the mapped file or of the reader's buffer; copy() to
modify), `spacing`, `origin` and `directions` (3x3, column c = unit world direction
of array axis c) in array-axis order (z, y, x), `space` ("LPS", "RAS", ""), `unit`, `scale` and
`offset` (value = scale * stored + offset), `source`, `iso` (a sample's natural iso value, else
None) and `notes` (what the reader dropped or ignored). Raw files: dims (nx, ny, nz), type ("u16",
...), endian, spacing (sx, sy, sz) and header_bytes as the CLI takes them (x fastest in the file).)");

    m.def("filter_taps", &filter_taps_py, py::arg("spec"), py::kw_only(), py::arg("raw") = false,
          R"(The derivative taps of a filter spec: dict with name, offsets (-M/2..M/2), taps (taps[k] = h(offsets[k]),
applied as g(i) = sum_m h(-m) v(i+m)) and normalized, as `isokit filter --json` prints them.
raw: Goss's taps as the paper prints them, not normalised to the exact slope of a ramp.)");

    m.def("frequency_response", &frequency_response_py, py::arg("spec"), py::arg("n") = 256, py::kw_only(),
          py::arg("raw") = false,
          R"(|H(f)| of the filter's derivative kernel at n + 1 frequencies over [0, 0.5] cycles per sample:
(frequency, magnitude, ideal) float64 arrays, ideal = 2 pi f.)");

    m.def("write_mesh", &write_mesh_py, py::arg("path"), py::arg("verts"), py::arg("faces"), py::arg("normals"),
          py::kw_only(), py::arg("axes") = "zyx", py::arg("format") = py::none(), py::arg("ascii") = false,
          py::arg("draco") = false, py::arg("meshopt") = false, py::arg("position_bits") = 0,
          py::arg("normal_bits") = 0, py::arg("sync") = false,
          R"(Writes a mesh (faces (F, 3)) or, with faces None, oriented points, atomically: .ply, .gltf, .glb,
.obj, .off (or `format`). axes "zyx" (default): verts and normals are in marching_cubes' order for a
C-order volume and are written as (x, y, z); "xyz": written as given. ascii (PLY), draco or meshopt
(glTF/GLB) with position_bits / normal_bits (0: isokit's defaults), as the CLI's options; sync:
wait until the file is on the disk (fsync) before it replaces the old one, as the CLI's --sync.)");

    py::class_<Baked>(m, "BakedSurface",
                      R"(The result of isokit.bake: a decimated mesh with a tangent-space normal map.

mesh: (verts (V, 3) float32, faces (F, 3) int32, normals (V, 3) float32, texcoords (V, 2) float32,
tangents (V, 4) float32), in array-axis order like marching_cubes; tangents are MikkTSpace with
w = +-1 (bitangent = cross(normal, tangent) * w, as glTF defines it). normal_map: (H, W, 3) uint8,
tangent space, +Y green (glTF), row 0 at v = 0. figures: the report of `isokit bake --json`.)")
        .def_property_readonly("mesh", &baked_mesh)
        .def_property_readonly("normal_map", &baked_map)
        .def_property_readonly("png",
                               [](const Baked& b) {
                                   return py::bytes(reinterpret_cast<const char*>(b.result.png.data()),
                                                    b.result.png.size());
                               })
        .def_property_readonly("figures", &baked_figures)
        .def("write", &write_baked_py, py::arg("path"), py::kw_only(), py::arg("draco") = false,
             py::arg("meshopt") = false, py::arg("unit") = "1",
             R"(Writes the mesh, its material and the map as .glb (map embedded) or .gltf (+ .bin and the PNG
beside it), atomically. The root node maps `unit` to metres and isokit's +z (array axis 0 of a C-order
volume) to glTF's +Y. draco / meshopt compress as the CLI's --draco / --meshopt.)");

    m.def("bake", &bake_py, py::arg("volume"), py::arg("level") = py::none(), py::kw_only(),
          py::arg("spacing") = Triple{1, 1, 1}, py::arg("gradient") = "central", py::arg("faces") = "1%",
          py::arg("decimator") = "meshopt", py::arg("texture_size") = "auto", py::arg("supersample") = 2,
          py::arg("largest") = false, py::arg("min_triangles") = 0, py::arg("threads") = 0,
          R"(Bakes the iso-surface of `volume` at `level` as `isokit bake` does: marching cubes, the component
filter (largest, min_triangles), decimation to `faces` (a count or "P%"), an atlas of texture_size
("auto" or a power of two), MikkTSpace tangents and the filter's normals in a normal map
(supersample K x K per texel). Returns a BakedSurface. level, spacing, gradient and threads as
for marching_cubes; bad options raise isokit.Error (a ValueError) naming the argument. The GIL is
released while the bake runs; the output does not depend on threads.)");
}
