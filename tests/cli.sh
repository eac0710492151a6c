#!/usr/bin/env bash
# Command-line behaviour of both executables: outputs, exit codes, one-line errors.
set -u
bin=$1
presets=$(cd "$(dirname "$0")/../assets/presets" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/support/check.sh"

"$bin/anthesis-render" --png "$tmp/petal.png" --size 200x150 --obj "$tmp/petal.obj" \
    --state "$tmp/state.json"
check "render exits 0" test $? -eq 0
check "PNG written" test -s "$tmp/petal.png"
check "PNG signature" bash -c "head -c 8 '$tmp/petal.png' | od -An -tx1 | grep -q '89 50 4e 47 0d 0a 1a 0a'"
check "OBJ has groups" grep -q "^g petal_0" "$tmp/petal.obj"
check "state has petals" grep -q '"control_points"' "$tmp/state.json"

err=$("$bin/anthesis-render" --png "$tmp/bad.png" --set render.tessellation=0 2>&1 >/dev/null)
rc=$?
check "bad --set exits 2" test $rc -eq 2
check "bad --set names the key" grep -q "'render.tessellation': expected an integer in 1..512" <<<"$err"
check "bad --set writes nothing" test ! -e "$tmp/bad.png"
check "one line" test "$(wc -l <<<"$err")" -eq 1

printf '{"version": 1, "petals": {"control_points": [[0,0' >"$tmp/cut.json"
err=$("$bin/anthesis-render" --preset "$tmp/cut.json" --png "$tmp/x.png" 2>&1)
check "truncated preset exits 2" test $? -eq 2
check "truncated preset named" grep -q "cut.json: not valid JSON" <<<"$err"

err=$("$bin/anthesis-render" --png "$tmp/x.png" --size 20000x10 2>&1)
check "bad size exits 2" test $? -eq 2
check "bad size message" grep -q "expected WxH" <<<"$err"

err=$("$bin/anthesis-render" --png "$tmp/missing-dir/x.png" 2>&1)
check "unwritable output exits 2" test $? -eq 2
check "unwritable output named" grep -q "missing-dir/x.png: cannot write" <<<"$err"

err=$("$bin/anthesis-render" 2>&1)
check "no output exits 2" test $? -eq 2
check "no output says what to give" grep -q "nothing to write" <<<"$err"

mkdir -p "$tmp/config"
err=$(env -u DISPLAY -u WAYLAND_DISPLAY XDG_CONFIG_HOME="$tmp/config" "$bin/anthesis" 2>&1)
rc=$?
check "app without display exits 2" test $rc -eq 2
check "app without display says so" grep -q "^anthesis: no display to open a window on (" <<<"$err"
check "app without display names anthesis-render" grep -q "anthesis-render" <<<"$err"
check "app without display: one line" test "$(wc -l <<<"$err")" -eq 1
check "app without display saves no layout" test ! -e "$tmp/config/anthesis/imgui.ini"
# A display that is set but not there: the same.
err=$(env -u WAYLAND_DISPLAY DISPLAY=:77 XDG_CONFIG_HOME="$tmp/config" "$bin/anthesis" 2>&1)
rc=$?
check "app with a display not there exits 2" test $rc -eq 2
check "app with a display not there says so" grep -q "^anthesis: no display to open a window on (" <<<"$err"
check "app with a display not there: one line" test "$(wc -l <<<"$err")" -eq 1

mkdir -p "$tmp/seq"
"$bin/anthesis-render" --frames 3:7 --png "$tmp/seq/f_%03d.png" --state "$tmp/seq/s_%03d.json" --size 64x48
check "sequence exits 0" test $? -eq 0
check "five PNG frames" test "$(ls "$tmp/seq"/f_*.png | wc -l)" -eq 5
check "frames numbered by the pattern" test -s "$tmp/seq/f_007.png" -a -s "$tmp/seq/s_003.json"
check "state has seeds and progress" grep -q '"progress"' "$tmp/seq/s_005.json"
check "state has the frame number" grep -q '"frame": 5' "$tmp/seq/s_005.json"

err=$("$bin/anthesis-render" --frames 0:9 --png "$tmp/one.png" 2>&1)
check "sequence without a frame number exits 2" test $? -eq 2
check "sequence without a frame number says so" grep -q "several frames need a frame number" <<<"$err"
check "nothing written for a bad pattern" test ! -e "$tmp/one.png"

err=$("$bin/anthesis-render" --frame 240 --png "$tmp/late.png" 2>&1)
check "frame past the end exits 2" test $? -eq 2
check "frame past the end names the last frame" grep -q "last frame 239" <<<"$err"

err=$("$bin/anthesis-render" --frames 9:3 --png "$tmp/x%d.png" 2>&1)
check "reversed range exits 2" test $? -eq 2

err=$("$bin/anthesis-render" --state "$tmp/s.json" --set petals.shape=round 2>&1)
check "unknown shape exits 2" test $? -eq 2
check "unknown shape lists the shapes" grep -q "one of user, ovate, lanceolate" <<<"$err"

"$bin/anthesis-render" --state "$tmp/s13.json" --set petals.count=13 --seed 7
check "13 petals" test "$(grep -c '"base_angle_deg"' "$tmp/s13.json")" -eq 13

"$bin/anthesis-render" --frames 0:239 --gif "$tmp/grow.gif" --size 80x60
check "GIF exits 0" test $? -eq 0
check "GIF signature" bash -c "head -c 6 '$tmp/grow.gif' | grep -q GIF89a"
err=$("$bin/anthesis-render" --frames 0:9 --gif "$tmp/no-dir/grow.gif" 2>&1)
check "unwritable GIF exits 2" test $? -eq 2
check "unwritable GIF named" grep -q "no-dir/grow.gif: cannot write" <<<"$err"

"$bin/anthesis-render" --frames 10:12 --pov "$tmp/seq/f_%02d.pov" --size 64x48
check "POV exits 0" test $? -eq 0
check "one POV scene per frame" test -s "$tmp/seq/f_10.pov" -a -s "$tmp/seq/f_12.pov"
check "POV uses bicubic_patch" test "$(grep -c bicubic_patch "$tmp/seq/f_11.pov")" -eq 5

# Ctrl+C (SIGINT) to a background run once its temporary file $1.tmp-* is being written;
# sets rc to its exit status.
interrupt_once_writing() { # file, anthesis-render's options...
    local file=$1
    shift
    "$bin/anthesis-render" "$@" &
    local pid=$!
    for i in $(seq 1 200); do
        ls "$file".tmp-* >/dev/null 2>&1 && break
        sleep 0.05
    done
    kill -INT $pid
    wait $pid
    rc=$?
}
interrupt_once_writing "$tmp/cancel.gif" --frames 0:239 --gif "$tmp/cancel.gif" --size 640x480 \
    2>"$tmp/cancel.err"
check "Ctrl+C cancels with status 130" test $rc -eq 130
check "a cancelled GIF leaves no file" bash -c "! ls '$tmp'/cancel.gif* >/dev/null 2>&1"
check "the cancel is reported" grep -q "cancelled at frame" "$tmp/cancel.err"

# The growth as one glTF file: refusals name the option, nothing half-written is left.
err=$("$bin/anthesis-render" --gltf "$tmp/g.gltf" 2>&1)
check "--gltf needs .glb: exits 2" test $? -eq 2
check "--gltf needs .glb: says so" grep -q "ending in .glb" <<<"$err"
err=$("$bin/anthesis-render" --gltf "$tmp/g.glb" --gltf-step 0 2>&1)
check "--gltf-step 0 exits 2" test $? -eq 2
check "--gltf-step 0 named" grep -q "^anthesis-render: --gltf-step 0: expected a whole number" <<<"$err"
err=$("$bin/anthesis-render" --png "$tmp/p.png" --gltf-step 2 2>&1)
check "--gltf-step without --gltf exits 2" test $? -eq 2
err=$("$bin/anthesis-render" --gltf "$tmp/g.glb" --frames 0:300 2>&1)
check "--gltf past the end exits 2" test $? -eq 2
check "--gltf past the end names --frames" grep -q "\-\-frames 0:300: frame 300 is past the animation's last frame 239" <<<"$err"
err=$("$bin/anthesis-render" --gltf "$tmp/no-dir/g.glb" --frames 0:4 2>&1)
check "unwritable glTF exits 2" test $? -eq 2
check "unwritable glTF named" grep -q "no-dir/g.glb: cannot write" <<<"$err"
check "no glTF written for a bad run" test ! -e "$tmp/g.glb"
err=$("$bin/anthesis-render" --gltf "$tmp/g.glb" --frames 0:20 --gltf-step 5 2>&1)
check "glTF exits 0" test $? -eq 0
check "glTF is binary glTF" bash -c "head -c 4 '$tmp/g.glb' | grep -q glTF"
check "glTF keyframes every 5th frame" grep -q "wrote $tmp/g.glb: 5 keyframes" <<<"$err"
printf previous >"$tmp/keep.glb"
ANTHESIS_INJECT_WRITE_FAILURE=ENOSPC:1000 "$bin/anthesis-render" --gltf "$tmp/keep.glb" \
    --frames 0:10 >/dev/null 2>"$tmp/full.err"
check "a full disk fails the glTF" test $? -ne 0
check "a full disk is named" grep -q "keep.glb: cannot write" "$tmp/full.err"
check "a full disk keeps the previous glTF" test "$(cat "$tmp/keep.glb")" = previous
check "a full disk leaves no temporary glTF" bash -c "! ls '$tmp'/keep.glb.tmp-* >/dev/null 2>&1"
interrupt_once_writing "$tmp/keep.glb" --gltf "$tmp/keep.glb" 2>"$tmp/gcancel.err" # opened first
check "Ctrl+C cancels the glTF with status 130" test $rc -eq 130
check "a cancelled glTF keeps the previous file" test "$(cat "$tmp/keep.glb")" = previous
check "a cancelled glTF leaves no temporary file" bash -c "! ls '$tmp'/keep.glb.tmp-* >/dev/null 2>&1"

# Physics: the state carries velocities, masses and forces; the kinematic model stays.
"$bin/anthesis-render" --frame 60 --state "$tmp/phys.json"
check "physics state written" test -s "$tmp/phys.json"
check "state says physics" grep -q '"model": "physics"' "$tmp/phys.json"
for key in velocities masses forces strain detached max_strain; do
    check "state has $key" grep -q "\"$key\"" "$tmp/phys.json"
done
check "forces per channel and gravity" python3 -c "
import json, sys
p = json.load(open('$tmp/phys.json'))['petals'][0]
f = p['forces']
assert set(f) == {'length', 'width', 'curvature', 'opening', 'gravity', 'push'}, f.keys()
assert all(len(v) == 16 for v in f.values())
m = p['masses'][5]
assert abs(f['gravity'][5][2] + 981.0 * m) < 1e-9 * 981 * m, (f['gravity'][5], m)
assert len(p['velocities']) == 16
"
"$bin/anthesis-render" --frame 60 --state "$tmp/kin.json" --set physics.enabled=false
check "kinematic state on request" grep -q '"model": "kinematic"' "$tmp/kin.json"
check "kinematic state has no velocities" bash -c "! grep -q velocities '$tmp/kin.json'"
err=$("$bin/anthesis-render" --frame 1 --state "$tmp/x.json" --set physics.integrator=rk4 2>&1)
check "bad integrator exits 2" test $? -eq 2
check "bad integrator named" grep -q "'physics.integrator': expected \"implicit\" or \"symplectic\"" <<<"$err"
err=$("$bin/anthesis-render" --frames 0:30 --state "$tmp/div_%02d.json" \
    --set physics.integrator=symplectic --set physics.springs.structural.stiffness=1000000 \
    --set physics.substeps=1 --set physics.stretch_limit=0 2>&1)
check "divergence exits 1" test $? -eq 1
check "divergence explained" grep -q "the simulation diverged at frame 2" <<<"$err"
check "frames before it written" test -s "$tmp/div_01.json"
check "no frame after it" test ! -e "$tmp/div_02.json"

# --view turns the camera; a bad one is refused before anything is written.
"$bin/anthesis-render" --frame 100 --png "$tmp/front.png" --size 160x120
"$bin/anthesis-render" --frame 100 --png "$tmp/side.png" --size 160x120 --view 0,0
check "--view renders" test -s "$tmp/side.png"
check "--view changes the picture" bash -c "! cmp -s '$tmp/front.png' '$tmp/side.png'"
err=$("$bin/anthesis-render" --frame 1 --png "$tmp/v.png" --view 10,95 2>&1)
check "bad --view exits 2" test $? -eq 2
check "bad --view named" grep -q "^anthesis-render: --view '10,95': expected YAW,PITCH" <<<"$err"
check "bad --view writes nothing" test ! -e "$tmp/v.png"

# --aa: the antialiasing of PNG and GIF frames, 1, 4 (the default) or 16 samples a pixel;
# any other is refused, naming the option, before anything is written.
"$bin/anthesis-render" --frame 100 --png "$tmp/aa1.png" --size 160x120 --aa 1
"$bin/anthesis-render" --frame 100 --png "$tmp/aa16.png" --size 160x120 --aa 16
check "--aa 1 renders" test -s "$tmp/aa1.png"
check "--aa 16 renders" test -s "$tmp/aa16.png"
check "--aa changes the picture" bash -c "! cmp -s '$tmp/aa1.png' '$tmp/aa16.png'"
check "--aa 4 is the default" bash -c "'$bin/anthesis-render' --frame 100 --png '$tmp/aa4.png' \
    --size 160x120 --aa 4 && cmp -s '$tmp/aa4.png' '$tmp/front.png'"
for bad in 0 99; do
    err=$("$bin/anthesis-render" --frame 1 --png "$tmp/aa_bad.png" --aa $bad 2>&1)
    check "bad --aa $bad exits 2" test $? -eq 2
    check "bad --aa $bad named" grep -q "^anthesis-render: --aa $bad: expected 1 (none), 4" <<<"$err"
    check "bad --aa $bad writes nothing" test ! -e "$tmp/aa_bad.png"
done

# Collision detection from the command line: the state gains the pairs and genomes.
"$bin/anthesis-render" --preset "$presets/fig-7-4.json" --frame 150 --state "$tmp/loose.json" \
    --set collision.enabled=true --set physics.enabled=false
check "detected pairs in the state" python3 -c "
import json
s = json.load(open('$tmp/loose.json'))
assert s['collisions'], s['collisions']
assert any(p['colliding_points'] for p in s['petals'])
"
# Exports carry the collision-free geometry: fig-7-5's OBJ and state at frame 150 are the
# GA's flower (no pairs, genomes chosen), and every petal's OBJ object has the patch's four
# corners where the state puts those control points (a Bezier patch passes through them).
"$bin/anthesis-render" --preset "$presets/fig-7-5.json" --frame 150 --state "$tmp/tight.json" \
    --obj "$tmp/tight.obj"
check "GA flower exported clean" python3 -c "
import json, math
s = json.load(open('$tmp/tight.json'))
assert s['collisions'] == [], s['collisions']
assert any('genome' in p and '0' in p['genome'] for p in s['petals']), 'no growth held'
objects, name = {}, None
for line in open('$tmp/tight.obj'):
    f = line.split()
    if f and f[0] == 'o':
        name = f[1]; objects[name] = []
    elif f and f[0] == 'v':
        objects[name].append(tuple(map(float, f[1:4])))
for p in s['petals']:
    verts = objects['petal_%d' % p['index']]
    for k in (0, 3, 12, 15):
        c = p['control_points'][k]
        assert min(math.dist(c, v) for v in verts) < 1e-4, (p['index'], k)
"
err=$("$bin/anthesis-render" --frame 1 --state "$tmp/x.json" --set collision.response=bounce 2>&1)
check "bad collision response exits 2" test $? -eq 2
check "bad collision response named" grep -q "'collision.response': expected \"ga\" or \"penalty\" or \"detect\"" <<<"$err"

# Scenes: several flowers and obstacles from one file (--scene), every output on it.
cat >"$tmp/two.json" <<'JSON'
{
  "version": 1,
  "animation": { "frames": 5, "interval": 0.05 },
  "collision": { "enabled": true },
  "flowers": [
    { "preset": "default", "position": [-3, 0, 0] },
    { "preset": "default", "position": [3, 0, 0], "yaw": 40, "seed": 4 }
  ],
  "obstacles": [ { "shape": "sphere", "centre": [0, 4, 1], "radius": 1.5 } ]
}
JSON
mkdir -p "$tmp/scene"
"$bin/anthesis-render" --scene "$tmp/two.json" --frame last --size 160x120 \
    --png "$tmp/scene/two.png" --obj "$tmp/scene/two.obj" --pov "$tmp/scene/two.pov" \
    --state "$tmp/scene/two.json"
check "scene exits 0" test $? -eq 0
check "scene PNG written" bash -c "head -c 8 '$tmp/scene/two.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check "scene state: two flowers, placements and contacts" python3 -c "
import json
s = json.load(open('$tmp/scene/two.json'))
assert s['frame'] == 4, s['frame']
assert len(s['flowers']) == 2, len(s['flowers'])
assert isinstance(s['contacts'], list), s['contacts']
assert s['flowers'][1]['placement']['position'] == [3, 0, 0]
assert s['flowers'][1]['placement']['yaw'] == 40
assert len(s['flowers'][0]['state']['petals']) == 5
"
check "scene OBJ names petals by flower" grep -q "^o flower_1_petal_0$" "$tmp/scene/two.obj"
check "scene OBJ has the obstacle" grep -q "^o obstacle_0$" "$tmp/scene/two.obj"
check "scene OBJ has no single-flower names" bash -c "! grep -q '^o petal_' '$tmp/scene/two.obj'"
check "scene POV has the sphere" grep -q "^// obstacle 0: sphere" "$tmp/scene/two.pov"
check "scene POV: both flowers' petals" test "$(grep -c bicubic_patch "$tmp/scene/two.pov")" -eq 10
"$bin/anthesis-render" --scene "$tmp/two.json" --frame last --size 160x120 \
    --png "$tmp/scene/bare.png" --set 'obstacles=[]'
check "scene --set empties the obstacles" test -s "$tmp/scene/bare.png"
check "the obstacle is drawn" bash -c "! cmp -s '$tmp/scene/two.png' '$tmp/scene/bare.png'"
"$bin/anthesis-render" --scene "$tmp/two.json" --frame last --state "$tmp/scene/short.json" \
    --set animation.frames=3 --set 'flowers[1].yaw=10'
check "scene --set reaches scene keys" python3 -c "
import json
s = json.load(open('$tmp/scene/short.json'))
assert s['frame'] == 2 and s['flowers'][1]['placement']['yaw'] == 10, (s['frame'], s['flowers'][1])
"
all_hashes=$("$bin/anthesis-render" --scene "$tmp/two.json" --frames 0:4 --hash)
kept_hashes=$("$bin/anthesis-render" --scene "$tmp/two.json" --frames 0:4 --hash \
    --set animation.history=2)
check "scene --set animation.history: the same frames" test "$all_hashes" = "$kept_hashes" -a \
    "$(wc -l <<<"$kept_hashes")" -eq 5
err=$("$bin/anthesis-render" --scene "$tmp/two.json" --hash --set animation.history=1 2>&1)
check "scene animation.history=1 exits 2" test $? -eq 2
check "scene animation.history=1 named" grep -qF "with --set: 'animation.history': expected 0 (keep every frame)" <<<"$err"
cat >"$tmp/garden.json" <<'JSON'
{ "version": 1, "animation": { "frames": 2 }, "garden": { "layout": "random", "count": 3 } }
JSON
"$bin/anthesis-render" --scene "$tmp/garden.json" --state "$tmp/scene/g1.json" --seed 1
"$bin/anthesis-render" --scene "$tmp/garden.json" --state "$tmp/scene/g2.json" --seed 2
check "--seed seeds the garden" python3 -c "
import json
a, b = (json.load(open('$tmp/scene/g%d.json' % k)) for k in (1, 2))
assert len(a['flowers']) == 3
assert a['flowers'][0]['placement'] != b['flowers'][0]['placement']
"
err=$("$bin/anthesis-render" --scene "$tmp/two.json" --state "$tmp/scene/x.json" --seed 3 2>&1)
check "--seed without a garden exits 2" test $? -eq 2
check "--seed without a garden says so" grep -q "^anthesis-render: --seed: .*two.json has no \"garden\"" <<<"$err"
check "--seed without a garden writes nothing" test ! -e "$tmp/scene/x.json"
err=$("$bin/anthesis-render" --scene "$tmp/two.json" --preset "$presets/fig-7-5.json" \
    --state "$tmp/scene/x.json" 2>&1)
check "--scene with --preset exits 2" test $? -eq 2
check "--scene with --preset: one line" test "$(wc -l <<<"$err")" -eq 1
# Bad scenes: exit 2, one line naming the file and the key, nothing written.
bad_scene() { # name, expected message, scene JSON
    printf '%s\n' "$3" >"$tmp/$1.json"
    local out rc
    out=$("$bin/anthesis-render" --scene "$tmp/$1.json" --png "$tmp/scene/$1.png" \
        --state "$tmp/scene/$1.json" 2>&1)
    rc=$?
    check "$1 exits 2" test $rc -eq 2
    check "$1 names the file and key" grep -qF "$tmp/$1.json: $2" <<<"$out"
    check "$1: one line" test "$(wc -l <<<"$out")" -eq 1
    check "$1 writes nothing" test ! -e "$tmp/scene/$1.png" -a ! -e "$tmp/scene/$1.json"
}
bad_scene unknown-key "'colour': unknown key" \
    '{"version": 1, "colour": "red", "flowers": [{"preset": "default"}]}'
bad_scene no-flowers "'flowers': required field is missing" \
    '{"version": 1, "obstacles": [{"shape": "sphere", "centre": [0, 0, 0], "radius": 1}]}'
bad_scene negative-radius "'obstacles[0].radius': expected a number in (0, 100000], got -1" \
    '{"version": 1, "flowers": [{}], "obstacles": [{"shape": "sphere", "centre": [0, 0, 5], "radius": -1}]}'
bad_scene missing-preset "'flowers[1].preset': $tmp/presets/nope.json: cannot read" \
    '{"version": 1, "flowers": [{}, {"preset": "presets/nope.json"}]}'
err=$("$bin/anthesis-render" --scene "$tmp/nowhere.json" --state "$tmp/scene/x.json" 2>&1)
check "missing scene exits 2" test $? -eq 2
check "missing scene named" grep -q "nowhere.json: cannot read" <<<"$err"
err=$("$bin/anthesis-render" --scene "$tmp/two.json" --state "$tmp/scene/x.json" \
    --set 'obstacles[0].radius=0' 2>&1)
check "bad scene --set exits 2" test $? -eq 2
check "bad scene --set named" grep -qF "two.json with --set: 'obstacles[0].radius': expected a number in (0, 100000], got 0" <<<"$err"
check "bad scene --set writes nothing" test ! -e "$tmp/scene/x.json"

echo "cli: $passes passed, $fails failed"
test $fails -eq 0
