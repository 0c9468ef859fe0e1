#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz harnesses: small valid inputs (crafted headers and a few
voxels) in tests/fuzz/corpus/<harness>/. Deterministic, so re-running it changes nothing; the
files are committed so that the fuzz run needs no Python.

Detached headers name data.raw / data.gz / data.zlib, which every harness creates in its scratch
folder (harness_support.cpp: 4096 bytes of an LCG sequence)."""
import gzip
import json
import base64
import os
import struct
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def put(harness, name, data):
    folder = os.path.join(ROOT, harness)
    os.makedirs(folder, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


def gz(data):
    # mtime 0 so the bytes do not depend on when this runs
    return gzip.compress(data, compresslevel=6, mtime=0)


def ramp(n, width=1):
    return bytes((i * 37 + 11) & 0xFF for i in range(n * width))


# ---------------------------------------------------------------- NRRD
def nrrd():
    put("nrrd", "u8_raw.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 3 2\nencoding: raw\n"
        "spacings: 1 1 2\n\n".encode() + ramp(12))
    put("nrrd", "i16_big_gzip.nrrd", "NRRD0005\n# a comment\ntype: short\ndimension: 3\nsizes: 3 2 2\n"
        "endian: big\nencoding: gzip\nspace: left-posterior-superior\n"
        "space directions: (0.5,0,0) (0,0.5,0) (0,0,1.25)\nspace origin: (-1,2.5,3)\n"
        "kinds: domain domain domain\n\n".encode() + gz(struct.pack(">12h", *range(-6, 6))))
    put("nrrd", "f32_le.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\n"
        "encoding: raw\nspacings: 0.5 0.5 0.5\naxis mins: 0 0 0\nisokit_value_scale:=2\n\n".encode()
        + struct.pack("<8f", 0, 1, 2, 3, 4, 5, 6.5, -7))
    put("nrrd", "detached_raw.nhdr", "NRRD0004\ntype: unsigned short\ndimension: 3\nsizes: 4 4 4\n"
        "endian: little\nencoding: raw\nbyte skip: 16\ndata file: data.raw\n\n")
    put("nrrd", "detached_gzip.nhdr", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 16 16 16\n"
        "encoding: gzip\ndatafile: data.gz\n\n")
    put("nrrd", "skip_end.nrrd", "NRRD0003\ntype: int\ndimension: 2\nsizes: 2 2\nendian: big\n"
        "encoding: raw\nbyte skip: -1\nline skip: 0\n\n".encode() + b"pad" + struct.pack(">4i", 1, -2, 3, -4))
    put("nrrd", "f64_rotated.nrrd", "NRRD0004\ntype: double\ndimension: 3\nsizes: 2 1 2\nendian: little\n"
        "encoding: raw\nspace dimension: 3\nspace directions: (0,1,0) (-1,0,0) (0,0,2)\n"
        "space origin: (0,0,0)\n\n".encode() + struct.pack("<4d", 1.5, 2.5, -3.5, 4.5))


# ---------------------------------------------------------------- MetaImage
def metaimage():
    put("metaimage", "local_u8.mha", "ObjectType = Image\nNDims = 3\nDimSize = 2 2 3\nElementType = MET_UCHAR\n"
        "ElementSpacing = 1 1 2\nOffset = 0 0 -1\nElementDataFile = LOCAL\n".encode() + ramp(12))
    put("metaimage", "msb_short.mha", "NDims = 3\nDimSize = 3 2 1\nElementType = MET_SHORT\n"
        "BinaryDataByteOrderMSB = True\nElementSize = 0.5 0.5 0.5\nPosition = 1 2 3\n"
        "ElementDataFile = LOCAL\n".encode() + struct.pack(">6h", -3, -2, -1, 0, 1, 2))
    put("metaimage", "compressed_float.mha", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_FLOAT\n"
        "CompressedData = True\nCompressedDataSize = 0\nElementDataFile = LOCAL\n".encode()
        + zlib.compress(struct.pack("<8f", *[i * 0.25 for i in range(8)])))
    put("metaimage", "detached.mhd", "NDims = 3\nDimSize = 8 8 4\nElementType = MET_USHORT\n"
        "ElementByteOrderMSB = False\nHeaderSize = 32\nElementDataFile = data.raw\n")
    put("metaimage", "detached_gz.mhd", "NDims = 3\nDimSize = 16 16 16\nElementType = MET_UCHAR\n"
        "CompressedData = True\nElementDataFile = data.gz\n")
    put("metaimage", "detached_zlib_2d.mhd", "NDims = 2\nDimSize = 64 64\nElementType = MET_CHAR\n"
        "CompressedData = True\nElementDataFile = data.zlib\nTransformMatrix = 1 0 0 1\n")
    put("metaimage", "headersize_end.mha", "NDims = 3\nDimSize = 2 1 1\nElementType = MET_DOUBLE\n"
        "HeaderSize = -1\nElementDataFile = LOCAL\n".encode() + struct.pack("<2d", 1.0, -1.0))


# ---------------------------------------------------------------- NIfTI-1
def nifti_header(dims, datatype, bitpix, pixdim, vox_offset=352.0, endian="<", slope=0.0, inter=0.0,
                 sform=False):
    h = bytearray(348)
    struct.pack_into(endian + "i", h, 0, 348)
    dim = [3, dims[0], dims[1], dims[2], 1, 1, 1, 1]
    struct.pack_into(endian + "8h", h, 40, *dim)
    struct.pack_into(endian + "h", h, 70, datatype)
    struct.pack_into(endian + "h", h, 72, bitpix)
    struct.pack_into(endian + "8f", h, 76, 1.0, *pixdim, 1, 1, 1, 1)
    struct.pack_into(endian + "f", h, 108, vox_offset)
    struct.pack_into(endian + "f", h, 112, slope)
    struct.pack_into(endian + "f", h, 116, inter)
    if sform:
        struct.pack_into(endian + "h", h, 254, 1)  # sform_code
        struct.pack_into(endian + "4f", h, 280, pixdim[0], 0, 0, -10)
        struct.pack_into(endian + "4f", h, 296, 0, pixdim[1], 0, 20)
        struct.pack_into(endian + "4f", h, 312, 0, 0, pixdim[2], 5)
    else:
        struct.pack_into(endian + "h", h, 252, 1)  # qform_code
        struct.pack_into(endian + "3f", h, 268, 1, 2, 3)  # qoffset
    h[344:348] = b"n+1\0"
    return bytes(h) + b"\0\0\0\0"  # extension flag: none


def nifti():
    u8 = nifti_header((2, 2, 2), 2, 8, (1, 1, 1)) + ramp(8)
    put("nifti", "u8.nii", u8)
    put("nifti", "u8.nii.gz", gz(u8))
    i16be = nifti_header((3, 2, 1), 4, 16, (0.5, 0.5, 2), endian=">", slope=2.0, inter=-1.0) + \
        struct.pack(">6h", -300, -2, -1, 0, 1, 300)
    put("nifti", "i16_big_scaled.nii", i16be)
    f32 = nifti_header((2, 2, 2), 16, 32, (1.5, 1.5, 1.5), sform=True) + struct.pack("<8f", *range(8))
    put("nifti", "f32_sform.nii.gz", gz(f32))
    f64 = nifti_header((2, 1, 1), 64, 64, (1, 1, 1), vox_offset=368.0) + b"\0" * 16 + struct.pack("<2d", 0.5, 1.5)
    put("nifti", "f64_offset.nii", f64)
    u16 = nifti_header((2, 2, 1), 512, 16, (1, 1, 1)) + struct.pack("<4H", 0, 1000, 40000, 65535)
    put("nifti", "u16.nii", u16)


# ---------------------------------------------------------------- raw (see fuzz_raw.cpp)
def raw_input(nx, ny, nz, vtype, big, header_bytes, sp, payload):
    return struct.pack("<3IBBH3B", nx, ny, nz, vtype, big, header_bytes, *sp) + payload


def raw():
    put("raw", "u8_2x2x2", raw_input(2, 2, 2, 0, 0, 0, (0, 0, 0), ramp(8)))
    put("raw", "u16_big_header", raw_input(3, 2, 1, 2, 1, 4, (1, 1, 2), b"HDR!" + ramp(6, 2)))
    put("raw", "f32_le", raw_input(2, 1, 2, 6, 0, 0, (2, 2, 2), struct.pack("<4f", 0, 1.5, -2, 3)))
    put("raw", "f64_big", raw_input(1, 1, 2, 7, 1, 0, (0, 1, 2), struct.pack(">2d", 1e10, -1e-10)))
    put("raw", "i32_short", raw_input(2, 2, 2, 5, 0, 0, (0, 0, 0), ramp(7, 4)))


# ---------------------------------------------------------------- slice stacks (see fuzz_slice_stack.cpp)
def stack_input(nx, ny, first, last, vtype, big, header_bytes, pattern, count, payload, text=b""):
    head = struct.pack("<HHhhBBBBBB", nx, ny, first, last, vtype, big, header_bytes, pattern, count, len(text))
    return head + text + payload


def slice_stack():
    put("slice_stack", "u8_pattern_s_1_to_3", stack_input(2, 2, 1, 3, 0, 0, 0, 0, 3, ramp(12)))
    put("slice_stack", "u16_big_MRbrain_like", stack_input(4, 2, 1, 4, 2, 1, 0, 2, 4, ramp(32, 2)))
    put("slice_stack", "i16_header_padded", stack_input(2, 1, 0, 1, 3, 0, 2, 1, 2, b"hh" + ramp(2, 2) + b"hh" + ramp(2, 2)))
    put("slice_stack", "f32_signed_names", stack_input(1, 1, -1, 1, 6, 0, 0, 3, 3, struct.pack("<3f", 1, 2, 3)))
    put("slice_stack", "missing_slice", stack_input(2, 2, 1, 4, 0, 0, 0, 0, 3, ramp(12)))
    put("slice_stack", "fuzzed_pattern", stack_input(2, 2, 1, 2, 0, 0, 0, 9, 0, b"", b"img%%_%05.3d.raw"))


# ---------------------------------------------------------------- PLY
def ply():
    tri_v = [(0, 0, 0, 0, 0, 1), (1, 0, 0, 0, 0, 1), (0, 1, 0, 0, 0, 1)]
    def header(fmt, nv, nf, extra=""):
        s = "ply\nformat %s 1.0\ncomment generator isokit\nelement vertex %d\n" % (fmt, nv)
        s += "property float x\nproperty float y\nproperty float z\n"
        s += "property float nx\nproperty float ny\nproperty float nz\n" + extra
        if nf is not None:
            s += "element face %d\nproperty list uchar uint vertex_indices\n" % nf
        return s + "end_header\n"
    put("ply", "ascii_triangle.ply", header("ascii", 3, 1) + "".join(
        " ".join(str(x) for x in v) + "\n" for v in tri_v) + "3 0 1 2\n")
    le = header("binary_little_endian", 3, 1).encode() + b"".join(struct.pack("<6f", *v) for v in tri_v) + \
        struct.pack("<B3I", 3, 0, 1, 2)
    put("ply", "binary_le_triangle.ply", le)
    quad_v = tri_v + [(1, 1, 0, 0, 0, 1)]
    be = header("binary_big_endian", 4, 1).encode() + b"".join(struct.pack(">6f", *v) for v in quad_v) + \
        struct.pack(">B4I", 4, 0, 1, 3, 2)
    put("ply", "binary_be_quad.ply", be)
    put("ply", "points.ply", header("binary_little_endian", 2, None).encode() +
        b"".join(struct.pack("<6f", *v) for v in tri_v[:2]))
    # other property types, an extra element and an extra vertex property
    s = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
         "property uchar red\nelement face 1\nproperty list int int vertex_indices\n"
         "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
         "0 0 0 255\n1 0 0 0\n0 0 1 7\n3 2 1 0\n0 1\n")
    put("ply", "ascii_doubles_no_normals.ply", s)


# ---------------------------------------------------------------- glTF
def gltf_doc(buffer_uri, blen, points=False):
    positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    normals = struct.pack("<9f", *([0, 0, 1] * 3))
    indices = struct.pack("<3H", 0, 1, 2) + b"\0\0"
    doc = {
        "asset": {"version": "2.0", "generator": "isokit seed"},
        "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.5, 0, 0, 1]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "mode": 0 if points else 4}]}],
        "buffers": [{"byteLength": blen}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 72, "byteLength": 6}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}],
    }
    if not points:
        doc["meshes"][0]["primitives"][0]["indices"] = 2
    if buffer_uri is not None:
        doc["buffers"][0]["uri"] = buffer_uri
    return doc, positions + normals + indices


def gltf():
    doc, blob = gltf_doc(None, 80)
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(blob).decode()
    put("gltf", "triangle_embedded.gltf", json.dumps(doc, separators=(",", ":")))
    doc, blob = gltf_doc(None, 80, points=True)
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(blob).decode()
    put("gltf", "points_embedded.gltf", json.dumps(doc, separators=(",", ":")))
    doc, _ = gltf_doc("data.raw", 4096)
    put("gltf", "external_buffer.gltf", json.dumps(doc, separators=(",", ":")))
    doc, blob = gltf_doc(None, 80)
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    total = 12 + 8 + len(js) + 8 + len(blob)
    glb = struct.pack("<4sII", b"glTF", 2, total) + struct.pack("<I4s", len(js), b"JSON") + js + \
        struct.pack("<I4s", len(blob), b"BIN\0") + blob
    put("gltf", "triangle.glb", glb)


# ---------------------------------------------------------------- text parsers
def texts():
    for i, s in enumerate(["sample:sphere", "sample:torus:16x16x8", "sample:marschner-lobb:9x9x9:u8",
                           "sample:sphere:8x8x8:f64", "sample:torus:32x32x16:i16", "sample:sphere::u16",
                           "u8", "f32"]):
        put("volume_spec", "spec%d" % i, s)
    for i, s in enumerate(["central", "goss", "goss:4", "goss:4:9", "goss:0:3", "goss:16:257", "sobel",
                           "zucker-hummel", "farid5", "farid7", "goss:2.5:5"]):
        put("filter_name", "filter%d" % i, s)


if __name__ == "__main__":
    nrrd()
    metaimage()
    nifti()
    raw()
    slice_stack()
    ply()
    gltf()
    texts()
