/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* normalize.c: input checks and Hartley normalization.
 *
 * The normalization is found without a pass of its own: the moments are
 * summed in a provisional frame taken from the first points, which
 * already holds the true centroid and spread; the moments are then moved
 * exactly to the Hartley frame. Only when the provisional frame was far off
 * (the first points unrepresentative) is a second, exact pass made. */
#include "dlt.h"
#include "portable.h"

/* Points the provisional frame is taken from. */
#define PROVISIONAL_POINTS 32

/* A spread below this fraction of the coordinates' magnitude is rounding:
 * the points (or pixels) are all the same. */
#define SPREAD_FLOOR 1e-12

static double magnitude(const double *c, int k)
{
    double s = 0;
    for (int i = 0; i < k; i++)
        s += c[i] * c[i];
    return dltcal__sqrt(s);
}

static int finite_point(const dltcal_point3 *w, const dltcal_point2 *q)
{
    return dltcal__isfinite(w->x) && dltcal__isfinite(w->y) &&
           dltcal__isfinite(w->z) && dltcal__isfinite(q->u) &&
           dltcal__isfinite(q->v);
}

size_t dltcal__find_nonfinite(size_t n, const dltcal_point3 *world,
                              const dltcal_point2 *image)
{
    for (size_t i = 0; i < n; i++)
        if (!finite_point(&world[i], &image[i]))
            return i;
    return n;
}

int dltcal__six_distinct(size_t n, const dltcal_point3 *world,
                         const unsigned char *out)
{
    dltcal_point3 seen[6];
    int count = 0;
    for (size_t i = 0; i < n && count < 6; i++) {
        int fresh = !(out && out[i]);
        for (int k = 0; k < count && fresh; k++)
            fresh = !(seen[k].x == world[i].x && seen[k].y == world[i].y &&
                      seen[k].z == world[i].z);
        if (fresh)
            seen[count++] = world[i];
    }
    return count == 6;
}

/* Centroid and RMS distance of m points, by two passes (m is small or this
 * is the careful fallback). The first pass sums offsets from the first
 * point, so that identical coordinates give an exactly zero spread and far
 * offsets do not round the centroid. */
static void centre_spread(size_t m, const dltcal_point3 *world,
                          const dltcal_point2 *image, double wc[3],
                          double *w_rms, double ic[2], double *i_rms)
{
    const double o[5] = {world[0].x, world[0].y, world[0].z, image[0].u,
                         image[0].v};
    double s[5] = {0, 0, 0, 0, 0};
    for (size_t i = 0; i < m; i++) {
        s[0] += world[i].x - o[0];
        s[1] += world[i].y - o[1];
        s[2] += world[i].z - o[2];
        s[3] += image[i].u - o[3];
        s[4] += image[i].v - o[4];
    }
    for (int k = 0; k < 3; k++)
        wc[k] = o[k] + s[k] / (double)m;
    ic[0] = o[3] + s[3] / (double)m;
    ic[1] = o[4] + s[4] / (double)m;
    double sw = 0, si = 0;
    for (size_t i = 0; i < m; i++) {
        double dx = world[i].x - wc[0], dy = world[i].y - wc[1],
               dz = world[i].z - wc[2];
        double du = image[i].u - ic[0], dv = image[i].v - ic[1];
        sw += dx * dx + dy * dy + dz * dz;
        si += du * du + dv * dv;
    }
    *w_rms = dltcal__sqrt(sw / (double)m);
    *i_rms = dltcal__sqrt(si / (double)m);
}

int dltcal__prepare(size_t n, const dltcal_point3 *world,
                    const dltcal_point2 *image, dltcal__norm *prov,
                    size_t *bad)
{
    if (n < 6)
        return DLTCAL_ETOOFEW;
    size_t m = n < PROVISIONAL_POINTS ? n : PROVISIONAL_POINTS;
    double w_rms, i_rms;
#if defined(__x86_64__)
    /* A coordinate that is not finite makes its sums so (no later term
     * brings an Inf or a NaN back): only then are the points searched, on
     * x86-64 (the firmware programs keep the search first: fewer bytes). */
    centre_spread(m, world, image, prov->wc, &w_rms, prov->ic, &i_rms);
    const double sums = prov->wc[0] + prov->wc[1] + prov->wc[2] +
                        prov->ic[0] + prov->ic[1] + w_rms + i_rms;
    size_t b = dltcal__isfinite(sums) ? m
                                      : dltcal__find_nonfinite(m, world, image);
#else
    size_t b = dltcal__find_nonfinite(m, world, image);
#endif
    if (b < m) {
        *bad = b;
        return DLTCAL_ENONFINITE;
    }
    if (!dltcal__six_distinct(n, world, 0))
        return DLTCAL_ETOOFEW;
#if !defined(__x86_64__)
    centre_spread(m, world, image, prov->wc, &w_rms, prov->ic, &i_rms);
#endif
    /* Any scale will do for a provisional frame; a zero spread (the first
     * points all alike) takes 1. */
    prov->ws = w_rms > 0 ? 1.0 / w_rms : 1.0;
    prov->is = i_rms > 0 ? 1.0 / i_rms : 1.0;
    if (!(dltcal__isfinite(prov->ws) && dltcal__isfinite(prov->is)))
        prov->ws = prov->is = 1.0;
    return DLTCAL_OK;
}

int dltcal__normalize_exact(size_t n, const dltcal_point3 *world,
                            const dltcal_point2 *image, dltcal__norm *nm)
{
    double w_rms, i_rms;
    centre_spread(n, world, image, nm->wc, &w_rms, nm->ic, &i_rms);
    if (!(dltcal__isfinite(w_rms) && dltcal__isfinite(i_rms)))
        return DLTCAL_ENONFINITE; /* coordinates near overflow */
    if (!(w_rms > SPREAD_FLOOR * magnitude(nm->wc, 3)) || !(w_rms > 0))
        return DLTCAL_ETOOFEW;
    if (!(i_rms > SPREAD_FLOOR * magnitude(nm->ic, 2)) || !(i_rms > 0))
        return DLTCAL_EDEGENERATE; /* every point seen at one pixel */
    nm->ws = 1.7320508075688772 / w_rms;
    nm->is = 1.4142135623730951 / i_rms;
    if (!(dltcal__isfinite(nm->ws) && dltcal__isfinite(nm->is)))
        return DLTCAL_ENONFINITE;
    return DLTCAL_OK;
}

int dltcal__normalize_from_moments(const dltcal__norm *prov,
                                   const dltcal__moments *mp,
                                   dltcal__norm *nm, dltcal__moments *m)
{
    const double *s1 = mp->s[0];
    const double n = s1[0];
    double c[3] = {s1[1] / n, s1[2] / n, s1[3] / n};
    double cq[2] = {mp->s[1][0] / n, mp->s[2][0] / n};
    double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    double ccq = cq[0] * cq[0] + cq[1] * cq[1];
    double var = (s1[4] + s1[7] + s1[9]) / n - cc;
    double varq = mp->s[3][0] / n - ccq;
    /* The move from the provisional frame cancels as the offset grows: keep
     * it only for offsets below two spreads. */
    if (!(var > 0 && varq > 0 && cc < 4 * var && ccq < 4 * varq))
        return 0;
    double a = 1.7320508075688772 / dltcal__sqrt(var);
    double b = 1.4142135623730951 / dltcal__sqrt(varq);
    nm->ws = prov->ws * a;
    nm->is = prov->is * b;
    for (int k = 0; k < 3; k++)
        nm->wc[k] = prov->wc[k] + c[k] / prov->ws;
    nm->ic[0] = prov->ic[0] + cq[0] / prov->is;
    nm->ic[1] = prov->ic[1] + cq[1] / prov->is;
    if (!(dltcal__isfinite(nm->ws) && dltcal__isfinite(nm->is)))
        return 0;
    /* Spreads at rounding level: let the exact path judge them. */
    if (!(1.0 / nm->ws > SPREAD_FLOOR * magnitude(nm->wc, 3)) ||
        !(1.0 / nm->is > SPREAD_FLOOR * magnitude(nm->ic, 2)))
        return 0;
    dltcal__moments_transform(mp, a, c, b, cq, m);
    return 1;
}
