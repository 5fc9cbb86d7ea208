/* pose_engine.c - the VVS loop of a pose alone (eq. 7-10, 6 unknowns).
 *
 * vvs__engine restricted to one view and no free intrinsic, without its
 * workspace, Schur complement or camera updates: what vvs_pose_solve and
 * tracking run, so a firmware that only needs poses links 6x6 algebra, one
 * accumulator and a small stack.  The step policy (lm.c) is the engine's,
 * so both stop alike; tests/unit/core/test_pose.c checks they agree.
 * The points are checked (vvs__check_points: n >= 4, finite, not collinear).
 */
#include <string.h>
#include "solver.h"
#include "lm.h"
#include "linalg.h"
#include "vmath.h"

/* the normal equations at one pose: the accepted point's or the trial's */
typedef struct pose_bank {
    vvs_pose pose;
    vvs_real A[36], g[6];
    vvs__sums s;
} pose_bank;

/* Damped step from bank a into *trial: cMo <- exp(gain h)^-1 cMo with
 * (A + mu diag A) h = -g.  *pred: SSR decrease the linear model predicts
 * for the undamped-gain step; *hmax: largest |h_j| sqrt(A_jj). */
static vvs_err pose_step(const pose_bank *a, vvs_real mu, vvs_real gain, vvs_pose *trial,
                         vvs_real *pred, vvs_real *hmax)
{
    vvs_real L[36], h[6], p = VVS_R(0.0), hm = VVS_R(0.0);
    int32_t j;
    memcpy(L, a->A, sizeof L);
    for (j = 0; j < 6; j++)
        L[j * 6 + j] += mu * a->A[j * 6 + j];
    if (vvs__chol(6, L, 6) != VVS_OK)
        return VVS_ERR_SINGULAR;
    for (j = 0; j < 6; j++)
        h[j] = -a->g[j];
    vvs__chol_solve(6, L, 6, h);
    for (j = 0; j < 6; j++) {
        p += -h[j] * a->g[j] + mu * a->A[j * 6 + j] * h[j] * h[j];
        hm = vvs__max(hm, vvs__fabs(h[j]) * vvs__sqrt(a->A[j * 6 + j]));
        h[j] *= gain;
    }
    *trial = a->pose;
    vvs_pose_move_camera(trial, h);
    *pred = p;
    *hmax = hm;
    return VVS_OK;
}

/* Statistics, covariance and conditioning at the accepted bank. */
static vvs_err pose_finish(const pose_bank *a, int32_t N, vvs_report *r)
{
    vvs_real L[36], cov[36], sigma2, cond;
    int32_t i;
    sigma2 = a->s.ssr / (vvs_real)(2 * N - 6); /* N >= 4 */
    vvs__fill_stats(&r->err, N, &a->s);
    r->sigma_px = vvs__sqrt(sigma2);
    memcpy(L, a->A, sizeof L);
    if (vvs__chol(6, L, 6) != VVS_OK) {
        r->cond = VVS__REAL_MAX; /* numerically singular */
        return VVS_ERR_SINGULAR;
    }
    vvs__chol_inverse(6, L, 6, cov, 6);
    cond = vvs__scaled_cond_inv(6, a->A, cov); /* >= 1 */
    for (i = 0; i < 36; i++)
        cov[i] *= sigma2;
    vvs__pose_stddev(&a->pose, cov, r->stddev_pose);
    r->cond = cond;
    /* beyond this the sigmas (and the pose along the weak direction) are
     * rounding noise: the result is not trusted */
    return cond < VVS__COND_MAX ? VVS_OK : VVS_ERR_SINGULAR;
}

vvs_err vvs__pose_engine(const vvs_camera *cam, const vvs_point *pts, int32_t n, vvs_pose *pose,
                         const vvs_solve_opts *opts, vvs_report *rep)
{
    pose_bank bank[2];
    vvs__lm lm;
    vvs_report r;
    vvs_real ssr;
    int32_t it = 0, b = 0;
    vvs_term term = VVS_TERM_NONE;
    vvs_err e;

    memset(&r, 0, sizeof r);
    if ((e = vvs__lm_start(&lm, opts, 0)) != VVS_OK)
        return e;
    r.n_unknowns = 6;
    bank[0].pose = *pose;
    e = vvs__accumulate_pose(cam, &bank[0].pose, pts, n, bank[0].A, bank[0].g, &bank[0].s);
    if (e != VVS_OK)
        return e;
    ssr = bank[0].s.ssr;
    vvs__lm_begin(&lm, n, ssr);
    r.initial_mean_px = bank[0].s.sum_e / (vvs_real)n;
    while (term == VVS_TERM_NONE) {
        pose_bank *a = &bank[b], *t = &bank[1 - b];
        vvs_real pred = VVS_R(0.0), hmax = VVS_R(0.0);
        if (it >= lm.max_iter) {
            term = VVS_TERM_MAX_ITER;
            break;
        }
        it++;
        if (pose_step(a, lm.mu, lm.gain, &t->pose, &pred, &hmax) != VVS_OK) {
            term = vvs__lm_unfactored(&lm);
            continue;
        }
        if (vvs__lm_negligible(&lm, pred, hmax, ssr)) {
            /* last step: a residual-only pass, kept if it is no worse */
            e = vvs__accumulate_pose(cam, &t->pose, pts, n, NULL, NULL, &t->s);
            if (e == VVS_OK && t->s.ssr <= ssr) {
                a->pose = t->pose;
                a->s = t->s;
            }
            term = VVS_TERM_CONVERGED;
            break;
        }
        e = vvs__accumulate_pose(cam, &t->pose, pts, n, t->A, t->g, &t->s);
        if (vvs__lm_judge(&lm, e, ssr, e == VVS_OK ? t->s.ssr : VVS_R(0.0), pred, &term)) {
            b = 1 - b;
            ssr = bank[b].s.ssr;
        }
    }
    r.termination = term;
    r.iterations = it;
    if (term == VVS_TERM_SINGULAR) {
        e = VVS_ERR_SINGULAR;
    } else if (term == VVS_TERM_DIVERGED) {
        e = VVS_ERR_DIVERGED;
    } else {
        e = pose_finish(&bank[b], n, &r);
        if (e == VVS_OK && term == VVS_TERM_MAX_ITER && !(opts && opts->budget_ok))
            e = VVS_ERR_NO_CONVERGENCE;
    }
    if (e != VVS_OK && term != VVS_TERM_MAX_ITER && r.err.n == 0)
        vvs__fill_stats(&r.err, n, &bank[b].s); /* at the last accepted point */
    if (rep)
        *rep = r;
    if (e != VVS_OK)
        return e;
    *pose = bank[b].pose;
    return VVS_OK;
}
