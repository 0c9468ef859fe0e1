"""isokit.bake: the coarse mesh, its MikkTSpace tangents and normal map, the figures, the file."""
import json
import struct

import numpy as np
import pytest

import isokit
from meshes import angles_deg, is_closed_and_oriented


@pytest.fixture(scope="module")
def torus():
    v = isokit.read_volume("sample:torus:96x96x48")
    return v


@pytest.fixture(scope="module")
def baked(torus):
    return isokit.bake(torus.array, torus.iso, spacing=torus.spacing, gradient="goss:4", faces="2%",
                       texture_size=512)


def welded(verts, faces):
    """Faces over unique positions: the atlas splits vertices along chart borders."""
    _, first, inverse = np.unique(verts, axis=0, return_index=True, return_inverse=True)
    return inverse.reshape(-1)[faces]


def bitangent_signs(verts, faces, normals, texcoords, tangents):
    """Per triangle, the sign of dot(cross(N, T) * w, dP/dv): which way the bitangent glTF builds
    runs along the texture's v axis."""
    p = [verts[faces[:, k]].astype(np.float64) for k in range(3)]
    uv = [texcoords[faces[:, k]].astype(np.float64) for k in range(3)]
    e1, e2 = p[1] - p[0], p[2] - p[0]
    d1, d2 = uv[1] - uv[0], uv[2] - uv[0]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    ok = np.abs(det) > 1e-12
    dpdv = (-d2[ok, 0, None] * e1[ok] + d1[ok, 0, None] * e2[ok]) / det[ok, None]
    n = normals[faces[ok, 0]].astype(np.float64)
    t = tangents[faces[ok, 0]].astype(np.float64)
    b = np.cross(n, t[:, :3]) * t[:, 3:4]
    return np.sign(np.einsum("ij,ij->i", b, dpdv))


def test_bake_returns_the_coarse_mesh_and_its_map(torus, baked):
    verts, faces, normals, texcoords, tangents = baked.mesh
    f = baked.figures
    assert verts.dtype == np.float32 and verts.shape[1] == 3
    assert faces.dtype == np.int32 and faces.shape == (f["faces"], 3)
    assert normals.shape == verts.shape and texcoords.shape == (len(verts), 2) and tangents.shape == (len(verts), 4)
    assert f["vertices"] == len(verts)
    assert f["faces"] <= 0.025 * f["fine_triangles"]
    # The library's figures, as the CLI's --json reports them: a torus's floor is 14 faces.
    d = f["decimation"]
    assert d["floor"] == 14 and d["reached"] and d["reason"] == "" and d["target"] > 0
    assert set(f["stages"]) == {"extract", "decimate", "atlas", "tangents", "bake", "measure"}
    # Closed and consistently oriented once the chart seams are welded; faces counter-clockwise seen
    # from the side the normals point to, in array-axis order as marching_cubes returns them.
    assert is_closed_and_oriented(welded(verts, faces))
    a, b, c = (verts[faces[:, k]].astype(np.float64) for k in range(3))
    facing = np.einsum("ij,ij->i", np.cross(b - a, c - a), normals[faces].sum(axis=1))
    assert (facing > 0).mean() > 0.99
    # MikkTSpace tangents: unit, orthogonal to the vertex normal, w = +-1.
    assert np.allclose(np.linalg.norm(tangents[:, :3], axis=1), 1, atol=1e-4)
    assert np.abs(np.einsum("ij,ij->i", tangents[:, :3], normals)).max() < 1e-3
    assert set(np.unique(tangents[:, 3])) <= {-1.0, 1.0}
    assert texcoords.min() >= 0 and texcoords.max() <= 1
    m = baked.normal_map
    assert m.dtype == np.uint8 and m.shape == (512, 512, 3) and f["texture_size"] == 512
    assert m[:, :, 2].min() > 127  # tangent space: blue above 0.5 everywhere, dilated texels too
    assert baked.png[:8] == b"\x89PNG\r\n\x1a\n"
    # The map holds the filter's normals: far better than the coarse vertex normals alone.
    assert f["error"]["mean"] < 1.5
    assert f["error_without_map"]["mean"] > 5 * f["error"]["mean"]
    for stage in ("extract", "decimate", "atlas", "tangents", "bake", "measure"):
        assert f["stages"][stage] >= 0


def test_c_and_f_order_bake_the_same_surface(torus, baked):
    """A C-order (z, y, x) array mirrors isokit's axes: positions swap, winding turns, and the
    tangents' w changes sign so that the bitangent glTF builds is unchanged. The map is the same."""
    f_order = np.asfortranarray(torus.array.transpose())  # (nx, ny, nz), the same memory order
    other = isokit.bake(f_order, torus.iso, spacing=torus.spacing[::-1], gradient="goss:4", faces="2%",
                        texture_size=512)
    v, fc, n, uv, t = baked.mesh
    v2, fc2, n2, uv2, t2 = other.mesh
    np.testing.assert_array_equal(v, v2[:, ::-1])
    np.testing.assert_array_equal(n, n2[:, ::-1])
    np.testing.assert_array_equal(fc, fc2[:, [0, 2, 1]])
    np.testing.assert_array_equal(uv, uv2)
    np.testing.assert_array_equal(t[:, :3], t2[:, 2::-1])
    np.testing.assert_array_equal(t[:, 3], -t2[:, 3])
    np.testing.assert_array_equal(baked.normal_map, other.normal_map)
    # In both layouts the bitangent runs the same way along v on (nearly) every triangle.
    s, s2 = bitangent_signs(v, fc, n, uv, t), bitangent_signs(v2, fc2, n2, uv2, t2)
    assert (s == s[0]).mean() > 0.99 and (s2 == s[0]).mean() > 0.99


def test_the_same_output_for_any_thread_count(torus):
    one = isokit.bake(torus.array, torus.iso, gradient="goss:4", faces=400, texture_size=256, threads=1)
    two = isokit.bake(torus.array, torus.iso, gradient="goss:4", faces=400, texture_size=256, threads=2)
    for a, b in zip(one.mesh, two.mesh):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(one.normal_map, two.normal_map)


def test_largest_drops_the_specks_of_a_noisy_volume():
    v = isokit.read_volume("sample:sphere:48x48x48")
    rng = np.random.default_rng(7)
    noisy = (v.array + rng.normal(0, 0.06, v.array.shape)).astype(np.float32)
    all_pieces = isokit.bake(noisy, 0.5, faces="5%", texture_size=256)
    largest = isokit.bake(noisy, 0.5, faces="5%", texture_size=256, largest=True)
    before, after = largest.figures["components"]
    assert before > 1 and after == 1
    assert largest.figures["fine_triangles"] < all_pieces.figures["fine_triangles"]
    verts, faces, *_ = largest.mesh
    assert is_closed_and_oriented(welded(verts, faces))


def read_glb_json(path):
    data = path.read_bytes()
    assert data[:4] == b"glTF"
    length = struct.unpack_from("<I", data, 12)[0]
    return json.loads(data[20:20 + length])


def test_write_glb_and_gltf(tmp_path, baked):
    glb = tmp_path / "torus.glb"
    baked.write(str(glb))
    doc = read_glb_json(glb)
    (primitive,) = doc["meshes"][0]["primitives"]
    assert {"POSITION", "NORMAL", "TANGENT", "TEXCOORD_0"} <= set(primitive["attributes"])
    assert doc["accessors"][primitive["indices"]]["count"] == 3 * baked.figures["faces"]
    assert "normalTexture" in doc["materials"][primitive["material"]]
    assert doc["images"][0]["mimeType"] == "image/png"
    # The file records the same figures `isokit bake` writes (one list in the library).
    extras = doc["asset"]["extras"]
    assert extras["faces"] == baked.figures["faces"]
    assert extras["fine_triangles"] == baked.figures["fine_triangles"]
    assert extras["bake_error_mean"] == pytest.approx(baked.figures["error"]["mean"])
    assert extras["bake_error_without_map_p95"] == pytest.approx(baked.figures["error_without_map"]["p95"])
    gltf = tmp_path / "torus.gltf"
    baked.write(str(gltf), meshopt=True)
    doc = json.loads(gltf.read_text())
    assert "EXT_meshopt_compression" in doc["extensionsUsed"]
    png = tmp_path / doc["images"][0]["uri"]
    assert png.read_bytes() == baked.png


def test_bad_arguments_name_themselves(torus):
    a = torus.array
    for kwargs, name in [({"faces": 0}, "faces"), ({"faces": "0%"}, "faces"), ({"faces": "many"}, "faces"),
                         ({"faces": 10**9}, "faces"), ({"texture_size": 1000}, "texture_size"),
                         ({"decimator": "qslim"}, "decimator"), ({"supersample": 0}, "supersample"),
                         ({"threads": -1}, "threads"), ({"gradient": "goss:x"}, "goss")]:
        with pytest.raises(ValueError, match=name):
            isokit.bake(a, torus.iso, texture_size=kwargs.pop("texture_size", 64), **kwargs)
    with pytest.raises(ValueError, match="level"):
        isokit.bake(a, 1e9)
    with pytest.raises(TypeError):
        isokit.bake(a.astype(np.complex64), 0.0)


def test_an_empty_surface_bakes_an_empty_mesh(tmp_path):
    flat = np.zeros((8, 8, 8), np.float32)
    flat[4:, :, :] = 1
    empty = isokit.bake(flat, 0.0, texture_size=64)  # every voxel is >= the level: no crossing
    verts, faces, *_ = empty.mesh
    assert len(faces) == 0 and empty.figures["error"] is None
    out = tmp_path / "empty.glb"
    empty.write(str(out))
    assert read_glb_json(out)["asset"]["version"] == "2.0"
