/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* triangulate_run.c: dltcal triangulate's cameras, tracks and output. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_triangulate.h"

static int alloc_rig(tri_rig *rig, size_t n)
{
    rig->ncams = n;
    rig->cams = calloc(n ? n : 1, sizeof *rig->cams);
    rig->heights = calloc(n ? n : 1, sizeof *rig->heights);
    if (rig->cams && rig->heights)
        return CLI_OK;
    cli_error("triangulate", "out of memory");
    return CLI_USAGE;
}

static int read_dlt(const tri_args *a, tri_rig *rig)
{
    dltcal_error err = {0};
    dltcal_projection *P;
    size_t n;
    const double h = a->have_size ? a->size[1] : 0;
    if (dltcal_dlt_read_cameras(a->dlt, a->pixels, 1, &h, &n, &P, &err) != DLTCAL_OK)
        return cli_fail("triangulate", &err);
    int st = alloc_rig(rig, n);
    for (size_t i = 0; st == CLI_OK && i < n; i++) {
        rig->cams[i].P = P[i];
        rig->heights[i] = h;
    }
    dltcal_free(P);
    return st;
}

/* One model of --models into camera i. */
static int read_model(const char *path, dltcal_rig_camera *c, double *height)
{
    dltcal_model m;
    dltcal_error err = {0};
    if (dltcal_model_read(path, &m, &err) != DLTCAL_OK)
        return cli_fail("triangulate", &err);
    int st = dltcal_model_to_lens(&m, &c->lens, &c->pose);
    *height = m.imagersize[1];
    dltcal_model_free(&m);
    if (st != DLTCAL_OK) {
        cli_error("triangulate", "%s: %s (%s)", path, dltcal_strerror(st), m.lensmodel);
        return CLI_USAGE;
    }
    c->has_lens = 1;
    return CLI_OK;
}

static int read_models(const tri_args *a, tri_rig *rig)
{
    size_t n = 1;
    for (const char *p = a->models; *p; p++)
        n += *p == ',';
    char *list = malloc(strlen(a->models) + 1);
    int st = list ? alloc_rig(rig, n) : CLI_USAGE;
    if (!list) {
        cli_error("triangulate", "out of memory");
        return st;
    }
    strcpy(list, a->models);
    char *p = list;
    for (size_t i = 0; st == CLI_OK && i < n; i++) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = 0;
        if (!*p) {
            cli_error("triangulate", "--models: model %zu has no name", i + 1);
            st = CLI_USAGE;
        } else {
            st = read_model(p, &rig->cams[i], &rig->heights[i]);
        }
        p = comma ? comma + 1 : p;
    }
    free(list);
    return st;
}

int tri_read_cameras(const tri_args *a, tri_rig *rig)
{
    int st = a->dlt ? read_dlt(a, rig) : read_models(a, rig);
    if (st == CLI_OK && rig->ncams < 2) {
        cli_error("triangulate", "%zu camera: triangulation needs 2 or more", rig->ncams);
        st = CLI_USAGE;
    }
    return st;
}

int tri_read_tracks(const tri_args *a, const tri_rig *rig, dltcal_tracks *t)
{
    dltcal_error err = {0};
    if (dltcal_tracks_read(a->tracks, rig->ncams, t, &err) != DLTCAL_OK)
        return cli_fail("triangulate", &err);
    const size_t n = t->nframes * t->npoints;
    for (size_t i = 0; i < n; i++)
        for (size_t k = 0; k < rig->ncams; k++) {
            dltcal_point2 *q = &t->q[i * rig->ncams + k];
            if (q->u == q->u &&
                dltcal_point2_from_convention(a->pixels, rig->heights[k], 1, q, q) != DLTCAL_OK) {
                cli_error("triangulate", "camera %zu: the pixel convention %s needs its "
                          "image height", k + 1, dltcal_pixels_name(a->pixels));
                return CLI_USAGE;
            }
        }
    return CLI_OK;
}

static const char legend[] =
    "# frame point X Y Z ncams rms_px dltdv_res_px sigma_X sigma_Y sigma_Z "
    "max_ray_angle_deg status\n";

/* The longest row: two longs, 9 numbers, a count and a status word. */
#define ROW_MAX (2 * 21 + 10 * (CLI_NUMBER_MAX + 1) + 24 + 64)

/* Row i (frame f, point p) into s (ROW_MAX bytes), each number as
 * cli_number() or cli_short() prints it; returns its length. */
static size_t format_row(char *s, const dltcal_tracks *t, const dltcal_point3 *X,
                         const dltcal_triangulation *res, size_t f, size_t p)
{
    const size_t i = f * t->npoints + p;
    const dltcal_triangulation *r = &res[i];
    const double xyz[3] = {X[i].x, X[i].y, X[i].z};
    const double more[6] = {r->rms_px, r->dltdv_res_px, r->sigma[0], r->sigma[1],
                            r->sigma[2], r->max_ray_angle_deg};
    const char *word = cli_status_word(r->status);
    int finite = r->status == DLTCAL_OK;
    for (int k = 0; k < 9; k++)
        finite &= isfinite(k < 3 ? xyz[k] : more[k - 3]);
    if (finite) /* the usual row, in one call */
        return (size_t)snprintf(s, ROW_MAX, "%ld %ld " CLI_NUMBER_FMT " " CLI_NUMBER_FMT
                                " " CLI_NUMBER_FMT " %zu " CLI_SHORT_FMT " " CLI_SHORT_FMT
                                " " CLI_SHORT_FMT " " CLI_SHORT_FMT " " CLI_SHORT_FMT
                                " " CLI_SHORT_FMT " %.40s\n",
                                t->frame[f], t->point[p], xyz[0], xyz[1], xyz[2], r->ncams,
                                more[0], more[1], more[2], more[3], more[4], more[5], word);
    const int ok = r->status == DLTCAL_OK;
    size_t n = (size_t)snprintf(s, ROW_MAX, "%ld %ld", t->frame[f], t->point[p]);
    for (int k = 0; k < 3; k++) {
        s[n++] = ' ';
        n += (size_t)cli_number_text(s + n, ok ? xyz[k] : NAN);
    }
    n += (size_t)snprintf(s + n, ROW_MAX - n, " %zu", r->ncams);
    for (int k = 0; k < 6; k++) {
        s[n++] = ' ';
        n += (size_t)cli_short_text(s + n, ok ? more[k] : NAN);
    }
    n += (size_t)snprintf(s + n, ROW_MAX - n, " %.40s\n", word);
    return n;
}

/* Index of the point numbered id, or -1. */
static long point_index(const dltcal_tracks *t, long id)
{
    for (size_t p = 0; p < t->npoints; p++)
        if (t->point[p] == id)
            return (long)p;
    return -1;
}

static int report_wand(const tri_args *a, const dltcal_tracks *t, const dltcal_point3 *X,
                       const dltcal_triangulation *res)
{
    const long ia = point_index(t, a->wand_a), ib = point_index(t, a->wand_b);
    if (ia < 0 || ib < 0) {
        cli_error("triangulate", "--wand: no point %ld in the tracks",
                  ia < 0 ? a->wand_a : a->wand_b);
        return CLI_USAGE;
    }
    dltcal_wand w;
    if (dltcal_wand_measure(t, X, res, (size_t)ia, (size_t)ib, a->wand_length, &w)) {
        cli_error("triangulate", "--wand: no frame has both ends (points %ld and %ld) "
                  "triangulated", a->wand_a, a->wand_b);
        return CLI_PARTIAL;
    }
    char line[256];
    snprintf(line, sizeof line,
             "wand %ld-%ld: %zu frames, length mean %.6g sd %.3g, wand score %.4g %% "
             "(known length %.6g: scale factor %.6g)",
             a->wand_a, a->wand_b, w.frames, w.mean, w.sd, w.score_pct, w.length, w.scale);
    printf("## %s\n", line);
    fprintf(stderr, "dltcal triangulate: %s\n", line);
    return CLI_OK;
}

/* DLTdv's xyzres.csv beside its xyzpts.csv: "xyzpts" in the name becomes
 * "xyzres" (else "-xyzres.csv" is appended). */
static char *res_name(const char *xyzpts)
{
    const size_t n = strlen(xyzpts);
    char *s = malloc(n + 16);
    if (!s)
        return NULL;
    strcpy(s, xyzpts);
    const char *base = strrchr(s, '/') ? strrchr(s, '/') + 1 : s;
    char *hit = NULL;
    for (char *p = strstr(base, "xyzpts"); p; p = strstr(p + 1, "xyzpts"))
        hit = p;
    if (hit)
        memcpy(hit, "xyzres", 6);
    else
        strcat(s, "-xyzres.csv");
    return s;
}

static int write_xyz(const tri_args *a, const dltcal_tracks *t, const dltcal_point3 *X,
                     const dltcal_triangulation *res)
{
    char *xyzres = res_name(a->xyzpts);
    dltcal_error err = {0};
    int st = xyzres ? dltcal_xyzpts_write(a->xyzpts, xyzres, t, X, res, &err) : DLTCAL_ENOMEM;
    free(xyzres);
    if (st == DLTCAL_ENOMEM && !err.message[0])
        snprintf(err.message, sizeof err.message, "out of memory");
    return st == DLTCAL_OK ? CLI_OK : cli_fail("triangulate", &err);
}

/* A block of consecutive frames: its rows, formatted by the thread that
 * triangulated it, and its count of failures. */
typedef struct {
    char *text;
    size_t len;
    size_t bad;
    int nomem; /* the rows could not be formatted */
} tri_block;

/* What the threads of tri_run share; each block writes only its own. */
typedef struct {
    const tri_args *a;
    const tri_rig *rig;
    const dltcal_tracks *t;
    dltcal_point3 *X;
    dltcal_triangulation *res;
    size_t per;        /* frames per block */
    tri_block *blocks; /* [nframes / per, rounded up] */
} tri_job;

/* Block b: its frames triangulated (the core), then its rows formatted
 * into memory (nothing printed: that is the main thread's, in order). */
static void triangulate_block(void *ctx, size_t b)
{
    const tri_job *job = ctx;
    const dltcal_tracks *t = job->t;
    tri_block *blk = &job->blocks[b];
    const size_t f0 = b * job->per;
    const size_t f1 = t->nframes - f0 < job->per ? t->nframes : f0 + job->per;
    for (size_t f = f0; f < f1; f++) {
        const size_t i = f * t->npoints;
        size_t bad = 0;
        dltcal_triangulate_batch(job->rig->ncams, job->rig->cams, t->npoints,
                                 t->q + i * job->rig->ncams, &job->a->opt, job->X + i,
                                 job->res + i, &bad);
        blk->bad += bad;
    }
    blk->text = malloc((f1 - f0) * (t->npoints ? t->npoints : 1) * ROW_MAX);
    blk->nomem = !blk->text;
    for (size_t f = f0; blk->text && f < f1; f++)
        for (size_t p = 0; p < t->npoints; p++)
            blk->len += format_row(blk->text + blk->len, t, job->X, job->res, f, p);
}

/* Every frame, --jobs blocks at once, then the rows printed in order.
 * Returns the number of points that failed, or (size_t)-1 if out of
 * memory (printed). */
static size_t triangulate_all(tri_job *job)
{
    const size_t nf = job->t->nframes, np = job->t->npoints;
    job->per = np >= 256 ? 1 : 256 / (np ? np : 1);
    const size_t nb = (nf + job->per - 1) / job->per;
    job->blocks = calloc(nb ? nb : 1, sizeof *job->blocks);
    if (!job->blocks)
        return (size_t)-1;
    cli_jobs_run(job->a->jobs, nb, 1, triangulate_block, job, "triangulate", "blocks of frames");
    size_t failed = 0;
    int nomem = 0;
    fputs(legend, stdout);
    for (size_t b = 0; b < nb; b++) {
        nomem |= job->blocks[b].nomem;
        if (!nomem)
            fwrite(job->blocks[b].text, 1, job->blocks[b].len, stdout);
        failed += job->blocks[b].bad;
        free(job->blocks[b].text);
    }
    free(job->blocks);
    return nomem ? (size_t)-1 : failed;
}

int tri_run(const tri_args *a, const tri_rig *rig, const dltcal_tracks *t)
{
    const size_t n = t->nframes * t->npoints;
    dltcal_point3 *X = malloc((n ? n : 1) * sizeof *X);
    dltcal_triangulation *res = malloc((n ? n : 1) * sizeof *res);
    tri_job job = {a, rig, t, X, res, 0, NULL};
    const size_t failed = X && res ? triangulate_all(&job) : (size_t)-1;
    if (failed == (size_t)-1) {
        free(X);
        free(res);
        cli_error("triangulate", "out of memory");
        return CLI_USAGE;
    }
    int st = failed == n ? CLI_PARTIAL : CLI_OK;
    if (st == CLI_PARTIAL)
        cli_error("triangulate", "no point could be triangulated");
    if (a->wand) {
        int w = report_wand(a, t, X, res);
        st = w != CLI_OK ? w : st;
    }
    if (a->xyzpts && st != CLI_USAGE) {
        int w = write_xyz(a, t, X, res);
        st = w != CLI_OK ? w : st;
    }
    free(X);
    free(res);
    return st;
}
