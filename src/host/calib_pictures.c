/* calib_pictures.c - coverage, uncertainty, distortion and residual
 * pictures of a calibration and their index (vvs/host/calib_pictures.h). */
#define _POSIX_C_SOURCE 200809L
#include "vvs/host/calib_pictures.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "vvs/host/atomic_file.h"
#include "vvs/host/canvas.h"
#include "vvs/host/imgfile.h"

#define COLS VVS_CALIB_GRID_COLS
#define ROWS VVS_CALIB_GRID_ROWS

#define INK 0x202020u
#define GRID_INK 0xC8C8C8u
#define BG 0xFFFFFFu
#define PLOT_W 640.0 /* canvas pixels across the image */
#define ML 64        /* margins: left, top, right, bottom */
#define MT 56
#define MR 190
#define MB 64

/* Where the image sits on a canvas. */
typedef struct layout {
    double s;        /* canvas pixels per image pixel */
    int32_t ox, oy;  /* canvas pixel of the image's top-left corner */
    int32_t pw, ph;  /* plot size, canvas pixels */
} layout;

static const uint32_t palette[8] = {0x1F77B4u, 0xFF7F0Eu, 0x2CA02Cu, 0xD62728u,
                                    0x9467BDu, 0x8C564Bu, 0xE377C2u, 0x17BECFu};

static void to_canvas(const layout *L, double u, double v, double *x, double *y)
{
    *x = (double)L->ox + (u + 0.5) * L->s;
    *y = (double)L->oy + (v + 0.5) * L->s;
}

/* The canvas of one picture: layout, title and subtitle. */
static vvs_err start(vvs_canvas *c, layout *L, const vvs_camera *cam, double plot_w, int32_t extra_b,
                     const char *title, const char *subtitle)
{
    vvs_err e;
    L->s = plot_w / (double)cam->width;
    L->pw = (int32_t)floor((double)cam->width * L->s + 0.5);
    L->ph = (int32_t)floor((double)cam->height * L->s + 0.5);
    L->ox = ML;
    L->oy = MT;
    if ((e = vvs_canvas_init(c, ML + L->pw + MR, MT + L->ph + MB + extra_b, BG)) != VVS_OK)
        return e;
    vvs_canvas_text(c, ML, 10, title, 2, INK);
    if (subtitle)
        vvs_canvas_text(c, ML, 34, subtitle, 1, INK);
    return VVS_OK;
}

/* Frame, ticks every 100 image pixels (200 beyond 1600), axis names. */
static void axes(vvs_canvas *c, const layout *L, const vvs_camera *cam)
{
    int32_t step = cam->width > 1600 ? 200 : 100, k;
    char b[16];
    double x, y;
    vvs_canvas_line(c, L->ox - 1, L->oy - 1, L->ox + L->pw, L->oy - 1, INK);
    vvs_canvas_line(c, L->ox - 1, L->oy + L->ph, L->ox + L->pw, L->oy + L->ph, INK);
    vvs_canvas_line(c, L->ox - 1, L->oy - 1, L->ox - 1, L->oy + L->ph, INK);
    vvs_canvas_line(c, L->ox + L->pw, L->oy - 1, L->ox + L->pw, L->oy + L->ph, INK);
    for (k = 0; k <= cam->width; k += step) {
        to_canvas(L, (double)k - 0.5, 0.0, &x, &y);
        vvs_canvas_line(c, x, L->oy + L->ph, x, L->oy + L->ph + 5, INK);
        snprintf(b, sizeof b, "%d", (int)k);
        vvs_canvas_text(c, (int32_t)x - vvs_canvas_text_width(b, 1) / 2, L->oy + L->ph + 8, b, 1, INK);
    }
    for (k = 0; k <= cam->height; k += step) {
        to_canvas(L, 0.0, (double)k - 0.5, &x, &y);
        vvs_canvas_line(c, L->ox - 6, y, L->ox - 1, y, INK);
        snprintf(b, sizeof b, "%d", (int)k);
        vvs_canvas_text(c, L->ox - 9 - vvs_canvas_text_width(b, 1), (int32_t)y - 3, b, 1, INK);
    }
    vvs_canvas_text(c, L->ox + L->pw / 2 - 20, L->oy + L->ph + 22, "U [PX]", 1, INK);
    vvs_canvas_text(c, 4, L->oy - 12, "V [PX]", 1, INK);
}

/* Canvas rectangle of grid cell (col, row). */
static void cell_rect(const layout *L, const vvs_camera *cam, int32_t col, int32_t row, int32_t r[4])
{
    r[0] = L->ox + (int32_t)floor((double)col * cam->width / COLS * L->s + 0.5);
    r[1] = L->oy + (int32_t)floor((double)row * cam->height / ROWS * L->s + 0.5);
    r[2] = L->ox + (int32_t)floor((double)(col + 1) * cam->width / COLS * L->s + 0.5) - 1;
    r[3] = L->oy + (int32_t)floor((double)(row + 1) * cam->height / ROWS * L->s + 0.5) - 1;
}

/* Lines of text at (x, y) downwards; each of at most width pixels, words kept whole. */
static int32_t wrapped(vvs_canvas *c, int32_t x, int32_t y, int32_t width, const char *s, uint32_t rgb)
{
    char line[256];
    size_t max = width > 12 ? (size_t)(width / 6) : 2, n = strlen(s);
    while (n > 0) {
        size_t k = n < max ? n : max;
        if (k < n)
            while (k > 1 && s[k] != ' ')
                k--;
        if (k >= sizeof line)
            k = sizeof line - 1;
        memcpy(line, s, k);
        line[k] = '\0';
        vvs_canvas_text(c, x, y, line, 1, rgb);
        y += 11;
        s += k;
        n -= k;
        while (n > 0 && *s == ' ') {
            s++;
            n--;
        }
    }
    return y;
}

static int is_ring(int32_t col, int32_t row)
{
    return row == 0 || col == 0 || row == ROWS - 1 || col == COLS - 1;
}

/* The names of the bits set, or "nothing". */
static void missing_list(uint32_t m, char *buf, size_t cap)
{
    if (vvs_missing_list(m, buf, cap) == 0)
        snprintf(buf, cap, "nothing");
}

static vvs_err draw_coverage(const vvs_calib_pictures_in *in, vvs_canvas *c)
{
    const vvs_coverage *cv = &in->q->coverage;
    layout L;
    int32_t col, row, v, i, cmax = 1, nb = 0, nring = 0, lx, ly;
    char sub[200], miss[600];
    vvs_err e;
    for (row = 0; row < ROWS; row++)
        for (col = 0; col < COLS; col++) {
            cmax = cv->count[row][col] > cmax ? cv->count[row][col] : cmax;
            if (is_ring(col, row)) {
                nring++;
                nb += cv->count[row][col] > 0;
            }
        }
    snprintf(sub, sizeof sub, "%d VIEWS, GRID %dX%d CELLS, BORDER CELLS WITH POINTS %d/%d", (int)in->nviews,
             COLS, ROWS, (int)nb, (int)nring);
    if ((e = start(c, &L, in->cam, PLOT_W, 40, "COVERAGE OF THE IMAGE", sub)) != VVS_OK)
        return e;
    for (row = 0; row < ROWS; row++)
        for (col = 0; col < COLS; col++) {
            int32_t r[4], n = cv->count[row][col];
            double t = (double)n / (double)cmax;
            uint32_t fill = n == 0 ? (is_ring(col, row) ? 0xF8C8C8u : 0xF4F4F4u)
                                   : ((uint32_t)(225 - 150 * t) << 16) | ((uint32_t)(235 - 120 * t) << 8) | 0xF0u;
            cell_rect(&L, in->cam, col, row, r);
            vvs_canvas_rect(c, r[0], r[1], r[2], r[3], fill);
            vvs_canvas_line(c, r[0], r[1], r[2], r[1], GRID_INK);
            vvs_canvas_line(c, r[0], r[1], r[0], r[3], GRID_INK);
        }
    for (v = 0; v < in->nviews; v++)
        for (i = 0; i < in->views[v].n; i++) {
            double x, y;
            to_canvas(&L, (double)in->views[v].pts[i].img.x, (double)in->views[v].pts[i].img.y, &x, &y);
            vvs_canvas_dot(c, x, y, 1.6, palette[v % 8]);
        }
    axes(c, &L, in->cam);
    lx = L.ox + L.pw + 16;
    ly = L.oy;
    vvs_canvas_text(c, lx, ly, "POINTS PER CELL", 1, INK);
    vvs_canvas_rect(c, lx, ly + 14, lx + 14, ly + 26, 0xF8C8C8u);
    vvs_canvas_text(c, lx + 20, ly + 17, "0 (BORDER)", 1, INK);
    vvs_canvas_rect(c, lx, ly + 32, lx + 14, ly + 44, 0xE1EBF0u);
    vvs_canvas_text(c, lx + 20, ly + 35, "1", 1, INK);
    vvs_canvas_rect(c, lx, ly + 50, lx + 14, ly + 62, 0x4B73F0u);
    snprintf(sub, sizeof sub, "%d", (int)cmax);
    vvs_canvas_text(c, lx + 20, ly + 53, sub, 1, INK);
    vvs_canvas_dot(c, lx + 7, ly + 80, 2.0, palette[0]);
    vvs_canvas_dot(c, lx + 14, ly + 80, 2.0, palette[1]);
    vvs_canvas_text(c, lx + 20, ly + 77, "CORNERS, ONE", 1, INK);
    vvs_canvas_text(c, lx + 20, ly + 88, "COLOUR PER VIEW", 1, INK);
    missing_list(in->q->missing, miss, sizeof miss);
    snprintf(sub, sizeof sub, "MISSING (%s): ", in->q->done ? "DONE" : "NOT DONE");
    vvs_canvas_text(c, ML, L.oy + L.ph + 40, sub, 1, INK);
    lx = ML + vvs_canvas_text_width(sub, 1) + 6;
    wrapped(c, lx, L.oy + L.ph + 40, c->width - lx - 8, miss, 0xB02020u);
    return VVS_OK;
}

/* A 1-2-5 number at or above x > 0. */
static double nice_up(double x)
{
    double p = pow(10.0, floor(log10(x))), m = x / p;
    return (m <= 1.0 ? 1.0 : m <= 2.0 ? 2.0 : m <= 5.0 ? 5.0 : 10.0) * p;
}

/* x > 0 rounded down to one significant digit. */
static double digit_down(double x)
{
    double p = pow(10.0, floor(log10(x)));
    return floor(x / p) * p;
}

/* sigma at image pixel (u, v), bilinear between the cell centres. */
static double sample_map(const vvs_uncertainty_map *m, double u, double v)
{
    double fc = (u + 0.5) * COLS / m->width - 0.5, fr = (v + 0.5) * ROWS / m->height - 0.5, a, b;
    int32_t c0, r0, c1, r1;
    fc = fc < 0 ? 0 : fc > COLS - 1 ? COLS - 1 : fc;
    fr = fr < 0 ? 0 : fr > ROWS - 1 ? ROWS - 1 : fr;
    c0 = (int32_t)fc;
    r0 = (int32_t)fr;
    c1 = c0 + 1 < COLS ? c0 + 1 : c0;
    r1 = r0 + 1 < ROWS ? r0 + 1 : r0;
    a = fc - c0;
    b = fr - r0;
    return (1 - a) * (1 - b) * (double)m->worst_px[r0][c0] + a * (1 - b) * (double)m->worst_px[r0][c1] +
           (1 - a) * b * (double)m->worst_px[r1][c0] + a * b * (double)m->worst_px[r1][c1];
}

/* The midpoints of a level's segments: where its label may go. */
#define LABEL_SPOTS (2 * (ROWS - 1) * (COLS - 1))
typedef struct label_spots {
    int32_t n;
    double x[LABEL_SPOTS], y[LABEL_SPOTS];
} label_spots;

/* Marching squares over the cell centres: the segments of one level drawn
 * (c may be NULL: not drawn), their midpoints into *spots. */
static void contour(vvs_canvas *c, const layout *L, const vvs_uncertainty_map *m, double level,
                    label_spots *spots)
{
    int32_t col, row, k;
    spots->n = 0;
    for (row = 0; row + 1 < ROWS; row++)
        for (col = 0; col + 1 < COLS; col++) {
            double val[4], px[4], py[4], xs[4], ys[4];
            int32_t n = 0;
            static const int32_t dc[4] = {0, 1, 1, 0}, dr[4] = {0, 0, 1, 1};
            for (k = 0; k < 4; k++) {
                vvs_vec2 q;
                vvs_calib_grid_centre(m->width, m->height, col + dc[k], row + dr[k], &q);
                val[k] = (double)m->worst_px[row + dr[k]][col + dc[k]];
                to_canvas(L, (double)q.x, (double)q.y, &px[k], &py[k]);
            }
            for (k = 0; k < 4; k++) { /* edge k from corner k to k + 1 */
                int32_t j = (k + 1) & 3;
                if ((val[k] < level) != (val[j] < level)) {
                    double t = (level - val[k]) / (val[j] - val[k]);
                    xs[n] = px[k] + t * (px[j] - px[k]);
                    ys[n] = py[k] + t * (py[j] - py[k]);
                    n++;
                }
            }
            for (k = 0; k + 1 < n; k += 2) {
                if (c) {
                    vvs_canvas_line(c, xs[k], ys[k], xs[k + 1], ys[k + 1], INK);
                    vvs_canvas_line(c, xs[k], ys[k] + 1, xs[k + 1], ys[k + 1] + 1, INK);
                }
                if (spots->n < LABEL_SPOTS) {
                    spots->x[spots->n] = 0.5 * (xs[k] + xs[k + 1]);
                    spots->y[spots->n++] = 0.5 * (ys[k] + ys[k + 1]);
                }
            }
        }
}

/* The labels drawn so far: boxes [x0, y0, x1, y1], canvas pixels. */
#define MAX_LABELS 16
typedef struct label_boxes {
    int32_t n;
    int32_t b[MAX_LABELS][4];
} label_boxes;

/* Text centred on one of the spots, the first from the middle of the list
 * outwards whose box lies inside the plot and clear (3 px) of every label
 * drawn; none drawn when no spot is free. */
static void place_label(vvs_canvas *c, const layout *L, const label_spots *spots,
                        label_boxes *placed, const char *text)
{
    int32_t w = vvs_canvas_text_width(text, 1) + 4, h = 11, i, k;
    for (i = 0; i < spots->n && placed->n < MAX_LABELS; i++) {
        /* middle, then alternately after and before it */
        int32_t at = spots->n / 2 + ((i & 1) ? (i + 1) / 2 : -(i / 2));
        int32_t x0 = (int32_t)floor(spots->x[at]) - w / 2, y0 = (int32_t)floor(spots->y[at]) - h / 2;
        int32_t x1 = x0 + w - 1, y1 = y0 + h - 1, clear = 1;
        if (at < 0 || at >= spots->n || x0 < L->ox || y0 < L->oy || x1 >= L->ox + L->pw ||
            y1 >= L->oy + L->ph)
            continue;
        for (k = 0; k < placed->n && clear; k++)
            clear = x1 + 3 < placed->b[k][0] || placed->b[k][2] + 3 < x0 ||
                    y1 + 3 < placed->b[k][1] || placed->b[k][3] + 3 < y0;
        if (!clear)
            continue;
        vvs_canvas_rect(c, x0, y0, x1, y1, BG);
        vvs_canvas_text(c, x0 + 2, y0 + 2, text, 1, INK);
        placed->b[placed->n][0] = x0;
        placed->b[placed->n][1] = y0;
        placed->b[placed->n][2] = x1;
        placed->b[placed->n++][3] = y1;
        return;
    }
}

static vvs_err draw_uncertainty(const vvs_calib_pictures_in *in, vvs_canvas *c)
{
    const vvs_uncertainty_map *m = &in->q->map;
    layout L;
    int32_t x, y, k, lx, nlev;
    double vmax = nice_up((double)m->max_px > 1e-9 ? (double)m->max_px : 1e-9), step;
    char sub[200], b[32];
    label_spots spots;
    label_boxes placed;
    vvs_err e;
    snprintf(sub, sizeof sub, "WORST-DIRECTION SIGMA OF A POINT %.3G M AWAY (MRCAL MEAN-PCAM); IMAGE CORNERS %.3G PX, "
             "MAX %.3G PX; AT INFINITY CORNERS %.3G PX", (double)m->distance_m, (double)m->corner_px,
             (double)m->max_px, (double)in->q->map_inf.corner_px);
    if ((e = start(c, &L, in->cam, PLOT_W, 0, "PROJECTION UNCERTAINTY", sub)) != VVS_OK)
        return e;
    for (y = 0; y < L.ph; y++)
        for (x = 0; x < L.pw; x++) {
            double s = sample_map(m, ((double)x + 0.5) / L.s - 0.5, ((double)y + 0.5) / L.s - 0.5);
            vvs_canvas_rect(c, L.ox + x, L.oy + y, L.ox + x, L.oy + y, vvs_canvas_heat(s / vmax));
        }
    step = nice_up(vmax / 10.0);
    nlev = (int32_t)floor(vmax / step + 1e-9);
    placed.n = 0;
    for (k = 1; k <= nlev; k++) /* every line first, then the labels over them */
        contour(c, &L, m, step * k, &spots);
    for (k = 1; k <= nlev; k++) {
        snprintf(b, sizeof b, "%.3g", step * k);
        contour(NULL, &L, m, step * k, &spots);
        place_label(c, &L, &spots, &placed, b);
    }
    axes(c, &L, in->cam);
    lx = L.ox + L.pw + 24;
    vvs_canvas_text(c, lx, L.oy, "SIGMA [PX]", 1, INK);
    for (y = 0; y < L.ph - 20; y++)
        vvs_canvas_rect(c, lx, L.oy + 16 + y, lx + 18, L.oy + 16 + y,
                        vvs_canvas_heat(1.0 - (double)y / (double)(L.ph - 21)));
    for (k = 0; k <= nlev; k++) {
        int32_t ty = L.oy + 16 + (int32_t)((1.0 - step * k / vmax) * (L.ph - 21));
        snprintf(b, sizeof b, "%.3g", step * k);
        vvs_canvas_line(c, lx + 18, ty, lx + 23, ty, INK);
        vvs_canvas_text(c, lx + 27, ty - 3, b, 1, INK);
    }
    vvs_canvas_text(c, lx, L.oy + L.ph + 8, "LINES: CONTOURS", 1, INK);
    snprintf(b, sizeof b, "EVERY %.3g PX", step);
    vvs_canvas_text(c, lx, L.oy + L.ph + 20, b, 1, INK);
    return VVS_OK;
}

/* The pinhole pixel of the ray seen at observed pixel q (no distortion). */
static int pinhole(const vvs_camera *cam, const vvs_vec2 *q, double *u, double *v)
{
    vvs_vec2 xn;
    if (vvs_camera_undistort(cam, q, &xn) != VVS_OK)
        return 0;
    *u = (double)cam->p[VVS_P_U0] + (double)cam->p[VVS_P_PX] * (double)xn.x;
    *v = (double)cam->p[VVS_P_V0] + (double)cam->p[VVS_P_PY] * (double)xn.y;
    return 1;
}

#define FIELD_COLS 20 /* arrows of the distortion picture */
#define FIELD_ROWS 15
#define FIELD_MARGIN 3.0 /* canvas pixels between an arrow and the plot's frame */

/* Grid point (i, j) of the distortion field and the shift d from the
 * pinhole pixel of its ray to it (image pixels); 0 where it cannot be
 * undistorted. */
static int field_point(const vvs_camera *cam, int32_t i, int32_t j, vvs_vec2 *q, double d[2])
{
    double u, v;
    q->x = (vvs_real)((i + 0.5) * cam->width / FIELD_COLS - 0.5);
    q->y = (vvs_real)((j + 0.5) * cam->height / FIELD_ROWS - 0.5);
    if (!pinhole(cam, q, &u, &v))
        return 0;
    d[0] = (double)q->x - u;
    d[1] = (double)q->y - v;
    return 1;
}

/* Largest gain g at which the arrow q +- g d / 2 keeps FIELD_MARGIN canvas
 * pixels (s per image pixel) inside the image, on one axis (lo..hi). */
static double fit_gain(double q, double d, double lo, double hi, double s)
{
    double room = fmin(q - lo, hi - q) - FIELD_MARGIN / s;
    return fabs(d) > 1e-12 ? 2.0 * fmax(room, 0.0) / fabs(d) : HUGE_VAL;
}

/* The arrows' gain: true length (1), magnified (1-2-5) when the longest
 * would be under 12 canvas pixels, shrunk (one digit) when one would leave
 * the plot; *dmax the largest shift, image pixels. */
static double field_gain(const vvs_camera *cam, double s, double *dmax)
{
    double fit = HUGE_VAL, gain, d[2], w = (double)cam->width - 0.5, h = (double)cam->height - 0.5;
    int32_t i, j;
    vvs_vec2 q;
    *dmax = 0.0;
    for (j = 0; j < FIELD_ROWS; j++)
        for (i = 0; i < FIELD_COLS; i++)
            if (field_point(cam, i, j, &q, d)) {
                *dmax = fmax(*dmax, hypot(d[0], d[1]));
                fit = fmin(fit, fmin(fit_gain((double)q.x, d[0], -0.5, w, s),
                                     fit_gain((double)q.y, d[1], -0.5, h, s)));
            }
    gain = *dmax * s < 12.0 && *dmax > 1e-9 ? nice_up(12.0 / (*dmax * s)) : 1.0;
    return gain > fit && fit > 0.0 ? digit_down(fit) : gain;
}

static vvs_err draw_distortion(const vvs_calib_pictures_in *in, vvs_canvas *c)
{
    const vvs_camera *cam = in->cam;
    layout L;
    int32_t i, j;
    double dmax, gain = field_gain(cam, PLOT_W / cam->width, &dmax), x0, y0, x1, y1, d[2];
    char sub[200];
    vvs_err e;
    snprintf(sub, sizeof sub, "AT EACH PIXEL OF THE GRID, THE SHIFT FROM THE PINHOLE PIXEL OF ITS RAY TO THE "
             "OBSERVED ONE, X%g; LARGEST %.3G PX", gain, dmax);
    if ((e = start(c, &L, cam, PLOT_W, 0, "DISTORTION", sub)) != VVS_OK)
        return e;
    /* centred on the observed pixel; the gain keeps them inside the plot
     * (the clip only where even no arrow would fit: a point on the frame) */
    vvs_canvas_clip(c, L.ox, L.oy, L.ox + L.pw - 1, L.oy + L.ph - 1);
    for (j = 0; j < FIELD_ROWS; j++)
        for (i = 0; i < FIELD_COLS; i++) {
            vvs_vec2 q;
            if (!field_point(cam, i, j, &q, d))
                continue;
            to_canvas(&L, (double)q.x - 0.5 * gain * d[0], (double)q.y - 0.5 * gain * d[1], &x0, &y0);
            to_canvas(&L, (double)q.x + 0.5 * gain * d[0], (double)q.y + 0.5 * gain * d[1], &x1, &y1);
            vvs_canvas_arrow(c, x0, y0, x1, y1, 5.0, 0x1F5FB4u);
        }
    vvs_canvas_clip(c, 0, 0, c->width - 1, c->height - 1);
    to_canvas(&L, (double)cam->p[VVS_P_U0], (double)cam->p[VVS_P_V0], &x0, &y0);
    vvs_canvas_line(c, x0 - 8, y0, x0 + 8, y0, 0xD62728u);
    vvs_canvas_line(c, x0, y0 - 8, x0, y0 + 8, 0xD62728u);
    axes(c, &L, cam);
    i = L.ox + L.pw + 16;
    vvs_canvas_line(c, i, L.oy + 4, i + 14, L.oy + 4, 0xD62728u);
    vvs_canvas_line(c, i + 7, L.oy - 3, i + 7, L.oy + 11, 0xD62728u);
    vvs_canvas_text(c, i + 20, L.oy + 1, "PRINCIPAL POINT", 1, INK);
    vvs_canvas_arrow(c, i, L.oy + 26, i + 14, L.oy + 26, 5.0, 0x1F5FB4u);
    vvs_canvas_text(c, i + 20, L.oy + 23, "PINHOLE TO", 1, INK);
    vvs_canvas_text(c, i + 20, L.oy + 34, "OBSERVED PIXEL", 1, INK);
    return VVS_OK;
}

/* Residual of one point (model minus observed), pixels. */
static int residual(const vvs_camera *cam, const vvs_pose *P, const vvs_point *p, double *du, double *dv)
{
    vvs_vec3 Xc;
    vvs_vec2 m;
    vvs_pose_apply(P, &p->obj, &Xc);
    if (vvs_camera_project(cam, &Xc, &p->img, &m) != VVS_OK)
        return 0;
    *du = (double)m.x - (double)p->img.x;
    *dv = (double)m.y - (double)p->img.y;
    return 1;
}

/* One view's panel at (px, py), panel scale s. */
static void residual_panel(const vvs_calib_pictures_in *in, vvs_canvas *c, int32_t v, int32_t px, int32_t py,
                           double s, double gain)
{
    const vvs_view *w = &in->views[v];
    int32_t pw = (int32_t)(in->cam->width * s), ph = (int32_t)(in->cam->height * s), i;
    double ss = 0.0;
    char b[64];
    vvs_canvas_rect(c, px, py, px + pw, py + ph, 0xF6F6F6u);
    vvs_canvas_line(c, px, py, px + pw, py, GRID_INK);
    vvs_canvas_line(c, px, py + ph, px + pw, py + ph, GRID_INK);
    vvs_canvas_line(c, px, py, px, py + ph, GRID_INK);
    vvs_canvas_line(c, px + pw, py, px + pw, py + ph, GRID_INK);
    for (i = 0; i < w->n; i++) {
        double du = 0.0, dv = 0.0, x = px + ((double)w->pts[i].img.x + 0.5) * s,
               y = py + ((double)w->pts[i].img.y + 0.5) * s;
        if (!residual(in->cam, &in->poses[v], &w->pts[i], &du, &dv))
            continue;
        ss += du * du + dv * dv;
        vvs_canvas_dot(c, x, y, 1.0, 0x707070u);
        vvs_canvas_arrow(c, x, y, x + gain * du * s, y + gain * dv * s, 3.0, 0xD62728u);
    }
    snprintf(b, sizeof b, "%.14s  RMS %.3f PX", in->names && in->names[v] ? in->names[v] : "VIEW",
             sqrt(ss / (w->n > 0 ? w->n : 1)));
    if (!(in->names && in->names[v]))
        snprintf(b, sizeof b, "VIEW %d  RMS %.3f PX", (int)v, sqrt(ss / (w->n > 0 ? w->n : 1)));
    vvs_canvas_text(c, px, py - 11, b, 1, INK);
}

static vvs_err draw_residuals(const vvs_calib_pictures_in *in, vvs_canvas *c)
{
    int32_t ncol = in->nviews < 4 ? in->nviews : 4, nrow = (in->nviews + ncol - 1) / ncol, v, i;
    double s = 220.0 / in->cam->width, rmax = 0.0, gain;
    int32_t pw = (int32_t)(in->cam->width * s), ph = (int32_t)(in->cam->height * s);
    char sub[200];
    vvs_err e;
    for (v = 0; v < in->nviews; v++)
        for (i = 0; i < in->views[v].n; i++) {
            double du, dv;
            if (residual(in->cam, &in->poses[v], &in->views[v].pts[i], &du, &dv))
                rmax = fmax(rmax, hypot(du, dv));
        }
    /* the largest residual drawn about 20 canvas pixels long */
    gain = rmax > 1e-12 ? nice_up(20.0 / (rmax * s)) / 2.0 : 1.0;
    snprintf(sub, sizeof sub, "ARROWS: MODEL MINUS OBSERVED PIXEL, MAGNIFIED X%g; LARGEST %.3G PX", gain, rmax);
    if ((e = vvs_canvas_init(c, 32 + (ncol > 3 ? ncol : 3) * (pw + 24), 64 + nrow * (ph + 28), BG)) != VVS_OK)
        return e;
    vvs_canvas_text(c, 16, 10, "RESIDUALS PER VIEW", 2, INK);
    vvs_canvas_text(c, 16, 34, sub, 1, INK);
    {
        /* a scale arrow: a residual of the 1-2-5 size nearest the largest */
        double ref = rmax > 1e-12 ? nice_up(rmax) / 2.0 : 1.0;
        int32_t x = 16 + vvs_canvas_text_width(sub, 1) + 24;
        vvs_canvas_arrow(c, x, 37, x + gain * ref * s, 37, 3.0, 0xD62728u);
        snprintf(sub, sizeof sub, "= %g PX", ref);
        vvs_canvas_text(c, x + (int32_t)(gain * ref * s) + 6, 34, sub, 1, INK);
    }
    for (v = 0; v < in->nviews; v++)
        residual_panel(in, c, v, 16 + (v % ncol) * (pw + 24), 64 + (v / ncol) * (ph + 28) + 12, s, gain);
    return VVS_OK;
}

/* The numbers and the pictures as Markdown. */
static void write_index(FILE *f, const vvs_calib_pictures_in *in, const char *ext)
{
    const vvs_calib_quality *q = in->q;
    const vvs_coverage *cv = &q->coverage;
    char miss[600];
    int32_t i, np = vvs_model_nparams(in->cam->model);
    const double deg = 57.29577951308232;
    missing_list(q->missing, miss, sizeof miss);
    fprintf(f, "# Calibration quality\n\n");
    fprintf(f, "%d views, image %dx%d, model %s", (int)in->nviews, (int)in->cam->width, (int)in->cam->height,
            vvs_model_name(in->cam->model));
    if (in->rep)
        fprintf(f, ", reprojection RMS %.4f px, sigma %.4f px", (double)in->rep->err.rms_px,
                (double)in->rep->sigma_px);
    fprintf(f, ".\n\n**Done: %s.** Missing: %s.\n\n", q->done ? "yes" : "no", miss);
    fprintf(f, "| parameter | value | std dev |\n| --- | --- | --- |\n");
    for (i = 0; i < np; i++)
        fprintf(f, "| %s | %.8g | %.3g |\n", vvs_param_name(in->cam->model, i), (double)in->cam->p[i],
                in->rep ? (double)in->rep->stddev_p[i] : 0.0);
    fprintf(f, "\n## Projection uncertainty\n\nmrcal's mean-pcam definition: the worst-direction standard deviation "
               "(sqrt of the largest eigenvalue of the 2x2 covariance) of where a point seen at a pixel would "
               "project after re-calibrating with fresh pixel noise of sigma %.4f px, propagating the covariance "
               "of the intrinsics and of every view's pose. Grid %dx%d cells, evaluated at their centres.\n\n",
            (double)q->cov.sigma_px, COLS, ROWS);
    fprintf(f, "| distance | image corners (worst) | centre | largest |\n| --- | --- | --- | --- |\n");
    fprintf(f, "| %.3g m | %.4f px | %.4f px | %.4f px |\n", (double)q->map.distance_m, (double)q->map.corner_px,
            (double)q->map.worst_px[ROWS / 2][COLS / 2], (double)q->map.max_px);
    fprintf(f, "| infinity | %.4f px | %.4f px | %.4f px |\n\n", (double)q->map_inf.corner_px,
            (double)q->map_inf.worst_px[ROWS / 2][COLS / 2], (double)q->map_inf.max_px);
    fprintf(f, "![uncertainty](uncertainty.%s)\n\n## Coverage\n\n", ext);
    if (cv->nposed > 0)
        fprintf(f, "Tilt about the vertical axis %.1f to %.1f deg, about the horizontal axis %.1f to %.1f deg; "
                   "distance %.3f to %.3f m.\n\n",
                (double)cv->tilt_v_min * deg, (double)cv->tilt_v_max * deg, (double)cv->tilt_h_min * deg,
                (double)cv->tilt_h_max * deg, (double)cv->dist_min, (double)cv->dist_max);
    fprintf(f, "![coverage](coverage.%s)\n\n## Distortion\n\n![distortion](distortion.%s)\n\n", ext, ext);
    fprintf(f, "## Residuals\n\n![residuals](residuals.%s)\n", ext);
}

static vvs_err make_dir(const char *dir, vvs_diag *d)
{
    struct stat st;
    if (mkdir(dir, 0777) == 0 || (errno == EEXIST && stat(dir, &st) == 0 && S_ISDIR(st.st_mode)))
        return VVS_OK;
    vvs_diag_set(d, 0, "%s: cannot create the directory: %s", dir, strerror(errno));
    return VVS_ERR_IO;
}

typedef vvs_err (*drawer)(const vvs_calib_pictures_in *in, vvs_canvas *c);

vvs_err vvs_calib_pictures_write(const char *dir, const vvs_calib_pictures_in *in, vvs_diag *d)
{
    static const char *const names[4] = {"coverage", "uncertainty", "distortion", "residuals"};
    static const drawer draw[4] = {draw_coverage, draw_uncertainty, draw_distortion, draw_residuals};
    const char *ext = vvs_imgfile_format_readable(VVS_IMGFILE_PNG) ? "png" : "ppm";
    char path[VVS_ATOMIC_PATH_MAX];
    vvs_atomic_file af;
    vvs_err e;
    int32_t k;
    vvs_diag_clear(d);
    if (!dir || !in || !in->cam || !in->views || !in->poses || !in->q || in->nviews < 1 || in->cam->width < 1 ||
        in->cam->height < 1) {
        vvs_diag_set(d, 0, "calibration pictures: invalid arguments");
        return VVS_ERR_INVALID;
    }
    if ((e = make_dir(dir, d)) != VVS_OK)
        return e;
    for (k = 0; k < 4; k++) {
        vvs_canvas c;
        snprintf(path, sizeof path, "%s/%s.%s", dir, names[k], ext);
        e = draw[k](in, &c);
        if (e == VVS_OK)
            e = vvs_canvas_write(&c, path, d);
        else
            vvs_diag_set(d, 0, "%s: out of memory", path);
        vvs_canvas_free(&c);
        if (e != VVS_OK)
            return e;
    }
    snprintf(path, sizeof path, "%s/index.md", dir);
    if ((e = vvs_atomic_open(&af, path, d)) != VVS_OK)
        return e;
    write_index(af.f, in, ext);
    return vvs_atomic_commit(&af, d);
}
