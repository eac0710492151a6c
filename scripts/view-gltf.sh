#!/usr/bin/env bash
# Shows an exported growth (anthesis-render --gltf FILE.glb) in a browser, through three.js:
# writes a small page beside a copy of the file into a folder, serves it on localhost (a
# browser does not load ES modules or the .glb from file://) and opens it. three.js comes
# from scripts/web/node_modules (scripts/install-deps.sh installs it): nothing is fetched.
#
#   scripts/view-gltf.sh FILE.glb [--out DIR] [--port N] [--no-open]
#
# --out DIR: where the page goes (default: a new folder under ${TMPDIR:-/tmp});
# --no-open: write the page and stop (no server, no browser);
# otherwise it serves DIR on 127.0.0.1:PORT (default 8765) until Ctrl+C and opens the page
# with $BROWSER, xdg-open or chromium. In the page: drag to turn, scroll to zoom, Space plays
# or pauses, the arrows step half a second, ?t=SECONDS holds the animation at that time.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
usage() { echo "usage: scripts/view-gltf.sh FILE.glb [--out DIR] [--port N] [--no-open]" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
file="$1"; shift
out="" port=8765 open=1
while [[ $# -gt 0 ]]; do
    case "$1" in
        --out) [[ $# -ge 2 ]] || usage; out="$2"; shift 2 ;;
        --port) [[ $# -ge 2 && "$2" =~ ^[0-9]+$ ]] || usage; port="$2"; shift 2 ;;
        --no-open) open=0; shift ;;
        *) usage ;;
    esac
done
if [[ ! -f "$file" ]]; then
    echo "view-gltf: $file: no such file" >&2
    exit 1
fi
if [[ "$(head -c 4 "$file")" != "glTF" ]]; then
    echo "view-gltf: $file: not a binary glTF file (.glb)" >&2
    exit 1
fi
three="$here/web/node_modules/three"
if [[ ! -f "$three/build/three.module.js" ]]; then
    echo "view-gltf: three.js is not installed under $here/web/node_modules: run scripts/install-deps.sh" >&2
    exit 1
fi
[[ -n "$out" ]] || out="$(mktemp -d "${TMPDIR:-/tmp}/anthesis-view.XXXXXX")"
mkdir -p "$out/three/build" "$out/three/examples/jsm/loaders" "$out/three/examples/jsm/utils" \
    "$out/three/examples/jsm/controls"
cp "$three/build/three.module.js" "$three/build/three.core.js" "$out/three/build/"
cp "$three/examples/jsm/loaders/GLTFLoader.js" "$out/three/examples/jsm/loaders/"
cp "$three/examples/jsm/utils/BufferGeometryUtils.js" "$three/examples/jsm/utils/SkeletonUtils.js" \
    "$out/three/examples/jsm/utils/"
cp "$three/examples/jsm/controls/OrbitControls.js" "$out/three/examples/jsm/controls/"
cp "$here/web/view.html" "$out/index.html"
cp "$file" "$out/flower.glb"
echo "view-gltf: wrote $out/index.html"
((open)) || exit 0

url="http://127.0.0.1:$port/index.html"
python3 -m http.server "$port" --bind 127.0.0.1 --directory "$out" >/dev/null 2>&1 &
server=$!
trap 'kill $server 2>/dev/null' EXIT INT TERM
sleep 0.5
if ! kill -0 "$server" 2>/dev/null; then
    echo "view-gltf: cannot serve on port $port (in use? give --port N)" >&2
    exit 1
fi
echo "view-gltf: serving $url (Ctrl+C stops)"
if [[ -n "${BROWSER:-}" ]]; then
    "$BROWSER" "$url" >/dev/null 2>&1 &
elif command -v xdg-open >/dev/null; then
    xdg-open "$url" >/dev/null 2>&1 &
elif command -v chromium >/dev/null; then
    chromium "$url" >/dev/null 2>&1 &
fi
wait "$server"
