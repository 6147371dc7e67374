/* refine.h: Levenberg-Marquardt refinement of a pinhole camera.
 * Internal header; never installed. */
#ifndef DLTCAL_REFINE_H
#define DLTCAL_REFINE_H

#include "dltcal.h"
#include "dlt.h"

/* The parameters, in this order: fx fy cx cy w0 w1 w2 t0 t1 t2 [skew].
 * w is a rotation increment (left-multiplied), t the translation in the
 * world frame centred on `centre`. */
#define DLTCAL__NP_MAX 11

typedef struct {
    double cost_start;  /* sum of squared residuals at the start (px^2) */
    double cost;        /* ... at the end */
    int iterations;
    dltcal__residuals res; /* of the returned camera */
    double sigma[5];    /* fx fy skew cx cy, 1-sigma (px); skew 0 if held */
} dltcal__refine_info;

/* Refine cam (in: the start; out: the result) by minimizing the
 * reprojection error of the n points. centre: a point near the scene (the
 * normalization centroid), about which the arithmetic is done so that far
 * coordinates do not cancel. The returned cost is never above the start's.
 * Returns DLTCAL_OK or DLTCAL_ENONFINITE. */
int dltcal__refine(size_t n, const dltcal_point3 *world,
                   const dltcal_point2 *image, const double centre[3],
                   int free_skew, int max_iter, dltcal_camera *cam,
                   dltcal__refine_info *info);

#endif
