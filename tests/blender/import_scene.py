# Blender imports isokit's head-like scene (export_fixtures' head.glb / head.gltf) upright and at
# its real size: Blender's glTF importer turns glTF's +Y up into Blender's +Z up, so the head's
# superior (+z) axis must be Blender's +Z, its anterior (-y, the nose) Blender's -Y (the front
# view), and the bounds the world bounds in metres.
# Usage: blender -b --factory-startup --python-exit-code 1 --python import_scene.py -- FIXTURE_DIR
import json
import os
import struct
import sys

import numpy

numpy.bool = bool  # Debian's Blender 3.4 glTF importer still uses the removed alias
import bpy  # noqa: E402

fixtures = sys.argv[sys.argv.index("--") + 1]
manifest = {e["file"]: e for e in json.load(open(os.path.join(fixtures, "manifest.json")))}
failed = 0
for name in ("head.glb", "head.gltf"):
    entry = manifest[name]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=os.path.join(fixtures, name))
    meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    pts = numpy.array([tuple(o.matrix_world @ v.co) for o in meshes for v in o.data.vertices])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    # What isokit wrote: world millimetres (LPS), in node order; Blender should show x, y, z in metres.
    n = entry["written_vertices"]
    raw = open(os.path.join(fixtures, entry["expected"]), "rb").read()
    world = numpy.array(struct.unpack("<%df" % (3 * n), raw[: 12 * n])).reshape(n, 3)
    m = numpy.array(entry["root"]).reshape(4, 4).T  # column-major
    gltf = world @ m[:3, :3].T + m[:3, 3]
    blender = numpy.stack([gltf[:, 0], -gltf[:, 2], gltf[:, 1]], axis=1)
    problems = []
    if len(pts) != n:
        problems.append("%d vertices, expected %d" % (len(pts), n))
    if sorted(o.data.name for o in meshes) != ["shell", "skin"]:
        problems.append("meshes %s, expected shell and skin" % sorted(o.data.name for o in meshes))
    if not numpy.allclose(lo, blender.min(axis=0), atol=1e-6) or not numpy.allclose(hi, blender.max(axis=0), atol=1e-6):
        problems.append("bounds %s..%s, expected %s..%s" % (lo, hi, blender.min(axis=0), blender.max(axis=0)))
    # Upright at real size: Blender Z is the head's superior axis, in metres.
    wlo, whi = world.min(axis=0), world.max(axis=0)
    if abs((hi[2] - lo[2]) - 0.001 * (whi[2] - wlo[2])) > 1e-6 or abs(hi[2] - 0.001 * whi[2]) > 1e-6:
        problems.append("height %.6f m, expected %.6f m" % (hi[2] - lo[2], 0.001 * (whi[2] - wlo[2])))
    # The nose (the most anterior vertex, world -y) faces Blender's front view (-Y).
    nose = pts[numpy.argmin(pts[:, 1])]
    if abs(nose[0]) > 0.01 or abs(nose[2]) > 0.02 or nose[1] > -0.09:
        problems.append("most anterior point %s is not the nose at (0, -0.1, 0)" % nose)
    print("%s %s: %d vertices, bounds %s .. %s m" % ("FAIL" if problems else "ok  ", name, len(pts), lo.round(4), hi.round(4)))
    for p in problems:
        print("       " + p)
    failed += bool(problems)
sys.exit(1 if failed else 0)
