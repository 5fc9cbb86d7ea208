#!/usr/bin/python3
"""mrcal_uncertainty.py - vvs's projection uncertainty map against mrcal's own.

usage: mrcal_uncertainty.py POINTS.pts CALIBRATE.json [--vvs-map scale:X | intrinsics-only]

POINTS.pts: the views vvs calibrated (planar boards on a regular grid, as
`vvs synth` writes them); CALIBRATE.json: `vvs calibrate --points POINTS.pts
--json` of them (brown model: k1 k2 p1 p2 [k3], free k3 or fixed at 0).

The same problem is set up in mrcal (2.x): LENSMODEL_OPENCV4 (k3 fixed at 0)
or LENSMODEL_OPENCV5, the intrinsics in the same order (fx fy cx cy k1 k2 p1
p2 [k3] = vvs's px py u0 v0 k1 k2 p1 p2 [k3]), one stationary camera at the
reference and a board frame per view (frames_rt_toref = vvs's cMo: theta-u
and translation), every corner at weight 1, no regularisation, no outlier
rejection.  mrcal.optimize starts from vvs's solution; the script reports
how far it moved (intrinsics, RMS).  Then mrcal.projection_uncertainty
(what='worstdirection-stdev', mrcal 2.x's mean-pcam propagation of the
intrinsics and every frame) at the cell centres of vvs's grid, at the
distance of vvs's map (the point distance_m along the unprojected ray) and
atinfinity=True, with observed_pixel_uncertainty = vvs's noise_sigma_px (the
residual's sqrt(ssr / dof); mrcal would take the residuals' plain std).

--vvs-map replaces vvs's maps by a wrong one, to show that the bounds catch
it: scale:X multiplies them by X; intrinsics-only is the uncertainty of the
intrinsics alone (the marginal covariance of the intrinsics, poses left out
of the projection: mrcal's Jacobian, inverted densely here).

Prints one line per map: ratio vvs / mrcal over the grid (median, min, max),
the worst absolute difference (px), the four image corners; a line with the
solutions' difference.  With the environment variables MED_TOL (median
ratio within 1 +- MED_TOL), WORST_TOL (every cell's ratio within 1 +-
WORST_TOL) and SOL_TOL (relative intrinsics difference), exits 3 when a
bound fails (1: bad input).
"""
import json
import os
import sys

import numpy as np
import mrcal


def read_pts(path):
    """{view name: (N, 5) array of X Y Z u v}, in file order, and the image size."""
    views, order, size, cur = {}, [], None, None
    for line in open(path):
        w = line.split("#")[0].split()
        if not w:
            continue
        if w[0] == "image":
            size = (int(w[1]), int(w[2]))
        elif w[0] == "view":
            cur = views.setdefault(w[1], [])
            order.append(w[1])
        elif cur is not None and len(w) == 5:
            cur.append([float(x) for x in w])
    return {k: np.array(v) for k, v in views.items()}, order, size


def board_grid(pts):
    """The views' object points on a regular planar grid: spacing, cols, rows
    and each point's (row, col)."""
    allp = np.concatenate(list(pts.values()))
    if np.any(np.abs(allp[:, 2]) > 1e-12):
        sys.exit("mrcal_uncertainty.py: the object points are not planar (Z != 0)")
    xy = allp[:, :2]
    d = np.abs(np.diff(np.unique(np.round(xy[:, 0], 6)))) # micrometres
    s = d[d > 1e-9].min()
    cols = int(round((xy[:, 0].max()) / s)) + 1
    rows = int(round((xy[:, 1].max()) / s)) + 1
    idx = {}
    for name, p in pts.items():
        ij = np.round(p[:, :2] / s).astype(int)
        if np.any(np.abs(ij * s - p[:, :2]) > 1e-6 * s) or ij.min() < 0: # float builds write float
            sys.exit("mrcal_uncertainty.py: the object points are not on a grid at the origin")
        idx[name] = ij
    return s, cols, rows, idx


def problem(pts, order, size, cal):
    """mrcal.optimize's inputs for vvs's problem, seeded with vvs's solution."""
    s, cols, rows, idx = board_grid(pts)
    d = cal["distortion"]
    free_k3 = "k3" not in cal["fixed"]
    lens = "LENSMODEL_OPENCV5" if free_k3 else "LENSMODEL_OPENCV4"
    if cal["model"] != "brown" or any(f in cal["fixed"] for f in ("px", "py", "u0", "v0", "k1", "k2",
                                                                 "p1", "p2")):
        sys.exit("mrcal_uncertainty.py: a brown calibration with free px py u0 v0 k1 k2 p1 p2 only")
    if not free_k3 and d["k3"] != 0:
        sys.exit("mrcal_uncertainty.py: k3 held at a non-zero value")
    intr = list(cal["intrinsics"].values()) + [d[k] for k in ("k1", "k2", "p1", "p2")]
    if free_k3:
        intr.append(d["k3"])
    poses = {v["name"]: v["pose"] for v in cal["views"]}
    obs = np.zeros((len(order), rows, cols, 3))
    obs[..., 2] = -1.0 # a corner not seen is an outlier to mrcal
    frames = np.zeros((len(order), 6))
    for i, name in enumerate(order):
        ij = idx[name]
        obs[i, ij[:, 1], ij[:, 0], :2] = pts[name][:, 3:]
        obs[i, ij[:, 1], ij[:, 0], 2] = 1.0
        t = poses[name]
        frames[i] = t[3:] + t[:3] # mrcal rt: rotation vector, then translation
    return dict(intrinsics=np.array([intr], dtype=float),
                extrinsics_rt_fromref=np.zeros((0, 6)),
                frames_rt_toref=frames,
                points=None,
                observations_board=obs,
                indices_frame_camintrinsics_camextrinsics=np.array(
                    [[i, 0, -1] for i in range(len(order))], dtype=np.int32),
                observations_point=None,
                indices_point_camintrinsics_camextrinsics=None,
                lensmodel=lens,
                imagersizes=np.array([size], dtype=np.int32),
                calibration_object_spacing=s,
                do_optimize_intrinsics_core=True,
                do_optimize_intrinsics_distortions=True,
                do_optimize_extrinsics=True, # there are none
                do_optimize_frames=True,
                do_optimize_calobject_warp=False,
                do_apply_outlier_rejection=False,
                do_apply_regularization=False,
                verbose=False)


def intrinsics_only(inputs, pcam, sigma):
    """Worst-direction sigma of projecting pcam with the intrinsics alone
    uncertain (their marginal covariance from mrcal's Jacobian)."""
    _, _, Jp, _ = mrcal.optimizer_callback(**inputs)
    J = Jp.toarray()
    cov = np.linalg.inv(J.T @ J) # packed state
    lens, intr = inputs["lensmodel"], inputs["intrinsics"][0]
    _, _, dq_di = mrcal.project(pcam, lens, intr, get_gradients=True)
    dq = np.zeros(dq_di.shape[:-1] + (J.shape[1],))
    i0 = mrcal.state_index_intrinsics(0, **inputs)
    dq[..., i0:i0 + len(intr)] = dq_di
    mrcal.unpack_state(dq, **inputs) # the packed state is in the denominator
    var = np.einsum("...ai,ij,...bj->...ab", dq, cov, dq) * sigma * sigma
    return mrcal.worst_direction_stdev(var)


def main():
    argv = sys.argv[1:]
    wrong = None
    if len(argv) == 4 and argv[2] == "--vvs-map":
        wrong = argv[3]
        argv = argv[:2]
    if len(argv) != 2:
        sys.exit(__doc__.split("\n\n")[1])
    pts, order, size = read_pts(argv[0])
    cal = json.load(open(argv[1]))
    u = cal["quality"]["uncertainty"]
    sigma = u["noise_sigma_px"]
    inputs = problem(pts, order, size, cal)
    seed = inputs["intrinsics"][0].copy()
    stats = mrcal.optimize(**inputs)
    x = stats["x"][:mrcal.num_measurements_boards(**inputs)]
    rms_pt = np.sqrt(np.sum(x * x) / (x.size / 2)) # per point, as vvs's rms_px
    rel = np.max(np.abs(inputs["intrinsics"][0] - seed) / np.maximum(1.0, np.abs(seed)))
    print("solution: %s, mrcal moved vvs's intrinsics by %.3g relative (worst of %d), RMS %.6f px "
          "(vvs %.6f px)" % (inputs["lensmodel"], rel, len(seed), rms_pt, cal["rms_px"]))
    model = mrcal.cameramodel(optimization_inputs=inputs, icam_intrinsics=0)
    W, H = size
    rows, cols = u["grid"]["rows"], u["grid"]["cols"]
    c, r = np.meshgrid(np.arange(cols), np.arange(rows))
    q = np.stack(((c + 0.5) * W / cols - 0.5, (r + 0.5) * H / rows - 0.5), axis=-1)
    lens, intr = model.intrinsics()
    v = mrcal.unproject(q, lens, intr, normalize=True)
    med_tol = float(os.environ.get("MED_TOL", "inf"))
    worst_tol = float(os.environ.get("WORST_TOL", "inf"))
    bad = rel > float(os.environ.get("SOL_TOL", "inf"))
    for m in u["maps"]:
        inf = m["distance_m"] == "infinity"
        dist = 1.0 if inf else float(m["distance_m"])
        theirs = mrcal.projection_uncertainty(v * dist, model, atinfinity=inf,
                                              what="worstdirection-stdev",
                                              observed_pixel_uncertainty=sigma)
        ours = np.array(m["worst_px"])
        if wrong == "intrinsics-only":
            ours = intrinsics_only(inputs, v * dist, sigma)
        elif wrong is not None:
            ours = ours * float(wrong.split(":")[1])
        ratio = ours / theirs
        corner = [(0, 0), (0, -1), (-1, 0), (-1, -1)]
        print("%s: vvs/mrcal median %.6f min %.6f max %.6f; worst |diff| %.3g px; corners vvs %s mrcal %s px"
              % ("infinity" if inf else "%g m" % dist, np.median(ratio), ratio.min(), ratio.max(),
                 np.abs(ours - theirs).max(), " ".join("%.4f" % ours[k] for k in corner),
                 " ".join("%.4f" % theirs[k] for k in corner)))
        bad |= abs(np.median(ratio) - 1.0) > med_tol or np.abs(ratio - 1.0).max() > worst_tol
    if bad:
        print("mrcal_uncertainty.py: outside the bounds (MED_TOL %g, WORST_TOL %g, SOL_TOL %s)"
              % (med_tol, worst_tol, os.environ.get("SOL_TOL", "inf")))
        sys.exit(3)


if __name__ == "__main__":
    main()
