#!/usr/bin/env bash
# Every test case's name can be run by ctest: catch_discover_tests makes one ctest test per
# Catch test case, named after it, and a ';' in a name is CMake's list separator, so such a
# case became two ctest tests whose filters matched nothing and passed without running it.
#   tests/test_names.sh BUILD_DIR
set -u
build=$1
status=0
for binary in anthesis-tests anthesis-app-tests; do
    [ -x "$build/$binary" ] || continue
    # (Catch's --list exits with the number of names listed.)
    names=$("$build/$binary" --list-test-names-only)
    [ -n "$names" ] || { echo "test_names: $binary listed no tests" >&2; exit 1; }
    bad=$(printf '%s\n' "$names" | grep -F ';')
    if [ -n "$bad" ]; then
        echo "test_names: $binary has test names with ';', which ctest cannot run:" >&2
        printf '%s\n' "$bad" | sed 's/^/  /' >&2
        status=1
    fi
done
[ $status -eq 0 ] && echo "test_names: no test name has a ';'"
exit $status
