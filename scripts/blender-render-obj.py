# Imports an Anthesis OBJ into Blender (headless) and renders it with Cycles: the check
# that the OBJ loads in Blender, and the picture in README. Not part of the test suite
# (Blender is large); run: blender -b --python scripts/blender-render-obj.py -- in.obj out.png
import bpy, sys, mathutils
argv = sys.argv[sys.argv.index("--") + 1:]
obj_path, out_path = argv[0], argv[1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.obj(filepath=obj_path, axis_forward='Y', axis_up='Z', split_mode='ON', use_groups_as_vgroups=False)
meshes = [o for o in bpy.context.scene.objects if o.type == 'MESH']
print("ANTHESIS objects:", sorted(o.name for o in meshes))
print("ANTHESIS vertices:", sum(len(o.data.vertices) for o in meshes),
      "faces:", sum(len(o.data.polygons) for o in meshes))
lo = mathutils.Vector((1e9, 1e9, 1e9)); hi = -lo
for o in meshes:
    for v in o.data.vertices:
        w = o.matrix_world @ v.co
        lo = mathutils.Vector(map(min, lo, w)); hi = mathutils.Vector(map(max, hi, w))
centre = (lo + hi) / 2
size = (hi - lo).length
petal = bpy.data.materials.new("petal"); petal.use_nodes = True
petal.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.85, 0.35, 0.45, 1)
seed = bpy.data.materials.new("seed"); seed.use_nodes = True
seed.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.35, 0.18, 0.02, 1)
for o in meshes:
    o.data.materials.clear()
    o.data.materials.append(seed if o.name.startswith("seeds") else petal)
target = bpy.data.objects.new("target", None); bpy.context.scene.collection.objects.link(target)
target.location = centre
cam_data = bpy.data.cameras.new("cam"); cam = bpy.data.objects.new("cam", cam_data)
bpy.context.scene.collection.objects.link(cam)
cam.location = centre + mathutils.Vector((0.55, 0.8, 0.65)) * size * 1.1
c = cam.constraints.new('TRACK_TO'); c.target = target; c.track_axis = 'TRACK_NEGATIVE_Z'; c.up_axis = 'UP_Y'
bpy.context.scene.camera = cam
sun_data = bpy.data.lights.new("sun", 'SUN'); sun_data.energy = 4
sun = bpy.data.objects.new("sun", sun_data); bpy.context.scene.collection.objects.link(sun)
sun.rotation_euler = (0.6, 0.2, 0.8)
world = bpy.data.worlds.new("w"); bpy.context.scene.world = world
world.use_nodes = True; world.node_tree.nodes["Background"].inputs[0].default_value = (0.02, 0.022, 0.03, 1)
s = bpy.context.scene
s.render.engine = 'CYCLES'; s.cycles.samples = 24; s.cycles.device = 'CPU'; s.cycles.use_denoising = False
s.render.resolution_x = 480; s.render.resolution_y = 360; s.render.resolution_percentage = 100
s.render.filepath = out_path
bpy.ops.render.render(write_still=True)
