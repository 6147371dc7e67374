/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* calibrate_run.c: dltcal calibrate's views and their calibration: pooled
 * (--shared-intrinsics, or the planar method for a flat board), or each
 * image alone. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_calibrate.h"

int calibration_make(calibration *cal, const dltcal_views *views)
{
    const size_t nv = views->nviews;
    memset(cal, 0, sizeof *cal);
    cal->res = calloc(nv ? nv : 1, sizeof *cal->res);
    cal->lv = calloc(nv ? nv : 1, sizeof *cal->lv);
    cal->mask = calloc(nv ? nv : 1, sizeof *cal->mask);
    if (!cal->res || !cal->lv || !cal->mask) {
        cli_error("calibrate", "out of memory");
        return CLI_USAGE;
    }
    cal->nviews = nv;
    for (size_t i = 0; i < nv; i++) {
        const dltcal_view *v = &views->views[i];
        cal->mask[i] = calloc(v->n ? v->n : 1, 1);
        if (!cal->mask[i]) {
            cli_error("calibrate", "out of memory");
            return CLI_USAGE;
        }
        cal->lv[i].n = v->n;
        cal->lv[i].world = v->world;
        cal->lv[i].image = v->image;
        cal->lv[i].outlier = cal->mask[i];
        cal->lv[i].weight = v->weight;
    }
    return CLI_OK;
}

void calibration_free(calibration *cal)
{
    for (size_t i = 0; cal->mask && i < cal->nviews; i++)
        free(cal->mask[i]);
    free(cal->mask);
    free(cal->lv);
    free(cal->res);
    free(cal->ready); /* emptied by calibrate_write */
    memset(cal, 0, sizeof *cal);
}

/* The planar method applies: 2 or more images, every point on z = 0. */
static int on_board(const dltcal_views *views)
{
    if (views->nviews < 2)
        return 0;
    for (size_t j = 0; j < views->nviews; j++)
        for (size_t i = 0; i < views->views[j].n; i++)
            if (views->views[j].world[i].z != 0)
                return 0;
    return 1;
}

/* Progress of a shared refinement, on a terminal. */
static void show_progress(void *ctx, int round, int iteration, double rms)
{
    const size_t *nv = ctx;
    cli_progress_text("calibrate", "%zu images: refinement %d, step %d, RMS %.4f px", *nv,
                      round, iteration, rms);
}

/* The DLT of one image, kept as it is (--no-refine). */
static void dlt_only(const dltcal_view *v, const options *o, result *r)
{
    dltcal_options opt = {0};
    dltcal_camera cam;
    dltcal_report rep;
    opt.free_skew = o->skew;
    opt.no_refine = 1;
    r->status = dltcal_calibrate(v->n, v->world, v->image, &opt, &cam, &rep);
    if (r->status == DLTCAL_OK)
        r->status = dltcal_lens_from_camera(&cam, &r->lens, &r->lv.pose);
    r->lv.n_used = v->n;
    r->lv.rms_px = rep.rms_px;
    r->lv.max_px = rep.max_px;
    r->sigma[DLTCAL_PARAM_FX] = rep.sigma_fx;
    r->sigma[DLTCAL_PARAM_FY] = rep.sigma_fy;
    r->sigma[DLTCAL_PARAM_SKEW] = rep.sigma_skew;
    r->sigma[DLTCAL_PARAM_CX] = rep.sigma_cx;
    r->sigma[DLTCAL_PARAM_CY] = rep.sigma_cy;
    for (int j = 0; j < 3; j++)
        r->lv.sigma_r[j] = r->lv.sigma_t[j] = NAN; /* not computed for the DLT */
}

/* The library's options from the command line's. */
static dltcal_lens_options lens_options(const options *o)
{
    dltcal_lens_options opt = {0};
    opt.lensmodel = o->lensmodel;
    opt.free_skew = o->skew;
    opt.fixed = o->fixed;
    opt.reject_outliers = !o->keep_outliers;
    opt.ransac_px = o->ransac_px;
    opt.k_sigma = o->k_sigma;
    opt.seed = o->seed;
    return opt;
}

/* Every image a view of one camera: planar or shared. */
static void run_pooled(calibration *cal, const options *o, int planar)
{
    const size_t nv = cal->nviews;
    dltcal_lens_options opt = lens_options(o);
    dltcal_lens lens;
    dltcal_lens_report rep;
    opt.skip_bad_views = 1;
    opt.progress = show_progress;
    opt.progress_ctx = (void *)&cal->nviews;
    int st = planar ? dltcal_calibrate_planar(nv, cal->lv, &opt, &lens, &rep)
                    : dltcal_calibrate_lens(nv, cal->lv, &opt, &lens, &rep);
    cli_progress_end();
    for (size_t i = 0; i < nv; i++) {
        result *r = &cal->res[i];
        r->status = st == DLTCAL_OK ? cal->lv[i].status : st;
        r->lens = lens;
        r->lv = cal->lv[i];
        r->method = planar ? "planar" : "dlt";
        memcpy(r->sigma, rep.sigma, sizeof rep.sigma);
    }
    if (st != DLTCAL_OK) {
        cli_error("calibrate", "the %s calibration of %zu images failed: %s",
                  planar ? "planar" : "shared", nv, dltcal_strerror(st));
        cal->whole_failed = 1;
    }
}

/* What the threads of run_each share (read only, but their own result). */
typedef struct {
    calibration *cal;
    const options *o;
    const dltcal_views *views;
    dltcal_lens_options opt;
} each_job;

/* Image i alone: the core only, so that it may run on any thread. */
static void calibrate_one(void *ctx, size_t i)
{
    const each_job *job = ctx;
    calibration *cal = job->cal;
    result *r = &cal->res[i];
    r->method = "dlt";
    if (job->o->no_refine) {
        dlt_only(&job->views->views[i], job->o, r);
    } else {
        dltcal_lens_report rep;
        r->status = dltcal_calibrate_lens(1, &cal->lv[i], &job->opt, &r->lens, &rep);
        r->lv = cal->lv[i];
        memcpy(r->sigma, rep.sigma, sizeof rep.sigma);
    }
    /* its model written to its temporary file now, while the other
     * images are calibrated (said and put in place later, in order) */
    calibrate_prepare_model(job->o, job->views, cal, i);
}

/* Each image its own camera, --jobs at once. */
static void run_each(calibration *cal, const options *o, const dltcal_views *views)
{
    each_job job = {cal, o, views, lens_options(o)};
    cli_jobs_run(o->jobs, cal->nviews, 1, calibrate_one, &job, "calibrate", "images");
    cal->ready_done = cal->ready != NULL;
}

void calibration_run(calibration *cal, const options *o, const dltcal_views *views)
{
    const int planar = !o->no_refine && on_board(views);
    cal->pooled = o->shared || planar;
    if (cal->pooled)
        run_pooled(cal, o, planar);
    else
        run_each(cal, o, views);
}
