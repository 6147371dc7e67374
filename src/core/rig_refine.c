/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_refine.c: dltcal_rig_refine, the rig's bundle adjustment: the
 * cameras loaded into the workspace with the gauge, Levenberg-Marquardt on
 * the reduced camera system (rig_schur.c) with the lens calibration's
 * damping (damping.h), the outlier cut as dltcal_calibrate_lens makes it,
 * the verdicts (diverged, mirrored), the statistics and the sigmas
 * (rig_sigma.c).
 *
 * The gauge: the cameras held (fix_pose) fix the frame. Points alone (no
 * wand nor board takes part) leave the scale free unless two cameras are
 * held: then the camera not held farthest from the first one held keeps
 * the component of its centre along the line between them (its centre
 * moves in the plane across that line), so that the reduced system is not
 * singular and the sigmas are those of that gauge. */
#include "rig.h"
#include "damping.h"
#include "linalg.h"
#include "portable.h"
#include "rig_geometry.h"

#define MAX_CUT_ROUNDS 10
#define CUT_FLOOR_PX 1e-6 /* the cut never goes below: noise-free data keep all */
#define FAR_GAIN 1e-6     /* a relative decrease left this large: not a minimum */

/* What a round of the refinement did. */
typedef struct {
    double cost_start, cost;
    size_t n, behind;        /* observations used, and behind their cameras */
    int n_params, iterations;
    int diverged;            /* DLTCAL_EDIVERGED's verdict */
} round_info;

static int popcount(dltcal__rig_mask m)
{
    int n = 0;
    for (; m; m &= m - 1)
        n++;
    return n;
}

/* Camera k's state from the rig: R, C = -R' t, its intrinsics and which
 * of them are free. */
static void load_camera(const dltcal_rig_camera_state *s, dltcal__rig_cam *c)
{
    c->np = dltcal_lensmodel_nparams(s->lens.lensmodel);
    c->nfi = 0;
    for (int a = 0; a < DLTCAL_NPARAMS; a++) {
        c->p[a] = s->lens.p[a];
        if ((s->free >> a & 1u) && (a < c->np || a == DLTCAL_PARAM_SKEW))
            c->fi[c->nfi++] = a;
    }
    for (int i = 0; i < 3; i++) {
        c->C[i] = 0;
        for (int j = 0; j < 3; j++) {
            c->R[i][j] = s->pose.R[i][j];
            c->basis[i][j] = i == j;
            c->C[i] -= s->pose.R[j][i] * s->pose.t[j];
        }
    }
    c->posed = !s->fix_pose;
    c->ncentre = 3;
    c->nc = c->nfi + (c->posed ? 6 : 0);
}

/* Whether body B's used observations determine it: a point seen by two
 * cameras, a wand with each end seen and one of them by two cameras, a
 * board with more residuals than unknowns. */
static int body_seen(const dltcal_rig *rig, const dltcal_rig_body *B)
{
    dltcal__rig_mask m[2] = {0, 0};
    size_t used = 0;
    for (size_t i = B->first; i < B->first + B->n; i++) {
        if (!dltcal__rig_obs_used(rig, i))
            continue;
        used++;
        if (B->kind != DLTCAL_RIG_BOARD)
            m[rig->obs[i].mark] |= (dltcal__rig_mask)1 << rig->obs[i].camera;
    }
    if (B->kind == DLTCAL_RIG_POINT)
        return popcount(m[0]) >= 2;
    if (B->kind == DLTCAL_RIG_WAND)
        return m[0] && m[1] && (popcount(m[0]) >= 2 || popcount(m[1]) >= 2);
    return used >= 4;
}

/* The bodies that take part: those the caller left DLTCAL_OK that are
 * still determined (the others get DLTCAL_EUNSEEN); then each camera with
 * unknowns needs more residuals than unknowns. Counts into info. */
static int take_part(dltcal__rig_ws *ws, round_info *info,
                     dltcal_rig_report *rep)
{
    dltcal_rig *rig = ws->rig;
    size_t n = 0;
    int np = (int)ws->nfree;
    for (size_t k = 0; k < rig->ncams; k++)
        ws->cam[k].n_used = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        dltcal_rig_body *B = &rig->bodies[b];
        if (B->status != DLTCAL_OK)
            continue;
        if (!body_seen(rig, B)) {
            B->status = DLTCAL_EUNSEEN;
            continue;
        }
        np += dltcal__rig_body_unknowns((int)B->kind);
        for (size_t i = B->first; i < B->first + B->n; i++)
            if (dltcal__rig_obs_used(rig, i)) {
                ws->cam[rig->obs[i].camera].n_used++;
                n++;
            }
    }
    for (size_t k = 0; k < rig->ncams; k++) {
        const dltcal__rig_cam *c = &ws->cam[k];
        if (c->nc > 0 && 2 * c->n_used <= (size_t)c->nc) {
            rep->bad_camera = k;
            rig->cams[k].status = DLTCAL_ETOOFEW;
            return DLTCAL_ETOOFEW;
        }
    }
    info->n = n;
    info->n_params = np;
    return 2 * n > (size_t)np ? DLTCAL_OK : DLTCAL_ETOOFEW;
}

/* Points alone and fewer than two cameras held: the camera not held
 * farthest from the first held keeps its distance along that line. */
static void scale_gauge(dltcal__rig_ws *ws)
{
    const dltcal_rig *rig = ws->rig;
    size_t held = 0, first = 0, far = rig->ncams;
    double best = 0;
    for (size_t b = 0; b < rig->nbodies; b++)
        if (rig->bodies[b].status == DLTCAL_OK &&
            rig->bodies[b].kind != DLTCAL_RIG_POINT)
            return; /* a wand's length or a board fixes the scale */
    for (size_t k = rig->ncams; k-- > 0;)
        if (!ws->cam[k].posed) {
            held++;
            first = k;
        }
    if (held != 1)
        return;
    for (size_t k = 0; k < rig->ncams; k++) {
        double d[3];
        for (int i = 0; i < 3; i++)
            d[i] = ws->cam[k].C[i] - ws->cam[first].C[i];
        const double s = dltcal__dot3(d, d);
        if (ws->cam[k].posed && s > best)
            best = s, far = k;
    }
    if (far == rig->ncams)
        return;
    dltcal__rig_cam *c = &ws->cam[far];
    double u[3], e[2][3];
    for (int i = 0; i < 3; i++)
        u[i] = (c->C[i] - ws->cam[first].C[i]) / dltcal__sqrt(best);
    dltcal__rig_tangents(u, e);
    for (int i = 0; i < 3; i++) {
        c->basis[i][0] = e[0][i];
        c->basis[i][1] = e[1][i];
        c->basis[i][2] = u[i];
    }
    c->ncentre = 2;
    c->nc--;
}

/* The rows of the reduced system: each camera's block after the last. */
static size_t place_blocks(dltcal__rig_ws *ws)
{
    size_t off = 0;
    for (size_t k = 0; k < ws->rig->ncams; k++) {
        ws->cam[k].off = off;
        off += (size_t)ws->cam[k].nc;
    }
    return off;
}

/* The trial state becomes the state: cameras, then each body's (kept at
 * its first observation). */
static void accept(dltcal__rig_ws *ws)
{
    dltcal_rig *rig = ws->rig;
    for (size_t k = 0; k < rig->ncams; k++) {
        dltcal__rig_cam *c = &ws->cam[k];
        for (int i = 0; i < 3; i++) {
            c->C[i] = c->Ct[i];
            for (int j = 0; j < 3; j++)
                c->R[i][j] = c->Rt[i][j];
        }
        for (int a = 0; a < DLTCAL_NPARAMS; a++)
            c->p[a] = c->pt[a];
    }
    for (size_t b = 0; b < rig->nbodies; b++) {
        dltcal_rig_body *B = &rig->bodies[b];
        const double *x = ws->obs + B->first * DLTCAL__RIG_OBS_DOUBLES;
        if (B->status == DLTCAL_OK)
            for (int k = 0; k < 6; k++)
                B->x[k] = x[k];
    }
}

/* Each camera's trial state: its current one moved by its part of h. */
static void cameras_tried(dltcal__rig_ws *ws)
{
    for (size_t k = 0; k < ws->rig->ncams; k++) {
        dltcal__rig_cam *c = &ws->cam[k];
        const double *h = ws->h + c->off;
        for (int i = 0; i < 3; i++) {
            c->Ct[i] = c->C[i];
            for (int j = 0; j < 3; j++)
                c->Rt[i][j] = c->R[i][j];
        }
        for (int a = 0; a < DLTCAL_NPARAMS; a++)
            c->pt[a] = c->p[a];
        for (int a = 0; a < c->nfi; a++)
            c->pt[c->fi[a]] += h[a];
        if (!c->posed)
            continue;
        dltcal__rot_update(c->Rt, h + c->nfi);
        for (int m = 0; m < c->ncentre; m++)
            for (int i = 0; i < 3; i++)
                c->Ct[i] += c->basis[i][m] * h[c->nfi + 3 + m];
    }
}

/* The step at the damping d, solved and tried. Returns 1 (found: *trial,
 * *tbehind), 0 (none: the data are fit), -1 (none, though the linear
 * model predicted a decrease: not at a minimum). */
static int find_step(dltcal__rig_ws *ws, dltcal__damping *d, double cost,
                     size_t behind, double *trial, size_t *tbehind)
{
    const size_t n = ws->nfree;
    double pred0 = -1;
    int first = 1;
    ws->cost = cost;
    do {
        double pred;
        ws->mu = d->mu;
        const int lin = dltcal__rig_reduce(ws);
        if (lin == 0 && first && !ws->notflat)
            return 0;
        first = 0;
        if (lin != 0 || (n > 0 && dltcal__cholesky(n, ws->S, 0) != 0))
            continue;
        if (n > 0)
            dltcal__cholesky_solve(n, ws->S, ws->b, ws->h);
        cameras_tried(ws);
        if (dltcal__rig_trial(ws, trial, tbehind, &pred) != 0)
            continue;
        if (pred0 < 0)
            pred0 = pred;
        if (*trial < cost && *tbehind <= behind) {
            dltcal__damp_accepted(d, (cost - *trial) / pred);
            return 1;
        }
        if (pred <= 1e-12 * cost)
            return 0;
    } while (dltcal__damp_refused(d));
    return pred0 >= 0 && pred0 <= FAR_GAIN * cost ? 0 : -1;
}

/* A cost so small that what is left is rounding: per coordinate 1e-15 of
 * the largest focal length (2e-12 px at 1000 px; pixels of a few thousand
 * are rounded to 5e-13). bundle.c stops at 1e-13: a rig's distortion
 * terms, seen only in the middle of the images, move the pixels so little
 * that at 1e-10 px k3 was still 4e-9 off. */
static int negligible(const dltcal__rig_ws *ws, double cost, size_t n)
{
    double f = 0;
    for (size_t k = 0; k < ws->rig->ncams; k++) {
        const double *p = ws->cam[k].p;
        const double s = dltcal__fabs(p[DLTCAL_PARAM_FX]) + dltcal__fabs(p[DLTCAL_PARAM_FY]);
        f = s > f ? s : f;
    }
    f *= 1e-15;
    return cost <= (double)n * f * f;
}

/* One refinement from the current state. */
static int lm_round(dltcal__rig_ws *ws, const dltcal_rig_options *o,
                    int round, round_info *info)
{
    dltcal__damping d = {0, 0};
    size_t behind;
    double cost = dltcal__rig_cost(ws, &behind);
    if (!dltcal__isfinite(cost))
        return DLTCAL_ENONFINITE;
    info->cost_start = cost;
    info->iterations = 0;
    info->diverged = 0;
    double gain = 0;
    int it, at_minimum = 0;
    for (it = 0; it < o->max_iterations && !at_minimum; it++) {
        double trial;
        size_t tbehind;
        if (negligible(ws, cost, info->n)) {
            at_minimum = 1;
            break;
        }
        const int found = find_step(ws, &d, cost, behind, &trial, &tbehind);
        if (found <= 0) {
            info->diverged = found < 0;
            at_minimum = 1;
            break;
        }
        accept(ws);
        gain = cost - trial;
        cost = trial;
        behind = tbehind;
        info->iterations = it + 1;
        if (o->progress)
            o->progress(o->progress_ctx, round, it + 1,
                        dltcal__sqrt(cost / (double)info->n));
        at_minimum = gain <= 1e-12 * cost;
    }
    if (!at_minimum && gain > FAR_GAIN * cost)
        info->diverged = 1; /* the cap, still far from a minimum */
    info->cost = cost;
    info->behind = behind;
    return DLTCAL_OK;
}

static double sigma_px(const round_info *info)
{
    return dltcal__sqrt(info->cost /
                        ((double)(2 * info->n) - (double)info->n_params));
}

/* The cut: mark what is beyond k sigma, refine again while the marks
 * change. */
/* After a cut: a camera that has more than half of the observations it
 * was judged on behind it is mirrored, not one with outliers (a pose held
 * facing away, a mirrored convention): DLTCAL_EMIRRORED, with
 * rep->bad_camera. */
static int behind_cut(const dltcal__rig_ws *ws, dltcal_rig_report *rep)
{
    for (size_t k = 0; k < ws->rig->ncams; k++) {
        const dltcal__rig_cam *c = &ws->cam[k];
        if (2 * c->n_cut_behind > c->n_judged) {
            rep->bad_camera = k;
            return DLTCAL_EMIRRORED;
        }
    }
    return DLTCAL_OK;
}

static int cut(dltcal__rig_ws *ws, const dltcal_rig_options *o,
               round_info *info, dltcal_rig_report *rep)
{
    for (int r = 0; r < MAX_CUT_ROUNDS; r++) {
        double limit = o->k_sigma * sigma_px(info);
        if (!(limit > CUT_FLOOR_PX))
            limit = CUT_FLOOR_PX;
        const size_t changed = dltcal__rig_classify(ws, limit);
        const int st = behind_cut(ws, rep);
        if (st != DLTCAL_OK || changed == 0)
            return st;
        int sr = take_part(ws, info, rep);
        if (sr == DLTCAL_OK)
            sr = lm_round(ws, o, rep->rounds + 1, info);
        if (sr != DLTCAL_OK)
            return sr;
        rep->rounds++;
        rep->iterations += info->iterations;
        if (info->diverged)
            break;
    }
    return DLTCAL_OK;
}

/* A start error START_CUT times its camera's median is a wrong point (a
 * tracker's mistake), not a start still far from the minimum: noise-free
 * and noisy data with starts tens of pixels off keep every observation
 * (their errors stay within a few medians); random pixels are hundreds. */
#define START_CUT 20.0

/* The median start error of camera k: ctx the squared errors. */
typedef struct {
    const dltcal_rig *rig;
    const double *err2;
    size_t k;
} cam_errors;

static double cam_error_at(const void *ctx, size_t i)
{
    const cam_errors *c = ctx;
    return c->rig->obs[i].camera == c->k ? c->err2[i * DLTCAL__RIG_OBS_DOUBLES]
                                         : dltcal__inf() - dltcal__inf();
}

/* Before the first round, with outliers to reject: the observations
 * START_CUT times beyond their camera's median error marked, so that
 * wrong points do not steer the first round (the cut's rounds judge every
 * mark again). The errors are kept in the observations' scratch, free
 * before the first round. */
static void start_cut(dltcal__rig_ws *ws)
{
    const dltcal_rig *rig = ws->rig;
    double limit[DLTCAL_RIG_MAX_CAMERAS];
    dltcal__rig_errors(ws, ws->obs, DLTCAL__RIG_OBS_DOUBLES);
    for (size_t k = 0; k < rig->ncams; k++) {
        const cam_errors ctx = {rig, ws->obs, k};
        double med2;
        limit[k] = dltcal__median(rig->nobs, cam_error_at, &ctx, &med2, 0) == DLTCAL_OK
                       ? START_CUT * dltcal__sqrt(med2)
                       : dltcal__inf();
        limit[k] = limit[k] > CUT_FLOOR_PX ? limit[k] : CUT_FLOOR_PX;
    }
    dltcal__rig_classify_each(ws, limit);
}

/* The cameras' state back into the rig, with their statistics. */
static void store(dltcal__rig_ws *ws)
{
    dltcal_rig *rig = ws->rig;
    for (size_t k = 0; k < rig->ncams; k++) {
        const dltcal__rig_cam *c = &ws->cam[k];
        dltcal_rig_camera_state *s = &rig->cams[k];
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++)
                s->pose.R[i][j] = c->R[i][j];
            s->pose.t[i] = -dltcal__dot3(c->R[i], c->C);
        }
        for (int a = 0; a < DLTCAL_NPARAMS; a++)
            s->lens.p[a] = c->p[a];
        s->n_obs = c->n_used;
        s->rms_px = c->n_used ? dltcal__sqrt(c->cost / (double)c->n_used) : 0;
        s->n_outliers = 0;
    }
    for (size_t i = 0; rig->outlier && i < rig->nobs; i++)
        rig->cams[rig->obs[i].camera].n_outliers += rig->outlier[i] != 0;
}

/* The result's verdicts: intrinsics that ran away, marks behind. */
static int verdict(const dltcal__rig_ws *ws, const round_info *info)
{
    for (size_t k = 0; k < ws->rig->ncams; k++) {
        const double *p = ws->cam[k].p;
        if (!(p[DLTCAL_PARAM_FX] > 0 && p[DLTCAL_PARAM_FY] > 0) ||
            !dltcal__isfinite(p[DLTCAL_PARAM_FX] + p[DLTCAL_PARAM_FY]))
            return DLTCAL_EDIVERGED;
    }
    if (info->diverged)
        return DLTCAL_EDIVERGED;
    return info->behind > 0 ? DLTCAL_EMIRRORED : DLTCAL_OK;
}

/* The statistics, the sigmas, the cameras written; the verdict. */
static int finish(dltcal__rig_ws *ws, round_info *info,
                  dltcal_rig_report *rep)
{
    const double cost = dltcal__rig_cost(ws, &info->behind);
    rep->n_obs = info->n;
    rep->n_params = info->n_params;
    rep->rms_px = info->n ? dltcal__sqrt(cost / (double)info->n) : 0;
    rep->sigma_px = sigma_px(info);
    dltcal__rig_sigmas(ws, rep->sigma_px * rep->sigma_px);
    store(ws);
    for (size_t k = 0; k < ws->rig->ncams; k++)
        rep->n_outliers += ws->rig->cams[k].n_outliers;
    return verdict(ws, info);
}

/* What the refinement needs of the input beyond dltcal__rig_check: poses
 * finite and rotations (the start of those not held too), a camera held,
 * finite states of the bodies taking part. Nothing is written but the
 * report. */
static int precheck(const dltcal_rig *rig, dltcal_rig_report *rep)
{
    int held = 0;
    for (size_t k = 0; k < rig->ncams; k++) {
        const int st = dltcal__pose_check(&rig->cams[k].pose);
        if (st != DLTCAL_OK) {
            rep->bad_camera = k;
            return st;
        }
        held |= rig->cams[k].fix_pose != 0;
    }
    for (size_t b = 0; b < rig->nbodies; b++) {
        dltcal__rig_geom g;
        const dltcal_rig_body *B = &rig->bodies[b];
        if (B->status == DLTCAL_OK &&
            dltcal__rig_geom_of((int)B->kind, B->x, rig->wand_length, &g) != 0) {
            rep->bad_body = b;
            return DLTCAL_ENONFINITE;
        }
    }
    return held ? DLTCAL_OK : DLTCAL_EINVAL; /* no gauge */
}

/* Every camera loaded, the gauge set, the blocks placed, the bodies that
 * take part counted. */
static int setup(dltcal__rig_ws *ws, round_info *info, dltcal_rig_report *rep)
{
    dltcal_rig *rig = ws->rig;
    for (size_t k = 0; k < rig->ncams; k++) {
        rig->cams[k].status = DLTCAL_OK;
        rig->cams[k].component = 0;
        load_camera(&rig->cams[k], &ws->cam[k]);
    }
    int st = take_part(ws, info, rep);
    if (st != DLTCAL_OK)
        return st;
    scale_gauge(ws);
    ws->nfree = place_blocks(ws);
    return take_part(ws, info, rep);
}

static int refine(dltcal_rig *rig, const dltcal_rig_options *opt, void *work,
                  size_t work_size, dltcal_rig_report *rep)
{
    dltcal_rig_options o;
    dltcal__rig_ws ws;
    round_info info = {0};
    int st = dltcal__rig_check(rig, rep);
    if (st == DLTCAL_OK)
        st = precheck(rig, rep);
    if (st != DLTCAL_OK)
        return st;
    if (dltcal__rig_options(opt, rig, &o) != 0 ||
        dltcal__rig_layout(work, work_size, rig->ncams, dltcal__rig_nfree(rig),
                           rig->nobs, &ws) != DLTCAL_OK)
        return DLTCAL_EINVAL;
    ws.rig = rig;
    for (size_t i = 0; rig->outlier && i < rig->nobs; i++)
        rig->outlier[i] = 0;
    if ((st = setup(&ws, &info, rep)) != DLTCAL_OK)
        return st;
    if (o.reject_outliers) {
        start_cut(&ws);
        if ((st = take_part(&ws, &info, rep)) != DLTCAL_OK)
            return st;
    }
    st = lm_round(&ws, &o, 1, &info);
    rep->rms_start_px = dltcal__sqrt(info.cost_start / (double)info.n);
    rep->rounds = 1;
    rep->iterations = info.iterations;
    if (st == DLTCAL_OK && o.reject_outliers && !info.diverged)
        st = cut(&ws, &o, &info, rep);
    if (st != DLTCAL_OK) {
        store(&ws); /* the state reached, consistent with the bodies' */
        return st;
    }
    return finish(&ws, &info, rep);
}

int dltcal_rig_refine(dltcal_rig *rig, const dltcal_rig_options *opt,
                      void *work, size_t work_size, dltcal_rig_report *report)
{
    dltcal_rig_report rep = {0};
    rep.ncomponents = 1;
    const int st = refine(rig, opt, work, work_size, &rep);
    if (report)
        *report = rep;
    return st;
}
