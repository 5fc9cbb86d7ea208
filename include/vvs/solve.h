/* vvs/solve.h - options and report shared by the VVS solvers.
 *
 * Theory.  The residual is e = p(cMo, xi) - p_d (eq. 2), p the modelled
 * pixels, p_d the observed ones.  One VVS iteration computes the interaction
 * matrix H (eq. 5, 9) and the velocity V = -lambda (H^T H + mu D)^-1 H^T e,
 * D = diag(H^T H).  mu = 0 and a fixed gain lambda is the paper's control law
 * (eq. 7, VVS_STEP_GAIN); the default VVS_STEP_LM keeps lambda = 1 and adapts
 * mu (Levenberg-Marquardt damping of the VVS step): a step that does not
 * lower the error is refused and retried more damped, so the loop also
 * converges from starts where the fixed-gain law diverges.
 *
 * Stopping (the paper's rule): the mean squared error per point,
 * E = sum |e_i|^2 / N in pixels^2, changes by less than tol between two
 * iterations, or the step is negligible next to the parameters.
 */
#ifndef VVS_SOLVE_H
#define VVS_SOLVE_H

#include "vvs/types.h"
#include "vvs/error.h"
#include "vvs/camera.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vvs_step {
    VVS_STEP_LM = 0,  /* adaptive damping (default) */
    VVS_STEP_GAIN = 1 /* the paper's fixed gain, no damping */
} vvs_step;

typedef enum vvs_term {
    VVS_TERM_NONE = 0,
    VVS_TERM_CONVERGED = 1, /* error change below tol (or negligible step) */
    VVS_TERM_MAX_ITER = 2,  /* iteration budget spent */
    VVS_TERM_DIVERGED = 3,  /* error grew without bound or became non-finite, or (fixed-gain
                               law) a step put a point behind the camera */
    VVS_TERM_SINGULAR = 4   /* normal equations singular */
} vvs_term;

/* Solver options.  A zeroed struct means all defaults. */
typedef struct vvs_solve_opts {
    vvs_step step;      /* default VVS_STEP_LM */
    vvs_real gain;      /* lambda of eq. 7; 0 -> 1 for LM, 0.5 for GAIN */
    int32_t max_iter;   /* iteration budget; 0 -> VVS_DEFAULT_MAX_ITER */
    vvs_real tol;       /* pixels^2 change of E; 0 -> 1e-8 (double), 1e-6 (float) */
    uint32_t fix;       /* bit i set: intrinsic parameter p[i] held fixed
                           (single- and multi-image calibration only) */
    int32_t tie_aspect; /* nonzero: py / px held at its initial ratio */
    int32_t budget_ok;  /* nonzero: spending max_iter is success, not
                           VVS_ERR_NO_CONVERGENCE (tracking with a per-frame
                           budget); the report still says VVS_TERM_MAX_ITER */
} vvs_solve_opts;

/* Reprojection error statistics over points; error of a point = |e_i| px. */
typedef struct vvs_err_stats {
    int32_t n;        /* points */
    vvs_real mean_px; /* mean of |e_i| */
    vvs_real rms_px;  /* sqrt(mean of |e_i|^2) */
    vvs_real std_px;  /* standard deviation of |e_i| */
    vvs_real max_px;  /* largest |e_i| */
} vvs_err_stats;

/* How a solve ended and what it found (written on success and on failure). */
typedef struct vvs_report {
    vvs_term termination;
    int32_t iterations;   /* VVS iterations (accepted and refused steps) */
    int32_t n_unknowns;   /* 6 n_views + free intrinsics */
    vvs_real initial_mean_px; /* mean |e_i| at the start */
    vvs_err_stats err;    /* at the end, all points */
    vvs_real sigma_px;    /* sqrt(sum |e_i|^2 / (2N - n_unknowns)): noise estimate */
    vvs_real cond;        /* condition number estimate of the (column-scaled)
                             normal matrix at the end; for n views the worst
                             of the view blocks and the intrinsics block */
    vvs_real stddev_p[VVS_CAM_MAX_PARAMS]; /* sigma of each intrinsic, 0 if fixed */
    vvs_real stddev_pose[6]; /* sigma of [tx ty tz rx ry rz] (single view) */
} vvs_report;

/* Per-view results of a multi-image calibration. */
typedef struct vvs_view_report {
    vvs_err_stats err;
    vvs_real stddev_pose[6]; /* sigma of [tx ty tz rx ry rz] */
} vvs_view_report;

#ifdef __cplusplus
}
#endif

#endif /* VVS_SOLVE_H */
