/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rotation.c: rotation matrices and Rodrigues vectors (mrcal's and
 * OpenCV's r: the axis times the angle), both ways. */
#include "dltcal.h"
#include "portable.h"

/* sin, cos and atan2 are libm's: a freestanding build (riscv64, no libc
 * headers) compiles these through GCC's builtins and links libm's only
 * when a program calls the conversions (the firmware programs do not). */
#if defined(__GNUC__) || defined(__clang__)
#define rot_sin(x) __builtin_sin(x)
#define rot_cos(x) __builtin_cos(x)
#define rot_atan2(y, x) __builtin_atan2(y, x)
#else
#include <math.h>
#define rot_sin(x) sin(x)
#define rot_cos(x) cos(x)
#define rot_atan2(y, x) atan2(y, x)
#endif

void dltcal_rodrigues_to_matrix(const double r[3], double R[3][3])
{
    double th = dltcal__sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    /* sin(th)/th and (1 - cos th)/th^2, by series near 0 */
    double a, b;
    if (th < 1e-4) {
        double t2 = th * th;
        a = 1 - t2 / 6;
        b = 0.5 - t2 / 24;
    } else {
        a = rot_sin(th) / th;
        b = (1 - rot_cos(th)) / (th * th);
    }
    const double x = r[0], y = r[1], z = r[2];
    R[0][0] = 1 - b * (y * y + z * z);
    R[0][1] = -a * z + b * x * y;
    R[0][2] = a * y + b * x * z;
    R[1][0] = a * z + b * x * y;
    R[1][1] = 1 - b * (x * x + z * z);
    R[1][2] = -a * x + b * y * z;
    R[2][0] = -a * y + b * x * z;
    R[2][1] = a * x + b * y * z;
    R[2][2] = 1 - b * (x * x + y * y);
}

void dltcal_matrix_to_rodrigues(double R[3][3], double r[3])
{
    double v[3] = {(R[2][1] - R[1][2]) / 2, (R[0][2] - R[2][0]) / 2,
                   (R[1][0] - R[0][1]) / 2}; /* sin(th) axis */
    double s = dltcal__sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    double c = (R[0][0] + R[1][1] + R[2][2] - 1) / 2;
    double th = rot_atan2(s, c);
    if (c > 0) { /* th < pi/2: the skew part is accurate */
        double k = s > 1e-300 ? th / s : 1.0;
        for (int i = 0; i < 3; i++)
            r[i] = k * v[i];
        return;
    }
    /* Near pi the skew part vanishes: take the axis from the symmetric
     * part, (R + R^T)/2 - c I = (1 - c) a a^T. */
    double B[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            B[i][j] = (R[i][j] + R[j][i]) / 2 - (i == j ? c : 0);
    int j = 0;
    for (int i = 1; i < 3; i++)
        if (B[i][i] > B[j][j])
            j = i;
    double a[3] = {B[0][j], B[1][j], B[2][j]};
    double na = dltcal__sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    double sign = a[0] * v[0] + a[1] * v[1] + a[2] * v[2] < 0 ? -1 : 1;
    for (int i = 0; i < 3; i++)
        r[i] = sign * th * a[i] / na;
}
