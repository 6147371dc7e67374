/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* ransac.c: RANSAC over minimal samples, 6-point DLTs or 4-point
 * homographies (see ransac.h). */
#include "ransac.h"
#include "planar.h"
#include "portable.h"
#include "random.h"

/* Uniform in [0, n), n < 2^53. */
static size_t below(uint64_t *s, size_t n)
{
    const double u = dltcal__random_unit(s);
    size_t i = (size_t)(u * (double)n);
    return i < n ? i : n - 1;
}

/* k distinct indices below n (n >= k). */
static void draw(uint64_t *s, size_t n, int k_all, size_t idx[6])
{
    for (int k = 0; k < k_all; k++) {
        int again;
        do {
            idx[k] = below(s, n);
            again = 0;
            for (int j = 0; j < k; j++)
                again |= idx[j] == idx[k];
        } while (again);
    }
}

/* Squared error of point i under P (acting on X - c); infinite behind. */
static double sq_error(const dltcal_lens_view *v, const double c[3],
                       const dltcal_projection *P, size_t i)
{
    const double x = v->world[i].x - c[0], y = v->world[i].y - c[1],
                 z = v->world[i].z - c[2];
    const double *m0 = P->m[0], *m1 = P->m[1], *m2 = P->m[2];
    const double d = m2[0] * x + m2[1] * y + m2[2] * z + m2[3];
    if (!(d > 0))
        return dltcal__inf();
    const double du = (m0[0] * x + m0[1] * y + m0[2] * z + m0[3]) / d -
                      v->image[i].u;
    const double dv = (m1[0] * x + m1[1] * y + m1[2] * z + m1[3]) / d -
                      v->image[i].v;
    return du * du + dv * dv;
}

/* MSAC cost and inliers of P over the view. */
static double score(const dltcal_lens_view *v, const double c[3],
                    const dltcal_projection *P, double lim2, size_t *inliers)
{
    double cost = 0;
    size_t k = 0;
    for (size_t i = 0; i < v->n; i++) {
        const double e2 = sq_error(v, c, P, i);
        const int in = e2 < lim2;
        cost += in ? e2 : lim2;
        k += in;
    }
    *inliers = k;
    return cost;
}

/* Samples of k points needed for confidence conf at inlier ratio w: the
 * least N with (1 - w^k)^N <= 1 - conf, found without a logarithm (the
 * core has no libm), capped at cap. */
static int needed(double w, int k, double conf, int cap)
{
    double wk = 1;
    for (int i = 0; i < k; i++)
        wk *= w;
    if (wk >= 1)
        return 1;
    double miss = 1;
    int n = 0;
    while (miss > 1 - conf && n < cap) {
        miss *= 1 - wk;
        n++;
    }
    return n;
}

int dltcal__minimal_dlt(const dltcal_point3 *world, const dltcal_point2 *image,
                        dltcal_projection *P)
{
    return dltcal_estimate(6, world, image, P, 0);
}

int dltcal__minimal_homography(const dltcal_point3 *world,
                               const dltcal_point2 *image,
                               dltcal_projection *P)
{
    double H[9];
    const int st = dltcal__homography(4, world, image, H);
    if (st != DLTCAL_OK)
        return st;
    /* Depth is the third row: make it positive at the first point. */
    const double d = H[6] * world[0].x + H[7] * world[0].y + H[8];
    const double s = d < 0 ? -1 : 1;
    for (int i = 0; i < 3; i++) {
        P->m[i][0] = s * H[3 * i];
        P->m[i][1] = s * H[3 * i + 1];
        P->m[i][2] = 0;
        P->m[i][3] = s * H[3 * i + 2];
    }
    return DLTCAL_OK;
}

int dltcal__ransac(dltcal_lens_view *v, const double c[3],
                   const dltcal__ransac_setup *setup, uint64_t *rng,
                   dltcal_projection *P, size_t *inliers, int *iterations)
{
    const double lim2 = setup->limit_px * setup->limit_px;
    const int k = setup->k;
    dltcal_projection best;
    double best_cost = dltcal__inf();
    size_t best_in = 0;
    int it = 0, goal = setup->max_iter, solved = 0, why = DLTCAL_ETOOFEW;
    *iterations = 0;
    *inliers = 0;
    if (v->n < (size_t)k)
        return DLTCAL_ETOOFEW;
    for (; it < goal; it++) {
        size_t idx[6], in;
        dltcal_point3 w[6];
        dltcal_point2 q[6];
        dltcal_projection S;
        draw(rng, v->n, k, idx);
        for (int j = 0; j < k; j++) {
            const dltcal_point3 *X = &v->world[idx[j]];
            w[j].x = X->x - c[0];
            w[j].y = X->y - c[1];
            w[j].z = X->z - c[2];
            q[j] = v->image[idx[j]];
        }
        const int st = setup->solve(w, q, &S);
        if (st != DLTCAL_OK) {
            why = st; /* a degenerate sample */
            continue;
        }
        solved++;
        const double cost = score(v, c, &S, lim2, &in);
        if (in >= (size_t)k && cost < best_cost) {
            best_cost = cost;
            best_in = in;
            best = S;
            for (int j = 0; setup->sample && j < k; j++)
                setup->sample[j] = idx[j];
            const int n = needed((double)in / (double)v->n, k,
                                 setup->confidence, setup->max_iter);
            goal = n < setup->max_iter ? n : setup->max_iter;
        }
    }
    *iterations = it;
    if (!solved)
        return why; /* every sample degenerate: say why (coplanar, ...) */
    if (best_in < (size_t)k)
        return DLTCAL_ETOOFEW;
    for (size_t i = 0; i < v->n; i++)
        v->outlier[i] = (unsigned char)!(sq_error(v, c, &best, i) < lim2);
    *inliers = best_in;
    *P = best;
    return DLTCAL_OK;
}
