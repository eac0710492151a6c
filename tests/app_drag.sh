#!/usr/bin/env bash
# Dragging a control point in the real app under Xvfb (the user's intervention,
# MODEL.md §10): the app starts paused at frame 120 with the control points shown; the
# topmost marker (a petal tip: never pinned) is dragged 80 px to the right. While it is held
# the region round it differs from before the drag and the held point (drawn red) is away
# from where it was; after the release the paused flower springs back; the app keeps
# running and quits cleanly on Ctrl+Q. Skipped (77) without Xvfb, xdotool or ImageMagick.
set -u
bin=$1
. "$(dirname "$0")/support/app_harness.sh"
[ "${2:-}" = "--inside" ] || run_in_xvfb app_drag "${ANTHESIS_DRAG_SHOTS:-}" "$0" "$bin"

# ---- inside Xvfb ---------------------------------------------------------------------------
tmp=$3

"$bin/anthesis" --look plain --frame 120 --set render.control_points=true >"$tmp/app.log" 2>&1 &
pid=$!
wait_window
away
wait_flower 60
wait_still 60  # the frames up to 120 computed, the view drawn in full
# The topmost control-point marker right of the panel.
cx=""
for i in $(seq 1 40); do
    sleep 0.5
    shot before
    topmost_marker before && break
    cx=""
done
[ -n "$cx" ] || fail "no control-point marker found in the window"
region="120x120+$((cx - 60))+$((cy - 60))"
wait_still 60 "$region"
cp "$tmp/still.png" "$tmp/before.png"  # settled, the cursor away
echo "app_drag: dragging the marker at ($cx, $cy) 80 px to the right"

# Generous pauses: a sanitizer build draws a few frames a second, and the app must see
# the hover, the press and each move in frames of their own.
xdotool mousemove "$cx" "$cy"
# Under the cursor the marker is drawn larger and white once a press would grab it (the
# frame asked for is the one shown): on a loaded machine that can take a while, and a
# press before it turns the camera instead.
white=0
for i in $(seq 1 60); do
    sleep 0.5
    shot hover
    white=$(count hover "24x24+$((cx - 12))+$((cy - 12))" '(r > 0.95 && g > 0.95 && b > 0.95) ? 1 : 0')
    [ "$white" -gt 20 ] && break
done
[ "$white" -gt 20 ] || fail "the marker under the cursor was never drawn as grabbable ($white white px)"
xdotool mousedown 1
sleep 1
for i in $(seq 1 10); do
    xdotool mousemove $((cx + 8 * i)) "$cy"
    sleep 0.3
done
sleep 4  # the paused flower settles under the pull, app frame by app frame
shot held
held_diff=$(differ before held "$region")
# The held point is drawn red (with a red line to the cursor); the markers are yellow and
# the petals pink, so red beyond 20 px right of where the point was means it moved there.
red=$(count held "90x50+$((cx + 20))+$((cy - 25))" '(r > 0.85 && g < 0.4 && b < 0.4) ? 1 : 0')
xdotool mouseup 1
sleep 2  # released: the paused flower springs back
wait_still 60 "$region"
cp "$tmp/still.png" "$tmp/after.png"
after_diff=$(differ before after "$region")
kill -0 "$pid" 2>/dev/null || fail "the app is not running after the drag"
echo "app_drag: region changed by $held_diff px while held, $after_diff px after the release;" \
    "$red red px at the held point"

fails=0
[ "$held_diff" -gt 300 ] || { echo "FAILED: the region round the point did not change" >&2; fails=$((fails + 1)); }
[ "$red" -gt 10 ] || { echo "FAILED: no held point right of where it was" >&2; fails=$((fails + 1)); }
[ "$after_diff" -lt $((held_diff / 2)) ] || { echo "FAILED: the point did not spring back" >&2; fails=$((fails + 1)); }

quit_app
rc=$app_rc
[ $rc -eq 0 ] || { echo "FAILED: the app exited with $rc" >&2; fails=$((fails + 1)); }
echo "app_drag: $((4 - fails)) passed, $fails failed"
test $fails -eq 0
