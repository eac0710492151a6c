#!/usr/bin/env bash
# The glTF export checked by real consumers (README: "The growth as glTF"): the Khronos
# glTF-Validator on the default flower, fig. 7.5, the life cycle (falling petals) and the
# bed-3x3 scene; Blender's own importer, headless, on the default flower and the life cycle
# (every petal vertex at the first, middle and last keyframe within 1e-4 of the flower's size
# of the state file's surface); and headless Chromium showing scripts/view-gltf.sh's page
# (three.js) at the first and the last time, the flower drawn and grown between them, and
# playing by itself from its start.
# tests/gltf/consumers.sh BUILD_DIR
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
bin="$1"
source "$here/../support/check.sh"
tmp="$(mktemp -d)"
server=""
trap '[[ -n "$server" ]] && kill $server 2>/dev/null; rm -rf "$tmp"' EXIT
render() { "$bin/anthesis-render" "$@" 2>>"$tmp/render.err"; }

# The four files, and (in the same runs) the state files of the frames Blender is checked at.
render --gltf "$tmp/default.glb" --frames 0:239 --state "$tmp/default_%d.json"
check "default flower exported" test -s "$tmp/default.glb"
render --preset "$root/assets/presets/fig-7-5.json" --gltf "$tmp/fig-7-5.glb" --gltf-step 4
check "fig. 7.5 exported" test -s "$tmp/fig-7-5.glb"
render --preset "$root/assets/presets/life-cycle.json" --gltf "$tmp/life.glb" --gltf-step 3 \
    --frames 0:599 --state "$tmp/life_%d.json"
check "life cycle exported" test -s "$tmp/life.glb"
render --scene "$root/assets/scenes/bed-3x3.json" --gltf "$tmp/bed.glb" --gltf-step 12
check "bed-3x3 exported" test -s "$tmp/bed.glb"
check "the life cycle's petals have fallen at its last frame" \
    grep -q '"detached": true' "$tmp/life_599.json"
cat "$tmp/render.err"

# The validator: 0 errors on each.
for f in default fig-7-5 life bed; do
    out=$(node "$here/validate.js" "$tmp/$f.glb" 2>&1)
    echo "$out"
    check "glTF-Validator: 0 errors in $f" test $? -eq 0 -a -n "$out"
done

# Blender: one object per organ, the growth as shape keys, the petals where the state says.
# (Keyframe K of the life cycle, exported every 3rd frame and its last, holds frame 3K.)
blender_check() {
    blender -b --factory-startup -noaudio -P "$here/blender_check.py" -- "$@" 2>&1 |
        grep "^ANTHESIS" >"$tmp/blender.out"
    local rc=${PIPESTATUS[0]}
    cat "$tmp/blender.out"
    return $rc
}
blender_check "$tmp/default.glb" 0="$tmp/default_0.json" 120="$tmp/default_120.json" \
    239="$tmp/default_239.json" --organs petal_0,petal_1,petal_2,petal_3,petal_4,stem,florets_1
check "Blender imports the default flower, its petals where the state files say" test $? -eq 0
check "Blender sees each organ as an object" grep -q "ANTHESIS objects: [2-9][0-9] " "$tmp/blender.out"
blender_check "$tmp/life.glb" 0="$tmp/life_0.json" 100="$tmp/life_300.json" \
    200="$tmp/life_599.json" --organs petal_0,stem
check "Blender imports the life cycle, its fallen petals where the state files say" test $? -eq 0

# Chromium: the page of scripts/view-gltf.sh, served on localhost, at the first and the last
# time; the flower's pixels (those not of the sky's colour) counted in each.
"$root/scripts/view-gltf.sh" "$tmp/default.glb" --out "$tmp/view" --no-open >/dev/null
check "view-gltf.sh writes its page" test -s "$tmp/view/index.html" -a -s "$tmp/view/flower.glb"
port=$((20000 + RANDOM % 20000))
python3 -m http.server "$port" --bind 127.0.0.1 --directory "$tmp/view" >/dev/null 2>&1 &
server=$!
sleep 0.5
shot() { # png, query, virtual ms (Chromium's clock runs only while the page is idle)
    timeout 120 chromium --headless=new --no-sandbox --use-angle=swiftshader \
        --enable-unsafe-swiftshader --user-data-dir="$tmp/chromium" --window-size=480,360 \
        --virtual-time-budget="$3" --screenshot="$1" \
        "http://127.0.0.1:$port/index.html?$2" >/dev/null 2>&1
}
shot "$tmp/first.png" "bare&t=0" 30000
shot "$tmp/last.png" "bare&t=11.95" 30000
shot "$tmp/playing.png" "bare" 7000 # played from its start for some 7 s of the page's clock
check "Chromium screenshot at the first time" test -s "$tmp/first.png"
check "Chromium screenshot at the last time" test -s "$tmp/last.png"
flower() { # pixels far from the sky's #9fb6cf
    python3 "$here/../support/pixels.py" count "$1" 480x360+0+0 \
        "max(abs(r-0.624),max(abs(g-0.714),abs(b-0.812))) > 0.12"
}
first=$(flower "$tmp/first.png")
last=$(flower "$tmp/last.png")
echo "Chromium: the flower covers $first pixels at 0 s and $last at 11.95 s"
check "the browser draws the bud" test "${first:-0}" -gt 200
check "the flower grows between the two times (3x the pixels)" test "${last:-0}" -gt $((3 * ${first:-0}))
playing=$(flower "$tmp/playing.png")
echo "Chromium: playing by itself, $playing pixels after some 7 s"
check "the page plays the growth: part-grown after 7 s" \
    test "${playing:-0}" -gt $((3 * ${first:-0} / 2)) -a "${playing:-0}" -lt "${last:-0}"

echo "gltf consumers: $passes passed, $fails failed"
test $fails -eq 0
