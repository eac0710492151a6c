#!/usr/bin/env bash
# Determinism across the front ends (tests/determinism.cpp holds the library's side): both
# programs are thin shells over the same simulation, so anthesis-render --hash and the
# app's --print-hash (which sets its flower up as for the window, then prints the hash
# without opening one) print the committed golden hash of the default preset at frame 239;
# a scene prints the same hash on every frame whatever its thread count (1, 2 or 4, set by
# --set threads=N), from anthesis-render and from the app. The app's option needs no
# display; this test is skipped (77) only when a program is missing.
set -u
bin=$1
scenes=$(cd "$(dirname "$0")/../assets/scenes" && pwd)
# The default preset after its 240 frames, as in tests/determinism.cpp (kDefault, frame
# 239). Update both ONLY when a change to the simulation's results is intended.
golden="state hash frame 239: a01438399bb1c709"
for program in anthesis-render anthesis; do
    if [ ! -x "$bin/$program" ]; then
        echo "determinism: skipped: $bin/$program is not built"
        exit 77
    fi
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/support/check.sh"
hint="if the simulation's results were meant to change, update the golden hash here and in tests/determinism.cpp"

out=$("$bin/anthesis-render" --frame 239 --hash)
check "anthesis-render --frame 239 --hash exits 0" test $? -eq 0
echo "anthesis-render: $out"
check "anthesis-render prints the golden hash of frame 239 ('$out', committed '$golden'; $hint)" \
    test "$out" = "$golden"
out=$("$bin/anthesis-render" --frame last --hash)
check "anthesis-render --frame last prints frame 239's golden hash ('$out')" test "$out" = "$golden"

out=$(env -u DISPLAY -u WAYLAND_DISPLAY "$bin/anthesis" --print-hash 239)
check "anthesis --print-hash 239 exits 0 without a display" test $? -eq 0
echo "anthesis:        $out"
check "the app prints the golden hash of frame 239 ('$out', committed '$golden'; $hint)" \
    test "$out" = "$golden"

# A line per frame of a range; a different frame, a different hash.
"$bin/anthesis-render" --frames 0:3 --hash >"$tmp/range.txt"
check "--frames 0:3 --hash exits 0" test $? -eq 0
check "a line per frame" test "$(grep -cE '^state hash frame [0-3]: [0-9a-f]{16}$' "$tmp/range.txt")" -eq 4
check "each frame its own hash" test "$(cut -d' ' -f5 "$tmp/range.txt" | sort -u | wc -l)" -eq 4
out=$("$bin/anthesis-render" --frame 239 --hash --set petals.growth.length.final=1.61)
check "a changed parameter changes the hash ('$out')" test "$out" != "$golden"

# A scene: every frame's hash the same on 1, 2 and 4 threads (frames 0..119 of bed-3x3,
# where its flowers open and meet), and the app's scene at frame 119 the same again.
for threads in 1 2 4; do
    "$bin/anthesis-render" --scene "$scenes/bed-3x3.json" --set threads=$threads \
        --set animation.frames=120 --frames 0:119 --hash >"$tmp/scene-$threads.txt"
    check "anthesis-render --scene, $threads threads, exits 0" test $? -eq 0
done
check "a scene hash per frame" test "$(grep -c '^state hash frame' "$tmp/scene-1.txt")" -eq 120
for threads in 2 4; do
    check "the scene on $threads threads hashes as on 1, every frame" \
        cmp -s "$tmp/scene-1.txt" "$tmp/scene-$threads.txt"
done
out=$(env -u DISPLAY -u WAYLAND_DISPLAY "$bin/anthesis" --scene "$scenes/bed-3x3.json" \
    --set threads=2 --set animation.frames=120 --print-hash last)
check "anthesis --scene --print-hash exits 0" test $? -eq 0
check "the app's scene hashes as anthesis-render's ('$out')" \
    test "$out" = "$(tail -1 "$tmp/scene-1.txt")"

echo "determinism: $passes passed, $fails failed"
test $fails -eq 0
