/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* calibrate_lens.c: one camera, a lens model, several views, outliers
 * (dltcal_calibrate_lens; see dltcal.h). */
#include "dltcal.h"
#include "bundle.h"
#include "dlt.h"
#include "linalg.h"
#include "ransac.h"
#include "lens_calibration.h"
#include "portable.h"

static void set_pose(dltcal_lens_view *v, const dltcal_camera *cam)
{
    if (v->fix_pose)
        return;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            v->pose.R[i][j] = cam->R[i][j];
        v->pose.t[i] = cam->t[i];
    }
}

/* The judgement dltcal_estimate makes, on the whole view, before RANSAC
 * looks at samples of it: a view whose DLT passes the spectrum test but
 * puts most of its points behind the camera is mirrored, whatever a
 * 6-point sample says. Its other failures are judged on RANSAC's
 * consensus instead (dltcal__consensus_judgement), since a few gross
 * outliers can cause them, or hide them. */
static int whole_view_judgement(const dltcal_lens_view *v)
{
    dltcal__dlt dlt;
    dltcal_report rep;
    const int st = dltcal__dlt_run(v->n, v->world, v->image, &dlt, &rep, 0);
    if (st == DLTCAL_EMIRRORED && 2 * rep.n_behind > v->n)
        return DLTCAL_EMIRRORED;
    return DLTCAL_OK;
}

/* The whole-view judgement of a degenerate target (coplanar, too few
 * distinct points, a degenerate spectrum), made on RANSAC's consensus less
 * the 6 points of its sample: those are fitted whatever they are, so one
 * stray point off a plane, drawn into the sample, would make the plane's
 * consensus look three-dimensional. With fewer than 6 distinct points left
 * the whole consensus is judged. */
static int judge_consensus(dltcal_lens_view *v, const size_t sample[6])
{
    for (int j = 0; j < 6; j++)
        v->outlier[sample[j]] = 1;
    int st = dltcal__consensus_judgement(v->n, v->world, v->image, v->outlier);
    for (int j = 0; j < 6; j++)
        v->outlier[sample[j]] = 0;
    if (st == DLTCAL_ETOOFEW)
        st = dltcal__consensus_judgement(v->n, v->world, v->image, v->outlier);
    return st;
}

/* Too few points kept: fewer than half the view is DLTCAL_EOUTLIERS. */
static int too_few_kept(size_t kept, size_t n)
{
    if (2 * kept < n)
        return DLTCAL_EOUTLIERS;
    return kept < 6 ? DLTCAL_ETOOFEW : DLTCAL_OK;
}

/* The robust start of one view: RANSAC, then the pinhole refined on its
 * inliers, the inliers taken again under the refined pinhole, and refined
 * once more if they changed. */
static int robust_start(dltcal_lens_view *v, const dltcal_lens_options *o,
                        uint64_t *rng, dltcal_camera *cam, int *samples,
                        int *iterations)
{
    size_t sample[6];
    const dltcal__ransac_setup rs = {o->ransac_px, o->confidence,
                                     o->ransac_max_iterations, 6,
                                     dltcal__minimal_dlt, sample};
    size_t inliers;
    dltcal_projection P;
    const int whole = whole_view_judgement(v);
    int st = dltcal__bundle_load(v); /* the centre */
    if (st == DLTCAL_OK)
        st = dltcal__ransac(v, v->work_.c, &rs, rng, &P, &inliers, samples);
    if (st == DLTCAL_OK)
        st = too_few_kept(inliers, v->n);
    if (st == DLTCAL_OK)
        st = judge_consensus(v, sample);
    /* A degenerate target beats the whole view's cheirality: the DLT of a
     * plane or a line with stray points off it is meaningless. */
    if (whole != DLTCAL_OK && st != DLTCAL_ECOPLANAR && st != DLTCAL_EDEGENERATE)
        st = whole;
    if (st == DLTCAL_OK)
        st = dltcal_decompose(&P, cam, 0);
    if (st != DLTCAL_OK)
        return st;
    /* RANSAC's translation is about the centre. */
    double rc[3];
    dltcal__mat3_vec((const double(*)[3])cam->R, v->work_.c, rc);
    for (int i = 0; i < 3; i++)
        cam->t[i] -= rc[i];
    set_pose(v, cam);
    double p[DLTCAL_NPARAMS] = {cam->fx, cam->fy, cam->cx, cam->cy};
    p[DLTCAL_PARAM_SKEW] = o->free_skew ? cam->skew : 0;
    const dltcal__bundle_setup setup = {
        DLTCAL_LENS_PINHOLE,
        dltcal__param_bits(dltcal_lensmodel_nparams(DLTCAL_LENS_PINHOLE), o->free_skew),
        o->max_iterations, 0, 0, 0, 0, 0};
    dltcal__bundle_info info;
    for (int round = 0; round < 2; round++) {
        if ((st = dltcal__bundle_load(v)) != DLTCAL_OK ||
            (st = dltcal__bundle(1, v, &setup, p, &info)) != DLTCAL_OK)
            return st;
        *iterations += info.iterations;
        size_t kept;
        if (dltcal__bundle_classify(v, DLTCAL_LENS_PINHOLE, p, o->ransac_px,
                                    &kept) == 0)
            break;
        if ((st = too_few_kept(kept, v->n)) != DLTCAL_OK)
            return st;
    }
    cam->fx = p[DLTCAL_PARAM_FX];
    cam->fy = p[DLTCAL_PARAM_FY];
    cam->cx = p[DLTCAL_PARAM_CX];
    cam->cy = p[DLTCAL_PARAM_CY];
    return DLTCAL_OK;
}

/* The start of one view: its pinhole camera and pose; the camera's
 * intrinsics, weighted by the view's points, added to acc (fx fy cx cy
 * and the skew at their indices, the weight at DLTCAL_NPARAMS). */
static int view_start(dltcal_lens_view *v, const dltcal_lens_options *o,
                      uint64_t *rng, dltcal_lens_report *rep, double *acc)
{
    dltcal_camera cam;
    int st = dltcal__lens_check_view(v, o, 6);
    if (st != DLTCAL_OK)
        return st;
    if (o->reject_outliers) {
        int samples = 0;
        st = robust_start(v, o, rng, &cam, &samples, &rep->iterations);
        rep->ransac_iterations += samples;
    } else {
        dltcal__dlt dlt;
        st = dltcal__dlt_run(v->n, v->world, v->image, &dlt, 0, 0);
        if (st == DLTCAL_OK)
            st = dltcal__camera_of(&dlt.nm, dlt.pn, &cam);
        if (st == DLTCAL_OK)
            set_pose(v, &cam);
    }
    if (st == DLTCAL_OK)
        st = dltcal__bundle_load(v);
    if (st != DLTCAL_OK)
        return st;
    const double w = (double)v->n;
    acc[DLTCAL_PARAM_FX] += w * cam.fx;
    acc[DLTCAL_PARAM_FY] += w * cam.fy;
    acc[DLTCAL_PARAM_CX] += w * cam.cx;
    acc[DLTCAL_PARAM_CY] += w * cam.cy;
    acc[DLTCAL_PARAM_SKEW] += o->free_skew ? w * cam.skew : 0;
    acc[DLTCAL_NPARAMS] += w;
    return DLTCAL_OK;
}

/* The intrinsics' start: the caller's, or the views' weighted mean. */
static int mean_start(size_t nviews, dltcal_lens_view *views,
                      const dltcal_lens_options *o, const double *acc,
                      int first_bad, double *p)
{
    (void)nviews;
    (void)views;
    const double weight = acc[DLTCAL_NPARAMS];
    if (weight == 0)
        return first_bad != DLTCAL_OK ? first_bad : DLTCAL_ETOOFEW;
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        p[k] = o->start ? o->start->p[k] : acc[k] / weight;
    return DLTCAL_OK;
}

int dltcal_calibrate_lens(size_t nviews, dltcal_lens_view *views,
                          const dltcal_lens_options *opt, dltcal_lens *lens,
                          dltcal_lens_report *report)
{
    return dltcal__lens_calibrate(nviews, views, opt, view_start, mean_start,
                                  lens, report);
}
