/* render.c - synthetic frames of planar targets (see vvs/render.h).
 *
 * The frame is produced row by row: each scene row (the frame plus the blur
 * half-width K on every side) is sampled into a line, blurred horizontally
 * into a ring of 2K + 1 rows, and every completed ring yields one output row
 * (vertical blur, noise, occluder, rounding).  Pixel corners are classified
 * once (two rows of region ids), so only pixels that straddle an edge pay
 * for supersampling.
 */
#include <string.h>
#include "vvs/render.h"
#include "vvs/rng.h"
#include "camera_models.h"
#include "detect_internal.h"
#include "render_internal.h"

#define DEFAULT_SUPERSAMPLE 8
#define DEFAULT_GAIN VVS_R(200.0)

/* Region ids: background (also: ray misses the plane, behind the camera,
 * undistortion failed), plain paper, then pattern cells / discs; clutter
 * items below zero (VVS__CLUTTER_REGION). */
#define REG_BACKGROUND 0
#define REG_PAPER 1
#define REG_FIRST 2

typedef struct rctx {
    const vvs_target *t;
    const vvs_camera *cam;
    vvs_real M[3][3];  /* R^T: camera to object directions */
    vvs_vec3 O;        /* camera centre, object frame, metres */
    int front;         /* camera on the printed side (O.z < 0) */
    vvs_real s;        /* spacing, metres */
    vvs_real r2;       /* disc radius squared, metres^2 */
    vvs_real sx0, sx1, sy0, sy1; /* sheet, metres */
    vvs_real bx0, bx1, by0, by1; /* chessboard squares, metres */
    vvs_real ink, bg;  /* reflectances */
    const vvs_clutter *cl; /* NULL: none */
    int32_t w;             /* frame width, pixels */
    int32_t nact;          /* clutter items near the current row: */
    uint16_t *act;         /* their indices, increasing (cl->n entries) */
    struct near_pix *near; /* the last undistorted pixel (rendering order) */
} rctx;

/* A pixel (u, v) and its normalised point xn: the start of the next
 * pixel's undistortion when it is within NEAR_PX (the pixels are visited
 * along rows, so nearly always), moved by the pinhole part of the step. */
struct near_pix {
    vvs_real u, v;
    vvs_vec2 xn;
    int ok;
};
#define NEAR_PX VVS_R(2.0)

/* The normalised point xn of pixel (u, v), by the model's undistortion
 * without the per-call validation (the camera was checked once, (u, v) is
 * finite), started from the last pixel's when it is near; 0 if it failed. */
static int undistort_at(const rctx *c, vvs_real u, vvs_real v, vvs_vec2 *xn)
{
    struct near_pix *np = c->near;
    vvs_vec2 pix, s;
    int ok = 0;
    pix.x = u;
    pix.y = v;
    if (np->ok && vvs__fabs(u - np->u) + vvs__fabs(v - np->v) <= NEAR_PX) {
        s.x = np->xn.x + (u - np->u) / c->cam->p[VVS_P_PX];
        s.y = np->xn.y + (v - np->v) / c->cam->p[VVS_P_PY];
        ok = vvs__undistort_near(c->cam, &pix, &s, xn) == VVS_OK;
    }
    if (!ok)
        ok = vvs__undistort(c->cam, &pix, xn) == VVS_OK;
    np->ok = ok;
    if (ok) {
        np->u = u;
        np->v = v;
        np->xn = *xn;
    }
    return ok;
}

/* The point (X, Y) of the target plane seen at pixel (u, v); 0 if the ray
 * misses the plane (parallel, behind the camera, undistortion failed). */
static int plane_point(const rctx *c, vvs_real u, vvs_real v, vvs_real *X, vvs_real *Y)
{
    vvs_vec2 xn;
    vvs_real dx, dy, dz, lam;
    if (!undistort_at(c, u, v, &xn))
        return 0;
    dx = c->M[0][0] * xn.x + c->M[0][1] * xn.y + c->M[0][2];
    dy = c->M[1][0] * xn.x + c->M[1][1] * xn.y + c->M[1][2];
    dz = c->M[2][0] * xn.x + c->M[2][1] * xn.y + c->M[2][2];
    if (dz == VVS_R(0.0))
        return 0;
    lam = -c->O.z / dz;
    if (!(lam > VVS_R(0.0)))
        return 0;
    *X = c->O.x + lam * dx;
    *Y = c->O.y + lam * dy;
    return 1;
}

/* The clutter items that can show in the frame row of centre v (its
 * samples span [v - 1/2, v + 1/2] and the blur margin K): those whose
 * bounding circle meets the plane quadrilateral the row sees, tested as
 * the distance to its middle segment.  All items when the row is not a
 * straight strip (a distorting lens) or leaves the plane. */
static void clutter_row(rctx *c, vvs_real v, int32_t K)
{
    vvs_real q[4][2], seg[4], thick = VVS_R(0.0), u0 = (vvs_real)(-K) - VVS_R(0.5);
    vvs_real u1 = (vvs_real)(c->w + K) - VVS_R(0.5);
    int32_t k, ok = c->cam->model == VVS_MODEL_PERSPECTIVE;
    if (!c->cl)
        return;
    for (k = 0; k < 4 && ok; k++)
        ok = plane_point(c, (k & 1) ? u1 : u0, v + ((k & 2) ? VVS_R(0.5) : VVS_R(-0.5)), &q[k][0],
                         &q[k][1]);
    if (!ok) {
        c->nact = vvs__clutter_near(c->cl, NULL, VVS_R(0.0), c->act);
        return;
    }
    seg[0] = VVS_R(0.5) * (q[0][0] + q[2][0]);
    seg[1] = VVS_R(0.5) * (q[0][1] + q[2][1]);
    seg[2] = VVS_R(0.5) * (q[1][0] + q[3][0]);
    seg[3] = VVS_R(0.5) * (q[1][1] + q[3][1]);
    for (k = 0; k < 4; k++)
        thick = vvs__max(thick, vvs__clutter_seg_dist(seg, q[k][0], q[k][1]));
    c->nact = vvs__clutter_near(c->cl, seg, thick, c->act);
}

static int32_t region_at(const rctx *c, vvs_real u, vvs_real v)
{
    vvs_real X, Y;
    const vvs_target *t = c->t;
    int32_t k;
    if (!plane_point(c, u, v, &X, &Y))
        return REG_BACKGROUND;
    if (c->cl && (k = vvs__clutter_hit(c->cl, c->act, c->nact, 1, X, Y)) >= 0)
        return VVS__CLUTTER_REGION(k);
    if (!(X >= c->sx0 && X < c->sx1 && Y >= c->sy0 && Y < c->sy1)) {
        /* also NaN */
        k = c->cl ? vvs__clutter_hit(c->cl, c->act, c->nact, 0, X, Y) : -1;
        return k >= 0 ? VVS__CLUTTER_REGION(k) : REG_BACKGROUND;
    }
    if (!c->front)
        return REG_PAPER;
    if (t->type == VVS_TARGET_CHESSBOARD) {
        int32_t a, b;
        if (!(X >= c->bx0 && X < c->bx1 && Y >= c->by0 && Y < c->by1))
            return REG_PAPER;
        /* X / s + 1 >= 0 here, so truncation is floor */
        a = (int32_t)(X / c->s + VVS_R(1.0)) - 1;
        b = (int32_t)(Y / c->s + VVS_R(1.0)) - 1;
        a = dm_clampi(a, -1, t->cols - 1);
        b = dm_clampi(b, -1, t->rows - 1);
        /* cell index times two, plus one for white squares */
        return REG_FIRST + 2 * ((b + 1) * (t->cols + 1) + (a + 1)) + ((a + b) & 1);
    } else {
        /* nearest disc centre: rows floor(Y/s) and floor(Y/s) + 1 */
        vvs_real fy = dm_floor(Y / c->s);
        for (k = 0; k < 2; k++) {
            vvs_real fi = fy + (vvs_real)k, fj, cx, cy;
            int32_t i, j;
            if (fi < VVS_R(0.0) || fi > (vvs_real)(t->rows - 1))
                continue;
            i = (int32_t)fi;
            if (t->type == VVS_TARGET_ACIRCLES)
                fj = dm_floor((X / c->s - (vvs_real)(i & 1)) * VVS_R(0.5) + VVS_R(0.5));
            else
                fj = dm_floor(X / c->s + VVS_R(0.5));
            if (fj < VVS_R(0.0) || fj > (vvs_real)(t->cols - 1))
                continue;
            j = (int32_t)fj;
            cx = (vvs_real)(t->type == VVS_TARGET_ACIRCLES ? 2 * j + (i & 1) : j) * c->s;
            cy = (vvs_real)i * c->s;
            if ((X - cx) * (X - cx) + (Y - cy) * (Y - cy) <= c->r2)
                return REG_FIRST + i * t->cols + j;
        }
        return REG_PAPER;
    }
}

static vvs_real reflectance(const rctx *c, int32_t id)
{
    if (id < 0)
        return vvs__clutter_refl(c->cl, VVS__CLUTTER_CODE(id));
    if (id == REG_BACKGROUND)
        return c->bg;
    if (id == REG_PAPER)
        return VVS_R(1.0);
    if (c->t->type == VVS_TARGET_CHESSBOARD)
        return ((id - REG_FIRST) & 1) == 0 ? c->ink : VVS_R(1.0);
    return c->ink;
}

/* uniform in (0, 1): 24 bits, centred in their cell (never 0 for the log) */
static vvs_real uniform01(vvs_rng *r)
{
    return ((vvs_real)(vvs_rng_next(r) >> 40) + VVS_R(0.5)) * VVS_R(5.9604644775390625e-8);
}

static int finite_nonneg(vvs_real x) { return vvs__finite(x) && x >= VVS_R(0.0); }

static vvs_err check_opts(const vvs_render_opts *o)
{
    int i;
    if (o->supersample < 0 || o->supersample > 16)
        return VVS_ERR_INVALID;
    if (!finite_nonneg(o->blur_sigma) || !finite_nonneg(o->noise_sigma) || !finite_nonneg(o->gain))
        return VVS_ERR_INVALID;
    if (!vvs__finite(o->offset) || !vvs__finite(o->light_u) || !vvs__finite(o->light_v) ||
        !vvs__finite(o->margin) || !vvs__finite(o->occluder_grey))
        return VVS_ERR_INVALID;
    if (!finite_nonneg(o->ink) || !(o->ink < VVS_R(1.0)))
        return VVS_ERR_INVALID;
    if (!finite_nonneg(o->background) || o->background > VVS_R(1.0))
        return VVS_ERR_INVALID;
    for (i = 0; i < 4; i++)
        if (o->occluder[i] < -VVS_RENDER_MAX_WIDTH || o->occluder[i] > 2 * VVS_RENDER_MAX_WIDTH)
            return VVS_ERR_INVALID;
    return VVS_OK;
}

static int pose_finite(const vvs_pose *p)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            if (!vvs__finite(p->R.m[i][j]))
                return 0;
    return vvs__finite(p->t.x) && vvs__finite(p->t.y) && vvs__finite(p->t.z);
}

static vvs_err write_truth(const vvs_target *t, const vvs_camera *cam, const vvs_pose *P,
                           vvs_point *truth, int32_t n)
{
    int32_t k;
    for (k = 0; k < n; k++) {
        vvs_vec3 X;
        vvs_vec2 pix;
        vvs_err e = vvs_target_point(t, k, &X);
        if (e == VVS_OK)
            e = vvs_camera_observe(cam, P, &X, &pix);
        if (e != VVS_OK)
            return e;
        if (truth) {
            truth[k].obj = X;
            truth[k].img = pix;
        }
    }
    return VVS_OK;
}

static void setup_ctx(rctx *c, const vvs_target *t, const vvs_camera *cam, const vvs_pose *P,
                      const vvs_render_opts *o, const vvs_clutter *cl, uint16_t *act)
{
    int i, j;
    vvs_real s = t->spacing, r = VVS_R(0.0), m;
    c->t = t;
    c->cl = cl && cl->n > 0 ? cl : NULL;
    c->act = act;
    c->nact = 0;
    c->cam = cam;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            c->M[i][j] = P->R.m[j][i];
    /* O = -R^T t */
    c->O.x = -(c->M[0][0] * P->t.x + c->M[0][1] * P->t.y + c->M[0][2] * P->t.z);
    c->O.y = -(c->M[1][0] * P->t.x + c->M[1][1] * P->t.y + c->M[1][2] * P->t.z);
    c->O.z = -(c->M[2][0] * P->t.x + c->M[2][1] * P->t.y + c->M[2][2] * P->t.z);
    c->front = c->O.z < VVS_R(0.0);
    c->s = s;
    (void)vvs_target_radius(t, &r);
    c->r2 = r * r;
    c->ink = o->ink;
    c->bg = o->background;
    m = o->margin == VVS_R(0.0) ? s : (o->margin < VVS_R(0.0) ? VVS_R(0.0) : o->margin);
    if (t->type == VVS_TARGET_CHESSBOARD) {
        c->bx0 = -s;
        c->by0 = -s;
        c->bx1 = (vvs_real)t->cols * s;
        c->by1 = (vvs_real)t->rows * s;
        c->sx0 = c->bx0 - m;
        c->sy0 = c->by0 - m;
        c->sx1 = c->bx1 + m;
        c->sy1 = c->by1 + m;
    } else {
        vvs_real xmax = (t->type == VVS_TARGET_ACIRCLES ? (vvs_real)(2 * t->cols - 1)
                                                         : (vvs_real)(t->cols - 1)) * s;
        c->bx0 = c->by0 = c->bx1 = c->by1 = VVS_R(0.0);
        c->sx0 = -r - m;
        c->sy0 = -r - m;
        c->sx1 = xmax + r + m;
        c->sy1 = (vvs_real)(t->rows - 1) * s + r + m;
    }
}

vvs_err vvs_render_target(const vvs_target *t, const vvs_camera *cam, const vvs_pose *cMo,
                          const vvs_render_opts *opts, vvs_real *work, size_t work_len,
                          vvs_image_mut *out, vvs_point *truth, int32_t truth_cap)
{
    return vvs__render(t, cam, cMo, NULL, NULL, opts, work, work_len, out, truth, truth_cap);
}

vvs_err vvs__render(const vvs_target *t, const vvs_camera *cam, const vvs_pose *cMo,
                    const vvs_clutter *cl, uint16_t *act, const vvs_render_opts *opts,
                    vvs_real *work, size_t work_len, vvs_image_mut *out, vvs_point *truth,
                    int32_t truth_cap)
{
    vvs_render_opts o;
    rctx c;
    struct near_pix near;
    vvs_err e;
    int32_t n, K, ss, w, h, W, nring, r, x, i;
    size_t need;
    vvs_real *kern, *ring, *line, *ctop, *cbot, gain, inv_ss2, sigma2;
    vvs_rng rng;
    int have_spare = 0;
    vvs_real spare = VVS_R(0.0);

    if (!t || !cam || !cMo || !out)
        return VVS_ERR_INVALID;
    e = vvs_target_count(t, &n);
    if (e != VVS_OK)
        return e;
    e = vvs_camera_check(cam);
    if (e != VVS_OK)
        return e;
    if (!pose_finite(cMo))
        return VVS_ERR_NONFINITE;
    if (opts)
        o = *opts;
    else
        memset(&o, 0, sizeof o);
    e = check_opts(&o);
    if (e != VVS_OK)
        return e;
    if (!out->data || out->width < 1 || out->height < 1 || out->width > VVS_RENDER_MAX_WIDTH ||
        out->stride < out->width)
        return VVS_ERR_INVALID;
    if (truth && truth_cap < n)
        return VVS_ERR_CAPACITY;
    if (o.blur_sigma > (vvs_real)VVS_RENDER_MAX_BLUR_RADIUS / VVS_R(3.0))
        return VVS_ERR_CAPACITY;
    K = o.blur_sigma > VVS_R(0.0) ? (int32_t)dm_ceil(VVS_R(3.0) * o.blur_sigma) : 0;
    w = out->width;
    h = out->height;
    W = w + 2 * K;
    nring = 2 * K + 1;
    need = (size_t)nring + (size_t)nring * (size_t)w + (size_t)W + 2 * ((size_t)W + 1);
    if (!work || work_len < need)
        return VVS_ERR_CAPACITY;
    e = write_truth(t, cam, cMo, truth, n);
    if (e != VVS_OK)
        return e;

    ss = o.supersample == 0 ? DEFAULT_SUPERSAMPLE : o.supersample;
    gain = o.gain == VVS_R(0.0) ? DEFAULT_GAIN : o.gain;
    inv_ss2 = VVS_R(1.0) / (vvs_real)(ss * ss);
    setup_ctx(&c, t, cam, cMo, &o, cl, act);
    near.ok = 0;
    c.near = &near; /* models that do not iterate ignore the start */
    kern = work;
    ring = kern + nring;
    line = ring + (size_t)nring * (size_t)w;
    ctop = line + W;
    cbot = ctop + (W + 1);

    /* normalised sampled Gaussian */
    sigma2 = o.blur_sigma * o.blur_sigma;
    {
        vvs_real sum = VVS_R(0.0);
        for (i = 0; i < nring; i++) {
            vvs_real d = (vvs_real)(i - K);
            kern[i] = K > 0 ? dm_exp(-d * d / (VVS_R(2.0) * sigma2)) : VVS_R(1.0);
            sum += kern[i];
        }
        for (i = 0; i < nring; i++)
            kern[i] /= sum;
    }
    vvs_rng_seed(&rng, o.seed);

    c.w = w;
    clutter_row(&c, (vvs_real)(-K), K);
    for (x = 0; x <= W; x++)
        cbot[x] = (vvs_real)region_at(&c, (vvs_real)(x - K) - VVS_R(0.5),
                                      (vvs_real)(-K) - VVS_R(0.5));
    for (r = -K; r < h + K; r++) {
        vvs_real *tmp = ctop, vrow = (vvs_real)r, light_v;
        vvs_real *slot = ring + (size_t)((r + K) % nring) * (size_t)w;
        ctop = cbot;
        cbot = tmp;
        clutter_row(&c, vrow, K);
        for (x = 0; x <= W; x++)
            cbot[x] = (vvs_real)region_at(&c, (vvs_real)(x - K) - VVS_R(0.5), vrow + VVS_R(0.5));
        light_v = VVS_R(1.0) + o.light_v * (vrow / (vvs_real)h - VVS_R(0.5));
        for (x = 0; x < W; x++) {
            vvs_real refl, light, ucol = (vvs_real)(x - K);
            if (ctop[x] == ctop[x + 1] && ctop[x] == cbot[x] && ctop[x] == cbot[x + 1]) {
                refl = reflectance(&c, (int32_t)ctop[x]);
            } else {
                int32_t a, b;
                refl = VVS_R(0.0);
                for (b = 0; b < ss; b++) {
                    vvs_real sv = vrow - VVS_R(0.5) + ((vvs_real)b + VVS_R(0.5)) / (vvs_real)ss;
                    for (a = 0; a < ss; a++) {
                        vvs_real su = ucol - VVS_R(0.5) + ((vvs_real)a + VVS_R(0.5)) / (vvs_real)ss;
                        refl += reflectance(&c, region_at(&c, su, sv));
                    }
                }
                refl *= inv_ss2;
            }
            light = light_v + o.light_u * (ucol / (vvs_real)w - VVS_R(0.5));
            if (light < VVS_R(0.0))
                light = VVS_R(0.0);
            line[x] = o.offset + gain * refl * light;
        }
        for (x = 0; x < w; x++) {
            vvs_real acc = VVS_R(0.0);
            for (i = 0; i < nring; i++)
                acc += kern[i] * line[x + i];
            slot[x] = acc;
        }
        if (r >= K) {
            int32_t y = r - K;
            uint8_t *dst = out->data + (size_t)y * (size_t)out->stride;
            int in_occ_row = y >= o.occluder[1] && y < o.occluder[3];
            const vvs_real *rp[2 * VVS_RENDER_MAX_BLUR_RADIUS + 1];
            for (i = 0; i < nring; i++)
                rp[i] = ring + (size_t)((y + i) % nring) * (size_t)w;
            for (x = 0; x < w; x++) {
                vvs_real val = VVS_R(0.0);
                for (i = 0; i < nring; i++)
                    val += kern[i] * rp[i][x];
                if (o.noise_sigma > VVS_R(0.0)) {
                    vvs_real g;
                    if (have_spare) {
                        g = spare;
                        have_spare = 0;
                    } else {
                        /* Marsaglia's polar method (no trig calls) */
                        vvs_real a, b, q, f;
                        do {
                            a = VVS_R(2.0) * uniform01(&rng) - VVS_R(1.0);
                            b = VVS_R(2.0) * uniform01(&rng) - VVS_R(1.0);
                            q = a * a + b * b;
                        } while (q >= VVS_R(1.0) || q == VVS_R(0.0));
                        f = vvs__sqrt(VVS_R(-2.0) * dm_log(q) / q);
                        g = a * f;
                        spare = b * f;
                        have_spare = 1;
                    }
                    val += o.noise_sigma * g;
                }
                if (in_occ_row && x >= o.occluder[0] && x < o.occluder[2])
                    val = o.occluder_grey;
                if (!(val > VVS_R(0.0)))
                    val = VVS_R(0.0);
                if (val > VVS_R(255.0))
                    val = VVS_R(255.0);
                dst[x] = (uint8_t)(int32_t)(val + VVS_R(0.5)); /* round half up */
            }
        }
    }
    return VVS_OK;
}
