"""read_volume, filter_taps, frequency_response, dividing_cubes, write_mesh, and the README example."""
import json
import os
import re
import struct

import numpy as np
import pytest

import isokit

SOURCE = os.environ.get("ISOKIT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.path.join(SOURCE, "samples", "data")


def nrrd_header(path):
    fields = {}
    with open(path, "rb") as f:
        for raw in f:
            line = raw.decode("latin-1").rstrip("\n")
            if not line:
                break
            if ": " in line:
                key, value = line.split(": ", 1)
                fields[key] = value
    return fields


# --- read_volume ---

def test_read_nrrd_in_array_axis_order():
    path = os.path.join(DATA, "nucleon.nrrd")
    v = isokit.read_volume(path)
    sizes = [int(s) for s in nrrd_header(path)["sizes"].split()]
    assert v.array.shape == tuple(reversed(sizes))  # (nz, ny, nx)
    assert v.array.flags.c_contiguous and not v.array.flags.owndata  # the volume's own voxels
    assert not v.array.flags.writeable  # a read-only view of the mapped file
    with pytest.raises(ValueError, match="read-only"):
        v.array[0, 0, 0] = 0  # numpy refuses instead of faulting on the mapping
    assert v.array.copy().flags.writeable
    assert len(v.spacing) == 3 and len(v.origin) == 3 and v.directions.shape == (3, 3)
    assert v.source == path


def test_read_raw_both_byte_orders(tmp_path):
    rng = np.random.default_rng(3)
    a = rng.integers(0, 60000, size=(5, 6, 7), dtype=np.uint16)  # (nz, ny, nx)
    little, big = tmp_path / "v_le.raw", tmp_path / "v_be.raw"
    a.astype("<u2").tofile(little)
    a.astype(">u2").tofile(big)
    got = isokit.read_volume(str(little), dims=(7, 6, 5), type="u16", spacing=(0.5, 1.0, 2.0))
    np.testing.assert_array_equal(got.array, a)
    assert got.spacing == (2.0, 1.0, 0.5)  # array-axis order (z, y, x)
    got = isokit.read_volume(str(big), dims=(7, 6, 5), type="u16", endian="big")
    np.testing.assert_array_equal(got.array, a)


def test_read_sample_and_extract():
    v = isokit.read_volume("sample:sphere:20x22x24")
    assert v.array.shape == (24, 22, 20) and v.array.dtype == np.float32
    verts, faces, normals, _ = isokit.marching_cubes(v.array, v.iso, spacing=v.spacing)
    assert len(faces) > 100


def test_read_errors_name_the_file(tmp_path):
    missing = str(tmp_path / "nothing.nrrd")
    with pytest.raises(isokit.Error, match="nothing.nrrd"):
        isokit.read_volume(missing)
    short = tmp_path / "short.raw"
    np.zeros(10, dtype=np.uint8).tofile(short)
    with pytest.raises(isokit.Error, match="short.raw"):
        isokit.read_volume(str(short), dims=(4, 4, 4), type="u8")
    with pytest.raises(isokit.Error, match="dims and type"):
        isokit.read_volume(str(short), dims=(4, 4, 4))


# --- filters ---

def test_filter_taps():
    c = isokit.filter_taps("central")
    np.testing.assert_array_equal(c["offsets"], [-1, 0, 1])
    np.testing.assert_allclose(c["taps"], [0.5, 0.0, -0.5])
    g = isokit.filter_taps("goss:4")
    assert g["name"] == "goss:4:7" and g["normalized"]
    # normalised: a unit ramp gets slope 1 (g(i) = sum_m h(-m) v(i+m))
    assert np.dot(-g["offsets"], g["taps"]) == pytest.approx(1.0)
    # raw: the paper's printed taps (DESIGN.md); normalised: proportional to them
    paper = np.array([0.1086, -0.3167, 0.8964, 0.0, -0.8964, 0.3167, -0.1086])
    raw = isokit.filter_taps("goss:4", raw=True)
    assert not raw["normalized"]
    np.testing.assert_allclose(raw["taps"], paper, atol=1e-4)
    np.testing.assert_allclose(g["taps"] / g["taps"][2] * paper[2], paper, atol=2e-4)
    with pytest.raises(ValueError, match="raw"):
        isokit.filter_taps("sobel", raw=True)
    with pytest.raises(isokit.Error):
        isokit.filter_taps("goss:-1")


def test_frequency_response_of_the_center_difference():
    f, mag, ideal = isokit.frequency_response("central", 8)
    np.testing.assert_allclose(f, np.linspace(0, 0.5, 9))
    np.testing.assert_allclose(mag, np.abs(np.sin(2 * np.pi * f)), atol=1e-12)
    np.testing.assert_allclose(ideal, 2 * np.pi * f)
    with pytest.raises(ValueError):
        isokit.frequency_response("central", 0)


# --- dividing cubes ---

def test_dividing_cubes_points_on_the_sphere():
    n, r = 40, 14.0
    z, y, x = np.mgrid[:n, :n, :n].astype(np.float64)
    c = np.array([19.3, 19.6, 20.1])
    f = (r - np.sqrt((z - c[0]) ** 2 + (y - c[1]) ** 2 + (x - c[2]) ** 2)).astype(np.float32)
    points, normals = isokit.dividing_cubes(f, 0.0, gradient="goss:4", point_spacing=0.5)
    assert points.dtype == np.float32 and points.shape[1] == 3 and normals.shape == points.shape
    radial = points - c
    dist = np.linalg.norm(radial, axis=1)
    # subcell centres: within half a subcell diagonal (sqrt(3)/4 for 0.5) of the surface
    assert np.abs(dist - r).max() < np.sqrt(3) / 4 + 0.02
    projected, _ = isokit.dividing_cubes(f, 0.0, gradient="goss:4", point_spacing=0.5, project=True)
    assert len(projected) == len(points)
    assert np.abs(np.linalg.norm(projected - c, axis=1) - r).max() < 0.05
    cos = np.einsum("ij,ij->i", normals, radial) / dist
    assert np.degrees(np.arccos(np.clip(cos, -1, 1))).mean() < 1.0


# --- write_mesh ---

def small_mesh():
    n = 24
    z, y, x = np.mgrid[:n, :n, :n].astype(np.float32)
    f = 8.0 - np.sqrt((z - 11.2) ** 2 + (y - 11.6) ** 2 + (x - 12.1) ** 2)
    return isokit.marching_cubes(f, 0.0, spacing=(2.0, 1.0, 1.0))


def test_write_ascii_ply_holds_x_y_z(tmp_path):
    verts, faces, normals, _ = small_mesh()
    path = tmp_path / "m.ply"
    isokit.write_mesh(str(path), verts, faces, normals, ascii=True)
    lines = path.read_text().splitlines()
    assert f"element vertex {len(verts)}" in lines and f"element face {len(faces)}" in lines
    body = lines[lines.index("end_header") + 1:]
    first = np.array(body[0].split()[:3], dtype=np.float64)
    np.testing.assert_allclose(first, verts[0][::-1], rtol=1e-6)  # written as (x, y, z)
    tri = [int(t) for t in body[len(verts)].split()]
    assert tri == [3] + faces[0].tolist()


def test_write_obj_through_the_openmesh_plugin(tmp_path):
    # OBJ goes through isokit-openmesh.so, which the module finds relative to its own folder.
    verts, faces, normals, _ = small_mesh()
    path = tmp_path / "m.obj"
    isokit.write_mesh(str(path), verts, faces, normals)
    lines = path.read_text().splitlines()
    v = [l for l in lines if l.startswith("v ")]
    f = [l for l in lines if l.startswith("f ")]
    assert len(v) == len(verts) and len(f) == len(faces)
    np.testing.assert_allclose(np.array(v[0].split()[1:], dtype=np.float64), verts[0][::-1], rtol=1e-6)
    first = [int(c.split("/")[0]) - 1 for c in f[0].split()[1:]]  # OBJ counts from 1
    assert first == faces[0].tolist()


def test_write_sync_gives_the_same_bytes(tmp_path):
    verts, faces, normals, _ = small_mesh()
    plain, synced = tmp_path / "a.glb", tmp_path / "b.glb"
    isokit.write_mesh(str(plain), verts, faces, normals)
    synced.write_bytes(b"old")
    isokit.write_mesh(str(synced), verts, faces, normals, sync=True)
    assert synced.read_bytes() == plain.read_bytes()


def glb_json(path):
    data = path.read_bytes()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF" and version == 2 and length == len(data)
    chunk_length, chunk_type = struct.unpack_from("<II", data, 12)
    assert chunk_type == 0x4E4F534A  # JSON
    return json.loads(data[20:20 + chunk_length])


def test_write_glb_plain_draco_and_points(tmp_path):
    verts, faces, normals, _ = small_mesh()
    plain = tmp_path / "m.glb"
    isokit.write_mesh(str(plain), verts, faces, normals)
    doc = glb_json(plain)
    assert doc["accessors"][doc["meshes"][0]["primitives"][0]["indices"]]["count"] == 3 * len(faces)
    draco = tmp_path / "d.glb"
    isokit.write_mesh(str(draco), verts, faces, normals, draco=True, position_bits=16)
    assert "KHR_draco_mesh_compression" in glb_json(draco).get("extensionsUsed", [])
    points = tmp_path / "p.glb"
    isokit.write_mesh(str(points), verts, None, normals)
    assert glb_json(points)["meshes"][0]["primitives"][0]["mode"] == 0  # POINTS


def test_write_errors(tmp_path):
    verts, faces, normals, _ = small_mesh()
    with pytest.raises(ValueError, match="faces: index"):
        isokit.write_mesh(str(tmp_path / "m.ply"), verts, faces + len(verts), normals)
    with pytest.raises(isokit.Error, match="(?i)draco"):
        isokit.write_mesh(str(tmp_path / "m.ply"), verts, faces, normals, draco=True)
    with pytest.raises(isokit.Error, match="no_such_dir"):
        isokit.write_mesh(str(tmp_path / "no_such_dir" / "m.glb"), verts, faces, normals)
    with pytest.raises(ValueError, match="format"):
        isokit.write_mesh(str(tmp_path / "m"), verts, faces, normals, format="stl")
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        isokit.write_mesh(str(tmp_path / "m.ply"), verts[:, :2], faces, normals)
    assert not list(tmp_path.iterdir())  # nothing half-written


# --- the README's example runs as written ---

def test_readme_python_example(tmp_path, monkeypatch):
    text = open(os.path.join(SOURCE, "README.md"), encoding="utf-8").read()
    section = text.split("\n## Python", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert blocks, "README.md: no ```python block in the Python section"
    monkeypatch.chdir(tmp_path)
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})
