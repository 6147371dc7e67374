/* calibrate.c: DLT, decomposition, refinement. */
#include "dltcal.h"
#include "dlt.h"
#include "refine.h"
#include "portable.h"

static int camera_finite(const dltcal_camera *c)
{
    double s = c->fx + c->fy + c->skew + c->cx + c->cy;
    for (int i = 0; i < 3; i++)
        s += c->R[i][0] + c->R[i][1] + c->R[i][2] + c->t[i];
    return dltcal__isfinite(s);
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
        dltcal__refine_info info;
        st = dltcal__refine(n, world, image, dlt.nm.wc, o.free_skew, max_iter,
                            &c, &info);
        if (st != DLTCAL_OK)
            return st;
        if (report) {
            report->rms_px = dltcal__sqrt(info.cost / (double)n);
            report->max_px = dltcal__sqrt(info.res.max_sq);
            report->max_index = info.res.max_index;
            report->n_behind = info.res.n_behind;
            report->sigma_fx = info.sigma[0];
            report->sigma_fy = info.sigma[1];
            report->sigma_skew = info.sigma[2];
            report->sigma_cx = info.sigma[3];
            report->sigma_cy = info.sigma[4];
            report->iterations = info.iterations;
            report->refined = info.cost < info.cost_start;
        }
        if (info.res.n_behind > 0)
            return DLTCAL_EMIRRORED;
    }
    if (!camera_finite(&c))
        return DLTCAL_ENONFINITE;
    *cam = c;
    return DLTCAL_OK;
}
