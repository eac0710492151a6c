#!/usr/bin/env bash
# Installs every Debian 12 package that Anthesis needs to build, test, benchmark and run.
# Idempotent: packages already installed are skipped, and apt-get runs only when
# something is missing. Uses sudo when not run as root.
set -euo pipefail

packages=(
    # toolchain
    build-essential cmake pkg-config clang-format
    # simulation library
    libeigen3-dev
    # app: window, GUI, maths
    libglfw3-dev libglm-dev libimgui-dev libgl-dev
    # headless rendering and image/GIF output
    libosmesa6-dev libstb-dev libgif-dev
    # presets and state files, command line
    nlohmann-json3-dev libcli11-dev
    # independent surface evaluator (tests, benchmarks), convex-hull tests (collision)
    libosd-dev libccd-dev libfcl-dev
    # tests and benchmarks
    catch2 libbenchmark-dev
    # make fuzz: clang 14 and its libFuzzer runtime (libclang_rt.fuzzer)
    clang libclang-rt-14-dev
    # running and looking at the app without a monitor
    xvfb xauth x11-apps imagemagick libgl1-mesa-dri xdotool
    # counting a screenshot's pixels in the app tests (tests/support/pixels.py)
    python3
    # an independent renderer of the POV-Ray export, in tests and behind the app's Render button
    povray
    # the animated glTF export (tinygltf writes it), and its consumers in the suite: Blender
    # imports it headless (its glTF importer needs numpy), Chromium shows it through three.js
    # (scripts/view-gltf.sh)
    libtinygltf-dev blender python3-numpy chromium
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done
# Node.js and npm (the glTF validator, three.js for the browser view): a machine that has
# them from elsewhere keeps its own; Debian's otherwise.
if ! command -v npm >/dev/null; then
    missing+=(nodejs npm)
fi

sudo=()
if [[ $(id -u) -ne 0 ]]; then
    sudo=(sudo)
fi
if ((${#missing[@]} == 0)); then
    echo "install-deps: all ${#packages[@]} packages present"
else
    echo "install-deps: installing ${missing[*]}"
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Dear ImGui's GLFW and OpenGL3 backends are compiled from the sources that libimgui-dev
# ships under /usr/share/doc; images that drop /usr/share/doc lose them.
if [[ ! -f /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_glfw.cpp ]]; then
    echo "install-deps: /usr/share/doc/libimgui-dev/examples/backends is missing;" \
        "reinstall libimgui-dev with /usr/share/doc kept (check /etc/dpkg/dpkg.cfg.d for path-exclude)" >&2
    exit 1
fi

# The npm packages of scripts/web (package-lock.json pins them), into scripts/web/node_modules:
# again only when the lock file changed since they were installed.
web="$(cd "$(dirname "$0")" && pwd)/web"
if [[ ! -f "$web/node_modules/.package-lock.json" || "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]]; then
    echo "install-deps: npm packages of scripts/web (gltf-validator, three)"
    npm ci --prefix "$web" --no-audit --no-fund --loglevel=error
fi
