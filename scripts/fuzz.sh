#!/usr/bin/env bash
# make fuzz: builds the libFuzzer targets of tests/fuzz with clang into build-fuzz (ASan and
# UBSan on) and runs each for FUZZ_SECONDS seconds, then prints how many inputs each ran.
# The working corpus grows in build-fuzz/corpus/<target> (seeded from the committed
# tests/fuzz/corpus/<target>, which libFuzzer only reads); an input that crashes is written
# to tests/fuzz/crashes/<target>/ — fix the bug and commit the input, and the suite
# (ctest fuzz_regress) replays it from then on.
#   scripts/fuzz.sh [BUILD_DIR]   (environment: FUZZ_SECONDS, FUZZ_TARGETS, JOBS, FUZZ_ARGS)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-fuzz}
seconds=${FUZZ_SECONDS:-60}
read -r -a targets <<<"${FUZZ_TARGETS:-fuzz_preset fuzz_scene fuzz_set}"
read -r -a extra <<<"${FUZZ_ARGS:-}"

if [[ ! -f $build/CMakeCache.txt ]]; then
    CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DANTHESIS_FUZZ=ON
fi
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target "${targets[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
summary=()
total=0
failed=0
for t in "${targets[@]}"; do
    corpus=$build/corpus/$t
    crashes=tests/fuzz/crashes/$t
    log=$build/$t.log
    mkdir -p "$corpus" "$crashes"
    echo "fuzz: $t for ${seconds}s (log: $log)"
    status=0
    "$build/$t" "$corpus" "tests/fuzz/corpus/$t" -dict="tests/fuzz/$t.dict" \
        -max_total_time="$seconds" -timeout=25 -artifact_prefix="$crashes/" \
        -print_final_stats=1 "${extra[@]}" >"$log" 2>&1 || status=$?
    runs=$(sed -n 's/^Done \([0-9]*\) runs in \([0-9]*\) second.*/\1/p' "$log" | tail -n 1)
    secs=$(sed -n 's/^Done \([0-9]*\) runs in \([0-9]*\) second.*/\2/p' "$log" | tail -n 1)
    if ((status != 0)) || [[ -z $runs ]]; then
        failed=$((failed + 1))
        runs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$log" | tail -n 1)
        summary+=("$t: FOUND A BUG after ${runs:-?} runs (exit $status): $(grep -m 1 -o "Test unit written to .*" "$log" || echo "see $log")")
        tail -n 40 "$log" >&2
    else
        summary+=("$t: $runs runs in $secs s, corpus $(find "$corpus" -type f | wc -l) files")
    fi
    total=$((total + ${runs:-0}))
done
echo "fuzz: summary"
printf '  %s\n' "${summary[@]}"
echo "  total: $total runs"
if ((failed > 0)); then
    echo "fuzz: $failed target(s) crashed; the inputs are in tests/fuzz/crashes/" >&2
    exit 1
fi
