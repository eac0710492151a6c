#!/usr/bin/env bash
# The real app in a real window under Xvfb: it starts, draws the petal right of the panel,
# and draws the panel. Looks at a screenshot of the root window once the open flower shows
# (8,600 petal pixels: 5 % of the half-size region checked below).
set -u
bin=$1
if ! command -v xvfb-run >/dev/null || ! command -v xwd >/dev/null || ! command -v convert >/dev/null; then
    echo "app_smoke: needs xvfb-run, xwd and convert (scripts/install-deps.sh installs them)" >&2
    exit 1
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pixels=$(cd "$(dirname "$0")" && pwd)/support/pixels.py
# The worker computes the frames up to the last while the window shows the newest one it
# has: wait (up to a minute, for the sanitizer builds) until the open flower is drawn, and
# the view still long enough to be drawn in full (view_quality.hpp), then take the shot.
xvfb-run -a -s "-screen 0 1280x800x24" bash -c "
    XDG_STATE_HOME='$tmp/state' '$bin/anthesis' --look plain --frame last --set render.control_points=true >'$tmp/app.log' 2>&1 &
    pid=\$!
    for i in \$(seq 1 120); do
        sleep 0.5
        xwd -root -silent >'$tmp/shot.xwd'
        convert '$tmp/shot.xwd' -sample 50% '$tmp/wait.png'
        if [ \"\$('$pixels' count '$tmp/wait.png' 430x400+210+0 'r > g && r >= b && r > 0.3')\" -gt 8600 ]; then
            sleep 1
            xwd -root -silent >'$tmp/shot.xwd'
            break
        fi
    done
    kill \$pid 2>/dev/null
    wait \$pid 2>/dev/null
    exit 0"
# Analysed at half size (nearest-neighbour, so colours are not mixed): -fx is slow.
convert "$tmp/shot.xwd" -sample 50% "$tmp/shot.png" || { echo "app_smoke: no screenshot" >&2; cat "$tmp/app.log" >&2; exit 1; }
[ -n "${ANTHESIS_SMOKE_SHOT:-}" ] && convert "$tmp/shot.xwd" "$ANTHESIS_SMOKE_SHOT"

fraction() { # region, fx condition: share of pixels in region meeting it
    convert "$tmp/shot.png" -crop "$1" +repage -fx "$2" -format '%[fx:mean]' info:
}
petal=$(fraction 430x400+210+0 '(r>g && r>=b && r>0.3) ? 1 : 0')
markers=$(fraction 430x400+210+0 '(r>0.8 && g>0.6 && b<0.35) ? 1 : 0')
panel=$(fraction 180x300+8+20 '(abs(r-0.06)<0.05 && abs(g-0.06)<0.05 && abs(b-0.06)<0.05) ? 1 : 0')
echo "app_smoke: petal share $petal, marker share $markers, panel background share $panel"
fails=0
awk "BEGIN{exit !($petal > 0.05)}" || { echo "FAILED: no petal in the window" >&2; fails=$((fails + 1)); }
awk "BEGIN{exit !($markers > 0.0005)}" || { echo "FAILED: no control-point markers" >&2; fails=$((fails + 1)); }
awk "BEGIN{exit !($panel > 0.2)}" || { echo "FAILED: no panel" >&2; fails=$((fails + 1)); }
if [ $fails -ne 0 ]; then cat "$tmp/app.log" >&2; fi
echo "app_smoke: $((3 - fails)) passed, $fails failed"
test $fails -eq 0
