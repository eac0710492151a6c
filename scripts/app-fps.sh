#!/usr/bin/env bash
# The app's frame rate and where the frame time goes, repeatably: runs the real app in a
# 1280x800 window under a fresh Xvfb (software OpenGL where there is no GPU), with the
# panel open (a fresh panel layout), through its hidden --benchmark-frames option, once
# playing the animation and once paused, and prints each stage's mean and worst ms and
# the frames per second (target: MODEL.md §15; the numbers in docs/BENCHMARKS.md, "The app",
# come from here).
#
#   scripts/app-fps.sh [-b BUILD_DIR] [-n FRAMES] [-m "play paused step"] [APP OPTIONS...]
#
#   scripts/app-fps.sh                                   the default flower (build/)
#   scripts/app-fps.sh -b build-app -n 600
#   scripts/app-fps.sh -m play --scene assets/scenes/bed-3x3.json
#   scripts/app-fps.sh -m slider --full-view      the view never lowered (the baseline)
#
# Modes: play (the animation at its own pace, 20 frames a second by default), paused (the
# first frame, nothing changing), step (a new animation frame every app frame: the worst
# case of playing). Needs xvfb-run (scripts/install-deps.sh installs it).
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
frames=300
modes="play paused"
while [ $# -gt 0 ]; do # our options first; the rest (from the first other) is the app's
    case $1 in
    -b) build=$2 && shift 2 ;;
    -n) frames=$2 && shift 2 ;;
    -m) modes=$2 && shift 2 ;;
    -h | --help)
        sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
        exit 0
        ;;
    *) break ;;
    esac
done
app=$build/anthesis
[ -x "$app" ] || { echo "app-fps: no $app (build it first: make)" >&2; exit 2; }
command -v xvfb-run >/dev/null || { echo "app-fps: needs xvfb-run (scripts/install-deps.sh)" >&2; exit 2; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
for mode in $modes; do
    # A fresh config: the panel in its default place and size, open.
    XDG_CONFIG_HOME="$tmp/config-$mode" XDG_STATE_HOME="$tmp/state-$mode" xvfb-run -a -s "-screen 0 1280x800x24" \
        "$app" --benchmark-frames "$frames" --benchmark-mode "$mode" "$@" \
        >"$tmp/out" 2>"$tmp/err"
    rc=$?
    cat "$tmp/out"
    if [ $rc -ne 0 ]; then
        echo "app-fps: the app failed ($rc) in mode $mode:" >&2
        cat "$tmp/err" >&2
        status=1
    fi
    echo
done
exit $status
