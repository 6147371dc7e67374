/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* plot_rig.h: the rig of `dltcal plot rig`, read from its .cameramodel
 * files (and the points triangulated with it), drawn by gnuplot in 3D or
 * summed up as text. */
#ifndef DLTCAL_PLOT_RIG_H
#define DLTCAL_PLOT_RIG_H

#include <stdio.h>
#include "cli.h"

/* One camera in the world (mrcal's reference) frame. */
typedef struct {
    char *name;          /* its file's name, without folder and .cameramodel */
    double C[3];         /* the centre, -R^T t */
    double R[3][3];      /* R_cam_ref: its rows are the camera's x, y, z axes */
    double corner[4][3]; /* the imager's corners at the depth of the frustum */
} plot_camera;

typedef struct {
    size_t ncams, npoints;
    plot_camera *cams;
    double (*X)[3];      /* [npoints], the points */
    double depth;        /* of the frustums, world units */
} plot_rig_data;

/* Read the n models (each a camera) and, when points is not NULL, the
 * points: a vnlog with columns X Y Z (what dltcal triangulate writes;
 * rows with '-' in them are left out). depth <= 0 picks the frustums'
 * depth: a fifth of the largest distance between two of the centres and
 * the origin (1 when they are all at one place). Returns CLI_OK or CLI_USAGE (printed, naming file and line). */
int plot_rig_read(char *const *models, size_t n, const char *points, double depth,
                  plot_rig_data *d /* out */);
void plot_rig_free(plot_rig_data *d);

/* The gnuplot script of d (a plot_rig_data) on f: each camera a frustum
 * through its pinhole part (fx fy cx cy and the imager) with its axes and
 * its name, the world's axes at the origin, the points. terminal: a
 * gnuplot terminal; output: a path. */
void plot_rig_script(FILE *f, const void *d, const char *terminal, const char *output);

/* d as text: a line per camera (centre, distance from the first camera,
 * optical axis, angle between its axis and the first camera's). */
void plot_rig_text(FILE *f, const plot_rig_data *d);

#endif
