/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_rig.h: what the files of `dltcal calibrate-rig` share: the options
 * (rig_args.c), the starting cameras (rig_cameras.c), the observations of
 * board mode (rig_board.c) and wand mode (rig_wand.c), the calibration
 * and its messages (rig_solve.c), the frame (rig_align.c), and the
 * outputs (rig_output.c, rig_summary.c); cmd_calibrate_rig.c strings them
 * together. */
#ifndef DLTCAL_CMD_RIG_H
#define DLTCAL_CMD_RIG_H

#include <stdio.h>
#include "cli.h"
#include "cmd_formats.h"

#define RIG_SUB "calibrate-rig"
#define RIG_MAX_FREE 64 /* --free I:LIST options */
/* Steps per refinement: a rational lens model seen in few views creeps to
 * its minimum (mrcal's 2-camera test set, OPENCV8: 330 steps). */
#define RIG_MAX_ITERATIONS 500

/* The world frame of a board rig. */
typedef enum { RIG_WORLD_CAMERA0 = 0, RIG_WORLD_BOARD } rig_world;

/* The command line. */
typedef struct {
    /* the starting intrinsics: one of the three */
    const char *models;      /* --models M,M,... */
    const char *profile;     /* --profile FILE */
    double focal_px[DLTCAL_RIG_MAX_CAMERAS]; /* --focal-px F[,F...] */
    size_t nfocal;           /* how many (0: not given; 1: every camera's) */
    unsigned size[2];        /* --imagersize W H */
    int have_size;
    int have_lensmodel;      /* --lensmodel NAME given */
    dltcal_lensmodel lensmodel;
    dltcal_pixels pixels;    /* --pixels CONV: tracks, profile, --dlt */
    const char *free_all;    /* --free LIST */
    const char *free_cam[RIG_MAX_FREE]; /* --free I:LIST, in order */
    size_t nfree_cam;
    /* wand mode */
    const char *wand;        /* WANDTRACKS (with --wand-length) */
    double wand_length;
    const char *background;  /* --background TRACKS */
    int wand_free;           /* --wand-free: the ends as points, scaled after */
    double min_likelihood;   /* --min-likelihood P (DeepLabCut's tracks) */
    int have_min;
    /* board mode: one glob per camera, and where the corners are */
    const char **globs;
    size_t nglobs;
    const char *corners;     /* --corners-cache FILE */
    double spacing;
    int width_n, height_n;
    const char *target, *detections; /* --target LAYOUT [--detections FILE] */
    int mrcal_pixels;
    const char *points;      /* --points FILE */
    const char *caliscope;   /* --caliscope XY.CSV */
    rig_world world;         /* --world camera0|board */
    /* the frame of a wand rig */
    const char *axes, *plane, *gravity; /* TRACKS each */
    double fps;
    const char *reference, *reference_tracks; /* --reference XYZ --reference-tracks T */
    /* the refinement */
    int keep_outliers;
    double k_sigma;
    int max_iterations;
    /* outputs */
    const char *outdir;      /* default "." */
    const char *dlt;         /* --dlt FILE */
    const char *residuals;   /* --residuals FILE */
    int exports[CLI_NFORMATS]; /* --export FORMAT */
    int no_inputs;           /* --no-optimization-inputs */
} rig_options;

/* Where an observation came from, for messages. */
enum { RIG_SRC_MAIN = 0, RIG_SRC_BACKGROUND = 1 };

/* A rig being built, calibrated and written: the core's rig and what the
 * messages and outputs need beside it. Every array is malloc'ed. */
typedef struct {
    dltcal_rig rig;                 /* its arrays are the ones below */
    size_t ncams;
    dltcal_rig_camera_state *cams;  /* [ncams] */
    unsigned *sizes;                /* [2 ncams]: width, height */
    char (*names)[64];              /* [ncams]: camera-0, ... */
    char (*what)[256];              /* [ncams]: where its start came from
                                     * ("": --focal-px) */
    dltcal_rig_body *bodies;
    size_t nbodies, cap_bodies;
    char **body_name;               /* [nbodies]: the instant (boards), the
                                     * frame and point (wand mode) */
    dltcal_rig_obs *obs;
    double *weight;                 /* [nobs] (NULL: none) */
    unsigned char *outlier;         /* [nobs] */
    long *line;                     /* [nobs]: the input's line, 0 unknown */
    unsigned char *src;             /* [nobs]: RIG_SRC_* */
    size_t nobs, cap_obs;
    const char *src_name[2];        /* the files the observations came from */
    dltcal_point3 *board;           /* [nboard] */
    size_t nboard;
    int grid_w, grid_h;             /* the board as mrcal's grid (0: not one) */
    double grid_spacing;
    double board_origin[2];         /* the grid's first corner in the input's
                                     * board frame (the rig's board is the
                                     * grid's, from 0) */
    int boards;                     /* board mode */
    double scale;                   /* --wand-free: the factor applied */
    /* wand mode: the wand's pixels as wand bodies (marks 0 and 1), whatever
     * the rig's bodies are (--wand-free: points), for its lengths measured
     * again with the final cameras */
    dltcal_rig_body *wand_bodies;
    size_t nwand, cap_wand;
    dltcal_rig_obs *wand_obs;
    size_t *wand_of;                /* [nwand_obs]: the rig's observation */
    unsigned char *wand_out;        /* [nwand_obs]: its outlier mark */
    size_t nwand_obs, cap_wand_obs;
    dltcal_tracks frame_tracks;     /* --axes, --plane, --gravity or
                                     * --reference-tracks */
    dltcal_point3 *ref;             /* [nref]: --reference's points */
    long *ref_id;                   /* [nref]: their numbers */
    size_t nref;
    dltcal_rig_report report;
} rig_data;

/* rig_args.c: parse argv into o. Returns 0, CLI_USAGE (printed) or -1
 * (--help printed). */
int rig_parse_args(int argc, char **argv, rig_options *o /* out */);

/* rig_cameras.c: the cameras' starting intrinsics and image sizes (d
 * zeroed first; ncams from --models or --profile, else n). Returns CLI_OK
 * or CLI_USAGE (printed). */
int rig_cameras_read(const rig_options *o, size_t n, rig_data *d);
/* ... and which of their intrinsics are free (--free), with the lens model
 * of --lensmodel. points_alone: no wand nor board takes part. */
int rig_cameras_free(const rig_options *o, int points_alone, rig_data *d);
/* The number of cameras --models or --profile names (0: neither; -1:
 * the profile cannot be read, printed). */
long rig_cameras_count(const rig_options *o);

/* rig_data.c: growing d's bodies and observations; freeing it. Each
 * returns CLI_OK or CLI_USAGE (out of memory, printed). */
int rig_body_begin(rig_data *d, dltcal_rig_body_kind kind, const char *name);
int rig_obs_add(rig_data *d, unsigned camera, unsigned mark, dltcal_point2 q, double w,
                long line, unsigned char src);
void rig_body_end(rig_data *d);
/* Observation i of the rig as mark `mark` of the wand's view; then the
 * frame's wand body, of the view's observations from first. */
int rig_wand_add(rig_data *d, size_t i, unsigned mark);
int rig_wand_body(rig_data *d, size_t first);
int rig_data_finish(rig_data *d); /* d->rig filled in */
void rig_data_free(rig_data *d);
/* "camera-2 (--models b.cameramodel)" for messages, into a static buffer
 * of 4 reused in turn. */
const char *rig_camera_name(const rig_data *d, size_t k);

/* rig_board.c: board mode's cameras (rig_cameras_read(), one per glob; a
 * glob per caliscope camera when none is given, into o) and observations
 * into d. */
int rig_board_read(rig_options *o, rig_data *d);

/* rig_wand.c: wand mode's cameras (one per camera of the tracks) and
 * observations into d. */
int rig_wand_read(const rig_options *o, rig_data *d);
/* Tracks of d's cameras read from path (what names it: "--axes"), their
 * pixels moved from --pixels into dltcal's convention; a path with commas
 * is DeepLabCut's CSV, a file per camera in the cameras' order
 * (--min-likelihood). Returns CLI_OK or CLI_USAGE (printed). */
int rig_tracks_read(const rig_options *o, const rig_data *d, const char *path,
                    const char *what, dltcal_tracks *t);
/* How many files path names (its commas plus 1). */
size_t rig_tracks_files(const char *path);

/* rig_solve.c: start, refine (in stages), the failures said by name.
 * Returns CLI_OK or CLI_PARTIAL (the rig failed: nothing to write). */
int rig_solve(const rig_options *o, rig_data *d);

/* rig_align.c: the frame of a wand rig (scale, --axes, --plane,
 * --gravity, --reference) or a board rig (--world), each alignment's
 * error kept for the summary. Returns CLI_OK or CLI_PARTIAL (said). */
typedef struct {
    const char *what;       /* "axes", "plane", "gravity", "reference", NULL */
    int status;
    dltcal_alignment a;
    double g, sigma_g;      /* gravity */
    dltcal_rig_wand_stats wand; /* the wand re-triangulated (wand mode) */
    int have_wand;
} rig_frame;
int rig_align(const rig_options *o, rig_data *d, rig_frame *f /* out */);
/* Read, before anything is computed, the alignment's files into d. */
int rig_align_ready(const rig_options *o, rig_data *d);

/* rig_output.c: check, before anything is computed, that the outputs can
 * be written (no output is an input); then write them all. */
int rig_outputs_ready(const rig_options *o, const rig_data *d);
int rig_write(const rig_options *o, rig_data *d, const rig_frame *f);

/* rig_summary.c: the summary vnlog on f, and --residuals. */
void rig_summary(FILE *f, const rig_options *o, const rig_data *d, const rig_frame *fr);
void rig_residuals(FILE *f, const rig_data *d);
/* Each camera's RMS reprojection error (px) in the rig's present state,
 * over its observations of the bodies taking part (NaN: none), outliers
 * left out unless outliers, into rms[ncams]. */
void rig_camera_rms(const rig_data *d, int outliers, double *rms);

#endif
