#!/usr/bin/env bash
# Every library header compiles on its own: it includes what it uses, and nothing it needs
# reaches it only through whoever included it first. Usage: headers.sh [compiler [eigen dir]]
# (CMake passes its own; g++ and /usr/include/eigen3 by default). The growth model and the
# physics must not reach libccd (below).
set -eu
cd "$(dirname "$0")/.."
cxx=${1:-g++}
eigen=${2:-/usr/include/eigen3}
headers=$(find include/anthesis -name '*.hpp' | sort)
check() {
    echo "#include \"${1#include/}\"" |
        "$cxx" -std=c++20 -fsyntax-only -Iinclude -isystem "$eigen" -x c++ - 2>&1 ||
        echo "headers: $1 does not compile on its own"
}
export -f check
export cxx eigen
failed=$(xargs -n 1 -P "$(nproc)" bash -c 'check "$0"' <<<"$headers")
if [ -n "$failed" ]; then
    echo "$failed" >&2
    exit 1
fi
echo "headers: $(wc -w <<<"$headers") headers compile on their own"

# The growth model and the physics reach no collision detection (libccd): only the bud's
# nesting (bud_nesting.hpp), the collision headers and what uses them do. hull_query.hpp
# reaching it shows the test can see it.
reaches_ccd() {
    echo "#include \"anthesis/$1\"" |
        "$cxx" -std=c++20 -E -Iinclude -isystem "$eigen" -x c++ - 2>/dev/null |
        grep -q 'ccd/ccd\.h"'
}
if ! reaches_ccd hull_query.hpp; then
    echo "headers: hull_query.hpp does not reach <ccd/ccd.h>: the test below sees nothing" >&2
    exit 1
fi
light="parameters.hpp kinematic_growth.hpp petal_targets.hpp petal_step.hpp petal_forces.hpp
       petal_physics.hpp"
for h in $light; do
    if reaches_ccd "$h"; then
        echo "headers: $h reaches <ccd/ccd.h> (collision detection)" >&2
        exit 1
    fi
done
echo "headers: $(wc -w <<<"$light") headers reach no collision detection"
