/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_schur.c: the passes over a rig's observations (see rig.h): the
 * reduced camera system by the Schur complement of the bodies, streamed
 * one body at a time; the trial of a step; the cost; the outlier marks.
 *
 * J^T J has the arrow shape [U W; W' V] with U the cameras' block (dense
 * where two cameras see the same body), V block-diagonal, a block V_b per
 * body. A pass takes the bodies in turn: it sums V_b, g_b and, for each
 * camera k that sees body b, the block W_bk (in the camera's state in the
 * workspace), factors the damped V_b = L L', and subtracts
 * (W_bk L^-T)(W_bl L^-T)' from the block (k, l) of the reduced system
 *     S = U + mu diag(U) - sum_b W_b (V_b + mu diag(V_b))^-1 W_b'
 * and adds W_bk L^-T L^-1 g_b to its right side. Nothing of a body is
 * kept when the pass moves on: memory O(cameras^2), time O(observations)
 * (times the square of the cameras that see one body). The trial pass
 * linearizes each body again to find its step from the cameras'
 *     dx_b = -(V_b + mu diag(V_b))^-1 (g_b + sum_k W_bk' dc_k),
 * (W_bk' dc_k summed observation by observation: J_b' (J_c dc)). */
/* GCC on x86-64: -O3 for this file, as for bundle.c: the products of the
 * Schur complement's blocks vectorize (the same arithmetic at any level:
 * ISO C mode contracts nothing into FMA). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) &&        \
    defined(__OPTIMIZE__) && !defined(__OPTIMIZE_SIZE__)
#pragma GCC optimize("O3")
#endif
#include "rig.h"
#include "lens.h"
#include "linalg.h"
#include "portable.h"

#define NB DLTCAL__RIG_NB
#define NC DLTCAL__RIG_NC

/* One observation, linearized: the weighted residual (projection minus
 * pixel) and its derivatives by the camera's and the body's unknowns. */
typedef struct {
    double r[2];
    double Jc[2][NC];
    double Jb[2][NB];
} obs_lin;

/* A body's block of the normal equations. */
typedef struct {
    double V[NB][NB]; /* J_b' J_b */
    double gb[NB];    /* J_b' r */
    double rb[NB];    /* the trial pass: J_b' J_c dc */
    int nb;
    int ntouched;     /* the cameras with unknowns that see it */
    unsigned char touched[DLTCAL_RIG_MAX_CAMERAS];
} body_lin;

enum { PASS_REDUCE, PASS_TRIAL };

/* The camera's rows of J for one pixel row, from dq/dy (g), y and R. */
static void camera_row(const dltcal__rig_cam *c, const double (*R)[3],
                       const double y[3], const double g[3],
                       const double *di, double w, double *Jc, double h[3])
{
    for (int k = 0; k < 3; k++)
        h[k] = R[0][k] * g[0] + R[1][k] * g[1] + R[2][k] * g[2]; /* R' g */
    int col = 0;
    for (int a = 0; a < c->nfi; a++)
        Jc[col++] = w * di[c->fi[a]];
    if (!c->posed)
        return;
    double jw[3]; /* d/dw of g . (w x y) is y x g */
    dltcal__cross3(y, g, jw);
    for (int k = 0; k < 3; k++)
        Jc[col++] = w * jw[k];
    for (int m = 0; m < c->ncentre; m++) /* y = R (X - C): dy/dC = -R */
        Jc[col++] = -w * (h[0] * c->basis[0][m] + h[1] * c->basis[1][m] +
                          h[2] * c->basis[2][m]);
}

/* Observation i of the body of geometry g through camera c (its state
 * tried, or the current one): its residual and, with jac, the Jacobians,
 * into e. Returns 1, or 0 when the point is not in front of the camera
 * (nothing written). */
static DLTCAL__NOINLINE int eval_obs(const dltcal_rig *rig,
                                     const dltcal__rig_cam *c, int try,
                                     const dltcal__rig_geom *g, size_t i,
                                     int jac, obs_lin *e)
{
    const dltcal_rig_obs *o = &rig->obs[i];
    double X[3], dX[3][NB], y[3], q[2], dp[2][3], di[2][DLTCAL_NPARAMS];
    dltcal__rig_mark(g, o->mark, rig->board, X, jac ? dX : 0);
    const double(*R)[3] = try ? c->Rt : c->R;
    const double *C = try ? c->Ct : c->C, *p = try ? c->pt : c->p;
    const double d[3] = {X[0] - C[0], X[1] - C[1], X[2] - C[2]};
    dltcal__mat3_vec(R, d, y);
    if (!(y[2] > 0))
        return 0;
    dltcal__lens_pixel(c->np, p, y, jac, q, dp, di);
    const double w = dltcal__rig_weight(rig, i);
    e->r[0] = w * (q[0] - o->q.u);
    e->r[1] = w * (q[1] - o->q.v);
    for (int row = 0; jac && row < 2; row++) {
        double h[3];
        camera_row(c, R, y, dp[row], di[row], w, e->Jc[row], h);
        for (int j = 0; j < g->nb; j++) /* dy/dX = R: dq/dX = h' */
            e->Jb[row][j] =
                w * (h[0] * dX[0][j] + h[1] * dX[1][j] + h[2] * dX[2][j]);
    }
    return 1;
}

/* The camera's part of one observation in the reduced system: U (lower
 * triangle), its diagonal d, g, and the block W of this body. */
static void add_camera(dltcal__rig_ws *ws, dltcal__rig_cam *c, int nb,
                       const obs_lin *e)
{
    const size_t n = ws->nfree, o = c->off;
    for (int a = 0; a < c->nc; a++) {
        const double j0 = e->Jc[0][a], j1 = e->Jc[1][a];
        double *row = ws->S + (o + (size_t)a) * n + o;
        for (int k = 0; k <= a; k++)
            row[k] += j0 * e->Jc[0][k] + j1 * e->Jc[1][k];
        ws->d[o + (size_t)a] += j0 * j0 + j1 * j1;
        ws->g[o + (size_t)a] += j0 * e->r[0] + j1 * e->r[1];
    }
    for (int j = 0; j < nb; j++) {
        const double b0 = e->Jb[0][j], b1 = e->Jb[1][j];
        for (int a = 0; a < c->nc; a++)
            c->W[j][a] += b0 * e->Jc[0][a] + b1 * e->Jc[1][a];
    }
}

/* The trial pass's J_b' (J_c dc) of one observation. */
static void add_step(const dltcal__rig_ws *ws, const dltcal__rig_cam *c,
                     const obs_lin *e, body_lin *L)
{
    double v[2] = {0, 0};
    for (int a = 0; a < c->nc; a++)
        for (int row = 0; row < 2; row++)
            v[row] += e->Jc[row][a] * ws->h[c->off + (size_t)a];
    for (int j = 0; j < L->nb; j++)
        L->rb[j] += e->Jb[0][j] * v[0] + e->Jb[1][j] * v[1];
}

/* The camera k's block W for body bi: zeroed at its first observation. */
static void touch(dltcal__rig_cam *c, size_t k, size_t bi, body_lin *L)
{
    if (c->stamp == bi + 1 || c->nc == 0)
        return;
    c->stamp = bi + 1;
    for (int j = 0; j < NB; j++)
        for (int a = 0; a < c->nc; a++)
            c->W[j][a] = 0;
    L->touched[L->ntouched++] = (unsigned char)k;
}

/* Body bi of geometry g linearized at the current state into L; pass
 * PASS_REDUCE adds its observations' camera parts to the reduced system,
 * PASS_TRIAL sums J_b' J_c dc into L->rb. */
static DLTCAL__NOINLINE void linearize_body(dltcal__rig_ws *ws, size_t bi,
                                            const dltcal__rig_geom *g,
                                            int pass, body_lin *L)
{
    const dltcal_rig *rig = ws->rig;
    const dltcal_rig_body *B = &rig->bodies[bi];
    L->nb = g->nb;
    L->ntouched = 0;
    for (int j = 0; j < NB; j++) {
        L->gb[j] = L->rb[j] = 0;
        for (int k = 0; k < NB; k++)
            L->V[j][k] = 0;
    }
    for (size_t i = B->first; i < B->first + B->n; i++) {
        obs_lin e;
        const size_t k = rig->obs[i].camera;
        dltcal__rig_cam *c = &ws->cam[k];
        if (!dltcal__rig_obs_used(rig, i) || !eval_obs(rig, c, 0, g, i, 1, &e))
            continue;
        for (int j = 0; j < g->nb; j++) {
            for (int l = 0; l <= j; l++)
                L->V[j][l] += e.Jb[0][j] * e.Jb[0][l] + e.Jb[1][j] * e.Jb[1][l];
            L->gb[j] += e.Jb[0][j] * e.r[0] + e.Jb[1][j] * e.r[1];
        }
        if (pass == PASS_REDUCE) {
            touch(c, k, bi, L);
            add_camera(ws, c, g->nb, &e);
        } else {
            add_step(ws, c, &e, L);
        }
    }
}

/* The Cholesky factor l (nb x nb) of V damped by mu. Returns 0 or -1. */
static int body_factor(const body_lin *L, double mu, double l[NB * NB])
{
    const int nb = L->nb;
    for (int j = 0; j < nb; j++)
        for (int k = 0; k <= j; k++)
            l[j * nb + k] = L->V[j][k] * (j == k ? 1 + mu : 1);
    return dltcal__cholesky((size_t)nb, l, 0);
}

/* x <- L^-1 x for the lower factor l (n x n). */
static void forward(int n, const double *l, double *x)
{
    for (int i = 0; i < n; i++) {
        double s = x[i];
        for (int k = 0; k < i; k++)
            s -= l[i * n + k] * x[k];
        x[i] = s / l[i * n + i];
    }
}

static int body_flat(const body_lin *L, double cost)
{
    for (int j = 0; j < L->nb; j++)
        if (dltcal__fabs(L->gb[j]) > 1e-13 * dltcal__sqrt(L->V[j][j] * cost))
            return 0;
    return 1;
}

/* W <- L^-1 W for the lower factor l (nb x nb) and the nc columns of W
 * (the camera's block, transposed): the rows in turn, each a combination
 * of the rows above it. */
static void forward_block(int nb, const double *l, int nc, double W[NB][NC])
{
    for (int i = 0; i < nb; i++) {
        for (int k = 0; k < i; k++) {
            const double f = l[i * nb + k];
            for (int a = 0; a < nc; a++)
                W[i][a] -= f * W[k][a];
        }
        const double d = l[i * nb + i];
        for (int a = 0; a < nc; a++)
            W[i][a] /= d;
    }
}

/* S_kl -= Z_k' Z_l for the blocks of cameras ck, cl (Z = L^-1 W'), the
 * lower triangle only. */
static void schur_block(dltcal__rig_ws *ws, int nb, const dltcal__rig_cam *ck,
                        const dltcal__rig_cam *cl)
{
    const size_t n = ws->nfree;
    for (int a = 0; a < ck->nc; a++) {
        double *row = ws->S + (ck->off + (size_t)a) * n + cl->off;
        const int last = cl == ck ? a + 1 : cl->nc;
        for (int j = 0; j < nb; j++) {
            const double z = ck->W[j][a];
            for (int k = 0; k < last; k++)
                row[k] -= z * cl->W[j][k];
        }
    }
}

/* The body's share of the reduced system: each touched camera's W turned
 * into Z = L^-1 W', then S_kl -= Z_k' Z_l, b_k += Z_k' L^-1 g_b. */
static DLTCAL__NOINLINE int schur_body(dltcal__rig_ws *ws, body_lin *L)
{
    double l[NB * NB], gz[NB];
    const int nb = L->nb;
    if (body_factor(L, ws->mu, l) != 0)
        return -1;
    for (int j = 0; j < nb; j++)
        gz[j] = L->gb[j];
    forward(nb, l, gz);
    for (int t = 0; t < L->ntouched; t++) {
        dltcal__rig_cam *c = &ws->cam[L->touched[t]];
        forward_block(nb, l, c->nc, c->W);
        double *b = ws->b + c->off;
        for (int j = 0; j < nb; j++)
            for (int a = 0; a < c->nc; a++)
                b[a] += c->W[j][a] * gz[j];
    }
    for (int t = 0; t < L->ntouched; t++) {
        const dltcal__rig_cam *ck = &ws->cam[L->touched[t]];
        for (int u = 0; u < L->ntouched; u++) {
            const dltcal__rig_cam *cl = &ws->cam[L->touched[u]];
            if (cl->off <= ck->off)
                schur_block(ws, nb, ck, cl);
        }
    }
    return 0;
}

int dltcal__rig_reduce(dltcal__rig_ws *ws)
{
    const dltcal_rig *rig = ws->rig;
    const size_t n = ws->nfree;
    for (size_t i = 0; i < n; i++) {
        for (size_t k = 0; k <= i; k++)
            ws->S[i * n + k] = 0;
        ws->g[i] = ws->d[i] = ws->b[i] = 0;
    }
    for (size_t k = 0; k < rig->ncams; k++)
        ws->cam[k].stamp = 0;
    ws->notflat = 0;
    for (size_t bi = 0; bi < rig->nbodies; bi++) {
        const dltcal_rig_body *B = &rig->bodies[bi];
        dltcal__rig_geom g;
        body_lin L;
        if (B->status != DLTCAL_OK)
            continue;
        if (dltcal__rig_geom_of((int)B->kind, B->x, rig->wand_length, &g) != 0)
            return -1;
        linearize_body(ws, bi, &g, PASS_REDUCE, &L);
        if (!body_flat(&L, ws->cost))
            ws->notflat = 1;
        if (schur_body(ws, &L) != 0)
            return -1;
    }
    for (size_t i = 0; i < n; i++) {
        if (dltcal__fabs(ws->g[i]) > 1e-13 * dltcal__sqrt(ws->d[i] * ws->cost))
            ws->notflat = 1;
        ws->b[i] -= ws->g[i];
        ws->S[i * n + i] += ws->mu * ws->d[i];
    }
    return 0;
}

/* The cost of body bi's observations at geometry g through the cameras'
 * trial (try) or current states; *behind counts those behind. */
static double body_cost(const dltcal__rig_ws *ws, size_t bi,
                        const dltcal__rig_geom *g, int try, size_t *behind)
{
    const dltcal_rig *rig = ws->rig;
    const dltcal_rig_body *B = &rig->bodies[bi];
    double cost = 0;
    for (size_t i = B->first; i < B->first + B->n; i++) {
        obs_lin e;
        if (!dltcal__rig_obs_used(rig, i))
            continue;
        if (eval_obs(rig, &ws->cam[rig->obs[i].camera], try, g, i, 0, &e))
            cost += e.r[0] * e.r[0] + e.r[1] * e.r[1];
        else
            ++*behind;
    }
    return cost;
}

/* Body bi's step at the current state, its trial state (in ws->obs at its
 * first observation) and that state's cost; *pred gets its part of the
 * predicted decrease. Returns 0 or -1. */
static DLTCAL__NOINLINE int body_trial(dltcal__rig_ws *ws, size_t bi,
                                       double *cost, size_t *behind,
                                       double *pred)
{
    const dltcal_rig *rig = ws->rig;
    const dltcal_rig_body *B = &rig->bodies[bi];
    dltcal__rig_geom g, gt;
    body_lin L;
    double l[NB * NB], dx[NB];
    if (dltcal__rig_geom_of((int)B->kind, B->x, rig->wand_length, &g) != 0)
        return -1;
    linearize_body(ws, bi, &g, PASS_TRIAL, &L);
    if (body_factor(&L, ws->mu, l) != 0)
        return -1;
    for (int j = 0; j < L.nb; j++)
        dx[j] = -L.gb[j] - L.rb[j];
    dltcal__cholesky_solve((size_t)L.nb, l, dx, dx);
    for (int j = 0; j < L.nb; j++)
        *pred += -L.gb[j] * dx[j] + ws->mu * L.V[j][j] * dx[j] * dx[j];
    double *xt = ws->obs + B->first * DLTCAL__RIG_OBS_DOUBLES;
    dltcal__rig_body_move(&g, dx, xt);
    if (dltcal__rig_geom_of((int)B->kind, xt, rig->wand_length, &gt) != 0) {
        *cost = dltcal__inf();
        return 0;
    }
    *cost += body_cost(ws, bi, &gt, 1, behind);
    return 0;
}

int dltcal__rig_trial(dltcal__rig_ws *ws, double *cost, size_t *behind,
                      double *pred)
{
    const dltcal_rig *rig = ws->rig;
    double pr = 0;
    for (size_t i = 0; i < ws->nfree; i++)
        pr += -ws->g[i] * ws->h[i] + ws->mu * ws->d[i] * ws->h[i] * ws->h[i];
    *cost = 0;
    *behind = 0;
    for (size_t bi = 0; bi < rig->nbodies; bi++)
        if (rig->bodies[bi].status == DLTCAL_OK &&
            body_trial(ws, bi, cost, behind, &pr) != 0)
            return -1;
    *pred = pr;
    return 0;
}

double dltcal__rig_cost(dltcal__rig_ws *ws, size_t *behind)
{
    const dltcal_rig *rig = ws->rig;
    double cost = 0;
    *behind = 0;
    for (size_t k = 0; k < rig->ncams; k++) {
        ws->cam[k].cost = 0;
        ws->cam[k].n_used = ws->cam[k].n_behind = 0;
    }
    for (size_t bi = 0; bi < rig->nbodies; bi++) {
        const dltcal_rig_body *B = &rig->bodies[bi];
        dltcal__rig_geom g;
        if (B->status != DLTCAL_OK)
            continue;
        if (dltcal__rig_geom_of((int)B->kind, B->x, rig->wand_length, &g) != 0)
            return dltcal__inf();
        for (size_t i = B->first; i < B->first + B->n; i++) {
            dltcal__rig_cam *c = &ws->cam[rig->obs[i].camera];
            obs_lin e;
            if (!dltcal__rig_obs_used(rig, i))
                continue;
            c->n_used++;
            if (eval_obs(rig, c, 0, &g, i, 0, &e)) {
                const double s = e.r[0] * e.r[0] + e.r[1] * e.r[1];
                c->cost += s;
                cost += s;
            } else {
                c->n_behind++;
                ++*behind;
            }
        }
    }
    return cost;
}

/* Each observation with a weight above 0 of the bodies taking part:
 * visit(ctx, i, front, e2), its squared error e2 (px^2) and whether it is
 * in front of its camera. */
static void each_judged(dltcal__rig_ws *ws, void (*visit)(void *, size_t, int, double),
                        void *ctx)
{
    const dltcal_rig *rig = ws->rig;
    for (size_t bi = 0; bi < rig->nbodies; bi++) {
        const dltcal_rig_body *B = &rig->bodies[bi];
        dltcal__rig_geom g;
        if (B->status != DLTCAL_OK ||
            dltcal__rig_geom_of((int)B->kind, B->x, rig->wand_length, &g) != 0)
            continue;
        for (size_t i = B->first; i < B->first + B->n; i++) {
            obs_lin e;
            if (!(dltcal__rig_weight(rig, i) > 0))
                continue;
            const int front = eval_obs(rig, &ws->cam[rig->obs[i].camera], 0, &g, i, 0, &e);
            visit(ctx, i, front, e.r[0] * e.r[0] + e.r[1] * e.r[1]);
        }
    }
}

typedef struct {
    double *err2;
    size_t stride;
} errors_ctx;

static void record_error(void *ctx, size_t i, int front, double e2)
{
    errors_ctx *c = ctx;
    if (front)
        c->err2[i * c->stride] = e2;
}

void dltcal__rig_errors(dltcal__rig_ws *ws, double *err2, size_t stride)
{
    for (size_t i = 0; i < ws->rig->nobs; i++)
        err2[i * stride] = dltcal__inf() - dltcal__inf();
    errors_ctx c = {err2, stride};
    each_judged(ws, record_error, &c);
}

size_t dltcal__rig_classify(dltcal__rig_ws *ws, double limit)
{
    double each[DLTCAL_RIG_MAX_CAMERAS];
    for (size_t k = 0; k < ws->rig->ncams; k++)
        each[k] = limit;
    return dltcal__rig_classify_each(ws, each);
}

typedef struct {
    dltcal__rig_ws *ws;
    const double *limit;
    size_t changed;
} classify_ctx;

static void judge_obs(void *ctx, size_t i, int front, double e2)
{
    classify_ctx *c = ctx;
    const dltcal_rig *rig = c->ws->rig;
    const size_t k = rig->obs[i].camera;
    dltcal__rig_cam *cam = &c->ws->cam[k];
    const unsigned char out = !(front && e2 <= c->limit[k] * c->limit[k]);
    cam->n_judged++;
    cam->n_cut_behind += !front;
    c->changed += rig->outlier[i] != out;
    rig->outlier[i] = out;
}

size_t dltcal__rig_classify_each(dltcal__rig_ws *ws, const double *limit)
{
    for (size_t k = 0; k < ws->rig->ncams; k++)
        ws->cam[k].n_judged = ws->cam[k].n_cut_behind = 0;
    classify_ctx c = {ws, limit, 0};
    each_judged(ws, judge_obs, &c);
    return c.changed;
}
