/* ransac.h: RANSAC over minimal 6-point DLT samples, for one view.
 * Internal header; never installed. */
#ifndef DLTCAL_RANSAC_H
#define DLTCAL_RANSAC_H

#include <stdint.h>
#include "dltcal.h"

typedef struct {
    double limit_px;    /* inlier threshold */
    double confidence;  /* of having drawn one all-inlier sample */
    int max_iter;       /* samples at most */
} dltcal__ransac_setup;

/* Find the pinhole camera with the most support among the points of view v
 * (MSAC: each point costs min(e^2, limit^2)), drawing samples with the
 * generator state *rng. The world is taken about centre c, so cam's
 * translation is that of x_cam = R (X - c) + t. Writes v->outlier (1 for
 * the points beyond the limit of the best camera), *inliers, *iterations
 * (samples drawn). Returns DLTCAL_OK, or DLTCAL_ETOOFEW if no sample gave
 * a camera with 6 or more inliers. */
int dltcal__ransac(dltcal_lens_view *v, const double c[3],
                   const dltcal__ransac_setup *setup, uint64_t *rng,
                   dltcal_camera *cam, size_t *inliers, int *iterations);

#endif
