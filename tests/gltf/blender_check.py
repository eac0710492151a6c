# Imports an Anthesis .glb into Blender (headless) and checks it as Blender sees it: one
# object per organ, the growth as a shape-key animation, and at each named keyframe every
# petal's vertices where the state file of that frame puts its surface.
#
#   blender -b --factory-startup -P tests/gltf/blender_check.py -- FILE.glb \
#       [K=STATE.json ...] [--organs NAME,NAME,...] [--render OUT.png]
#
# K is a keyframe's index in the file; STATE.json the state file (anthesis-render --state)
# of the frame it holds. With --render, the last keyframe is rendered with Cycles through
# the file's own camera (README's picture). Prints "ANTHESIS ..." lines; exits 1 on a failed
# check.
import bpy, sys, json, math

argv = sys.argv[sys.argv.index("--") + 1:]
glb = argv[0]
checks, organs, render_path = [], [], None
i = 1
while i < len(argv):
    if argv[i] == "--organs":
        organs = [o for o in argv[i + 1].split(",") if o]
        i += 2
    elif argv[i] == "--render":
        render_path = argv[i + 1]
        i += 2
    else:
        k, state = argv[i].split("=", 1)
        checks.append((int(k), state))
        i += 1

# Debian 12's Blender 3.4 glTF importer still writes numpy's np.bool, which its numpy 1.24
# dropped (README: importing in Blender); the alias it meant.
import numpy
if not hasattr(numpy, "bool") or numpy.bool is not bool:
    try:
        numpy.bool
    except AttributeError:
        numpy.bool = bool

failures = []
def fail(message):
    print("ANTHESIS FAIL:", message)
    failures.append(message)

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb)
scene = bpy.context.scene
meshes = {o.name: o for o in scene.objects if o.type == "MESH"}
print("ANTHESIS objects:", len(meshes), " ".join(sorted(meshes)))
for name in organs:
    if name not in meshes:
        fail("no object named %s" % name)

# The growth: every petal's shape keys keyed over the keyframes.
petals = sorted((o for n, o in meshes.items() if n.startswith("petal_") or "_petal_" in n),
                key=lambda o: o.name)
if not petals:
    fail("no petal objects")
keyframe_frames = None
for o in petals:
    keys = o.data.shape_keys
    action = keys.animation_data.action if keys and keys.animation_data else None
    if action is None or not action.fcurves:
        fail("%s has no shape-key animation" % o.name)
        continue
    frames = sorted({p.co[0] for c in action.fcurves for p in c.keyframe_points})
    if keyframe_frames is None:
        keyframe_frames = frames
print("ANTHESIS keyframes:", len(keyframe_frames or []),
      "frames %s..%s" % ((keyframe_frames or [0])[0], (keyframe_frames or [0])[-1]))

def bezier(points, s, t):
    def b(u):
        v = 1.0 - u
        return (v * v * v, 3 * u * v * v, 3 * u * u * v, u * u * u)
    bs, bt = b(s), b(t)
    out = [0.0, 0.0, 0.0]
    for i in range(4):
        for j in range(4):
            w = bs[i] * bt[j]
            p = points[i * 4 + j]
            for c in range(3):
                out[c] += w * p[c]
    return out

for k, state_path in checks:
    state = json.load(open(state_path))
    if keyframe_frames is None or k >= len(keyframe_frames):
        fail("keyframe %d is not in the file" % k)
        continue
    at = keyframe_frames[k]
    scene.frame_set(int(math.floor(at)), subframe=at - math.floor(at))
    depsgraph = bpy.context.evaluated_depsgraph_get()
    lo, hi = [1e9] * 3, [-1e9] * 3
    for p in state["petals"]:
        for q in p["control_points"]:
            for c in range(3):
                lo[c], hi[c] = min(lo[c], q[c]), max(hi[c], q[c])
    size = max(h - l for h, l in zip(hi, lo))
    by_index = {p["index"]: p for p in state["petals"]}
    worst, compared = 0.0, 0
    for o in petals:
        index = int(o.name.rsplit("_", 1)[1])
        if index not in by_index:
            fail("%s: no petal %d in %s" % (o.name, index, state_path))
            continue
        points = by_index[index]["control_points"]
        ev = o.evaluated_get(depsgraph)
        mesh = ev.to_mesh()
        uv = mesh.uv_layers.active.data
        for loop in mesh.loops:
            t, s = uv[loop.index].uv[0], 1.0 - uv[loop.index].uv[1]
            w = ev.matrix_world @ mesh.vertices[loop.vertex_index].co
            expect = bezier(points, s, t)
            # Blender's metres, +z up: the flower's centimetres.
            worst = max(worst, max(abs(100.0 * w[c] - expect[c]) for c in range(3)))
            compared += 1
        ev.to_mesh_clear()
    print("ANTHESIS keyframe %d (Blender frame %g): %d petal vertices, largest error %.3g cm "
          "= %.3g of the flower's size %.3g cm" % (k, at, compared, worst, worst / size, size))
    if not compared or worst > 1e-4 * size:
        fail("keyframe %d: petal vertices %.3g of the flower's size from the state file's surface"
             % (k, worst / size))

if render_path and not failures:
    cams = [o for o in scene.objects if o.type == "CAMERA"]
    if cams:
        scene.camera = cams[0]
    if keyframe_frames:
        scene.frame_set(int(keyframe_frames[-1]))
    sun_data = bpy.data.lights.new("sun", "SUN")
    sun_data.energy = 4.0
    sun_data.angle = 0.1
    sun = bpy.data.objects.new("sun", sun_data)
    scene.collection.objects.link(sun)
    sun.rotation_euler = (0.75, 0.15, 2.2)
    world = bpy.data.worlds.new("sky")
    scene.world = world
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs[0].default_value = (0.55, 0.68, 0.85, 1)
    world.node_tree.nodes["Background"].inputs[1].default_value = 0.8
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 32
    scene.cycles.device = "CPU"
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 640, 480
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Filmic"
    scene.render.filepath = render_path
    bpy.ops.render.render(write_still=True)
    print("ANTHESIS rendered", render_path)

print("ANTHESIS", "FAILED" if failures else "OK")
sys.exit(1 if failures else 0)
