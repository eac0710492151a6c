#!/usr/bin/env bash
# The README's three pictures of the desktop app, taken from the real app under Xvfb and
# driven with xdotool (a documentation tool, not a test; it builds nothing):
#   app.png          the built-in default at frame 170, the panel with the animation
#                    frames, petal growth rates and growth curves open (1280x800 taken,
#                    960x600 written)
#   app-physics.png  frame 120 with the control points shown, one wheel step closer, the
#                    Physics section open, the topmost control point held and dragged up
#                    and to the right (drawn red)
#   app-forces.png   frame 120 with the control points and Show forces (G), one wheel step
#                    closer, the Display section and its force legend open
# Each picture comes from a fresh run of the app with a fresh config (the user's panel
# layout stays out of it). Needs Xvfb, xdotool and ImageMagick (scripts/install-deps.sh).
# Usage: scripts/screenshot-app.sh [APP] [OUT_DIR]
#        (defaults build-app/anthesis and docs/images; build the app first, e.g.
#         cmake -S . -B build-app -DCMAKE_BUILD_TYPE=Release &&
#         cmake --build build-app --target anthesis)
# ANTHESIS_SHOT_DISPLAY=:N picks the display (default the first free one from :97 on).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
app=${1:-$root/build-app/anthesis}
out=${2:-$root/docs/images}
for tool in Xvfb xdotool import convert; do
    command -v "$tool" >/dev/null || { echo "screenshot-app: needs $tool" >&2; exit 1; }
done
[ -x "$app" ] || { echo "screenshot-app: no app at $app (build it first)" >&2; exit 1; }
mkdir -p "$out"
out=$(cd "$out" && pwd)

tmp=$(mktemp -d)
xvfb_pid=""
pid=""
cleanup() {
    if [ -n "$pid" ]; then kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
    if [ -n "$xvfb_pid" ]; then
        kill "$xvfb_pid" 2>/dev/null || true
        wait "$xvfb_pid" 2>/dev/null || true
    fi
    rm -rf "$tmp"
}
trap cleanup EXIT
die() {
    echo "screenshot-app: $*" >&2
    [ -f "$tmp/app.log" ] && sed 's/^/  app: /' "$tmp/app.log" >&2
    exit 1
}

# ---- a display of our own ------------------------------------------------------------------
display=${ANTHESIS_SHOT_DISPLAY:-}
if [ -z "$display" ]; then
    for n in $(seq 97 140); do
        if [ ! -e "/tmp/.X$n-lock" ] && [ ! -e "/tmp/.X11-unix/X$n" ]; then
            display=":$n"
            break
        fi
    done
    [ -n "$display" ] || die "no free display between :97 and :140"
fi
Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >"$tmp/xvfb.log" 2>&1 &
xvfb_pid=$!
export DISPLAY=$display
for i in $(seq 1 40); do
    xdotool getdisplaygeometry >/dev/null 2>&1 && break
    kill -0 "$xvfb_pid" 2>/dev/null || die "Xvfb did not start on $display: $(cat "$tmp/xvfb.log")"
    sleep 0.25
done
xdotool getdisplaygeometry >/dev/null 2>&1 || die "Xvfb on $display does not answer"
echo "screenshot-app: Xvfb on $display"

# ---- helpers (shot, count, press, away, wait_window, wait_flower, topmost_marker, $view)
fail() { die "$@"; }
. "$root/tests/support/app_harness.sh"
click() {
    xdotool mousemove "$1" "$2"
    sleep 0.3
    xdotool mousedown 1
    sleep 0.15
    xdotool mouseup 1
    sleep 0.2
    away
    sleep 0.6
}

# Starts the app with the arguments given, waits for its window and the flower.
start() {
    rm -rf "$tmp/config"
    XDG_CONFIG_HOME="$tmp/config" XDG_STATE_HOME="$tmp/state" "$app" "$@" >"$tmp/app.log" 2>&1 &
    pid=$!
    wait_window
    away
    wait_flower 120
    sleep 2
}
closer() {  # one mouse-wheel step towards the flower (the pointer off the panel)
    away
    xdotool click 4
    sleep 1
}
stop() {  # Ctrl+Q, as a user quits
    quit_app
    pid=""
}

# The panel's section headers, top to bottom (src/app/panel.cpp), and those open at start.
headers=("File" "Render, Display, GIF" "Animation frames" "Scene" "Petal growth rates"
    "Petal options" "Sepals" "Flower centre growth" "Physics" "Collision avoidance (GA)"
    "Growth curves" "Display" "Control points (cm)" "Controls")
default_open=("File" "Animation frames" "Petal growth rates" "Petal options" "Display")
index_of() {
    for k in "${!headers[@]}"; do
        [ "${headers[$k]}" = "$1" ] && { echo "$k"; return; }
    done
    die "no section header '$1' known"
}
# The y of the middle of each header row: the header colour (about #213C59, unhovered; the
# panel is a little transparent over the view) in the column x = 419, where only headers
# reach across the panel.
header_rows() {
    shot rows
    convert "$tmp/rows.png" -crop 1x770+419+20 +repage txt:- |
        awk -F'[,:() ]+' 'NR > 1 { r = $3; g = $4; b = $5
             if (r >= 29 && r <= 37 && g >= 56 && g <= 64 && b >= 85 && b <= 93) print $2 + 20 }' |
        awk 'NR == 1 { s = $1; p = $1; next }
             $1 != p + 1 { if (p - s >= 14) print int((s + p) / 2); s = $1 }
             { p = $1 }
             END { if (NR > 0 && p - s >= 14) print int((s + p) / 2) }'
}
toggle() {  # clicks section header $1: all headers above it must be in view
    local k y
    k=$(index_of "$1") || exit 1
    mapfile -t rows < <(header_rows)
    [ "${#rows[@]}" -gt "$k" ] || die "header '$1' not found (${#rows[@]} header rows in view)"
    y=${rows[$k]}
    click 200 "$y"
}
# Opens exactly the sections named: closes the others open at start, top down, then opens
# the named ones bottom up, so that every header clicked is still in view.
sections() {
    local name k want
    for name in "${default_open[@]}"; do
        want=0
        for k in "$@"; do [ "$k" = "$name" ] && want=1; done
        [ "$want" -eq 1 ] || toggle "$name"
    done
    for ((k = ${#headers[@]} - 1; k >= 0; k--)); do
        name=${headers[$k]}
        want=0
        for w in "$@"; do [ "$w" = "$name" ] && want=1; done
        [ "$want" -eq 1 ] || continue
        for w in "${default_open[@]}"; do [ "$w" = "$name" ] && want=0; done
        [ "$want" -eq 1 ] && toggle "$name"
    done
    sleep 1
}
save() {  # the last shot $1 as $2, resized to $3 (WxH) where given; no date chunks
    local size=${3:-1280x800}
    convert "$tmp/$1.png" -resize "$size!" -strip "$out/$2"
    echo "screenshot-app: wrote $out/$2 ($size)"
}

# ---- app.png: the default at frame 170 with the growth curves ------------------------------
start --frame 170
sections "Animation frames" "Petal growth rates" "Growth curves"
wait_still 60  # the frames up to 170 computed, the view drawn in full
shot app
save app app.png 960x600
stop

# ---- app-forces.png: Show forces at frame 120 (thesis fig. 6.3) -----------------------------
start --frame 120 --set render.control_points=true
closer
sections "File" "Display"
press g
wait_still 60
shot forces
arrows=$(count forces "$view" '(g > 0.6 && r < 0.5 && b < 0.5) ? 1 : 0')  # the green ones
[ "$arrows" -gt 100 ] || die "no force arrows drawn after G ($arrows green px)"
save forces app-forces.png
stop

# ---- app-physics.png: the Physics section while a control point is dragged -----------------
start --frame 120 --set render.control_points=true
closer
sections "File" "Physics"
wait_still 60
shot before
topmost_marker before || die "no control-point marker found"
echo "screenshot-app: dragging the marker at ($cx, $cy)"
xdotool mousemove "$cx" "$cy"
sleep 1.5
xdotool mousedown 1
sleep 1
for i in $(seq 1 10); do
    xdotool mousemove $((cx + 6 * i)) $((cy - 4 * i))
    sleep 0.3
done
sleep 4  # the paused flower settles under the pull
shot physics
red=$(count physics "$view" '(r > 0.85 && g < 0.4 && b < 0.4) ? 1 : 0')
xdotool mouseup 1
[ "$red" -gt 10 ] || die "no held (red) point in the picture ($red red px)"
save physics app-physics.png
stop
