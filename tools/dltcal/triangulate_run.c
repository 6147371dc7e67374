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
    rig->path = calloc(n ? n : 1, sizeof *rig->path);
    if (rig->cams && rig->heights && rig->path)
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
    if (st == DLTCAL_EINVAL) {
        cli_error("triangulate", "%s: not a camera: its intrinsics must be finite, fx and fy "
                  "positive", path);
        return CLI_USAGE;
    }
    if (st != DLTCAL_OK) {
        cli_error("triangulate", "%s: %s (%s)", path, dltcal_strerror(st), m.lensmodel);
        return CLI_USAGE;
    }
    c->has_lens = 1;
    return CLI_OK;
}

/* The paths of --models MODEL,MODEL,... into rig->path (in rig->list,
 * the list's copy, split at its commas). */
static int model_paths(const tri_args *a, tri_rig *rig)
{
    size_t n = 1;
    for (const char *p = a->models; *p; p++)
        n += *p == ',';
    rig->list = malloc(strlen(a->models) + 1);
    int st = rig->list ? alloc_rig(rig, n) : CLI_USAGE;
    if (!rig->list) {
        cli_error("triangulate", "out of memory");
        return st;
    }
    strcpy(rig->list, a->models);
    char *p = rig->list;
    for (size_t i = 0; st == CLI_OK && i < n; i++) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = 0;
        rig->path[i] = p;
        if (!*p) {
            cli_error("triangulate", "--models: model %zu has no name", i + 1);
            st = CLI_USAGE;
        }
        p = comma ? comma + 1 : p;
    }
    return st;
}

static int read_models(tri_rig *rig)
{
    int st = CLI_OK;
    for (size_t i = 0; st == CLI_OK && i < rig->ncams; i++)
        st = read_model(rig->path[i], &rig->cams[i], &rig->heights[i]);
    return st;
}

/* Each camera as the core sees it, alone: a degenerate one (a P whose
 * left 3x3 block is singular, coefficients all 0 or scaled to underflow,
 * fx = 0) is named before anything is computed. */
static int check_cameras(const tri_args *a, const tri_rig *rig)
{
    for (size_t k = 0; k < rig->ncams; k++) {
        const dltcal_point2 q = {0, 0};
        dltcal_point3 X;
        const int st = dltcal_triangulate_batch(1, &rig->cams[k], 0, &q, &a->opt, &X, NULL,
                                                NULL);
        if (st == DLTCAL_OK)
            continue;
        if (a->dlt)
            cli_error("triangulate", "%s: camera %zu (column %zu): %s", a->dlt, k + 1, k + 1,
                      dltcal_strerror(st));
        else
            cli_error("triangulate", "camera %zu (%s): %s", k + 1, rig->path[k],
                      dltcal_strerror(st));
        return CLI_USAGE;
    }
    return CLI_OK;
}

int tri_camera_files(const tri_args *a, tri_rig *rig, cli_files *fs)
{
    if (a->dlt) {
        cli_files_add(fs, a->dlt, "--dlt", 0);
        return CLI_OK;
    }
    int st = model_paths(a, rig);
    for (size_t i = 0; st == CLI_OK && i < rig->ncams; i++)
        cli_files_add(fs, rig->path[i], "--models", 0);
    return st;
}

int tri_read_cameras(const tri_args *a, tri_rig *rig)
{
    int st = a->dlt ? read_dlt(a, rig) : read_models(rig);
    if (st == CLI_OK && rig->ncams < 2) {
        cli_error("triangulate", "%zu camera: triangulation needs 2 or more", rig->ncams);
        st = CLI_USAGE;
    }
    return st == CLI_OK ? check_cameras(a, rig) : st;
}

void tri_rig_free(tri_rig *rig)
{
    free(rig->cams);
    free(rig->heights);
    free(rig->path);
    free(rig->list);
    free(rig->xyzres);
    memset(rig, 0, sizeof *rig);
}

int tri_read_tracks(const tri_args *a, const tri_rig *rig, dltcal_tracks *t)
{
    dltcal_error err = {0};
    if (a->ntracks > 1 && a->ntracks != rig->ncams) {
        cli_error("triangulate", "%zu TRACKS files for %zu cameras: DeepLabCut's CSV is a "
                  "file per camera, in the cameras' order", a->ntracks, rig->ncams);
        return CLI_USAGE;
    }
    const int st = a->ntracks > 1
                       ? dltcal_deeplabcut_read(a->ntracks, a->tracks, a->min_likelihood, t,
                                                &err)
                       : dltcal_tracks_read(a->tracks[0], rig->ncams, t, &err);
    if (st != DLTCAL_OK)
        return cli_fail("triangulate", &err);
    for (size_t i = 0; i < t->nobs; i++) {
        dltcal_track_obs *o = &t->obs[i];
        if (dltcal_point2_from_convention(a->pixels, rig->heights[o->camera], 1, &o->q,
                                          &o->q) != DLTCAL_OK) {
            cli_error("triangulate", "camera %u: the pixel convention %s needs its "
                      "image height", o->camera + 1, dltcal_pixels_name(a->pixels));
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

/* The row of sighting i into s (ROW_MAX bytes), each number as
 * cli_number() or cli_short() prints it; returns its length. */
static size_t format_row(char *s, const dltcal_tracks *t, const dltcal_point3 *X,
                         const dltcal_triangulation *res, size_t i)
{
    const long frame = t->frame[t->sighting[i].frame], point = t->point[t->sighting[i].point];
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
                                frame, point, xyz[0], xyz[1], xyz[2], r->ncams,
                                more[0], more[1], more[2], more[3], more[4], more[5], word);
    const int ok = r->status == DLTCAL_OK;
    size_t n = (size_t)snprintf(s, ROW_MAX, "%ld %ld", frame, point);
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

/* --wand's points are in the tracks: checked before anything is
 * computed. */
static int wand_points(const tri_args *a, const dltcal_tracks *t)
{
    const long ia = point_index(t, a->wand_a), ib = point_index(t, a->wand_b);
    if (!a->wand || (ia >= 0 && ib >= 0))
        return CLI_OK;
    cli_error("triangulate", "--wand: no point %ld in the tracks",
              ia < 0 ? a->wand_a : a->wand_b);
    return CLI_USAGE;
}

static int report_wand(const tri_args *a, const dltcal_tracks *t, const dltcal_point3 *X,
                       const dltcal_triangulation *res)
{
    const long ia = point_index(t, a->wand_a), ib = point_index(t, a->wand_b);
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

int tri_output_files(const tri_args *a, tri_rig *rig, cli_files *fs)
{
    if (!a->xyzpts)
        return CLI_OK;
    rig->xyzres = res_name(a->xyzpts);
    if (!rig->xyzres) {
        cli_error("triangulate", "out of memory");
        return CLI_USAGE;
    }
    cli_files_add(fs, a->xyzpts, "--xyzpts", 1);
    cli_files_add(fs, rig->xyzres, "--xyzpts (its xyzres.csv)", 1);
    return CLI_OK;
}

/* --xyzpts and its xyzres.csv staged in b, in place only when b is
 * committed (after standard output is written). */
static int stage_xyz(const tri_args *a, const tri_rig *rig, const dltcal_tracks *t,
                     const dltcal_point3 *X, const dltcal_triangulation *res,
                     dltcal_file_batch *b)
{
    dltcal_error err = {0};
    if (dltcal_xyzpts_write_batch(b, a->xyzpts, rig->xyzres, t, X, res, &err) == DLTCAL_OK)
        return CLI_OK;
    return cli_fail("triangulate", &err);
}

/* A block of consecutive sightings: its rows, formatted by the thread
 * that triangulated it, its count of failures and the core's status. */
typedef struct {
    char *text;
    size_t len;
    size_t bad;
    int status; /* of dltcal_triangulate_batch */
    int nomem;  /* the rows could not be formatted */
} tri_block;

/* What the threads of tri_run share; each block writes only its own. */
typedef struct {
    const tri_args *a;
    const tri_rig *rig;
    const dltcal_tracks *t;
    dltcal_point3 *X;
    dltcal_triangulation *res;
    size_t per;        /* sightings per block */
    tri_block *blocks; /* [nsightings / per, rounded up] */
} tri_job;

#define TRI_PER_BLOCK 256

/* Block b: its sightings triangulated (the core, from their pixels laid
 * out a camera each, NaN for the cameras that did not see them), then
 * its rows formatted into memory (nothing printed: that is the main
 * thread's, in order). */
static void triangulate_block(void *ctx, size_t b)
{
    const tri_job *job = ctx;
    const dltcal_tracks *t = job->t;
    const size_t nc = job->rig->ncams, s0 = b * job->per;
    const size_t s1 = t->nsightings - s0 < job->per ? t->nsightings : s0 + job->per;
    tri_block *blk = &job->blocks[b];
    dltcal_point2 *q = malloc((s1 - s0) * nc * sizeof *q);
    blk->text = q ? malloc((s1 - s0) * ROW_MAX) : NULL;
    if (!blk->text) {
        free(q);
        blk->nomem = 1;
        return;
    }
    for (size_t i = 0; i < (s1 - s0) * nc; i++)
        q[i].u = q[i].v = NAN;
    for (size_t s = s0; s < s1; s++)
        for (size_t o = t->sighting[s].first; o < t->sighting[s].first + t->sighting[s].n; o++)
            q[(s - s0) * nc + t->obs[o].camera] = t->obs[o].q;
    blk->status = dltcal_triangulate_batch(nc, job->rig->cams, s1 - s0, q, &job->a->opt,
                                           job->X + s0, job->res + s0, &blk->bad);
    free(q);
    for (size_t s = s0; blk->status == DLTCAL_OK && s < s1; s++)
        blk->len += format_row(blk->text + blk->len, t, job->X, job->res, s);
}

/* Every sighting, --jobs blocks at once. Returns the number of points
 * that failed, or (size_t)-1 (printed: out of memory, or the core
 * refused the cameras). */
static size_t triangulate_all(tri_job *job)
{
    const size_t n = job->t->nsightings;
    job->per = TRI_PER_BLOCK;
    const size_t nb = (n + job->per - 1) / job->per;
    job->blocks = calloc(nb ? nb : 1, sizeof *job->blocks);
    if (!job->blocks) {
        cli_error("triangulate", "out of memory");
        return (size_t)-1;
    }
    cli_jobs_run(job->a->jobs, nb, 1, triangulate_block, job, "triangulate", "blocks of points");
    size_t failed = 0;
    for (size_t b = 0; b < nb && failed != (size_t)-1; b++) {
        if (job->blocks[b].nomem)
            cli_error("triangulate", "out of memory");
        else if (job->blocks[b].status != DLTCAL_OK)
            cli_error("triangulate", "the cameras were refused: %s",
                      dltcal_strerror(job->blocks[b].status));
        failed = job->blocks[b].nomem || job->blocks[b].status ? (size_t)-1
                                                              : failed + job->blocks[b].bad;
    }
    return failed;
}

/* The legend and every block's rows on standard output. Returns CLI_OK or
 * CLI_USAGE (printed: it could not be written). */
static int print_rows(const tri_job *job)
{
    const dltcal_tracks *t = job->t;
    const size_t nb = (t->nsightings + job->per - 1) / job->per;
    for (size_t p = 0; t->point_name && p < t->npoints; p++) {
        printf("## point %ld: ", t->point[p]); /* a name is text from outside */
        if (cli_put_quoted(stdout, DLTCAL_QUOTE_TERMINAL, t->point_name[p]) != 0)
            fputs("(a name that could not be shown)", stdout);
        putchar('\n');
    }
    fputs(legend, stdout);
    for (size_t b = 0; b < nb; b++)
        fwrite(job->blocks[b].text, 1, job->blocks[b].len, stdout);
    if (fflush(stdout) == 0 && !ferror(stdout))
        return CLI_OK;
    cli_error("triangulate", "standard output: cannot write");
    return CLI_USAGE;
}

static void free_blocks(tri_job *job)
{
    const size_t nb = (job->t->nsightings + job->per - 1) / job->per;
    for (size_t b = 0; job->blocks && b < nb; b++)
        free(job->blocks[b].text);
    free(job->blocks);
    job->blocks = NULL;
}

int tri_run(const tri_args *a, const tri_rig *rig, const dltcal_tracks *t)
{
    if (wand_points(a, t) != CLI_OK)
        return CLI_USAGE;
    const size_t n = t->nsightings;
    dltcal_point3 *X = malloc((n ? n : 1) * sizeof *X);
    dltcal_triangulation *res = malloc((n ? n : 1) * sizeof *res);
    tri_job job = {a, rig, t, X, res, TRI_PER_BLOCK, NULL};
    if (!X || !res)
        cli_error("triangulate", "out of memory");
    const size_t failed = X && res ? triangulate_all(&job) : (size_t)-1;
    int st = failed == (size_t)-1 ? CLI_USAGE : failed == n ? CLI_PARTIAL : CLI_OK;
    dltcal_file_batch batch = {0};
    if (st != CLI_USAGE && a->xyzpts)
        st = stage_xyz(a, rig, t, X, res, &batch) == CLI_OK ? st : CLI_USAGE;
    if (st != CLI_USAGE)
        st = print_rows(&job) == CLI_OK ? st : CLI_USAGE;
    if (st == CLI_PARTIAL)
        cli_error("triangulate", "no point could be triangulated");
    if (st != CLI_USAGE && a->wand) {
        int w = report_wand(a, t, X, res);
        st = w != CLI_OK ? w : st;
    }
    dltcal_error err = {0};
    if (st != CLI_USAGE && dltcal_file_batch_commit(&batch, &err) != DLTCAL_OK)
        st = cli_fail("triangulate", &err);
    dltcal_file_batch_abort(&batch);
    free_blocks(&job);
    free(X);
    free(res);
    return st;
}
