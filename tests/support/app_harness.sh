# Driving the real app under Xvfb with xdotool and reading its pixels with ImageMagick:
# shared by tests/app_drag.sh, tests/app_ga.sh and scripts/screenshot-app.sh. Source it;
# the caller sets $tmp (a scratch folder) and, once the app runs, $pid.

view=820x780+460+10 # the 3-D view right of the panel

# Reports, stops the app and exits (a caller may define its own fail before sourcing).
if ! declare -F fail >/dev/null; then
    fail() {
        echo "FAILED: $*" >&2
        kill "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
        exit 1
    }
fi

harness_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

shot() { import -window root "$tmp/$1.png"; }
# Pixels of region WxH+X+Y of shot $1 meeting an -fx condition (counted by pixels.py:
# ImageMagick's -fx took 10 to 50 s a region).
count() { "$harness_dir/pixels.py" count "$tmp/$1.png" "$2" "$3"; }
# The bounding box (WxH+X+Y within the region) of those pixels; nothing when there are none.
box() { "$harness_dir/pixels.py" box "$tmp/$1.png" "$2" "$3"; }
# Pixels that differ (beyond 10 %) between shots $1 and $2 in region $3.
differ() {
    convert "$tmp/$1.png" -crop "$3" +repage "$tmp/a.png"
    convert "$tmp/$2.png" -crop "$3" +repage "$tmp/b.png"
    compare -metric AE -fuzz 10% "$tmp/a.png" "$tmp/b.png" null: 2>&1 | cut -d' ' -f1
}
press() { # keys held a moment: a press and release within one frame is lost
    xdotool keydown "$@"
    sleep 0.15
    xdotool keyup "$@"
}
away() { xdotool mousemove 1270 790; } # off the flower and the panel: nothing highlighted

# Waits for the app's window (the app already started, its pid in $pid).
wait_window() {
    for i in $(seq 1 80); do
        sleep 0.25
        xdotool search --name '^Anthesis' >/dev/null 2>&1 && return 0
        kill -0 "$pid" 2>/dev/null || fail "the app exited before opening its window"
    done
    fail "the app opened no window"
}
# Waits until the flower is drawn in the view (a sanitizer build draws a few frames a
# second), at most $1 half-seconds; the last shot is $tmp/start.png.
wait_flower() {
    local petal=0
    for i in $(seq 1 "${1:-120}"); do
        sleep 0.5
        shot start
        petal=$(count start "$view" '(r > g && r >= b && r > 0.3) ? 1 : 0')
        [ "$petal" -gt 2000 ] && return 0
        kill -0 "$pid" 2>/dev/null || fail "the app exited before drawing the flower"
    done
    fail "no flower drawn ($petal petal px)"
}
# Waits (up to $1 s, default 30) until the view stops changing: two shots a second apart
# the same in region $2 (default the view). The worker may still be computing the frames
# up to the one shown, and a changing view is drawn lowered (view_quality.hpp) until it
# has been still a moment. Leaves the last shot as "still".
wait_still() {
    local region=${2:-$view}
    shot still
    for i in $(seq 1 "${1:-30}"); do
        sleep 1
        cp "$tmp/still.png" "$tmp/still-before.png"
        shot still
        [ "$(differ still-before still "$region")" = 0 ] && return 0
        kill -0 "$pid" 2>/dev/null || fail "the app exited while its view was changing"
    done
    fail "the view was still changing after ${1:-30} s"
}
# The topmost control-point marker in the view of shot $1: the first row of its yellow
# fill (the marker colour, #FFCC26), the fill's centre about 3 px below that. Sets cx and
# cy; fails (returns 1) when there is none above y = 610.
topmost_marker() {
    local box top xs first x_mean
    convert "$tmp/$1.png" -crop "$view" +repage -fuzz 12% -fill white -opaque '#FFCC26' \
        -fill black +opaque white "$tmp/mask.png"
    box=$(convert "$tmp/mask.png" -format '%@' info: 2>/dev/null) # WxH+X+Y of the white
    [[ "$box" =~ ^[0-9]+x[0-9]+\+[0-9]+\+[0-9]+$ ]] || return 1
    top=${box##*+}
    [ "${box%%x*}" -lt 820 ] && [ "$top" -lt 600 ] || return 1
    xs=$(convert "$tmp/mask.png" -crop "820x1+0+$top" +repage txt:- |
        awk -F'[,:]' '/#FFFFFF/ { print $1 }')
    first=$(echo "$xs" | head -n 1)
    x_mean=$(echo "$xs" | awk -v f="$first" '$1 <= f + 6 { s += $1; n++ } END { printf "%d", s / n + 0.5 }')
    cx=$((460 + x_mean))
    cy=$((10 + top + 3))
}
# Ctrl+Q (and "Don't save" when the app asks about unsaved edits), then the app's exit status in $app_rc (its output in $tmp/app.log). Under
# LeakSanitizer, Mesa's GLX driver (loaded with dlopen and gone by the time the leak
# report is written, so only "<unknown module>" is left of it) is reported at exit. That is
# not ours: it is accepted (status 0) when every leaked frame is in an unknown module and
# nothing else went wrong.
quit_app() {
    press ctrl+q
    for i in $(seq 1 40); do
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.25
        # Unsaved edits (a K, a slider): the app asks first; D is "Don't save".
        [ "$i" = 8 ] && press d
    done
    if kill -0 "$pid" 2>/dev/null; then
        fail "the app did not quit on Ctrl+Q"
    fi
    wait "$pid" && app_rc=0 || app_rc=$? # (also under set -e)
    if [ $app_rc -ne 0 ] && grep -q "LeakSanitizer: detected memory leaks" "$tmp/app.log" &&
        ! grep -q -E "ERROR: AddressSanitizer|runtime error" "$tmp/app.log" &&
        ! grep -E "^ +#[0-9]+ 0x" "$tmp/app.log" | grep -v -E "__interceptor_|<unknown module>" |
        grep -q .; then
        echo "exit $app_rc from leaks in unloaded driver modules only (Mesa), accepted"
        app_rc=0
    fi
}

# The outer half of a test: skips (77) without the tools, then runs the test script again
# inside xvfb-run with a fresh config (the user's panel layout and recent files stay out
# of it) as SCRIPT BIN --inside TMP; shows the app's output on failure and copies the
# screenshots to $SHOTS_DIR where that is set. Usage: run_in_xvfb NAME SHOTS_DIR SCRIPT BIN
run_in_xvfb() {
    local name=$1 shots=$2 script=$3 bin=$4 status outer
    for tool in xvfb-run xdotool import convert compare; do
        if ! command -v "$tool" >/dev/null; then
            echo "$name: skipped: needs $tool (scripts/install-deps.sh installs it)"
            exit 77
        fi
    done
    outer=$(mktemp -d)
    XDG_CONFIG_HOME="$outer/config" XDG_STATE_HOME="$outer/state" xvfb-run -a -s "-screen 0 1280x800x24" \
        "$script" "$bin" --inside "$outer"
    status=$?
    if [ $status -ne 0 ] && [ -f "$outer/app.log" ]; then
        echo "$name: the app's output:" >&2
        cat "$outer/app.log" >&2
    fi
    if [ -n "$shots" ]; then # keep the screenshots to look at
        mkdir -p "$shots" && cp "$outer"/*.png "$shots"/ 2>/dev/null
    fi
    rm -rf "$outer"
    exit $status
}
