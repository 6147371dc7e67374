/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_calibrate.h: what the files of `dltcal calibrate` share: the
 * options (calibrate_args.c), the views and the calibration
 * (calibrate_run.c), the models and messages (calibrate_output.c) and the
 * summary (calibrate_summary.c); cmd_calibrate.c strings them together. */
#ifndef DLTCAL_CMD_CALIBRATE_H
#define DLTCAL_CMD_CALIBRATE_H

#include <stdio.h>
#include "cli.h"

/* The command line. */
typedef struct {
    const char *points, *target, *detections, *model, *outdir, *outliers, *corners;
    const char *dlt;         /* --dlt FILE: the 11 DLT coefficients */
    const char *residuals;   /* --residuals FILE: every point's residual */
    int loo;                 /* --loo: and its leave-one-out DLT residual */
    int path_names;          /* models named after the image's path (its
                              * base name is not unique) */
    dltcal_pixels pixels;    /* --pixels CONV, for --dlt */
    double spacing;
    int width_n, height_n;
    unsigned size[2];
    int have_size, skew, no_refine, mrcal_pixels, shared, keep_outliers;
    int no_inputs;           /* --no-optimization-inputs */
    dltcal_lensmodel lensmodel;
    unsigned fixed;
    double ransac_px, k_sigma;
    unsigned long seed;
    int jobs;                /* --jobs N: images calibrated at once */
} options;

/* What one image came to: the lens, its pose, and the view's results. */
typedef struct {
    int status;
    const char *word;
    const char *method;  /* "dlt" or "planar" */
    dltcal_lens lens;
    dltcal_lens_view lv;
    double sigma[DLTCAL_NPARAMS];
} result;

/* The views of a calibration and what became of them, [nviews] each. */
typedef struct {
    size_t nviews;
    dltcal_lens_view *lv;   /* the library's views of views->views[i] */
    unsigned char **mask;   /* [i][n]: the outliers of view i */
    result *res;
    int whole_failed;       /* a pooled calibration failed as a whole */
    int pooled;             /* one camera for every image (shared, planar) */
    struct model_ready *ready; /* [nviews]: the models made ready (NULL:
                                * none yet; calibrate_output.c) */
    int ready_done;         /* each made ready as its image was calibrated */
} calibration;

/* calibrate_args.c: parse argv into o. Returns 0, CLI_USAGE (the error
 * printed) or -1 (--help printed). */
int calibrate_parse_args(int argc, char **argv, options *o /* out */);

/* calibrate_run.c: the lens views of views (cal zeroed first; free it with
 * calibration_free). Returns CLI_OK or CLI_USAGE (out of memory,
 * printed). */
int calibration_make(calibration *cal /* out */, const dltcal_views *views);
void calibration_free(calibration *cal);

/* calibrate_run.c: calibrate the views as o says (pooled when
 * --shared-intrinsics or a flat board, else each image alone); the
 * results in cal->res. */
void calibration_run(calibration *cal, const options *o, const dltcal_views *views);

/* calibrate_output.c: check, before anything is computed, that the
 * outputs can be written: -o takes one image, every model has an image
 * size, no two outputs have one name (models are named after the image's
 * path when base names repeat); --outdir is made. Returns CLI_OK or
 * CLI_USAGE (printed). */
int calibrate_outputs_ready(options *o, const dltcal_views *views);

/* calibrate_output.c: room in cal for the models of -o or --outdir, so
 * that each image's model can be made ready (its text in a temporary file
 * of its own, nothing printed) by calibrate_prepare_model(), on the thread
 * that calibrated it, right after; and that. Without the room (no models,
 * out of memory) calibrate_write() makes them ready itself. */
void calibrate_models_make(const options *o, calibration *cal);
void calibrate_prepare_model(const options *o, const dltcal_views *views, calibration *cal,
                             size_t i);

/* calibrate_output.c: the models, --dlt (and its profile), the outliers
 * and residuals files, all or none (one batch), then the summary on
 * stdout and the messages. Returns the exit status. */
int calibrate_write(const options *o, const dltcal_views *views, calibration *cal);

/* calibrate_summary.c: the summary's legend and one image's row; the
 * outliers of one image as rows of --outliers FILE. */
void print_legend(const options *o);
void print_row(const options *o, const dltcal_view *v, const result *r,
               const unsigned char *outlier);
void print_outliers(FILE *f, const dltcal_view *v, const result *r,
                    const unsigned char *outlier);
/* Every point's residual as a row of --residuals FILE:
 * image point u v du dv error_px weight outlier [loo_dlt_px] (loo: [n],
 * or NULL for no such column). */
void print_residuals(FILE *f, const dltcal_view *v, const result *r,
                     const unsigned char *outlier, const double *loo);
/* The pooled RMS over every image calibrated, as a "## pooled rms_px R n N
 * images M: DEFINITION" comment line (none when no image is calibrated, or
 * when each image was calibrated alone). */
void print_pooled(FILE *f, const calibration *cal);

#endif
