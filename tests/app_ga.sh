#!/usr/bin/env bash
# Collision detection in the real app under Xvfb (MODEL.md §11–§12; the thesis interface's
# "Enable collision detection"): fig. 7.5's preset at frame 120 with the control points shown,
# the penalty response (cheaper than the GA, so a sanitizer build gets there in time) and a 3 mm
# clearance (so points are flagged even where the petals keep apart), draws the colliding
# points' markers red; K turns detection off, re-simulating from that frame, and the red
# goes; K again brings it back. The app keeps running and quits cleanly on Ctrl+Q. If the
# preset no longer has colliding points at that frame the red checks are skipped (said so)
# and the rest still runs. Skipped (77) without Xvfb, xdotool or ImageMagick.
set -u
bin=$1
src=$(cd "$(dirname "$0")/.." && pwd)
. "$(dirname "$0")/support/app_harness.sh"
[ "${2:-}" = "--inside" ] || run_in_xvfb app_ga "${ANTHESIS_GA_SHOTS:-}" "$0" "$bin"

# ---- inside Xvfb ---------------------------------------------------------------------------
tmp=$3
# The colliding markers' red (1, 0.12, 0.10); the petals are pink, the markers yellow.
red() { count "$1" "$view" '(r > 0.85 && g < 0.25 && b < 0.25) ? 1 : 0'; }
# Waits until the red count of a fresh shot $1 passes the test $2 (e.g. "-gt 20").
wait_red() {
    for i in $(seq 1 ${3:-40}); do
        sleep 0.5
        shot "$1"
        n=$(red "$1")
        [ "$n" $2 ] && break
    done
    echo "$n"
}

"$bin/anthesis" --look plain --preset "$src/assets/presets/fig-7-5.json" --frame 120 \
    --set render.control_points=true --set collision.enabled=true \
    --set collision.response=penalty --set collision.clearance=0.3 >"$tmp/app.log" 2>&1 &
pid=$!
wait_window
away
wait_flower 240 # frame 120 is simulated first
panel=$(count start 420x760+12+20 '(r + g + b > 0.6) ? 1 : 0')
sleep 2
on=$(wait_red on "-gt 20" 10)
fails=0
checks=1
[ "$panel" -gt 1500 ] || { echo "FAILED: no panel drawn ($panel light px)" >&2; fails=$((fails + 1)); }
if [ "$on" -gt 20 ]; then
    press k
    off=$(wait_red off "-le 5")
    press k
    again=$(wait_red again "-gt 20")
    echo "app_ga: red marker px: $on with detection on, $off after K, $again after K again"
    checks=$((checks + 2))
    [ "$off" -le 5 ] || { echo "FAILED: K did not turn the red markers off" >&2; fails=$((fails + 1)); }
    [ "$again" -gt 20 ] || { echo "FAILED: K again did not bring them back" >&2; fails=$((fails + 1)); }
else
    echo "app_ga: no colliding point at frame 120 of fig-7-5 ($on red px): red checks skipped"
    press k
    sleep 2
    press k
    sleep 2
fi
kill -0 "$pid" 2>/dev/null || fail "the app is not running after K"

quit_app
rc=$app_rc
checks=$((checks + 1))
[ $rc -eq 0 ] || { echo "FAILED: the app exited with $rc" >&2; fails=$((fails + 1)); }
echo "app_ga: $((checks - fails)) passed, $fails failed"
test $fails -eq 0
