#!/usr/bin/env python3
"""World placement of isokit's surfaces against the peers' placement of the same voxels.

Writes small volumes with flipped, rotated and permuted frames (NIfTI sform and qform through
nibabel, NRRD and MetaImage headers by hand), extracts them with `isokit extract` in both frames,
and checks, for every vertex, that the world position equals the peer's affine applied to the
vertex's index coordinates (recovered from the --frame index output), to 1e-4 of the extent:
nibabel's affine for NIfTI, the space directions / origin as the NRRD format (teem, pynrrd)
defines them, and TransformMatrix rows as ITK reads them. The world meshes must face outward
(positive enclosed volume, triangle winding agreeing with the vertex normals, no edge traversed
twice in one direction), and a flipped file and its unflipped twin must give the same surface.

Usage: world_placement.py ISOKIT OUTDIR. Exit 77 (skipped) without numpy or nibabel.
"""
import json
import os
import subprocess
import sys

try:
    import numpy as np
    import nibabel as nib
except ImportError:
    sys.exit(77)

ISOKIT, OUT = sys.argv[1], sys.argv[2]
os.makedirs(OUT, exist_ok=True)
failures = []


def check(cond, message):
    if not cond:
        failures.append(message)
        print("FAIL:", message)


def voxels():
    """An int16 block with a one-voxel bump on +x, so that no flip maps the shape onto itself."""
    d = np.zeros((14, 12, 10), np.int16)
    d[3:9, 2:8, 2:6] = 100
    d[9, 4, 3] = 100
    return d


def rotation(axis, angle):
    u = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def affine(linear, origin):
    a = np.eye(4)
    a[:3, :3] = linear
    a[:3, 3] = origin
    return a


def read_ply(path):
    with open(path) as f:
        lines = f.read().split("\n")
    nv = nf = 0
    for i, line in enumerate(lines):
        if line.startswith("element vertex"):
            nv = int(line.split()[2])
        elif line.startswith("element face"):
            nf = int(line.split()[2])
        elif line == "end_header":
            body = lines[i + 1:]
            break
    v = np.array([[float(x) for x in body[k].split()] for k in range(nv)])
    f = np.array([[int(x) for x in body[nv + k].split()[1:4]] for k in range(nf)], dtype=np.int64)
    return v[:, :3], v[:, 3:6], f


def run(*args):
    return subprocess.run([ISOKIT, *args], check=True, capture_output=True, text=True).stdout


def orientation_report(p, n, f):
    a, b, c = p[f[:, 0]], p[f[:, 1]], p[f[:, 2]]
    volume = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6
    face = np.cross(b - a, c - a)
    agree = np.einsum("ij,ij->i", face, n[f[:, 0]] + n[f[:, 1]] + n[f[:, 2]])
    directed = {}
    for t in f:
        for q in range(3):
            e = (int(t[q]), int(t[(q + 1) % 3]))
            directed[e] = directed.get(e, 0) + 1
    # The surface is closed: every edge must be traversed once in each direction.
    misoriented = sum(c - 1 for c in directed.values() if c > 1)
    misoriented += sum(1 for (x, y) in directed if (y, x) not in directed)
    return volume, int((agree <= 0).sum()), misoriented


def check_file(name, path, peer_affine, ras_from_file=np.eye(4), index_lo=(2.5, 1.5, 1.5), index_hi=(9.5, 7.5, 5.5)):
    info = json.loads(run("info", path, "--json"))
    spacing, origin = np.array(info["spacing"]), np.array(info["origin"])
    idx, world = os.path.join(OUT, name + "-index.ply"), os.path.join(OUT, name + "-world.ply")
    run("extract", path, "--iso", "50", "--frame", "index", "--ascii", "-o", idx, "--quiet")
    run("extract", path, "--iso", "50", "--ascii", "-o", world, "--quiet")
    pi, _, _ = read_ply(idx)
    pw, nw, fw = read_ply(world)
    ijk = (pi - origin) / spacing
    # Sanity: the block spans voxels 3..9, 2..7, 2..5; the surface lies half a voxel outside.
    check(np.allclose(ijk.min(0), index_lo, atol=1e-4) and np.allclose(ijk.max(0), index_hi, atol=1e-4),
          f"{name}: index bounds {ijk.min(0)} .. {ijk.max(0)}")
    expected = (ras_from_file @ peer_affine @ np.c_[ijk, np.ones(len(ijk))].T).T[:, :3]
    extent = np.linalg.norm(expected.max(0) - expected.min(0))
    worst = np.abs(pw - expected).max() / extent
    bounds = max(np.abs(pw.min(0) - expected.min(0)).max(), np.abs(pw.max(0) - expected.max(0)).max()) / extent
    check(worst < 1e-4, f"{name}: vertex off the peer's placement by {worst:.2e} of the extent")
    check(bounds < 1e-4, f"{name}: bounds off by {bounds:.2e} of the extent")
    volume, disagree, misoriented = orientation_report(pw, nw, fw)
    check(volume > 0, f"{name}: enclosed volume {volume} (inside out)")
    check(disagree == 0, f"{name}: {disagree} triangles wound against their normals")
    check(misoriented == 0, f"{name}: {misoriented} misoriented edges")
    print(f"{name}: {len(pw)} vertices, max deviation {worst:.1e}, bounds {bounds:.1e} of the extent, "
          f"volume {volume:.1f}, world {np.round(pw.min(0), 3)} .. {np.round(pw.max(0), 3)}")
    return pw, volume


def nifti(name, a, use_qform):
    img = nib.Nifti1Image(voxels(), None)
    if use_qform:
        img.set_qform(a, code=1)
        img.set_sform(None, code=0)
    else:
        img.set_sform(a, code=2)
        img.set_qform(None, code=0)
    img.header.set_xyzt_units("mm")
    path = os.path.join(OUT, name + ".nii")
    nib.save(img, path)
    loaded = nib.load(path)  # the peer's affine, as nibabel reads the file back
    return path, loaded.affine


def vec(v):
    return "(" + ",".join(repr(float(x)) for x in v) + ")"


def nrrd(name, a, space="left-posterior-superior"):
    path = os.path.join(OUT, name + ".nrrd")
    d = voxels()
    header = ("NRRD0004\ntype: short\ndimension: 3\nspace: " + space + "\nsizes: 14 12 10\n"
              "space directions: " + " ".join(vec(a[:3, c]) for c in range(3)) + "\n"
              "kinds: domain domain domain\nendian: little\nencoding: raw\n"
              "space origin: " + vec(a[:3, 3]) + "\n\n")
    with open(path, "wb") as f:
        f.write(header.encode() + d.astype("<i2").tobytes(order="F"))
    return path


def metaimage(name, linear_unit, spacing, origin):
    path = os.path.join(OUT, name + ".mha")
    d = voxels()
    rows = " ".join(repr(float(x)) for a in range(3) for x in linear_unit[:, a])  # row a = direction of axis a
    header = ("ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
              f"TransformMatrix = {rows}\nOffset = {' '.join(map(repr, map(float, origin)))}\n"
              "CenterOfRotation = 0 0 0\nAnatomicalOrientation = RAI\n"
              f"ElementSpacing = {' '.join(map(repr, map(float, spacing)))}\nDimSize = 14 12 10\n"
              "ElementType = MET_SHORT\nElementDataFile = LOCAL\n")
    with open(path, "wb") as f:
        f.write(header.encode() + d.astype("<i2").tobytes(order="F"))
    a = affine(linear_unit @ np.diag(spacing), origin)
    return path, a


s = np.diag([1.5, 2.0, 2.5])
perm = np.array([[0, 0, 1], [1, 0, 0], [0, -1, 0]], float)  # i -> y, j -> -z, k -> x
rot = rotation([1, 2, 0.5], 0.8)
flip = np.diag([-1.0, 1, 1])

# NIfTI: nibabel writes the file and gives the peer affine.
path, a = nifti("nifti-sform-flip", affine(flip @ s, [40, -10, 5]), False)
flipped = check_file("nifti-sform-flip", path, a)
# The unflipped twin: voxels reversed along i, placed so that each voxel keeps its world position.
twin = nib.Nifti1Image(voxels()[::-1, :, :].copy(), None)
ta = affine(s, [40 - 13 * 1.5, -10, 5])
twin.set_sform(ta, code=2)
twin.set_qform(None, code=0)
twin_path = os.path.join(OUT, "nifti-twin.nii")
nib.save(twin, twin_path)
plain = check_file("nifti-twin", twin_path, nib.load(twin_path).affine, index_lo=(3.5, 1.5, 1.5),
                   index_hi=(10.5, 7.5, 5.5))
# The same vertices in world space (the triangulation of a quad may take the other diagonal when
# mirrored, so the enclosed volumes agree to that).
a_sorted = flipped[0][np.lexsort(np.round(flipped[0], 4).T)]
b_sorted = plain[0][np.lexsort(np.round(plain[0], 4).T)]
check(a_sorted.shape == b_sorted.shape and np.abs(a_sorted - b_sorted).max() < 1e-4,
      "the flipped file and its twin give different vertices")
check(abs(flipped[1] - plain[1]) < 1e-3 * abs(plain[1]), f"flipped and twin volumes differ: {flipped[1]} vs {plain[1]}")

path, a = nifti("nifti-sform-rotated-permuted", affine(rot @ perm @ s, [-3, 7, 12]), False)
check_file("nifti-sform-rotated-permuted", path, a)
path, a = nifti("nifti-qform-rotated-qfac", affine(rot @ np.diag([1, 1, -1.0]) @ s, [2, -4, 6]), True)
check(nib.load(path).header["pixdim"][0] == -1, "nibabel did not write qfac -1")
check_file("nifti-qform-rotated-qfac", path, a)

# NRRD: world = space origin + sum_a index_a * direction_a (the format's definition).
a = affine(rot @ perm @ s, [-30, 12, 4.5])
check_file("nrrd-lps-rotated-permuted", nrrd("nrrd-lps-rotated-permuted", a), a)
a = affine(np.diag([-1.0, -1, 1]) @ s, [10, 20, 30])
check_file("nrrd-lps-flipped", nrrd("nrrd-lps-flipped", a), a)
# LAS coordinates, which isokit reports in RAS (x mirrored).
a = affine(rot @ s, [5, 6, 7])
check_file("nrrd-las", nrrd("nrrd-las", a, "left-anterior-superior"), a, np.diag([-1.0, 1, 1, 1]))

# MetaImage: ITK's direction column a is row a of TransformMatrix.
path, a = metaimage("metaimage-rotated-permuted", rot @ perm, [0.8, 1.1, 1.7], [-12, 3, 9])
check_file("metaimage-rotated-permuted", path, a)

if failures:
    print(f"{len(failures)} failures")
    sys.exit(1)
print("all placements agree")
