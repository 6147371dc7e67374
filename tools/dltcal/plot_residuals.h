/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* plot_residuals.h: the residuals of `dltcal plot residuals`, read from
 * their vnlog, drawn by gnuplot or summed up as text. */
#ifndef DLTCAL_PLOT_RESIDUALS_H
#define DLTCAL_PLOT_RESIDUALS_H

#include <stdio.h>
#include "cli.h"

/* One residual: where it is (u, v), the error (du, dv), whether the
 * calibration rejected the point, and its image (an index into img). */
typedef struct {
    double u, v, du, dv;
    int outlier;
    size_t image;
} plot_point;

/* Where an image's size came from. */
enum { PLOT_SIZE_FILE, PLOT_SIZE_OPTION, PLOT_SIZE_POINTS };

typedef struct {
    char *name;          /* as the file names it */
    const char *label;   /* a short name: into name, or into short_name */
    char short_name[40]; /* "..." and the end of a long name */
    unsigned w, h;       /* the imager, pixels */
    int size_from;       /* PLOT_SIZE_* */
    size_t n, nout;      /* points, of which outliers */
    double rms, worst;   /* the inliers': sqrt(sum(du^2 + dv^2) / n), largest */
} plot_image;

typedef struct {
    size_t n, nimages, nout;
    plot_point *p;
    plot_image *img;   /* [nimages], in order of first appearance */
    double sigma;      /* the noise of the inliers, per coordinate */
    double rms;        /* the inliers' 2D RMS, sqrt(2) sigma */
    double scale;      /* residual vectors are drawn this many times long */
    double ref;        /* the reference arrow's length, px */
} plot_data;

/* Read a residuals vnlog (columns image u v du dv, and outlier when
 * there). Each image's size is read from its file when it can be, else
 * it is size[2] (NULL: the points' extent). scale <= 0 picks one.
 * Returns CLI_OK or CLI_USAGE (printed). */
int plot_read(const char *path, double scale, const unsigned *size, plot_data *d /* out */);
void plot_free(plot_data *d);

/* The gnuplot script of d on f: one vector field per image, framed to
 * the imager, and the histogram of the inliers' du and dv against the
 * Gaussian of sigma. terminal: a gnuplot terminal; output: a path. */
void plot_script(FILE *f, const plot_data *d, const char *terminal, const char *output);

/* d as text for an 80-column terminal: a line per image (points,
 * outliers, RMS, largest) and the histogram of du and dv. */
void plot_text(FILE *f, const plot_data *d, const char *path);

#endif
