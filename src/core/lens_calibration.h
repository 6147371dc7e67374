/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* lens_calibration.h: what dltcal_calibrate_lens (3D targets) and
 * dltcal_calibrate_planar (boards) share: the checks, the bookkeeping of
 * failed views, and the common end (refinement, the outlier cut, the
 * report). Internal header; never installed. */
#ifndef DLTCAL_LENS_CALIBRATION_H
#define DLTCAL_LENS_CALIBRATION_H

#include <stdint.h>
#include "dltcal.h"

/* What a calibration method brings to the frame below.
 * A dltcal__view_start starts view v: its pose, or what the method needs
 * for it, and whatever the method keeps in acc[DLTCAL_NPARAMS + 1]
 * (zeroed before the first view), with the RANSAC generator rng and the
 * report's counts. Returns the view's status (a failure leaves the view
 * out when o->skip_bad_views allows).
 * A dltcal__intrinsics_start finds p[DLTCAL_NPARAMS] (out), the
 * intrinsics' start, from the views that passed and acc; first_bad is the
 * first view's failure (DLTCAL_OK if none). Returns a status. */
typedef int (*dltcal__view_start)(dltcal_lens_view *v,
                                  const dltcal_lens_options *o, uint64_t *rng,
                                  dltcal_lens_report *rep, double *acc);
typedef int (*dltcal__intrinsics_start)(size_t nviews, dltcal_lens_view *views,
                                        const dltcal_lens_options *o,
                                        const double *acc, int first_bad,
                                        double *p);

/* Check the arguments, fill in the options' defaults (o, out: zeroed
 * first), and clear every view's outputs. Returns DLTCAL_OK or
 * DLTCAL_EINVAL. */
int dltcal__lens_begin(size_t nviews, dltcal_lens_view *views,
                       const dltcal_lens_options *opt, dltcal_lens *lens,
                       dltcal_lens_options *o);

/* Record view j's failure st (its status, the report's bad_view for the
 * first). Returns 1 if the call must fail with st (no skip_bad_views, or
 * an invalid argument), 0 if the view is just left out. */
int dltcal__lens_failed(dltcal_lens_view *v, size_t j, int st,
                        const dltcal_lens_options *o, int *first_bad,
                        dltcal_lens_report *rep);

/* From the start p[DLTCAL_NPARAMS] and the views' loaded poses: the
 * refinement, the cut (with o->reject_outliers), the report, and lens on
 * success. */
int dltcal__lens_solve(size_t nviews, dltcal_lens_view *views,
                       const dltcal_lens_options *o, double *p,
                       dltcal_lens *lens, dltcal_lens_report *rep);

/* The frame of dltcal_calibrate_lens and dltcal_calibrate_planar: the
 * arguments checked and the options' defaults filled in, every view's
 * outputs cleared, each view started by view (a failure recorded in its
 * status and the report's bad_view), the intrinsics by intrinsics, then
 * dltcal__lens_solve; *report (may be NULL) filled. Inline: each entry
 * point has its own copy, with its own two functions called directly
 * (through pointers, the firmware's lens program grew by 584 bytes). */
static inline int dltcal__lens_calibrate(size_t nviews, dltcal_lens_view *views,
                                         const dltcal_lens_options *opt,
                                         dltcal__view_start view,
                                         dltcal__intrinsics_start intrinsics,
                                         dltcal_lens *lens,
                                         dltcal_lens_report *report)
{
    dltcal_lens_report rep = {0};
    dltcal_lens_options o;
    int st = dltcal__lens_begin(nviews, views, opt, lens, &o);
    uint64_t rng = o.seed;
    double acc[DLTCAL_NPARAMS + 1] = {0}, p[DLTCAL_NPARAMS] = {0};
    int first_bad = DLTCAL_OK;
    for (size_t j = 0; st == DLTCAL_OK && j < nviews; j++) {
        const int vs = view(&views[j], &o, &rng, &rep, acc);
        if (vs != DLTCAL_OK &&
            dltcal__lens_failed(&views[j], j, vs, &o, &first_bad, &rep))
            st = vs;
    }
    if (st == DLTCAL_OK)
        st = intrinsics(nviews, views, &o, acc, first_bad, p);
    if (st == DLTCAL_OK)
        st = dltcal__lens_solve(nviews, views, &o, p, lens, &rep);
    if (report)
        *report = rep;
    return st;
}

/* A view's own checks: its arrays (and the outlier array when outliers
 * are rejected), at least `least` points, all finite. */
int dltcal__lens_check_view(const dltcal_lens_view *v,
                            const dltcal_lens_options *o, size_t least);


#endif
