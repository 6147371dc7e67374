/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rotation.c: rotation matrices and Rodrigues vectors (mrcal's and
 * OpenCV's r: the axis times the angle), both ways: the public names of
 * the core's own conversions (linalg.c), which need no libm, so that
 * firmware builds link them as they are. */
#include "dltcal.h"
#include "linalg.h"

void dltcal_rodrigues_to_matrix(const double r[3], double R[3][3])
{
    dltcal__rotvec_to_matrix(r, R);
}

void dltcal_matrix_to_rodrigues(double R[3][3], double r[3])
{
    dltcal__matrix_to_rotvec((const double(*)[3])R, r);
}

int dltcal__pose_check(const dltcal_pose *p)
{
    double f = 0; /* x * 0 is 0 for finite x, NaN otherwise */
    for (int i = 0; i < 3; i++) {
        f += p->t[i] * 0;
        for (int j = 0; j < 3; j++)
            f += p->R[i][j] * 0;
    }
    if (f != 0)
        return DLTCAL_ENONFINITE;
    return dltcal__is_rotation((const double(*)[3])p->R) ? DLTCAL_OK : DLTCAL_EINVAL;
}

/* (On scalars: GCC 12's LTO, inlining this through the firmware's rig
 * program, took the array arguments of dltcal__det3 for regions of size
 * 0 and failed the build.) */
int dltcal__is_rotation(const double (*R)[3])
{
    const double a = R[0][0], b = R[0][1], c = R[0][2], d = R[1][0], f = R[1][1],
                 g = R[1][2], h = R[2][0], k = R[2][1], m = R[2][2];
    const double e[6] = {a * a + b * b + c * c - 1, d * d + f * f + g * g - 1,
                         h * h + k * k + m * m - 1, a * d + b * f + c * g,
                         a * h + b * k + c * m, d * h + f * k + g * m};
    double sum = 0;
    for (int i = 0; i < 6; i++)
        sum += (i < 3 ? 1 : 2) * e[i] * e[i]; /* R R^T - I, each entry squared */
    const double det = a * (f * m - g * k) - b * (d * m - g * h) + c * (d * k - f * h);
    return sum <= 1e-18 && det > 0;
}
