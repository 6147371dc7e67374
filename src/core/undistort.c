/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* undistort.c: a pixel's undistorted normalized ray through a lens model
 * (rig_geometry.h), shared by the triangulation's linear start and the
 * rig's start. */
#include "rig_geometry.h"
#include "lens.h"
#include "portable.h"

/* Newton steps allowed; a step below UNDISTORT_STOP of the point's size
 * ends them, and a last step above UNDISTORT_CONVERGED of it is a failure
 * (the iteration ran out, or oscillates above rounding). */
#define UNDISTORT_ITER 20
#define UNDISTORT_STOP 1e-16
#define UNDISTORT_CONVERGED 1e-9

/* Newton's method on the lens model, from the pinhole's answer. x is the
 * last iterate whatever the outcome (the triangulation's linear start
 * takes it as it is: its refinement goes through the lens model). A
 * Jacobian whose determinant is negative at the last step means an
 * iterate past the fold of the radial profile, where the model has no
 * inverse: a failure, though the steps go on as they always have. */
int dltcal__undistort(const dltcal_lens *L, const dltcal_point2 *q, dltcal_point2 *x)
{
    const double *p = L->p;
    const double yd = (q->v - p[DLTCAL_PARAM_CY]) / p[DLTCAL_PARAM_FY];
    const double xd = (q->u - p[DLTCAL_PARAM_CX] - p[DLTCAL_PARAM_SKEW] * yd) /
                      p[DLTCAL_PARAM_FX];
    double unit[DLTCAL_MAX_INTRINSICS] = {1, 1, 0, 0};
    const int np = dltcal_lensmodel_nparams(L->lensmodel);
    for (int i = 4; i < np; i++)
        unit[i] = p[i];
    double xy[2] = {xd, yd}, step = 0, size = 1;
    int ok = np <= 4;
    for (int it = 0; it < UNDISTORT_ITER && np > 4; it++) {
        double d[2], J[6];
        dltcal__lens_point(np, unit, xy[0], xy[1], 1, d, J, NULL);
        const double e0 = d[0] - xd, e1 = d[1] - yd;
        const double det = J[0] * J[4] - J[1] * J[3];
        if (!(det != 0) || !dltcal__isfinite(det)) {
            ok = 0;
            break;
        }
        const double s0 = (J[4] * e0 - J[1] * e1) / det, s1 = (J[0] * e1 - J[3] * e0) / det;
        xy[0] -= s0;
        xy[1] -= s1;
        step = dltcal__fabs(s0) + dltcal__fabs(s1);
        size = 1 + dltcal__fabs(xy[0]) + dltcal__fabs(xy[1]);
        ok = det > 0;
        if (step <= UNDISTORT_STOP * size)
            break;
    }
    x->u = xy[0];
    x->v = xy[1];
    return ok && step <= UNDISTORT_CONVERGED * size && dltcal__isfinite(xy[0]) &&
                   dltcal__isfinite(xy[1])
               ? DLTCAL_OK
               : DLTCAL_ENONFINITE;
}
