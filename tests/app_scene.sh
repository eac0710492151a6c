#!/usr/bin/env bash
# Scene mode in the real app under Xvfb: `anthesis --scene FILE` on a small scene written
# here (two default flowers and a sphere) draws both flowers and the grey sphere; Shift +
# left drag on the sphere moves it (it is drawn elsewhere, and the flowers are still
# there, re-simulated); the app quits cleanly on Ctrl+Q. Then a scene file that cannot be
# read: the app says why (naming the file) and runs on with the default flower. Skipped
# (77) without Xvfb, xdotool or ImageMagick.
set -u
bin=$1
. "$(dirname "$0")/support/app_harness.sh"
[ "${2:-}" = "--inside" ] || run_in_xvfb app_scene "${ANTHESIS_SCENE_SHOTS:-}" "$0" "$bin"

# ---- inside Xvfb ---------------------------------------------------------------------------
tmp=$3
# The obstacles' grey (RenderOptions::obstacle_colour, lit): channels close together, blue
# a little ahead of red, brighter than the background (0.13, 0.14, 0.17).
grey_fx='(max(r,max(g,b)) > 0.25 && max(r,max(g,b)) - min(r,min(g,b)) < 0.03 + 0.14*max(r,max(g,b)) && b >= r - 0.01) ? 1 : 0'
petal_fx='(r > g && r >= b && r > 0.3) ? 1 : 0'
# The grey's bounding box in the view of shot $1 as "cx cy" in window pixels, or nothing.
grey_centre() {
    local box
    box=$(box "$1" "$view" "$grey_fx")
    [[ "$box" =~ ^([0-9]+)x([0-9]+)\+([0-9]+)\+([0-9]+)$ ]] || return 1
    [ "${BASH_REMATCH[1]}" -lt 820 ] || return 1
    echo $((460 + BASH_REMATCH[3] + BASH_REMATCH[1] / 2)) $((10 + BASH_REMATCH[4] + BASH_REMATCH[2] / 2))
}

cat >"$tmp/garden.json" <<'EOF'
{
  "version": 1,
  "description": "app_scene: two default flowers and a sphere between them, in front",
  "animation": { "frames": 240, "interval": 0.05 },
  "flowers": [
    { "preset": "default", "position": [-3.5, 0, 0] },
    { "preset": "default", "position": [3.5, 0, 0], "yaw": 40 }
  ],
  "obstacles": [ { "shape": "sphere", "centre": [0, -4, 1.5], "radius": 1.5 } ]
}
EOF

"$bin/anthesis" --look plain --scene "$tmp/garden.json" --frame 160 >"$tmp/app.log" 2>&1 &
pid=$!
wait_window
away
wait_flower 240
sleep 1
shot start
# Both flowers: petals in the left and in the right half of the view.
left=$(count start 410x780+460+10 "$petal_fx")
right=$(count start 410x780+870+10 "$petal_fx")
grey=$(count start "$view" "$grey_fx")
at=$(grey_centre start) || fail "no grey obstacle in the view ($grey grey px)"
read -r sx sy <<<"$at"
echo "app_scene: petal px $left left, $right right; $grey grey px, the sphere at ($sx, $sy)"
fails=0
checks=3
[ "$left" -gt 1500 ] && [ "$right" -gt 1500 ] ||
    { echo "FAILED: not two flowers drawn ($left, $right petal px)" >&2; fails=$((fails + 1)); }
[ "$grey" -gt 800 ] || { echo "FAILED: no grey sphere ($grey px)" >&2; fails=$((fails + 1)); }
[ "$sy" -gt 0 ] || { echo "FAILED: no sphere centre" >&2; fails=$((fails + 1)); }

# Shift + left drag from the sphere 120 px to the right: the sphere follows the cursor on
# the ground, re-simulating the flowers from the frame shown. Generous pauses: a sanitizer
# build draws a few frames a second, and the app must see the press and the last move in
# frames of their own.
xdotool mousemove "$sx" "$sy"
sleep 1
xdotool keydown shift
sleep 0.5
xdotool mousedown 1
sleep 1
for i in $(seq 1 12); do
    xdotool mousemove $((sx + 10 * i)) "$sy"
    sleep 0.3
done
sleep 2
xdotool mouseup 1
sleep 0.3
xdotool keyup shift
away
sleep 2
shot moved
at=$(grey_centre moved) || fail "no grey obstacle after the drag"
read -r mx my <<<"$at"
after_left=$(count moved 410x780+460+10 "$petal_fx")
after_right=$(count moved 410x780+870+10 "$petal_fx")
echo "app_scene: after Shift+drag the sphere is at ($mx, $my); petal px $after_left, $after_right"
checks=$((checks + 2))
[ $((mx - sx)) -gt 60 ] || { echo "FAILED: the sphere did not follow the drag" >&2; fails=$((fails + 1)); }
[ "$after_left" -gt 1500 ] && [ "$after_right" -gt 1500 ] ||
    { echo "FAILED: the flowers are gone after the move" >&2; fails=$((fails + 1)); }
kill -0 "$pid" 2>/dev/null || fail "the app is not running after the drag"
quit_app
checks=$((checks + 1))
[ $app_rc -eq 0 ] || { echo "FAILED: the app exited with $app_rc" >&2; fails=$((fails + 1)); }

cp "$tmp/start.png" "$tmp/scene.png"

# A scene that cannot be read: refused with the reason, the default flower instead.
cat >"$tmp/bad.json" <<'EOF'
{ "version": 1, "flowers": [ { "preset": "default", "scale": "big" } ] }
EOF
"$bin/anthesis" --scene "$tmp/bad.json" >"$tmp/app.log" 2>&1 &
pid=$!
wait_window
away
wait_flower 120
sleep 1
kill -0 "$pid" 2>/dev/null || fail "the app exited on a bad scene"
checks=$((checks + 1))
grep -q "bad.json" "$tmp/app.log" ||
    { echo "FAILED: the bad scene's error does not name the file" >&2; fails=$((fails + 1)); }
echo "app_scene: a bad scene: $(head -n 1 "$tmp/app.log")"
quit_app
checks=$((checks + 1))
[ $app_rc -eq 0 ] || { echo "FAILED: the app exited with $app_rc" >&2; fails=$((fails + 1)); }
echo "app_scene: $((checks - fails)) passed, $fails failed"
test $fails -eq 0
