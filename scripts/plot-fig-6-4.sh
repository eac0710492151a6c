#!/usr/bin/env bash
# Thesis fig. 6.4 as a plot: the tip row's distance from the base, frame by frame, with
# the length growth force alone (physics) against the length growth curve itself (the
# kinematic model). Needs gnuplot (a documentation tool only: apt-get install gnuplot-nox).
# Usage: scripts/plot-fig-6-4.sh [OUT.png]   (default docs/images/fig-6-4-curve.png)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/images/fig-6-4-curve.png}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
preset=assets/presets/fig-6-4.json
build/anthesis-render --preset "$preset" --frames 0:159 --state "$tmp/p_%03d.json"
build/anthesis-render --preset "$preset" --frames 0:159 --state "$tmp/k_%03d.json" \
    --set physics.enabled=false
python3 - "$tmp" >"$tmp/tips.dat" <<'PY'
import json, math, sys
d = sys.argv[1]
def tip(path):
    s = json.load(open(path))
    p = s["petals"][0]["control_points"]
    return s["time"], sum(math.dist(p[12 + j], p[0]) for j in range(4)) / 4
for f in range(160):
    t, physics = tip(f"{d}/p_{f:03d}.json")
    _, curve = tip(f"{d}/k_{f:03d}.json")
    print(t, physics, curve)
PY
gnuplot <<GP
set terminal pngcairo size 640,400 background rgb "#21232b"
set output "$out"
set border lc rgb "#c8c8c8"
set key top left textcolor rgb "#e0e0e0"
set xlabel "time (s)" textcolor rgb "#e0e0e0"
set ylabel "tip row distance from the base (cm)" textcolor rgb "#e0e0e0"
set title "fig. 6.4: length growth force only" textcolor rgb "#e0e0e0"
set grid lc rgb "#505050"
plot "$tmp/tips.dat" using 1:3 with lines lw 6 lc rgb "#5a8fd0" title "length growth curve", \
     "" using 1:2 every 4 with points pt 7 ps 0.8 lc rgb "#f06a90" title "the petal's tips (mass-spring net)"
GP
echo "wrote $out"
