/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* plot_residuals.c: the residuals read from their vnlog, each image's
 * size, short name and statistics, and the scales of the drawing
 * (plot_draw.c draws it). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_residuals.h"

void plot_free(plot_data *d)
{
    for (size_t i = 0; i < d->nimages; i++)
        free(d->img[i].name);
    free(d->img);
    free(d->p);
    memset(d, 0, sizeof *d);
}

/* The index of image name, added when new. Returns -1 when out of memory. */
static long image_index(plot_data *d, const char *name)
{
    for (size_t i = d->nimages; i-- > 0;) /* rows come grouped: look back */
        if (strcmp(d->img[i].name, name) == 0)
            return (long)i;
    plot_image *img = realloc(d->img, (d->nimages + 1) * sizeof *img);
    if (!img)
        return -1;
    d->img = img;
    memset(&img[d->nimages], 0, sizeof *img);
    if (!(img[d->nimages].name = strdup(name)))
        return -1;
    return (long)d->nimages++;
}

/* One row into d->p[d->n]. Returns CLI_OK or CLI_USAGE (printed). */
static int read_row(dltcal_vnlog *v, const int col[6], plot_data *d, size_t *cap)
{
    dltcal_error err = {0};
    if (d->n == *cap) {
        *cap = *cap ? 2 * *cap : 1024;
        plot_point *p = realloc(d->p, *cap * sizeof *p);
        if (!p)
            return cli_error("plot", "out of memory"), CLI_USAGE;
        d->p = p;
    }
    plot_point *p = &d->p[d->n];
    double *x[4] = {&p->u, &p->v, &p->du, &p->dv};
    for (int k = 0; k < 4; k++)
        if (dltcal_vnlog_number(v, col[k + 1], x[k], &err) != DLTCAL_OK)
            return cli_fail("plot", &err);
    const char *name = dltcal_vnlog_field(v, col[0]), *o;
    const long i = image_index(d, name ? name : "-");
    if (i < 0)
        return cli_error("plot", "out of memory"), CLI_USAGE;
    p->image = (size_t)i;
    p->outlier = col[5] >= 0 && (o = dltcal_vnlog_field(v, col[5])) && strcmp(o, "0") != 0;
    d->n++;
    return CLI_OK;
}

/* The largest 1, 2 or 5 times a power of ten that is at most x (x > 0). */
static double nice_floor(double x)
{
    const double p = pow(10, floor(log10(x))), m = x / p;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The inliers' typical 2D residual, robustly: sqrt(2) times 1.4826 times
 * the median of |du| and |dv| (the RMS for Gaussian noise, whatever a few
 * large residuals kept as inliers do). 0 when there is none. */
static double robust_rms(const plot_data *d)
{
    double *a = malloc(2 * d->n * sizeof *a), med = 0;
    size_t m = 0;
    for (size_t k = 0; a && k < d->n; k++)
        if (!d->p[k].outlier)
            a[m++] = fabs(d->p[k].du), a[m++] = fabs(d->p[k].dv);
    if (m) {
        qsort(a, m, sizeof *a, by_value);
        med = m % 2 ? a[m / 2] : (a[m / 2 - 1] + a[m / 2]) / 2;
    }
    free(a);
    return sqrt(2) * 1.4826 * med;
}

/* Each image's points, outliers, RMS and largest inlier; the pooled
 * noise; the scale (a residual of 3 times the robust RMS is drawn a
 * twentieth of the largest imager long, so that neither outliers nor
 * large residuals kept as inliers shrink the others) and the reference
 * arrow (the 1-2-5 length at most that residual). */
static void measure(plot_data *d, double scale)
{
    double ss = 0, extent = 1;
    size_t n = 0;
    for (size_t k = 0; k < d->n; k++) {
        const plot_point *p = &d->p[k];
        plot_image *im = &d->img[p->image];
        const double e2 = p->du * p->du + p->dv * p->dv;
        im->n++;
        if (p->outlier) {
            im->nout++, d->nout++;
            continue;
        }
        im->rms += e2, ss += e2, n++;
        im->worst = fmax(im->worst, sqrt(e2));
    }
    for (size_t i = 0; i < d->nimages; i++) {
        plot_image *im = &d->img[i];
        const size_t nin = im->n - im->nout;
        im->rms = nin ? sqrt(im->rms / (double)nin) : 0;
        extent = fmax(extent, fmax(im->w, im->h));
    }
    d->rms = n ? sqrt(ss / (double)n) : 0;
    d->sigma = d->rms / sqrt(2);
    const double typical = robust_rms(d) > 0 ? robust_rms(d) : d->rms;
    d->scale = scale > 0 ? scale : typical > 0 ? 0.05 * extent / (3 * typical) : 1;
    d->ref = nice_floor(typical > 0 ? 3 * typical : 1);
}

/* Each image's size: from its file, else size (--imagersize), else the
 * extent of its points rounded up to a hundred pixels. */
static void image_sizes(plot_data *d, const unsigned *size)
{
    for (size_t i = 0; i < d->nimages; i++) {
        plot_image *im = &d->img[i];
        dltcal_error err = {0};
        im->size_from = PLOT_SIZE_FILE;
        if (dltcal_image_size(im->name, &im->w, &im->h, &err) == DLTCAL_OK)
            continue;
        im->size_from = size ? PLOT_SIZE_OPTION : PLOT_SIZE_POINTS;
        im->w = size ? size[0] : 0, im->h = size ? size[1] : 0;
    }
    for (size_t k = 0; k < d->n; k++) {
        plot_image *im = &d->img[d->p[k].image];
        if (im->size_from == PLOT_SIZE_POINTS) {
            im->w = (unsigned)fmax(im->w, 100 * ceil((d->p[k].u + 0.5) / 100));
            im->h = (unsigned)fmax(im->h, 100 * ceil((d->p[k].v + 0.5) / 100));
        }
    }
}

/* Short names: without the folder all names share, and at most 32
 * bytes ("..." and the end of a longer one, from a whole UTF-8
 * character). */
static void image_labels(plot_data *d)
{
    size_t common = d->nimages ? strlen(d->img[0].name) : 0;
    for (size_t i = 1; i < d->nimages; i++) {
        size_t k = 0;
        while (k < common && d->img[i].name[k] == d->img[0].name[k])
            k++;
        common = k;
    }
    while (common > 0 && d->img[0].name[common - 1] != '/')
        common--;
    for (size_t i = 0; i < d->nimages; i++) {
        plot_image *im = &d->img[i];
        const char *s = im->name + common;
        const size_t len = strlen(s);
        im->label = s;
        if (len > 32) {
            const char *end = s + len - 29;
            while (((unsigned char)*end & 0xc0) == 0x80) /* a whole UTF-8 character */
                end++;
            snprintf(im->short_name, sizeof im->short_name, "...%s", end);
            im->label = im->short_name;
        }
    }
}

int plot_read(const char *path, double scale, const unsigned *size, plot_data *d)
{
    static const char *const names[6] = {"image", "u", "v", "du", "dv", "outlier"};
    memset(d, 0, sizeof *d);
    dltcal_error err = {0};
    dltcal_vnlog *v;
    if (dltcal_vnlog_open(path, &v, &err) != DLTCAL_OK)
        return cli_fail("plot", &err);
    int col[6], st = CLI_OK, r;
    for (int k = 0; k < 6; k++)
        if ((col[k] = dltcal_vnlog_column(v, names[k])) < 0 && k < 5 && st == CLI_OK) {
            cli_error("plot", "%s: no column '%s' (residuals: # image point u v du dv "
                      "error_px weight outlier)", dltcal_vnlog_name(v), names[k]);
            st = CLI_USAGE;
        }
    size_t cap = 0;
    while (st == CLI_OK && (r = dltcal_vnlog_next(v, &err)) == 1)
        st = read_row(v, col, d, &cap);
    if (st == CLI_OK && r < 0)
        st = cli_fail("plot", &err);
    if (st == CLI_OK && d->n == 0) {
        cli_error("plot", "%s: no residuals", dltcal_vnlog_name(v));
        st = CLI_USAGE;
    }
    dltcal_vnlog_close(v);
    if (st != CLI_OK) {
        plot_free(d);
        return st;
    }
    image_sizes(d, size);
    image_labels(d);
    measure(d, scale);
    return CLI_OK;
}
