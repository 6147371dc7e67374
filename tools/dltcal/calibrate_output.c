/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* calibrate_output.c: what dltcal calibrate writes: the models, the
 * summary with the messages of the images that failed, and --outliers
 * FILE. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cmd_calibrate.h"

/* DIR/<image's base name without extension>.cameramodel; with path_names
 * the image's whole path, '/' as '_' ("left/cam0.png": left_cam0). */
static char *model_path(const char *dir, const char *image, int path_names)
{
    const char *base = strrchr(image, '/');
    base = base && !path_names ? base + 1 : image;
    while (path_names && (base[0] == '.' || base[0] == '/') && base[1])
        base++;
    if (!*base)
        base = "camera";
    size_t n = strlen(base);
    const char *dot = strrchr(base, '.');
    if (dot && dot != base)
        n = (size_t)(dot - base);
    size_t len = strlen(dir) + n + 32;
    char *p = malloc(len);
    if (p)
        snprintf(p, len, "%s/%.*s.cameramodel", dir, (int)n, base);
    for (char *c = p ? p + strlen(dir) + 1 : NULL; c && *c; c++)
        *c = *c == '/' ? '_' : *c;
    return p;
}

/* The points are spread in depth: the scatter's smallest eigenvalue is
 * above this share of its largest (0 for a plane; a 1 %-thick slab is
 * 1e-4). */
#define SPREAD_PLANARITY 0.01

/* A failure that is not about the points' number, shape or side: the
 * pixels do not fit one camera (issue 22, item 16: mismatched
 * correspondences were "coplanar" at planarity 0.54, "too few" at 8
 * points, "mirrored" with 0 points behind). */
static void mismatched(const char *name, const dltcal_view *v, const char *what)
{
    cli_error("calibrate", "%s: %s, although the %zu points are spread in depth: the pixels "
              "do not fit one camera's view of these points: are the correspondences "
              "matched, the points of one image, the pixels in one convention?", name,
              what, v->n);
}

/* The reason of a failure in words, with what the DLT of the image
 * measured: only what was seen. */
static void explain(const options *o, const dltcal_view *v, const result *r)
{
    const int st = r->status;
    const char *name = v->name[0] ? v->name : "(the points)";
    dltcal_projection P;
    dltcal_report rep;
    const int plain = dltcal_estimate(v->n, v->world, v->image, &P, &rep);
    const int spread = rep.planarity >= SPREAD_PLANARITY && v->n >= 6 && plain != st;
    switch (st) {
    case DLTCAL_ETOOFEW:
        if (spread)
            mismatched(name, v, "fewer than 6 points agree with one camera");
        else
            cli_error("calibrate", "%s: %zu points: %s", name, v->n, dltcal_strerror(st));
        break;
    case DLTCAL_ENONFINITE:
        if (rep.bad_index < v->n)
            cli_error("calibrate", "%s: point %zu (line %ld): %s", name, rep.bad_index,
                      v->origin[rep.bad_index].line, dltcal_strerror(st));
        else
            cli_error("calibrate", "%s: %s", name, dltcal_strerror(st));
        break;
    case DLTCAL_ECOPLANAR:
        if (rep.planarity >= SPREAD_PLANARITY)
            mismatched(name, v, "the DLT's system is degenerate");
        else
            cli_error("calibrate", "%s: %s (planarity %.2g); for a flat board, put it on "
                      "the plane z = 0 and give 2 or more images of it: the planar method "
                      "then runs", name, dltcal_strerror(st), rep.planarity);
        break;
    case DLTCAL_EMIRRORED:
        if (rep.n_behind > 0)
            cli_error("calibrate", "%s: %zu of %zu points behind the camera: %s", name,
                      rep.n_behind, v->n, dltcal_strerror(st));
        else
            mismatched(name, v, "the camera of the points that agree puts them behind "
                                   "it");
        break;
    case DLTCAL_EINVAL:
        cli_error("calibrate", "%s: %s: the world's spread must be within 1e-140 to "
                  "1e140 (change its unit)", name, dltcal_strerror(st));
        break;
    case DLTCAL_EOUTLIERS:
        cli_error("calibrate", "%s: %s; the threshold is --ransac-px for RANSAC, then "
                  "--k-sigma times the noise of the weighted residuals of all the images "
                  "calibrated together (with weights, such as corner levels, that differ "
                  "between images, an image whose weighted residuals stand out loses "
                  "its points: a noisier one, or one whose levels claim more precision "
                  "than the others', such as level 0 among images at level 8)%s",
                  name, dltcal_strerror(st),
                  o->lensmodel != DLTCAL_LENS_PINHOLE ? ""
                  : "; with the pinhole model (the default) a lens's distortion, "
                    "largest near the image's edges, can leave too few points within "
                    "the threshold: --lensmodel LENSMODEL_OPENCV5 (or OPENCV8) models it");
        break;
    default:
        cli_error("calibrate", "%s: %s", name, dltcal_strerror(st));
    }
}

/* The size of image: --imagersize when given, else from the image's file.
 * Returns 1 if known, 0 if there is no such file, -1 if its size could not
 * be read (why in *err). Prints nothing: any thread may call it. */
static int image_size_quiet(const options *o, const char *image, unsigned size[2],
                            dltcal_error *err)
{
    struct stat sb;
    size[0] = o->size[0];
    size[1] = o->size[1];
    if (o->have_size) /* --imagersize wins */
        return 1;
    if (image[0] && stat(image, &sb) == 0)
        return dltcal_image_size(image, &size[0], &size[1], err) == DLTCAL_OK ? 1 : -1;
    return 0;
}

/* The same, a size that could not be read said. */
static int image_size(const options *o, const char *image, unsigned size[2])
{
    dltcal_error err = {0};
    const int have = image_size_quiet(o, image, size, &err);
    if (have < 0)
        cli_error("calibrate", "%s", err.message);
    return have;
}

/* A model made ready by any thread (prepare_model: its image size, its
 * text in a temporary file of its own batch), then said and added to the
 * batch of every model by the main thread, in the images' order
 * (finish_model), so that the messages, and which model fails first, are
 * those of one thread. */
typedef struct model_ready {
    char *path;        /* the model's path (NULL: out of memory) */
    const char *image;
    int have;          /* image_size_quiet(): 1, 0 or -1 */
    int st;            /* DLTCAL_OK, or the model could not be made */
    double skew;       /* left out of the model */
    dltcal_error err;  /* why the size could not be read, or the model made */
    dltcal_file_batch batch; /* the model's temporary file */
} model_ready;

/* The model of lens and pose at r->path (taken: freed by finish_model or
 * discard_model) into r's own batch. Prints nothing. */
static void prepare_model(const options *o, model_ready *r, char *path, const char *image,
                          const dltcal_lens *lens, const dltcal_pose *pose,
                          const dltcal_board_solve *solve, const char *what)
{
    unsigned size[2];
    memset(r, 0, sizeof *r);
    r->path = path;
    r->image = image;
    r->have = image_size_quiet(o, image, size, &r->err);
    if (!path || r->have != 1)
        return;
    dltcal_model m;
    char comment[768];
    const char *input = o->points ? o->points : o->corners ? o->corners : o->detections;
    snprintf(comment, sizeof comment, "generated by dltcal %s calibrate from %s: %s",
             dltcal_version(), input, what);
    if (dltcal_model_from_lens(lens, pose, size[0], size[1], &m, &r->skew) != DLTCAL_OK) {
        snprintf(r->err.message, sizeof r->err.message,
                 "%s: the camera found (fx %.6g, fy %.6g) is not one a model can hold", path,
                 lens->p[DLTCAL_PARAM_FX], lens->p[DLTCAL_PARAM_FY]);
        r->st = DLTCAL_EIO;
        return;
    }
    if (dltcal_model_write_batch(&r->batch, path, &m, solve, comment, &r->err) != DLTCAL_OK)
        r->st = DLTCAL_EIO;
    dltcal_model_free(&m);
}

/* Give up a model made ready: its temporary file removed. */
static void discard_model(model_ready *r)
{
    dltcal_file_batch_abort(&r->batch);
    free(r->path);
    r->path = NULL;
}

/* Say what became of the model r and add it to the batch b. Returns
 * DLTCAL_OK, DLTCAL_EIO (b given up) or DLTCAL_EINVAL (no image size),
 * reported; *word says it in the summary. */
static int finish_model(dltcal_file_batch *b, model_ready *r, const char **word)
{
    const char *image = r->image;
    int st = DLTCAL_OK;
    if (r->have < 0)
        cli_error("calibrate", "%s", r->err.message);
    if (!r->path) {
        cli_error("calibrate", "out of memory");
        dltcal_file_batch_abort(b);
        st = DLTCAL_EIO;
        *word = cli_status_word(DLTCAL_ENOMEM);
    } else if (r->have != 1) {
        cli_error("calibrate", "%s: no image size: %s; give --imagersize W H",
                  image[0] ? image : "(the points)",
                  r->have ? "its size could not be read (above)"
                          : "the image file is not there");
        st = DLTCAL_EINVAL;
        *word = "no-imagersize";
    } else if (r->st != DLTCAL_OK || dltcal_file_batch_merge(b, &r->batch, &r->err) != DLTCAL_OK) {
        cli_error("calibrate", "%s", r->err.message[0] ? r->err.message : "out of memory");
        dltcal_file_batch_abort(b);
        st = DLTCAL_EIO;
        *word = cli_status_word(st);
    } else if (r->skew != 0) {
        cli_error("calibrate", "the skew (%.4g px) has no place in mrcal's models and is "
                  "left out of %s", r->skew, r->path);
    }
    discard_model(r);
    return st;
}

/* Add the model of lens and pose at path (NULL: out of memory) to the
 * batch b, the image size from image_size(): prepare_model() and
 * finish_model() at once. */
static int write_model(const options *o, dltcal_file_batch *b, char *path, const char *image,
                       const dltcal_lens *lens, const dltcal_pose *pose,
                       const dltcal_board_solve *solve, const char *what, const char **word)
{
    model_ready r;
    prepare_model(o, &r, path, image, lens, pose, solve, what);
    return finish_model(b, &r, word);
}

/* The model of one image, its camera posed as the image saw the target,
 * made ready (prepare_model). */
static void prepare_view_model(const options *o, const dltcal_view *v, const result *r,
                               model_ready *ready)
{
    char what[512];
    snprintf(what, sizeof what, "%s%s%zu points, %zu outliers, RMS %.3f px",
             v->name[0] ? v->name : "", v->name[0] ? ": " : "", r->lv.n_used,
             v->n - r->lv.n_used, r->lv.rms_px);
    char *path = o->model && !o->corners ? strdup(o->model) : model_path(o->outdir, v->name, o->path_names);
    prepare_model(o, ready, path, v->name, &r->lens, &r->lv.pose, NULL, what);
}

/* mrcal's setting (--corners-cache): the camera itself is the reference,
 * so its model has identity extrinsics; with the views of one pooled
 * calibration it holds mrcal's optimization_inputs too. */
static int write_camera_model(const options *o, dltcal_file_batch *b, const char *path,
                              const dltcal_views *views, const calibration *cal,
                              const result *r, size_t used)
{
    const dltcal_board_solve solve = {cal->nviews, cal->lv, o->width_n,
                                      o->height_n ? o->height_n : o->width_n, o->spacing,
                                      o->fixed};
    const int pooled = o->shared || strcmp(r->method, "planar") == 0;
    static const dltcal_pose identity = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0}};
    char what[256];
    snprintf(what, sizeof what, "the camera (the reference frame), from %zu of %zu images",
             used, views->nviews);
    const char *word;
    const char *image = views->nviews ? views->views[0].name : "";
    return write_model(o, b, path ? strdup(path) : NULL, image, &r->lens, &identity,
                       pooled && !o->no_inputs ? &solve : NULL, what, &word);
}


/* 1 if two of the n model paths are the same (or one is the camera's
 * own model, with --corners-cache); names[i] are freed by the caller. */
static int repeats(char **names, size_t n)
{
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            if (names[i] && names[j] && strcmp(names[i], names[j]) == 0)
                return 1;
    return 0;
}

/* Model names that are unique: the images' base names, or their paths
 * when base names repeat (left/cam0.png, right/cam0.png). Returns CLI_OK or
 * CLI_USAGE (printed). */
static int plan_names(options *o, const dltcal_views *views)
{
    const size_t n = views->nviews + (o->corners ? 1 : 0);
    char **names = calloc(n ? n : 1, sizeof *names);
    int st = names ? CLI_OK : CLI_USAGE;
    for (o->path_names = 0; st == CLI_OK && o->path_names < 2; o->path_names++) {
        for (size_t i = 0; i < views->nviews; i++) {
            free(names[i]);
            names[i] = model_path(o->outdir, views->views[i].name, o->path_names);
        }
        if (o->corners)
            names[n - 1] = names[n - 1] ? names[n - 1] : model_path(o->outdir, "camera", 0);
        if (!repeats(names, n))
            break;
    }
    if (st == CLI_OK && o->path_names == 2) {
        cli_error("calibrate", "--outdir %s: two images would get one model name, even "
                  "after their folders (an image called camera.* with --corners-cache "
                  "is one): rename them", o->outdir);
        st = CLI_USAGE;
    }
    for (size_t i = 0; names && i < n; i++)
        free(names[i]);
    free(names);
    return st;
}

/* Every image that gets a model has a size (its file, or --imagersize):
 * checked before anything is computed. */
static int sizes_known(const options *o, const dltcal_views *views)
{
    if (o->have_size || !(o->model || o->outdir) || (o->corners && o->model))
        return CLI_OK;
    for (size_t i = 0; i < views->nviews; i++) {
        struct stat sb;
        const char *name = views->views[i].name;
        if (!name[0] || stat(name, &sb) != 0) {
            cli_error("calibrate", "%s: no image size for its model (the image file is not "
                      "there): give --imagersize W H", name[0] ? name : "(the points)");
            return CLI_USAGE;
        }
    }
    return CLI_OK;
}

/* No output is an input or another output (issue 22, item 7: -o,
 * --residuals, --outliers, --dlt naming --points or each other, a model
 * of --outdir, destroyed them). Returns CLI_OK or CLI_USAGE (printed). */
static int files_apart(const options *o, const dltcal_views *views)
{
    cli_files fs = {0};
    const size_t n = o->outdir ? views->nviews + 1 : 0;
    char **models = calloc(n + 1, sizeof *models);
    char *profile = o->dlt && o->lensmodel != DLTCAL_LENS_PINHOLE
                        ? cli_profile_path(o->dlt) : NULL;
    cli_files_add(&fs, o->points, "--points", 0);
    cli_files_add(&fs, o->corners, "--corners-cache", 0);
    cli_files_add(&fs, o->target, "--target", 0);
    cli_files_add(&fs, o->target ? o->detections : NULL, "DETECTIONS", 0);
    cli_files_add(&fs, "-", "standard output (the summary)", 1);
    cli_files_add(&fs, o->model, "-o", 1);
    cli_files_add(&fs, o->outliers, "--outliers", 1);
    cli_files_add(&fs, o->residuals, "--residuals", 1);
    cli_files_add(&fs, o->dlt, "--dlt", 1);
    cli_files_add(&fs, profile, "--dlt's profile", 1);
    for (size_t i = 0; models && i < views->nviews && o->outdir; i++)
        cli_files_add(&fs, models[i] = model_path(o->outdir, views->views[i].name,
                                                  o->path_names), "--outdir's model", 1);
    if (models && o->outdir && o->corners)
        cli_files_add(&fs, models[n - 1] = model_path(o->outdir, "camera", 0),
                      "--outdir's model", 1);
    if (!models)
        fs.failed = 1;
    const int st = cli_files_check("calibrate", &fs);
    cli_files_free(&fs);
    for (size_t i = 0; models && i < n; i++)
        free(models[i]);
    free(models);
    free(profile);
    return st;
}

int calibrate_outputs_ready(options *o, const dltcal_views *views)
{
    const size_t nviews = views->nviews;
    if (o->dlt && o->lensmodel != DLTCAL_LENS_PINHOLE &&
        o->lensmodel != DLTCAL_LENS_OPENCV4 && o->lensmodel != DLTCAL_LENS_OPENCV5) {
        cli_error("calibrate", "--dlt with --lensmodel %s: the camera profile that holds "
                  "the distortion beside the DLT (Argus's, easyWand's, DLTdv 8's) has k1 k2 "
                  "p1 p2 k3 only; calibrate with LENSMODEL_OPENCV5, OPENCV4 or PINHOLE, or "
                  "keep the .cameramodel files (dltcal triangulate --models reads them)",
                  dltcal_lensmodel_name(o->lensmodel));
        return CLI_USAGE;
    }
    if (o->model && nviews != 1 && !o->corners) {
        cli_error("calibrate", "-o MODEL takes one image, the input has %zu (use --outdir)",
                  nviews);
        return CLI_USAGE;
    }
    if (sizes_known(o, views) != CLI_OK || (o->outdir && plan_names(o, views) != CLI_OK) ||
        files_apart(o, views) != CLI_OK)
        return CLI_USAGE;
    return o->outdir ? cli_outdir("calibrate", o->outdir) : CLI_OK;
}

/* Image i gets a model of its own. */
static int has_model(const options *o, const result *r)
{
    return r->status == DLTCAL_OK && (o->model || o->outdir) && !(o->corners && o->model);
}

/* Image i: its model (made ready in ready[i]) said and added to b, unless
 * b was given up (*lost), or why it failed. */
static void stage_image(const options *o, const dltcal_view *v, calibration *cal, size_t i,
                        dltcal_file_batch *b, int *lost, model_ready *ready)
{
    result *ri = &cal->res[i];
    ri->word = cli_status_word(ri->status);
    if (ri->status == DLTCAL_OK && (o->model || o->outdir)) {
        if (!*lost && has_model(o, ri))
            ri->status = finish_model(b, &ready[i], &ri->word);
        *lost |= ri->status == DLTCAL_EIO;
    } else if (ri->status != DLTCAL_OK && !cal->whole_failed) {
        explain(o, v, ri);
    }
}

/* mrcal's setting (--corners-cache): one model of the camera, the
 * reference frame. Returns CLI_OK or CLI_USAGE. */
static int write_reference(const options *o, dltcal_file_batch *b, const dltcal_views *views,
                           const calibration *cal)
{
    size_t used = 0, any = 0;
    for (size_t i = 0; i < cal->nviews; i++)
        if (cal->lv[i].status == DLTCAL_OK && cal->res[i].status == DLTCAL_OK)
            used++, any = i;
    if (!o->corners || !(o->model || o->outdir) || !used || cal->whole_failed)
        return CLI_OK;
    char *path = o->model ? strdup(o->model) : model_path(o->outdir, "camera", 0);
    int st = write_camera_model(o, b, path, views, cal, &cal->res[any], used);
    free(path);
    return st == DLTCAL_OK ? CLI_OK : CLI_USAGE;
}

/* --dlt FILE: the coefficients of every image that was calibrated, in
 * the summary's order: of its undistorted pixels, with the distortion in
 * the camera profile beside FILE (cli_profile.c) when the lens model
 * has one. Returns CLI_OK or CLI_USAGE (printed). */
static int write_dlt(const options *o, const dltcal_views *views, const calibration *cal,
                     dltcal_file_batch *b)
{
    const size_t nv = cal->nviews ? cal->nviews : 1;
    dltcal_projection *P = malloc(nv * sizeof *P);
    double *heights = malloc(nv * sizeof *heights);
    dltcal_lens *lenses = malloc(nv * sizeof *lenses);
    unsigned *sizes = malloc(2 * nv * sizeof *sizes);
    const char **names = malloc(nv * sizeof *names);
    const int profile = o->lensmodel != DLTCAL_LENS_PINHOLE;
    size_t n = 0, skipped = 0;
    int st = P && heights && lenses && sizes && names ? CLI_OK : CLI_USAGE;
    for (size_t i = 0; st == CLI_OK && i < cal->nviews; i++) {
        const result *r = &cal->res[i];
        dltcal_camera cam;
        dltcal_lens pin = r->lens; /* the undistorted pixels' camera */
        pin.lensmodel = DLTCAL_LENS_PINHOLE;
        for (int k = DLTCAL_PARAM_K1; k < DLTCAL_PARAM_SKEW; k++)
            pin.p[k] = 0;
        if (r->status != DLTCAL_OK ||
            dltcal_camera_from_lens(&pin, &r->lv.pose, &cam) != DLTCAL_OK) {
            skipped++;
            continue;
        }
        if ((profile || dltcal_pixels_needs_height(o->pixels)) &&
            image_size(o, views->views[i].name, &sizes[2 * n]) != 1) {
            cli_error("calibrate", "--dlt: %s: no image size (give --imagersize W H)",
                      views->views[i].name);
            st = CLI_USAGE;
        }
        heights[n] = dltcal_pixels_needs_height(o->pixels) ? sizes[2 * n + 1] : 0;
        lenses[n] = r->lens;
        names[n] = views->views[i].name;
        dltcal_compose(&cam, &P[n++]);
    }
    dltcal_error err = {0};
    if (st == CLI_OK && n == 0)
        cli_error("calibrate", "--dlt %s: no image was calibrated: nothing written", o->dlt);
    else if (st == CLI_OK && profile)
        st = cli_write_profile("calibrate", b, o->dlt, o->pixels, n, lenses, sizes, names);
    if (st == CLI_OK && n > 0 &&
        dltcal_dlt_write_cameras_batch(b, o->dlt, o->pixels, n, heights, n, P, &err) !=
            DLTCAL_OK)
        st = cli_fail("calibrate", &err);
    else if (st == CLI_OK && n > 0 && skipped)
        cli_error("calibrate", "--dlt %s: %zu columns, for the %zu images that were "
                  "calibrated (%zu failed and have none)", o->dlt, n, n, skipped);
    if (!P || !heights || !lenses || !sizes || !names)
        cli_error("calibrate", "out of memory");
    free(P);
    free(heights);
    free(lenses);
    free(sizes);
    free(names);
    return st == CLI_OK && n == 0 ? CLI_PARTIAL : st;
}

/* A vnlog written whole or not at all: in memory until the end. */
typedef struct {
    FILE *f;
    char *buf;
    size_t len;
} mem_file;

static int mem_open(mem_file *m, const char *path, const char *legend)
{
    memset(m, 0, sizeof *m);
    if (!path)
        return CLI_OK;
    if (!(m->f = open_memstream(&m->buf, &m->len))) {
        cli_error("calibrate", "out of memory");
        return CLI_USAGE;
    }
    fputs(legend, m->f);
    return CLI_OK;
}

/* Close m and add it to b for path (b NULL: discard it). Returns 1 if
 * that failed (printed; b given up). */
static int mem_stage(mem_file *m, const char *path, dltcal_file_batch *b)
{
    int failed = 0;
    if (m->f) {
        dltcal_error err = {0};
        fclose(m->f);
        if (b && dltcal_file_batch_add(b, path, m->buf, m->len, &err) != DLTCAL_OK) {
            cli_error("calibrate", "%s", err.message);
            failed = 1;
        }
    }
    free(m->buf);
    memset(m, 0, sizeof *m);
    return failed;
}

/* What write_models' threads share (each its own ready[i]). */
typedef struct {
    const options *o;
    const dltcal_views *views;
    const calibration *cal;
    model_ready *ready;
} ready_job;

/* Image i's model made ready: any thread (its own temporary file, nothing
 * printed). */
static void prepare_one(void *ctx, size_t i)
{
    const ready_job *job = ctx;
    if (has_model(job->o, &job->cal->res[i]))
        prepare_view_model(job->o, &job->views->views[i], &job->cal->res[i], &job->ready[i]);
}

void calibrate_models_make(const options *o, calibration *cal)
{
    if (o->model || o->outdir)
        cal->ready = calloc(cal->nviews ? cal->nviews : 1, sizeof *cal->ready);
}

void calibrate_prepare_model(const options *o, const dltcal_views *views, calibration *cal,
                             size_t i)
{
    if (cal->ready && has_model(o, &cal->res[i]))
        prepare_view_model(o, &views->views[i], &cal->res[i], &cal->ready[i]);
}

/* Every model into the batch b (committed with every other output by
 * calibrate_write): made ready --jobs at once (as each image is
 * calibrated alone, or all after a pooled calibration), each in a
 * temporary file of its own, then added to b in the images' order.
 * Returns 1 when one could not be (b given up), else 0. */
static int stage_models(const options *o, const dltcal_views *views, calibration *cal,
                        dltcal_file_batch *b)
{
    int lost = 0;
    const int models = o->model || o->outdir;
    model_ready *ready = cal->ready;
    cal->ready = NULL; /* ours now */
    if (models && !ready)
        ready = calloc(cal->nviews ? cal->nviews : 1, sizeof *ready);
    if (models && !ready) {
        cli_error("calibrate", "out of memory");
        lost = 1;
    } else if (models && !cal->ready_done) {
        const ready_job job = {o, views, cal, ready};
        cli_jobs_run(o->jobs, cal->nviews, 1, prepare_one, (void *)&job, "calibrate", "models");
    }
    for (size_t i = 0; i < cal->nviews; i++) /* ready NULL: no models, or lost */
        stage_image(o, &views->views[i], cal, i, b, &lost, ready);
    for (size_t i = 0; ready && i < cal->nviews; i++)
        discard_model(&ready[i]); /* those after a failure: never added */
    free(ready);
    return lost || write_reference(o, b, views, cal) != CLI_OK;
}

/* Nothing was written: every image that had a model says io-error. */
static void mark_lost(const options *o, calibration *cal)
{
    size_t lost_models = 0;
    for (size_t i = 0; i < cal->nviews; i++) {
        result *ri = &cal->res[i];
        if (ri->status == DLTCAL_OK && (o->model || o->outdir) && !(o->corners && o->model)) {
            ri->status = DLTCAL_EIO;
            ri->word = cli_status_word(DLTCAL_EIO);
        }
        lost_models += ri->status == DLTCAL_EIO;
    }
    cli_error("calibrate", "no output written: the models, --dlt, --outliers and --residuals "
              "are written together or not at all (%zu image%s without a model)", lost_models,
              lost_models == 1 ? "" : "s");
}

/* Image i's outliers and residuals into their files (outf, resf may be
 * NULL). */
static void image_files(const options *o, const dltcal_view *v, calibration *cal, size_t i,
                       FILE *outf, FILE *resf)
{
    result *ri = &cal->res[i];
    if (ri->status == DLTCAL_OK && outf)
        print_outliers(outf, v, ri, cal->mask[i]);
    if (ri->status == DLTCAL_OK && resf) {
        /* --loo: each point against the DLT of the others (NaN: none) */
        double *loo = o->loo ? malloc((v->n ? v->n : 1) * sizeof *loo) : NULL;
        for (size_t k = 0; loo && k < v->n; k++)
            loo[k] = strtod("nan", NULL);
        if (loo && dltcal_estimate_loo(v->n, v->world, v->image, loo) != DLTCAL_OK)
            for (size_t k = 0; k < v->n; k++)
                loo[k] = NAN; /* none: '-' */
        print_residuals(resf, v, ri, cal->mask[i], loo);
        free(loo);
    }
}

/* Every output, in one batch, committed before the summary is printed
 * (issue 22, item 15: a failed --residuals was reported as a failed
 * image, and --dlt failed after every model was in place): the summary
 * says what was written. */
int calibrate_write(const options *o, const dltcal_views *views, calibration *cal)
{
    const size_t nv = cal->nviews;
    mem_file outliers, residuals;
    if (mem_open(&outliers, o->outliers, "# image tag_id corner line u v error_px\n") ||
        mem_open(&residuals, o->residuals,
                 o->loo ? "# image point u v du dv error_px weight outlier loo_dlt_px\n"
                        : "# image point u v du dv error_px weight outlier\n")) {
        mem_stage(&outliers, NULL, NULL);
        return CLI_USAGE;
    }
    dltcal_file_batch b = {0};
    int failed = 0, status = CLI_OK;
    for (size_t i = 0; i < nv; i++) /* the calibrations that failed, not the files */
        failed += cal->res[i].status != DLTCAL_OK;
    int lost = stage_models(o, views, cal, &b);
    for (size_t i = 0; i < nv; i++)
        image_files(o, &views->views[i], cal, i, outliers.f, residuals.f);
    if (residuals.f)
        print_pooled(residuals.f, cal);
    if (!lost && o->dlt) {
        status = write_dlt(o, views, cal, &b);
        lost = status == CLI_USAGE;
    }
    lost |= mem_stage(&outliers, o->outliers, lost ? NULL : &b);
    lost |= mem_stage(&residuals, o->residuals, lost ? NULL : &b);
    dltcal_error err = {0};
    if (!lost && dltcal_file_batch_commit(&b, &err) != DLTCAL_OK) {
        cli_error("calibrate", "%s", err.message);
        lost = 1;
    }
    dltcal_file_batch_abort(&b);
    if (lost)
        mark_lost(o, cal);
    print_legend(o);
    for (size_t i = 0; i < nv; i++)
        print_row(o, &views->views[i], &cal->res[i], cal->mask[i]);
    print_pooled(stdout, cal);
    if (failed)
        cli_error("calibrate", "%d of %zu image%s failed", failed, nv, nv == 1 ? "" : "s");
    if (lost)
        return CLI_USAGE;
    return status == CLI_OK && failed ? CLI_PARTIAL : status;
}
