/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* plot_draw.c: the residuals drawn: the gnuplot script of the picture,
 * and the text of a terminal. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_residuals.h"

#define MAX_LABELS 10 /* lengths written per panel, the longest first */

/* The 1, 2, 2.5 or 5 times a power of ten at least x: a tick step. */
static double nice_step(double x)
{
    const double p = pow(10, floor(log10(x))), m = x / p;
    return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 2.5 ? 2.5 : m <= 5 ? 5 : 10) * p;
}

/* How long p is drawn (plot pixels), at most lmax. */
static double drawn(const plot_data *d, const plot_point *p, double lmax)
{
    return fmin(d->scale * hypot(p->du, p->dv), lmax);
}

/* Image i's inliers (outl 0) or outliers (1) as a datablock of u v du dv,
 * scaled and cut at lmax. */
static void vectors(FILE *f, const plot_data *d, size_t i, int outl, double lmax)
{
    fprintf(f, "$img%zu_%d << EOD\n", i, outl);
    for (size_t k = 0; k < d->n; k++) {
        const plot_point *p = &d->p[k];
        const double e = hypot(p->du, p->dv);
        if (p->image != i || p->outlier != outl)
            continue;
        const double s = e > 0 ? drawn(d, p, lmax) / e : 0;
        fprintf(f, "%.9g %.9g %.9g %.9g\n", p->u, p->v, s * p->du, s * p->dv);
    }
    fprintf(f, "EOD\n");
}

/* The lengths of image i's vectors that were cut, as labels at their
 * ends: the MAX_LABELS longest. */
static void cut_labels(FILE *f, const plot_data *d, size_t i, double lmax)
{
    double done = INFINITY;
    for (int n = 0; n < MAX_LABELS; n++) {
        const plot_point *best = NULL;
        for (size_t k = 0; k < d->n; k++) {
            const plot_point *p = &d->p[k];
            const double e = hypot(p->du, p->dv);
            if (p->image == i && d->scale * e > lmax && e < done &&
                (!best || e > hypot(best->du, best->dv)))
                best = p;
        }
        if (!best)
            return;
        done = hypot(best->du, best->dv);
        const double s = lmax / done, w = d->img[i].w, h = d->img[i].h;
        /* At the vector's tip, kept inside the frame. */
        const double u = fmin(fmax(best->u + s * best->du, 0), 0.85 * w);
        const double v = fmin(fmax(best->v + s * best->dv, 0.05 * h), h);
        fprintf(f, "set label '%.3g px' at first %.9g, first %.9g offset char 0.3,0.3 "
                   "tc rgb '%s' front\n", done, u, v, best->outlier ? "red" : "black");
    }
}

/* Image i's panel: framed to its imager (y down, equal scales), the
 * inliers in black, the outliers in red with a circle, the reference
 * arrow in the lower left corner. */
static void panel(FILE *f, const plot_data *d, size_t i)
{
    const plot_image *im = &d->img[i];
    const double lmax = 0.1 * fmax(im->w, im->h);
    const double step = nice_step(fmax(im->w, im->h) / 6.0);
    vectors(f, d, i, 0, lmax);
    if (im->nout)
        vectors(f, d, i, 1, lmax);
    fprintf(f, "set xrange [0:%u]\nset yrange [%u:0]\nset xtics %g\nset ytics %g\n", im->w,
            im->h, step, step);
    fprintf(f, "set xlabel 'u (px)'\nset ylabel 'v (px)'\n");
    /* The name is the image's file name: quoted, it cannot become code
     * (gnuplot runs `...` and system() in a script). */
    fputs("set title ", f);
    if (cli_put_quoted(f, DLTCAL_QUOTE_GNUPLOT, im->label) != 0)
        fputs("'?'", f);
    fprintf(f, ".': RMS %#.3g px, %zu points, %zu outliers%s' noenhanced\n", im->rms, im->n,
            im->nout, im->size_from == PLOT_SIZE_POINTS ? " (size?)" : "");
    fprintf(f, "set arrow 1 from graph 0.05, graph 0.06 rto first %.9g, first 0 lw 2 "
               "lc rgb 'blue' front\n", d->scale * d->ref);
    fprintf(f, "set label 1 '%g px' at graph 0.05, graph 0.11 tc rgb 'blue' front\n", d->ref);
    cut_labels(f, d, i, lmax);
    /* An empty datablock is a warning of gnuplot's: a dummy point instead,
     * outside the frame. */
    if (im->n == im->nout)
        fprintf(f, "$img%zu_0 << EOD\n-1e9 -1e9 0 0\nEOD\n", i);
    fprintf(f, "plot $img%zu_0 using 1:2:3:4 with vectors lc rgb 'black'", i);
    if (im->nout)
        fprintf(f, ", $img%zu_1 using 1:2:3:4 with vectors lc rgb 'red' lw 2, "
                   "$img%zu_1 using 1:2 with points pt 6 ps 1.5 lc rgb 'red'", i, i);
    fputc('\n', f);
    fprintf(f, "unset label\nunset arrow\n");
}

/* The counts of the inliers' du and dv in nb bins of width w centred on
 * 0 (the values beyond counted in the end bins). Returns how many. */
static size_t bins(const plot_data *d, int nb, double w, double *count)
{
    size_t n = 0;
    memset(count, 0, (size_t)nb * sizeof *count);
    for (size_t k = 0; k < d->n; k++) {
        const plot_point *p = &d->p[k];
        const double e[2] = {p->du, p->dv};
        for (int j = 0; j < 2 && !p->outlier; j++, n++) {
            const double b = floor(e[j] / w + nb / 2.0);
            count[b < 0 ? 0 : b >= nb ? nb - 1 : (int)b]++;
        }
    }
    return n;
}

/* The histogram of the inliers' du and dv, in bins of sigma / 4 over
 * +-5 sigma, and the Gaussian that sigma predicts for as many values. */
static void histogram(FILE *f, const plot_data *d)
{
    enum { NB = 40 };
    double count[NB];
    const double s = d->sigma > 0 ? d->sigma : 1, w = s / 4;
    const size_t n = bins(d, NB, w, count);
    fprintf(f, "$hist << EOD\n");
    for (int b = 0; b < NB; b++)
        fprintf(f, "%.9g %.9g\n", (b - NB / 2 + 0.5) * w, count[b]);
    fprintf(f, "EOD\ns = %.9g\nN = %zu\nw = %.9g\n", s, n, w);
    fprintf(f, "set xrange [%.9g:%.9g]\nset yrange [0:*]\nset xtics autofreq\n"
               "set ytics autofreq\nset size noratio\nset key top right\n",
            -NB / 2 * w, NB / 2 * w);
    fprintf(f, "set xlabel 'du, dv (px)'\nset ylabel 'count'\n");
    fprintf(f, "set title 'du, dv of the inliers: sigma %#.3g px per axis = RMS %#.3g / "
               "sqrt(2)'\n", d->sigma, d->rms);
    fprintf(f, "plot $hist using 1:2 with boxes title 'counts', "
               "N * w / (s * sqrt(2 * pi)) * exp(-x * x / (2 * s * s)) lw 2 "
               "title 'the Gaussian of sigma'\n");
}

void plot_script(FILE *f, const plot_data *d, const char *terminal, const char *output)
{
    const size_t panels = d->nimages + 1;
    const size_t cols = panels < 3 ? panels : 3, rows = (panels + cols - 1) / cols;
    fprintf(f, "set terminal %s size %zu,%zu font ',10'\n", terminal, cols * 560, rows * 460);
    if (output) {
        fputs("set output ", f);
        cli_put_quoted(f, DLTCAL_QUOTE_GNUPLOT, output);
        fputc('\n', f);
    }
    fprintf(f, "set multiplot layout %zu,%zu title 'residuals: vectors %.3g times their "
               "length (blue: %g px), cut at a tenth of the image with their length "
               "written; outliers red'\n", rows, cols, d->scale, d->ref);
    fprintf(f, "set size ratio -1\nunset key\n");
    for (size_t i = 0; i < d->nimages; i++)
        panel(f, d, i);
    histogram(f, d);
    fprintf(f, "unset multiplot\n");
}

/* The histogram as text: 13 bins of sigma / 2, a row each, '#' the
 * count and '|' what the Gaussian of sigma predicts. */
static void text_histogram(FILE *f, const plot_data *d)
{
    enum { NB = 13, BAR = 56 };
    double count[NB], top = 1;
    const double s = d->sigma > 0 ? d->sigma : 1, w = s / 2;
    const size_t n = bins(d, NB, w, count);
    const int digits = (int)fmin(9, fmax(0, 2 - floor(log10(w))));
    for (int b = 0; b < NB; b++)
        top = fmax(top, count[b]);
    fprintf(f, "du and dv of the inliers (px): # counted, | the Gaussian of sigma %#.3g px\n",
            d->sigma);
    for (int b = 0; b < NB; b++) {
        const double x = (b - NB / 2) * w;
        const double g = (double)n * (erf((x + w / 2) / (s * sqrt(2))) -
                                      erf((x - w / 2) / (s * sqrt(2)))) / 2;
        char bar[BAR + 2];
        const int len = (int)lround(BAR * count[b] / top), mark = (int)lround(BAR * g / top);
        memset(bar, ' ', sizeof bar);
        memset(bar, '#', (size_t)len);
        if (mark <= BAR)
            bar[mark] = '|';
        int end = len > mark ? len : mark + 1;
        bar[end > BAR + 1 ? BAR + 1 : end] = 0;
        fprintf(f, "%s%9.*f %7.0f %s\n", b == 0 ? "<" : b == NB - 1 ? ">" : " ", digits, x,
                count[b], bar);
    }
}

void plot_text(FILE *f, const plot_data *d, const char *path)
{
    int wide = 5;
    for (size_t i = 0; i < d->nimages; i++)
        wide = (int)fmax(wide, (double)strlen(d->img[i].label));
    fprintf(f, "%s: %zu images, %zu points, %zu outliers; RMS %#.3g px\n", path, d->nimages,
            d->n, d->nout, d->rms);
    fprintf(f, "%-*s %7s %8s %8s %8s\n", wide, "image", "points", "outliers", "rms_px",
            "max_px");
    for (size_t i = 0; i < d->nimages; i++) {
        const plot_image *im = &d->img[i];
        fprintf(f, "%-*s %7zu %8zu %8.3f %8.3f\n", wide, im->label, im->n, im->nout, im->rms,
                im->worst);
    }
    text_histogram(f, d);
    fprintf(f, "(-o FILE.png or FILE.svg draws the residual vectors over each image)\n");
}
