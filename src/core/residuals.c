/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* residuals.c: reprojection errors in normalized coordinates (pass 3), and
 * the change of coordinates between P and its normalized form. */
#include "dlt.h"
#include "chunk.h"

/* The squared reprojection error (normalized units) of one normalized
 * point under pn, and its depth. */
DLTCAL__INLINE double point_error(const double *restrict p, double x, double y,
                                 double z, double u, double v, double *depth)
{
    double pu = p[0] * x + p[1] * y + p[2] * z + p[3];
    double pv = p[4] * x + p[5] * y + p[6] * z + p[7];
    double pw = p[8] * x + p[9] * y + p[10] * z + p[11];
    double iw = pw != 0 ? 1.0 / pw : 0.0; /* behind the camera: counted */
    double du = pu * iw - u, dv = pv * iw - v;
    *depth = pw;
    return du * du + dv * dv;
}

/* Running totals of a residual pass. */
typedef struct {
    double sum[DLTCAL__LANES], behind[DLTCAL__LANES];
    double max_sq;
    size_t max_index;
} totals;

/* Record the largest of the m errors e[] of points first.. */
DLTCAL__INLINE void track_max(totals *t, const double *e, size_t m,
                             size_t first)
{
    double top = e[0];
    for (size_t j = 1; j < m; j++)
        top = e[j] > top ? e[j] : top;
    if (top > t->max_sq) {
        for (size_t j = 0; j < m; j++)
            if (e[j] == top) {
                t->max_index = first + j;
                break;
            }
        t->max_sq = top;
    }
}

/* Points [start, end) read in place: the plain pass. */
DLTCAL__INLINE void block_plain(size_t start, size_t end,
                               const dltcal_point3 *restrict world,
                               const dltcal_point2 *restrict image,
                               const dltcal__norm *restrict nm,
                               const double *restrict p, totals *t)
{
    const double ws = nm->ws, is = nm->is;
    const double cx = nm->wc[0], cy = nm->wc[1], cz = nm->wc[2];
    const double cu = nm->ic[0], cv = nm->ic[1];
    double sum[DLTCAL__LANES] = {0}, back[DLTCAL__LANES] = {0};
    size_t i = start;
    for (; i + DLTCAL__CHUNK <= end; i += DLTCAL__CHUNK) {
        double e[DLTCAL__CHUNK];
        for (size_t j = 0; j < DLTCAL__CHUNK; j += DLTCAL__LANES)
            for (size_t l = 0; l < DLTCAL__LANES; l++) {
                const dltcal_point3 *w = &world[i + j + l];
                const dltcal_point2 *q = &image[i + j + l];
                double depth;
                e[j + l] = point_error(p, ws * (w->x - cx), ws * (w->y - cy),
                                       ws * (w->z - cz), is * (q->u - cu),
                                       is * (q->v - cv), &depth);
                sum[l] += e[j + l];
                back[l] += depth > 0 ? 0.0 : 1.0;
            }
        track_max(t, e, DLTCAL__CHUNK, i);
    }
    for (size_t l = 0; l < DLTCAL__LANES; l++) {
        t->sum[l] += sum[l];
        t->behind[l] += back[l];
    }
    for (; i < end; i++) {
        double depth;
        double e = point_error(p, ws * (world[i].x - cx), ws * (world[i].y - cy),
                               ws * (world[i].z - cz), is * (image[i].u - cu),
                               is * (image[i].v - cv), &depth);
        t->sum[0] += e;
        t->behind[0] += depth > 0 ? 0.0 : 1.0;
        track_max(t, &e, 1, i);
    }
}

/* Points [start, end) staged in chunks, with the depth^2-weighted
 * moments added to lanes. */
DLTCAL__INLINE void block_weighted(size_t start, size_t end,
                                  const dltcal_point3 *restrict world,
                                  const dltcal_point2 *restrict image,
                                  const dltcal__norm *restrict nm,
                                  const double *restrict p, totals *t,
                                  dltcal__lanes *restrict lanes)
{
    double sum[DLTCAL__LANES] = {0}, back[DLTCAL__LANES] = {0};
    for (size_t i = start; i < end; i += DLTCAL__CHUNK) {
        dltcal__chunk c;
        double e[DLTCAL__CHUNK];
        size_t k = end - i < DLTCAL__CHUNK ? end - i : DLTCAL__CHUNK;
        if (k == DLTCAL__CHUNK) /* the constant lets the load vectorize */
            dltcal__chunk_load(&c, i, DLTCAL__CHUNK, world, image, nm);
        else
            dltcal__chunk_load(&c, i, k, world, image, nm);
        for (size_t j = 0; j < DLTCAL__CHUNK; j += DLTCAL__LANES)
            for (size_t l = 0; l < DLTCAL__LANES; l++) {
                double f = c.f[j + l], depth;
                e[j + l] = f * point_error(p, c.x[j + l], c.y[j + l], c.z[j + l],
                                           c.u[j + l], c.v[j + l], &depth);
                sum[l] += e[j + l];
                back[l] += depth > 0 ? 0.0 : f;
                c.f[j + l] = f * depth * depth;
            }
        track_max(t, e, k, i);
        dltcal__chunk_moments(&c, 0, lanes, 0);
    }
    for (size_t l = 0; l < DLTCAL__LANES; l++) {
        t->sum[l] += sum[l];
        t->behind[l] += back[l];
    }
}

DLTCAL__HOT void dltcal__residuals_sum(size_t n, const dltcal_point3 *world,
                                       const dltcal_point2 *image,
                                       const dltcal__norm *nm,
                                       const double p[12],
                                       dltcal__residuals *res,
                                       dltcal__moments *wm)
{
    double total = 0, behind = 0;
    totals t;
    t.max_sq = -1;
    t.max_index = 0;
    if (wm)
        dltcal__moments_zero(wm);
    for (size_t start = 0; start < n; start += DLTCAL_BLOCK) {
        size_t end = n - start > DLTCAL_BLOCK ? start + DLTCAL_BLOCK : n;
        for (size_t l = 0; l < DLTCAL__LANES; l++)
            t.sum[l] = t.behind[l] = 0;
        if (wm) {
            dltcal__lanes lanes;
            dltcal__lanes_zero(&lanes);
            block_weighted(start, end, world, image, nm, p, &t, &lanes);
            dltcal__lanes_add_to(&lanes, wm);
        } else {
            block_plain(start, end, world, image, nm, p, &t);
        }
        for (size_t l = 0; l < DLTCAL__LANES; l++) {
            total += t.sum[l];
            behind += t.behind[l];
        }
    }
    const double inv_is2 = 1.0 / (nm->is * nm->is);
    res->sum_sq = total * inv_is2;
    res->max_sq = t.max_sq < 0 ? 0 : t.max_sq * inv_is2;
    res->max_index = t.max_index;
    res->n_behind = (size_t)behind;
}

/* U^-1 = [1/is 0 cu; 0 1/is cv; 0 0 1], T = [ws I, -ws wc; 0 1]. */
void dltcal__denormalize(const dltcal__norm *nm, const double pn[12],
                         dltcal_projection *P)
{
    double q[3][4]; /* pn T */
    for (int r = 0; r < 3; r++) {
        const double *row = pn + 4 * r;
        for (int c = 0; c < 3; c++)
            q[r][c] = row[c] * nm->ws;
        q[r][3] = row[3] - nm->ws * (row[0] * nm->wc[0] + row[1] * nm->wc[1] +
                                     row[2] * nm->wc[2]);
    }
    const double inv_is = 1.0 / nm->is;
    for (int c = 0; c < 4; c++) {
        P->m[0][c] = q[0][c] * inv_is + nm->ic[0] * q[2][c];
        P->m[1][c] = q[1][c] * inv_is + nm->ic[1] * q[2][c];
        P->m[2][c] = q[2][c];
    }
}
