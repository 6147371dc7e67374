/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* calibrate_planar.c: one camera from views of a flat board, Zhang's way
 * (dltcal_calibrate_planar; see dltcal.h). */
#include "dltcal.h"
#include "bundle.h"
#include "lens_calibration.h"
#include "planar.h"
#include "ransac.h"
#include "portable.h"

/* A view's homography, into v->work_.H: by RANSAC over 4-point samples
 * with outlier rejection (its mask then marks the outliers), else from all
 * points. */
static int homography_start(dltcal_lens_view *v, const dltcal_lens_options *o,
                            uint64_t *rng, int *samples)
{
    int st = dltcal__lens_check_view(v, o, 4);
    if (st != DLTCAL_OK)
        return st;
    for (size_t i = 0; i < v->n; i++)
        if (v->world[i].z != 0)
            return DLTCAL_EINVAL;
    if (!o->reject_outliers)
        return dltcal__homography(v->n, v->world, v->image, v->work_.H);
    const dltcal__ransac_setup rs = {o->ransac_px, o->confidence,
                                     o->ransac_max_iterations, 4,
                                     dltcal__minimal_homography, 0};
    dltcal_projection P;
    size_t inliers;
    if ((st = dltcal__bundle_load(v)) != DLTCAL_OK ||
        (st = dltcal__ransac(v, v->work_.c, &rs, rng, &P, &inliers, samples)) !=
            DLTCAL_OK)
        return st;
    if (2 * inliers < v->n)
        return DLTCAL_EOUTLIERS; /* less than half the board agrees */
    /* P acts on X - c: H = [p1 p2 p4 - cx p1 - cy p2]. */
    const double *c = v->work_.c;
    for (int i = 0; i < 3; i++) {
        v->work_.H[3 * i] = P.m[i][0];
        v->work_.H[3 * i + 1] = P.m[i][1];
        v->work_.H[3 * i + 2] = P.m[i][3] - c[0] * P.m[i][0] - c[1] * P.m[i][1];
    }
    return DLTCAL_OK;
}

/* A view's start for the common frame: its homography (the pose comes
 * once K is known). */
static int planar_start(dltcal_lens_view *v, const dltcal_lens_options *o,
                        uint64_t *rng, dltcal_lens_report *rep, double *acc)
{
    (void)acc;
    int samples = 0;
    const int st = homography_start(v, o, rng, &samples);
    rep->ransac_iterations += samples;
    return st;
}

/* The intrinsics' start: K by Zhang's closed form (or the caller's start),
 * the poses from the homographies, then k1 and k2 by the linear fit. */
static int zhang_start(size_t nviews, dltcal_lens_view *views,
                       const dltcal_lens_options *o, const double *acc,
                       int first_bad, double *p)
{
    (void)acc;
    (void)first_bad;
    double K[5];
    int st = DLTCAL_OK;
    if (o->start) {
        for (int k = 0; k < DLTCAL_NPARAMS; k++)
            p[k] = o->start->p[k];
        K[0] = p[DLTCAL_PARAM_FX];
        K[1] = p[DLTCAL_PARAM_FY];
        K[2] = p[DLTCAL_PARAM_SKEW];
        K[3] = p[DLTCAL_PARAM_CX];
        K[4] = p[DLTCAL_PARAM_CY];
    } else {
        st = dltcal__zhang(nviews, views, !o->free_skew, K);
        p[DLTCAL_PARAM_FX] = K[0];
        p[DLTCAL_PARAM_FY] = K[1];
        p[DLTCAL_PARAM_SKEW] = o->free_skew ? K[2] : 0;
        p[DLTCAL_PARAM_CX] = K[3];
        p[DLTCAL_PARAM_CY] = K[4];
    }
    for (size_t j = 0; st == DLTCAL_OK && j < nviews; j++) {
        dltcal_lens_view *v = &views[j];
        if (v->status != DLTCAL_OK)
            continue;
        if (!v->fix_pose)
            dltcal__pose_from_homography(v->work_.H, K, &v->pose);
        st = dltcal__bundle_load(v);
    }
    const unsigned radial = 1u << DLTCAL_PARAM_K1 | 1u << DLTCAL_PARAM_K2;
    if (st == DLTCAL_OK && !o->start &&
        dltcal_lensmodel_nparams(o->lensmodel) > 4 && (o->fixed & radial) == 0)
        dltcal__radial_start(nviews, views, K, &p[DLTCAL_PARAM_K1],
                             &p[DLTCAL_PARAM_K2]);
    return st;
}

int dltcal_calibrate_planar(size_t nviews, dltcal_lens_view *views,
                            const dltcal_lens_options *opt, dltcal_lens *lens,
                            dltcal_lens_report *report)
{
    return dltcal__lens_calibrate(nviews, views, opt, planar_start, zhang_start,
                                  lens, report);
}
