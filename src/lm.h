/* lm.h - private: the step policy of the VVS loop and its stopping rules,
 * shared by the pose engine and the calibration engine.
 *
 * The velocity of every iteration is V = -gain (H^T H + mu D)^-1 H^T e:
 * mu = 0 and a fixed gain is the paper's law (VVS_STEP_GAIN), an adaptive mu
 * Levenberg-Marquardt's (VVS_STEP_LM).  The engines own the linear algebra;
 * this file decides what a trial point's error means for mu and for
 * stopping, so both engines stop by the same rules. */
#ifndef VVS_LM_H
#define VVS_LM_H

#include "vvs/solve.h"

/* beyond this scaled condition number the sigmas are rounding noise */
#ifdef VVS_USE_FLOAT
#define VVS__COND_MAX 1e6f
#else
#define VVS__COND_MAX 1e13
#endif

typedef struct vvs__lm {
    vvs_step law;     /* VVS_STEP_LM or VVS_STEP_GAIN */
    int32_t max_iter; /* iteration budget */
    int32_t N;        /* points */
    vvs_real gain;    /* lambda */
    vvs_real tol;     /* absolute change of E = SSR / N, px^2 */
    vvs_real rtol;    /* relative change of E */
    vvs_real mu, nu;  /* damping and its growth on a refused step */
    vvs_real E;       /* E at the accepted point */
} vvs__lm;

/* Checks the options (VVS_ERR_INVALID) and fills the policy; with_intrinsics
 * selects the tighter relative tolerance of calibrations. */
vvs_err vvs__lm_start(vvs__lm *lm, const vvs_solve_opts *opts, int with_intrinsics);

/* E at the start, before the first step. */
static inline void vvs__lm_begin(vvs__lm *lm, int32_t N, vvs_real ssr)
{
    lm->N = N;
    lm->E = ssr / (vvs_real)N;
}

/* The system could not be factored: more damping (VVS_TERM_NONE: try again)
 * or VVS_TERM_SINGULAR. */
vvs_term vvs__lm_unfactored(vvs__lm *lm);

/* 1 when the model predicts a last, negligible decrease (pred, the SSR
 * decrease of the undamped-gain step) or the step (hmax, its largest
 * component over the parameter's scale) is at rounding level: take the step
 * without its Jacobian and stop. */
int vvs__lm_negligible(const vvs__lm *lm, vvs_real pred, vvs_real hmax, vvs_real ssr);

/* A trial point was evaluated (e: its accumulation status; ssr_t, its SSR,
 * is read only when e is VVS_OK):
 * returns 1 when it is accepted; *term receives the termination, if any. */
int vvs__lm_judge(vvs__lm *lm, vvs_err e, vvs_real ssr, vvs_real ssr_t, vvs_real pred, vvs_term *term);

#endif /* VVS_LM_H */
