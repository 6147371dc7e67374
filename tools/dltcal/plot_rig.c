/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* plot_rig.c: a rig's cameras read from their models, the points beside
 * them, and the rig drawn by gnuplot in 3D or summed up as text. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_rig.h"

void plot_rig_free(plot_rig_data *d)
{
    for (size_t k = 0; k < d->ncams; k++)
        free(d->cams[k].name);
    free(d->cams);
    free(d->X);
    memset(d, 0, sizeof *d);
}

/* A camera's name: its file's, without the folder and .cameramodel. */
static char *camera_name(const char *path)
{
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    size_t n = strlen(base);
    if (n > 12 && strcmp(base + n - 12, ".cameramodel") == 0)
        n -= 12;
    char *s = malloc(n + 1);
    if (s) {
        memcpy(s, base, n);
        s[n] = 0;
    }
    return s;
}

/* Camera c from model m: centre, axes; the corners at depth later. */
static void place(plot_camera *c, const dltcal_model *m)
{
    dltcal_rodrigues_to_matrix(m->extrinsics, c->R);
    for (int i = 0; i < 3; i++) {
        c->C[i] = 0;
        for (int j = 0; j < 3; j++)
            c->C[i] -= c->R[j][i] * m->extrinsics[3 + j];
    }
}

/* The imager's corners at depth L, through fx fy cx cy: C + R^T p. */
static void corners(plot_camera *c, const dltcal_model *m, double L)
{
    const double *in = m->intrinsics, W = m->imagersize[0], H = m->imagersize[1];
    const double u[4] = {-0.5, W - 0.5, W - 0.5, -0.5}, v[4] = {-0.5, -0.5, H - 0.5, H - 0.5};
    for (int k = 0; k < 4; k++) {
        const double p[3] = {(u[k] - in[2]) / in[0] * L, (v[k] - in[3]) / in[1] * L, L};
        for (int i = 0; i < 3; i++)
            c->corner[k][i] = c->C[i] + c->R[0][i] * p[0] + c->R[1][i] * p[1] +
                              c->R[2][i] * p[2];
    }
}

static double distance(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* A fifth of the largest distance between two of the centres and the
 * origin (1: all at one place). */
static double default_depth(const plot_rig_data *d)
{
    static const double origin[3] = {0, 0, 0};
    double far = 0;
    for (size_t a = 0; a < d->ncams; a++) {
        far = fmax(far, distance(d->cams[a].C, origin));
        for (size_t b = a + 1; b < d->ncams; b++)
            far = fmax(far, distance(d->cams[a].C, d->cams[b].C));
    }
    return far > 0 ? far / 5 : 1;
}

/* The models into d->cams; the frustums at depth (<= 0: picked). */
static int read_cameras(char *const *models, size_t n, double depth, plot_rig_data *d)
{
    dltcal_model *m = calloc(n, sizeof *m);
    d->cams = calloc(n, sizeof *d->cams);
    if (!m || !d->cams) {
        free(m);
        cli_error("plot", "out of memory");
        return CLI_USAGE;
    }
    int st = CLI_OK;
    dltcal_error err = {0};
    for (size_t k = 0; k < n && st == CLI_OK; k++) {
        if (dltcal_model_read(models[k], &m[k], &err) != DLTCAL_OK)
            st = cli_fail("plot", &err);
        else if (!(m[k].intrinsics[0] > 0 && m[k].intrinsics[1] > 0) ||
                 m[k].imagersize[0] == 0 || m[k].imagersize[1] == 0)
            cli_error("plot", "%s: fx, fy and the imager must be > 0", models[k]),
                st = CLI_USAGE;
        else if (!(d->cams[k].name = camera_name(models[k])))
            cli_error("plot", "out of memory"), st = CLI_USAGE;
        d->ncams = k + 1;
        if (st == CLI_OK)
            place(&d->cams[k], &m[k]);
    }
    d->depth = st == CLI_OK && depth > 0 ? depth : default_depth(d);
    for (size_t k = 0; k < n; k++) {
        if (st == CLI_OK)
            corners(&d->cams[k], &m[k], d->depth);
        dltcal_model_free(&m[k]);
    }
    free(m);
    return st;
}

/* The points of a vnlog with columns X Y Z into d->X. */
static int read_points(const char *path, plot_rig_data *d)
{
    dltcal_error err = {0};
    dltcal_vnlog *v;
    if (dltcal_vnlog_open(path, &v, &err) != DLTCAL_OK)
        return cli_fail("plot", &err);
    const int col[3] = {dltcal_vnlog_column(v, "X"), dltcal_vnlog_column(v, "Y"),
                        dltcal_vnlog_column(v, "Z")};
    int st = CLI_OK, r;
    size_t cap = 0;
    if (col[0] < 0 || col[1] < 0 || col[2] < 0)
        cli_error("plot", "%s: --points needs the columns X Y Z (as dltcal triangulate "
                  "writes them)", path), st = CLI_USAGE;
    while (st == CLI_OK && (r = dltcal_vnlog_next(v, &err)) == 1) {
        double X[3];
        int skip = 0;
        for (int i = 0; i < 3 && st == CLI_OK; i++) {
            skip |= dltcal_vnlog_field(v, col[i]) == NULL; /* '-' */
            if (!skip && dltcal_vnlog_number(v, col[i], &X[i], &err) != DLTCAL_OK)
                st = cli_fail("plot", &err);
        }
        if (skip || st != CLI_OK)
            continue;
        if (d->npoints == cap) {
            cap = cap ? 2 * cap : 256;
            void *p = realloc(d->X, cap * sizeof *d->X);
            if (!p) {
                cli_error("plot", "out of memory (%zu points)", d->npoints);
                st = CLI_USAGE;
                break;
            }
            d->X = p;
        }
        memcpy(d->X[d->npoints++], X, sizeof X);
    }
    if (st == CLI_OK && r < 0)
        st = cli_fail("plot", &err);
    dltcal_vnlog_close(v);
    return st;
}

int plot_rig_read(char *const *models, size_t n, const char *points, double depth,
                  plot_rig_data *d)
{
    memset(d, 0, sizeof *d);
    int st = read_cameras(models, n, depth, d);
    if (st == CLI_OK && points)
        st = read_points(points, d);
    if (st != CLI_OK)
        plot_rig_free(d);
    return st;
}
