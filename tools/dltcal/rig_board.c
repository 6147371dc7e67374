/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_board.c: board mode of dltcal calibrate-rig: the corners read
 * (mrcal's corners, AprilTag detections of a tag grid, any board's points,
 * caliscope's xy.csv), the board (as mrcal's grid when it is one), the
 * image sizes, the rig's bodies. */
#define _POSIX_C_SOURCE 200809L
#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "rig_board.h"

/* --- the board ----------------------------------------------------------- */

static int cmp_point(const void *a, const void *b)
{
    const dltcal_point3 *p = a, *q = b;
    return p->x != q->x ? (p->x < q->x ? -1 : 1)
         : p->y != q->y ? (p->y < q->y ? -1 : 1)
         : p->z != q->z ? (p->z < q->z ? -1 : 1) : 0;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

long rig_board_mark(const rig_board *b, const dltcal_point3 *X)
{
    if (b->grid_w) {
        const double c = (X->x - b->x0) / b->spacing, r = (X->y - b->y0) / b->spacing;
        const double col = floor(c + 0.5), row = floor(r + 0.5);
        if (X->z != 0 || !(fabs(c - col) <= 1e-6 && fabs(r - row) <= 1e-6) || col < 0 ||
            row < 0 || col >= b->grid_w || row >= b->grid_h)
            return -1;
        return (long)row * b->grid_w + (long)col;
    }
    const dltcal_point3 *p = bsearch(X, b->X, b->n, sizeof *X, cmp_point);
    return p ? (long)(p - b->X) : -1;
}

/* The sorted distinct values of v[n] (in place), within tol; returns how
 * many. */
static size_t distinct(double *v, size_t n, double tol)
{
    qsort(v, n, sizeof *v, cmp_double);
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (k == 0 || v[i] - v[k - 1] > tol)
            v[k++] = v[i];
    return k;
}

/* 1 if the sorted v[n] step by one spacing (to 1e-6 of it). */
static int regular(const double *v, size_t n, double spacing)
{
    for (size_t i = 1; i < n; i++)
        if (!(fabs(v[i] - v[i - 1] - spacing) <= 1e-6 * spacing))
            return 0;
    return 1;
}

/* Whether the n distinct points X (sorted) are a flat regular grid: then
 * its size, spacing and first corner in b. */
static void find_grid(const dltcal_point3 *X, size_t n, rig_board *b)
{
    double *xs = malloc((n ? n : 1) * sizeof *xs), *ys = malloc((n ? n : 1) * sizeof *ys);
    int flat = xs && ys && n >= 4;
    double lo = 0, hi = 0;
    for (size_t i = 0; flat && i < n; i++) {
        flat &= X[i].z == 0;
        xs[i] = X[i].x;
        ys[i] = X[i].y;
        lo = fmin(lo, fmin(X[i].x, X[i].y));
        hi = fmax(hi, fmax(X[i].x, X[i].y));
    }
    const size_t nx = flat ? distinct(xs, n, 1e-9 * (hi - lo)) : 0;
    const size_t ny = flat ? distinct(ys, n, 1e-9 * (hi - lo)) : 0;
    const double sp = nx > 1 ? xs[1] - xs[0] : ny > 1 ? ys[1] - ys[0] : 0;
    if (flat && nx > 1 && ny > 1 && sp > 0 && regular(xs, nx, sp) && regular(ys, ny, sp) &&
        nx * ny <= 1000000) {
        b->grid_w = (int)nx;
        b->grid_h = (int)ny;
        b->spacing = sp;
        b->x0 = xs[0];
        b->y0 = ys[0];
    }
    free(xs);
    free(ys);
}

/* The board of the views: their distinct points, or the grid they lie on
 * (every corner of it, seen or not: mark = its index). */
static int make_board(const dltcal_views *v, rig_board *b, const rig_board *grid)
{
    size_t n = 0;
    for (size_t i = 0; i < v->nviews; i++)
        n += v->views[i].n;
    dltcal_point3 *X = malloc((n ? n : 1) * sizeof *X);
    if (!X)
        return cli_error(RIG_SUB, "out of memory"), CLI_USAGE;
    n = 0;
    for (size_t i = 0; i < v->nviews; i++)
        for (size_t j = 0; j < v->views[i].n; j++)
            X[n++] = v->views[i].world[j];
    qsort(X, n, sizeof *X, cmp_point);
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (k == 0 || cmp_point(&X[k - 1], &X[i]) != 0)
            X[k++] = X[i];
    memset(b, 0, sizeof *b);
    if (grid)
        *b = *grid;
    else
        find_grid(X, k, b);
    b->n = k;
    b->X = X;
    if (b->grid_w) { /* every corner of the grid, in its own frame */
        const size_t cells = (size_t)b->grid_w * (size_t)b->grid_h;
        dltcal_point3 *G = realloc(X, cells * sizeof *G);
        if (!G)
            return cli_error(RIG_SUB, "out of memory"), CLI_USAGE;
        for (size_t c = 0; c < cells; c++) {
            const dltcal_point3 p = {(double)(c % (size_t)b->grid_w) * b->spacing,
                                     (double)(c / (size_t)b->grid_w) * b->spacing, 0};
            G[c] = p;
        }
        b->X = G;
        b->n = cells;
    }
    return CLI_OK;
}

/* --- the inputs ---------------------------------------------------------- */

/* Detect the tags of every image of the globs. */
static int detect(const rig_options *o, dltcal_detections *out)
{
    dltcal_error err = {0};
    dltcal_detector *det;
    memset(out, 0, sizeof *out);
    if (dltcal_detector_create(NULL, &det, &err) != DLTCAL_OK)
        return cli_fail(RIG_SUB, &err);
    int st = CLI_OK;
    for (size_t c = 0; c < o->nglobs && st == CLI_OK; c++) {
        glob_t g;
        if (glob(o->globs[c], 0, NULL, &g) != 0) {
            cli_error(RIG_SUB, "'%s': no image (--target without --detections detects "
                      "the tags of the images)", o->globs[c]);
            st = CLI_USAGE;
            continue;
        }
        dltcal_tag_image *im = realloc(out->images, (out->nimages + g.gl_pathc) * sizeof *im);
        if (!im)
            st = (cli_error(RIG_SUB, "out of memory"), CLI_USAGE);
        else
            out->images = im;
        for (size_t i = 0; st == CLI_OK && i < g.gl_pathc; i++) {
            cli_progress(RIG_SUB, i + 1, g.gl_pathc, "images detected");
            if (dltcal_detector_detect(det, g.gl_pathv[i], &out->images[out->nimages],
                                       &err) != DLTCAL_OK)
                st = cli_fail(RIG_SUB, &err);
            else
                out->nimages++;
        }
        globfree(&g);
    }
    cli_progress_end();
    dltcal_detector_free(det);
    return st;
}

/* --target: the tags' corners 0 of a flat tag board on a grid (what `dltcal
 * corners` makes of it), as views, and the grid. */
static int read_target(const rig_options *o, dltcal_views *v, rig_board *grid)
{
    dltcal_error err = {0};
    dltcal_layout l;
    dltcal_layout_grid g = {0};
    dltcal_detections det = {0};
    if (dltcal_layout_read(o->target, &l, &err) != DLTCAL_OK)
        return cli_fail(RIG_SUB, &err);
    int st = dltcal_layout_grid_find(&l, &g, &err) == DLTCAL_OK ? CLI_OK : cli_fail(RIG_SUB, &err);
    if (st == CLI_OK && o->detections)
        st = dltcal_detections_read(o->detections, o->mrcal_pixels, &det, &err) == DLTCAL_OK
                 ? CLI_OK : cli_fail(RIG_SUB, &err);
    else if (st == CLI_OK)
        st = detect(o, &det);
    char *notes = NULL;
    if (st == CLI_OK && dltcal_views_from_detections(&det, &l, v, &notes) != DLTCAL_OK)
        st = (cli_error(RIG_SUB, "out of memory"), CLI_USAGE);
    dltcal_detections_free(&det);
    dltcal_layout_free(&l);
    for (char *s = notes ? strtok(notes, "\n") : NULL; s; s = strtok(NULL, "\n"))
        cli_error(RIG_SUB, "%s", s);
    dltcal_free(notes);
    for (size_t i = 0; st == CLI_OK && i < v->nviews; i++) { /* corners 0 only */
        dltcal_view *w = &v->views[i];
        size_t k = 0;
        for (size_t j = 0; j < w->n; j++)
            if (w->origin[j].corner == 0) {
                w->world[k] = w->world[j];
                w->image[k] = w->image[j];
                w->origin[k++] = w->origin[j];
            }
        w->n = k;
    }
    const rig_board gb = {0, NULL, g.w, g.h, g.spacing, g.x0, g.y0};
    *grid = gb;
    return st;
}

/* caliscope's xy.csv without globs: a camera per cam_id, 0 to the most. */
static int caliscope_globs(rig_options *o, const dltcal_views *v)
{
    long most = -1;
    for (size_t i = 0; i < v->nviews; i++) {
        const char *c = strstr(v->views[i].name, "-cam");
        const long k = c ? strtol(c + 4, NULL, 10) : -1;
        most = k > most ? k : most;
    }
    if (most < 1 || most >= DLTCAL_RIG_MAX_CAMERAS) {
        cli_error(RIG_SUB, "%s: cameras 0 to %ld: a rig has 2 to %d", o->caliscope, most,
                  DLTCAL_RIG_MAX_CAMERAS);
        return CLI_USAGE;
    }
    static char names[DLTCAL_RIG_MAX_CAMERAS][32];
    static const char *globs[DLTCAL_RIG_MAX_CAMERAS];
    for (long k = 0; k <= most; k++) {
        snprintf(names[k], sizeof names[k], "sync*-cam%ld", k);
        globs[k] = names[k];
    }
    o->globs = globs;
    o->nglobs = (size_t)most + 1;
    return CLI_OK;
}

/* Every view of the input, and the grid when the input says it. */
static int read_views(rig_options *o, dltcal_views *v, rig_board *grid, int *have_grid)
{
    dltcal_error err = {0};
    *have_grid = 0;
    if (o->corners) {
        const rig_board g = {0, NULL, o->width_n, o->height_n, o->spacing, 0, 0};
        *grid = g;
        *have_grid = 1;
        return dltcal_corners_read(o->corners, o->spacing, o->width_n, o->height_n, v,
                                   &err) == DLTCAL_OK ? CLI_OK : cli_fail(RIG_SUB, &err);
    }
    if (o->points)
        return dltcal_points_read(o->points, v, &err) == DLTCAL_OK ? CLI_OK
                                                                  : cli_fail(RIG_SUB, &err);
    if (o->target) {
        *have_grid = 1;
        return read_target(o, v, grid);
    }
    if (dltcal_caliscope_read(o->caliscope, v, &err) != DLTCAL_OK)
        return cli_fail(RIG_SUB, &err);
    return o->nglobs ? CLI_OK : caliscope_globs(o, v);
}

/* Cameras without an image size: their first image's, if it is there. */
static int image_sizes(const rig_options *o, const dltcal_views *v, rig_data *d)
{
    for (size_t i = 0; i < v->nviews; i++) {
        const size_t cap = rig_glob_cap(v->views[i].name);
        char *key = malloc(cap);
        struct stat sb;
        if (!key)
            return cli_error(RIG_SUB, "out of memory"), CLI_USAGE;
        for (size_t c = 0; c < o->nglobs; c++) {
            if (d->sizes[2 * c] || !rig_glob_key(o->globs[c], v->views[i].name, key, cap) ||
                stat(v->views[i].name, &sb) != 0)
                continue;
            dltcal_error err = {0};
            if (dltcal_image_size(v->views[i].name, &d->sizes[2 * c], &d->sizes[2 * c + 1],
                                  &err) != DLTCAL_OK) {
                free(key);
                return cli_fail(RIG_SUB, &err);
            }
        }
        free(key);
    }
    return CLI_OK;
}

int rig_board_read(rig_options *o, rig_data *d)
{
    dltcal_views v = {0};
    rig_board grid = {0}, b = {0};
    int have_grid;
    int st = read_views(o, &v, &grid, &have_grid);
    if (st == CLI_OK)
        st = rig_cameras_read(o, o->nglobs, d);
    /* (after rig_cameras_read, which clears d) the file the lines are of */
    d->src_name[RIG_SRC_MAIN] = o->corners   ? o->corners
                                : o->points  ? o->points
                                : o->target  ? (o->detections ? o->detections : "the images")
                                             : o->caliscope;
    if (st == CLI_OK)
        st = image_sizes(o, &v, d);
    if (st == CLI_OK)
        st = make_board(&v, &b, have_grid ? &grid : NULL);
    if (st == CLI_OK)
        st = rig_board_bodies(o, &v, &b, d);
    if (st == CLI_OK) {
        d->boards = 1;
        d->board = b.X;
        d->nboard = b.n;
        d->grid_w = b.grid_w;
        d->grid_h = b.grid_h;
        d->grid_spacing = b.spacing;
        d->board_origin[0] = b.grid_w ? b.x0 : 0;
        d->board_origin[1] = b.grid_w ? b.y0 : 0;
        b.X = NULL;
    }
    free(b.X);
    dltcal_views_free(&v);
    return st;
}
