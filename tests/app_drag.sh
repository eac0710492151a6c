#!/usr/bin/env bash
# Dragging a control point in the real app under Xvfb (THESIS.md ch. 6, the user's
# intervention): the app starts paused at frame 120 with the control points shown; the
# topmost marker (a petal tip: never pinned) is dragged 80 px to the right. While it is held
# the region round it differs from before the drag and the held point (drawn red) is away
# from where it was; after the release the paused flower springs back; the app keeps
# running and quits cleanly on Ctrl+Q. Skipped (77) without Xvfb, xdotool or ImageMagick.
set -u
bin=$1
if [ "${2:-}" != "--inside" ]; then
    for tool in xvfb-run xdotool import convert compare; do
        if ! command -v "$tool" >/dev/null; then
            echo "app_drag: skipped: needs $tool (scripts/install-deps.sh installs it)"
            exit 77
        fi
    done
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    # A fresh config: the panel layout and recent files of the user's runs stay out of it.
    XDG_CONFIG_HOME="$tmp/config" xvfb-run -a -s "-screen 0 1280x800x24" "$0" "$bin" --inside "$tmp"
    status=$?
    if [ $status -ne 0 ] && [ -f "$tmp/app.log" ]; then
        echo "app_drag: the app's output:" >&2
        cat "$tmp/app.log" >&2
    fi
    if [ -n "${ANTHESIS_DRAG_SHOTS:-}" ]; then  # keep the screenshots to look at
        mkdir -p "$ANTHESIS_DRAG_SHOTS" && cp "$tmp"/*.png "$ANTHESIS_DRAG_SHOTS"/ 2>/dev/null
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
# Pixels of region WxH+X+Y of shot $1 meeting an -fx condition.
count() {
    convert "$tmp/$1.png" -crop "$2" +repage -fx "$3" -format '%[fx:int(mean*w*h+0.5)]' info:
}
# Pixels that differ (beyond 10 %) between two shots in a region.
differ() {
    convert "$tmp/$1.png" -crop "$3" +repage "$tmp/a.png"
    convert "$tmp/$2.png" -crop "$3" +repage "$tmp/b.png"
    compare -metric AE -fuzz 10% "$tmp/a.png" "$tmp/b.png" null: 2>&1 | cut -d' ' -f1
}
press() {  # keys held a moment: a press and release within one frame is lost
    xdotool keydown "$@"
    sleep 0.15
    xdotool keyup "$@"
}

"$bin/anthesis" --frame 120 --set render.control_points=true >"$tmp/app.log" 2>&1 &
pid=$!
for i in $(seq 1 80); do
    sleep 0.25
    xdotool search --name '^Anthesis' >/dev/null 2>&1 && break
    kill -0 "$pid" 2>/dev/null || fail "the app exited before opening its window"
done
xdotool mousemove 1270 790  # off the flower: nothing highlighted
# Wait until the flower is drawn (a sanitizer build draws a few frames a second).
for i in $(seq 1 60); do
    sleep 0.5
    shot before
    petal=$(count before 820x780+460+10 '(r > g && r >= b && r > 0.3) ? 1 : 0')
    [ "$petal" -gt 2000 ] && break
done
sleep 2
# The topmost control-point marker right of the panel: the first row of its yellow fill
# (the marker colour, #FFCC26), and the fill's centre about 3 px below that.
cx=""
for i in $(seq 1 40); do
    sleep 0.5
    shot before
    convert "$tmp/before.png" -crop 820x780+460+10 +repage -fuzz 12% -fill white -opaque '#FFCC26' \
        -fill black +opaque white "$tmp/mask.png"
    box=$(convert "$tmp/mask.png" -format '%@' info: 2>/dev/null)  # WxH+X+Y of the white
    top=${box##*+}
    if [[ "$box" =~ ^[0-9]+x[0-9]+\+[0-9]+\+[0-9]+$ ]] && [ "${box%%x*}" -lt 820 ] &&
        [ "$top" -lt 600 ]; then
        xs=$(convert "$tmp/mask.png" -crop "820x1+0+$top" +repage txt:- |
            awk -F'[,:]' '/#FFFFFF/ { print $1 }')
        first=$(echo "$xs" | head -n 1)
        x_mean=$(echo "$xs" | awk -v f="$first" '$1 <= f + 6 { s += $1; n++ } END { printf "%d", s / n + 0.5 }')
        cx=$((460 + x_mean))
        cy=$((10 + top + 3))
        break
    fi
done
[ -n "$cx" ] || fail "no control-point marker found in the window"
sleep 1
shot before  # settled, the cursor away
echo "app_drag: dragging the marker at ($cx, $cy) 80 px to the right"

region="120x120+$((cx - 60))+$((cy - 60))"
# Generous pauses: a sanitizer build draws a few frames a second, and the app must see
# the hover, the press and each move in frames of their own.
xdotool mousemove "$cx" "$cy"
sleep 1.5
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
sleep 8  # released: the paused flower springs back
shot after
after_diff=$(differ before after "$region")
kill -0 "$pid" 2>/dev/null || fail "the app is not running after the drag"
echo "app_drag: region changed by $held_diff px while held, $after_diff px after the release;" \
    "$red red px at the held point"

fails=0
[ "$held_diff" -gt 300 ] || { echo "FAILED: the region round the point did not change" >&2; fails=$((fails + 1)); }
[ "$red" -gt 10 ] || { echo "FAILED: no held point right of where it was" >&2; fails=$((fails + 1)); }
[ "$after_diff" -lt $((held_diff / 2)) ] || { echo "FAILED: the point did not spring back" >&2; fails=$((fails + 1)); }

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
# Under LeakSanitizer, Mesa's GLX driver (loaded with dlopen and gone by the time the leak
# report is written, so only "<unknown module>" is left of it) is reported at exit. That is
# not ours: accept it when every leaked frame is in an unknown module and nothing else
# went wrong.
if [ $rc -ne 0 ] && grep -q "LeakSanitizer: detected memory leaks" "$tmp/app.log" &&
    ! grep -q -E "ERROR: AddressSanitizer|runtime error" "$tmp/app.log" &&
    ! grep -E "^ +#[0-9]+ 0x" "$tmp/app.log" | grep -v -E "__interceptor_|<unknown module>" |
    grep -q .; then
    echo "app_drag: exit $rc from leaks in unloaded driver modules only (Mesa), accepted"
    rc=0
fi
[ $rc -eq 0 ] || { echo "FAILED: the app exited with $rc" >&2; fails=$((fails + 1)); }
echo "app_drag: $((4 - fails)) passed, $fails failed"
test $fails -eq 0
