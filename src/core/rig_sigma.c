/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_sigma.c: the 1-sigma of every camera's free parameters (see rig.h).
 *
 * The inverse of the reduced camera system (the Schur complement of the
 * bodies in J^T J, undamped) is the marginal covariance of the cameras'
 * unknowns, up to the noise variance: the bodies' uncertainty is in it.
 * Only each camera's diagonal block is wanted: one solve with the factor
 * per unknown of the camera, its block read off the solution. The
 * rotation's block (about the camera's axes, R <- Rot(w) R) is turned to
 * the world's axes (R Rot(R' w)), the centre's from its unknowns (all
 * three, or the two the scale left). */
#include "rig.h"
#include "linalg.h"
#include "portable.h"

static double sigma_of(double var, double v)
{
    return dltcal__sqrt(var * (v > 0 ? v : 0));
}

/* What is unknown of camera k has an infinite sigma; the rest 0. */
static void unknown(const dltcal__rig_cam *c, dltcal_rig_camera_state *s,
                    double value)
{
    for (int a = 0; a < c->nfi; a++)
        s->sigma[c->fi[a]] = value;
    for (int i = 0; c->posed && i < 3; i++)
        s->sigma_rot[i] = s->sigma_centre[i] = value;
}

/* The diagonal block of camera c in the inverse of the factored S: the
 * intrinsics' variances v[], the rotation's Cw and the centre's Cc. */
static DLTCAL__NOINLINE void camera_block(dltcal__rig_ws *ws,
                                          const dltcal__rig_cam *c,
                                          double v[DLTCAL_NPARAMS],
                                          double Cw[3][3], double Cc[3][3])
{
    const size_t n = ws->nfree;
    double *e = ws->h;
    for (int a = 0; a < c->nc; a++) {
        for (size_t i = 0; i < n; i++)
            e[i] = 0;
        e[c->off + (size_t)a] = 1;
        dltcal__cholesky_solve(n, ws->S, e, e);
        const double *blk = e + c->off;
        if (a < c->nfi) {
            v[a] = blk[a];
        } else if (a < c->nfi + 3) {
            for (int r = 0; r < 3; r++)
                Cw[r][a - c->nfi] = blk[c->nfi + r];
        } else {
            for (int r = 0; r < c->ncentre; r++)
                Cc[r][a - c->nfi - 3] = blk[c->nfi + 3 + r];
        }
    }
}

static void camera_sigmas(dltcal__rig_ws *ws, size_t k, double var)
{
    const dltcal__rig_cam *c = &ws->cam[k];
    dltcal_rig_camera_state *s = &ws->rig->cams[k];
    double v[DLTCAL_NPARAMS], Cw[3][3], Cc[3][3];
    camera_block(ws, c, v, Cw, Cc);
    for (int a = 0; a < c->nfi; a++)
        s->sigma[c->fi[a]] = sigma_of(var, v[a]);
    if (!c->posed)
        return;
    for (int i = 0; i < 3; i++) {
        double r = 0, x = 0; /* (R' Cw R)_ii, (B Cc B')_ii */
        for (int j = 0; j < 3; j++)
            for (int l = 0; l < 3; l++)
                r += c->R[j][i] * Cw[j][l] * c->R[l][i];
        for (int m = 0; m < c->ncentre; m++)
            for (int l = 0; l < c->ncentre; l++)
                x += c->basis[i][m] * Cc[m][l] * c->basis[i][l];
        s->sigma_rot[i] = sigma_of(var, r);
        s->sigma_centre[i] = sigma_of(var, x);
    }
}

void dltcal__rig_sigmas(dltcal__rig_ws *ws, double var)
{
    const dltcal_rig *rig = ws->rig;
    for (size_t k = 0; k < rig->ncams; k++) {
        dltcal_rig_camera_state *s = &rig->cams[k];
        for (int a = 0; a < DLTCAL_NPARAMS; a++)
            s->sigma[a] = 0;
        for (int i = 0; i < 3; i++)
            s->sigma_rot[i] = s->sigma_centre[i] = 0;
    }
    ws->mu = 0;
    const int ok = dltcal__isfinite(var) && var >= 0 &&
                   dltcal__rig_reduce(ws) == 0 &&
                   (ws->nfree == 0 || dltcal__cholesky(ws->nfree, ws->S, 0) == 0);
    for (size_t k = 0; k < rig->ncams; k++) {
        if (ok)
            camera_sigmas(ws, k, var);
        else
            unknown(&ws->cam[k], &rig->cams[k], dltcal__inf());
    }
}
