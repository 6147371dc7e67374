/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* bundle.h: the Levenberg-Marquardt refinement of one camera's intrinsics
 * (any lens model, skew) and the poses of its views, by the Schur
 * complement of the poses. Every calibration of the core ends here.
 * Internal header; never installed. */
#ifndef DLTCAL_BUNDLE_H
#define DLTCAL_BUNDLE_H

#include "dltcal.h"

/* What the refinement is asked to do. */
typedef struct {
    dltcal_lensmodel model;
    unsigned free;      /* bits 1u << DLTCAL_PARAM_*: the intrinsics to
                         * estimate (others held) */
    int max_iter;
    void (*progress)(void *ctx, int round, int iteration, double rms_px);
    void *progress_ctx;
    int round;          /* passed to progress */
    int sigmas;         /* nonzero: the sigmas too (0: info->sigma zero, the
                         * views' sigma_r, sigma_t untouched) */
    int no_stats;       /* nonzero: the views' n_used, rms_px, max_px and
                         * max_index are not wanted, and are left untouched
                         * where they would cost a pass over the points
                         * (the iterations ended on a refused step) */
} dltcal__bundle_setup;

/* The bits (1u << DLTCAL_PARAM_*) of a lens model's intrinsics, its first
 * nparams, and of the skew when free_skew. */
static inline unsigned dltcal__param_bits(int nparams, int free_skew)
{
    return ((1u << nparams) - 1u) | (free_skew ? 1u << DLTCAL_PARAM_SKEW : 0u);
}

typedef struct {
    double cost_start;  /* sum of squared errors at the start (px^2) */
    double cost;        /* ... at the end; never above cost_start */
    size_t n;           /* points used */
    size_t n_behind;    /* points behind their camera at the end */
    int n_params;       /* free intrinsics + 6 per free pose */
    int iterations;
    int evaluations;    /* trial costs computed (passes over the points
                         * besides the linearizations) */
    double sigma_px;    /* sqrt(cost / (2 n - n_params)); inf if <= 0 dof */
    double sigma[DLTCAL_NPARAMS]; /* 1-sigma of the intrinsics (0: held) */
} dltcal__bundle_info;

/* The centre of n world points: their centroid, leaving out points more
 * than 1e3 typical spreads from the bulk (gross outliers; distances in the
 * largest coordinate; centre.c). */
void dltcal__robust_centre(size_t n, const dltcal_point3 *world, double c[3]);

/* The scales of a world the refinement handles: its normal matrix holds
 * squares of f / depth and of distances, which must stay well within double
 * precision (measured: a rig of spread 1e-151 seen at 800 px already comes
 * out 1 % off). */
#define DLTCAL__WORLD_MIN 1e-140
#define DLTCAL__WORLD_MAX 1e140

/* 1 if the world's typical spread (the median distance of its first points
 * from their median) is at most DLTCAL__WORLD_MAX and its points are not
 * all within DLTCAL__WORLD_MIN of that median; distances in the largest
 * coordinate, max(|dx|, |dy|, |dz|) (centre.c). */
int dltcal__world_in_range(size_t n, const dltcal_point3 *world);

/* Set a view's centre (dltcal__robust_centre) and move its pose
 * (view->pose) into the solver's centred form. Returns DLTCAL_OK or
 * DLTCAL_ENONFINITE. */
int dltcal__bundle_load(dltcal_lens_view *v);

/* Refine intrinsics p[DLTCAL_NPARAMS] (in: the start, out: the result) and
 * the poses of the views with status DLTCAL_OK (loaded with
 * dltcal__bundle_load) over their points not marked in outlier. Writes
 * each used view's pose, statistics and pose sigmas. Returns DLTCAL_OK,
 * DLTCAL_ETOOFEW (no more residuals than parameters) or
 * DLTCAL_ENONFINITE. */
int dltcal__bundle(size_t nviews, dltcal_lens_view *views,
                   const dltcal__bundle_setup *setup, double p[DLTCAL_NPARAMS],
                   dltcal__bundle_info *info);

/* The sigmas of intrinsics p (info->sigma) and of the views' poses
 * (sigma_r, sigma_t) at the end of dltcal__bundle (which computes them
 * itself when setup->sigmas): one more linearization and the inverse of
 * the reduced system, for callers that only know at the end that they
 * want them. info is dltcal__bundle's. */
void dltcal__bundle_sigmas(size_t nviews, dltcal_lens_view *views,
                           const dltcal__bundle_setup *setup,
                           const double p[DLTCAL_NPARAMS],
                           dltcal__bundle_info *info);

/* For the tests: run every clone of the passes over the points that this
 * CPU can run (the residuals and the linearization, on view v loaded with
 * dltcal__bundle_load, all intrinsics of model and the skew free, at p)
 * and compare their results byte for byte with the baseline clone's.
 * Returns how many clones were run (0 on builds without clones), or -1 if
 * one differs. */
int dltcal__bundle_clones_agree(dltcal_lens_view *v, dltcal_lensmodel model,
                                const double p[DLTCAL_NPARAMS]);

/* Mark as outliers the points of view v whose error under intrinsics p is
 * above limit px (or that are behind the camera), and clear the others.
 * Returns how many marks changed; *kept (out) the points not marked. */
size_t dltcal__bundle_classify(dltcal_lens_view *v, dltcal_lensmodel model,
                               const double p[DLTCAL_NPARAMS], double limit,
                               size_t *kept);

#endif
