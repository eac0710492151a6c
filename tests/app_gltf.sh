#!/usr/bin/env bash
# Export glTF… in the real app under Xvfb: Ctrl+E opens the dialog, a path that is not a
# .glb is refused with a message and leaves nothing, then the default flower's growth is
# written, every frame a keyframe (the progress window shows while it runs). The
# file is a glTF the Khronos validator passes, with the petals, the stem and the florets as
# the headless tool writes them. Skipped (77) without Xvfb, xdotool or ImageMagick.
set -u
bin=$1
. "$(dirname "$0")/support/app_harness.sh"
[ "${2:-}" = "--inside" ] || run_in_xvfb app_gltf "${APP_GLTF_SHOTS:-}" "$0" "$bin"

# ---- inside Xvfb ---------------------------------------------------------------------------
tmp=$3
"$bin/anthesis" >"$tmp/app.log" 2>&1 &
pid=$!
wait_window
away
wait_flower 120
export_to() { # path
    press ctrl+e
    sleep 0.5
    press ctrl+a
    xdotool type --delay 20 "$1"
    sleep 0.3
    press Return
}
export_to "$tmp/flower.gltf"
sleep 1
shot refused
[ ! -e "$tmp/flower.gltf" ] || fail "a .gltf path was written"
export_to "$tmp/flower.glb"
sleep 1
shot exporting
for i in $(seq 1 240); do
    [ -s "$tmp/flower.glb" ] && break
    sleep 0.5
done
[ -s "$tmp/flower.glb" ] || { shot failed; fail "no $tmp/flower.glb after two minutes"; }
node "$(dirname "$0")/gltf/validate.js" "$tmp/flower.glb" || fail "the validator found errors"
ls "$tmp"/flower.glb.tmp-* >/dev/null 2>&1 && fail "a temporary file was left"
node -e "
const b = require('fs').readFileSync('$tmp/flower.glb');
const j = JSON.parse(b.slice(20, 20 + b.readUInt32LE(12)).toString());
const names = j.nodes.map((n) => n.name);
for (const want of ['petal_0', 'petal_4', 'stem', 'florets_1'])
  if (!names.includes(want)) { console.log('no node ' + want); process.exit(1); }
const t = j.accessors[j.animations[0].samplers[0].input];
if (t.count !== 240) { console.log('keyframes: ' + t.count + ', expected 240'); process.exit(1); }
" || fail "the file's nodes or keyframes are not the growth's"
echo "app_gltf: the exported file passed"
quit_app
exit $app_rc
