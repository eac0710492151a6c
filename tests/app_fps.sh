#!/usr/bin/env bash
# The frame-time breakdown: scripts/app-fps.sh runs the real app under Xvfb with
# --benchmark-frames for a few frames, playing, paused, stepping and changing a slider, on
# the default flower, and stepping through a small scene; every stage (simulate and GA on
# the worker thread; tessellate, upload, draw, swap, other, frame in the window's) is
# printed with a finite, non-negative mean and worst, the frame time's p50 and p99, and
# the frame rate is above zero; the view is rendered once while paused and every frame
# while it changes, at one of its quality levels. No time is asserted: only that the read-out is there and
# makes sense.
# Skipped (77) without xvfb-run.
set -u
bin=$1
root=$(cd "$(dirname "$0")/.." && pwd)
if ! command -v xvfb-run >/dev/null; then
    echo "app_fps: skipped: needs xvfb-run (scripts/install-deps.sh installs it)"
    exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() {
    echo "FAILED: $*" >&2
    fails=$((fails + 1))
}

# Checks one report ($1: its file, $2: the mode, $3: what was measured, $4: how many
# frames, default 20).
check() {
    local out=$1 mode=$2 what=$3 n=${4:-20} stage line fps
    grep -q "^anthesis benchmark: $n frames .*, $mode, 1280x800, $what" "$out" ||
        fail "$mode ($what): no benchmark header for $n frames at 1280x800"
    for stage in simulate GA tessellate upload draw swap other frame; do
        line=$(grep -E "^$stage +" "$out")
        [ -n "$line" ] || { fail "$mode ($what): stage $stage missing"; continue; }
        # Two numbers, each finite (digits, a point, digits) and so non-negative.
        echo "$line" | grep -qE "^$stage +[0-9]+\.[0-9]+ +[0-9]+\.[0-9]+$" ||
            fail "$mode ($what): stage $stage not two finite non-negative numbers: '$line'"
        echo "$line" | awk '{ exit !($2 <= $3) }' ||
            fail "$mode ($what): stage $stage mean above its worst: '$line'"
    done
    grep -E "^frame +" "$out" | awk '{ exit !($2 > 0) }' ||
        fail "$mode ($what): a frame took no time"
    grep -qE "^frame p50 [0-9]+\.[0-9]+ ms, p99 [0-9]+\.[0-9]+ ms$" "$out" ||
        fail "$mode ($what): no frame time percentiles"
    # How the view was rendered: a count at each of the four levels (view_quality.hpp).
    line=$(grep -E "^view renders:" "$out")
    echo "$line" | grep -qE "^view renders: [0-9]+ at 4x 100%.*, [0-9]+ at 1x 100%.*, [0-9]+ at 1x 75%.*, [0-9]+ at 1x 50%" ||
        fail "$mode ($what): no view renders line: '$line'"
    renders=$(echo "$line" | grep -oE "[0-9]+ at" | awk '{ n += $1 } END { print n + 0 }')
    case $mode in
    paused) # nothing changes: rendered once (and once more at most), then copied
        [ "$renders" -ge 1 ] && [ "$renders" -le 2 ] ||
            fail "paused: the still view rendered $renders times in 30 frames, not once" ;;
    step | slider) # a new picture every frame (a new frame, or the camera turning)
        [ "$renders" -ge "$n" ] ||
            fail "$mode ($what): the view rendered $renders times, fewer than the $n frames" ;;
    esac
    fps=$(awk '/^fps / { print $2 }' "$out")
    [[ "$fps" =~ ^[0-9]+\.[0-9]+$ ]] && awk -v f="$fps" 'BEGIN { exit !(f > 0) }' ||
        fail "$mode ($what): fps '$fps' not a number above 0"
}

for mode in play paused step slider; do
    "$root/scripts/app-fps.sh" -b "$bin" -n 20 -m "$mode" >"$tmp/$mode.txt" 2>"$tmp/$mode.err" ||
        fail "$mode: app-fps.sh failed: $(cat "$tmp/$mode.err")"
    cat "$tmp/$mode.txt"
    check "$tmp/$mode.txt" "$mode" "1 flower"
done
# A scene: two flowers with collision detection and avoidance, computed by the worker while
# the window steps through the frames it has. 100 frames: the bud's first frames take the
# worker up to half a second each, and a lowered view draws a frame in some 17 ms, so 20
# frames could pass before the worker publishes one.
cat >"$tmp/two.json" <<'JSON'
{
  "version": 1,
  "description": "app_fps: two default flowers close together, colliding",
  "animation": { "frames": 240, "interval": 0.05 },
  "collision": { "enabled": true },
  "flowers": [
    { "preset": "default", "position": [-1.0, 0, 0] },
    { "preset": "default", "position": [1.0, 0, 0] }
  ]
}
JSON
"$root/scripts/app-fps.sh" -b "$bin" -n 100 -m step --scene "$tmp/two.json" >"$tmp/scene.txt" \
    2>"$tmp/scene.err" || fail "scene: app-fps.sh failed: $(cat "$tmp/scene.err")"
cat "$tmp/scene.txt"
check "$tmp/scene.txt" step "2 flowers" 100
awk '/^simulate / { exit !($2 > 0) }' "$tmp/scene.txt" ||
    fail "scene: the worker computed frames meanwhile, yet no simulate time"

echo "app_fps: $fails failed"
test $fails -eq 0
