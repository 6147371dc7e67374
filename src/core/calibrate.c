/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* calibrate.c: DLT, decomposition, refinement (dltcal_calibrate). */
#include "dltcal.h"
#include "bundle.h"
#include "dlt.h"
#include "portable.h"

static int camera_finite(const dltcal_camera *c)
{
    double s = c->fx + c->fy + c->skew + c->cx + c->cy;
    for (int i = 0; i < 3; i++)
        s += c->R[i][0] + c->R[i][1] + c->R[i][2] + c->t[i];
    return dltcal__isfinite(s);
}

/* *out = *c, by its fields: no call to memcpy (the pinhole path of the
 * firmware links none; README, "Firmware"). */
static void copy_camera(const dltcal_camera *c, dltcal_camera *out)
{
    out->fx = c->fx;
    out->fy = c->fy;
    out->skew = c->skew;
    out->cx = c->cx;
    out->cy = c->cy;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            out->R[i][j] = c->R[i][j];
        out->t[i] = c->t[i];
    }
}

/* The pinhole refinement of view v (loaded with the start c): one view,
 * one camera, the lens refinement's machinery with the pinhole model. Its
 * frame holds the solver's (inlined under link-time optimization), not
 * the view's. The sigmas only for a report, and then by their own call: a
 * program that never asks a report does not link them. Without a report
 * no residual statistics either (a pass over the points when the
 * iterations end on a refused step). */
static DLTCAL__NOINLINE int refine_view(dltcal_lens_view *v, int free_skew,
                                        int max_iter, dltcal_camera *c,
                                        dltcal_report *report)
{
    dltcal_lens lens;
    dltcal_lens_from_camera(c, &lens, &v->pose);
    if (!free_skew)
        lens.p[DLTCAL_PARAM_SKEW] = 0;
    const dltcal__bundle_setup setup = {
        DLTCAL_LENS_PINHOLE,
        dltcal__param_bits(dltcal_lensmodel_nparams(DLTCAL_LENS_PINHOLE), free_skew),
        max_iter, 0, 0, 0, 0, !report};
    dltcal__bundle_info info;
    int st = dltcal__bundle_load(v);
    if (st == DLTCAL_OK)
        st = dltcal__bundle(1, v, &setup, lens.p, &info);
    if (st != DLTCAL_OK)
        return st;
    if (report)
        dltcal__bundle_sigmas(1, v, &setup, lens.p, &info);
    dltcal_camera_from_lens(&lens, &v->pose, c);
    if (report) {
        report->rms_px = dltcal__sqrt(info.cost / (double)v->n);
        report->max_px = v->max_px;
        report->max_index = v->max_index;
        report->n_behind = info.n_behind;
        report->sigma_fx = info.sigma[DLTCAL_PARAM_FX];
        report->sigma_fy = info.sigma[DLTCAL_PARAM_FY];
        report->sigma_skew = info.sigma[DLTCAL_PARAM_SKEW];
        report->sigma_cx = info.sigma[DLTCAL_PARAM_CX];
        report->sigma_cy = info.sigma[DLTCAL_PARAM_CY];
        report->iterations = info.iterations;
        report->refined = info.cost < info.cost_start;
    }
    return info.n_behind > 0 ? DLTCAL_EMIRRORED : DLTCAL_OK;
}

/* The view of the points, in a frame of its own. */
static DLTCAL__NOINLINE int refine(size_t n, const dltcal_point3 *world,
                                   const dltcal_point2 *image, int free_skew,
                                   int max_iter, dltcal_camera *c,
                                   dltcal_report *report)
{
    dltcal_lens_view v = {0};
    v.n = n;
    v.world = world;
    v.image = image;
    return refine_view(&v, free_skew, max_iter, c, report);
}

int dltcal_calibrate(size_t n, const dltcal_point3 *world,
                     const dltcal_point2 *image, const dltcal_options *opt,
                     dltcal_camera *cam, dltcal_report *report)
{
    if (report) {
        dltcal_report zero = {0};
        *report = zero;
    }
    dltcal_options o = {0};
    if (opt)
        o = *opt;
    if (!world || !image || !cam || o.max_iterations < 0)
        return DLTCAL_EINVAL;
    int max_iter = o.max_iterations ? o.max_iterations : DLTCAL_MAX_ITER;

    dltcal__dlt dlt;
    int st = dltcal__dlt_run(n, world, image, &dlt, report, o.no_refine);
    if (st != DLTCAL_OK)
        return st;
    dltcal_camera c;
    st = dltcal__camera_of(&dlt.nm, dlt.pn, &c);
    if (st != DLTCAL_OK)
        return st;
    if (!o.no_refine) {
        if (!dltcal__world_in_range(n, world))
            return DLTCAL_EINVAL; /* beyond 1e+-140: see bundle.h */
        st = refine(n, world, image, o.free_skew, max_iter, &c, report);
        if (st != DLTCAL_OK)
            return st;
    }
    if (!camera_finite(&c))
        return DLTCAL_ENONFINITE;
    copy_camera(&c, cam);
    return DLTCAL_OK;
}
