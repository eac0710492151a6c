#!/usr/bin/env bash
# Every C++ source follows the committed .clang-format (fix with `make format`).
set -eu
cd "$(dirname "$0")/.."
files=$(find include src tests bench -name '*.cpp' -o -name '*.hpp' -o -name '*.inc' | sort)
if clang-format --dry-run --Werror $files; then
    echo "format: $(wc -w <<<"$files") files clean"
else
    echo "format: run 'make format'" >&2
    exit 1
fi
