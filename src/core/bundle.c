/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* bundle.c: Levenberg-Marquardt over shared intrinsics and per-view poses
 * (see bundle.h).
 *
 * The parameters are the free intrinsics a (at most 13) and, per view with
 * a free pose, a rotation increment w (left-multiplied, in the camera
 * frame) and the translation tc of x_cam = R (X - c) + tc, c being the
 * view's centroid. J^T J has the arrow shape
 *     [ U    W_1 ... W_m ]
 *     [ W_1' V_1         ]
 *     [ ...      ...     ]
 *     [ W_m'         V_m ]
 * with U (a x a) summed over all views and V_j (6 x 6), W_j (a x 6) kept
 * in each view's work_. A step solves the reduced system
 *     (U - sum W_j V_j^-1 W_j') da = -g_a + sum W_j V_j^-1 g_j
 * and then each dp_j = V_j^-1 (-g_j - W_j' da): the memory is O(views),
 * never O(points), and no frame holds more than one 13 x 13 matrix. */
/* GCC on x86-64: -O3 for this file, whatever the build's level: at -O2
 * GCC neither unrolls the small inner loops of the per-point Jacobian nor
 * then vectorizes the loop over a chunk's points (the AVX-512 clone runs it
 * eight points at a time). The arithmetic is the same at any level (ISO C
 * mode: no contraction into FMA), so the answers are too. Firmware builds
 * keep their own level, for size. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) &&        \
    defined(__OPTIMIZE__) && !defined(__OPTIMIZE_SIZE__)
#pragma GCC optimize("O3")
#endif
#include "bundle.h"
#include "damping.h"
#include "lens.h"
#include "linalg.h"
#include "portable.h"

#define NA DLTCAL_NPARAMS       /* most intrinsics */

/* On 64-bit hosts the passes over the points are compiled once per lens
 * model (the number of intrinsics a constant: loops unrolled, absent
 * coefficients gone); firmware keeps one copy, for its code budget. */
#if defined(__x86_64__) || defined(__aarch64__)
#define SPECIALIZE 1
#else
#define SPECIALIZE 0
#endif
#define NPACK(m) ((m) * ((m) + 1) / 2)

/* The rational model's own steps and damping (projective_step, damping):
 * the firmware programs (-Os off x86-64) keep damping.h's rule and plain
 * steps for every model: the pinhole program has no room for them, and
 * none of them refines the rational model. */
#if defined(__OPTIMIZE_SIZE__) && !defined(__x86_64__)
#define VALLEY 0
#else
#define VALLEY 1
#endif

/* One point evaluated: pixel, depth, and optionally the Jacobians. */
typedef struct {
    double q[2];
    double z;
    double y[3];              /* R (X - c): the point before translation */
    double dp[2][3];          /* d(u, v) / d(camera point) */
    double di[2][NA];         /* d(u, v) / d(intrinsics), all 13 */
} pt_eval;

/* The pixel of the camera-frame point xc, and with jac its Jacobians, into
 * e (all but e->y and e->z). */
DLTCAL__INLINE void project_point(int np, const double *p, const double xc[3],
                                  int jac, pt_eval *e)
{
    dltcal__lens_pixel(np, p, xc, jac, e->q, e->dp, e->di);
}

/* World point X (given relative to the centre c as d) into the camera:
 * e->y = R d, and xc (out) = e->y + tc, e->z its depth. */
DLTCAL__INLINE void camera_point(const double R[3][3], const double tc[3],
                                 const double d[3], double xc[3], pt_eval *e)
{
    dltcal__mat3_vec(R, d, e->y);
    for (int k = 0; k < 3; k++)
        xc[k] = e->y[k] + tc[k];
    e->z = xc[2];
}

DLTCAL__INLINE void eval_point(int np, const double *p,
                               const double R[3][3], const double tc[3],
                               const double c[3], const dltcal_point3 *X,
                               int jac, pt_eval *e)
{
    const double d[3] = {X->x - c[0], X->y - c[1], X->z - c[2]};
    double xc[3];
    camera_point(R, tc, d, xc, e);
    project_point(np, p, xc, jac, e);
}

/* The parameter map: which intrinsics the solver moves, and where. */
typedef struct {
    dltcal_lensmodel model;   /* lens model */
    int np;                   /* its number of intrinsics */
    int nf, fi[NA];           /* the free intrinsics, by index */
    int projective;           /* steps by projective_step */
} pmap;

static int used(const dltcal_lens_view *v)
{
    return v->status == DLTCAL_OK;
}

static int pose_free(const dltcal_lens_view *v)
{
    return used(v) && !v->fix_pose;
}

static int point_used(const dltcal_lens_view *v, size_t i)
{
    return !v->outlier || !v->outlier[i];
}

static double weight(const dltcal_lens_view *v, size_t i)
{
    return v->weight ? v->weight[i] : 1.0;
}

/* Jacobian rows are staged BCHUNK points (2 BCHUNK rows: every point's u,
 * then every point's v) at a time, one array per column, so that each
 * entry of J^T J is a dot product over the rows that the compiler
 * vectorizes (BLANES independent partial sums, no reassociation).
 * Missing points are rows of zeros. The rows themselves are computed for
 * the whole chunk in one loop without branches, which vectorizes too: the
 * same operations in the same order on every instruction set, lane by
 * lane, so every clone gives the same numbers. */
#if defined(__x86_64__)
#define BCHUNK 32
#else
#define BCHUNK 2 /* firmware: the chunk is 0.6 KiB of stack */
#endif
#define BROWS (2 * BCHUNK)
/* The partial sums of a dot product over a chunk's rows: row r goes to
 * lane r % BLANES. On x86-64 as many as an AVX-512 register holds: with
 * fewer, GCC's AVX-512 clone folds the wider vector into the lanes one
 * element at a time (in order, as it must without reassociation), a
 * chain of scalar additions that took most of the linearization's time. */
#if defined(__x86_64__)
#define BLANES 8
#else
#define BLANES DLTCAL_LANES
#endif

typedef struct {
    double j[NA + 6][BROWS]; /* every intrinsic by its index, then w, tc */
    double r[BROWS];
} jchunk;

/* A chunk's points, relative to the view's centre, their weights, and 1
 * for each point used (0 for the others and for the padding). */
typedef struct {
    double d[3][BCHUNK], u[BCHUNK], v[BCHUNK], w[BCHUNK], m[BCHUNK];
} pchunk;

/* Points [start, start + BCHUNK) of view v into pc; full (a constant
 * where it is called): all of them exist. */
DLTCAL__INLINE void load_span(const dltcal_lens_view *v, size_t start,
                              int full, pchunk *pc)
{
    const double *c = v->work_.c;
    for (int s = 0; s < BCHUNK; s++) {
        const size_t i = start + (size_t)s;
        const int in = full || i < v->n;
        const dltcal_point3 *X = &v->world[in ? i : 0];
        const dltcal_point2 *q = &v->image[in ? i : 0];
        pc->d[0][s] = X->x - c[0];
        pc->d[1][s] = X->y - c[1];
        pc->d[2][s] = X->z - c[2];
        pc->u[s] = q->u;
        pc->v[s] = q->v;
        pc->m[s] = in && point_used(v, i);
        pc->w[s] = in ? weight(v, i) : 0;
    }
}

/* Points [start, start + BCHUNK) of view v into pc: the loop over a
 * whole chunk without the test of the end. */
DLTCAL__INLINE void load_points(const dltcal_lens_view *v, size_t start,
                                pchunk *pc)
{
    if (start + BCHUNK <= v->n)
        load_span(v, start, 1, pc);
    else
        load_span(v, start, 0, pc);
}

/* Statistics of one view's residuals. */
typedef struct {
    double cost, max_sq;
    size_t max_index, behind, n;
} view_stats;

/* Point s of a chunk in the camera (e->y, e->z) and, with jac, projected
 * with its Jacobians; *ok (out) 1 if it is used and in front, else 0. A
 * point not used or behind is projected as (0, 0, 1), so that no lane
 * computes a non-finite number. Selects as arithmetic (exact: xc is
 * finite), no control flow: the loops over a chunk vectorize. */
DLTCAL__INLINE void chunk_point(int np, const double R[3][3], const double tc[3],
                                const double *p, const pchunk *pc, int s,
                                int jac, pt_eval *e, double *ok)
{
    double xc[3];
    const double d[3] = {pc->d[0][s], pc->d[1][s], pc->d[2][s]};
    camera_point(R, tc, d, xc, e);
    *ok = pc->m[s] * (double)(e->z > 0);
    const double one[3] = {*ok * xc[0], *ok * xc[1], *ok * xc[2] + (1 - *ok)};
    project_point(np, p, one, jac, e);
}

/* The residuals of view v under intrinsics p and pose (R, tc), for a lens
 * model of np intrinsics (a constant where it is called): each chunk's
 * squared errors in one loop that vectorizes, then added up in the points'
 * order. */
DLTCAL__INLINE void residuals_np(int np, const dltcal_lens_view *v,
                                 const double *p, const double R[3][3],
                                 const double tc[3], view_stats *st)
{
    view_stats t = {0, -1, 0, 0, 0};
    pchunk pc;
    double e2[BCHUNK], back[BCHUNK];
    for (size_t start = 0; start < v->n; start += BCHUNK) {
        load_points(v, start, &pc);
        for (int s = 0; s < BCHUNK; s++) {
            pt_eval e;
            double ok;
            chunk_point(np, R, tc, p, &pc, s, 0, &e, &ok);
            const double du = e.q[0] - pc.u[s], dv = e.q[1] - pc.v[s];
            e2[s] = ok * (pc.w[s] * pc.w[s] * (du * du + dv * dv));
            back[s] = pc.m[s] - ok;
        }
        for (int s = 0; s < BCHUNK && start + (size_t)s < v->n; s++) {
            t.n += pc.m[s] != 0;
            t.behind += back[s] != 0;
            t.cost += e2[s];
            if (pc.m[s] != 0 && back[s] == 0 && e2[s] > t.max_sq) {
                t.max_sq = e2[s];
                t.max_index = start + (size_t)s;
            }
        }
    }
    if (t.max_sq < 0)
        t.max_sq = 0;
    *st = t;
}

void dltcal__bundle_residuals(const pmap *L, const dltcal_lens_view *v,
                              const double *p, const double R[3][3],
                              const double tc[3], view_stats *st);
DLTCAL__HOT void dltcal__bundle_residuals(const pmap *L,
                                          const dltcal_lens_view *v,
                                          const double *p, const double R[3][3],
                                          const double tc[3], view_stats *st)
{
#if SPECIALIZE
    switch (L->np) {
    case 4: residuals_np(4, v, p, R, tc, st); break;
    case 8: residuals_np(8, v, p, R, tc, st); break;
    case 9: residuals_np(9, v, p, R, tc, st); break;
    default: residuals_np(12, v, p, R, tc, st); break;
    }
#else
    residuals_np(L->np, v, p, R, tc, st);
#endif
}

/* Keep a view's residual statistics in its work_. */
static void keep_stats(dltcal_lens_work_ *w, const view_stats *s)
{
    w->cost = s->cost;
    w->max_sq = s->max_sq;
    w->max_index = s->max_index;
    w->n_behind = s->behind;
    w->n_used = s->n;
}

/* Total cost of the trial (try != 0: the views' Rtry/tctry) or current
 * state, and the points behind; each view's statistics kept in its work_
 * (finish_views uses them when this state is the one kept). */
static double total_cost(const pmap *L, size_t nviews,
                         dltcal_lens_view *views, const double *p, int try,
                         size_t *behind)
{
    double cost = 0;
    *behind = 0;
    for (size_t j = 0; j < nviews; j++) {
        dltcal_lens_view *v = &views[j];
        if (!used(v))
            continue;
        dltcal_lens_work_ *w = &v->work_;
        view_stats s;
        dltcal__bundle_residuals(L, v, p,
                                 (const double(*)[3])(try ? w->Rtry : w->R),
                                 try ? w->tctry : w->tc, &s);
        keep_stats(w, &s);
        cost += s.cost;
        *behind += s.behind;
    }
    return cost;
}

/* The rows of a chunk where a column can be nonzero: the u rows (the
 * first BCHUNK), the v rows (the last BCHUNK), or both. u does not depend
 * on fy or cy, nor v on fx, cx or the skew (lens.h, project_point): those
 * entries are exactly zero, so leaving them out of a dot product changes
 * no bit of it (each lane's sum, from +0, is the same with or without
 * its +-0 terms). */
enum { ROWS_U = 1, ROWS_V = 2, ROWS_ALL = 3 };

static int column_rows(int k)
{
    switch (k) {
    case DLTCAL_PARAM_FX: case DLTCAL_PARAM_CX: case DLTCAL_PARAM_SKEW:
        return ROWS_U;
    case DLTCAL_PARAM_FY: case DLTCAL_PARAM_CY:
        return ROWS_V;
    default:
        return ROWS_ALL;
    }
}

/* Where a view's dot products are summed (accumulate): BLANES partial
 * sums for each entry of U, ga, W, V and g, kept over the whole view and
 * added up once at its end (lanes_fold). Folding them into the entries
 * after every chunk, 8 dependent additions for each of the 200 or so
 * entries, took as many operations as the products themselves. With one
 * lane (firmware) the sums are the entries themselves: no copy, and no
 * 1.7 KiB of lanes in a frame the budget holds to 2 KiB. */
#define NSUMS (NPACK(NA) + NA + NA * 6 + 21 + 6)
typedef struct {
    double *U, *ga, *W, *V, *g; /* BLANES doubles per entry */
} sums;

/* x . y over the rows of rows (ROWS_*) added to the BLANES partial sums
 * at s: row r to lane r % BLANES. */
DLTCAL__INLINE void dot_add(const double *restrict x, const double *restrict y,
                            int rows, double *restrict s)
{
    const int lo = rows & ROWS_U ? 0 : BCHUNK;
    const int hi = rows & ROWS_V ? BROWS : BCHUNK;
    for (int r = lo; r < hi; r += BLANES)
        for (int l = 0; l < BLANES; l++)
            s[l] += x[r + l] * y[r + l];
}

/* Add a chunk to the sums of U, ga (the nf free intrinsics fi, their rows
 * fr) and, with posed, of the view's W, V and g. Entries whose columns
 * share no rows are exactly zero and left as they are. */
DLTCAL__INLINE void accumulate(const jchunk *restrict c, int nf,
                               const int *fi, const int *fr, int posed,
                               const sums *restrict s)
{
    int k = 0;
    for (int a = 0; a < nf; a++) {
        for (int b = a; b < nf; b++, k++)
            if (fr[a] & fr[b])
                dot_add(c->j[fi[a]], c->j[fi[b]], fr[a] & fr[b], s->U + k * BLANES);
        dot_add(c->j[fi[a]], c->r, fr[a], s->ga + a * BLANES);
    }
    if (!posed)
        return;
    for (int a = 0; a < nf; a++)
        for (int b = 0; b < 6; b++)
            dot_add(c->j[fi[a]], c->j[NA + b], fr[a], s->W + (a * 6 + b) * BLANES);
    k = 0;
    for (int a = 0; a < 6; a++) {
        for (int b = a; b < 6; b++, k++)
            dot_add(c->j[NA + a], c->j[NA + b], ROWS_ALL, s->V + k * BLANES);
        dot_add(c->j[NA + a], c->r, ROWS_ALL, s->g + a * BLANES);
    }
}

#if BLANES > 1
/* The lanes of m entries at s, added up in lane order, added to out. */
static void lanes_fold(const double *s, int m, double *out)
{
    for (int k = 0; k < m; k++) {
        double t = 0;
        for (int l = 0; l < BLANES; l++)
            t += s[k * BLANES + l];
        out[k] += t;
    }
}
#endif

/* The chunk's Jacobian rows and residuals (zero for the points not used
 * and those behind the camera). */
DLTCAL__INLINE void stage_chunk(int np, const dltcal_lens_work_ *w,
                                const double *p, const pchunk *restrict pc,
                                jchunk *restrict c)
{
    for (int s = 0; s < BCHUNK; s++) {
        pt_eval e;
        double ok;
        chunk_point(np, (const double(*)[3])w->R, w->tc, p, pc, s, 1, &e, &ok);
        const double wi = ok * pc->w[s];
        for (int row = 0; row < 2; row++) {
            const int r = row * BCHUNK + s;
            for (int k = 0; k < NA; k++) /* the model's columns only */
                if (k < np || k == DLTCAL_PARAM_SKEW)
                    c->j[k][r] = wi * e.di[row][k];
            /* d/dw of g . (w x y) is y x g; d/dtc is g itself. */
            double jw[3];
            dltcal__cross3(e.y, e.dp[row], jw);
            for (int k = 0; k < 3; k++) {
                c->j[NA + k][r] = wi * jw[k];
                c->j[NA + 3 + k][r] = wi * e.dp[row][k];
            }
            c->r[r] = wi * (e.q[row] - (row ? pc->v[s] : pc->u[s]));
        }
    }
}

/* linearize_view for a lens model of np intrinsics, np a constant where it
 * is called, so that each model gets its own loops. */
DLTCAL__INLINE void linearize_np(const pmap *L, int np, dltcal_lens_view *v,
                                 const double *p, double *U, double *ga)
{
    dltcal_lens_work_ *w = &v->work_;
    for (int k = 0; k < 21; k++)
        w->V[k] = 0;
    for (int k = 0; k < NA * 6; k++)
        w->W[k] = 0;
    for (int k = 0; k < 6; k++)
        w->g[k] = 0;
    int fr[NA];
    for (int a = 0; a < L->nf; a++)
        fr[a] = column_rows(L->fi[a]);
    const int nf = L->nf;
#if BLANES > 1
    double lanes[NSUMS * BLANES], *at = lanes;
    sums s;
    s.U = at, at += NPACK(nf) * BLANES;
    s.ga = at, at += nf * BLANES;
    s.W = at, at += nf * 6 * BLANES;
    s.V = at, at += 21 * BLANES;
    s.g = at, at += 6 * BLANES;
    for (double *z = lanes; z < at; z++) /* the entries of nf intrinsics */
        *z = 0;
#else
    const sums s = {U, ga, w->W, w->V, w->g};
#endif
    pchunk pc;
    jchunk c;
    for (size_t start = 0; start < v->n; start += BCHUNK) {
        load_points(v, start, &pc);
        stage_chunk(np, w, p, &pc, &c);
        accumulate(&c, nf, L->fi, fr, !v->fix_pose, &s);
    }
#if BLANES > 1
    lanes_fold(s.U, NPACK(nf), U);
    lanes_fold(s.ga, nf, ga);
    lanes_fold(s.W, nf * 6, w->W);
    lanes_fold(s.V, 21, w->V);
    lanes_fold(s.g, 6, w->g);
#endif
}

/* Accumulate view v's part of the normal equations at the current state:
 * U (packed, nf) and ga (nf) are added to; W, V, g of the view are set.
 * (Not static: target_clones wants an external name; the version script
 * keeps it out of the shared library's exports. Cloned for AVX2 and
 * AVX-512.) */
void dltcal__bundle_linearize_view(const pmap *L, dltcal_lens_view *v,
                                   const double *p, double *U, double *ga);
DLTCAL__HOT DLTCAL__NOINLINE void
dltcal__bundle_linearize_view(const pmap *L, dltcal_lens_view *v,
                              const double *p, double *U, double *ga)
{
#if SPECIALIZE
    switch (L->np) {
    case 4: linearize_np(L, 4, v, p, U, ga); break;
    case 8: linearize_np(L, 8, v, p, U, ga); break;
    case 9: linearize_np(L, 9, v, p, U, ga); break;
    default: linearize_np(L, 12, v, p, U, ga); break;
    }
#else
    linearize_np(L, L->np, v, p, U, ga);
#endif
}

/* The normal equations of the whole problem. */
typedef struct {
    double U[NPACK(NA)];
    double ga[NA];
    double cost;
} normal;

static void linearize(const pmap *L, size_t nviews, dltcal_lens_view *views,
                      const double *p, normal *ne)
{
    for (int k = 0; k < NPACK(L->nf); k++)
        ne->U[k] = 0;
    for (int k = 0; k < L->nf; k++)
        ne->ga[k] = 0;
    for (size_t j = 0; j < nviews; j++)
        if (used(&views[j]))
            dltcal__bundle_linearize_view(L, &views[j], p, ne->U, ne->ga);
}

/* Unpack the n x n packed upper triangle pk into the full a, with the
 * diagonal times (1 + mu). */
static void unpack(const double *pk, int n, double mu, double *a)
{
    int k = 0;
    for (int i = 0; i < n; i++)
        for (int j = i; j < n; j++, k++) {
            a[i * n + j] = a[j * n + i] = pk[k];
            if (i == j)
                a[i * n + i] *= 1.0 + mu;
        }
}

/* The Cholesky factor of the damped V of view w. Returns 0 or -1. */
static int pose_factor(const dltcal_lens_work_ *w, double mu, double l[36])
{
    unpack(w->V, 6, mu, l);
    return dltcal__cholesky(6, l, 0);
}

/* S -= W Vd^-1 W', b += W Vd^-1 g for one view. Returns 0 or -1. */
static DLTCAL__NOINLINE int schur_view(const dltcal_lens_work_ *w, int nf,
                                       double mu, double *S, double *b)
{
    double l[36], y[NA][6], z[6];
    if (pose_factor(w, mu, l) != 0)
        return -1;
    for (int a = 0; a < nf; a++)
        dltcal__cholesky_solve(6, l, w->W + a * 6, y[a]);
    dltcal__cholesky_solve(6, l, w->g, z);
    for (int a = 0; a < nf; a++) {
        const double *wa = w->W + a * 6;
        for (int c = 0; c < nf; c++)
            S[a * nf + c] -= dltcal__dot3(wa, y[c]) + dltcal__dot3(wa + 3, y[c] + 3);
        b[a] += dltcal__dot3(wa, z) + dltcal__dot3(wa + 3, z + 3);
    }
    return 0;
}

/* The reduced system S (nf x nf, full) and its right side, damped by mu.
 * Returns 0 or -1 (a pose block not positive definite). */
static int reduced(const pmap *L, size_t nviews,
                   const dltcal_lens_view *views, const normal *ne, double mu,
                   double *S, double *b)
{
    unpack(ne->U, L->nf, mu, S);
    for (int a = 0; a < L->nf; a++)
        b[a] = -ne->ga[a];
    for (size_t j = 0; j < nviews; j++)
        if (pose_free(&views[j]) &&
            schur_view(&views[j].work_, L->nf, mu, S, b) != 0)
            return -1;
    return 0;
}

/* The decrease of the cost that the linear model predicts for the step h
 * of a damped block: -g'h + mu h' diag(A) h, A packed (m) and g its part
 * of J^T r (with (A + mu diag A) h = -g; the cost is r'r). */
static double predicted(int m, const double *A, const double *g, double mu,
                        const double *h)
{
    double s = 0;
    for (int a = 0, k = 0; a < m; k += m - a, a++)
        s += -g[a] * h[a] + mu * A[k] * h[a] * h[a];
    return s;
}

/* The trial pose of view w from the intrinsics step da; *pred (out) its
 * part of the predicted decrease. */
static DLTCAL__NOINLINE int pose_step(dltcal_lens_work_ *w, int nf, double mu,
                                      const double *da, double *pred)
{
    double l[36], rhs[6], dp[6];
    if (pose_factor(w, mu, l) != 0)
        return -1;
    for (int k = 0; k < 6; k++) {
        rhs[k] = -w->g[k];
        for (int a = 0; a < nf; a++)
            rhs[k] -= w->W[a * 6 + k] * da[a];
    }
    dltcal__cholesky_solve(6, l, rhs, dp);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            w->Rtry[i][j] = w->R[i][j];
        w->tctry[i] = w->tc[i] + dp[3 + i];
    }
    dltcal__rot_update(w->Rtry, dp);
    *pred = predicted(6, w->V, w->g, mu, dp);
    return 0;
}

/* The rational model's step taken in projective coordinates. Its ratio
 * (1 + k1 r2 + k2 r4 + k3 r6) / (1 + k4 r2 + k5 r4 + k6 r6) is the same for
 * the coefficients h = (h0, h0 k1, .., h0 k6) at any h0 != 0: the k's are
 * the chart h0 = 1 of a point of projective 6-space, and the valley of
 * OPENCV8 runs toward h0 = 0, along which the k's grow together (to 1e5
 * on some of make bench's scenes), a curve that straight steps in the k's
 * follow only a short way each. So the step dk the linear model gives
 * (p[K1..K6] to pt[K1..K6], all six free) is taken along the tangent of
 * the sphere |h|_c = 1 at h instead: k + dk / (1 - s), with
 * s = <k, dk>_c / (1 + |k|_c^2). It is the same step to first order, so
 * the gain the linear model predicts holds. The metric c weighs the
 * coefficients of r2, r4 and r6 by 0.1, 0.01 and 0.001, about their terms'
 * size squared (r2 about 0.3 over a frame). Returns -1 for a step with s
 * above 0.5, one the chart would more than double (or take across
 * h0 = 0): it is refused as a failed one, and damped. FIGURES.md
 * ("History: the benchmark") has what it changed on make bench's scenes
 * and on test_rational_valley's (check_calibrate_lens). */
static int projective_step(const double *p, double *pt)
{
    static const int ks[6] = {DLTCAL_PARAM_K1, DLTCAL_PARAM_K2, DLTCAL_PARAM_K3,
                              DLTCAL_PARAM_K4, DLTCAL_PARAM_K5, DLTCAL_PARAM_K6};
    static const double c[6] = {0.1, 0.01, 0.001, 0.1, 0.01, 0.001};
    double kk = 1, kd = 0;
    for (int i = 0; i < 6; i++) {
        kk += c[i] * p[ks[i]] * p[ks[i]];
        kd += c[i] * p[ks[i]] * (pt[ks[i]] - p[ks[i]]);
    }
    const double s = kd / kk;
    if (!(s <= 0.5))
        return -1;
    for (int i = 0; i < 6; i++)
        pt[ks[i]] = p[ks[i]] + (pt[ks[i]] - p[ks[i]]) / (1 - s);
    return 0;
}

/* One damped step: trial intrinsics pt and the views' trial poses, and
 * the decrease of the cost the linear model predicts (*pred, out).
 * Returns 0 or -1 (not positive definite at this damping). */
static DLTCAL__NOINLINE int lm_step(const pmap *L, size_t nviews,
                                    dltcal_lens_view *views, const normal *ne,
                                    double mu, const double *p, double *pt,
                                    double *pred)
{
    double S[NA * NA], b[NA], da[NA];
    if (reduced(L, nviews, views, ne, mu, S, b) != 0)
        return -1;
    if (L->nf > 0) {
        if (dltcal__cholesky((size_t)L->nf, S, 0) != 0)
            return -1;
        dltcal__cholesky_solve((size_t)L->nf, S, b, da);
    }
    *pred = predicted(L->nf, ne->U, ne->ga, mu, da);
    for (int k = 0; k < NA; k++)
        pt[k] = p[k];
    for (int a = 0; a < L->nf; a++)
        pt[L->fi[a]] += da[a];
    if (VALLEY && L->projective && projective_step(p, pt) != 0)
        return -1;
    for (size_t j = 0; j < nviews; j++) {
        dltcal_lens_view *v = &views[j];
        if (!used(v))
            continue;
        if (v->fix_pose) {
            dltcal_lens_work_ *w = &v->work_;
            for (int i = 0; i < 3; i++) {
                for (int c = 0; c < 3; c++)
                    w->Rtry[i][c] = w->R[i][c];
                w->tctry[i] = w->tc[i];
            }
        } else {
            double pj;
            if (pose_step(&v->work_, L->nf, mu, da, &pj) != 0)
                return -1;
            *pred += pj;
        }
    }
    return 0;
}

/* Converged when the residual is orthogonal to every column of J to
 * working precision. */
static int flat(const pmap *L, size_t nviews, const dltcal_lens_view *views,
                const normal *ne)
{
    int k = 0;
    for (int a = 0; a < L->nf; a++) {
        if (dltcal__fabs(ne->ga[a]) > 1e-13 * dltcal__sqrt(ne->U[k] * ne->cost))
            return 0;
        k += L->nf - a;
    }
    for (size_t j = 0; j < nviews; j++) {
        if (!pose_free(&views[j]))
            continue;
        const dltcal_lens_work_ *w = &views[j].work_;
        k = 0;
        for (int a = 0; a < 6; a++) {
            if (dltcal__fabs(w->g[a]) > 1e-13 * dltcal__sqrt(w->V[k] * ne->cost))
                return 0;
            k += 6 - a;
        }
    }
    return 1;
}

/* The pose sigmas of view v: the covariance of (w, tc) is
 * var (V^-1 + Y S^-1 Y') with Y = V^-1 W'; t = tc - R c moves with w. */
static DLTCAL__NOINLINE void view_sigmas(dltcal_lens_view *v, int nf,
                                         const double *Sl, int s_ok,
                                         double var)
{
    dltcal_lens_work_ *w = &v->work_;
    double l[36], yt[NA][6], C[6][6], e[NA];
    for (int k = 0; k < 3; k++)
        v->sigma_r[k] = v->sigma_t[k] = dltcal__inf();
    if (!s_ok || pose_factor(w, 0, l) != 0)
        return;
    for (int i = 0; i < 6; i++) {
        double u[6] = {0, 0, 0, 0, 0, 0};
        u[i] = 1;
        dltcal__cholesky_solve(6, l, u, C[i]);
    }
    for (int a = 0; a < nf; a++)
        dltcal__cholesky_solve(6, l, w->W + a * 6, yt[a]);
    for (int i = 0; i < 6; i++) {
        for (int a = 0; a < nf; a++)
            e[a] = yt[a][i];
        if (nf > 0)
            dltcal__cholesky_solve((size_t)nf, Sl, e, e);
        for (int j = 0; j < 6; j++)
            for (int a = 0; a < nf; a++)
                C[i][j] += yt[a][j] * e[a];
    }
    /* dt = dtc + (R c) x w: J = [[Rc]x I]. */
    double rc[3];
    dltcal__mat3_vec((const double(*)[3])w->R, w->c, rc);
    const double A[3][3] = {{0, -rc[2], rc[1]}, {rc[2], 0, -rc[0]},
                            {-rc[1], rc[0], 0}};
    for (int i = 0; i < 3; i++) {
        double J[6];
        for (int k = 0; k < 3; k++) {
            J[k] = A[i][k];
            J[3 + k] = (i == k);
        }
        double s = 0;
        for (int a = 0; a < 6; a++)
            for (int b = 0; b < 6; b++)
                s += J[a] * C[a][b] * J[b];
        v->sigma_r[i] = dltcal__sqrt(var * C[i][i]);
        v->sigma_t[i] = dltcal__sqrt(var * (s > 0 ? s : 0));
    }
}

/* The intrinsics' sigmas (the inverse of the undamped reduced system) and
 * every free view's. */
static DLTCAL__NOINLINE void sigmas(const pmap *L, size_t nviews,
                                    dltcal_lens_view *views, const normal *ne,
                                    double var, double *sigma)
{
    double S[NA * NA], b[NA], e[NA];
    for (int k = 0; k < NA; k++)
        sigma[k] = 0;
    int ok = reduced(L, nviews, views, ne, 0, S, b) == 0 &&
             dltcal__isfinite(var) &&
             (L->nf == 0 || dltcal__cholesky((size_t)L->nf, S, 0) == 0);
    for (int a = 0; a < L->nf; a++) {
        sigma[L->fi[a]] = dltcal__inf();
        if (!ok)
            continue;
        for (int c = 0; c < L->nf; c++)
            e[c] = (c == a);
        dltcal__cholesky_solve((size_t)L->nf, S, e, e);
        sigma[L->fi[a]] = dltcal__sqrt(var * e[a]);
    }
    for (size_t j = 0; j < nviews; j++) {
        dltcal_lens_view *v = &views[j];
        if (pose_free(v))
            view_sigmas(v, L->nf, S, ok, var);
        else
            for (int k = 0; k < 3; k++)
                v->sigma_r[k] = v->sigma_t[k] = 0;
    }
}

int dltcal__bundle_load(dltcal_lens_view *v)
{
    dltcal_lens_work_ *w = &v->work_;
    double rc[3];
    dltcal__robust_centre(v->n, v->world, w->c);
    dltcal__mat3_vec((const double(*)[3])v->pose.R, w->c, rc);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            w->R[i][j] = w->Rtry[i][j] = v->pose.R[i][j];
        w->tc[i] = w->tctry[i] = v->pose.t[i] + rc[i];
    }
    double f = w->c[0] + w->c[1] + w->c[2] + w->tc[0] + w->tc[1] + w->tc[2];
    return dltcal__isfinite(f) ? DLTCAL_OK : DLTCAL_ENONFINITE;
}

static void make_pmap(const dltcal__bundle_setup *setup, pmap *L)
{
    L->model = setup->model;
    L->np = dltcal_lensmodel_nparams(setup->model);
    L->nf = 0;
    for (int k = 0; k < NA; k++)
        if ((setup->free >> k & 1u) && (k < L->np || k == DLTCAL_PARAM_SKEW))
            L->fi[L->nf++] = k;
    const unsigned ks = 1u << DLTCAL_PARAM_K1 | 1u << DLTCAL_PARAM_K2 |
                        1u << DLTCAL_PARAM_K3 | 1u << DLTCAL_PARAM_K4 |
                        1u << DLTCAL_PARAM_K5 | 1u << DLTCAL_PARAM_K6;
    L->projective = VALLEY && L->model == DLTCAL_LENS_OPENCV8 &&
                    (setup->free & ks) == ks;
}

/* Write back each used view's pose and statistics; fresh: the statistics
 * in work_ are those of the final state already (the last residual pass
 * was of it), else they are computed again, if wanted (want). */
static void finish_views(const pmap *L, size_t nviews,
                         dltcal_lens_view *views, const double *p, int fresh,
                         int want)
{
    for (size_t j = 0; j < nviews; j++) {
        dltcal_lens_view *v = &views[j];
        if (!used(v))
            continue;
        dltcal_lens_work_ *w = &v->work_;
        if (!fresh && want) {
            view_stats s;
            dltcal__bundle_residuals(L, v, p, (const double(*)[3])w->R, w->tc, &s);
            keep_stats(w, &s);
        }
        if (fresh || want) {
            v->n_used = w->n_used;
            v->rms_px = w->n_used ? dltcal__sqrt(w->cost / (double)w->n_used) : 0;
            v->max_px = dltcal__sqrt(w->max_sq);
            v->max_index = w->max_index;
        }
        double rc[3];
        dltcal__mat3_vec((const double(*)[3])w->R, w->c, rc);
        for (int i = 0; i < 3; i++) {
            for (int c = 0; c < 3; c++)
                v->pose.R[i][c] = w->R[i][c];
            v->pose.t[i] = w->tc[i] - rc[i];
        }
    }
}

/* The residual points of the problem, and its free parameters (the
 * intrinsics of L, 6 per free pose), into info. */
static void count_problem(const pmap *L, size_t nviews,
                          const dltcal_lens_view *views,
                          dltcal__bundle_info *info)
{
    size_t n = 0;
    int n_params = L->nf;
    for (size_t j = 0; j < nviews; j++) {
        if (!used(&views[j]))
            continue;
        for (size_t i = 0; i < views[j].n; i++)
            n += point_used(&views[j], i);
        n_params += pose_free(&views[j]) ? 6 : 0;
    }
    info->n = n;
    info->n_params = n_params;
}

/* An accepted step: the poses tried become the views' poses. */
static void accept_poses(size_t nviews, dltcal_lens_view *views)
{
    for (size_t j = 0; j < nviews; j++) {
        dltcal_lens_work_ *w = &views[j].work_;
        if (!used(&views[j]))
            continue;
        for (int i = 0; i < 3; i++) {
            for (int c = 0; c < 3; c++)
                w->R[i][c] = w->Rtry[i][c];
            w->tc[i] = w->tctry[i];
        }
    }
}

/* The lens refinement's damping: damping.h's, but for the rational model
 * (valley set), which goes down tenfold only until its first refused step
 * and from there by Nielsen's rule (a factor max(1/3, 1 - (2 rho - 1)^3)
 * after a step accepted with gain ratio rho, nu times after one refused,
 * nu doubling while they are, 2 again after one accepted), down to
 * MU_VALLEY: its valley's floor direction has an eigenvalue of J^T J below
 * 1e-12 of the diagonal, so DLTCAL__MU_SMALL held the steps along it to a
 * damped gradient's (a crawl at a gain ratio of 1, to the cap on some
 * scenes), and tenfold steps alternated a refused step with an accepted
 * one where the valley curves. Measured on make bench's OPENCV8 scenes
 * (tools/bench/bench_lens.py, its 16 scenes of seeds 1-4): fewer
 * iterations on every scene but one. The other models keep damping.h's
 * rule (their answers to the bit). */
typedef struct {
    dltcal__damping d;
    double nu;
    int valley, refused;
} damping;

#define MU_VALLEY 1e-16

static damping damping_for(const pmap *L)
{
    const damping d = {{0, 0}, 2, VALLEY && L->model == DLTCAL_LENS_OPENCV8, 0};
    return d;
}

/* After a step accepted with gain ratio rho. */
static void damp_accepted(damping *v, double rho)
{
    dltcal__damping *d = &v->d;
    if (!VALLEY || !v->valley) {
        dltcal__damp_accepted(d, rho);
    } else if (v->refused) {
        const double t = 2 * rho - 1;
        double f = 1 - t * t * t;
        f = f < 1.0 / 3 ? 1.0 / 3 : f;
        d->mu = d->mu * f < MU_VALLEY ? d->floor : d->mu * f;
        v->nu = 2;
    } else if (rho > 0.75) {
        d->mu = d->mu * 0.1 < MU_VALLEY ? d->floor : d->mu * 0.1;
    } else if (rho < 0.25) {
        d->mu = d->mu > 0 ? d->mu * 10 : MU_VALLEY;
    }
}

/* After a step refused. Returns 0 when the damping is beyond use. */
static int damp_refused(damping *v)
{
    dltcal__damping *d = &v->d;
    if (!VALLEY || !v->valley)
        return dltcal__damp_refused(d);
    if (d->mu > 0) {
        v->refused = 1;
        d->mu *= v->nu;
        v->nu *= 2;
    } else {
        d->floor = MU_VALLEY;
        d->mu = 1e-3;
    }
    return d->mu < 1e16;
}

/* A step from (p, the views' poses) that lowers the cost without pushing
 * a point behind its camera, at the least damping from d up (in/out):
 * trial intrinsics pt, the views' trial poses, *trial and *trial_behind
 * (out); *evals (in/out) counts the trial costs. Returns 0 if none was
 * found, or if a refused step predicted a relative gain of at most 1e-12:
 * more damping only predicts less, and the loop stops on such a gain
 * anyway (without this, at the minimum the damping climbed from 1e-3 to
 * 1e16, 19 more passes over the points for nothing). */
static int find_step(const pmap *L, size_t nviews, dltcal_lens_view *views,
                     const normal *ne, size_t behind, damping *d,
                     const double *p, double *pt, double *trial,
                     size_t *trial_behind, int *evals)
{
    do {
        double pred;
        if (lm_step(L, nviews, views, ne, d->d.mu, p, pt, &pred) == 0) {
            *trial = total_cost(L, nviews, views, pt, 1, trial_behind);
            ++*evals;
            if (*trial < ne->cost && *trial_behind <= behind) {
                damp_accepted(d, (ne->cost - *trial) / pred);
                return 1;
            }
            if (pred <= 1e-12 * ne->cost)
                return 0;
        }
    } while (damp_refused(d));
    return 0;
}

/* A cost so small that what is left is rounding: per coordinate 1e-13 of
 * the focal lengths (about 1e-10 px at 1000 px), far below any noise. */
static int negligible(double cost, size_t n, const double *p)
{
    const double f = 1e-13 * (dltcal__fabs(p[DLTCAL_PARAM_FX]) +
                              dltcal__fabs(p[DLTCAL_PARAM_FY]));
    return cost <= (double)n * f * f;
}

void dltcal__bundle_sigmas(size_t nviews, dltcal_lens_view *views,
                           const dltcal__bundle_setup *setup,
                           const double p[NA], dltcal__bundle_info *info)
{
    pmap L;
    normal ne;
    make_pmap(setup, &L);
    linearize(&L, nviews, views, p, &ne);
    ne.cost = info->cost;
    const double dof = (double)(2 * info->n) - (double)info->n_params;
    sigmas(&L, nviews, views, &ne, info->cost / dof, info->sigma);
}

int dltcal__bundle(size_t nviews, dltcal_lens_view *views,
                   const dltcal__bundle_setup *setup, double p[NA],
                   dltcal__bundle_info *info)
{
    pmap L;
    make_pmap(setup, &L);
    normal ne;
    double pt[NA];
    damping d = damping_for(&L);
    size_t behind = 0, trial_behind;
    count_problem(&L, nviews, views, info);
    const size_t n = info->n;
    info->iterations = 0;
    info->evaluations = 0;
    for (int k = 0; k < NA; k++)
        info->sigma[k] = 0;
    if (2 * n <= (size_t)info->n_params)
        return DLTCAL_ETOOFEW;

    double cost = total_cost(&L, nviews, views, p, 0, &behind);
    if (!dltcal__isfinite(cost))
        return DLTCAL_ENONFINITE;
    info->cost_start = cost;
    int fresh = 1; /* the views' statistics are of the current state */

    for (int it = 0; it < setup->max_iter && !negligible(cost, n, p); it++) {
        linearize(&L, nviews, views, p, &ne);
        ne.cost = cost;
        double trial;
        if (flat(&L, nviews, views, &ne))
            break;
        if (!find_step(&L, nviews, views, &ne, behind, &d, p, pt, &trial,
                       &trial_behind, &info->evaluations)) {
            fresh = 0; /* they are of a step refused */
            break;
        }
        info->iterations = it + 1;
        if (setup->progress)
            setup->progress(setup->progress_ctx, setup->round, it + 1,
                            dltcal__sqrt(trial / (double)n));
        for (int k = 0; k < NA; k++)
            p[k] = pt[k];
        accept_poses(nviews, views);
        const double gain = cost - trial;
        cost = trial;
        behind = trial_behind;
        /* Near the minimum the cost is quadratic: a relative gain of 1e-12
         * leaves the parameters within about 1e-6 of their sigmas. */
        if (gain <= 1e-12 * cost)
            break;
    }

    info->cost = cost;
    info->n_behind = behind;
    info->sigma_px = dltcal__sqrt(cost / ((double)(2 * n) - (double)info->n_params));
    if (setup->sigmas)
        dltcal__bundle_sigmas(nviews, views, setup, p, info);
    finish_views(&L, nviews, views, p, fresh, !setup->no_stats);
    return DLTCAL_OK;
}

/* Each clone of the passes over the points (bundle.h). */
#ifdef DLTCAL__CLONES
#define CLONE_DECL_(isa, name)                                                 \
    void res_##name(const pmap *, const dltcal_lens_view *, const double *,    \
                    const double (*)[3], const double *, view_stats *)         \
        __asm__("dltcal__bundle_residuals." isa);                              \
    void lin_##name(const pmap *, dltcal_lens_view *, const double *,          \
                    double *, double *)                                        \
        __asm__("dltcal__bundle_linearize_view." isa);
CLONE_DECL_("default", base)
CLONE_DECL_("arch_x86_64_v3", v3)
CLONE_DECL_("arch_x86_64_v4", v4)
#undef CLONE_DECL_

/* What one clone computes on view v: the residual statistics and the
 * normal equations' blocks, as bytes. */
typedef struct {
    view_stats st;
    double U[NPACK(NA)], ga[NA], V[21], W[NA * 6], g[6];
} pass_out;

static void pass_record(const pmap *L, dltcal_lens_view *v, const double *p,
                        void (*res)(const pmap *, const dltcal_lens_view *,
                                    const double *, const double (*)[3],
                                    const double *, view_stats *),
                        void (*lin)(const pmap *, dltcal_lens_view *,
                                    const double *, double *, double *),
                        pass_out *o)
{
    dltcal_lens_work_ *w = &v->work_;
    for (int k = 0; k < NPACK(NA); k++)
        o->U[k] = 0;
    for (int k = 0; k < NA; k++)
        o->ga[k] = 0;
    res(L, v, p, (const double(*)[3])w->R, w->tc, &o->st);
    lin(L, v, p, o->U, o->ga);
    for (int k = 0; k < 21; k++)
        o->V[k] = w->V[k];
    for (int k = 0; k < NA * 6; k++)
        o->W[k] = w->W[k];
    for (int k = 0; k < 6; k++)
        o->g[k] = w->g[k];
}

static int same_bytes(const void *a, const void *b, size_t n)
{
    const unsigned char *x = a, *y = b;
    for (size_t i = 0; i < n; i++)
        if (x[i] != y[i])
            return 0;
    return 1;
}
#endif

int dltcal__bundle_clones_agree(dltcal_lens_view *v, dltcal_lensmodel model,
                                const double p[NA])
{
#ifdef DLTCAL__CLONES
    const dltcal__bundle_setup setup = {
        model, dltcal__param_bits(dltcal_lensmodel_nparams(model), 1), 1,
        0, 0, 0, 0, 0};
    pmap L;
    make_pmap(&setup, &L);
    pass_out base, o;
    pass_record(&L, v, p, res_base, lin_base, &base);
    int compared = 1;
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v3")) {
        pass_record(&L, v, p, res_v3, lin_v3, &o);
        if (!same_bytes(&base, &o, sizeof o))
            return -1;
        compared++;
    }
    if (__builtin_cpu_supports("x86-64-v4")) {
        pass_record(&L, v, p, res_v4, lin_v4, &o);
        if (!same_bytes(&base, &o, sizeof o))
            return -1;
        compared++;
    }
    return compared;
#else
    (void)v, (void)model, (void)p;
    return 0;
#endif
}

size_t dltcal__bundle_classify(dltcal_lens_view *v, dltcal_lensmodel model,
                               const double p[NA], double limit, size_t *kept)
{
    const dltcal_lens_work_ *w = &v->work_;
    const int np = dltcal_lensmodel_nparams(model);
    const double lim2 = limit * limit;
    size_t changed = 0, k = 0;
    for (size_t i = 0; i < v->n; i++) {
        pt_eval e;
        eval_point(np, p, w->R, w->tc, w->c, &v->world[i], 0, &e);
        const double wi = weight(v, i);
        const double du = e.q[0] - v->image[i].u, dv = e.q[1] - v->image[i].v;
        const unsigned char out =
            !(e.z > 0 && wi * wi * (du * du + dv * dv) <= lim2);
        changed += v->outlier[i] != out;
        v->outlier[i] = out;
        k += !out;
    }
    *kept = k;
    return changed;
}
