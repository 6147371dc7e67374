/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_output.c: what dltcal calibrate-rig writes: a model per camera
 * (with mrcal's optimization_inputs of a board rig), --dlt with its camera
 * profile, --export, --residuals; each checked before anything is
 * computed, none of them an input; all put in place by one batch. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cmd_rig.h"

/* --- the paths ----------------------------------------------------------- */

/* What --export FORMAT writes for camera k (one-camera formats) or the
 * rig, in DIR. */
static const char *export_name(cli_format f, size_t k, char *buf, size_t cap)
{
    switch (f) {
    case CLI_FMT_OPENCV: snprintf(buf, cap, "camera-%zu.yaml", k); break;
    case CLI_FMT_OPENCV_XML: snprintf(buf, cap, "camera-%zu.xml", k); break;
    case CLI_FMT_ROS: snprintf(buf, cap, "camera-%zu-camera_info.yaml", k); break;
    case CLI_FMT_COLMAP: snprintf(buf, cap, "%s", k ? "images.txt" : "cameras.txt"); break;
    case CLI_FMT_KALIBR: snprintf(buf, cap, "camchain.yaml"); break;
    default: snprintf(buf, cap, "calibration.toml"); break;
    }
    return buf;
}

/* How many files format f writes for a rig of n cameras. */
static size_t export_files(cli_format f, size_t n)
{
    return f == CLI_FMT_OPENCV || f == CLI_FMT_OPENCV_XML || f == CLI_FMT_ROS ? n
           : f == CLI_FMT_COLMAP                                            ? 2
                                                                            : 1;
}

/* DIR/name, malloc'ed (NULL: out of memory). */
static char *in_dir(const char *dir, const char *name)
{
    const size_t n = strlen(dir) + strlen(name) + 2;
    char *p = malloc(n);
    if (p)
        snprintf(p, n, "%s/%s", dir, name);
    return p;
}

/* The path of camera k's model. */
static char *model_path(const rig_options *o, size_t k)
{
    char name[64];
    snprintf(name, sizeof name, "camera-%zu.cameramodel", k);
    return in_dir(o->outdir, name);
}

/* Every file the command writes, malloc'ed into paths (for cli_files,
 * which keeps pointers), NULL-terminated; NULL when out of memory. */
static char **output_paths(const rig_options *o, const rig_data *d)
{
    size_t n = d->ncams + 4;
    for (int f = 0; f < CLI_NFORMATS; f++)
        n += o->exports[f] ? export_files((cli_format)f, d->ncams) : 0;
    char **p = calloc(n, sizeof *p);
    size_t k = 0;
    int failed = !p;
    for (size_t c = 0; !failed && c < d->ncams; c++)
        failed |= !(p[k++] = model_path(o, c));
    for (int f = 0; !failed && f < CLI_NFORMATS; f++)
        for (size_t c = 0; o->exports[f] && c < export_files((cli_format)f, d->ncams); c++) {
            char name[64];
            failed |= !(p[k++] = in_dir(o->outdir, export_name((cli_format)f, c, name,
                                                                sizeof name)));
        }
    if (!failed && o->dlt)
        failed |= !(p[k++] = strdup(o->dlt)) || !(p[k++] = cli_profile_path(o->dlt));
    if (!failed && o->residuals)
        failed |= !(p[k++] = strdup(o->residuals));
    if (failed) {
        for (size_t i = 0; p && i < k; i++)
            free(p[i]);
        free(p);
        return NULL;
    }
    return p;
}

#define RIG_LISTS 7 /* --models and the tracks: comma lists */

/* The files read, by option: the comma lists (--models, the tracks: a
 * copy of each cut at its commas, into lists[RIG_LISTS], the caller's to
 * free) and every other input but the images of a glob. Returns CLI_OK
 * or CLI_USAGE (out of memory). */
static int add_inputs(const rig_options *o, cli_files *fs, char **lists)
{
    const struct {
        const char *path, *what;
    } in[] = {{o->models, "--models"},       {o->wand, "WANDTRACKS"},
              {o->background, "--background"}, {o->axes, "--axes"},
              {o->plane, "--plane"},         {o->gravity, "--gravity"},
              {o->reference_tracks, "--reference-tracks"},
              {o->profile, "--profile"},     {o->corners, "--corners-cache"},
              {o->target, "--target"},       {o->detections, "--detections"},
              {o->points, "--points"},       {o->caliscope, "--caliscope"},
              {o->reference, "--reference"}};
    for (size_t i = 0; i < sizeof in / sizeof in[0]; i++) {
        if (i >= RIG_LISTS || !in[i].path) {
            cli_files_add(fs, in[i].path, in[i].what, 0);
            continue;
        }
        if (!(lists[i] = strdup(in[i].path)))
            return CLI_USAGE;
        for (char *p = strtok(lists[i], ","); p; p = strtok(NULL, ","))
            cli_files_add(fs, p, in[i].what, 0);
    }
    return CLI_OK;
}

/* No output may be an input or another output (cli_files_check). */
static int no_clobber(const rig_options *o, const rig_data *d)
{
    char **out = output_paths(o, d);
    char *lists[RIG_LISTS] = {NULL};
    cli_files fs = {0};
    int st = CLI_USAGE;
    if (!out || add_inputs(o, &fs, lists) != CLI_OK) {
        cli_error(RIG_SUB, "out of memory");
    } else {
        for (size_t i = 0; out[i]; i++)
            cli_files_add(&fs, out[i], "an output", 1);
        st = cli_files_check(RIG_SUB, &fs);
        for (size_t i = 0; st == CLI_OK && out[i]; i++)
            st = cli_output_file(RIG_SUB, out[i]);
    }
    cli_files_free(&fs);
    for (size_t i = 0; out && out[i]; i++)
        free(out[i]);
    free(out);
    for (size_t i = 0; i < RIG_LISTS; i++)
        free(lists[i]);
    return st;
}

/* --dlt: the profile holds PINHOLE, OPENCV4, OPENCV5 only; a y flip needs
 * the heights. */
static int dlt_ready(const rig_options *o, const rig_data *d)
{
    if (o->dlt && ((d->boards && o->world == RIG_WORLD_CAMERA0) ||
                   (!d->boards && !o->axes && !o->plane && !o->reference))) {
        cli_error(RIG_SUB, "--dlt %s: the world's origin would be camera 0's centre, on its "
                  "principal plane, where the 11 coefficients cannot hold it (P34 = 0): give "
                  "%s", o->dlt, d->boards ? "--world board" : "--axes, --plane or --reference");
        return CLI_USAGE;
    }
    for (size_t k = 0; o->dlt && k < d->ncams; k++) {
        const dltcal_lensmodel m = d->cams[k].lens.lensmodel;
        if (m != DLTCAL_LENS_PINHOLE && m != DLTCAL_LENS_OPENCV4 && m != DLTCAL_LENS_OPENCV5) {
            cli_error(RIG_SUB, "--dlt with %s (%s): the camera profile that holds the "
                      "distortion beside the DLT has k1 k2 p1 p2 k3 only; calibrate with "
                      "--lensmodel LENSMODEL_OPENCV5, OPENCV4 or PINHOLE, or keep the "
                      ".cameramodel files", dltcal_lensmodel_name(m), rig_camera_name(d, k));
            return CLI_USAGE;
        }
    }
    return CLI_OK;
}

static int write_exports(const rig_options *o, const rig_data *d, const char *dir);

/* --export: a rehearsal with the starting cameras (their lens models and
 * image sizes are the result's) in a scratch folder, so that a format
 * that cannot hold them is refused before anything is computed. */
static int exports_ready(const rig_options *o, const rig_data *d)
{
    int any = 0;
    for (int f = 0; f < CLI_NFORMATS; f++)
        any |= o->exports[f];
    if (!any)
        return CLI_OK;
    const char *tmpdir = getenv("TMPDIR");
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/dltcal-rig-XXXXXX", tmpdir && *tmpdir ? tmpdir : "/tmp");
    if (!mkdtemp(dir)) {
        cli_error(RIG_SUB, "%s: cannot make a scratch folder: %s", dir, strerror(errno));
        return CLI_USAGE;
    }
    rig_data start = *d;
    dltcal_rig_camera_state cams[DLTCAL_RIG_MAX_CAMERAS];
    static const dltcal_pose identity = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0}};
    for (size_t k = 0; k < d->ncams; k++) {
        cams[k] = d->cams[k];
        cams[k].pose = identity;
    }
    start.cams = cams;
    const int st = write_exports(o, &start, dir);
    for (int f = 0; f < CLI_NFORMATS; f++)
        for (size_t k = 0; o->exports[f] && k < export_files((cli_format)f, d->ncams); k++) {
            char name[64], *path = in_dir(dir, export_name((cli_format)f, k, name, sizeof name));
            if (path)
                remove(path);
            free(path);
        }
    rmdir(dir);
    return st;
}

int rig_outputs_ready(const rig_options *o, const rig_data *d)
{
    for (size_t k = 0; k < d->ncams; k++)
        if (!d->sizes[2 * k] || !d->sizes[2 * k + 1]) {
            cli_error(RIG_SUB, "%s: no image size for its model: give --imagersize W H",
                      rig_camera_name(d, k));
            return CLI_USAGE;
        }
    if (dlt_ready(o, d) != CLI_OK || exports_ready(o, d) != CLI_OK)
        return CLI_USAGE;
    for (int k = 0; k < 2; k++) { /* standard output holds the summary */
        const char *path = k ? o->residuals : o->dlt;
        if (path && !strcmp(path, "-")) {
            cli_error(RIG_SUB, "%s -: standard output holds the summary; give a file",
                      k ? "--residuals" : "--dlt");
            return CLI_USAGE;
        }
    }
    if (cli_outdir(RIG_SUB, o->outdir) != CLI_OK)
        return CLI_USAGE;
    return no_clobber(o, d);
}

/* --- writing ------------------------------------------------------------- */

/* mrcal's optimization_inputs of a board rig on a grid, or NULL (why said
 * when it was asked for). */
static char *optimization_inputs(const rig_options *o, const rig_data *d)
{
    if (!d->boards || o->no_inputs)
        return NULL;
    if (!d->grid_w) {
        cli_error(RIG_SUB, "the board is not a flat regular grid: the models hold no "
                  "optimization_inputs (mrcal 2.2 has none for it)");
        return NULL;
    }
    const dltcal_rig_board_solve s = {&d->rig, d->sizes, d->grid_w, d->grid_h,
                                      d->grid_spacing, d->report.sigma_px};
    char *text = NULL;
    dltcal_error err = {0};
    if (dltcal_optimization_inputs_rig(&s, &text, NULL, &err) != DLTCAL_OK) {
        cli_error(RIG_SUB, "the models hold no optimization_inputs: %s", err.message);
        return NULL;
    }
    return text;
}

/* Every camera's model, into the batch b. */
static int write_models(const rig_options *o, const rig_data *d, dltcal_file_batch *b)
{
    char *inputs = optimization_inputs(o, d);
    dltcal_error err = {0};
    int st = DLTCAL_OK;
    for (size_t k = 0; k < d->ncams && st == DLTCAL_OK; k++) {
        const dltcal_rig_camera_state *c = &d->cams[k];
        dltcal_model m;
        char comment[512], *path = model_path(o, k);
        snprintf(comment, sizeof comment, "generated by dltcal %s calibrate-rig: %s of a rig "
                 "of %zu, %zu observations, %zu outliers, RMS %.3f px", dltcal_version(),
                 d->names[k], d->ncams, c->n_obs, c->n_outliers, c->rms_px);
        st = !path ? DLTCAL_ENOMEM
             : dltcal_model_from_lens(&c->lens, &c->pose, d->sizes[2 * k], d->sizes[2 * k + 1],
                                      &m, NULL);
        if (st == DLTCAL_OK) {
            st = dltcal_model_write_rig_batch(b, path, &m, (int)k, inputs, comment, &err);
            dltcal_model_free(&m);
        } else {
            snprintf(err.message, sizeof err.message, "%s: %s", d->names[k],
                     dltcal_strerror(st));
        }
        free(path);
    }
    dltcal_free(inputs);
    if (st != DLTCAL_OK) {
        cli_error(RIG_SUB, "%s: no model written (the outputs are written together or not "
                  "at all)", err.message);
        return CLI_USAGE;
    }
    return CLI_OK;
}

/* The cameras as other programs' files hold them. */
static dltcal_xcamera *xcameras(const rig_data *d)
{
    dltcal_xcamera *x = calloc(d->ncams, sizeof *x);
    for (size_t k = 0; x && k < d->ncams; k++) {
        snprintf(x[k].name, sizeof x[k].name, "%s", d->names[k]);
        x[k].lens = d->cams[k].lens;
        double R[3][3];
        memcpy(R, d->cams[k].pose.R, sizeof R);
        dltcal_matrix_to_rodrigues(R, x[k].rt);
        memcpy(x[k].rt + 3, d->cams[k].pose.t, sizeof d->cams[k].pose.t);
        x[k].imagersize[0] = d->sizes[2 * k];
        x[k].imagersize[1] = d->sizes[2 * k + 1];
    }
    return x;
}

/* --export FORMAT, each, into dir. */
static int write_exports(const rig_options *o, const rig_data *d, const char *dir)
{
    dltcal_xcamera *x = xcameras(d);
    int st = x ? DLTCAL_OK : DLTCAL_ENOMEM;
    dltcal_error err = {0};
    for (int f = 0; st == DLTCAL_OK && f < CLI_NFORMATS; f++) {
        for (size_t k = 0; o->exports[f] && k < export_files((cli_format)f, d->ncams) &&
                           st == DLTCAL_OK; k++) {
            char name[64], *path = in_dir(dir, export_name((cli_format)f, k, name,
                                                           sizeof name));
            char *images = f == CLI_FMT_COLMAP ? in_dir(dir, "images.txt") : NULL;
            st = !path || (f == CLI_FMT_COLMAP && !images) ? DLTCAL_ENOMEM
                 : f == CLI_FMT_OPENCV || f == CLI_FMT_OPENCV_XML
                     ? dltcal_opencv_write(path, &x[k], d->cams[k].rms_px,
                                           f == CLI_FMT_OPENCV_XML, &err)
                 : f == CLI_FMT_ROS    ? dltcal_ros_write(path, &x[k], &err)
                 : f == CLI_FMT_COLMAP ? dltcal_colmap_write(path, images, d->ncams, x, &err)
                 : f == CLI_FMT_KALIBR ? dltcal_kalibr_write(path, d->ncams, x, &err)
                                       : dltcal_anipose_write(path, d->ncams, x, &err);
            k += f == CLI_FMT_COLMAP; /* both files at once */
            free(path);
            free(images);
        }
    }
    free(x);
    if (st == DLTCAL_ENOMEM && !err.message[0])
        snprintf(err.message, sizeof err.message, "out of memory");
    return st == DLTCAL_OK ? CLI_OK : cli_fail(RIG_SUB, &err);
}

/* Camera k's P of undistorted pixels (K, R, t exactly). */
static void undistorted_P(const rig_data *d, size_t k, dltcal_projection *P)
{
    dltcal_lens pin = d->cams[k].lens;
    dltcal_camera cam;
    pin.lensmodel = DLTCAL_LENS_PINHOLE;
    for (int j = DLTCAL_PARAM_K1; j < DLTCAL_PARAM_SKEW; j++)
        pin.p[j] = 0;
    dltcal_camera_from_lens(&pin, &d->cams[k].pose, &cam);
    dltcal_compose(&cam, P);
}

/* --dlt FILE: each camera's P of undistorted pixels (K, R, t exactly), and
 * the profile beside it when a lens distorts, into the batch b. */
static int write_dlt(const rig_options *o, const rig_data *d, dltcal_file_batch *b)
{
    dltcal_projection *P = calloc(d->ncams, sizeof *P);
    double *heights = calloc(d->ncams, sizeof *heights);
    dltcal_lens *lenses = calloc(d->ncams, sizeof *lenses);
    const char **names = calloc(d->ncams, sizeof *names);
    int st = P && heights && lenses && names ? CLI_OK : (cli_error(RIG_SUB, "out of memory"),
                                                       CLI_USAGE);
    int distorts = 0;
    for (size_t k = 0; st == CLI_OK && k < d->ncams; k++) {
        lenses[k] = d->cams[k].lens;
        names[k] = d->names[k];
        heights[k] = d->sizes[2 * k + 1];
        distorts |= lenses[k].lensmodel != DLTCAL_LENS_PINHOLE;
        undistorted_P(d, k, &P[k]);
    }
    dltcal_error err = {0};
    if (st == CLI_OK && distorts)
        st = cli_write_profile(RIG_SUB, b, o->dlt, o->pixels, d->ncams, lenses, d->sizes,
                               names);
    if (st == CLI_OK && dltcal_dlt_write_cameras_batch(b, o->dlt, o->pixels, d->ncams,
                                                       heights, d->ncams, P,
                                                       &err) != DLTCAL_OK)
        st = cli_fail(RIG_SUB, &err);
    free(P);
    free(heights);
    free(lenses);
    free(names);
    return st;
}

/* --residuals FILE, into the batch b. */
static int write_residuals(const rig_options *o, const rig_data *d, dltcal_file_batch *b)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) {
        cli_error(RIG_SUB, "out of memory");
        return CLI_USAGE;
    }
    rig_residuals(f, d);
    fprintf(f, "## du, dv: the projected pixel minus the observed one; error_px = sqrt(du^2 "
            "+ dv^2); outlier 1: cut (or not placed)\n");
    fclose(f);
    dltcal_error err = {0};
    const int st = dltcal_file_batch_add(b, o->residuals, buf, len, &err);
    free(buf);
    return st == DLTCAL_OK ? CLI_OK : cli_fail(RIG_SUB, &err);
}

/* --dlt: every camera's coefficients exist (P34 not 0) and, with a
 * distorting lens, the profile holds it (its one focal length within 0.05
 * px), checked before anything is written. */
static int dlt_holds(const rig_options *o, const rig_data *d)
{
    for (size_t k = 0; o->dlt && k < d->ncams; k++) {
        const dltcal_lens *l = &d->cams[k].lens;
        dltcal_profile p;
        dltcal_projection P;
        double L[11], move = 0;
        undistorted_P(d, k, &P);
        if (dltcal_dlt11_from_projection(&P, L) != DLTCAL_OK) {
            cli_error(RIG_SUB, "--dlt %s: %s has the world origin on its principal plane "
                      "(P34 = 0): the 11 coefficients cannot hold it; nothing written; put "
                      "the origin elsewhere (--axes, --plane, --reference; --world board)",
                      o->dlt, rig_camera_name(d, k));
            return CLI_PARTIAL;
        }
        if (l->lensmodel == DLTCAL_LENS_PINHOLE)
            continue;
        if (dltcal_profile_from_lens(l, d->sizes[2 * k], d->sizes[2 * k + 1], o->pixels, &p,
                                     &move) != DLTCAL_OK || !(move <= 0.05)) {
            cli_error(RIG_SUB, "--dlt %s: %s: the camera profile beside it has one focal "
                      "length, which moves a pixel by %.3g px (fx %.6g, fy %.6g; more than "
                      "0.05 px): nothing written; drop --dlt, or calibrate LENSMODEL_PINHOLE",
                      o->dlt, rig_camera_name(d, k), move, l->p[DLTCAL_PARAM_FX],
                      l->p[DLTCAL_PARAM_FY]);
            return CLI_PARTIAL;
        }
    }
    return CLI_OK;
}

/* The bytes of a file written moments ago into *buf, *len (malloc'ed).
 * Returns 0, or -1 (errno). */
static int slurp(const char *path, char **buf, size_t *len)
{
    FILE *f = fopen(path, "rb");
    *buf = NULL;
    *len = 0;
    if (!f)
        return -1;
    size_t cap = 0;
    for (;;) {
        if (*len == cap) {
            char *p = realloc(*buf, cap = cap ? 2 * cap : 4096);
            if (!p)
                break;
            *buf = p;
        }
        const size_t got = fread(*buf + *len, 1, cap - *len, f);
        *len += got;
        if (got == 0)
            break;
    }
    const int bad = ferror(f) || *len == cap;
    fclose(f);
    return bad ? -1 : 0;
}

/* --export: each file written into a scratch folder inside the outdir
 * (the formats' writers write files, not bytes), then read back into the
 * batch b under its own name, so that it is put in place with the rest,
 * or not at all; the scratch folder is removed. */
static int batch_exports(const rig_options *o, const rig_data *d, dltcal_file_batch *b)
{
    int any = 0;
    for (int f = 0; f < CLI_NFORMATS; f++)
        any |= o->exports[f];
    if (!any)
        return CLI_OK;
    char *dir = in_dir(o->outdir, ".dltcal-export-XXXXXX");
    if (!dir || !mkdtemp(dir)) {
        cli_error(RIG_SUB, "%s: cannot make a scratch folder: %s", o->outdir,
                  dir ? strerror(errno) : "out of memory");
        free(dir);
        return CLI_USAGE;
    }
    int st = write_exports(o, d, dir);
    dltcal_error err = {0};
    for (int f = 0; f < CLI_NFORMATS; f++)
        for (size_t k = 0; o->exports[f] && k < export_files((cli_format)f, d->ncams); k++) {
            char name[64], *buf = NULL;
            size_t len = 0;
            export_name((cli_format)f, k, name, sizeof name);
            char *tmp = in_dir(dir, name), *path = in_dir(o->outdir, name);
            if (st == CLI_OK && (!tmp || !path))
                cli_error(RIG_SUB, "out of memory"), st = CLI_USAGE;
            else if (st == CLI_OK && slurp(tmp, &buf, &len) != 0)
                cli_error(RIG_SUB, "%s: cannot read it back: %s", tmp, strerror(errno)),
                    st = CLI_USAGE;
            else if (st == CLI_OK && dltcal_file_batch_add(b, path, buf, len, &err) != DLTCAL_OK)
                st = cli_fail(RIG_SUB, &err);
            if (tmp)
                remove(tmp);
            free(buf);
            free(tmp);
            free(path);
        }
    rmdir(dir);
    free(dir);
    return st;
}

int rig_write(const rig_options *o, rig_data *d, const rig_frame *f)
{
    dltcal_file_batch b = {0};
    dltcal_error err = {0};
    int st = dlt_holds(o, d);
    if (st == CLI_OK)
        st = write_models(o, d, &b);
    if (st == CLI_OK && o->dlt)
        st = write_dlt(o, d, &b);
    if (st == CLI_OK && o->residuals)
        st = write_residuals(o, d, &b);
    if (st == CLI_OK)
        st = batch_exports(o, d, &b);
    if (st == CLI_OK && dltcal_file_batch_commit(&b, &err) != DLTCAL_OK)
        st = cli_fail(RIG_SUB, &err);
    dltcal_file_batch_abort(&b);
    if (st == CLI_OK)
        rig_summary(stdout, o, d, f);
    return st;
}
