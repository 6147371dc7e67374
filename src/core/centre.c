/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* centre.c: the centre of a view's world points, robust to gross outliers
 * (see bundle.h). Two passes, no memory beyond a few dozen doubles. */
#include "bundle.h"
#include "portable.h"

/* The start is taken from the first START_POINTS points: their
 * coordinate-wise median, and the median distance r0 from it. */
#define START_POINTS 31
/* Points farther than CENTRE_REACH * r0 from the start are left out of the
 * centre (a gross outlier, X = 1e10 in a rig of metres, would otherwise
 * drag the centre, and with it the solver's conditioning, far from the
 * data). Any centre inside the data is as good: it only reparametrizes
 * the poses. */
#define CENTRE_REACH 1e3

static double median_of(double *a, int m)
{
    for (int i = 1; i < m; i++)
        for (int j = i; j > 0 && a[j - 1] > a[j]; j--) {
            const double t = a[j];
            a[j] = a[j - 1];
            a[j - 1] = t;
        }
    return a[m / 2];
}

/* The distance of d from 0 in its largest coordinate, max(|x|, |y|, |z|)
 * (the Chebyshev distance: within a factor sqrt(3) of the Euclidean one,
 * which is all the thresholds here need, and with no division or square
 * root: at 10^5 points the scaled Euclidean length was a fifth of
 * dltcal_calibrate's time). */
static double distance(double x, double y, double z)
{
    double m = dltcal__fabs(x);
    if (dltcal__fabs(y) > m)
        m = dltcal__fabs(y);
    if (dltcal__fabs(z) > m)
        m = dltcal__fabs(z);
    return m;
}

/* The start o and the typical distance r0 from it. */
static double start_of(size_t n, const dltcal_point3 *world, double o[3])
{
    const int m = n < START_POINTS ? (int)n : START_POINTS;
    double a[START_POINTS];
    for (int k = 0; k < 3; k++) {
        for (int i = 0; i < m; i++)
            a[i] = k == 0 ? world[i].x : k == 1 ? world[i].y : world[i].z;
        o[k] = median_of(a, m);
    }
    for (int i = 0; i < m; i++)
        a[i] = distance(world[i].x - o[0], world[i].y - o[1], world[i].z - o[2]);
    return median_of(a, m);
}

void dltcal__robust_centre(size_t n, const dltcal_point3 *world, double c[3])
{
    double all[3] = {0, 0, 0}, near[3] = {0, 0, 0}, o[3];
    c[0] = c[1] = c[2] = 0;
    if (n == 0)
        return;
    const double reach = CENTRE_REACH * start_of(n, world, o);
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        const dltcal_point3 *X = &world[i];
        all[0] += X->x;
        all[1] += X->y;
        all[2] += X->z;
        if (distance(X->x - o[0], X->y - o[1], X->z - o[2]) <= reach) {
            near[0] += X->x;
            near[1] += X->y;
            near[2] += X->z;
            k++;
        }
    }
    /* Every point near (or no spread to judge by): the plain centroid. */
    const int plain = k == n || k == 0 || !(reach > 0);
    const double in = 1.0 / (double)(plain ? n : k);
    for (int j = 0; j < 3; j++)
        c[j] = (plain ? all[j] : near[j]) * in;
}

int dltcal__world_in_range(size_t n, const dltcal_point3 *world)
{
    double o[3], far = 0;
    if (n == 0)
        return 1;
    const double r0 = start_of(n, world, o);
    for (size_t i = 0; i < n && far < DLTCAL__WORLD_MIN; i++) {
        const dltcal_point3 *X = &world[i];
        const double d = distance(X->x - o[0], X->y - o[1], X->z - o[2]);
        if (d > far)
            far = d;
    }
    return r0 <= DLTCAL__WORLD_MAX && far >= DLTCAL__WORLD_MIN;
}
