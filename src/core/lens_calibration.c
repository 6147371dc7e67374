/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* lens_calibration.c: what dltcal_calibrate_lens and dltcal_calibrate_planar
 * share (see lens_calibration.h): the checks of the arguments and of each
 * view, and the common end: the refinement, the outlier cut, the report. */
#include <float.h>
#include "dltcal.h"
#include "bundle.h"
#include "dlt.h"
#include "lens_calibration.h"
#include "portable.h"

#define MAX_CUT_ROUNDS 10
/* The cut never goes below this: noise-free data keep all their points. */
#define CUT_FLOOR_PX 1e-6

/* The caller's start is a camera: all its parameters finite (the starts
 * copy all of them), fx and fy above 0 (the refinement divides by them). */
static int start_ok(const dltcal_lens *start)
{
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        if (!dltcal__isfinite(start->p[k]))
            return 0;
    return start->p[DLTCAL_PARAM_FX] > 0 && start->p[DLTCAL_PARAM_FY] > 0;
}

/* The options with their defaults filled in, or -1 if one is invalid. */
static int resolve(const dltcal_lens_options *opt, dltcal_lens_options *o)
{
    dltcal_lens_options zero = {0};
    *o = opt ? *opt : zero;
    if (dltcal_lensmodel_nparams(o->lensmodel) < 0 || o->max_iterations < 0 ||
        o->ransac_max_iterations < 0 || !(o->ransac_px >= 0) ||
        !(o->ransac_px < dltcal__inf()) || !(o->confidence >= 0) ||
        !(o->confidence < 1) || !(o->k_sigma >= 0) ||
        !(o->k_sigma < dltcal__inf()) || (o->fixed >> DLTCAL_NPARAMS) != 0 ||
        (o->start && !start_ok(o->start)))
        return -1;
    if (!o->max_iterations)
        o->max_iterations = DLTCAL_MAX_ITER;
    if (o->ransac_px == 0)
        o->ransac_px = 8;
    if (o->confidence == 0)
        o->confidence = 0.999;
    if (!o->ransac_max_iterations)
        o->ransac_max_iterations = 2000;
    if (o->k_sigma == 0)
        o->k_sigma = 5;
    return 0;
}

static void clear_outputs(dltcal_lens_view *v)
{
    v->status = DLTCAL_OK;
    v->n_used = 0;
    v->rms_px = v->max_px = 0;
    v->max_index = 0;
    for (int k = 0; k < 3; k++)
        v->sigma_r[k] = v->sigma_t[k] = 0;
    if (v->outlier)
        for (size_t i = 0; i < v->n; i++)
            v->outlier[i] = 0;
}

/* The views still calibrated. */
static size_t views_left(size_t nviews, const dltcal_lens_view *views)
{
    size_t k = 0;
    for (size_t j = 0; j < nviews; j++)
        k += views[j].status == DLTCAL_OK;
    return k;
}

/* The cut: readmit (grow) or reject points by their error under the lens
 * model, and refine again, until the sets stop changing. */
static int cut(size_t nviews, dltcal_lens_view *views,
               const dltcal_lens_options *o, dltcal__bundle_setup *setup,
               double *p, dltcal__bundle_info *info, dltcal_lens_report *rep)
{
    for (int grow = 1; grow >= 0; grow--) {
        for (int round = 0; round < MAX_CUT_ROUNDS; round++) {
            double limit = o->k_sigma * info->sigma_px;
            if (!(limit > CUT_FLOOR_PX))
                limit = CUT_FLOOR_PX;
            if (grow && limit < o->ransac_px)
                limit = o->ransac_px;
            size_t changed = 0;
            for (size_t j = 0; j < nviews; j++) {
                size_t kept;
                if (views[j].status != DLTCAL_OK)
                    continue;
                changed += dltcal__bundle_classify(&views[j], o->lensmodel, p,
                                                   limit, &kept);
                if (kept < 6 || 2 * kept < views[j].n) {
                    const int why = 2 * kept < views[j].n ? DLTCAL_EOUTLIERS
                                                          : DLTCAL_ETOOFEW;
                    if (!o->skip_bad_views || views_left(nviews, views) < 2) {
                        rep->bad_view = j;
                        return why;
                    }
                    views[j].status = why; /* skipped: the others go on */
                    changed++;
                }
            }
            if (!changed)
                break;
            setup->round = rep->rounds + 1;
            int st = dltcal__bundle(nviews, views, setup, p, info);
            if (st != DLTCAL_OK)
                return st;
            rep->iterations += info->iterations;
            rep->rounds++;
        }
    }
    return DLTCAL_OK;
}

static void fill_report(size_t nviews, const dltcal_lens_view *views,
                        const dltcal__bundle_info *info, double cost_start,
                        dltcal_lens_report *rep)
{
    rep->n = info->n;
    rep->n_params = info->n_params;
    rep->rms_px = info->n ? dltcal__sqrt(info->cost / (double)info->n) : 0;
    rep->rms_start_px = info->n ? dltcal__sqrt(cost_start / (double)info->n) : 0;
    rep->sigma_px = info->sigma_px;
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        rep->sigma[k] = info->sigma[k];
    for (size_t j = 0; j < nviews; j++) {
        const dltcal_lens_view *v = &views[j];
        if (v->status != DLTCAL_OK)
            continue;
        rep->views_used++;
        rep->n_outliers += v->n - v->n_used;
        if (v->max_px > rep->max_px || rep->views_used == 1) {
            rep->max_px = v->max_px;
            rep->max_view = j;
            rep->max_index = v->max_index;
        }
    }
}

int dltcal__lens_check_view(const dltcal_lens_view *v,
                            const dltcal_lens_options *o, size_t least)
{
    if (v->n < least)
        return DLTCAL_ETOOFEW; /* an empty view may have NULL arrays */
    if (!v->world || !v->image || (o->reject_outliers && !v->outlier))
        return DLTCAL_EINVAL;
    if (dltcal__find_nonfinite(v->n, v->world, v->image) < v->n)
        return DLTCAL_ENONFINITE;
    if (!dltcal__world_in_range(v->n, v->world))
        return DLTCAL_EINVAL; /* beyond 1e+-140 */
    /* The cost squares the weights: one whose square underflows (below
     * about 1e-154) would weigh nothing, and all of them 0 would give a
     * perfect-looking fit of nothing. */
    size_t weighed = 0;
    for (size_t i = 0; v->weight && i < v->n; i++) {
        const double w = v->weight[i];
        if (!(w >= 0 && w < dltcal__inf()) || (w > 0 && !(w * w >= DBL_MIN)))
            return DLTCAL_EINVAL;
        weighed += w > 0;
    }
    return v->weight && weighed < least ? DLTCAL_ETOOFEW : DLTCAL_OK;
}

int dltcal__lens_begin(size_t nviews, dltcal_lens_view *views,
                       const dltcal_lens_options *opt, dltcal_lens *lens,
                       dltcal_lens_options *o)
{
    const dltcal_lens_options zero = {0};
    *o = zero;
    if (!views || !lens || nviews == 0 || resolve(opt, o) != 0)
        return DLTCAL_EINVAL;
    for (size_t j = 0; j < nviews; j++)
        clear_outputs(&views[j]);
    return DLTCAL_OK;
}

int dltcal__lens_failed(dltcal_lens_view *v, size_t j, int st,
                        const dltcal_lens_options *o, int *first_bad,
                        dltcal_lens_report *rep)
{
    v->status = st;
    if (*first_bad == DLTCAL_OK) {
        *first_bad = st;
        rep->bad_view = j;
    }
    return !o->skip_bad_views || st == DLTCAL_EINVAL;
}

int dltcal__lens_solve(size_t nviews, dltcal_lens_view *views,
                       const dltcal_lens_options *o, double *p,
                       dltcal_lens *lens, dltcal_lens_report *rep)
{
    const int np = dltcal_lensmodel_nparams(o->lensmodel);
    const unsigned free = dltcal__param_bits(np, o->free_skew) & ~o->fixed;
    /* The sigmas once, at the end: the cut's rounds do not need them. */
    dltcal__bundle_setup setup = {o->lensmodel, free, o->max_iterations,
                                  o->progress, o->progress_ctx, 1, 0, 0};
    dltcal__bundle_info info;
    int st = dltcal__bundle(nviews, views, &setup, p, &info);
    const double cost_start = info.cost_start;
    rep->rounds = 1;
    rep->iterations += info.iterations;
    if (st == DLTCAL_OK && o->reject_outliers)
        st = cut(nviews, views, o, &setup, p, &info, rep);
    if (st != DLTCAL_OK)
        return st;
    dltcal__bundle_sigmas(nviews, views, &setup, p, &info);
    fill_report(nviews, views, &info, cost_start, rep);
    double s = 0;
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        s += p[k];
    if (!dltcal__isfinite(s))
        return DLTCAL_ENONFINITE;
    if (info.n_behind > 0)
        return DLTCAL_EMIRRORED;
    lens->lensmodel = o->lensmodel;
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        lens->p[k] = p[k];
    return DLTCAL_OK;
}
