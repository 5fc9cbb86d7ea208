/* output.c - the tool's two output forms: a human report and one JSON object. */
#include "cli.h"

#include <math.h>
#include <string.h>

static int is_fixed(const cli_result *r, int32_t i)
{
    return (r->fix >> i) & 1u;
}

/* --- human ------------------------------------------------------------- */

void cli_print_human(FILE *f, const cli_result *r)
{
    int32_t i, np = vvs_model_nparams(r->cam.model);
    int any_fixed = 0;

    fprintf(f, "%s: %s, %d view%s, %d points, model %s", r->command,
            r->status == VVS_OK ? "ok" : "FAILED", (int)r->nviews, r->nviews == 1 ? "" : "s",
            (int)r->n_points, vvs_model_name(r->cam.model));
    if (r->cam.width > 0)
        fprintf(f, ", image %dx%d", (int)r->cam.width, (int)r->cam.height);
    fputc('\n', f);
    if (r->status != VVS_OK)
        fprintf(f, "error: %s\n", r->error ? r->error : vvs_strerror(r->status));
    if (r->camera_source)
        fprintf(f, "camera: %s\n", r->camera_source);
    if (r->target)
        fprintf(f, "target: %s\n", r->target);
    if (r->source)
        fprintf(f, "source: %s, %d frames read\n", r->source, (int)r->frames_seen);
    if (r->nimages > 0)
        cli_print_images(f, r->images, r->nimages);
    fprintf(f, "solver: %s after %d iteration%s, condition %.3g\n", cli_term_name(r->termination),
            (int)r->iterations, r->iterations == 1 ? "" : "s", (double)r->cond);
    fprintf(f, "reprojection error: rms %.4f px, mean %.4f, std %.4f, max %.4f; sigma %.4f px",
            (double)r->err.rms_px, (double)r->err.mean_px, (double)r->err.std_px,
            (double)r->err.max_px, (double)r->sigma_px);
    if (r->estimated)
        fprintf(f, " (initial mean %.3f px)", (double)r->initial_mean_px);
    fputc('\n', f);

    fprintf(f, "\n%-10s %22s %14s", "parameter", "value", r->estimated ? "std dev" : "");
    if (r->truth)
        fprintf(f, " %16s %12s", "truth", "error");
    fputc('\n', f);
    for (i = 0; i < np; i++) {
        fprintf(f, "  %-8s %22.10g", vvs_param_name(r->cam.model, i), (double)r->cam.p[i]);
        if (r->estimated && is_fixed(r, i)) {
            fprintf(f, " %14s", "fixed");
            any_fixed = 1;
        } else if (r->estimated) {
            fprintf(f, " %14.3g", (double)r->stddev_p[i]);
        }
        if (r->truth && r->truth->model == r->cam.model)
            fprintf(f, " %16.8g %12.3g", (double)r->truth->p[i],
                    (double)r->cam.p[i] - (double)r->truth->p[i]);
        fputc('\n', f);
    }
    if (any_fixed)
        fprintf(f, "  (fixed parameters keep their initial value)\n");

    fprintf(f, "\n%-16s %8s %8s  %-40s  %s\n", "view", "rms px", "max px",
            "t [m]", "r [rad] (theta-u)");
    for (i = 0; i < r->nviews; i++) {
        const cli_view_result *v = &r->views[i];
        fprintf(f, "  %-14s", v->name);
        if (v->dropped) {
            fprintf(f, " dropped: outlier (rms %.4f px in the first solve)\n",
                    (double)v->first_rms_px);
            continue;
        }
        if (!v->has_pose) {
            fprintf(f, " failed: %s\n", vvs_strerror(v->status));
            continue;
        }
        fprintf(f, " %8.4f %8.4f  % .6f % .6f % .6f   % .6f % .6f % .6f%s\n", (double)v->err.rms_px,
                (double)v->err.max_px, (double)v->pose[0], (double)v->pose[1], (double)v->pose[2],
                (double)v->pose[3], (double)v->pose[4], (double)v->pose[5],
                v->outlier ? "  OUTLIER" : "");
        fprintf(f, "  %-14s %17s  +-% .6f % .6f % .6f +-% .6f % .6f % .6f\n", "", "std dev",
                (double)v->stddev_pose[0], (double)v->stddev_pose[1], (double)v->stddev_pose[2],
                (double)v->stddev_pose[3], (double)v->stddev_pose[4], (double)v->stddev_pose[5]);
        if (v->method) {
            fprintf(f, "  %-14s %s, %s after %d iterations", "", v->method,
                    v->status == VVS_OK ? cli_term_name(v->termination) : vvs_strerror(v->status),
                    (int)v->iterations);
            if (v->ambiguity > VVS_R(0.0))
                fprintf(f, ", ambiguity %.3f%s", (double)v->ambiguity,
                        v->ambiguity > VVS_R(0.7) ? " (WARNING: two poses fit about equally)" : "");
            else if (v->ambiguity == VVS_R(0.0))
                fprintf(f, ", one minimum (ambiguity 0)");
            fputc('\n', f);
        }
    }
    if (r->n_outliers > 0)
        fprintf(f, "\n%d outlier view%s (rms above %g x the median view rms and %g px)%s\n",
                (int)r->n_outliers, r->n_outliers == 1 ? "" : "s", (double)VVS_OUTLIER_RATIO,
                (double)VVS_OUTLIER_MIN_PX,
                r->n_dropped > 0 ? ": left out of the final solve" : "; --drop-outliers leaves them out");
    if (r->quality)
        cli_print_quality(f, r->quality);
    if (r->output && strcmp(r->output, "-") != 0)
        fprintf(f, "\nwrote %s\n", r->output);
}

/* --- JSON -------------------------------------------------------------- */

static void num_arr(vvs_json_writer *w, const vvs_real *v, int n)
{
    int i;
    vvs_json_arr_begin_flat(w);
    for (i = 0; i < n; i++)
        vvs_json_num(w, (double)v[i]);
    vvs_json_arr_end(w);
}

static void stats_keys(vvs_json_writer *w, const vvs_err_stats *s)
{
    vvs_json_key(w, "rms_px");
    vvs_json_num(w, (double)s->rms_px);
    vvs_json_key(w, "mean_px");
    vvs_json_num(w, (double)s->mean_px);
    vvs_json_key(w, "max_px");
    vvs_json_num(w, (double)s->max_px);
    vvs_json_key(w, "std_px");
    vvs_json_num(w, (double)s->std_px);
}

/* {"name": value, ...} over parameters [from, to) of a camera. */
static void param_obj(vvs_json_writer *w, vvs_model model, const vvs_real *p, int32_t from, int32_t to)
{
    int32_t i;
    vvs_json_obj_begin(w);
    for (i = from; i < to; i++) {
        vvs_json_key(w, vvs_param_name(model, i));
        vvs_json_num(w, (double)p[i]);
    }
    vvs_json_obj_end(w);
}

/* model ... fixed: the camera and what was estimated. */
static void json_camera(vvs_json_writer *w, const cli_result *r)
{
    int32_t i, np = vvs_model_nparams(r->cam.model);
    vvs_json_key(w, "model");
    vvs_json_str(w, vvs_model_name(r->cam.model));
    vvs_json_key(w, "image_size");
    if (r->cam.width > 0) {
        vvs_json_arr_begin_flat(w);
        vvs_json_int(w, (long)r->cam.width);
        vvs_json_int(w, (long)r->cam.height);
        vvs_json_arr_end(w);
    } else {
        vvs_json_null(w);
    }
    vvs_json_key(w, "intrinsics");
    param_obj(w, r->cam.model, r->cam.p, 0, 4);
    vvs_json_key(w, "distortion");
    param_obj(w, r->cam.model, r->cam.p, 4, np);
    vvs_json_key(w, "stddev");
    param_obj(w, r->cam.model, r->stddev_p, 0, r->estimated ? np : 0);
    vvs_json_key(w, "fixed");
    vvs_json_arr_begin_flat(w);
    for (i = 0; r->estimated && i < np; i++)
        if (is_fixed(r, i))
            vvs_json_str(w, vvs_param_name(r->cam.model, i));
    vvs_json_arr_end(w);
}

/* camera_source ... truth: where the data came from. */
static void json_inputs(vvs_json_writer *w, const cli_result *r)
{
    if (r->camera_source) {
        vvs_json_key(w, "camera_source");
        vvs_json_str(w, r->camera_source);
    }
    if (r->target) {
        vvs_json_key(w, "target");
        vvs_json_str(w, r->target);
    }
    if (r->source) {
        vvs_json_key(w, "source");
        vvs_json_str(w, r->source);
        vvs_json_key(w, "frames_seen");
        vvs_json_int(w, (long)r->frames_seen);
    }
    if (r->images) {
        vvs_json_key(w, "images");
        cli_json_images(w, r->images, r->nimages);
    }
    if (r->estimated) {
        vvs_json_key(w, "n_outliers");
        vvs_json_int(w, (long)r->n_outliers);
        vvs_json_key(w, "n_dropped");
        vvs_json_int(w, (long)r->n_dropped);
    }
    if (r->truth) {
        vvs_json_key(w, "truth");
        vvs_json_obj_begin(w);
        vvs_json_key(w, "model");
        vvs_json_str(w, vvs_model_name(r->truth->model));
        vvs_json_key(w, "intrinsics");
        param_obj(w, r->truth->model, r->truth->p, 0, 4);
        vvs_json_key(w, "distortion");
        param_obj(w, r->truth->model, r->truth->p, 4, vvs_model_nparams(r->truth->model));
        vvs_json_obj_end(w);
    }
}

/* One element of "views". */
static void json_view(vvs_json_writer *w, const cli_result *r, const cli_view_result *v)
{
    vvs_json_obj_begin(w);
    vvs_json_key(w, "name");
    vvs_json_str(w, v->name);
    if (v->method) {
        vvs_json_key(w, "status");
        vvs_json_str(w, cli_status_name(v->status));
        vvs_json_key(w, "method");
        vvs_json_str(w, v->method);
        vvs_json_key(w, "iterations");
        vvs_json_int(w, (long)v->iterations);
        vvs_json_key(w, "termination");
        vvs_json_str(w, cli_term_name(v->termination));
        if (v->ambiguity >= VVS_R(0.0)) {
            vvs_json_key(w, "ambiguity");
            vvs_json_num(w, (double)v->ambiguity);
        }
    }
    vvs_json_key(w, "n_points");
    vvs_json_int(w, (long)v->err.n);
    vvs_json_key(w, "pose");
    if (v->has_pose)
        num_arr(w, v->pose, 6);
    else
        vvs_json_null(w);
    vvs_json_key(w, "rms_px");
    vvs_json_num(w, v->has_pose ? (double)v->err.rms_px : (double)NAN);
    vvs_json_key(w, "max_px");
    vvs_json_num(w, v->has_pose ? (double)v->err.max_px : (double)NAN);
    vvs_json_key(w, "stddev_pose");
    if (v->has_pose)
        num_arr(w, v->stddev_pose, 6);
    else
        vvs_json_null(w);
    if (r->estimated) {
        vvs_json_key(w, "outlier");
        vvs_json_bool(w, v->outlier);
        vvs_json_key(w, "dropped");
        vvs_json_bool(w, v->dropped);
    }
    if (v->has_truth) {
        vvs_json_key(w, "truth_err_rot_deg");
        vvs_json_num(w, (double)v->truth_rot_deg);
        vvs_json_key(w, "truth_err_trans_mm");
        vvs_json_num(w, (double)v->truth_trans_mm);
    }
    vvs_json_obj_end(w);
}

int cli_print_json(FILE *f, const cli_result *r)
{
    vvs_json_writer w;
    int32_t i;

    vvs_json_init(&w, f, 1);
    vvs_json_obj_begin(&w);
    vvs_json_key(&w, "command");
    vvs_json_str(&w, r->command);
    vvs_json_key(&w, "status");
    vvs_json_str(&w, cli_status_name(r->status));
    if (r->status != VVS_OK) {
        vvs_json_key(&w, "error");
        vvs_json_str(&w, r->error ? r->error : vvs_strerror(r->status));
    }
    json_camera(&w, r);
    vvs_json_key(&w, "n_points");
    vvs_json_int(&w, (long)r->n_points);
    stats_keys(&w, &r->err);
    vvs_json_key(&w, "sigma_px");
    vvs_json_num(&w, (double)r->sigma_px);
    if (r->estimated) {
        vvs_json_key(&w, "initial_mean_px");
        vvs_json_num(&w, (double)r->initial_mean_px);
    }
    vvs_json_key(&w, "iterations");
    vvs_json_int(&w, (long)r->iterations);
    vvs_json_key(&w, "termination");
    vvs_json_str(&w, cli_term_name(r->termination));
    vvs_json_key(&w, "cond");
    vvs_json_num(&w, (double)r->cond);
    json_inputs(&w, r);
    vvs_json_key(&w, "output");
    vvs_json_str(&w, r->output);
    if (r->quality) {
        vvs_json_key(&w, "quality");
        cli_json_quality(&w, r->quality, r->max_corner_px);
    }
    vvs_json_key(&w, "views");
    vvs_json_arr_begin(&w);
    for (i = 0; i < r->nviews; i++)
        json_view(&w, r, &r->views[i]);
    vvs_json_arr_end(&w);
    vvs_json_obj_end(&w);
    return vvs_json_end(&w) == VVS_OK ? 0 : -1;
}

void cli_json_pose(vvs_json_writer *w, const vvs_pose *p)
{
    vvs_real v[6];
    int k;
    vvs_pose_to_vec(p, v);
    vvs_json_arr_begin_flat(w);
    for (k = 0; k < 6; k++)
        vvs_json_num(w, (double)v[k]);
    vvs_json_arr_end(w);
}
