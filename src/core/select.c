/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* select.c: order statistics of values that are computed, not stored
 * (rig_geometry.h): the core has no memory that grows with n.
 *
 * Each pass counts the values of the current range [lo, hi] in SELECT_BINS
 * bins and keeps the bin that holds the k-th, narrowed to its own smallest
 * and largest value; once it holds SELECT_FEW values or fewer they are
 * gathered and sorted. The range's ends are values, so they fall in the
 * first and the last bin: every pass leaves fewer values in the range
 * (about n / SELECT_BINS on spread data), and equal values end it. The
 * bin of a value is monotone in the value (each rounding is), so the
 * counts below a bin are exact. */
#include "rig_geometry.h"
#include "portable.h"

#define SELECT_BINS 32
#define SELECT_FEW 16

/* The finite values' count, smallest and largest. */
static size_t scan(size_t n, double (*value)(const void *, size_t), const void *ctx,
                   double *lo, double *hi)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        const double v = value(ctx, i);
        if (!dltcal__isfinite(v))
            continue;
        *lo = m == 0 || v < *lo ? v : *lo;
        *hi = m == 0 || v > *hi ? v : *hi;
        m++;
    }
    return m;
}

/* The values of [lo, hi] (at most SELECT_FEW), sorted; the j-th of them. */
static double gather(size_t n, double (*value)(const void *, size_t), const void *ctx,
                     double lo, double hi, size_t j)
{
    double few[SELECT_FEW];
    size_t c = 0;
    for (size_t i = 0; i < n && c < SELECT_FEW; i++) {
        const double v = value(ctx, i);
        if (v >= lo && v <= hi)
            few[c++] = v;
    }
    for (size_t a = 1; a < c; a++) /* insertion sort: c is small */
        for (size_t b = a; b > 0 && few[b - 1] > few[b]; b--) {
            const double t = few[b];
            few[b] = few[b - 1];
            few[b - 1] = t;
        }
    return few[j < c ? j : c - 1];
}

/* One pass over [*lo, *hi]: the bin holding the k-th value becomes the
 * range; *below and *inside are updated. */
static void narrow(size_t n, double (*value)(const void *, size_t), const void *ctx,
                   size_t k, double *lo, double *hi, size_t *below, size_t *inside)
{
    size_t cnt[SELECT_BINS] = {0};
    double bmin[SELECT_BINS], bmax[SELECT_BINS];
    /* Halved where hi - lo could overflow. */
    const double h = dltcal__fabs(*lo) < 1e300 && dltcal__fabs(*hi) < 1e300 ? 1 : 0.5;
    const double a = *lo * h, w = *hi * h - a;
    for (size_t i = 0; i < n; i++) {
        const double v = value(ctx, i);
        if (!(v >= *lo && v <= *hi))
            continue;
        size_t b = (size_t)((v * h - a) / w * SELECT_BINS);
        b = b < SELECT_BINS ? b : SELECT_BINS - 1;
        bmin[b] = cnt[b] == 0 || v < bmin[b] ? v : bmin[b];
        bmax[b] = cnt[b] == 0 || v > bmax[b] ? v : bmax[b];
        cnt[b]++;
    }
    size_t b = 0, acc = *below;
    while (b + 1 < SELECT_BINS && acc + cnt[b] <= k)
        acc += cnt[b++];
    *below = acc;
    *inside = cnt[b];
    *lo = bmin[b];
    *hi = bmax[b];
}

int dltcal__kth(size_t n, double (*value)(const void *ctx, size_t i), const void *ctx,
                size_t k, double *out)
{
    double lo = 0, hi = 0;
    size_t inside = scan(n, value, ctx, &lo, &hi), below = 0;
    if (k >= inside)
        return DLTCAL_ETOOFEW;
    while (lo < hi && inside > SELECT_FEW)
        narrow(n, value, ctx, k, &lo, &hi, &below, &inside);
    *out = lo < hi ? gather(n, value, ctx, lo, hi, k - below) : lo;
    return DLTCAL_OK;
}

int dltcal__median(size_t n, double (*value)(const void *ctx, size_t i), const void *ctx,
                   double *out, size_t *count)
{
    double lo = 0, hi = 0;
    const size_t m = scan(n, value, ctx, &lo, &hi);
    if (count)
        *count = m;
    if (m == 0)
        return DLTCAL_ETOOFEW;
    double a, b;
    int st = dltcal__kth(n, value, ctx, (m - 1) / 2, &a);
    if (st == DLTCAL_OK && m % 2 == 0)
        st = dltcal__kth(n, value, ctx, m / 2, &b);
    if (st == DLTCAL_OK)
        *out = m % 2 ? a : 0.5 * a + 0.5 * b;
    return st;
}
