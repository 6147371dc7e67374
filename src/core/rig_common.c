/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_common.c: the workspace of a rig, its checks, a body's geometry, and
 * dltcal_rig_transform (see rig.h). */
#include <float.h>
#include <stdint.h>
#include "rig.h"
#include "linalg.h"
#include "portable.h"

/* The camera state fits its slot of the workspace. */
typedef char dltcal__rig_cam_fits[sizeof(dltcal__rig_cam) <=
                                          DLTCAL__RIG_CAM_DOUBLES * sizeof(double)
                                      ? 1
                                      : -1];

/* a * b + c, or SIZE_MAX when it overflows. */
static size_t mul_add(size_t a, size_t b, size_t c)
{
    if (b != 0 && a > (SIZE_MAX - c) / b)
        return SIZE_MAX;
    return a * b + c;
}

/* The doubles of the layout, or SIZE_MAX. */
static size_t doubles(size_t ncams, size_t nfree, size_t nobs)
{
    size_t n = mul_add(nfree, nfree, 0);
    if (n == SIZE_MAX)
        return n;
    n = mul_add(nfree, 4, n);
    if (n == SIZE_MAX)
        return n;
    n = mul_add(ncams, DLTCAL__RIG_CAM_DOUBLES, n);
    if (n == SIZE_MAX)
        return n;
    return mul_add(nobs, DLTCAL__RIG_OBS_DOUBLES, n);
}

size_t dltcal_rig_work_size(size_t ncams, size_t nfree, size_t nobs)
{
    const size_t n = doubles(ncams, nfree, nobs);
    if (n == SIZE_MAX || n > (SIZE_MAX - DLTCAL__RIG_ALIGN) / sizeof(double))
        return 0;
    return n * sizeof(double) + DLTCAL__RIG_ALIGN;
}

int dltcal__rig_layout(void *work, size_t work_size, size_t ncams,
                       size_t nfree, size_t nobs, dltcal__rig_ws *ws)
{
    const size_t need = dltcal_rig_work_size(ncams, nfree, nobs);
    if (!work || need == 0 || work_size < need)
        return DLTCAL_EINVAL;
    const uintptr_t a = (uintptr_t)work;
    const uintptr_t pad = (DLTCAL__RIG_ALIGN - a % DLTCAL__RIG_ALIGN) % DLTCAL__RIG_ALIGN;
    double *p = (double *)(void *)((unsigned char *)work + pad);
    ws->cam = (dltcal__rig_cam *)(void *)p;
    p += ncams * DLTCAL__RIG_CAM_DOUBLES;
    ws->S = p;
    p += nfree * nfree;
    ws->g = p;
    ws->d = p + nfree;
    ws->b = p + 2 * nfree;
    ws->h = p + 3 * nfree;
    p += 4 * nfree;
    ws->obs = p;
    ws->nobs_cap = nobs;
    ws->nfree = nfree;
    ws->mu = 0;
    ws->notflat = 0;
    ws->cost = 0;
    return DLTCAL_OK;
}

int dltcal__rig_body_unknowns(int kind)
{
    return kind == DLTCAL_RIG_POINT ? 3 : kind == DLTCAL_RIG_WAND ? 5 : 6;
}

int dltcal__rig_obs_used(const dltcal_rig *rig, size_t i)
{
    return (!rig->outlier || !rig->outlier[i]) &&
           (!rig->weight || rig->weight[i] > 0);
}

double dltcal__rig_weight(const dltcal_rig *rig, size_t i)
{
    return rig->weight ? rig->weight[i] : 1.0;
}

/* The marks a body of this kind has: 1, 2, or the board's points; 0 for a
 * kind that is not one. */
static size_t marks_of(const dltcal_rig *rig, int kind)
{
    switch (kind) {
    case DLTCAL_RIG_POINT: return 1;
    case DLTCAL_RIG_WAND: return 2;
    case DLTCAL_RIG_BOARD: return rig->nboard;
    default: return 0;
    }
}

static int finite_lens(const dltcal_lens *l)
{
    double s = 0;
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        s += l->p[k] * 0;
    return s == 0;
}

/* The arrays, the counts and the cameras' lens models. */
static int check_arrays(const dltcal_rig *rig)
{
    if (!rig || !rig->cams || rig->ncams == 0 ||
        rig->ncams > DLTCAL_RIG_MAX_CAMERAS || (rig->nbodies && !rig->bodies) ||
        (rig->nobs && !rig->obs))
        return DLTCAL_EINVAL;
    for (size_t k = 0; k < rig->ncams; k++) {
        const dltcal_rig_camera_state *c = &rig->cams[k];
        if (dltcal_lensmodel_nparams(c->lens.lensmodel) < 0 ||
            (c->free >> DLTCAL_NPARAMS) != 0)
            return DLTCAL_EINVAL;
    }
    return DLTCAL_OK;
}

/* The bodies: known kinds, ranges in order within obs, marks in range. */
static int check_bodies(const dltcal_rig *rig, dltcal_rig_report *rep)
{
    size_t end = 0;
    int wands = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *B = &rig->bodies[b];
        const size_t nm = marks_of(rig, (int)B->kind);
        rep->bad_body = b;
        if (nm == 0 || B->first < end || B->n > rig->nobs ||
            B->first > rig->nobs - B->n)
            return DLTCAL_EINVAL;
        end = B->first + B->n;
        wands |= B->kind == DLTCAL_RIG_WAND;
        if (B->kind == DLTCAL_RIG_BOARD && !rig->board)
            return DLTCAL_EINVAL;
        for (size_t i = B->first; i < end; i++)
            if (rig->obs[i].camera >= rig->ncams || rig->obs[i].mark >= nm)
                return DLTCAL_EINVAL;
    }
    rep->bad_body = 0;
    if (wands && !(rig->wand_length > 0 && rig->wand_length < dltcal__inf()))
        return DLTCAL_EINVAL;
    return DLTCAL_OK;
}

/* Weights: finite, not negative, and none whose square underflows (it
 * would weigh nothing while counting as used). */
static int check_weights(const dltcal_rig *rig)
{
    for (size_t i = 0; rig->weight && i < rig->nobs; i++) {
        const double w = rig->weight[i];
        if (!(w >= 0 && w < dltcal__inf()) || (w > 0 && !(w * w >= DBL_MIN)))
            return DLTCAL_EINVAL;
    }
    return DLTCAL_OK;
}

int dltcal__rig_check(const dltcal_rig *rig, dltcal_rig_report *rep)
{
    int st = check_arrays(rig);
    if (st == DLTCAL_OK)
        st = check_bodies(rig, rep);
    if (st == DLTCAL_OK)
        st = check_weights(rig);
    if (st != DLTCAL_OK)
        return st;
    for (size_t k = 0; k < rig->ncams; k++) {
        const dltcal_lens *l = &rig->cams[k].lens;
        rep->bad_camera = k;
        if (!finite_lens(l))
            return DLTCAL_ENONFINITE;
        if (!(l->p[DLTCAL_PARAM_FX] > 0 && l->p[DLTCAL_PARAM_FY] > 0))
            return DLTCAL_EINVAL;
        const int ps = rig->cams[k].fix_pose ? dltcal__pose_check(&rig->cams[k].pose)
                                             : DLTCAL_OK;
        if (ps != DLTCAL_OK)
            return ps;
    }
    rep->bad_camera = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        const dltcal_rig_body *B = &rig->bodies[b];
        for (size_t i = B->first; i < B->first + B->n; i++)
            if (!dltcal__isfinite(rig->obs[i].q.u) ||
                !dltcal__isfinite(rig->obs[i].q.v)) {
                rep->bad_body = b;
                return DLTCAL_ENONFINITE;
            }
    }
    return DLTCAL_OK;
}

void dltcal__rig_tangents(const double d[3], double e[2][3])
{
    int k = 0;
    for (int i = 1; i < 3; i++)
        if (dltcal__fabs(d[i]) < dltcal__fabs(d[k]))
            k = i;
    double a[3] = {0, 0, 0};
    a[k] = 1;
    dltcal__cross3(d, a, e[0]);
    const double n = dltcal__norm3(e[0]);
    for (int i = 0; i < 3; i++)
        e[0][i] /= n;
    dltcal__cross3(d, e[0], e[1]);
}

int dltcal__rig_geom_of(int kind, const double x[6], double wand_length,
                        dltcal__rig_geom *g)
{
    g->kind = kind;
    g->nb = dltcal__rig_body_unknowns(kind);
    double s = 0;
    for (int k = 0; k < 6; k++) {
        g->x[k] = x[k];
        s += x[k] * 0;
    }
    if (s != 0)
        return -1;
    if (kind == DLTCAL_RIG_WAND) {
        const double n = dltcal__norm3(x + 3);
        if (!(n > 0) || !dltcal__isfinite(n))
            return -1;
        for (int k = 3; k < 6; k++)
            g->x[k] = x[k] / n;
        dltcal__rig_tangents(g->x + 3, g->e);
        g->half = 0.5 * wand_length;
    } else if (kind == DLTCAL_RIG_BOARD) {
        dltcal__rotvec_to_matrix(x, g->R);
    }
    return 0;
}

/* -[a]x into columns c0..c0+3 of dX: d(w x a)/dw. */
static void minus_cross(const double a[3], double dX[3][DLTCAL__RIG_NB], int c0)
{
    dX[0][c0] = 0;      dX[0][c0 + 1] = a[2];  dX[0][c0 + 2] = -a[1];
    dX[1][c0] = -a[2];  dX[1][c0 + 1] = 0;     dX[1][c0 + 2] = a[0];
    dX[2][c0] = a[1];   dX[2][c0 + 1] = -a[0]; dX[2][c0 + 2] = 0;
}

void dltcal__rig_mark(const dltcal__rig_geom *g, unsigned m,
                      const dltcal_point3 *board, double X[3],
                      double dX[3][DLTCAL__RIG_NB])
{
    int id = 0; /* columns 0..2 of dX: the identity (X, the centre, t) */
    if (g->kind == DLTCAL_RIG_POINT) {
        for (int k = 0; k < 3; k++)
            X[k] = g->x[k];
    } else if (g->kind == DLTCAL_RIG_WAND) {
        const double s = m ? g->half : -g->half;
        for (int k = 0; k < 3; k++)
            X[k] = g->x[k] + s * g->x[3 + k];
        for (int k = 0; dX && k < 3; k++) {
            dX[k][3] = s * g->e[0][k];
            dX[k][4] = s * g->e[1][k];
        }
    } else {
        const double b[3] = {board[m].x, board[m].y, board[m].z};
        double a[3];
        dltcal__mat3_vec((const double(*)[3])g->R, b, a);
        for (int k = 0; k < 3; k++)
            X[k] = a[k] + g->x[3 + k];
        if (dX)
            minus_cross(a, dX, 0); /* X = Rot(w) R b + t */
        id = 3;
    }
    for (int k = 0; dX && k < 3; k++)
        for (int c = 0; c < 3; c++)
            dX[k][id + c] = k == c;
}

void dltcal__rig_body_move(const dltcal__rig_geom *g, const double *dx,
                           double x[6])
{
    if (g->kind == DLTCAL_RIG_POINT) {
        for (int k = 0; k < 3; k++)
            x[k] = g->x[k] + dx[k];
        x[3] = x[4] = x[5] = 0;
    } else if (g->kind == DLTCAL_RIG_WAND) {
        double d[3];
        for (int k = 0; k < 3; k++) {
            x[k] = g->x[k] + dx[k];
            d[k] = g->x[3 + k] + dx[3] * g->e[0][k] + dx[4] * g->e[1][k];
        }
        const double n = dltcal__norm3(d);
        for (int k = 0; k < 3; k++)
            x[3 + k] = d[k] / n;
    } else {
        double R[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                R[i][j] = g->R[i][j];
        dltcal__rot_update(R, dx);
        dltcal__matrix_to_rotvec((const double(*)[3])R, x);
        for (int k = 0; k < 3; k++)
            x[3 + k] = g->x[3 + k] + dx[3 + k];
    }
}

/* X' = s R X + t, in place. */
static void move_point(const double R[3][3], const double t[3], double s,
                       double X[3])
{
    double y[3];
    dltcal__mat3_vec(R, X, y);
    for (int k = 0; k < 3; k++)
        X[k] = s * y[k] + t[k];
}

static void transform_body(dltcal_rig_body *B, const double R[3][3],
                           const double t[3], double s)
{
    if (B->kind == DLTCAL_RIG_BOARD) {
        double Rb[3][3], Rn[3][3];
        dltcal__rotvec_to_matrix(B->x, Rb);
        dltcal__mat3_mul((double(*)[3])R, Rb, Rn);
        dltcal__matrix_to_rotvec((const double(*)[3])Rn, B->x);
    } else if (B->kind == DLTCAL_RIG_WAND) {
        dltcal__mat3_vec(R, B->x + 3, B->x + 3);
    }
    move_point(R, t, s, B->kind == DLTCAL_RIG_BOARD ? B->x + 3 : B->x);
}

/* x_cam = Rc X + tc with X = R^T (X' - t) / s, the camera frame times s:
 * Rc' = Rc R^T, tc' = s tc - Rc' t. */
static void transform_camera(dltcal_rig_camera_state *c, const double R[3][3],
                             const double t[3], double s)
{
    double Rn[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Rn[i][j] = dltcal__dot3(c->pose.R[i], R[j]);
    for (int i = 0; i < 3; i++) {
        c->pose.t[i] = s * c->pose.t[i] - dltcal__dot3(Rn[i], t);
        for (int j = 0; j < 3; j++)
            c->pose.R[i][j] = Rn[i][j];
        c->sigma_centre[i] *= s;
    }
}

/* Whether every number the transform writes stays finite: each is at most
 * s times the largest of the rig's lengths (camera translations and
 * sigmas, body positions, the wand) plus |t|, R being a rotation. */
static int transform_fits(const dltcal_rig *rig, const double t[3], double s)
{
    double m = rig->wand_length;
    for (size_t k = 0; k < rig->ncams; k++)
        for (int i = 0; i < 3; i++) {
            const double a = dltcal__fabs(rig->cams[k].pose.t[i]),
                         b = dltcal__fabs(rig->cams[k].sigma_centre[i]);
            m = a > m ? a : m;
            m = b > m ? b : m;
        }
    for (size_t b = 0; b < rig->nbodies; b++) {
        const double *x = rig->bodies[b].kind == DLTCAL_RIG_BOARD ? rig->bodies[b].x + 3
                                                                   : rig->bodies[b].x;
        for (int i = 0; i < 3; i++)
            m = dltcal__fabs(x[i]) > m ? dltcal__fabs(x[i]) : m;
    }
    const double tn = dltcal__fabs(t[0]) + dltcal__fabs(t[1]) + dltcal__fabs(t[2]);
    return 2 * (s * m + tn) < DBL_MAX; /* 2: the rotation's rounding */
}

int dltcal_rig_transform(dltcal_rig *rig, const double R[3][3],
                         const double t[3], double s)
{
    if (!rig || !R || !t || !rig->cams || (rig->nbodies && !rig->bodies) ||
        !(s > 0 && s < dltcal__inf()) || !dltcal__is_rotation(R) ||
        !dltcal__isfinite(t[0] + t[1] + t[2]))
        return DLTCAL_EINVAL;
    for (size_t b = 0; b < rig->nbodies; b++)
        if (rig->bodies[b].kind == DLTCAL_RIG_BOARD && s != 1)
            return DLTCAL_EINVAL; /* the board's points fix the unit */
    if (!transform_fits(rig, t, s))
        return DLTCAL_ENONFINITE;
    for (size_t k = 0; k < rig->ncams; k++)
        transform_camera(&rig->cams[k], R, t, s);
    for (size_t b = 0; b < rig->nbodies; b++)
        transform_body(&rig->bodies[b], R, t, s);
    rig->wand_length *= s;
    return DLTCAL_OK;
}

/* The options with their defaults. Returns 0 or -1 (invalid). */
int dltcal__rig_options(const dltcal_rig_options *opt, const dltcal_rig *rig,
                        dltcal_rig_options *o)
{
    const dltcal_rig_options zero = {0};
    *o = opt ? *opt : zero;
    if (o->max_iterations < 0 || !(o->k_sigma >= 0) ||
        !(o->k_sigma < dltcal__inf()) || (o->reject_outliers && !rig->outlier))
        return -1;
    if (!o->max_iterations)
        o->max_iterations = DLTCAL_MAX_ITER;
    if (o->k_sigma == 0)
        o->k_sigma = 5;
    return 0;
}

/* The rows of the reduced system at most: 6 per free pose and each
 * camera's free intrinsics. */
size_t dltcal__rig_nfree(const dltcal_rig *rig)
{
    size_t n = 0;
    for (size_t k = 0; k < rig->ncams; k++) {
        const dltcal_rig_camera_state *s = &rig->cams[k];
        const int np = dltcal_lensmodel_nparams(s->lens.lensmodel);
        n += s->fix_pose ? 0 : 6;
        for (int a = 0; a < DLTCAL_NPARAMS; a++)
            n += (s->free >> a & 1u) && (a < np || a == DLTCAL_PARAM_SKEW);
    }
    return n;
}
