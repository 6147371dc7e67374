/* ransac.c: RANSAC over minimal 6-point DLT samples (see ransac.h). */
#include "ransac.h"
#include "portable.h"

/* splitmix64: a small, fast generator with a 64-bit state; any seed. */
static uint64_t next(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}

/* Uniform in [0, n), n < 2^53. */
static size_t below(uint64_t *s, size_t n)
{
    const double u = (double)(next(s) >> 11) * (1.0 / 9007199254740992.0);
    size_t i = (size_t)(u * (double)n);
    return i < n ? i : n - 1;
}

/* Six distinct indices below n (n >= 6). */
static void draw(uint64_t *s, size_t n, size_t idx[6])
{
    for (int k = 0; k < 6; k++) {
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

/* Samples needed for confidence conf at inlier ratio w: the least N with
 * (1 - w^6)^N <= 1 - conf, found without a logarithm (the core has no
 * libm), capped at cap. */
static int needed(double w, double conf, int cap)
{
    const double w6 = w * w * w * w * w * w;
    if (w6 >= 1)
        return 1;
    double miss = 1;
    int n = 0;
    while (miss > 1 - conf && n < cap) {
        miss *= 1 - w6;
        n++;
    }
    return n;
}

int dltcal__ransac(dltcal_lens_view *v, const double c[3],
                   const dltcal__ransac_setup *setup, uint64_t *rng,
                   dltcal_camera *cam, size_t *inliers, int *iterations)
{
    const double lim2 = setup->limit_px * setup->limit_px;
    dltcal_projection best;
    double best_cost = dltcal__inf();
    size_t best_in = 0;
    int it = 0, goal = setup->max_iter;
    *iterations = 0;
    *inliers = 0;
    if (v->n < 6)
        return DLTCAL_ETOOFEW;
    for (; it < goal; it++) {
        size_t idx[6], in;
        dltcal_point3 w[6];
        dltcal_point2 q[6];
        dltcal_projection P;
        draw(rng, v->n, idx);
        for (int k = 0; k < 6; k++) {
            const dltcal_point3 *X = &v->world[idx[k]];
            w[k].x = X->x - c[0];
            w[k].y = X->y - c[1];
            w[k].z = X->z - c[2];
            q[k] = v->image[idx[k]];
        }
        if (dltcal_estimate(6, w, q, &P, 0) != DLTCAL_OK)
            continue; /* a degenerate sample */
        const double cost = score(v, c, &P, lim2, &in);
        if (in >= 6 && cost < best_cost) {
            best_cost = cost;
            best_in = in;
            best = P;
            const int n = needed((double)in / (double)v->n, setup->confidence,
                                 setup->max_iter);
            goal = n < setup->max_iter ? n : setup->max_iter;
        }
    }
    *iterations = it;
    if (best_in < 6)
        return DLTCAL_ETOOFEW;
    for (size_t i = 0; i < v->n; i++)
        v->outlier[i] = (unsigned char)!(sq_error(v, c, &best, i) < lim2);
    *inliers = best_in;
    return dltcal_decompose(&best, cam, 0);
}
