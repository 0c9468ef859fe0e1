"""isokit.marching_cubes against skimage.measure.marching_cubes on skimage's kinds of inputs."""
import os
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest
from skimage import measure
from skimage.draw import ellipsoid, ellipsoid_stats

import isokit
from meshes import angles_deg, area, is_closed_and_oriented, signed_volume

sys.path.insert(0, os.path.dirname(__file__))


def sphere(shape, spacing, radius, centre=None):
    """f = radius - distance to the centre (physical units): high inside, the surface at f = 0."""
    spacing = np.asarray(spacing, dtype=np.float64)
    if centre is None:
        centre = (np.asarray(shape) - 1) * spacing / 2 + 0.31  # off the grid's symmetry planes
    axes = [np.arange(n) * s for n, s in zip(shape, spacing)]
    z, y, x = np.meshgrid(*axes, indexing="ij")
    f = radius - np.sqrt((z - centre[0]) ** 2 + (y - centre[1]) ** 2 + (x - centre[2]) ** 2)
    return f.astype(np.float32), np.asarray(centre)


def rel(a, b):
    return abs(a - b) / abs(b)


# --- agreement with skimage: area and enclosed volume within 0.5 % ---

def test_ellipsoid_matches_skimage():
    levelset = ellipsoid(6, 10, 16, levelset=True)  # float64, negative inside
    ours = isokit.marching_cubes(levelset, 0.0)
    theirs = measure.marching_cubes(levelset, 0.0)
    assert rel(area(ours[0], ours[1]), area(theirs[0], theirs[1])) < 0.005
    assert rel(signed_volume(ours[0], ours[1]), signed_volume(theirs[0], theirs[1])) < 0.005
    # and both near the true ellipsoid (skimage's own test allows 1 %)
    _, true_area = ellipsoid_stats(6, 10, 16)
    assert rel(area(ours[0], ours[1]), true_area) < 0.01
    assert is_closed_and_oriented(ours[1])


@pytest.mark.parametrize("spacing", [(1.0, 10 / 6.0, 16 / 6.0), (2.0, 1.0, 1.0), (0.5, 1.5, 1.0)])
def test_anisotropic_sphere_matches_skimage(spacing):
    shape = tuple(int(round(48 / s)) for s in spacing)
    f, _ = sphere(shape, spacing, radius=18.0)
    ours = isokit.marching_cubes(f, 0.0, spacing=spacing)
    theirs = measure.marching_cubes(f, 0.0, spacing=spacing)
    assert rel(area(ours[0], ours[1]), area(theirs[0], theirs[1])) < 0.005
    assert rel(signed_volume(ours[0], ours[1]), signed_volume(theirs[0], theirs[1])) < 0.005
    assert rel(abs(signed_volume(ours[0], ours[1])), 4 / 3 * np.pi * 18.0**3) < 0.01
    assert is_closed_and_oriented(ours[1])


def test_mask_matches_skimage():
    levelset = ellipsoid(6, 10, 16, levelset=True)
    mask = np.zeros(levelset.shape, dtype=bool)
    mask[: levelset.shape[0] // 2 + 1] = True  # the lower half along axis 0: an open surface
    ours = isokit.marching_cubes(levelset, 0.0, mask=mask)
    theirs = measure.marching_cubes(levelset, 0.0, mask=mask)
    full = isokit.marching_cubes(levelset, 0.0)
    assert rel(area(ours[0], ours[1]), area(theirs[0], theirs[1])) < 0.005
    assert 0.3 < area(ours[0], ours[1]) / area(full[0], full[1]) < 0.7
    # skimage's rule: a cell counts when its upper corner is in the mask
    assert ours[0][:, 0].max() <= levelset.shape[0] // 2
    assert ours[1].max() == len(ours[0]) - 1  # unused vertices removed
    # every face of the masked mesh is one of the full mesh's (same vertex positions)
    key = {tuple(v) for v in full[0].round(4)}
    assert all(tuple(v) in key for v in ours[0].round(4))


def test_outputs_have_skimage_types_and_shapes():
    f, _ = sphere((20, 22, 24), (1, 1, 1), 7.0)
    verts, faces, normals, values = isokit.marching_cubes(f, 0.0)
    assert verts.dtype == np.float32 and verts.ndim == 2 and verts.shape[1] == 3
    assert faces.dtype == np.int32 and faces.ndim == 2 and faces.shape[1] == 3
    assert normals.dtype == np.float32 and normals.shape == verts.shape
    assert values.dtype == np.float32 and values.shape == (len(verts),)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)


def test_values_are_skimages_cell_spread():
    from scipy.spatial import cKDTree

    f, _ = sphere((24, 26, 28), (1, 1, 1), 9.0)
    ours = isokit.marching_cubes(f, 0.0)
    theirs = measure.marching_cubes(f, 0.0)
    dist, idx = cKDTree(theirs[0]).query(ours[0])
    # isokit keeps vertices 1/256 of an edge from grid points; otherwise both sit on the same edges
    near = dist < 0.01
    assert near.mean() > 0.95
    np.testing.assert_allclose(ours[3][near], theirs[3][idx[near]], rtol=1e-5)


def test_level_none_is_mid_range():
    f, _ = sphere((20, 20, 20), (1, 1, 1), 6.0)
    mid = 0.5 * (float(f.min()) + float(f.max()))
    a = isokit.marching_cubes(f)
    b = isokit.marching_cubes(f, mid)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


# --- orientation: normals and winding as gradient_direction says ---

@pytest.mark.parametrize("direction", ["descent", "ascent"])
@pytest.mark.parametrize("order", ["C", "F"])
def test_orientation_follows_gradient_direction(direction, order):
    f, centre = sphere((30, 34, 38), (1, 1, 1), 11.0)
    volume = np.asfortranarray(f) if order == "F" else f
    verts, faces, normals, _ = isokit.marching_cubes(volume, 0.0, gradient_direction=direction)
    sk = measure.marching_cubes(f, 0.0, gradient_direction=direction)
    # normals point toward lower values (out of the high-valued ball), whatever the direction
    assert (np.einsum("ij,ij->i", normals, verts - centre) > 0).all()
    # winding: the same handedness as skimage's for this direction
    assert np.sign(signed_volume(verts, faces)) == np.sign(signed_volume(sk[0], sk[1]))
    # "descent": counter-clockwise around the normal in (x, y, z) = the array axes reversed
    xyz, nxyz = verts[:, ::-1], normals[:, ::-1]
    a, b, c = (xyz[faces[:, k]] for k in range(3))
    agree = np.einsum("ij,ij->i", np.cross(b - a, c - a), nxyz[faces].sum(axis=1)) > 0
    assert agree.all() if direction == "descent" else (~agree).all()
    assert is_closed_and_oriented(faces)


def test_f_order_gives_the_c_order_surface():
    f, _ = sphere((26, 30, 34), (1.5, 1, 0.75), 10.0)
    c = isokit.marching_cubes(f, 0.0, spacing=(1.5, 1, 0.75), gradient="goss:4")
    fo = isokit.marching_cubes(np.asfortranarray(f), 0.0, spacing=(1.5, 1, 0.75), gradient="goss:4")
    assert len(c[0]) == len(fo[0]) and len(c[1]) == len(fo[1])
    # the same vertices; a cell may split a quad along the other diagonal when its axes swap
    assert rel(area(fo[0], fo[1]), area(c[0], c[1])) < 1e-4
    assert rel(signed_volume(fo[0], fo[1]), signed_volume(c[0], c[1])) < 1e-4
    order_c, order_f = np.lexsort(c[0].T), np.lexsort(fo[0].T)
    np.testing.assert_allclose(c[0][order_c], fo[0][order_f], atol=1e-5)
    np.testing.assert_allclose(c[2][order_c], fo[2][order_f], atol=1e-5)


def test_strided_view_is_copied_and_correct():
    f, _ = sphere((40, 30, 30), (1, 1, 1), 8.0)
    view = f[::2]  # neither C- nor F-contiguous
    a = isokit.marching_cubes(view, 0.0, spacing=(2, 1, 1))
    b = isokit.marching_cubes(np.ascontiguousarray(view), 0.0, spacing=(2, 1, 1))
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


# --- normals: isokit honours the spacing, skimage does not ---

def test_normals_with_spacing_2_1_1_are_analytic():
    spacing = (2.0, 1.0, 1.0)
    f, centre = sphere((40, 80, 80), spacing, radius=30.0)
    verts, _, normals, _ = isokit.marching_cubes(f, 0.0, spacing=spacing)
    truth = verts - centre
    ours = angles_deg(normals, truth)
    sk = measure.marching_cubes(f, 0.0, spacing=spacing)
    theirs = angles_deg(sk[2], sk[0] - centre)
    assert ours.mean() < 1.0
    assert np.percentile(ours, 95) < 1.0
    assert theirs.mean() > 5.0


@pytest.mark.parametrize("spec", ["central", "goss", "goss:4", "goss:4:9", "goss:8:11", "sobel",
                                  "zucker-hummel", "farid5", "farid7", "goss:4:7+s0.8", "auto"])
def test_every_filter_spec(spec):
    f, centre = sphere((32, 32, 32), (1, 1, 1), 10.0)
    verts, faces, normals, _ = isokit.marching_cubes(f, 0.0, gradient=spec)
    assert angles_deg(normals, verts - centre).mean() < 2.0
    assert is_closed_and_oriented(faces)


# --- voxel types: each one isokit reads gives the surface of the same values ---

@pytest.mark.parametrize("dtype", [np.bool_, np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32,
                                   np.float32, np.float64])
def test_voxel_types(dtype):
    f, _ = sphere((20, 22, 24), (1, 1, 1), 7.0)
    if dtype == np.bool_:
        values, level = f > 0, 0.5
    else:
        values, level = np.clip(np.round(f * 10 + 60), 0, 120), 60.5
    ref = isokit.marching_cubes(values.astype(np.float64), level)
    got = isokit.marching_cubes(values.astype(dtype), level)
    np.testing.assert_array_equal(got[0], ref[0])
    np.testing.assert_array_equal(got[1], ref[1])
    np.testing.assert_array_equal(got[2], ref[2])


# --- zero copy and the GIL ---

def test_c_and_f_order_float32_are_not_copied():
    """Peak memory of a child process: a copy of the 256 MiB volume would raise it by 256 MiB."""
    script = textwrap.dedent("""
        import resource, sys
        import numpy as np
        import isokit
        n = 400
        order = sys.argv[1]
        vol = np.empty((n, n, n), dtype=np.float32)
        i = np.arange(n, dtype=np.float32)[None, :, None]
        j = np.arange(n, dtype=np.float32)[None, None, :]
        for k in range(n):  # slab by slab: no volume-sized temporaries
            vol[k] = 20.0 - np.sqrt((k - 200.3) ** 2 + (i[0] - 200.6) ** 2 + (j[0] - 200.2) ** 2)
        if order == "F":
            vol = vol.T  # F-contiguous view, same memory
            assert vol.flags.f_contiguous and not vol.flags.c_contiguous
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        v, f, nrm, val = isokit.marching_cubes(vol, 0.0, gradient="goss:4", threads=2)
        after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        assert len(v) > 1000
        print((after - before) * 1024 / vol.nbytes)
    """)
    for order in ("C", "F"):
        out = subprocess.run([sys.executable, "-c", script, order], capture_output=True, text=True,
                             env=os.environ, check=True)
        growth = float(out.stdout.strip())
        assert growth < 0.25, f"{order} order: peak memory grew by {growth:.2f} x the volume"


def test_gil_is_released():
    f, _ = sphere((160, 160, 160), (1, 1, 1), 70.0)
    done = threading.Event()
    span = {}

    def work():
        span["start"] = time.perf_counter()
        isokit.marching_cubes(f, 0.0, gradient="goss:4", threads=1)
        span["end"] = time.perf_counter()
        done.set()

    t = threading.Thread(target=work)
    ticks = []
    t.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
    t.join()
    inside = [x for x in ticks if span["start"] < x < span["end"]]
    duration = span["end"] - span["start"]
    # with the GIL held for the whole call, this thread could not tick inside it at all
    assert len(inside) > 100
    gaps = np.diff([span["start"]] + inside + [span["end"]])
    assert gaps.max() < 0.5 * duration


# --- errors ---

def test_error_type_is_a_value_error():
    assert issubclass(isokit.Error, ValueError)
    with pytest.raises(isokit.Error, match="goss:x"):
        isokit.marching_cubes(sphere((8, 8, 8), (1, 1, 1), 2.0)[0], 0.0, gradient="goss:x")


@pytest.mark.parametrize("volume, error, match", [
    (np.zeros((8, 8)), ValueError, "3-D"),
    (np.zeros((1, 8, 8)), ValueError, "at least 2"),
    ([[[0.0, 1.0]] * 2] * 2, TypeError, "numpy array"),
    (np.zeros((4, 4, 4), dtype=np.int64), TypeError, "int64"),
    (np.zeros((4, 4, 4), dtype=np.complex64), TypeError, "complex64"),
    (np.zeros((4, 4, 4), dtype=np.float16), TypeError, "float16"),
    (np.zeros((4, 4, 4), dtype=">f4"), TypeError, "byte order"),
])
def test_bad_volumes(volume, error, match):
    with pytest.raises(error, match=match):
        isokit.marching_cubes(volume, 0.0)


def test_bad_values_and_options():
    f, _ = sphere((10, 10, 10), (1, 1, 1), 3.0)
    g = f.copy()
    g[2, 3, 4] = np.nan
    with pytest.raises(ValueError, match=r"\(4, 3, 2\)"):  # isokit names (x, y, z)
        isokit.marching_cubes(g, 0.0)
    with pytest.raises(ValueError, match="outside the volume's value range"):
        isokit.marching_cubes(f, 100.0)
    with pytest.raises(ValueError, match="not finite"):
        isokit.marching_cubes(f, float("nan"))
    with pytest.raises(ValueError, match="gradient_direction"):
        isokit.marching_cubes(f, 0.0, gradient_direction="up")
    with pytest.raises(ValueError, match="spacing"):
        isokit.marching_cubes(f, 0.0, spacing=(1.0, -1.0, 1.0))
    with pytest.raises(TypeError):
        isokit.marching_cubes(f, 0.0, spacing=(1.0, 1.0))
    with pytest.raises(ValueError, match="threads"):
        isokit.marching_cubes(f, 0.0, threads=-1)
    with pytest.raises(ValueError, match="mask: shape"):
        isokit.marching_cubes(f, 0.0, mask=np.ones((10, 10, 9), dtype=bool))
    with pytest.raises(TypeError, match="mask"):
        isokit.marching_cubes(f, 0.0, mask=np.ones(f.shape, dtype=np.int32))


def test_no_surface_gives_empty_arrays():
    f = np.zeros((4, 5, 6), dtype=np.float32)
    f[1, 2, 3] = 1.0
    verts, faces, normals, values = isokit.marching_cubes(f, 0.0)  # every voxel >= level: inside
    assert verts.shape == (0, 3) and faces.shape == (0, 3) and normals.shape == (0, 3) and values.shape == (0,)
    assert faces.dtype == np.int32 and verts.dtype == np.float32
