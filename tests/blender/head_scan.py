# Blender imports `isokit extract` of a real MR head scan (samples/data/MRbrain_lps.nhdr, LPS, mm)
# upright and at its real size. Blender's glTF importer turns glTF's +Y up into Blender's +Z and
# glTF's +Z (the asset's front) into Blender's -Y, so the head must stand on Blender's +Z with its
# face to -Y (the front view), in metres. The bounds must be those the file itself declares
# (accessor min/max through the node matrices), which three.js is held to as well (head_scan.mjs).
# Usage: blender -b --factory-startup --python-exit-code 1 --python head_scan.py -- HEAD.glb
import json
import struct
import sys

import numpy

numpy.bool = bool  # Debian's Blender 3.4 glTF importer still uses the removed alias
import bpy  # noqa: E402


def declared_bounds(path):
    """World bounds in glTF axes from the GLB's JSON alone: each POSITION accessor's min/max box
    through the node matrices down to its mesh."""
    data = open(path, "rb").read()
    (length,) = struct.unpack_from("<I", data, 12)
    doc = json.loads(data[20 : 20 + length])
    lo, hi = numpy.full(3, numpy.inf), numpy.full(3, -numpy.inf)

    def visit(index, parent):
        node = doc["nodes"][index]
        m = parent @ numpy.array(node.get("matrix", numpy.eye(4).T.ravel())).reshape(4, 4).T
        if "mesh" in node:
            for prim in doc["meshes"][node["mesh"]]["primitives"]:
                acc = doc["accessors"][prim["attributes"]["POSITION"]]
                for corner in range(8):
                    p = [acc["max"][a] if corner >> a & 1 else acc["min"][a] for a in range(3)]
                    q = m[:3, :3] @ numpy.array(p) + m[:3, 3]
                    lo[:], hi[:] = numpy.minimum(lo, q), numpy.maximum(hi, q)
        for child in node.get("children", []):
            visit(child, m)

    for root in doc["scenes"][doc.get("scene", 0)]["nodes"]:
        visit(root, numpy.eye(4))
    return lo, hi


path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
pts = numpy.array([tuple(o.matrix_world @ v.co) for o in meshes for v in o.data.vertices])
lo, hi = pts.min(axis=0), pts.max(axis=0)
size = hi - lo
problems = []

# The bounds the file declares, in Blender's axes (x, -z, y of glTF).
glo, ghi = declared_bounds(path)
want_lo = numpy.array([glo[0], -ghi[2], glo[1]])
want_hi = numpy.array([ghi[0], -glo[2], ghi[1]])
if not numpy.allclose(lo, want_lo, atol=1e-6) or not numpy.allclose(hi, want_hi, atol=1e-6):
    problems.append("bounds %s .. %s m, the file declares %s .. %s" % (lo, hi, want_lo, want_hi))

# Real size in metres: a head and neck about 0.2 m tall and 0.19 m from the nose to the back; ear to
# ear it fills the 0.218 m of the 109 slices (the ears touch the first and last ones).
for axis, name, low, high in ((2, "height", 0.17, 0.26), (1, "depth", 0.16, 0.24), (0, "width", 0.14, 0.22)):
    if not low <= size[axis] <= high:
        problems.append("%s %.4f m, expected %.2f..%.2f m" % (name, size[axis], low, high))

# Upright, facing -Y. The most anterior point is the tip of the nose: on the midline, in the upper
# half of the height, and a narrow feature (within 1 cm behind it the surface is under 5 cm wide;
# the back of a head there would be a cap about 8 cm across).
mid_x = 0.5 * (lo[0] + hi[0])
nose = pts[numpy.argmin(pts[:, 1])]
tip = pts[pts[:, 1] < lo[1] + 0.01]
nose_height = (nose[2] - lo[2]) / size[2]
if abs(nose[0] - mid_x) > 0.02 or not 0.45 <= nose_height <= 0.85:
    problems.append("most anterior point %s is not a nose (height fraction %.2f)" % (nose, nose_height))
if numpy.ptp(tip[:, 0]) > 0.05:
    problems.append("the most anterior 1 cm is %.3f m wide: the face does not point to -Y" % numpy.ptp(tip[:, 0]))
# The highest point is the top of the head: on the midline, between the face and the back.
top = pts[numpy.argmax(pts[:, 2])]
top_depth = (top[1] - lo[1]) / size[1]
if abs(top[0] - mid_x) > 0.03 or not 0.25 <= top_depth <= 0.8:
    problems.append("highest point %s is not the top of the head (depth fraction %.2f)" % (top, top_depth))

print("%s %s: %d vertices, bounds %s .. %s m, nose %s, top %s"
      % ("FAIL" if problems else "ok  ", path, len(pts), lo.round(4), hi.round(4), nose.round(4), top.round(4)))
for p in problems:
    print("       " + p)
sys.exit(1 if problems else 0)
