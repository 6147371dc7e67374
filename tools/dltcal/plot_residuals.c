/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* plot_residuals.c: the residuals read from their vnlog, and the gnuplot
 * script that draws them. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_residuals.h"

void plot_free(plot_data *d)
{
    for (size_t i = 0; i < d->nimages; i++)
        free(d->names[i]);
    free(d->names);
    free(d->p);
    memset(d, 0, sizeof *d);
}

/* The index of image name, added when new. Returns -1 when out of memory. */
static long image_index(plot_data *d, const char *name)
{
    for (size_t i = d->nimages; i-- > 0;) /* rows come grouped: look back */
        if (strcmp(d->names[i], name) == 0)
            return (long)i;
    char **names = realloc(d->names, (d->nimages + 1) * sizeof *names);
    if (!names)
        return -1;
    d->names = names;
    if (!(names[d->nimages] = strdup(name)))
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

/* The noise of the inliers, and a scale that draws the largest inlier
 * residual a twentieth of the image's extent long. */
static void measure(plot_data *d, double scale)
{
    double ss = 0, big = 0, umax = 1, vmax = 1;
    size_t n = 0;
    for (size_t i = 0; i < d->n; i++) {
        const plot_point *p = &d->p[i];
        umax = fmax(umax, p->u), vmax = fmax(vmax, p->v);
        if (p->outlier)
            continue;
        ss += p->du * p->du + p->dv * p->dv;
        big = fmax(big, hypot(p->du, p->dv));
        n++;
    }
    d->sigma = n ? sqrt(ss / (2.0 * (double)n)) : 0;
    d->scale = scale > 0 ? scale : big > 0 ? 0.05 * fmax(umax, vmax) / big : 1;
}

int plot_read(const char *path, double scale, plot_data *d)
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
    if (st == CLI_OK)
        measure(d, scale);
    else
        plot_free(d);
    return st;
}

/* Image i's inliers (outl 0) or outliers (1) as a datablock of u v du dv
 * (scaled). Returns how many. */
static size_t vectors(FILE *f, const plot_data *d, size_t i, int outl)
{
    size_t n = 0;
    fprintf(f, "$img%zu_%d << EOD\n", i, outl);
    for (size_t k = 0; k < d->n; k++) {
        const plot_point *p = &d->p[k];
        if (p->image == i && p->outlier == outl && ++n)
            fprintf(f, "%.9g %.9g %.9g %.9g\n", p->u, p->v, d->scale * p->du,
                    d->scale * p->dv);
    }
    fprintf(f, "EOD\n");
    return n;
}

/* Image i's panel: its inliers in black, its outliers in red. */
static void panel(FILE *f, const plot_data *d, size_t i)
{
    const size_t nin = vectors(f, d, i, 0), nout = vectors(f, d, i, 1);
    /* The name is the image's file name: quoted, it cannot become code
     * (gnuplot runs `...` and system() in a script). */
    fputs("set title ", f);
    if (cli_put_quoted(f, DLTCAL_QUOTE_GNUPLOT, d->names[i]) != 0)
        fputs("'?'", f);
    fprintf(f, ".': %zu points, %zu outliers' noenhanced\nplot ", nin + nout, nout);
    if (nin)
        fprintf(f, "$img%zu_0 using 1:2:3:4 with vectors lc rgb 'black'%s", i,
                nout ? ", " : "");
    if (nout)
        fprintf(f, "$img%zu_1 using 1:2:3:4 with vectors lc rgb 'red' lw 2", i);
    fprintf(f, "\n");
}

/* The histogram of the inliers' du and dv, in bins of sigma / 4 over
 * +-5 sigma, and the Gaussian that sigma predicts for as many values. */
static void histogram(FILE *f, const plot_data *d)
{
    enum { NB = 40 };
    double count[NB] = {0};
    const double w = d->sigma > 0 ? d->sigma / 4 : 1, lo = -NB / 2 * w;
    size_t n = 0;
    for (size_t k = 0; k < d->n; k++) {
        const plot_point *p = &d->p[k];
        const double e[2] = {p->du, p->dv};
        for (int j = 0; j < 2 && !p->outlier; j++, n++) {
            const double b = floor((e[j] - lo) / w);
            if (b >= 0 && b < NB)
                count[(int)b]++;
        }
    }
    fprintf(f, "$hist << EOD\n");
    for (int b = 0; b < NB; b++)
        fprintf(f, "%.9g %.9g\n", lo + (b + 0.5) * w, count[b]);
    fprintf(f, "EOD\n");
    fprintf(f, "s = %.9g\nN = %zu\nw = %.9g\n", d->sigma > 0 ? d->sigma : 1, n, w);
}

void plot_script(FILE *f, const plot_data *d, const char *terminal, const char *output)
{
    const size_t panels = d->nimages + 1;
    const size_t cols = panels < 3 ? panels : 3, rows = (panels + cols - 1) / cols;
    histogram(f, d);
    fprintf(f, "set terminal %s size %zu,%zu\n", terminal, cols * 560, rows * 440);
    if (output) {
        fputs("set output ", f);
        cli_put_quoted(f, DLTCAL_QUOTE_GNUPLOT, output);
        fputc('\n', f);
    }
    fprintf(f, "set multiplot layout %zu,%zu title 'residuals: vectors %.3g times "
               "their length; outliers in red'\n", rows, cols, d->scale);
    fprintf(f, "set yrange [*:*] reverse\nset size ratio -1\nunset key\n");
    for (size_t i = 0; i < d->nimages; i++)
        panel(f, d, i);
    fprintf(f, "set yrange [*:*] noreverse\nset size noratio\nset key top right\n");
    fprintf(f, "set title 'du and dv of the inliers (px), and the Gaussian of sigma "
               "%.3g px'\n", d->sigma);
    fprintf(f, "plot $hist using 1:2 with boxes title 'counts', "
               "N * w / (s * sqrt(2 * pi)) * exp(-x * x / (2 * s * s)) lw 2 "
               "title 'predicted'\nunset multiplot\n");
}
