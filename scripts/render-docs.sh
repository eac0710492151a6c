#!/usr/bin/env bash
# Re-renders the README's pictures of the default flower and of figs. 7.4/7.5 from the
# command-line renderer, so they can be brought up to date after a model or preset change.
# A documentation tool, not part of the test suite. POV-Ray and Blender pictures are made
# when those programs are installed (Blender is large; it is not in install-deps.sh).
#   scripts/render-docs.sh [RENDERER] [OUT_DIR]   (defaults: build/anthesis-render docs/images)
set -euo pipefail
R=${1:-build/anthesis-render}
OUT=${2:-docs/images}
P=assets/presets
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
[[ -x $R ]] || { echo "render-docs: no renderer at $R (run make first)" >&2; exit 1; }
mkdir -p "$OUT"
step() { echo "render-docs: $*"; }

step "sequence.png: frames 0, 80, 120, 160, 239 of the default preset"
for f in 0 80 120 160 239; do
    "$R" --frame "$f" --png "$TMP/seq_$f.png" --size 200x200
done
montage "$TMP"/seq_{0,80,120,160,239}.png -tile 5x1 -geometry +0+0 "$OUT/sequence.png"

step "species.png: the species presets at bud, half-open and open (frames 0, 120, 160)"
for p in sunflower daisy-13 rudbeckia head-21 cosmos anemone lily; do
    for f in 0 120 160; do
        "$R" --preset "$P/$p.json" --frame "$f" --png "$TMP/species_${p}_$f.png" --size 320x240
    done
done
montage "$TMP"/species_sunflower_{0,120,160}.png "$TMP"/species_daisy-13_{0,120,160}.png \
    "$TMP"/species_rudbeckia_{0,120,160}.png "$TMP"/species_head-21_{0,120,160}.png \
    "$TMP"/species_cosmos_{0,120,160}.png "$TMP"/species_anemone_{0,120,160}.png \
    "$TMP"/species_lily_{0,120,160}.png -tile 3x7 -geometry +0+0 "$OUT/species.png"

step "flower.png: the open default flower"
"$R" --frame last --png "$OUT/flower.png" --size 480x400

step "petal-control-net.png: one petal with its control net and points"
"$R" --set petals.count=1 --set render.control_net=true --set render.control_points=true \
    --frame 100 --png "$OUT/petal-control-net.png" --size 480x400

step "grow.gif: the whole animation"
"$R" --frames 0:239 --gif "$OUT/grow.gif" --size 200x150

step "fig-7-4-5.png: frame 150 of fig-7-4 (collisions detected, not avoided) and fig-7-5"
label() {  # label FILE TEXT
    convert "$1" -fill '#e0e0e0' -font DejaVu-Sans -pointsize 14 -gravity north \
        -annotate +0+8 "$2" "$1"
}
net=(--look plain --set render.control_net=true --set render.control_points=true --frame 150 --size 400x380)
"$R" --preset "$P/fig-7-4.json" --set collision.enabled=true --set collision.response=detect \
    "${net[@]}" --png "$TMP/fig-7-4.png" --state "$TMP/fig-7-4.json"
"$R" --preset "$P/fig-7-5.json" "${net[@]}" --png "$TMP/fig-7-5.png"
pairs=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['collisions']))" \
    "$TMP/fig-7-4.json")
label "$TMP/fig-7-4.png" "fig-7-4: $pairs petal pairs intersect (red: colliding regions)"
label "$TMP/fig-7-5.png" "fig-7-5: the GA holds growth, none intersect"
montage "$TMP/fig-7-4.png" "$TMP/fig-7-5.png" -tile 2x1 -geometry +0+0 "$OUT/fig-7-4-5.png"

step "scene-*.png: the 3x3 bed, the flower at the wall and the inflorescence, open"
"$R" --scene assets/scenes/bed-3x3.json --frame last --png "$OUT/scene-bed.png" --size 480x360
"$R" --scene assets/scenes/wall-13.json --frame last --view 215,40 --png "$OUT/scene-wall.png" \
    --size 480x360
"$R" --scene assets/scenes/inflorescence-21.json --frame last --png "$OUT/scene-inflorescence.png" \
    --size 480x360

if command -v povray >/dev/null; then
    step "povray-render.png: POV-Ray's render of frame 200"
    "$R" --frame 200 --pov "$TMP/f200.pov" --size 640x480
    (cd "$TMP" && povray +W640 +H480 +A -D +Of200.png f200.pov >/dev/null 2>&1)
    cp "$TMP/f200.png" "$OUT/povray-render.png"
fi
if command -v blender >/dev/null; then
    step "blender-obj.png: Blender's Cycles render of the open flower's OBJ"
    "$R" --frame last --obj "$TMP/flower.obj" --obj-seeds
    blender -b --python scripts/blender-render-obj.py -- "$TMP/flower.obj" "$OUT/blender-obj.png" \
        2>&1 | grep ANTHESIS || true
fi
if command -v blender >/dev/null && command -v chromium >/dev/null; then
    step "gltf-blender.png, gltf-browser.png: the default growth's glTF in Blender and in Chromium"
    "$R" --gltf "$TMP/grow.glb"
    "$R" --frame last --state "$TMP/last.json"
    blender -b --factory-startup -noaudio -P tests/gltf/blender_check.py -- "$TMP/grow.glb" \
        239="$TMP/last.json" --render "$OUT/gltf-blender.png" 2>&1 | grep ANTHESIS || true
    scripts/view-gltf.sh "$TMP/grow.glb" --out "$TMP/view" --no-open >/dev/null
    python3 -m http.server 8797 --bind 127.0.0.1 --directory "$TMP/view" >/dev/null 2>&1 &
    server=$!
    sleep 0.5
    chromium --headless=new --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader \
        --user-data-dir="$TMP/chromium" --window-size=640,480 --virtual-time-budget=20000 \
        --screenshot="$OUT/gltf-browser.png" "http://127.0.0.1:8797/index.html?t=9" >/dev/null 2>&1
    kill $server
fi
step "done: $OUT"
