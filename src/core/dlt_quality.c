/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* dlt_quality.c: what the DLT's result is worth: residuals, cheirality and
 * the first-order sigmas of the intrinsics. */
#include "dlt.h"
#include "linalg.h"

int dltcal__camera_of(const dltcal__norm *nm, const double pn[12],
                      dltcal_camera *cam)
{
    dltcal_projection P;
    dltcal__denormalize(nm, pn, &P);
    return dltcal_decompose(&P, cam, NULL);
}

/* fx, fy, skew, cx, cy of the camera of pn. */
static int intrinsics_of(const dltcal__norm *nm, const double pn[12],
                         double out[5])
{
    dltcal_camera cam;
    int st = dltcal__camera_of(nm, pn, &cam);
    out[0] = cam.fx;
    out[1] = cam.fy;
    out[2] = cam.skew;
    out[3] = cam.cx;
    out[4] = cam.cy;
    return st;
}

/* The DLT minimizes |A p| over unit p; a pixel perturbation dq moves the
 * algebraic residuals by depth * dq, so to first order
 *   dp = N+ A^T W dq,  Cov(p) = sigma^2 N+ (A^T W^2 A) N+,
 * with W the depths, N+ the pseudo-inverse of N = A^T A on the complement
 * of p, and A^T W^2 A the moments weighted by depth^2 (wm). The sigmas of
 * the intrinsics follow through the gradient of the decomposition, taken
 * by central differences. */
static void dlt_sigmas(const dltcal__dlt *dlt, const double sv[12],
                       const double v[144], const dltcal__moments *wm,
                       double noise_var, double sigma[5])
{
    const double h = 1e-6;
    double grad[5][12], p[12], lo[5], hi[5];
    for (int k = 0; k < 5; k++)
        sigma[k] = dltcal__inf();
    for (int j = 0; j < 12; j++) {
        for (int k = 0; k < 12; k++)
            p[k] = dlt->pn[k];
        p[j] = dlt->pn[j] + h;
        if (intrinsics_of(&dlt->nm, p, hi) != DLTCAL_OK)
            return;
        p[j] = dlt->pn[j] - h;
        if (intrinsics_of(&dlt->nm, p, lo) != DLTCAL_OK)
            return;
        for (int k = 0; k < 5; k++)
            grad[k][j] = (hi[k] - lo[k]) / (2 * h);
    }
    for (int k = 0; k < 5; k++) {
        double y[12] = {0}, z[12];
        for (int i = 0; i < 11; i++) {
            const double lambda = sv[i] * sv[i];
            double c = 0;
            for (int j = 0; j < 12; j++)
                c += v[j * 12 + i] * grad[k][j];
            c /= lambda;
            for (int j = 0; j < 12; j++)
                y[j] += c * v[j * 12 + i];
        }
        dltcal__moments_apply(wm, y, z);
        double var = 0;
        for (int j = 0; j < 12; j++)
            var += y[j] * z[j];
        sigma[k] = dltcal__sqrt(noise_var * var);
    }
}

/* Not inlined, also under link-time optimization: its frame (the
 * sigmas' gradients and moments) stays out of solve_full's 12x12 one. */
DLTCAL__NOINLINE int dltcal__dlt_finish(size_t n, const dltcal_point3 *world,
                       const dltcal_point2 *image, const dltcal__dlt *dlt,
                       const double sv[12], const double v[144],
                       dltcal_report *report, int sigmas)
{
    dltcal__residuals res;
    dltcal__moments wm;
    int want = report && sigmas;
    dltcal__residuals_sum(n, world, image, &dlt->nm, dlt->pn, &res,
                          want ? &wm : NULL);
    if (report) {
        report->rms_px = dltcal__sqrt(res.sum_sq / (double)n);
        report->rms_dlt_px = report->rms_px;
        report->max_px = dltcal__sqrt(res.max_sq);
        report->max_index = res.max_index;
        report->n_behind = res.n_behind;
    }
    if (res.n_behind > 0)
        return DLTCAL_EMIRRORED;
    if (want) {
        /* Noise per normalized pixel coordinate: 11 degrees of freedom fit. */
        double var_px = res.sum_sq / (double)(2 * n - 11);
        double s[5];
        dlt_sigmas(dlt, sv, v, &wm, var_px * dlt->nm.is * dlt->nm.is, s);
        report->sigma_fx = s[0];
        report->sigma_fy = s[1];
        report->sigma_skew = s[2];
        report->sigma_cx = s[3];
        report->sigma_cy = s[4];
    }
    return DLTCAL_OK;
}
