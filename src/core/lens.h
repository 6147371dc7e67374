/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* lens.h: one point through a lens model (mrcal's OpenCV family), and
 * through it and the skew, inline so that the refinements' loops (bundle.c,
 * rig_schur.c) get it without a call.
 * Internal header; never installed. */
#ifndef DLTCAL_LENS_H
#define DLTCAL_LENS_H

#include "dltcal.h"
#include "portable.h"

/* Project the camera-frame point (X, Y, Z) with intrinsics in[np] (fx fy
 * cx cy, then the distortion in mrcal's order). q[2] (out): the pixel.
 * dp[6] (out, may be NULL): d(u, v) / d(X, Y, Z), row-major 2 x 3.
 * di[2 * np] (out, may be NULL): d(u, v) / d(intrinsics), row-major.
 * Z = 0 gives non-finite values. */
DLTCAL__INLINE void dltcal__lens_point(int np, const double *in, double X,
                                       double Y, double Z, double q[2],
                                       double *dp, double *di)
{
    /* The coefficients a model lacks are zero. */
    double k[8] = {0, 0, 0, 0, 0, 0, 0, 0}; /* k1 k2 p1 p2 k3 k4 k5 k6 */
    for (int i = 4; i < np; i++)
        k[i - 4] = in[i];
    const double fx = in[0], fy = in[1], cx = in[2], cy = in[3];
    const double k1 = k[0], k2 = k[1], p1 = k[2], p2 = k[3], k3 = k[4], k4 = k[5],
                 k5 = k[6], k6 = k[7];
    /* 1 / Z, or inf for Z = 0, without a division under a condition (one
     * the compiler could not if-convert: loops of this would not
     * vectorize). */
    const double iz = 1.0 / (Z != 0 ? Z : 1) + (Z != 0 ? 0 : dltcal__inf());
    const double x = X * iz, y = Y * iz;
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double num = 1 + k1 * r2 + k2 * r4 + k3 * r6;
    const double den = 1 + k4 * r2 + k5 * r4 + k6 * r6;
    const double rad = num / den;
    const double xd = x * rad + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double yd = y * rad + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    q[0] = fx * xd + cx;
    q[1] = fy * yd + cy;
    if (dp) {
        /* d rad / d r2, then d(xd, yd) / d(x, y), then the chain to
         * (X, Y, Z) through x = X/Z, y = Y/Z. */
        const double dnum = k1 + 2 * k2 * r2 + 3 * k3 * r4;
        const double dden = k4 + 2 * k5 * r2 + 3 * k6 * r4;
        const double drad = (dnum * den - num * dden) / (den * den);
        const double dxx = rad + 2 * x * x * drad + 2 * p1 * y + 6 * p2 * x;
        const double dxy = 2 * x * y * drad + 2 * p1 * x + 2 * p2 * y;
        const double dyx = 2 * x * y * drad + 2 * p1 * x + 2 * p2 * y;
        const double dyy = rad + 2 * y * y * drad + 6 * p1 * y + 2 * p2 * x;
        dp[0] = fx * dxx * iz;
        dp[1] = fx * dxy * iz;
        dp[2] = -fx * (dxx * x + dxy * y) * iz;
        dp[3] = fy * dyx * iz;
        dp[4] = fy * dyy * iz;
        dp[5] = -fy * (dyx * x + dyy * y) * iz;
    }
    if (di) {
        double *du = di, *dv = di + np;
        for (int j = 0; j < np; j++)
            du[j] = dv[j] = 0;
        du[0] = xd;
        du[2] = 1;
        dv[1] = yd;
        dv[3] = 1;
        if (np > 4) {
            const double a = x / den, b = y / den;
            du[4] = fx * a * r2;
            du[5] = fx * a * r4;
            du[6] = fx * 2 * x * y;
            du[7] = fx * (r2 + 2 * x * x);
            dv[4] = fy * b * r2;
            dv[5] = fy * b * r4;
            dv[6] = fy * (r2 + 2 * y * y);
            dv[7] = fy * 2 * x * y;
        }
        if (np > 8) {
            du[8] = fx * x * r6 / den;
            dv[8] = fy * y * r6 / den;
        }
        if (np > 9) {
            const double c = -rad / den; /* d rad / d k4 = -rad r2 / den */
            du[9] = fx * x * c * r2;
            du[10] = fx * x * c * r4;
            du[11] = fx * x * c * r6;
            dv[9] = fy * y * c * r2;
            dv[10] = fy * y * c * r4;
            dv[11] = fy * y * c * r6;
        }
    }
}

/* The pixel q (out) of the camera-frame point xc through the intrinsics
 * p[DLTCAL_NPARAMS] of a lens model of np intrinsics, the skew included
 * (u = fx xd + skew yd + cx, dltcal_lens), and with jac its Jacobians:
 * dp (out) d(u, v) / d(xc), di (out) d(u, v) / d(p), every one of the 13
 * parameters (0 for those the model lacks). Without jac, dp and di are not
 * written. */
DLTCAL__INLINE void dltcal__lens_pixel(int np, const double *p,
                                       const double xc[3], int jac,
                                       double q[2], double dp[2][3],
                                       double di[2][DLTCAL_NPARAMS])
{
    double q0[2], dqdp[6], dqdi[2 * 12];
    dltcal__lens_point(np, p, xc[0], xc[1], xc[2], q0, jac ? dqdp : 0,
                       jac ? dqdi : 0);
    /* The skew acts on the distorted normalized y. */
    const double s = p[DLTCAL_PARAM_SKEW];
    const double fy = p[DLTCAL_PARAM_FY];
    /* 0 for fy = 0, without a division under a condition (lens.h). */
    const double fs = fy != 0 ? fy : 1, f1 = fy != 0;
    const double yd = (q0[1] - p[DLTCAL_PARAM_CY]) / fs * f1;
    q[0] = q0[0] + s * yd;
    q[1] = q0[1];
    if (!jac)
        return;
    const double sf = s / fs * f1;
    for (int k = 0; k < 3; k++) {
        dp[0][k] = dqdp[k] + sf * dqdp[3 + k];
        dp[1][k] = dqdp[3 + k];
    }
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        di[0][k] = di[1][k] = 0;
    for (int k = 0; k < np; k++) {
        di[0][k] = dqdi[k];
        di[1][k] = dqdi[np + k];
    }
    for (int k = 4; k < np; k++)
        di[0][k] += sf * di[1][k];
    di[0][DLTCAL_PARAM_SKEW] = yd;
}

#endif
