/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* plot_rig_draw.c: the rig as a gnuplot script (3D) and as text. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_rig.h"

static void put3(FILE *f, const double x[3])
{
    fprintf(f, "%.9g %.9g %.9g\n", x[0], x[1], x[2]);
}

/* The frustums: from the centre to each corner, and round the corners. */
static void frustums(FILE *f, const plot_rig_data *d)
{
    fprintf(f, "$frustums << EOD\n");
    for (size_t k = 0; k < d->ncams; k++) {
        const plot_camera *c = &d->cams[k];
        for (int j = 0; j < 4; j++) {
            put3(f, c->C);
            put3(f, c->corner[j]);
            fputs("\n", f);
        }
        for (int j = 0; j <= 4; j++)
            put3(f, c->corner[j % 4]);
        fputs("\n", f);
    }
    fprintf(f, "EOD\n");
}

/* Axis a (0 x, 1 y, 2 z) of each camera, and of the world at the
 * origin, as vectors of a third of the frustums' depth (the world's:
 * the depth). */
static void axes(FILE *f, const plot_rig_data *d, int a)
{
    fprintf(f, "$axis%d << EOD\n", a);
    for (size_t k = 0; k < d->ncams; k++) {
        const plot_camera *c = &d->cams[k];
        const double l = d->depth / 3;
        fprintf(f, "%.9g %.9g %.9g %.9g %.9g %.9g\n", c->C[0], c->C[1], c->C[2],
                l * c->R[a][0], l * c->R[a][1], l * c->R[a][2]);
    }
    fprintf(f, "0 0 0 %.9g %.9g %.9g\nEOD\n", a == 0 ? d->depth : 0, a == 1 ? d->depth : 0,
            a == 2 ? d->depth : 0);
}

/* The cameras' names beside their centres: quoted, a file name cannot
 * become code (gnuplot runs `...` and system() in a script). */
static void labels(FILE *f, const plot_rig_data *d)
{
    for (size_t k = 0; k < d->ncams; k++) {
        fprintf(f, "set label %zu ", k + 1);
        if (cli_put_quoted(f, DLTCAL_QUOTE_GNUPLOT, d->cams[k].name) != 0)
            fputs("'?'", f);
        fprintf(f, " at %.9g, %.9g, %.9g offset 1,1 noenhanced front\n", d->cams[k].C[0],
                d->cams[k].C[1], d->cams[k].C[2]);
    }
}

void plot_rig_script(FILE *f, const void *data, const char *terminal, const char *output)
{
    const plot_rig_data *d = data;
    fprintf(f, "set terminal %s size 900,720 font ',10'\n", terminal);
    if (output) {
        fputs("set output ", f);
        cli_put_quoted(f, DLTCAL_QUOTE_GNUPLOT, output);
        fputc('\n', f);
    }
    fprintf(f, "set title \"rig: %zu cameras, each a frustum %.3g deep through fx fy cx cy\\n"
               "axes x red, y green, z blue; the world's at the origin, %.3g long%s\"\n",
            d->ncams, d->depth, d->depth, d->npoints ? "; points grey" : "");
    fprintf(f, "set view equal xyz\nset xyplane 0\nunset key\n"
               "set xlabel 'x'\nset ylabel 'y'\nset zlabel 'z'\n");
    frustums(f, d);
    for (int a = 0; a < 3; a++)
        axes(f, d, a);
    if (d->npoints) {
        fprintf(f, "$points << EOD\n");
        for (size_t i = 0; i < d->npoints; i++)
            put3(f, d->X[i]);
        fprintf(f, "EOD\n");
    }
    labels(f, d);
    fprintf(f, "splot $frustums with lines lc rgb 'black'");
    static const char *const colour[3] = {"red", "dark-green", "blue"};
    for (int a = 0; a < 3; a++)
        fprintf(f, ", $axis%d using 1:2:3:4:5:6 with vectors lw 2 lc rgb '%s'", a, colour[a]);
    if (d->npoints)
        fprintf(f, ", $points with points pt 7 ps 0.3 lc rgb 'grey40'");
    fputc('\n', f);
}

void plot_rig_text(FILE *f, const plot_rig_data *d)
{
    const plot_camera *c0 = &d->cams[0];
    fprintf(f, "# camera x y z from_first axis_x axis_y axis_z angle_deg\n");
    for (size_t k = 0; k < d->ncams; k++) {
        const plot_camera *c = &d->cams[k];
        cli_field(f, c->name);
        const double dot = c->R[2][0] * c0->R[2][0] + c->R[2][1] * c0->R[2][1] +
                           c->R[2][2] * c0->R[2][2];
        const double dx = c->C[0] - c0->C[0], dy = c->C[1] - c0->C[1], dz = c->C[2] - c0->C[2];
        fprintf(f, " %.6g %.6g %.6g %.6g %.6f %.6f %.6f %.3f\n", c->C[0], c->C[1],
                c->C[2], sqrt(dx * dx + dy * dy + dz * dz), c->R[2][0], c->R[2][1],
                c->R[2][2], acos(fmax(-1, fmin(1, dot))) * 57.29577951308232);
    }
    fprintf(f, "## %zu cameras, %zu points; centres in the models' reference frame, in its "
               "units; axis: the optical axis; angle_deg: between it and the first camera's\n"
               "## (-o FILE.png or FILE.svg draws the rig in 3D)\n", d->ncams, d->npoints);
}
