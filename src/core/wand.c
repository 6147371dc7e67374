/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* wand.c: the wand's lengths as a rig's final cameras measure them: each
 * instant's two ends triangulated again from their pixels (never the
 * optimizer's own points), then the statistics easyWand and Argus report
 * and the median the scale is taken from. */
#include "dltcal.h"
#include "portable.h"
#include "rig_geometry.h"

static double nan_value(void)
{
    return dltcal__inf() - dltcal__inf();
}

/* The pixels of body b's two ends in each camera (NaN: unseen). */
static int gather_ends(const dltcal_rig *rig, const dltcal_rig_body *b, dltcal_point2 *end0,
                       dltcal_point2 *end1)
{
    for (size_t k = 0; k < rig->ncams; k++)
        end0[k].u = end0[k].v = end1[k].u = end1[k].v = nan_value();
    if (b->first > rig->nobs || b->n > rig->nobs - b->first)
        return DLTCAL_EINVAL;
    for (size_t i = b->first; i < b->first + b->n; i++) {
        const dltcal_rig_obs *o = &rig->obs[i];
        if (o->camera >= rig->ncams || o->mark > 1)
            return DLTCAL_EINVAL;
        if (rig->outlier && rig->outlier[i])
            continue;
        dltcal_point2 *q = o->mark ? &end1[o->camera] : &end0[o->camera];
        if (q->u == q->u || q->v == q->v)
            return DLTCAL_EINVAL; /* the end seen twice by one camera */
        *q = o->q;
    }
    return DLTCAL_OK;
}

/* What the statistics read: the finite lengths. */
static double length_at(const void *ctx, size_t i)
{
    return ((const double *)ctx)[i];
}

static int wand_stats(size_t nbodies, const double *lengths, size_t failed,
                      double wand_length, dltcal_rig_wand_stats *w)
{
    const dltcal_rig_wand_stats zero = {0};
    *w = zero;
    w->n_failed = failed;
    double sum = 0;
    for (size_t i = 0; i < nbodies; i++)
        if (dltcal__isfinite(lengths[i])) {
            const double d = lengths[i];
            w->min = w->n == 0 || d < w->min ? d : w->min;
            w->max = w->n == 0 || d > w->max ? d : w->max;
            sum += d;
            w->n++;
        }
    if (w->n == 0)
        return DLTCAL_ETOOFEW;
    w->mean = sum / (double)w->n;
    double ss = 0; /* about the mean: no cancellation */
    for (size_t i = 0; i < nbodies; i++)
        if (dltcal__isfinite(lengths[i]))
            ss += (lengths[i] - w->mean) * (lengths[i] - w->mean);
    w->sd = w->n > 1 ? dltcal__sqrt(ss / (double)(w->n - 1)) : 0;
    w->score_pct = w->mean > 0 ? 100 * w->sd / w->mean : 0;
    const int st = dltcal__median(nbodies, length_at, lengths, &w->median, NULL);
    w->scale = wand_length > 0 && w->median > 0 ? wand_length / w->median : 0;
    return st;
}

int dltcal_rig_wand_lengths(const dltcal_rig *rig, dltcal_rig_camera *cams,
                            const dltcal_triangulate_options *opt, double *lengths,
                            dltcal_rig_wand_stats *stats)
{
    if (!rig || !cams || !lengths || !stats || !rig->cams || rig->ncams == 0 ||
        rig->ncams > DLTCAL_RIG_MAX_CAMERAS || (!rig->bodies && rig->nbodies) ||
        (!rig->obs && rig->nobs))
        return DLTCAL_EINVAL;
    for (size_t k = 0; k < rig->ncams; k++) {
        const dltcal_rig_camera zero = {0};
        cams[k] = zero;
        cams[k].has_lens = 1;
        cams[k].lens = rig->cams[k].lens;
        cams[k].pose = rig->cams[k].pose;
    }
    dltcal_point2 end0[DLTCAL_RIG_MAX_CAMERAS], end1[DLTCAL_RIG_MAX_CAMERAS];
    size_t failed = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        lengths[b] = nan_value();
        if (rig->bodies[b].kind != DLTCAL_RIG_WAND)
            continue;
        int st = gather_ends(rig, &rig->bodies[b], end0, end1);
        dltcal_point3 X0, X1;
        const int s0 = st == DLTCAL_OK ? dltcal_triangulate(rig->ncams, cams, end0, opt, &X0,
                                                            NULL, NULL)
                                       : st;
        const int s1 = s0 == DLTCAL_OK ? dltcal_triangulate(rig->ncams, cams, end1, opt, &X1,
                                                            NULL, NULL)
                                       : s0;
        /* a bad argument or camera is the call's failure, not the instant's */
        st = s0 != DLTCAL_OK ? s0 : s1;
        if (st == DLTCAL_EINVAL || st == DLTCAL_ENONFINITE)
            return st;
        if (st != DLTCAL_OK) {
            failed++;
            continue;
        }
        const double d[3] = {X1.x - X0.x, X1.y - X0.y, X1.z - X0.z};
        lengths[b] = dltcal__sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    return wand_stats(rig->nbodies, lengths, failed, rig->wand_length, stats);
}
