#!/bin/sh
# test_mrcal_uncertainty.sh - vvs calibrate's projection uncertainty map
# (the JSON's quality.uncertainty) against mrcal's own on the same problem
# (tests/cli/interop/mrcal_uncertainty.py: same observations, same model,
# same noise sigma, no regularisation; mrcal.projection_uncertainty,
# worst-direction sigma, at 1 m and at infinity).
#
# Env: VVS_CLI (the built tool), VVS_BUILDDIR (scratch space), VVS_REAL.
# Cases: the default synth views (brown k1 k2 p1 p2, 640x480, 12 views,
# 0.2 px) and brown:full (k3 free: mrcal's OPENCV5) at 1280x960.
# Bounds: every cell's ratio vvs/mrcal within 1 +- WORST_TOL, their median
# within 1 +- MED_TOL, and mrcal, started from vvs's solution, moves the
# intrinsics by at most SOL_TOL relative (to max(1, |value|)).  Measured:
# double, ratio 1 +- 1e-11 (8e-12 px), solutions 1.2e-16 apart; float (its
# solve stops short of the optimum), median within 2.5e-5, every cell within
# 1.1e-3, solutions 3.2e-4 apart (brown:full's k3).  The bounds are tight enough that wrong maps fail: vvs's map
# scaled by 1.3 or by 1/2 (a factor 2 lost), and the intrinsics-only
# uncertainty (the poses' covariance left out).
# A missing mrcal skips with a message (make check installs it: mk/deps.mk,
# group test).
set -u
. "$(dirname "$0")/../support/check.sh"

CLI=${VVS_CLI:?set VVS_CLI to the vvs tool}
BD=${VVS_BUILDDIR:-build}
PY=/usr/bin/python3
CMP="$(dirname "$0")/interop/mrcal_uncertainty.py"
T="$BD/mrcal-uncertainty.$$"
FAILS=0
CHECKS=0
if [ "${VVS_REAL:-double}" = float ]; then
    MED_TOL=1e-3 WORST_TOL=5e-3 SOL_TOL=1e-3
else
    MED_TOL=1e-6 WORST_TOL=1e-6 SOL_TOL=1e-9
fi
export MED_TOL WORST_TOL SOL_TOL

if ! "$PY" -c 'import mrcal' 2>/dev/null; then
    echo "SKIP: test_mrcal_uncertainty.sh: '$PY -c \"import mrcal\"' fails (apt-get install python3-mrcal)"
    exit 0
fi
rm -rf "$T"
mkdir -p "$T" || exit 1
trap 'rm -rf "$T"' EXIT INT TERM

# compare NAME WANT_RC [--vvs-map WRONG]: $T/NAME.pts and its calibration
compare() {
    c_name=$1
    c_want=$2
    shift 2
    "$PY" "$CMP" "$T/$c_name.pts" "$T/$c_name.out" "$@" >"$T/$c_name.cmp$#" 2>&1
    c_rc=$?
    if [ "$c_rc" -eq "$c_want" ]; then
        ok
        [ "$c_want" -eq 0 ] && sed "s/^/  $c_name: /" "$T/$c_name.cmp$#"
    else
        fail "$c_name $*: exit $c_rc, want $c_want:"
        sed 's/^/    /' "$T/$c_name.cmp$#" | head -10
    fi
}

run synth_default 0 "$CLI" synth -o "$T/default.pts"
run default 0 "$CLI" calibrate --points "$T/default.pts" --json && {
    compare default 0
    compare default 3 --vvs-map scale:1.3
    compare default 3 --vvs-map scale:0.5
    compare default 3 --vvs-map intrinsics-only
}
run synth_full 0 "$CLI" synth -o "$T/full.pts" --model brown:full --image 1280x960
run full 0 "$CLI" calibrate --points "$T/full.pts" --model brown:full --json && compare full 0

echo "test_mrcal_uncertainty.sh: $CHECKS checks passed, $FAILS failed"
[ "$FAILS" -eq 0 ]
