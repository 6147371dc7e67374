/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* corners.c: mrcal's chessboard corners (corners.vnl) as views of a
 * flat board. */
#include <stdlib.h>
#include <string.h>

#include "records/records.h"

/* One image's rows, as they are read. */
typedef struct {
    char *name;
    long first_line;
    size_t rows;
    dltcal_point2 *q;   /* [W H] */
    double *w;          /* [W H]; < 0: missing */
    long *line;         /* [W H] */
} group;

/* The board: the file (for messages), the spacing, the width in corners
 * and the corners in all. */
typedef struct {
    const char *path;
    double spacing;
    int width_n;
    size_t grid;
} board;

/* A field of a corner row: its number, or -1 for '-' (missing). */
static int corner_field(dltcal_vnlog *v, int col, double *x, dltcal_error *err)
{
    const char *f = dltcal_vnlog_field(v, col);
    if (!f || strcmp(f, "-") == 0) {
        *x = -1;
        return DLTCAL_OK;
    }
    return dltcal_vnlog_number(v, col, x, err);
}

/* The finished group into out: its present corners, with their weights. */
static int flush(const group *g, const board *b, dltcal_views *out, void *cap,
                 const char *path, dltcal_error *err)
{
    const size_t grid = b->grid, width_n = (size_t)b->width_n;
    if (g->rows == 1 && g->w[0] < 0)
        return DLTCAL_OK; /* no board in this image */
    if (g->rows != grid)
        return dltcal__fail(err, DLTCAL_EPARSE, path, g->first_line,
                       "image '%s' has %zu corner rows, but the board has %zu "
                       "(--object-width-n x --object-height-n)",
                       g->name, g->rows, grid);
    size_t last = out->nviews, before = out->nviews, present = 0;
    for (size_t i = 0; i < grid; i++)
        present += g->w[i] >= 0;
    if (present == 0)
        return DLTCAL_OK; /* every corner missing: the board is not seen */
    double *weight = malloc((present ? present : 1) * sizeof *weight);
    if (!weight)
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    int st = dltcal__views_view(out, cap, g->name, &last);
    if (st == DLTCAL_OK && last != before)
        st = dltcal__fail(err, DLTCAL_EPARSE, path, g->first_line,
                     "image '%s' appears twice (its rows must be together)",
                     g->name);
    size_t k = 0;
    for (size_t i = 0; st == DLTCAL_OK && i < grid; i++) {
        if (g->w[i] < 0)
            continue;
        const dltcal_point3 X = {b->spacing * (double)(i % width_n),
                                 b->spacing * (double)(i / width_n), 0};
        const dltcal_origin o = {g->line[i], -1, (int)i};
        st = dltcal__views_add(out, cap, g->name, &X, &g->q[i], &o, &last);
        if (st == DLTCAL_ENOMEM)
            dltcal__fail(err, st, path, 0, "out of memory");
        weight[k++] = g->w[i];
    }
    if (st != DLTCAL_OK) {
        free(weight);
        return st;
    }
    out->views[last].weight = weight;
    return DLTCAL_OK;
}

/* A new image begins at this row: flush the last one, start the next. */
static int next_group(group *g, const char *name, long line, const board *b,
                      dltcal_views *out, void *cap, dltcal_vnlog *v,
                      dltcal_error *err)
{
    int st = DLTCAL_OK;
    if (g->name)
        st = flush(g, b, out, cap, dltcal_vnlog_name(v), err);
    free(g->name);
    g->name = dltcal__strdup(name);
    g->rows = 0;
    g->first_line = line;
    if (st == DLTCAL_OK && !g->name)
        st = dltcal__fail(err, DLTCAL_ENOMEM, b->path, 0, "out of memory");
    return st;
}

/* The deepest level read: mrcal's levels are image-pyramid levels (a few
 * at most), and from 512 on the squared weight underflows. */
#define MAX_LEVEL 100

/* One row, 'filename x y [level]', into its image's group. */
static int corner_row(group *g, const int col[4], const board *b,
                      dltcal_views *out, void *cap, dltcal_vnlog *v,
                      dltcal_error *err)
{
    const char *name = dltcal_vnlog_field(v, col[0]);
    const long line = dltcal_vnlog_line(v);
    int st;
    if (!name)
        return dltcal__fail(err, DLTCAL_EPARSE, dltcal_vnlog_name(v), line,
                            "the filename is empty");
    if ((!g->name || strcmp(g->name, name) != 0) &&
        (st = next_group(g, name, line, b, out, cap, v, err)) != DLTCAL_OK)
        return st;
    if (g->rows == b->grid)
        return dltcal__fail(err, DLTCAL_EPARSE, dltcal_vnlog_name(v), line,
                            "image '%s' has more than the board's %zu corner rows",
                            name, b->grid);
    double x, y, level = 0;
    if ((st = corner_field(v, col[1], &x, err)) != DLTCAL_OK ||
        (st = corner_field(v, col[2], &y, err)) != DLTCAL_OK ||
        (col[3] >= 0 && (st = corner_field(v, col[3], &level, err)) != DLTCAL_OK))
        return st;
    if (level > MAX_LEVEL)
        return dltcal__fail(err, DLTCAL_EPARSE, dltcal_vnlog_name(v), line,
                            "level %g is above %d: its weight 2^-level would vanish "
                            "(the cost squares it, and 2^-1075 is 0)",
                            level, MAX_LEVEL);
    const size_t i = g->rows++;
    g->q[i].u = x;
    g->q[i].v = y;
    g->line[i] = line;
    /* mrcal: weight 2^-int(level); '-' or a negative x, y or level is a
     * missing corner. */
    g->w[i] = -1;
    if (x >= 0 && y >= 0 && level >= 0) {
        g->w[i] = 1;
        for (int k = 1; k <= level; k++)
            g->w[i] *= 0.5;
    }
    return DLTCAL_OK;
}

int dltcal_corners_read(const char *path, double spacing, int width_n,
                        int height_n, dltcal_views *out, dltcal_error *err)
{
    memset(out, 0, sizeof *out);
    if (!(spacing > 0) || width_n < 1 || height_n < 1 ||
        (size_t)width_n * (size_t)height_n > 1000000u)
        return dltcal__fail(err, DLTCAL_EINVAL, path, 0,
                       "the board needs a positive spacing and size (%g, %d x %d)",
                       spacing, width_n, height_n);
    const size_t grid = (size_t)width_n * (size_t)height_n;
    const board b = {path, spacing, width_n, grid};
    static const char *const need[3] = {"filename", "x", "y"};
    int col[4];
    dltcal_vnlog *v;
    int st = dltcal__vnlog_open_columns(
        &v, path, 3, need, col,
        " (not mrcal's corners: the legend needs filename x y [level])", err);
    if (st != DLTCAL_OK)
        return st;
    col[3] = dltcal_vnlog_column(v, "level");
    group g = {0};
    g.q = malloc(grid * sizeof *g.q);
    g.w = malloc(grid * sizeof *g.w);
    g.line = malloc(grid * sizeof *g.line);
    void *cap = dltcal__views_begin();
    if (!g.q || !g.w || !g.line || !cap)
        st = dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    while (st == DLTCAL_OK && (st = dltcal_vnlog_next(v, err)) == 1)
        st = corner_row(&g, col, &b, out, cap, v, err);
    if (st == 0 && g.name)
        st = flush(&g, &b, out, cap, dltcal_vnlog_name(v), err);
    if (st == 0)
        st = out->nviews ? DLTCAL_OK
                         : dltcal__fail(err, DLTCAL_EPARSE, path, 0,
                                        "no image has a corner: every corner is "
                                        "missing ('-' or negative)");
    free(g.name);
    free(g.q);
    free(g.w);
    free(g.line);
    dltcal__views_end(cap);
    dltcal_vnlog_close(v);
    if (st != DLTCAL_OK)
        dltcal_views_free(out);
    return st;
}
