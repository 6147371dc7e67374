/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_graph.c: the camera graph of the rig's start (see rig.h): the pair
 * table, the groups of cameras (union-find, no recursion), the maximum
 * spanning tree grown one edge at a time (Prim's, deterministic ties),
 * poses along its edges, the move into the world's frame. */
#include "rig.h"
#include "linalg.h"
#include "portable.h"

size_t dltcal__rig_pair_index(size_t n, size_t a, size_t b)
{
    return a * (2 * n - a - 1) / 2 + (b - a - 1);
}

dltcal__rig_pair *dltcal__rig_pair_of(const dltcal__rig_start *s, size_t a,
                                      size_t b)
{
    const size_t n = s->rig->ncams;
    return a < b ? &s->pair[dltcal__rig_pair_index(n, a, b)]
                 : &s->pair[dltcal__rig_pair_index(n, b, a)];
}

/* The root of k's group: its lowest camera (paths halved on the way). */
static size_t root(unsigned char *uf, size_t k)
{
    while (uf[k] != k) {
        uf[k] = uf[uf[k]];
        k = uf[k];
    }
    return k;
}

static void unite(unsigned char *uf, size_t a, size_t b)
{
    a = root(uf, a);
    b = root(uf, b);
    if (a < b)
        uf[b] = (unsigned char)a;
    else if (b < a)
        uf[a] = (unsigned char)b;
}

/* The joins the caller adds: camera c into another group, until none. */
static void add_joins(const dltcal__rig_start *s, unsigned char *uf,
                      int (*join)(const dltcal__rig_start *, size_t,
                                  dltcal__rig_mask))
{
    const size_t n = s->rig->ncams;
    int changed = 1;
    while (changed) {
        changed = 0;
        for (size_t c = 0; c < n; c++)
            for (size_t g = 0; g < n; g++) {
                if (root(uf, g) != g || root(uf, c) == g)
                    continue;
                dltcal__rig_mask members = 0;
                for (size_t k = 0; k < n; k++)
                    if (root(uf, k) == g)
                        members |= (dltcal__rig_mask)1 << k;
                if (join(s, c, members)) {
                    unite(uf, c, g);
                    changed = 1;
                }
            }
    }
}

int dltcal__rig_components(dltcal__rig_start *s, size_t least,
                           int (*join)(const dltcal__rig_start *s, size_t c,
                                       dltcal__rig_mask members))
{
    dltcal_rig *rig = s->rig;
    const size_t n = rig->ncams;
    unsigned char uf[DLTCAL_RIG_MAX_CAMERAS], label[DLTCAL_RIG_MAX_CAMERAS];
    for (size_t k = 0; k < n; k++)
        uf[k] = (unsigned char)k;
    for (size_t a = 0; a < n; a++)
        for (size_t b = a + 1; b < n; b++)
            if (dltcal__rig_pair_of(s, a, b)->shared >= least)
                unite(uf, a, b);
    if (join)
        add_joins(s, uf, join);
    int groups = 0;
    for (size_t k = 0; k < n; k++) {
        const size_t r = root(uf, k);
        if (r == k)
            label[k] = (unsigned char)groups++;
        rig->cams[k].component = label[r];
    }
    return groups;
}

static int related(const dltcal__rig_pair *p)
{
    return p->status == DLTCAL_OK && p->weight > 0;
}

int dltcal__rig_best_pair(const dltcal__rig_start *s, size_t *a, size_t *b)
{
    const size_t n = s->rig->ncams;
    double best = 0;
    int found = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++) {
            const dltcal__rig_pair *p = dltcal__rig_pair_of(s, i, j);
            if (related(p) && p->weight > best) {
                best = p->weight;
                *a = i;
                *b = j;
                found = 1;
            }
        }
    return found;
}

int dltcal__rig_next_edge(const dltcal__rig_start *s, size_t *c, size_t *p)
{
    const size_t n = s->rig->ncams;
    double best = 0;
    int found = 0;
    for (size_t i = 0; i < n; i++) {
        if (s->placed[i])
            continue;
        for (size_t j = 0; j < n; j++) {
            const dltcal__rig_pair *e = dltcal__rig_pair_of(s, i, j);
            if (j == i || !s->placed[j] || !related(e) || !(e->weight > best))
                continue;
            best = e->weight;
            *c = i;
            *p = j;
            found = 1;
        }
    }
    return found;
}

void dltcal__rig_place_first(dltcal__rig_start *s, size_t a)
{
    dltcal_pose *pose = &s->rig->cams[a].pose;
    for (int i = 0; i < 3; i++) {
        pose->t[i] = 0;
        for (int j = 0; j < 3; j++)
            pose->R[i][j] = i == j;
    }
    s->placed[a] = 1;
    s->parent[a] = (unsigned char)a;
}

void dltcal__rig_pose_along(const dltcal__rig_start *s, size_t p, size_t c,
                            double scale)
{
    const dltcal__rig_pair *e = dltcal__rig_pair_of(s, p, c);
    double R[3][3], t[3]; /* x_c = R x_p + t */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            R[i][j] = p < c ? e->R[i][j] : e->R[j][i];
        t[i] = p < c ? scale * e->t[i] : 0;
    }
    if (p > c) /* x_p = E x_c + u: x_c = E' x_p - E' u */
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                t[i] -= scale * e->R[j][i] * e->t[j];
    const dltcal_pose *P = &s->rig->cams[p].pose;
    dltcal_pose *C = &s->rig->cams[c].pose;
    for (int i = 0; i < 3; i++) {
        C->t[i] = t[i];
        for (int j = 0; j < 3; j++) {
            C->R[i][j] = 0;
            for (int k = 0; k < 3; k++)
                C->R[i][j] += R[i][k] * P->R[k][j];
            C->t[i] += R[i][j] * P->t[j];
        }
    }
}

/* A board's pose (board to world) moved by X' = Q X + u. */
static void move_board(dltcal_rig_body *B, const double Q[3][3], const double u[3])
{
    double Rb[3][3], R[3][3], t[3];
    dltcal__rotvec_to_matrix(B->x, Rb);
    dltcal__mat3_mul((double(*)[3])Q, Rb, R);
    dltcal__mat3_vec(Q, B->x + 3, t);
    dltcal__matrix_to_rotvec((const double(*)[3])R, B->x);
    for (int i = 0; i < 3; i++)
        B->x[3 + i] = t[i] + u[i];
}

void dltcal__rig_to_frame(dltcal__rig_start *s, double scale, int marks)
{
    dltcal_rig *rig = s->rig;
    const dltcal_pose *r = &rig->cams[s->ref].pose, *ref_pose = &s->given[s->ref];
    double Q[3][3], u[3]; /* X' = scale Q X + u */
    for (int i = 0; i < 3; i++) {
        u[i] = 0;
        for (int j = 0; j < 3; j++) {
            Q[i][j] = 0;
            for (int k = 0; k < 3; k++)
                Q[i][j] += ref_pose->R[k][i] * r->R[k][j];
            u[i] += ref_pose->R[j][i] * (scale * r->t[j] - ref_pose->t[j]);
        }
    }
    for (size_t c = 0; c < rig->ncams; c++) {
        dltcal_pose *P = &rig->cams[c].pose;
        double R[3][3], t[3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                R[i][j] = dltcal__dot3(P->R[i], Q[j]); /* R Q' */
        for (int i = 0; i < 3; i++) {
            t[i] = scale * P->t[i] - dltcal__dot3(R[i], u);
            for (int j = 0; j < 3; j++)
                P->R[i][j] = R[i][j];
        }
        for (int i = 0; i < 3; i++)
            P->t[i] = t[i];
    }
    for (size_t b = 0; b < rig->nbodies; b++)
        if (rig->bodies[b].kind == DLTCAL_RIG_BOARD &&
            rig->bodies[b].status == DLTCAL_OK)
            move_board(&rig->bodies[b], (const double(*)[3])Q, u); /* scale 1 */
    for (size_t i = 0; marks && i < rig->nobs; i++) {
        dltcal_point3 *m = &s->mark[i];
        const double X[3] = {m->x, m->y, m->z};
        double Y[3];
        dltcal__mat3_vec((const double(*)[3])Q, X, Y);
        m->x = scale * Y[0] + u[0];
        m->y = scale * Y[1] + u[1];
        m->z = scale * Y[2] + u[2];
    }
}
