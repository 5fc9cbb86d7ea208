#!/bin/sh
# run_stages.sh - run `make check`'s stages in order, one line each with its
# duration and its tests, then a summary; stop at the first failing stage.
#
#   MAKE=make sh tests/run_stages.sh LOGDIR STAGE...
#
# Each STAGE is a make goal (check-stage-<name> in mk/check.mk) run as
# `$MAKE --no-print-directory check-stage-<name>`; its whole output goes to
# the terminal and to LOGDIR/<name>.log.  Tests are counted from the
# "tests (...): N passed, M failed" lines that `make test` prints.
set -u
make_cmd=${MAKE:-make}
logdir=$1
shift
mkdir -p "$logdir"
t0=$(date +%s)
stages=0 passed=0 failed=0
summary=""
fmt() { printf '%dm%02ds' $(($1 / 60)) $(($1 % 60)); }
for s in "$@"; do
    t=$(date +%s)
    echo "== stage $s"
    log=$logdir/$s.log
    # the stage's status, not tee's, through a file (POSIX sh has no pipefail)
    { $make_cmd --no-print-directory "check-stage-$s" 2>&1; echo $? > "$log.rc"; } | tee "$log"
    rc=$(cat "$log.rc")
    rm -f "$log.rc"
    dt=$(($(date +%s) - t))
    p=$(sed -n 's/^tests (.*): \([0-9]*\) passed, \([0-9]*\) failed$/\1/p' "$log" | awk '{s += $1} END {print s + 0}')
    f=$(sed -n 's/^tests (.*): \([0-9]*\) passed, \([0-9]*\) failed$/\2/p' "$log" | awk '{s += $1} END {print s + 0}')
    passed=$((passed + p)) failed=$((failed + f)) stages=$((stages + 1))
    counts=""
    [ $((p + f)) -eq 0 ] || counts=" ($p passed, $f failed)"
    line=$(printf 'stage %-22s %8s  %s%s' "$s" "$(fmt $dt)" "$([ "$rc" -eq 0 ] && echo ok || echo FAILED)" "$counts")
    summary="$summary$line
"
    echo "$line"
    if [ "$rc" -ne 0 ]; then
        failed=$((failed > 0 ? failed : 1))
        printf '\n%s' "$summary"
        echo "check: stage $s failed (log $log); $stages of $# stages run in $(fmt $(($(date +%s) - t0)))"
        echo "check: $passed passed, $failed failed"
        exit 1
    fi
done
printf '\n%s' "$summary"
echo "check: all $stages stages passed in $(fmt $(($(date +%s) - t0))); test executables and scripts:"
echo "check: $passed passed, $failed failed"
