/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* polish.c: the reduction's null vector made as good as the 12x12 path's
 * on thin scatters, by inverse iteration on the Cholesky root of N (see
 * dlt.h). */
#include <float.h>
#include "dlt.h"
#include "portable.h"

/* Steps of inverse iteration: each divides the error of the direction by
 * at least lambda11 / lambda12, which the verdict wants >= 16. */
#define POLISH_STEPS 2

/* x = (R^T R)^-1 p for the upper triangular R (row-major), with d[12]
 * its diagonal; 0 when R has a zero on it. */
static int solve_root(const double r[144], const double d[12], const double p[12],
                      double x[12])
{
    double y[12];
    for (int i = 0; i < 12; i++) { /* R^T y = p */
        double s = p[i];
        for (int k = 0; k < i; k++)
            s -= r[k * 12 + i] * y[k];
        if (!(d[i] > 0))
            return 0;
        y[i] = s / d[i];
    }
    for (int i = 11; i >= 0; i--) { /* R x = y */
        double s = y[i];
        for (int k = i + 1; k < 12; k++)
            s -= r[i * 12 + k] * x[k];
        x[i] = s / d[i];
    }
    return 1;
}

/* R's diagonal into d. Noise-free data make N singular to rounding, and
 * the semidefinite factorization then leaves a zero last pivot (6 points
 * at random: 7 of 16 scenes): a pivot of rounding size (eps times the
 * largest) in its place is R^T R = N + delta e12 e12^T with delta about
 * eps^2 |N|, whose smallest eigenvector is N's but for delta / lambda11,
 * and inverse iteration needs no more (as inverse4 in reduced.c). A zero
 * before the last pivot (two null directions) stays a zero. */
static void root_diagonal(const double r[144], double d[12])
{
    double big = 0;
    for (int i = 0; i < 12; i++) {
        d[i] = r[i * 12 + i];
        big = d[i] > big ? d[i] : big;
    }
    if (!(d[11] > 0))
        d[11] = DBL_EPSILON * big;
}

DLTCAL__NOINLINE int dltcal__null_polish(const dltcal__moments *m, double pn[12])
{
    double r[144], d[12], x[12];
    dltcal__dlt_root(m, r);
    root_diagonal(r, d);
    for (int step = 0; step < POLISH_STEPS; step++) {
        if (!solve_root(r, d, pn, x))
            return 0;
        double s = 0;
        for (int i = 0; i < 12; i++)
            s += x[i] * x[i];
        if (!(s > 0) || !dltcal__isfinite(s))
            return 0;
        s = 1 / dltcal__sqrt(s);
        for (int i = 0; i < 12; i++)
            pn[i] = x[i] * s;
    }
    return 1;
}
