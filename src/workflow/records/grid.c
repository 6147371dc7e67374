/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* grid.c: a flat tag board's corners 0 as a regular grid, mrcal's
 * chessboard (dltcal corners, and boards given by a layout). */
#include <math.h>
#include <stdlib.h>

#include "records/records.h"

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The distinct values of v[n] (sorted in place), within tol; *m of them. */
static void distinct(double *v, size_t n, double tol, size_t *m)
{
    qsort(v, n, sizeof *v, cmp_double);
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (k == 0 || v[i] - v[k - 1] > tol)
            v[k++] = v[i];
    *m = k;
}

/* 1 if the sorted distinct v[n] step by spacing each time. */
static int regular(const double *v, size_t n, double spacing)
{
    for (size_t i = 1; i < n; i++)
        if (fabs(v[i] - v[i - 1] - spacing) > 1e-6 * spacing)
            return 0;
    return 1;
}

/* The grid of the n corners 0 at (xs, ys) (sorted in place). */
static int fit(double *xs, double *ys, size_t n, dltcal_layout_grid *g, dltcal_error *err)
{
    double lo = xs[0], hi = xs[0];
    for (size_t i = 0; i < n; i++) {
        lo = fmin(lo, fmin(xs[i], ys[i]));
        hi = fmax(hi, fmax(xs[i], ys[i]));
    }
    const double tol = 1e-6 * (hi - lo);
    size_t nx = 0, ny = 0;
    distinct(xs, n, tol, &nx);
    distinct(ys, n, tol, &ny);
    g->w = (int)nx;
    g->h = (int)ny;
    g->x0 = xs[0];
    g->y0 = ys[0];
    g->spacing = nx > 1 ? xs[1] - xs[0] : ys[1] - ys[0];
    if (g->spacing > 0 && regular(xs, nx, g->spacing) && regular(ys, ny, g->spacing) &&
        nx * ny == n)
        return DLTCAL_OK;
    return dltcal__fail(err, DLTCAL_EPARSE, "layout", 0,
                        "the tags' corners 0 are not a regular grid (%zu tags, %zu x %zu "
                        "positions): mrcal needs a full grid of one spacing", n, nx, ny);
}

int dltcal_layout_grid_find(const dltcal_layout *l, dltcal_layout_grid *g,
                            dltcal_error *err)
{
    if (!l || !g)
        return dltcal__fail(err, DLTCAL_EINVAL, "layout", 0, "a NULL argument");
    double *xs = malloc((l->n ? l->n : 1) * sizeof *xs);
    double *ys = malloc((l->n ? l->n : 1) * sizeof *ys);
    int st = xs && ys ? DLTCAL_OK : dltcal__fail(err, DLTCAL_ENOMEM, "layout", 0,
                                                 "out of memory");
    size_t n = 0;
    for (size_t i = 0; i < l->n && st == DLTCAL_OK; i++) {
        const dltcal_layout_point *p = &l->points[i];
        if (p->X.z != 0)
            st = dltcal__fail(err, DLTCAL_EPARSE, "layout", p->line,
                              "z = %g: the board must be flat, on z = 0", p->X.z);
        else if (p->corner == 0)
            xs[n] = p->X.x, ys[n] = p->X.y, n++;
    }
    if (st == DLTCAL_OK && n < 4)
        st = dltcal__fail(err, DLTCAL_EPARSE, "layout", 0,
                          "the layout has %zu tags with a corner 0: a board needs 4 or more", n);
    if (st == DLTCAL_OK)
        st = fit(xs, ys, n, g, err);
    free(xs);
    free(ys);
    return st;
}

long dltcal_layout_grid_cell(const dltcal_layout_grid *g, const dltcal_point3 *X)
{
    if (!g || !X || !(g->spacing > 0))
        return -1;
    const double c = (X->x - g->x0) / g->spacing, r = (X->y - g->y0) / g->spacing;
    const double col = floor(c + 0.5), row = floor(r + 0.5);
    if (!(fabs(c - col) <= 0.1 && fabs(r - row) <= 0.1) || col < 0 || row < 0 ||
        col >= g->w || row >= g->h)
        return -1;
    return (long)row * g->w + (long)col;
}
