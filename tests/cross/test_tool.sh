#!/bin/sh
# test_tool.sh - the vvs tool cross-built for an ARM Linux board, with its
# JPEG and PNG libraries, run under qemu-user: it reads and writes both
# formats and calibrates from rendered images to the host tool's result.
#
# Env: HOST_CLI (the host's vvs), CROSS_CLI (the cross-built vvs),
#      CROSS_RUN (how to run it, e.g. "qemu-aarch64 -L /usr/aarch64-linux-gnu"),
#      VVS_BUILDDIR (scratch space).
# Bounds: the cross tool's calibration equals the host tool's on the same
# images to SAME_REL (relative, px py u0 v0 k1 k2 and the RMS): both run the
# same code with -ffp-contract=off, only libm may differ by an ulp; and it is
# right: px, py within CAL_F of the truth, u0, v0 within CAL_C px.
set -u
. "$(dirname "$0")/../support/check.sh"
HOST=${HOST_CLI:?set HOST_CLI}
CROSS=${CROSS_CLI:?set CROSS_CLI}
RUN=${CROSS_RUN:?set CROSS_RUN}
BD=${VVS_BUILDDIR:-build}
PY=/usr/bin/python3
T="$BD/cross-tool-test.$$"
SAME_REL=1e-9
CAL_F=0.003
CAL_C=2.0
FAILS=0
CHECKS=0
rm -rf "$T"
mkdir -p "$T" || exit 1
trap 'rm -rf "$T"' EXIT
trap 'exit 130' INT TERM
# shellcheck disable=SC2086  # CROSS_RUN is a command line
run help 0 $RUN "$CROSS" detect --help
for f in PNG JPEG; do
    ok
    grep -q "this build reads .*$f" "$T/help.out" || fail "the cross-built tool does not read $f: $(grep 'this build reads' "$T/help.out")"
done

run truth 0 "$HOST" synth -o "$T/unused.pts" --views 1 --truth "$T/truth.yaml" --json
B=chessboard:9x6:0.025
i=0
for look in 0.50,10,0,0 0.50,25,90,-10 0.50,25,200,5 0.55,40,45,0 0.55,40,135,15 0.45,15,320,20; do
    case $i in 0|2|4) ext=png ;; *) ext=jpg ;; esac
    run "render_$i" 0 $RUN "$CROSS" render --target "$B" --camera "$T/truth.yaml" --look "$look" \
        --noise 2 --blur 0.7 --seed "$i" -o "$T/view$i.$ext"
    i=$((i + 1))
done
run cal_cross 0 $RUN "$CROSS" calibrate --target "$B" "$T"/view?.* --json
run cal_host 0 "$HOST" calibrate --target "$B" "$T"/view?.* --json

ok
if ! "$PY" -c '
import json, sys
c, h, t = (json.load(open(p)) for p in sys.argv[1:4])
same, calf, calc = map(float, sys.argv[4:7])
assert c["status"] == "ok" and h["status"] == "ok"
pairs = [(c["intrinsics"][k], h["intrinsics"][k]) for k in ("px", "py", "u0", "v0")]
pairs += [(c["distortion"][k], h["distortion"][k]) for k in ("k1", "k2")]
pairs += [(c["rms_px"], h["rms_px"])]
worst = max(abs(a - b) / max(abs(b), 1e-300) for a, b in pairs)
assert worst <= same, "cross vs host: relative difference %g: %s" % (worst, pairs)
for k in ("px", "py"):
    e = abs(c["intrinsics"][k] - t["intrinsics"][k]) / t["intrinsics"][k]
    assert e < calf, "%s relative error %g" % (k, e)
for k in ("u0", "v0"):
    e = abs(c["intrinsics"][k] - t["intrinsics"][k])
    assert e < calc, "%s error %g px" % (k, e)
print("cross vs host: largest relative difference %.3g over px py u0 v0 k1 k2 rms; px %.3f rms %.4f px" %
      (worst, c["intrinsics"]["px"], c["rms_px"]))
' "$T/cal_cross.out" "$T/cal_host.out" "$T/truth.out" $SAME_REL $CAL_F $CAL_C >"$T/cmp.py" 2>&1; then
    fail "compare:"
    sed 's/^/    /' "$T/cmp.py"
else
    sed 's/^/  /' "$T/cmp.py"
fi
echo "test_tool.sh: $CHECKS checks, $FAILS failed"
[ "$FAILS" -eq 0 ] && echo "tests (cross tool): 1 passed, 0 failed" || echo "tests (cross tool): 0 passed, 1 failed"
[ "$FAILS" -eq 0 ]
