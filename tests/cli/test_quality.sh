#!/bin/sh
# test_quality.sh - vvs calibrate's quality of a calibration, end to end:
# the live line per kept view, --until-good, the report's lines, the JSON
# "quality" object, --report DIR (pictures and index.md).
#
# Env: VVS_CLI (the built tool), VVS_BUILDDIR (scratch space).
# Checked (the synthetic stream "smooth": a 9x6 board that stays in the middle of
# the 640x480 frame, so the image corners are never covered):
# - a line per kept view on stderr ("kept K/N (frame F)"), the missing
#   regions named, the first views without a calibration yet;
# - --until-good with the cap reached says the rule does not hold, exit 0;
# - JSON: maps at 1 m and at infinity of VVS_CALIB_GRID rows x cols,
#   finite and positive; corner_px is the largest of the four corner cells;
#   the points per cell add up to the views' points; done agrees with the
#   missing list (no border region, no uncertainty); the centre is better
#   known than the corners;
# - --report DIR: four PNG files and index.md naming the definition; the
#   distortion picture's arrows whole inside its plot (2 px clear of the
#   frame: none past it, none cut by it);
# - errors: --until-good without a stream, a bad --good-px, --report to a
#   path that is a file: exit 2 with a message.
set -u
. "$(dirname "$0")/../support/check.sh"

CLI=${VVS_CLI:?set VVS_CLI to the vvs tool}
BD=${VVS_BUILDDIR:-build}
PY=/usr/bin/python3
T="$BD/quality-test.$$"
FAILS=0
CHECKS=0
B=chessboard:9x6:0.025

rm -rf "$T"
mkdir -p "$T" || exit 1
trap 'rm -rf "$T"' EXIT INT TERM

if [ ! -x "$PY" ]; then
    echo "test_quality.sh: $PY is needed to check the outputs"
    exit 1
fi

# live lines, the human report, the pictures
run live 0 "$CLI" calibrate --target "$B" --synthetic smooth --frames 6 --min-move 30 --until-good \
    --report "$T/rep" &&
    {
        expect_in "$T/live.err" "kept 1/6 (frame" live_first
        expect_in "$T/live.err" "no calibration yet" live_early
        expect_in "$T/live.err" "kept 6/6" live_last
        expect_in "$T/live.err" "missing: the image border" live_missing
        expect_in "$T/live.err" "the done rule does not hold after 6 views" live_until
        expect_in "$T/live.out" "uncertainty (mean-pcam, worst direction" human_unc
        expect_in "$T/live.out" "done: no; missing:" human_done
        for f in coverage uncertainty distortion residuals; do
            if [ "$(head -c 8 "$T/rep/$f.png" | od -An -c | tr -d ' \n')" = '211PNG\r\n032\n' ]; then
                ok
            else
                fail "report: $f.png is not a PNG"
            fi
        done
        # distortion.png: every arrow (its colour) whole inside the plot frame
        # (the longest dark rows and columns): not past it, not cut by it
        if "$PY" -c '
import sys, cv2, numpy as np
a = cv2.imread(sys.argv[1]).astype(int)
ink = np.all(a == (0x20, 0x20, 0x20), axis=-1)
y0, y1 = sorted(np.argsort(ink.sum(axis=1))[-2:])
x0, x1 = sorted(np.argsort(ink.sum(axis=0))[-2:])
ys, xs = np.nonzero(np.all(a == (0xB4, 0x5F, 0x1F), axis=-1))
ys, xs = ys[xs < x1 + 8], xs[xs < x1 + 8] # the legend sits right of the plot
gap = min((xs - x0).min(), (x1 - xs).min(), (ys - y0).min(), (y1 - ys).min())
assert gap >= 2, "an arrow %d px from the frame (%d..%d, %d..%d)" % (gap, x0, x1, y0, y1)
' "$T/rep/distortion.png" >"$T/arrows.py" 2>&1; then ok; else
            fail "distortion.png:"
            sed 's/^/    /' "$T/arrows.py" | head -5
        fi
        expect_in "$T/rep/index.md" "mean-pcam" index_def
        expect_in "$T/rep/index.md" "![uncertainty](uncertainty.png)" index_pic
    }

# the JSON
run json 0 "$CLI" calibrate --target "$B" --synthetic smooth --frames 8 --min-move 30 --json &&
    if "$PY" -c '
import json, sys
r = json.load(open(sys.argv[1]))
q = r["quality"]
u = q["uncertainty"]
assert "mean-pcam" in u["definition"], u["definition"]
rows, cols = u["grid"]["rows"], u["grid"]["cols"]
m1, mi = u["maps"]
assert m1["distance_m"] == 1 and mi["distance_m"] == "infinity", (m1["distance_m"], mi["distance_m"])
for m in (m1, mi):
    g = m["worst_px"]
    assert len(g) == rows and all(len(row) == cols for row in g)
    assert all(v > 0 and v < 100 for row in g for v in row)
    corners = [g[0][0], g[0][-1], g[-1][0], g[-1][-1]]
    assert abs(m["corner_px"] - max(corners)) < 1e-12, m["corner_px"]
    assert abs(m["max_px"] - max(v for row in g for v in row)) < 1e-12
    assert g[rows // 2][cols // 2] < m["corner_px"]
c = q["coverage"]
npts = sum(sum(row) for row in c["points_per_cell"])
assert npts == r["n_points"], (npts, r["n_points"])
assert c["views"] == 8 and c["border_cells"] == 2 * (rows + cols) - 4
border = ("corner", "edge", "uncertainty")
assert q["done"] == (not any(any(b in x for b in border) for x in q["missing"])), q
assert q["done"] is False and "top-left corner" in q["missing"]
assert abs(q["max_corner_px"] - 0.2) < 1e-6
print("corners %.3f px at 1 m, %.3f px at infinity, centre %.3f px; border cells %d/%d" % (
    m1["corner_px"], mi["corner_px"], m1["worst_px"][rows // 2][cols // 2],
    c["border_cells_covered"], c["border_cells"]))
' "$T/json.out" >"$T/json.py" 2>&1; then
        ok
        sed 's/^/  quality: /' "$T/json.py"
    else
        fail "json quality:"
        sed 's/^/    /' "$T/json.py" | head -20
    fi
[ -s "$T/json.err" ] && fail "--json: the live lines went to stderr" || ok

# errors
: >"$T/afile"
run bad_until 2 "$CLI" calibrate --points /dev/null --until-good &&
    expect_in "$T/bad_until.err" "need a frame source" bad_until_msg
run bad_until_img 2 "$CLI" calibrate --target "$B" "$T/afile" --until-good &&
    expect_in "$T/bad_until_img.err" "need a frame source" bad_until_img_msg
run bad_good 2 "$CLI" calibrate --target "$B" --synthetic smooth --frames 3 --good-px 0 &&
    expect_in "$T/bad_good.err" "--good-px: pixels > 0" bad_good_msg
run bad_report 2 "$CLI" calibrate --target "$B" --synthetic smooth --frames 4 --min-move 30 --report "$T/afile" &&
    expect_in "$T/bad_report.err" "cannot create the directory" bad_report_msg

echo "test_quality.sh: $CHECKS checks passed, $FAILS failed"
[ "$FAILS" -eq 0 ]
