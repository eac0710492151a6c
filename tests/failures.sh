#!/usr/bin/env bash
# Failures, injected, from the command line: a full disk (ANTHESIS_INJECT_WRITE_FAILURE,
# the seam in src/io/atomic_file.cpp) and an unwritable folder for every export, OSMesa
# refusing its context (ANTHESIS_GL_VERSION), presets and scenes from a newer Anthesis.
# Each must exit as the CLI does for bad output (2; 1 when rendering fails), say in one
# line what failed and why, keep the file that was there and leave no temporary file.
set -u
bin=$1
tmp=$(mktemp -d)
chmod 755 "$tmp"  # an unprivileged user reads the folders below (the unwritable case)
trap 'chmod -R u+w "$tmp"; rm -rf "$tmp"' EXIT
source "$(dirname "$0")/support/check.sh"
no_leftovers() { # folder: no temporary or partial file in it
    ! ls "$1" | grep -q -e '\.tmp-' -e '\.partial'
}

cat >"$tmp/two.json" <<'JSON'
{
  "version": 1,
  "animation": { "frames": 3, "interval": 0.05 },
  "flowers": [
    { "preset": "default", "position": [-3, 0, 0] },
    { "preset": "default", "position": [3, 0, 0] }
  ],
  "obstacles": [ { "shape": "sphere", "centre": [0, 4, 1], "radius": 1.5 } ]
}
JSON

# Every export of anthesis-render: name, file name, options (TARGET: the file written).
exports=(
    "png|f.png|--png TARGET --size 64x48"
    "obj|f.obj|--frame 12 --obj TARGET --obj-seeds"
    "state|f.json|--frame 6 --state TARGET"
    "gif|f.gif|--frames 0:5 --gif TARGET --size 64x48"
    "pov|f.pov|--frame 12 --pov TARGET --size 64x48"
    "scene-state|s.json|--scene $tmp/two.json --frame last --state TARGET"
    "scene-obj|s.obj|--scene $tmp/two.json --frame last --obj TARGET"
)
render() { # options with TARGET, target, extra env...: runs anthesis-render, sets out and rc
    local options=${1//TARGET/$2}
    shift 2
    # shellcheck disable=SC2086
    out=$(env "$@" "$bin/anthesis-render" $options 2>&1)
    rc=$?
}
# A write that fails: exit 2, one line naming the file and the reason, the old file kept
# byte-identical, no temporary file.
expect_failure() { # what, target, reason, kept copy
    check "$1 exits 2" test $rc -eq 2
    check "$1 names the file and why" test "$out" = "anthesis-render: $2: cannot write: $3"
    check "$1: one line" test "$(wc -l <<<"$out")" -eq 1
    check "$1 keeps the old file" cmp -s "$4" "$2"
    check "$1 leaves no temporary file" no_leftovers "$(dirname "$2")"
}

if [ "$(id -u)" -ne 0 ]; then
    as_user=()  # folder permissions stop us
elif command -v setpriv >/dev/null; then
    as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups)  # root ignores them: nobody
else
    as_user=none
fi

for entry in "${exports[@]}"; do
    IFS='|' read -r name file options <<<"$entry"
    dir="$tmp/$name"
    mkdir -p "$dir/good"
    # With room: written, and its size known.
    render "$options" "$dir/good/$file"
    check "$name with room exits 0" test $rc -eq 0
    size=$(stat -c %s "$dir/good/$file" 2>/dev/null || echo 0)
    check "$name with room written" test "$size" -gt 1
    target="$dir/$file"
    printf 'the previous %s\n' "$name" >"$target"
    cp "$target" "$dir/kept"

    # A full disk: from the first byte, then half way through the file.
    render "$options" "$target" ANTHESIS_INJECT_WRITE_FAILURE=ENOSPC
    expect_failure "$name on a full disk" "$target" "No space left on device" "$dir/kept"
    render "$options" "$target" ANTHESIS_INJECT_WRITE_FAILURE=ENOSPC:$((size / 2))
    expect_failure "$name on a disk full half way" "$target" "No space left on device" "$dir/kept"

    # An unwritable folder.
    if [ "$as_user" != none ]; then
        chmod 555 "$dir"
        out=$("${as_user[@]}" "$bin/anthesis-render" ${options//TARGET/$target} 2>&1)
        rc=$?
        chmod 755 "$dir"
        expect_failure "$name in an unwritable folder" "$target" "Permission denied" "$dir/kept"
    fi
done
if [ "$as_user" = none ]; then
    echo "failures: running as root without setpriv: the unwritable-folder cases are skipped" >&2
fi

# A sequence on a disk that fills up: the frames before are written, the one it fills on
# keeps its old file (as do those after, never reached), and the message names that frame.
mkdir -p "$tmp/seq/good"
"$bin/anthesis-render" --frames 0:4 --state "$tmp/seq/good/s_%d.json"
for k in 0 1 2 3 4; do
    printf 'the previous frame %d\n' $k >"$tmp/seq/s_$k.json"
    cp "$tmp/seq/s_$k.json" "$tmp/seq/kept_$k"
done
room=$(($(stat -c %s "$tmp/seq/good/s_0.json") + $(stat -c %s "$tmp/seq/good/s_1.json") + 100))
render "--frames 0:4 --state $tmp/seq/s_%d.json" "" ANTHESIS_INJECT_WRITE_FAILURE=ENOSPC:$room
expect_failure "sequence filling the disk" "$tmp/seq/s_2.json" "No space left on device" \
    "$tmp/seq/kept_2"
check "frames before it written" cmp -s "$tmp/seq/good/s_1.json" "$tmp/seq/s_1.json"
check "frames after it untouched" cmp -s "$tmp/seq/kept_4" "$tmp/seq/s_4.json"

# A malformed injection setting is refused, not ignored.
render "--state TARGET" "$tmp/x.json" ANTHESIS_INJECT_WRITE_FAILURE=ENOSPACE
check "bad injection setting exits 2" test $rc -eq 2
check "bad injection setting named" grep -q "ANTHESIS_INJECT_WRITE_FAILURE='ENOSPACE': expected" <<<"$out"
check "bad injection setting writes nothing" test ! -e "$tmp/x.json"

# OSMesa refusing the context: one line, exit 1, nothing written (the OBJ neither).
mkdir -p "$tmp/gl"
for outputs in "--png $tmp/gl/f.png --obj $tmp/gl/f.obj" "--frames 0:3 --gif $tmp/gl/f.gif"; do
    out=$(ANTHESIS_GL_VERSION=9.9 "$bin/anthesis-render" $outputs 2>&1)
    rc=$?
    check "no GL context exits 1 ($outputs)" test $rc -eq 1
    check "no GL context said ($outputs)" test "$out" = "anthesis-render: rendering failed: OSMesa cannot create an OpenGL 9.9 core context (needs Mesa's OSMesa with llvmpipe, libosmesa6, giving OpenGL 3.3 core or later)"
    check "no GL context writes nothing ($outputs)" test -z "$(ls "$tmp/gl")"
done

# A preset and a scene from a newer Anthesis: refused with a message saying so.
sed 's/"version": 1/"version": 2/' "$(dirname "$0")/../assets/presets/default.json" >"$tmp/newer.json"
out=$("$bin/anthesis-render" --preset "$tmp/newer.json" --state "$tmp/newer-state.json" 2>&1)
check "newer preset exits 2" test $? -eq 2
check "newer preset said" test "$out" = "anthesis-render: $tmp/newer.json: 'version': this preset is from a newer Anthesis (preset version 2); this Anthesis reads preset version 1 (update Anthesis to open it)"
check "newer preset writes nothing" test ! -e "$tmp/newer-state.json"
sed 's/"version": 1/"version": 2/' "$tmp/two.json" >"$tmp/newer-scene.json"
out=$("$bin/anthesis-render" --scene "$tmp/newer-scene.json" --state "$tmp/newer-state.json" 2>&1)
check "newer scene exits 2" test $? -eq 2
check "newer scene said" test "$out" = "anthesis-render: $tmp/newer-scene.json: 'version': this scene is from a newer Anthesis (scene version 2); this Anthesis reads scene version 1 (update Anthesis to open it)"
check "newer scene writes nothing" test ! -e "$tmp/newer-state.json"

# The app's own file, its panel layout (imgui.ini, saved at exit), on a full disk: said on
# stderr naming the file and why, the old layout kept. Needs a virtual display.
if command -v xvfb-run >/dev/null; then
    config="$tmp/config"
    mkdir -p "$config"
    app() { # extra env...: the app for 30 frames under Xvfb, its stderr in out
        out=$(env XDG_CONFIG_HOME="$config" XDG_STATE_HOME="$config/state" "$@" xvfb-run -a -s "-screen 0 640x480x24" \
            "$bin/anthesis" --benchmark-frames 30 2>&1 >/dev/null | grep -v '^xvfb-run')
    }
    app
    check "app saves its layout" test -s "$config/anthesis/imgui.ini"
    cp "$config/anthesis/imgui.ini" "$tmp/layout-kept"
    app ANTHESIS_INJECT_WRITE_FAILURE=ENOSPC
    check "app layout on a full disk said" grep -qx "anthesis: $config/anthesis/imgui.ini: cannot write: No space left on device" <<<"$out"
    check "app layout on a full disk kept" cmp -s "$tmp/layout-kept" "$config/anthesis/imgui.ini"
    check "app layout leaves no temporary file" no_leftovers "$config/anthesis"
else
    echo "failures: no xvfb-run: the app's layout case is skipped" >&2
fi

echo "failures: $passes passed, $fails failed"
test $fails -eq 0
