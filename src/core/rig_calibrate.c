/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_calibrate.c: dltcal_rig_calibrate, a rig calibrated in one call:
 * dltcal_rig_start, then dltcal_rig_refine in stages (see dltcal.h). The
 * arguments are checked whole first, so that a call that fails for them
 * writes nothing and a stage never fails for an argument the next one
 * needs; the staged refinement masks each camera's free bits for its
 * first stage and puts them back. */
#include "rig.h"
#include "portable.h"

/* The intrinsics the first stage frees (of those free): the focal lengths
 * and the principal point. */
#define CORE_BITS                                                              \
    (1u << DLTCAL_PARAM_FX | 1u << DLTCAL_PARAM_FY | 1u << DLTCAL_PARAM_CX |  \
     1u << DLTCAL_PARAM_CY)

/* Camera s's free intrinsics that its lens model has (the skew counts). */
static unsigned own_free(const dltcal_rig_camera_state *s)
{
    const int np = dltcal_lensmodel_nparams(s->lens.lensmodel);
    return s->free & (((1u << np) - 1) | 1u << DLTCAL_PARAM_SKEW);
}

/* The options valid (NULL: the defaults), a camera held, the workspace
 * large enough for the start and the widest refinement. Called after
 * dltcal__rig_check. */
static int check_more(const dltcal_rig *rig, const dltcal_rig_options *opt,
                      const void *work, size_t work_size)
{
    dltcal_rig_options o;
    if (dltcal__rig_options(opt, rig, &o) != 0)
        return DLTCAL_EINVAL;
    int held = 0;
    for (size_t k = 0; k < rig->ncams; k++)
        held |= rig->cams[k].fix_pose != 0;
    size_t nfree = dltcal__rig_nfree(rig);
    if (nfree < 6 * rig->ncams)
        nfree = 6 * rig->ncams; /* the start's */
    const size_t need = dltcal_rig_work_size(rig->ncams, nfree, rig->nobs);
    return held && work && need && work_size >= need ? DLTCAL_OK : DLTCAL_EINVAL;
}

/* The first stage's progress: the caller's callback with round 0. */
static void first_stage_progress(void *ctx, int round, int iteration, double rms_px)
{
    const dltcal_rig_options *user = ctx;
    (void)round;
    user->progress(user->progress_ctx, 0, iteration, rms_px);
}

/* One stage: dltcal_rig_refine with each camera's free bits and mask, the
 * cut as cut says, the caller's options otherwise; its rounds (a failed
 * refinement counts one) and steps added to *rounds, *iterations. */
static int stage(dltcal_rig *rig, const dltcal_rig_options *user, unsigned mask, int first,
                 void *work, size_t work_size, dltcal_rig_report *rep, int *rounds,
                 int *iterations)
{
    const dltcal_rig_options zero = {0};
    dltcal_rig_options o = user ? *user : zero;
    unsigned keep[DLTCAL_RIG_MAX_CAMERAS];
    if (first) {
        o.reject_outliers = 0;
        o.progress = user && user->progress ? first_stage_progress : 0;
        o.progress_ctx = (void *)user;
    }
    for (size_t k = 0; k < rig->ncams; k++) {
        keep[k] = rig->cams[k].free;
        rig->cams[k].free &= mask;
    }
    const int st = dltcal_rig_refine(rig, &o, work, work_size, rep);
    for (size_t k = 0; k < rig->ncams; k++)
        rig->cams[k].free = keep[k];
    *rounds += rep->rounds > 0 ? rep->rounds : 1;
    *iterations += rep->iterations;
    return st;
}

/* Whether some camera has an intrinsic free beyond the core ones. */
static int staged(const dltcal_rig *rig)
{
    for (size_t k = 0; k < rig->ncams; k++)
        if (own_free(&rig->cams[k]) & ~CORE_BITS)
            return 1;
    return 0;
}

static int calibrate(dltcal_rig *rig, const dltcal_rig_options *opt, void *work,
                     size_t work_size, dltcal_rig_report *rep)
{
    int st = dltcal__rig_check(rig, rep);
    if (st == DLTCAL_OK)
        st = check_more(rig, opt, work, work_size);
    if (st == DLTCAL_OK)
        st = dltcal_rig_start(rig, work, work_size, rep);
    if (st != DLTCAL_OK)
        return st; /* rep->rounds 0: no refinement ran */
    const double rms_start = rep->rms_px;
    int rounds = 0, iterations = 0;
    if (staged(rig))
        st = stage(rig, opt, CORE_BITS, 1, work, work_size, rep, &rounds, &iterations);
    if (st == DLTCAL_OK)
        st = stage(rig, opt, ~0u, 0, work, work_size, rep, &rounds, &iterations);
    rep->rounds = rounds;
    rep->iterations = iterations;
    rep->rms_start_px = rms_start;
    return st;
}

int dltcal_rig_calibrate(dltcal_rig *rig, const dltcal_rig_options *opt, void *work,
                         size_t work_size, dltcal_rig_report *report)
{
    dltcal_rig_report rep = {0};
    rep.ncomponents = 1;
    const int st = calibrate(rig, opt, work, work_size, &rep);
    if (report)
        *report = rep;
    return st;
}
