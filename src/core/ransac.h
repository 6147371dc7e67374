/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* ransac.h: RANSAC over minimal samples, for one view: 6-point DLTs
 * (3D targets) or 4-point homographies (flat boards).
 * Internal header; never installed. */
#ifndef DLTCAL_RANSAC_H
#define DLTCAL_RANSAC_H

#include <stdint.h>
#include "dltcal.h"

/* A minimal solver: the camera (or, for a board, the homography as
 * [h1 h2 0 h3]) of k points. Returns DLTCAL_OK or why not. */
typedef int (*dltcal__minimal)(const dltcal_point3 *world,
                               const dltcal_point2 *image,
                               dltcal_projection *P);

typedef struct {
    double limit_px;    /* inlier threshold */
    double confidence;  /* of having drawn one all-inlier sample */
    int max_iter;       /* samples at most */
    int k;              /* points per sample (at most 6) */
    dltcal__minimal solve;
    size_t *sample;     /* out, may be NULL: [k] the best sample's indices
                         * (its points are fitted whatever the data) */
} dltcal__ransac_setup;

/* The 3D DLT of 6 points, and the homography of 4 (world on z = 0). */
int dltcal__minimal_dlt(const dltcal_point3 *world, const dltcal_point2 *image,
                        dltcal_projection *P);
int dltcal__minimal_homography(const dltcal_point3 *world,
                               const dltcal_point2 *image,
                               dltcal_projection *P);

/* Find the P with the most support among the points of view v (MSAC: each
 * point costs min(e^2, limit^2)), drawing samples with the generator state
 * *rng. The world is taken about centre c: P acts on X - c. Writes
 * v->outlier (1 for the points beyond the limit of the best P), *inliers,
 * *iterations (samples drawn). Returns DLTCAL_OK; the solver's status
 * if no sample at all could be solved (all points coplanar, say); or
 * DLTCAL_ETOOFEW if none gave a P with k or more inliers. */
int dltcal__ransac(dltcal_lens_view *v, const double c[3],
                   const dltcal__ransac_setup *setup, uint64_t *rng,
                   dltcal_projection *P, size_t *inliers, int *iterations);

#endif
