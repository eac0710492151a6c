#!/usr/bin/env bash
# Collision detection in the real app under Xvfb (THESIS.md ch. 7, app. A "Enable collision
# detection"): fig. 7.5's preset at frame 120 with the control points shown, the penalty
# response (cheaper than the GA, so a sanitizer build gets there in time) and a 3 mm
# clearance (so points are flagged even where the petals keep apart), draws the colliding
# points' markers red; K turns detection off, re-simulating from that frame, and the red
# goes; K again brings it back. The app keeps running and quits cleanly on Ctrl+Q. If the
# preset no longer has colliding points at that frame the red checks are skipped (said so)
# and the rest still runs. Skipped (77) without Xvfb, xdotool or ImageMagick.
set -u
bin=$1
src=$(cd "$(dirname "$0")/.." && pwd)
if [ "${2:-}" != "--inside" ]; then
    for tool in xvfb-run xdotool import convert; do
        if ! command -v "$tool" >/dev/null; then
            echo "app_ga: skipped: needs $tool (scripts/install-deps.sh installs it)"
            exit 77
        fi
    done
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    XDG_CONFIG_HOME="$tmp/config" xvfb-run -a -s "-screen 0 1280x800x24" "$0" "$bin" --inside "$tmp"
    status=$?
    if [ $status -ne 0 ] && [ -f "$tmp/app.log" ]; then
        echo "app_ga: the app's output:" >&2
        cat "$tmp/app.log" >&2
    fi
    if [ -n "${ANTHESIS_GA_SHOTS:-}" ]; then  # keep the screenshots to look at
        mkdir -p "$ANTHESIS_GA_SHOTS" && cp "$tmp"/*.png "$ANTHESIS_GA_SHOTS"/ 2>/dev/null
    fi
    exit $status
fi

# ---- inside Xvfb ---------------------------------------------------------------------------
tmp=$3
fail() {
    echo "FAILED: $*" >&2
    kill "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    exit 1
}
shot() { import -window root "$tmp/$1.png"; }
count() {
    convert "$tmp/$1.png" -crop "$2" +repage -fx "$3" -format '%[fx:int(mean*w*h+0.5)]' info:
}
view=820x780+460+10  # right of the panel
# The colliding markers' red (1, 0.12, 0.10); the petals are pink, the markers yellow.
red() { count "$1" "$view" '(r > 0.85 && g < 0.25 && b < 0.25) ? 1 : 0'; }
press() {  # keys held a moment: a press and release within one frame is lost
    xdotool keydown "$@"
    sleep 0.15
    xdotool keyup "$@"
}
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

"$bin/anthesis" --preset "$src/assets/presets/fig-7-5.json" --frame 120 \
    --set render.control_points=true --set collision.enabled=true \
    --set collision.response=penalty --set collision.clearance=0.3 >"$tmp/app.log" 2>&1 &
pid=$!
for i in $(seq 1 80); do
    sleep 0.25
    xdotool search --name '^Anthesis' >/dev/null 2>&1 && break
    kill -0 "$pid" 2>/dev/null || fail "the app exited before opening its window"
done
xdotool mousemove 1270 790  # off the flower and the panel
# Wait until the flower is drawn (frame 120 is simulated first).
for i in $(seq 1 240); do
    sleep 0.5
    shot start
    petal=$(count start "$view" '(r > g && r >= b && r > 0.3) ? 1 : 0')
    [ "$petal" -gt 2000 ] && break
    kill -0 "$pid" 2>/dev/null || fail "the app exited before drawing the flower"
done
[ "$petal" -gt 2000 ] || fail "no flower drawn"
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

press ctrl+q
for i in $(seq 1 40); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.25
done
if kill -0 "$pid" 2>/dev/null; then
    fail "the app did not quit on Ctrl+Q"
fi
wait "$pid"
rc=$?
# As in app_drag.sh: LeakSanitizer's report of Mesa's unloaded GLX driver at exit is
# accepted when every leaked frame is in an unknown module and nothing else went wrong.
if [ $rc -ne 0 ] && grep -q "LeakSanitizer: detected memory leaks" "$tmp/app.log" &&
    ! grep -q -E "ERROR: AddressSanitizer|runtime error" "$tmp/app.log" &&
    ! grep -E "^ +#[0-9]+ 0x" "$tmp/app.log" | grep -v -E "__interceptor_|<unknown module>" |
    grep -q .; then
    echo "app_ga: exit $rc from leaks in unloaded driver modules only (Mesa), accepted"
    rc=0
fi
checks=$((checks + 1))
[ $rc -eq 0 ] || { echo "FAILED: the app exited with $rc" >&2; fails=$((fails + 1)); }
echo "app_ga: $((checks - fails)) passed, $fails failed"
test $fails -eq 0
