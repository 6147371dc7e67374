/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* consensus.c: the judgement dltcal_estimate makes on a whole view, made
 * on a robust fit's consensus set (the points its mask leaves in), so that
 * gross outliers neither hide a degenerate target (a plane or a line with
 * a few stray points off it) nor make a good one look degenerate. */
#include "dlt.h"
#include "portable.h"

/* The Hartley frame of the points kept (centroid about the first point
 * kept, then the RMS distances), as dltcal__normalize_exact makes it for
 * all points. Returns DLTCAL_OK, DLTCAL_ETOOFEW (no world spread),
 * DLTCAL_EDEGENERATE (one pixel) or DLTCAL_ENONFINITE. */
static int frame_kept(size_t n, const dltcal_point3 *world,
                      const dltcal_point2 *image, const unsigned char *out,
                      size_t kept, size_t first, dltcal__norm *nm)
{
    const double o[5] = {world[first].x, world[first].y, world[first].z,
                         image[first].u, image[first].v};
    double s[5] = {0, 0, 0, 0, 0}, sw = 0, si = 0;
    for (size_t i = first; i < n; i++)
        if (!out[i]) {
            const double d[5] = {world[i].x, world[i].y, world[i].z, image[i].u,
                                 image[i].v};
            for (int k = 0; k < 5; k++)
                s[k] += d[k] - o[k];
        }
    for (int k = 0; k < 3; k++)
        nm->wc[k] = o[k] + s[k] / (double)kept;
    nm->ic[0] = o[3] + s[3] / (double)kept;
    nm->ic[1] = o[4] + s[4] / (double)kept;
    for (size_t i = first; i < n; i++)
        if (!out[i]) {
            const double dx = world[i].x - nm->wc[0], dy = world[i].y - nm->wc[1],
                         dz = world[i].z - nm->wc[2];
            const double du = image[i].u - nm->ic[0], dv = image[i].v - nm->ic[1];
            sw += dx * dx + dy * dy + dz * dz;
            si += du * du + dv * dv;
        }
    if (!(sw > 0))
        return dltcal__isfinite(sw) ? DLTCAL_ETOOFEW : DLTCAL_ENONFINITE;
    if (!(si > 0))
        return dltcal__isfinite(si) ? DLTCAL_EDEGENERATE : DLTCAL_ENONFINITE;
    nm->ws = 1.7320508075688772 / dltcal__sqrt(sw / (double)kept);
    nm->is = 1.4142135623730951 / dltcal__sqrt(si / (double)kept);
    return dltcal__isfinite(nm->ws) && dltcal__isfinite(nm->is) && nm->ws > 0 &&
                   nm->is > 0
               ? DLTCAL_OK
               : DLTCAL_ENONFINITE;
}

/* The moments of the points kept, in frame nm: dltcal__moments_sum over
 * each run of consecutive points kept, added up. */
static void moments_kept(size_t n, const dltcal_point3 *world,
                         const dltcal_point2 *image, const unsigned char *out,
                         const dltcal__norm *nm, dltcal__moments *m)
{
    dltcal__moments_zero(m);
    for (size_t i = 0; i < n;) {
        size_t j = i;
        while (j < n && !out[j])
            j++;
        if (j > i) {
            dltcal__moments run;
            dltcal__moments_sum(j - i, world + i, image + i, nm, &run);
            for (int w = 0; w < 4; w++)
                for (int k = 0; k < 10; k++)
                    m->s[w][k] += run.s[w][k];
        }
        i = j + 1;
    }
}

int dltcal__consensus_judgement(size_t n, const dltcal_point3 *world,
                                const dltcal_point2 *image,
                                const unsigned char *outlier)
{
    if (!dltcal__six_distinct(n, world, outlier))
        return DLTCAL_ETOOFEW;
    size_t kept = 0, first = 0;
    for (size_t i = 0; i < n; i++)
        kept += !outlier[i];
    while (outlier[first])
        first++;
    dltcal__norm nm;
    int st = frame_kept(n, world, image, outlier, kept, first, &nm);
    if (st != DLTCAL_OK)
        return st;
    dltcal__moments m;
    moments_kept(n, world, image, outlier, &nm, &m);
    if (!dltcal__moments_finite(&m))
        return DLTCAL_ENONFINITE;
    return dltcal__judge_moments(&m);
}
