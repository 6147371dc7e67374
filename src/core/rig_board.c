/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_board.c: the start of a rig of boards (see rig.h).
 *
 * Each view (a camera's observations of one board at one instant, at least
 * DLTCAL__RIG_MIN_VIEW marks) gives the board's pose in that camera by
 * calibrated resection on its rays (a flat board through its homography,
 * a rigid 3D target by the DLT: dltcal__resect). Two cameras that see the
 * same instants are related by the median, component by component, of the
 * relative poses those instants give (quaternions on one side of the
 * first; a few bad views move a median by a rank each), weighed by how
 * many instants they share. The maximum spanning tree poses the cameras
 * from the heaviest pair; each board is posed from the camera that sees
 * the most of its marks. The workspace's observation area holds the rays
 * (2 doubles an observation), the resection's input or a pair's list of
 * shared views (5), the views (3: a view is 9 doubles and has 4
 * observations at least). */
#include <stdint.h>
#include "rig.h"
#include "rig_geometry.h"
#include "linalg.h"
#include "portable.h"

/* A view, kept in the workspace: its body and camera (as doubles, in the
 * order they are made: by body, then camera), the board's pose in the
 * camera as a rotation vector and a translation, its marks. */
typedef struct {
    double body, camera, r[3], t[3], n;
} view;

typedef struct {
    dltcal__rig_start *s;
    view *v;          /* [nv] */
    size_t nv;
    size_t (*list)[2]; /* a pair's shared views (camera a's, camera b's) */
} boards;

static double nan_value(void)
{
    return dltcal__inf() - dltcal__inf();
}

/* The view of camera k of body b, or SIZE_MAX (a binary search). */
static size_t find_view(const boards *B, size_t b, size_t k)
{
    size_t lo = 0, hi = B->nv;
    const double key = (double)b * DLTCAL_RIG_MAX_CAMERAS + (double)k;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        const double m = B->v[mid].body * DLTCAL_RIG_MAX_CAMERAS + B->v[mid].camera;
        if (m == key)
            return mid;
        if (m < key)
            lo = mid + 1;
        else
            hi = mid;
    }
    return SIZE_MAX;
}

/* Camera k's view of body b: the board's pose by resection on its rays.
 * Returns 1 if it makes a view (into *v). */
static DLTCAL__NOINLINE int make_view(const dltcal__rig_start *s, size_t b,
                                      size_t k, view *v)
{
    const dltcal_rig *rig = s->rig;
    const dltcal_rig_body *B = &rig->bodies[b];
    dltcal_point3 *X = (dltcal_point3 *)(void *)s->mark; /* the free area */
    size_t n = 0;
    for (size_t i = B->first; i < B->first + B->n; i++)
        n += rig->obs[i].camera == k && s->ray[i].u == s->ray[i].u;
    if (n < DLTCAL__RIG_MIN_VIEW)
        return 0;
    dltcal_point2 *x = (dltcal_point2 *)(void *)((double *)(void *)s->mark + 3 * n);
    n = 0;
    for (size_t i = B->first; i < B->first + B->n; i++)
        if (rig->obs[i].camera == k && s->ray[i].u == s->ray[i].u) {
            X[n] = rig->board[rig->obs[i].mark];
            x[n++] = s->ray[i];
        }
    dltcal_pose pose;
    if (dltcal__resect(n, X, x, &pose) != DLTCAL_OK)
        return 0;
    v->body = (double)b;
    v->camera = (double)k;
    dltcal__matrix_to_rotvec((const double(*)[3])pose.R, v->r);
    for (int i = 0; i < 3; i++)
        v->t[i] = pose.t[i];
    v->n = (double)n;
    return 1;
}

/* Every view, in the last 3 doubles per observation of the area. */
static void make_views(boards *B)
{
    const dltcal__rig_start *s = B->s;
    const dltcal_rig *rig = s->rig;
    B->v = (view *)(void *)(s->scratch + 2 * rig->nobs);
    B->nv = 0;
    for (size_t b = 0; b < rig->nbodies; b++) {
        if (rig->bodies[b].kind != DLTCAL_RIG_BOARD)
            continue;
        for (size_t k = 0; k < rig->ncams; k++)
            B->nv += make_view(s, b, k, &B->v[B->nv]);
    }
}

/* The relative pose camera b from camera a of one instant: x_b = R x_a + t
 * from the board's poses in both, as a quaternion q (w >= 0) and t. */
static void instant(const boards *B, const size_t ids[2], double q[4], double t[3])
{
    const view *va = &B->v[ids[0]], *vb = &B->v[ids[1]];
    double Ra[3][3], Rb[3][3], R[3][3];
    dltcal__rotvec_to_matrix(va->r, Ra);
    dltcal__rotvec_to_matrix(vb->r, Rb);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[i][j] = dltcal__dot3(Rb[i], Ra[j]); /* Rb Ra' */
    for (int i = 0; i < 3; i++)
        t[i] = vb->t[i] - dltcal__dot3(R[i], va->t);
    dltcal__matrix_to_quat((const double(*)[3])R, q);
}

/* A pair's component c of the instants' relative poses (0..3 the
 * quaternion on the side of the first instant's, 4..6 t). */
typedef struct {
    const boards *B;
    size_t n;
    int c;
    double q0[4];
} comp_ctx;

static double component_at(const void *ctx, size_t i)
{
    const comp_ctx *x = ctx;
    double q[4], t[3];
    instant(x->B, x->B->list[i], q, t);
    const double side = q[0] * x->q0[0] + q[1] * x->q0[1] + q[2] * x->q0[2] +
                        q[3] * x->q0[3] < 0 ? -1 : 1;
    return x->c < 4 ? side * q[x->c] : t[x->c - 4];
}

/* The relation of cameras a < b: the instants both see, the median of
 * their relative poses. */
static DLTCAL__NOINLINE void pair_relation(boards *B, size_t a, size_t b)
{
    dltcal__rig_start *s = B->s;
    const dltcal_rig *rig = s->rig;
    dltcal__rig_pair *p = dltcal__rig_pair_of(s, a, b);
    size_t n = 0;
    p->shared = p->wand = 0;
    p->status = DLTCAL_ETOOFEW;
    p->weight = 0;
    for (size_t j = 0; j < rig->nbodies; j++) {
        const size_t ia = find_view(B, j, a), ib = find_view(B, j, b);
        if (ia != SIZE_MAX && ib != SIZE_MAX) {
            B->list[n][0] = ia;
            B->list[n++][1] = ib;
        }
    }
    if (n == 0)
        return;
    comp_ctx x = {B, n, 0, {0, 0, 0, 0}};
    double t0[3], m[7];
    instant(B, B->list[0], x.q0, t0);
    for (x.c = 0; x.c < 7; x.c++)
        if (dltcal__median(n, component_at, &x, &m[x.c], 0) != DLTCAL_OK)
            return;
    const double w = dltcal__sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2] + m[3] * m[3]);
    if (!(w > 0))
        return;
    dltcal__quat_to_rot(m[0], m[1], m[2], m[3], p->R);
    for (int i = 0; i < 3; i++)
        p->t[i] = m[4 + i];
    p->shared = n;
    p->weight = (double)n;
    p->status = DLTCAL_OK;
}

/* Board b's pose from the placed camera that sees most of its marks
 * (ties: the lowest): X_world = Rc' (R_cb X + t_cb - t_c). */
static void board_pose(const boards *B, size_t b)
{
    const dltcal__rig_start *s = B->s;
    dltcal_rig *rig = s->rig;
    dltcal_rig_body *body = &rig->bodies[b];
    size_t best = SIZE_MAX;
    for (size_t k = 0; k < rig->ncams; k++) {
        const size_t v = find_view(B, b, k);
        if (v != SIZE_MAX && (best == SIZE_MAX || B->v[v].n > B->v[best].n))
            best = v;
    }
    body->status = best == SIZE_MAX ? DLTCAL_EUNSEEN : DLTCAL_OK;
    if (best == SIZE_MAX) {
        for (int i = 0; i < 6; i++)
            body->x[i] = nan_value();
        return;
    }
    const view *v = &B->v[best];
    const dltcal_pose *P = &rig->cams[(size_t)v->camera].pose;
    double Rcb[3][3], R[3][3], d[3];
    dltcal__rotvec_to_matrix(v->r, Rcb);
    for (int i = 0; i < 3; i++) {
        d[i] = v->t[i] - P->t[i];
        for (int j = 0; j < 3; j++) {
            R[i][j] = 0;
            for (int k = 0; k < 3; k++)
                R[i][j] += P->R[k][i] * Rcb[k][j];
        }
    }
    dltcal__matrix_to_rotvec((const double(*)[3])R, body->x);
    for (int i = 0; i < 3; i++)
        body->x[3 + i] = P->R[0][i] * d[0] + P->R[1][i] * d[1] + P->R[2][i] * d[2];
}

/* The cameras placed along the tree from the heaviest pair. Returns
 * DLTCAL_OK, or DLTCAL_ETOOFEW with the first camera left out. */
static int place(boards *B)
{
    dltcal__rig_start *s = B->s;
    dltcal_rig *rig = s->rig;
    size_t a, b, c, p;
    for (size_t k = 0; k < rig->ncams; k++)
        s->placed[k] = 0;
    if (!dltcal__rig_best_pair(s, &a, &b)) {
        s->rep->bad_camera = 0;
        return DLTCAL_ETOOFEW;
    }
    dltcal__rig_place_first(s, a);
    c = b;
    p = a;
    do {
        dltcal__rig_pose_along(s, p, c, 1);
        s->placed[c] = 1;
        s->parent[c] = (unsigned char)p;
    } while (dltcal__rig_next_edge(s, &c, &p));
    for (size_t k = 0; k < rig->ncams; k++)
        if (!s->placed[k]) {
            s->rep->bad_camera = k;
            return DLTCAL_ETOOFEW;
        }
    return DLTCAL_OK;
}

int dltcal__rig_start_boards(dltcal__rig_start *s)
{
    dltcal_rig *rig = s->rig;
    boards B = {s, 0, 0, 0};
    make_views(&B);
    B.list = (size_t(*)[2])(void *)s->mark;
    for (size_t k = 0; k < rig->ncams; k++) {
        size_t views = 0;
        for (size_t b = 0; b < rig->nbodies; b++)
            views += find_view(&B, b, k) != SIZE_MAX;
        if (views == 0) {
            s->rep->bad_camera = k;
            return DLTCAL_ETOOFEW; /* no board seen well enough */
        }
    }
    for (size_t a = 0; a < rig->ncams; a++)
        for (size_t b = a + 1; b < rig->ncams; b++)
            pair_relation(&B, a, b);
    s->rep->ncomponents = dltcal__rig_components(s, 1, 0);
    if (s->rep->ncomponents > 1)
        return DLTCAL_EDISCONNECTED;
    const int st = place(&B);
    if (st != DLTCAL_OK)
        return st;
    for (size_t b = 0; b < rig->nbodies; b++)
        if (rig->bodies[b].kind == DLTCAL_RIG_BOARD)
            board_pose(&B, b);
    dltcal__rig_to_frame(s, 1, 0);
    return DLTCAL_OK;
}
