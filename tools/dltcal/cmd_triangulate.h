/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_triangulate.h: the parts of dltcal triangulate: the arguments
 * (cmd_triangulate.c), the cameras, tracks and output (triangulate_run.c). */
#ifndef DLTCAL_CMD_TRIANGULATE_H
#define DLTCAL_CMD_TRIANGULATE_H

#include "cli.h"

typedef struct {
    const char *dlt, *models, *xyzpts;
    const char **tracks;           /* [ntracks]: the TRACKS operands (one
                                    * file, or DeepLabCut's, one per camera) */
    size_t ntracks;
    double min_likelihood;         /* --min-likelihood (DeepLabCut's) */
    int have_min;
    dltcal_pixels pixels;          /* --pixels (opencv by default) */
    unsigned size[2];
    int have_size;                 /* --imagersize given */
    int wand;                      /* --wand A,B,LENGTH given */
    long wand_a, wand_b;
    double wand_length;
    dltcal_triangulate_options opt; /* --linear, --sigma-px */
    int jobs;                      /* --jobs N: frames triangulated at once */
} tri_args;

/* The cameras, each one's image height (for the pixel convention) and
 * model file, and the names of the outputs. */
typedef struct {
    size_t ncams;
    dltcal_rig_camera *cams;
    double *heights;
    const char **path;  /* [ncams]: --models' files (NULL with --dlt) */
    char *list;         /* --models' copy, which path points into */
    char *xyzres;       /* --xyzpts's xyzres.csv */
} tri_rig;

/* Each returns CLI_OK, or CLI_USAGE with the error printed. The files
 * first (before anything is read): the cameras' into fs and rig->path,
 * the outputs' into fs and rig->xyzres. */
int tri_camera_files(const tri_args *a, tri_rig *rig /* out */, cli_files *fs);
int tri_output_files(const tri_args *a, tri_rig *rig /* out */, cli_files *fs);
int tri_read_cameras(const tri_args *a, tri_rig *rig /* out */);
void tri_rig_free(tri_rig *rig);
int tri_read_tracks(const tri_args *a, const tri_rig *rig, dltcal_tracks *t /* out */);

/* Triangulate, print the vnlog (DeepLabCut's point names first, as ##
 * lines), write --xyzpts, report --wand. Returns CLI_OK, CLI_PARTIAL (no
 * point could be triangulated) or CLI_USAGE. */
int tri_run(const tri_args *a, const tri_rig *rig, const dltcal_tracks *t);

#endif
