# The shell tests' tally (sourced): check DESCRIPTION COMMAND... counts a pass or prints
# FAILED and counts a failure; the test ends with the counts in $passes and $fails.
fails=0
passes=0
check() { # description, condition...
    local what=$1
    shift
    if "$@"; then
        passes=$((passes + 1))
    else
        echo "FAILED: $what" >&2
        fails=$((fails + 1))
    fi
}
