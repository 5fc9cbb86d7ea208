#!/bin/sh
# run_stages.sh - run `make check`'s stages in order, one line each with its
# duration and its tests, then a summary; stop at the first failing stage.
#
#   MAKE=make sh tests/run_stages.sh LOGDIR STAGE...
#
# Each STAGE is a make goal (check-stage-<name> in mk/check.mk) run as
# `$MAKE --no-print-directory check-stage-<name>`, its whole output in
# LOGDIR/<name>.log (the last lines are shown when it fails; `tail -f` the
# log to follow a stage).  Tests are counted from the
# "tests (...): N passed, M failed" lines that `make test` prints.  SIGINT or
# SIGTERM stops the running stage (all of it: it runs in its own process
# group) and ends the run with the summary so far.
set -u
make_cmd=${MAKE:-make}
logdir=$1
shift
mkdir -p "$logdir" || exit 2
t0=$(date +%s)
stages=0 passed=0 failed=0 pid=""
summary=""
fmt() { printf '%dm%02ds' $(($1 / 60)) $(($1 % 60)); }
# count N: the sum of the Nth number of the logged "tests" lines
count() {
    sed -n 's/^tests (.*): \([0-9]*\) passed, \([0-9]*\) failed$/\1 \2/p' "$2" |
        awk -v k="$1" '{s += $k} END {print s + 0}'
}
finish() { # finish RC WHAT
    printf '\n%s' "$summary"
    echo "check: $2 in $(fmt $(($(date +%s) - t0)))"
    echo "check: $passed passed, $failed failed"
    exit "$1"
}
stop() {
    [ -z "$pid" ] || { kill -TERM "-$pid" 2>/dev/null; wait "$pid" 2>/dev/null; }
    failed=$((failed + 1))
    finish 130 "interrupted in stage $current after $stages stages"
}
trap stop INT TERM
for s in "$@"; do
    current=$s
    t=$(date +%s)
    log=$logdir/$s.log
    echo "== stage $s (log $log)"
    # its own process group (setsid), so that stopping it reaches every job
    setsid $make_cmd --no-print-directory "check-stage-$s" >"$log" 2>&1 </dev/null &
    pid=$!
    wait "$pid"
    rc=$?
    pid=""
    case $rc in '' | *[!0-9]*) rc=1 ;; esac
    dt=$(($(date +%s) - t))
    p=$(count 1 "$log")
    f=$(count 2 "$log")
    passed=$((passed + p)) failed=$((failed + f)) stages=$((stages + 1))
    counts=""
    [ $((p + f)) -eq 0 ] || counts=" ($p passed, $f failed)"
    line=$(printf 'stage %-22s %8s  %s%s' "$s" "$(fmt $dt)" "$([ "$rc" -eq 0 ] && echo ok || echo FAILED)" "$counts")
    summary="$summary$line
"
    echo "$line"
    if [ "$rc" -ne 0 ]; then
        echo "-- last lines of $log:"
        tail -n 60 "$log"
        [ "$failed" -gt 0 ] || failed=1
        finish 1 "stage $s failed; $stages of $# stages run"
    fi
done
finish 0 "all $stages stages passed"
