/* solver.c - the VVS loop (eq. 7-10) for n views sharing l intrinsics.
 *
 * Each iteration evaluates the interaction matrix at a trial point and folds
 * it into per-view normal equations (A_i, B_i, g_i) and shared ones (C, gi);
 * the velocity is V = -lambda (H^T H + mu D)^-1 H^T e, solved by eliminating
 * the 6x6 pose blocks (Schur complement on the intrinsics), so cost and
 * memory are linear in the number of views.  Two banks of normal equations
 * are kept: the accepted point's and the trial's; a trial that is accepted
 * already holds the next iteration's system, so an accepted step costs one
 * pass over the points.
 */
#include <string.h>
#include "solver.h"
#include "linalg.h"
#include "vmath.h"
#include "init.h"

/* Initial damping: small, so a good guess (tracking) gets Gauss-Newton
 * steps at once; a bad one costs a few refused steps. */
#define MU0 VVS_R(1e-5)
#define BANK_LEN(nf) (12 + 36 + 6 * (nf) + 6 + 3)
#define SHARED_LEN(nf) ((nf) * (nf) + (nf))

#ifdef VVS_USE_FLOAT
#define TOL_DEFAULT 1e-6f  /* px^2, change of E */
#define RTOL 1e-5f         /* relative change of E (pose) */
#define RTOL_CALIB 1e-6f   /* ... with intrinsics: flatter valleys */
#define EABS 1e-9f         /* px^2: E at the rounding floor */
#define COND_MAX 1e6f      /* scaled condition beyond which sigma is noise */
#else
#define TOL_DEFAULT 1e-8
#define RTOL 1e-10
#define RTOL_CALIB 1e-13
#define EABS 1e-26
#define COND_MAX 1e13
#endif

size_t vvs__engine_work_len(int32_t nv, int32_t nf)
{
    return (size_t)nv * 2u * (size_t)BANK_LEN(nf) + 2u * (size_t)SHARED_LEN(nf);
}

typedef struct bank_view {
    vvs_pose *pose;
    vvs_real *A, *B, *g;
    vvs__sums *s;
} bank_view;

static bank_view bank_at(vvs_real *work, int32_t nf, int32_t v, int32_t b)
{
    bank_view r;
    vvs_real *p = work + (size_t)(2 * v + b) * (size_t)BANK_LEN(nf);
    r.pose = (vvs_pose *)(void *)p;
    r.A = p + 12;
    r.B = p + 48;
    r.g = p + 48 + 6 * nf;
    r.s = (vvs__sums *)(void *)(p + 54 + 6 * nf);
    return r;
}

static vvs_real *shared_at(vvs_real *work, int32_t nv, int32_t nf, int32_t b)
{
    return work + (size_t)nv * 2u * (size_t)BANK_LEN(nf) + (size_t)b * (size_t)SHARED_LEN(nf);
}

/* Normal equations of every view at bank b's poses and camera cam. */
static vvs_err accumulate_all(const vvs_camera *cam, const vvs__fmap *fm, const vvs_view *views,
                              int32_t nv, vvs_real *work, int32_t b, int full, vvs_real *ssr)
{
    int32_t nf = fm->nf, v;
    vvs_real *C = shared_at(work, nv, nf, b), *gi = C + nf * nf, total = VVS_R(0.0);
    memset(C, 0, (size_t)SHARED_LEN(nf) * sizeof *C);
    for (v = 0; v < nv; v++) {
        bank_view bv = bank_at(work, nf, v, b);
        vvs_err e = full ? vvs__accumulate(cam, fm, bv.pose, views[v].pts, views[v].n, bv.A, bv.B, bv.g,
                                           C, gi, bv.s)
                         : vvs__accumulate(cam, fm, bv.pose, views[v].pts, views[v].n, NULL, NULL, NULL,
                                           NULL, NULL, bv.s);
        if (e != VVS_OK)
            return e;
        total += bv.s->ssr;
    }
    /* mirror C's upper triangle */
    {
        int32_t j, k;
        for (j = 0; j < nf; j++)
            for (k = 0; k < j; k++)
                C[j * nf + k] = C[k * nf + j];
    }
    *ssr = total;
    return vvs__finite(total) ? VVS_OK : VVS_ERR_NONFINITE;
}

/* Damped 6x6 block of view v, factored in place into L. */
static vvs_err factor_block(const bank_view *bv, vvs_real mu, vvs_real L[36])
{
    int32_t j;
    memcpy(L, bv->A, 36 * sizeof *L);
    for (j = 0; j < 6; j++)
        L[j * 6 + j] += mu * bv->A[j * 6 + j];
    return vvs__chol(6, L, 6);
}

/* Reduced (Schur) system S dxi = r of the intrinsics at damping mu, factored
 * into S.  (step() and finish() refactor the view blocks as they need them.) */
static vvs_err reduced_system(vvs_real *work, int32_t nv, int32_t nf, int32_t b, vvs_real mu,
                              vvs_real *S, vvs_real *r)
{
    vvs_real *C = shared_at(work, nv, nf, b), *gi = C + nf * nf;
    int32_t v, j, k, i;
    for (j = 0; j < nf; j++) {
        for (k = 0; k < nf; k++)
            S[j * nf + k] = C[j * nf + k];
        S[j * nf + j] += mu * C[j * nf + j];
        r[j] = -gi[j];
    }
    for (v = 0; v < nv; v++) {
        bank_view bv = bank_at(work, nf, v, b);
        vvs_real L[36], Y[6 * VVS_CAM_MAX_PARAMS], z[6];
        vvs_err e = factor_block(&bv, mu, L);
        if (e != VVS_OK)
            return e;
        for (k = 0; k < nf; k++) { /* Y = A^-1 B, column by column */
            vvs_real col[6];
            for (i = 0; i < 6; i++)
                col[i] = bv.B[i * nf + k];
            vvs__chol_solve(6, L, 6, col);
            for (i = 0; i < 6; i++)
                Y[i * nf + k] = col[i];
        }
        memcpy(z, bv.g, sizeof z);
        vvs__chol_solve(6, L, 6, z);
        for (j = 0; j < nf; j++) {
            vvs_real rj = VVS_R(0.0);
            for (k = 0; k < nf; k++) {
                vvs_real s = VVS_R(0.0);
                for (i = 0; i < 6; i++)
                    s += bv.B[i * nf + j] * Y[i * nf + k];
                S[j * nf + k] -= s;
            }
            for (i = 0; i < 6; i++)
                rj += bv.B[i * nf + j] * z[i];
            r[j] += rj;
        }
    }
    return vvs__chol(nf, S, nf);
}

/* The damped step: intrinsics dxi (nf) and per-view twists written into
 * bank (1 - b)'s pose slots as trial poses cMo <- exp(gain h)^-1 cMo.
 * *pred receives the decrease of the SSR predicted by the linear model. */
static vvs_err step(vvs_real *work, int32_t nv, int32_t nf, int32_t b, vvs_real mu, vvs_real gain,
                    vvs_real *dxi, vvs_real *pred, vvs_real *hmax)
{
    vvs_real S[VVS_CAM_MAX_PARAMS * VVS_CAM_MAX_PARAMS];
    vvs_real *C = shared_at(work, nv, nf, b), *gi = C + nf * nf;
    vvs_real p = VVS_R(0.0), hm = VVS_R(0.0);
    int32_t v, j, k;
    if (nf > 0) {
        vvs_err e = reduced_system(work, nv, nf, b, mu, S, dxi);
        if (e != VVS_OK)
            return e;
        vvs__chol_solve(nf, S, nf, dxi);
        for (j = 0; j < nf; j++) {
            p += -dxi[j] * gi[j] + mu * C[j * nf + j] * dxi[j] * dxi[j];
            /* step size relative to the parameter's scale (sqrt of curvature) */
            hm = vvs__max(hm, vvs__fabs(dxi[j]) * vvs__sqrt(C[j * nf + j]));
        }
    }
    for (v = 0; v < nv; v++) {
        bank_view bv = bank_at(work, nf, v, b), tv = bank_at(work, nf, v, 1 - b);
        vvs_real L[36], h[6];
        vvs_err e = factor_block(&bv, mu, L);
        if (e != VVS_OK)
            return e;
        for (j = 0; j < 6; j++) {
            vvs_real s = bv.g[j];
            for (k = 0; k < nf; k++)
                s += bv.B[j * nf + k] * dxi[k];
            h[j] = -s;
        }
        vvs__chol_solve(6, L, 6, h);
        for (j = 0; j < 6; j++) {
            p += -h[j] * bv.g[j] + mu * bv.A[j * 6 + j] * h[j] * h[j];
            hm = vvs__max(hm, vvs__fabs(h[j]) * vvs__sqrt(bv.A[j * 6 + j]));
            h[j] *= gain;
        }
        *tv.pose = *bv.pose;
        vvs_pose_move_camera(tv.pose, h);
    }
    /* p = -h^T g + mu h^T D h over all unknowns: the SSR decrease the
     * linear model predicts for the undamped-gain step */
    for (j = 0; j < nf; j++)
        dxi[j] *= gain;
    *pred = p;
    *hmax = hm;
    return VVS_OK;
}

static void apply_intrinsics(const vvs_camera *cur, const vvs__fmap *fm, const vvs_real *dxi,
                             vvs_camera *out)
{
    int32_t k;
    *out = *cur;
    for (k = 0; k < fm->nf; k++)
        out->p[fm->idx[k]] += dxi[k];
    if (fm->tied)
        out->p[VVS_P_PY] = fm->ratio * out->p[VVS_P_PX];
}

/* d[t, r] / d[v, w] of the update cMo <- exp(V)^-1 cMo at V = 0. */
static void twist_to_vec_jacobian(const vvs_pose *pose, vvs_real M[6][6])
{
    vvs_real pv[6], th2, c, rx[3][3], rx2[3][3];
    int32_t i, j, k;
    memset(M, 0, 36 * sizeof(vvs_real));
    if (vvs_pose_to_vec(pose, pv) != VVS_OK)
        return;
    /* dt/dv = -I, dt/dw = [t]x */
    for (i = 0; i < 3; i++)
        M[i][i] = VVS_R(-1.0);
    M[0][4] = -pv[2];
    M[0][5] = pv[1];
    M[1][3] = pv[2];
    M[1][5] = -pv[0];
    M[2][3] = -pv[1];
    M[2][4] = pv[0];
    /* dr/dw = -Jl^-1(r) = -(I - [r]x / 2 + c [r]x^2) */
    th2 = pv[3] * pv[3] + pv[4] * pv[4] + pv[5] * pv[5];
    if (th2 < VVS_R(1e-6)) {
        c = VVS_R(1.0) / VVS_R(12.0);
    } else {
        vvs_real th = vvs__sqrt(th2);
        c = VVS_R(1.0) / th2 - (VVS_R(1.0) + vvs__cos(th)) / (VVS_R(2.0) * th * vvs__sin(th));
    }
    memset(rx, 0, sizeof rx);
    rx[0][1] = -pv[5];
    rx[0][2] = pv[4];
    rx[1][0] = pv[5];
    rx[1][2] = -pv[3];
    rx[2][0] = -pv[4];
    rx[2][1] = pv[3];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            rx2[i][j] = VVS_R(0.0);
            for (k = 0; k < 3; k++)
                rx2[i][j] += rx[i][k] * rx[k][j];
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            M[3 + i][3 + j] = -((i == j ? VVS_R(1.0) : VVS_R(0.0)) - VVS_R(0.5) * rx[i][j] + c * rx2[i][j]);
}

static void pose_stddev(const vvs_pose *pose, const vvs_real cov[36], vvs_real sd[6])
{
    vvs_real M[6][6];
    int32_t i, j, k;
    twist_to_vec_jacobian(pose, M);
    for (i = 0; i < 6; i++) {
        vvs_real s = VVS_R(0.0);
        for (j = 0; j < 6; j++)
            for (k = 0; k < 6; k++)
                s += M[i][j] * cov[j * 6 + k] * M[i][k];
        sd[i] = vvs__sqrt(vvs__max(s, VVS_R(0.0)));
    }
}

static void fill_stats(vvs_err_stats *st, int32_t n, const vvs__sums *s)
{
    vvs_real mean = s->sum_e / (vvs_real)n, ms = s->ssr / (vvs_real)n;
    st->n = n;
    st->mean_px = mean;
    st->rms_px = vvs__sqrt(ms);
    st->std_px = vvs__sqrt(vvs__max(ms - mean * mean, VVS_R(0.0)));
    st->max_px = s->max_e;
}

/* Covariances, conditioning and statistics at the accepted bank b. */
static vvs_err finish(vvs_real *work, const vvs_view *views, int32_t nv, const vvs__fmap *fm,
                      int32_t b, int32_t N, vvs_report *rep, vvs_view_report *vrep)
{
    int32_t nf = fm->nf, v, j, k, i;
    vvs_real S[VVS_CAM_MAX_PARAMS * VVS_CAM_MAX_PARAMS], r[VVS_CAM_MAX_PARAMS];
    vvs_real Sinv[VVS_CAM_MAX_PARAMS * VVS_CAM_MAX_PARAMS];
    vvs_real ssr = VVS_R(0.0), sum_e = VVS_R(0.0), max_e = VVS_R(0.0), sigma2, cond = VVS_R(1.0);
    int32_t dof = 2 * N - (6 * nv + nf);
    vvs__sums tot;
    vvs_err e;

    for (v = 0; v < nv; v++) {
        bank_view bv = bank_at(work, nf, v, b);
        ssr += bv.s->ssr;
        sum_e += bv.s->sum_e;
        max_e = vvs__max(max_e, bv.s->max_e);
    }
    sigma2 = dof > 0 ? ssr / (vvs_real)dof : VVS_R(0.0);
    if (nf > 0) {
        /* undamped Schur complement; its scaled condition joins the views' */
        vvs_real S0[VVS_CAM_MAX_PARAMS * VVS_CAM_MAX_PARAMS];
        e = reduced_system(work, nv, nf, b, VVS_R(0.0), S, r);
        if (e != VVS_OK) {
            if (rep)
                rep->cond = VVS__REAL_MAX; /* numerically singular */
            return VVS_ERR_SINGULAR;
        }
        /* S holds L; rebuild S0 = L L^T for the condition estimate */
        for (j = 0; j < nf; j++)
            for (k = 0; k < nf; k++) {
                vvs_real s = VVS_R(0.0);
                for (i = 0; i <= (j < k ? j : k); i++)
                    s += S[j * nf + i] * S[k * nf + i];
                S0[j * nf + k] = s;
            }
        vvs__chol_inverse(nf, S, nf, Sinv, nf);
        cond = vvs__max(cond, vvs__scaled_cond_inv(nf, S0, Sinv));
    }
    tot.ssr = ssr;
    tot.sum_e = sum_e;
    tot.max_e = max_e;
    if (rep) {
        fill_stats(&rep->err, N, &tot);
        rep->sigma_px = vvs__sqrt(sigma2);
        rep->cond = cond;
        memset(rep->stddev_p, 0, sizeof rep->stddev_p);
        memset(rep->stddev_pose, 0, sizeof rep->stddev_pose);
        for (k = 0; k < nf; k++) {
            vvs_real sd = vvs__sqrt(vvs__max(sigma2 * Sinv[k * nf + k], VVS_R(0.0)));
            rep->stddev_p[fm->idx[k]] = sd;
            if (fm->idx[k] == VVS_P_PX && fm->tied)
                rep->stddev_p[VVS_P_PY] = fm->ratio * sd;
        }
    }
    for (v = 0; v < nv; v++) {
        bank_view bv = bank_at(work, nf, v, b);
        vvs_real L[36], cov[36], Y[6 * VVS_CAM_MAX_PARAMS], sd[6];
        if (factor_block(&bv, VVS_R(0.0), L) != VVS_OK) {
            if (rep)
                rep->cond = VVS__REAL_MAX;
            return VVS_ERR_SINGULAR;
        }
        vvs__chol_inverse(6, L, 6, cov, 6);
        cond = vvs__max(cond, vvs__scaled_cond_inv(6, bv.A, cov));
        if (nf > 0) {
            /* cov += Y S^-1 Y^T with Y = A^-1 B */
            for (k = 0; k < nf; k++) {
                vvs_real col[6];
                for (i = 0; i < 6; i++)
                    col[i] = bv.B[i * nf + k];
                vvs__chol_solve(6, L, 6, col);
                for (i = 0; i < 6; i++)
                    Y[i * nf + k] = col[i];
            }
            for (i = 0; i < 6; i++)
                for (j = 0; j < 6; j++) {
                    vvs_real s = VVS_R(0.0);
                    int32_t a, c;
                    for (a = 0; a < nf; a++)
                        for (c = 0; c < nf; c++)
                            s += Y[i * nf + a] * Sinv[a * nf + c] * Y[j * nf + c];
                    cov[i * 6 + j] += s;
                }
        }
        for (i = 0; i < 36; i++)
            cov[i] *= sigma2;
        pose_stddev(bv.pose, cov, sd);
        if (rep && nv == 1)
            memcpy(rep->stddev_pose, sd, sizeof sd);
        if (vrep) {
            fill_stats(&vrep[v].err, views[v].n, bv.s);
            memcpy(vrep[v].stddev_pose, sd, sizeof sd);
        }
    }
    if (rep)
        rep->cond = cond;
    /* beyond this the sigmas (and the parameters along the weak direction)
     * are rounding noise: the result is not trusted */
    if (!(cond < COND_MAX))
        return VVS_ERR_SINGULAR;
    return VVS_OK;
}

/* A view of a plane fixes two of px, py, u0, v0 (Zhang): more free ones
 * than twice the planar views cannot be observed, whatever the data say. */
static int intrinsics_observable(const vvs__fmap *fm, const vvs_view *views, int32_t nv)
{
    int32_t k, kfree = 0, v;
    for (k = 0; k < fm->nf; k++)
        if (fm->idx[k] <= VVS_P_V0)
            kfree++;
    if (kfree <= 2)
        return 1;
    for (v = 0; v < nv; v++) {
        vvs_mat3 Q;
        vvs_vec3 c;
        int32_t planar = 1;
        if (vvs__object_frame(views[v].pts, views[v].n, &Q, &c, &planar) == VVS_OK && !planar)
            return 1; /* a 3-D target fixes all four */
    }
    return kfree <= 2 * nv;
}

vvs_err vvs__engine(vvs_camera *cam, const vvs__fmap *fm, const vvs_view *views, int32_t nv,
                    vvs_pose *poses, const vvs_solve_opts *opts, vvs_real *work, size_t work_len,
                    vvs_report *rep, vvs_view_report *vrep)
{
    vvs_solve_opts o;
    vvs_camera cur, trial;
    vvs_real ssr, ssr_t, mu, nu = VVS_R(2.0), gain, tol, rtol, E, E0;
    vvs_real dxi[VVS_CAM_MAX_PARAMS];
    int32_t nf = fm->nf, N = 0, v, it = 0, b = 0;
    vvs_term term = VVS_TERM_NONE;
    vvs_err e;
    vvs_report r;

    memset(&r, 0, sizeof r);
    if (opts)
        o = *opts;
    else
        memset(&o, 0, sizeof o);
    if ((o.step != VVS_STEP_LM && o.step != VVS_STEP_GAIN) || o.max_iter < 0 ||
        !vvs__finite(o.gain) || !vvs__finite(o.tol) || o.gain < VVS_R(0.0) || o.tol < VVS_R(0.0) ||
        o.gain > VVS_R(2.0))
        return VVS_ERR_INVALID;
    if (o.max_iter == 0)
        o.max_iter = VVS_DEFAULT_MAX_ITER;
    gain = o.gain > VVS_R(0.0) ? o.gain : (o.step == VVS_STEP_GAIN ? VVS_R(0.5) : VVS_R(1.0));
    /* with intrinsics the cost is flat along correlated directions (k1-k2-k3,
     * f-tz): a relative decrease of E says less about the parameters there,
     * so the relative tolerance is tighter */
    rtol = nf > 0 ? RTOL_CALIB : RTOL;
    tol = o.tol > VVS_R(0.0) ? o.tol : TOL_DEFAULT;
    if (work_len < vvs__engine_work_len(nv, nf))
        return VVS_ERR_CAPACITY;
    for (v = 0; v < nv; v++)
        N += views[v].n;
    r.n_unknowns = 6 * nv + nf;
    if (2 * N <= r.n_unknowns)
        return VVS_ERR_TOO_FEW_POINTS;

    if (nf > 0 && !intrinsics_observable(fm, views, nv))
        return VVS_ERR_DEGENERATE;
    cur = *cam;
    for (v = 0; v < nv; v++)
        *bank_at(work, nf, v, 0).pose = poses[v];
    e = accumulate_all(&cur, fm, views, nv, work, 0, 1, &ssr);
    if (e != VVS_OK)
        return e;
    E0 = ssr / (vvs_real)N;
    {
        vvs_real se = VVS_R(0.0);
        for (v = 0; v < nv; v++)
            se += bank_at(work, nf, v, 0).s->sum_e;
        r.initial_mean_px = se / (vvs_real)N;
    }
    mu = o.step == VVS_STEP_LM ? MU0 : VVS_R(0.0);
    E = E0;
    while (term == VVS_TERM_NONE) {
        vvs_real pred = VVS_R(0.0), hmax = VVS_R(0.0), Et;
        if (it >= o.max_iter) {
            term = VVS_TERM_MAX_ITER;
            break;
        }
        it++;
        e = step(work, nv, nf, b, mu, gain, dxi, &pred, &hmax);
        if (e != VVS_OK) {
            if (o.step == VVS_STEP_GAIN || mu > VVS_R(1e12)) {
                term = VVS_TERM_SINGULAR;
                break;
            }
            mu = mu * nu; /* damping makes the system definite */
            nu *= VVS_R(2.0);
            continue;
        }
        apply_intrinsics(&cur, fm, dxi, &trial);
        if (o.step == VVS_STEP_LM &&
            ((pred < tol * (vvs_real)N && pred <= rtol * ssr) || hmax <= VVS_EPS * vvs__sqrt(ssr + VVS__TINY))) {
            /* The model predicts a last, negligible decrease: take the
             * step, check it with a residual-only pass (no Jacobian) and
             * stop.  The covariance keeps the Jacobian of the point before,
             * which differs by the size of this step. */
            e = accumulate_all(&trial, fm, views, nv, work, 1 - b, 0, &ssr_t);
            if (e == VVS_OK && ssr_t <= ssr) {
                for (v = 0; v < nv; v++) {
                    bank_view bv = bank_at(work, nf, v, b), tv = bank_at(work, nf, v, 1 - b);
                    *bv.pose = *tv.pose;
                    *bv.s = *tv.s;
                }
                cur = trial;
                ssr = ssr_t;
            }
            term = VVS_TERM_CONVERGED;
            break;
        }
        e = accumulate_all(&trial, fm, views, nv, work, 1 - b, 1, &ssr_t);
        if (o.step == VVS_STEP_GAIN) {
            /* the paper's law: always move; stop when E settles (eq. 6-7) */
            if (e != VVS_OK || !(ssr_t < VVS_R(1e12) * (ssr + VVS_R(1.0)))) {
                term = VVS_TERM_DIVERGED;
                break;
            }
            Et = ssr_t / (vvs_real)N;
            b = 1 - b;
            cur = trial;
            ssr = ssr_t;
            if (vvs__fabs(E - Et) < tol)
                term = VVS_TERM_CONVERGED;
            E = Et;
            continue;
        }
        if (e == VVS_OK && ssr_t < ssr) {
            vvs_real rho = pred > VVS_R(0.0) ? (ssr - ssr_t) / pred : VVS_R(1.0);
            vvs_real f = VVS_R(2.0) * rho - VVS_R(1.0);
            Et = ssr_t / (vvs_real)N;
            b = 1 - b;
            cur = trial;
            ssr = ssr_t;
            f = VVS_R(1.0) - f * f * f;
            mu *= vvs__max(VVS_R(1.0) / VVS_R(3.0), f);
            if (mu < VVS_R(1e-12))
                mu = VVS_R(1e-12);
            nu = VVS_R(2.0);
            if ((E - Et < tol && E - Et <= rtol * Et) || Et <= EABS)
                term = VVS_TERM_CONVERGED;
            E = Et;
        } else {
            /* refused: more damping.  When the model itself predicts no
             * decrease beyond rounding, the minimum is reached. */
            if (e == VVS_OK && pred <= VVS_R(64.0) * VVS_EPS * ssr) {
                term = VVS_TERM_CONVERGED;
                break;
            }
            mu *= nu;
            nu *= VVS_R(2.0);
            if (mu > VVS_R(1e16))
                term = VVS_TERM_DIVERGED;
        }
    }
    r.termination = term;
    r.iterations = it;
    if (term == VVS_TERM_SINGULAR) {
        e = VVS_ERR_SINGULAR;
    } else if (term == VVS_TERM_DIVERGED) {
        e = VVS_ERR_DIVERGED;
    } else {
        e = finish(work, views, nv, fm, b, N, &r, vrep);
        if (e == VVS_OK && term == VVS_TERM_MAX_ITER && !o.budget_ok)
            e = VVS_ERR_NO_CONVERGENCE;
    }
    if (rep) {
        if (e != VVS_OK && term != VVS_TERM_MAX_ITER && r.err.n == 0) {
            /* statistics at the last accepted point, for diagnosis */
            vvs__sums s;
            memset(&s, 0, sizeof s);
            for (v = 0; v < nv; v++) {
                bank_view bv = bank_at(work, nf, v, b);
                s.ssr += bv.s->ssr;
                s.sum_e += bv.s->sum_e;
                s.max_e = vvs__max(s.max_e, bv.s->max_e);
            }
            fill_stats(&r.err, N, &s);
        }
        *rep = r;
    }
    if (e != VVS_OK)
        return e;
    *cam = cur;
    for (v = 0; v < nv; v++)
        poses[v] = *bank_at(work, nf, v, b).pose;
    return VVS_OK;
}
