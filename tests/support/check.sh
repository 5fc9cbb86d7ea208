# check.sh - the shell tests' helpers (sourced by tests/cli/*.sh, tests/cross/*.sh).
# The test sets T (its scratch directory) and starts FAILS and CHECKS at 0.
# sh has no local variables: each helper uses its own prefix.

fail() {
    echo "FAIL: $*"
    FAILS=$((FAILS + 1))
}
ok() {
    CHECKS=$((CHECKS + 1))
}

# run NAME EXPECTED_RC CMD... : stdout to $T/NAME.out, stderr to $T/NAME.err
run() {
    r_name=$1
    r_want=$2
    shift 2
    "$@" >"$T/$r_name.out" 2>"$T/$r_name.err"
    r_got=$?
    if [ "$r_got" -ne "$r_want" ]; then
        fail "$r_name: exit $r_got, want $r_want: $*"
        sed 's/^/    /' "$T/$r_name.err" | head -5
        return 1
    fi
    ok
    return 0
}

# expect_in FILE TEXT NAME : FILE contains TEXT (fixed string)
expect_in() {
    if grep -F -q -- "$2" "$1"; then ok; else
        fail "$3: '$2' not in $(basename "$1"):"
        sed 's/^/    /' "$1" | head -5
    fi
}
