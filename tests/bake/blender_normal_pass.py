# Blender as a real client of normal-mapped glTF: imports the fine mesh (isokit extract), the coarse
# mesh with its normal map (isokit bake), the same with the map disconnected inside Blender's
# material (the coarse mesh's own normals), and with the map's green channel flipped there; renders Cycles' Normal pass (the per-pixel shading normal after the
# normal map, world space) of each under one camera through a compositor File Output node as 32-bit
# EXR, and measures the per-pixel angle to the fine mesh's pass over pixels fully covered by both.
# Blender recomputes MikkTSpace tangents itself (it ignores TANGENT), so this checks that the map
# was baked in the frame every MikkTSpace client builds.
#
# Usage: blender -b --factory-startup -noaudio --python blender_normal_pass.py -- DIR [SIZE]
#   DIR holds fine.glb and coarse_map.glb. Prints one JSON object and exits 1 unless
#   coarse + map at least halves the mean angle of coarse without map and flipped green is worse.
import json
import math
import os
import sys
import tempfile

import numpy

numpy.bool = bool  # Debian's Blender 3.4 glTF importer uses numpy.bool, removed in numpy 1.24
import bpy  # noqa: E402
from mathutils import Vector  # noqa: E402

args = sys.argv[sys.argv.index('--') + 1:] if '--' in sys.argv else []
if not args:
    print('usage: blender -b --python blender_normal_pass.py -- DIR [SIZE]', file=sys.stderr)
    sys.exit(2)
folder = args[0]
size = int(args[1]) if len(args) > 1 else 256
work = tempfile.mkdtemp(prefix='isokit-blender-')


def load(name):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=os.path.join(folder, name))
    return [o for o in bpy.context.scene.objects if o.type == 'MESH']


def bounds(objects):
    corners = [o.matrix_world @ Vector(c) for o in objects for c in o.bound_box]
    lo = Vector([min(c[i] for c in corners) for i in range(3)])
    hi = Vector([max(c[i] for c in corners) for i in range(3)])
    return (lo + hi) / 2, (hi - lo).length / 2


def normal_map_nodes(objects):
    nodes = [n for o in objects for slot in o.material_slots for n in slot.material.node_tree.nodes
             if n.type == 'NORMAL_MAP']
    if not nodes:
        print('coarse_map.glb: Blender made no Normal Map node from the material', file=sys.stderr)
        os._exit(1)
    return nodes


def drop_map(objects):
    for normal_map in normal_map_nodes(objects):
        tree = normal_map.id_data
        for link in list(normal_map.outputs['Normal'].links):
            tree.links.remove(link)


def flip_green(objects):
    for o in objects:
        for slot in o.material_slots:
            tree = slot.material.node_tree
            normal_map = next(n for n in tree.nodes if n.type == 'NORMAL_MAP')
            link = normal_map.inputs['Color'].links[0]
            source = link.from_socket
            tree.links.remove(link)
            split = tree.nodes.new('ShaderNodeSeparateColor')
            invert = tree.nodes.new('ShaderNodeMath')
            invert.operation = 'SUBTRACT'
            invert.inputs[0].default_value = 1.0
            join = tree.nodes.new('ShaderNodeCombineColor')
            tree.links.new(source, split.inputs['Color'])
            tree.links.new(split.outputs['Green'], invert.inputs[1])
            tree.links.new(split.outputs['Red'], join.inputs['Red'])
            tree.links.new(invert.outputs['Value'], join.inputs['Green'])
            tree.links.new(split.outputs['Blue'], join.inputs['Blue'])
            tree.links.new(join.outputs['Color'], normal_map.inputs['Color'])


def render_normals(label, centre, radius):
    scene = bpy.context.scene
    camera = bpy.data.objects.new('camera', bpy.data.cameras.new('camera'))
    scene.collection.objects.link(camera)
    scene.camera = camera
    camera.data.angle = math.radians(40)
    azimuth, elevation = math.radians(30), math.radians(35)
    direction = Vector((math.cos(elevation) * math.cos(azimuth), math.cos(elevation) * math.sin(azimuth),
                        math.sin(elevation)))
    camera.location = centre + direction * (radius / math.sin(camera.data.angle / 2))
    camera.rotation_euler = (-direction).to_track_quat('-Z', 'Y').to_euler()
    camera.data.clip_end = 10 * radius + 100
    scene.render.engine = 'CYCLES'
    scene.cycles.device = 'CPU'
    # One ray through each pixel's centre (a box filter of 1/100 pixel): the passes compare the
    # same points of the image, free of sampling noise, which on the torus's waves (a period of
    # about two voxels) would otherwise dominate.
    scene.cycles.samples = 1
    scene.cycles.pixel_filter_type = 'BOX'
    scene.cycles.filter_width = 0.01
    scene.cycles.seed = 1
    scene.cycles.use_denoising = False
    scene.render.film_transparent = True
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.threads_mode = 'FIXED'
    scene.render.threads = 2
    scene.view_layers[0].use_pass_normal = True
    scene.use_nodes = True
    tree = scene.node_tree
    tree.nodes.clear()
    layers = tree.nodes.new('CompositorNodeRLayers')
    out = tree.nodes.new('CompositorNodeOutputFile')
    out.base_path = work
    out.format.file_format = 'OPEN_EXR'
    out.format.color_depth = '32'
    out.file_slots[0].path = label + '_normal'
    out.file_slots.new(label + '_alpha')
    tree.links.new(layers.outputs['Normal'], out.inputs[0])
    tree.links.new(layers.outputs['Alpha'], out.inputs[1])
    scene.frame_set(1)
    bpy.ops.render.render(write_still=False)

    def read(slot):
        image = bpy.data.images.load(os.path.join(work, f'{slot}0001.exr'))
        pixels = numpy.array(image.pixels[:], dtype=numpy.float64).reshape(size, size, 4)
        bpy.data.images.remove(image)
        return pixels

    return read(label + '_normal')[:, :, :3], read(label + '_alpha')[:, :, 0]


objects = load('fine.glb')
centre, radius = bounds(objects)
passes = {'fine': render_normals('fine', centre, radius)}
drop_map(load('coarse_map.glb'))
passes['coarse'] = render_normals('coarse', centre, radius)
load('coarse_map.glb')
passes['coarse_map'] = render_normals('coarse_map', centre, radius)
flip_green(load('coarse_map.glb'))
passes['coarse_map_flipped_green'] = render_normals('coarse_map_flipped_green', centre, radius)

fine_n, fine_a = passes['fine']
result = {'size': size}
for name in ('coarse', 'coarse_map', 'coarse_map_flipped_green'):
    n, a = passes[name]
    mask = (fine_a > 0.999) & (a > 0.999)
    u = fine_n[mask] / numpy.linalg.norm(fine_n[mask], axis=1, keepdims=True)
    v = n[mask] / numpy.linalg.norm(n[mask], axis=1, keepdims=True)
    angle = numpy.degrees(numpy.arccos(numpy.clip(numpy.sum(u * v, axis=1), -1, 1)))
    result[name] = {'pixels': int(mask.sum()), 'mean': float(angle.mean()), 'p95': float(numpy.percentile(angle, 95))}
ok = (result['coarse']['pixels'] > size * size / 20 and
      result['coarse_map']['mean'] <= 0.5 * result['coarse']['mean'] and
      result['coarse_map_flipped_green']['mean'] > result['coarse_map']['mean'])
result['ok'] = bool(ok)
print('ISOKIT_RESULT ' + json.dumps(result))
sys.stdout.flush()
os._exit(0 if ok else 1)
