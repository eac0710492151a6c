#!/usr/bin/env bash
# Every library header compiles on its own: it includes what it uses, and nothing it needs
# reaches it only through whoever included it first. Usage: headers.sh [compiler [eigen dir]]
# (CMake passes its own; g++ and /usr/include/eigen3 by default).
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
