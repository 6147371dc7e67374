/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* triangulate.c: one world point from its pixels in several calibrated
 * cameras: a linear start from every camera's two rows in a normalised
 * system, then Gauss-Newton (damped when a step does not pay) on the
 * reprojection error, through each camera's lens model. */
/* GCC on x86-64: -O3 for this file, as for bundle.c: at -O2 (its
 * cheap cost model) GCC leaves the lanes' loops with selects scalar. The
 * arithmetic is the same at any level (ISO C: no contraction into FMA). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) &&        \
    defined(__OPTIMIZE__) && !defined(__OPTIMIZE_SIZE__)
#pragma GCC optimize("O3", "no-trapping-math", "no-math-errno")
#endif
#include <float.h>
#include "dltcal.h"
#include "lens.h"
#include "linalg.h"
#include "portable.h"
#include "rig_geometry.h"
#include "triangulate.h"

#define TRI_MAX_ITER 50
#define TRI_ACCEPT 1e-9 /* a step this small (of the size) is the last */
#define TRI_CACHE 8 /* cameras whose centres a call keeps (the rest: computed again) */
#define TRI_MIN_ANGLE_DEG 0.01
#define PI 3.14159265358979323846

static double nan_value(void)
{
    return dltcal__inf() - dltcal__inf();
}

DLTCAL__INLINE int seen(const dltcal_point2 *q)
{
    return q->u == q->u && q->v == q->v; /* NaN marks an unseen point */
}

static int finite_n(const double *a, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!dltcal__isfinite(a[i]))
            return 0;
    return 1;
}

static int centre(const dltcal_rig_camera *c, double C[3]);

static int camera_ok(const dltcal_rig_camera *c)
{
    double C[3];
    if (!c->has_lens)
        return !finite_n(&c->P.m[0][0], 12) ? DLTCAL_ENONFINITE : centre(c, C);
    if (dltcal_lensmodel_nparams(c->lens.lensmodel) < 0)
        return DLTCAL_EINVAL;
    if (!finite_n(c->lens.p, DLTCAL_NPARAMS) || !finite_n(&c->pose.R[0][0], 9) ||
        !finite_n(c->pose.t, 3))
        return DLTCAL_ENONFINITE;
    /* what a camera is (issue 22's rule for what a caller gives): a focal
     * length below 0 mirrors the image, an R that is not a rotation
     * shears or reflects the world */
    return c->lens.p[DLTCAL_PARAM_FX] > 0 && c->lens.p[DLTCAL_PARAM_FY] > 0 &&
                   dltcal__is_rotation((const double(*)[3])c->pose.R)
               ? DLTCAL_OK
               : DLTCAL_EINVAL;
}

/* The camera's centre (world). A P camera's is -M^-1 p4 (by cofactors). */
static int centre(const dltcal_rig_camera *c, double C[3])
{
    if (c->has_lens) {
        for (int k = 0; k < 3; k++)
            C[k] = -(c->pose.R[0][k] * c->pose.t[0] + c->pose.R[1][k] * c->pose.t[1] +
                     c->pose.R[2][k] * c->pose.t[2]);
        return DLTCAL_OK;
    }
    const double(*m)[4] = c->P.m;
    double r0[3] = {m[0][0], m[0][1], m[0][2]}, r1[3] = {m[1][0], m[1][1], m[1][2]},
           r2[3] = {m[2][0], m[2][1], m[2][2]}, c12[3], c20[3], c01[3];
    dltcal__cross3(r1, r2, c12);
    dltcal__cross3(r2, r0, c20);
    dltcal__cross3(r0, r1, c01);
    const double det = dltcal__dot3(r0, c12);
    if (det == 0 || !dltcal__isfinite(det))
        return DLTCAL_ESINGULAR;
    for (int k = 0; k < 3; k++)
        C[k] = -(c12[k] * m[0][3] + c20[k] * m[1][3] + c01[k] * m[2][3]) / det;
    return DLTCAL_OK;
}

/* The points that every camera sees, when the cameras are P cameras and at
 * most TRI_ALL, are solved TRI_LANES at a time (a batch's points mostly
 * are such), in the frame of all the cameras with each P moved into it:
 * the lanes' loops vectorize (on x86-64 as many lanes as an AVX-512
 * register holds; firmware one, for its stack). */
#if defined(__x86_64__)
#define TRI_ALL TRI_CACHE
#define TRI_LANES 8
#else
#define TRI_ALL 4
#define TRI_LANES 1
#endif
/* The firmware programs (-Os off x86-64) have no use for one lane at a
 * time: every point there takes the general path (4 KiB less code). */
#if defined(__OPTIMIZE_SIZE__) && !defined(__x86_64__)
#define TRI_USE_LANES 0
#else
#define TRI_USE_LANES 1
#endif

/* What the cameras of a call have whatever the point: the centres and
 * det signs of the first TRI_CACHE cameras (the others are computed where
 * needed); with all set, the frame of every camera (c, d: their centroid
 * and spread) and each P in it, P' = P [d I, c; 0 1], so that
 * P' [X'; 1] = P [c + d X'; 1]. */
typedef struct {
    double C[TRI_CACHE][3];
    double sign[TRI_CACHE];
    int status[TRI_CACHE];
    int all;
    double c[3], d;
    double Pf[TRI_ALL][3][4];
    double Cf[TRI_ALL][3]; /* the centres in the frame: (C - c) / d */
} cam_cache;

static double det_sign(const dltcal_rig_camera *c)
{
    if (c->has_lens)
        return 1;
    const double(*m)[4] = c->P.m;
    double r0[3] = {m[0][0], m[0][1], m[0][2]}, r1[3] = {m[1][0], m[1][1], m[1][2]},
           r2[3] = {m[2][0], m[2][1], m[2][2]};
    return dltcal__det3(r0, r1, r2) > 0 ? 1 : -1;
}

static int make_frame(size_t ncams, const dltcal_rig_camera *cams, const cam_cache *cc,
                      const dltcal_point2 *q, double c[3], double *d, size_t *nseen);

static DLTCAL__NOINLINE void cache_cameras(size_t ncams, const dltcal_rig_camera *cams, cam_cache *cc)
{
    cc->all = TRI_USE_LANES && ncams <= TRI_ALL;
    for (size_t i = 0; i < ncams && i < TRI_CACHE; i++) {
        cc->status[i] = centre(&cams[i], cc->C[i]);
        cc->sign[i] = det_sign(&cams[i]);
        cc->all &= !cams[i].has_lens;
    }
    size_t n;
    if (!cc->all || make_frame(ncams, cams, cc, NULL, cc->c, &cc->d, &n) != DLTCAL_OK) {
        cc->all = 0;
        return;
    }
    for (size_t i = 0; i < ncams; i++)
        for (int r = 0; r < 3; r++) {
            const double *m = cams[i].P.m[r];
            for (int k = 0; k < 3; k++)
                cc->Pf[i][r][k] = m[k] * cc->d;
            cc->Pf[i][r][3] = m[0] * cc->c[0] + m[1] * cc->c[1] + m[2] * cc->c[2] + m[3];
        }
    for (size_t i = 0; i < ncams; i++)
        for (int k = 0; k < 3; k++)
            cc->Cf[i][k] = (cc->C[i][k] - cc->c[k]) / cc->d;
}

/* Camera i's centre, from the cache when it is there. */
static int centre_of(const cam_cache *cc, const dltcal_rig_camera *cams, size_t i,
                     double C[3])
{
    if (i >= TRI_CACHE)
        return centre(&cams[i], C);
    for (int k = 0; k < 3; k++)
        C[k] = cc->C[i][k];
    return cc->status[i];
}

/* The pixel of the world point X through camera c, and d(u, v)/dX (2x3,
 * may be NULL). With depth (may be NULL): the depth of X in the camera
 * (> 0: in front); sign is det_sign(c). */
DLTCAL__INLINE void project(const dltcal_rig_camera *c, const double X[3], double q[2],
                            double J[6], double *depth, double sign)
{
    if (!c->has_lens) {
        const double(*m)[4] = c->P.m;
        const double h0 = m[0][0] * X[0] + m[0][1] * X[1] + m[0][2] * X[2] + m[0][3];
        const double h1 = m[1][0] * X[0] + m[1][1] * X[1] + m[1][2] * X[2] + m[1][3];
        const double h2 = m[2][0] * X[0] + m[2][1] * X[1] + m[2][2] * X[2] + m[2][3];
        const double iz = 1 / h2, u = h0 * iz, v = h1 * iz;
        q[0] = u;
        q[1] = v;
        if (J) { /* written out: the hot path of the batch */
            J[0] = (m[0][0] - u * m[2][0]) * iz;
            J[1] = (m[0][1] - u * m[2][1]) * iz;
            J[2] = (m[0][2] - u * m[2][2]) * iz;
            J[3] = (m[1][0] - v * m[2][0]) * iz;
            J[4] = (m[1][1] - v * m[2][1]) * iz;
            J[5] = (m[1][2] - v * m[2][2]) * iz;
        }
        if (depth)
            *depth = sign * h2;
        return;
    }
    const dltcal_lens *L = &c->lens;
    double xc[3], dp[6];
    dltcal__mat3_vec(c->pose.R, X, xc);
    for (int k = 0; k < 3; k++)
        xc[k] += c->pose.t[k];
    dltcal__lens_point(dltcal_lensmodel_nparams(L->lensmodel), L->p, xc[0], xc[1],
                       xc[2], q, J ? dp : NULL, NULL);
    /* The skew adds skew * yd, and yd = (v - cy) / fy. */
    const double s = L->p[DLTCAL_PARAM_SKEW] / L->p[DLTCAL_PARAM_FY];
    q[0] += s * (q[1] - L->p[DLTCAL_PARAM_CY]);
    if (J)
        for (int k = 0; k < 3; k++) {
            double du = 0, dv = 0;
            for (int j = 0; j < 3; j++) {
                du += (dp[j] + s * dp[3 + j]) * c->pose.R[j][k];
                dv += dp[3 + j] * c->pose.R[j][k];
            }
            J[k] = du;
            J[3 + k] = dv;
        }
    if (depth)
        *depth = xc[2];
}

/* Solve A x = b for a symmetric 3x3 A (row-major, only the upper triangle
 * read) by an unrolled LDL^T. Returns 0, or -1 if A is not positive
 * definite (a pivot not above 0). */
DLTCAL__INLINE int solve3(const double A[9], const double b[3], double x[3])
{
    const double d0 = A[0];
    if (!(d0 > 0))
        return -1;
    const double i0 = 1 / d0, l10 = A[1] * i0, l20 = A[2] * i0;
    const double d1 = A[4] - l10 * A[1];
    if (!(d1 > 0))
        return -1;
    const double i1 = 1 / d1, l21 = (A[5] - l20 * A[1]) * i1;
    const double d2 = A[8] - l20 * A[2] - l21 * l21 * d1;
    if (!(d2 > 0))
        return -1;
    const double y0 = b[0], y1 = b[1] - l10 * y0, y2 = b[2] - l20 * y0 - l21 * y1;
    x[2] = y2 / d2;
    x[1] = y1 * i1 - l21 * x[2];
    x[0] = y0 * i0 - l10 * x[1] - l20 * x[2];
    return 0;
}

/* The upper triangle of J^T J (J 2x3) added to A. */
DLTCAL__INLINE void add_jtj(double A[9], const double J[6])
{
    A[0] += J[0] * J[0] + J[3] * J[3];
    A[1] += J[0] * J[1] + J[3] * J[4];
    A[2] += J[0] * J[2] + J[3] * J[5];
    A[4] += J[1] * J[1] + J[4] * J[4];
    A[5] += J[1] * J[2] + J[4] * J[5];
    A[8] += J[2] * J[2] + J[5] * J[5];
}

/* Camera c's two rows of the linear system on the homogeneous world point:
 * rows[0] . [X 1] = 0 and rows[1] . [X 1] = 0. */
static void linear_rows(const dltcal_rig_camera *c, const dltcal_point2 *q,
                        double rows[2][4])
{
    double m[3][4], uv[2] = {q->u, q->v};
    if (c->has_lens) {
        /* A failed inversion still gives a start (the last iterate): the
         * refinement goes through the lens model. */
        dltcal_point2 x;
        (void)dltcal__undistort(&c->lens, q, &x);
        uv[0] = x.u;
        uv[1] = x.v;
        for (int r = 0; r < 3; r++) {
            for (int k = 0; k < 3; k++)
                m[r][k] = c->pose.R[r][k];
            m[r][3] = c->pose.t[r];
        }
    } else {
        for (int r = 0; r < 3; r++)
            for (int k = 0; k < 4; k++)
                m[r][k] = c->P.m[r][k];
    }
    for (int k = 0; k < 4; k++) {
        rows[0][k] = uv[0] * m[2][k] - m[0][k];
        rows[1][k] = uv[1] * m[2][k] - m[1][k];
    }
}

/* The world frame the arithmetic works in: X = c + d X', with c and d the
 * centroid and RMS spread of the centres of the cameras that see the point;
 * and the cameras' cache. */
typedef struct {
    double c[3], d;
    const cam_cache *cc;
} frame;

/* A frame's c and d from the centres of the cameras that see the point
 * (q NULL: of every camera). */
static int make_frame(size_t ncams, const dltcal_rig_camera *cams, const cam_cache *cc,
                      const dltcal_point2 *q, double c[3], double *d, size_t *nseen)
{
    double C[3], C0[3] = {0, 0, 0}, sum[3] = {0, 0, 0}, ss = 0;
    size_t n = 0;
    for (size_t i = 0; i < ncams; i++) {
        if (q && !seen(&q[i]))
            continue;
        int st = centre_of(cc, cams, i, C);
        if (st != DLTCAL_OK)
            return st;
        for (int k = 0; k < 3; k++) {
            C0[k] = n == 0 ? C[k] : C0[k];
            sum[k] += C[k] - C0[k];
            ss += (C[k] - C0[k]) * (C[k] - C0[k]);
        }
        n++;
    }
    *nseen = n;
    if (n < 2)
        return DLTCAL_EUNSEEN;
    double mean2 = 0;
    for (int k = 0; k < 3; k++) {
        c[k] = C0[k] + sum[k] / (double)n;
        mean2 += (sum[k] / (double)n) * (sum[k] / (double)n);
    }
    const double var = ss / (double)n - mean2;
    *d = var > 0 ? dltcal__sqrt(var) : 0;
    return *d > 0 ? DLTCAL_OK : DLTCAL_ERAYS;
}

/* The linear solution: every seen camera's two rows, moved into the frame f
 * and scaled to unit length, solved in the least-squares sense. */
static int linear(size_t ncams, const dltcal_rig_camera *cams, const dltcal_point2 *q,
                  const frame *f, double X[3])
{
    double A[9] = {0}, b[3] = {0, 0, 0}, rows[2][4];
    for (size_t i = 0; i < ncams; i++) {
        if (!seen(&q[i]))
            continue;
        linear_rows(&cams[i], &q[i], rows);
        for (int r = 0; r < 2; r++) {
            double a[3], rhs = -rows[r][3];
            for (int k = 0; k < 3; k++) {
                a[k] = rows[r][k] * f->d;
                rhs -= rows[r][k] * f->c[k];
            }
            const double n2 = dltcal__dot3(a, a);
            if (!dltcal__isfinite(n2))
                return DLTCAL_ENONFINITE; /* pixels beyond the arithmetic */
            if (!(n2 > 0))
                continue;
            const double w = 1 / n2, wa[3] = {a[0] * w, a[1] * w, a[2] * w};
            A[0] += wa[0] * a[0];
            A[1] += wa[0] * a[1];
            A[2] += wa[0] * a[2];
            A[4] += wa[1] * a[1];
            A[5] += wa[1] * a[2];
            A[8] += wa[2] * a[2];
            b[0] += wa[0] * rhs;
            b[1] += wa[1] * rhs;
            b[2] += wa[2] * rhs;
        }
    }
    double Xp[3];
    if (solve3(A, b, Xp) != 0)
        return DLTCAL_ERAYS;
    for (int k = 0; k < 3; k++)
        X[k] = f->c[k] + f->d * Xp[k];
    return finite_n(X, 3) ? DLTCAL_OK : DLTCAL_ERAYS;
}

/* The cost sum(du^2 + dv^2) at X and, if JtJ is not NULL, the normal
 * equations J^T J (3x3, the upper triangle) and J^T r. */
static double cost_at(size_t ncams, const dltcal_rig_camera *cams,
                      const dltcal_point2 *q, const double X[3], double *JtJ,
                      double *Jtr)
{
    double cost = 0;
    if (JtJ) {
        for (int k = 0; k < 9; k++)
            JtJ[k] = 0;
        Jtr[0] = Jtr[1] = Jtr[2] = 0;
    }
    for (size_t i = 0; i < ncams; i++) {
        if (!seen(&q[i]))
            continue;
        double p[2], J[6];
        project(&cams[i], X, p, JtJ ? J : NULL, NULL, 1);
        const double r[2] = {p[0] - q[i].u, p[1] - q[i].v};
        cost += r[0] * r[0] + r[1] * r[1];
        if (JtJ) {
            add_jtj(JtJ, J);
            Jtr[0] += J[0] * r[0] + J[3] * r[1];
            Jtr[1] += J[1] * r[0] + J[4] * r[1];
            Jtr[2] += J[2] * r[0] + J[5] * r[1];
        }
    }
    return cost;
}

/* Levenberg-Marquardt on X: Gauss-Newton steps while they lower the cost,
 * the damping raised only when one does not. Near the minimum the cost
 * cannot see a step (its decrease is below its rounding) while the
 * gradient still can: Gauss-Newton steps that predict a decrease below
 * 1e-8 of the cost are taken as they are. An undamped step below
 * TRI_ACCEPT of the size (|X| + scale, scale the size of the rig) ends the
 * loop taken but not evaluated: Gauss-Newton's next step would be smaller
 * by the rate of its convergence (about the residual over the focal
 * length, 1e-3 for 1 px), which leaves a gradient below 1e-12 of
 * |J| |r|. Each trial is evaluated once, with its Jacobian; JtJ (out) is
 * J^T J at the last X evaluated (within TRI_ACCEPT of the X returned),
 * *cost_out the cost there. lanes_refine makes the same steps. */
static int refine(size_t ncams, const dltcal_rig_camera *cams, const dltcal_point2 *q,
                  int max_iter, double scale, double X[3], int *iterations, double JtJ[9],
                  double *cost_out)
{
    double Jtr[3], lambda = 0;
    double cost = cost_at(ncams, cams, q, X, JtJ, Jtr);
    int it = 0;
    *cost_out = cost;
    if (!dltcal__isfinite(cost))
        return DLTCAL_ENONFINITE; /* pixels whose squares overflow */
    while (it < max_iter && cost > 0) {
        double A[9], step[3], Xt[3], JtJt[9], Jtrt[3];
        for (int k = 0; k < 9; k++)
            A[k] = JtJ[k];
        A[0] += lambda * JtJ[0];
        A[4] += lambda * JtJ[4];
        A[8] += lambda * JtJ[8];
        if (solve3(A, Jtr, step) != 0)
            return DLTCAL_ERAYS;
        for (int k = 0; k < 3; k++)
            Xt[k] = X[k] - step[k];
        it++;
        const double size = dltcal__fabs(X[0]) + dltcal__fabs(X[1]) + dltcal__fabs(X[2]) +
                            scale;
        const double len = dltcal__fabs(step[0]) + dltcal__fabs(step[1]) +
                           dltcal__fabs(step[2]);
        if (len <= 1e-14 * size)
            break;
        if (lambda == 0 && len <= TRI_ACCEPT * size) {
            for (int k = 0; k < 3; k++)
                X[k] = Xt[k];
            break;
        }
        const int tiny = lambda == 0 && dltcal__dot3(step, Jtr) <= 1e-8 * cost;
        const double ct = cost_at(ncams, cams, q, Xt, JtJt, Jtrt);
        if (tiny || (ct < cost && dltcal__isfinite(ct))) {
            for (int k = 0; k < 3; k++)
                X[k] = Xt[k], Jtr[k] = Jtrt[k];
            for (int k = 0; k < 9; k++)
                JtJ[k] = JtJt[k];
            cost = ct;
            lambda = lambda * 0.1 < 1e-9 ? 0 : lambda * 0.1;
        } else if ((lambda = lambda == 0 ? 1e-6 : lambda * 10) > 1e12) {
            break;
        }
    }
    *iterations = it;
    *cost_out = cost;
    return finite_n(X, 3) ? DLTCAL_OK : DLTCAL_ENONFINITE;
}

/* The ray from camera i's centre to X (not normalised) into u; 0 if it
 * has none. */
static int ray(const dltcal_rig_camera *cams, size_t i, const frame *f, const double X[3],
               double u[3])
{
    double C[3];
    if (centre_of(f->cc, cams, i, C) != DLTCAL_OK)
        return 0;
    for (int k = 0; k < 3; k++)
        u[k] = X[k] - C[k];
    return u[0] != 0 || u[1] != 0 || u[2] != 0;
}

/* The widest pair of rays from the seen cameras' centres to X, as
 * pair[0] = |a x b| and pair[1] = a . b (the sine and cosine of its angle
 * times |a| |b|; 0 and 1 when there is no pair). A pair is wider when its
 * cotangent a . b / |a x b| is smaller. */
static void widest_pair(size_t ncams, const dltcal_rig_camera *cams,
                        const dltcal_point2 *q, const frame *f, const double X[3],
                        double pair[2])
{
    double best_c = 0, best_d = 1;
    int have = 0;
    for (size_t i = 0; i + 1 < ncams; i++) {
        double a[3];
        if (!seen(&q[i]) || !ray(cams, i, f, X, a))
            continue;
        for (size_t j = i + 1; j < ncams; j++) {
            double b[3], x[3];
            if (!seen(&q[j]) || !ray(cams, j, f, X, b))
                continue;
            dltcal__cross3(a, b, x);
            const double c = dltcal__norm3(x), d = dltcal__dot3(a, b);
            if (!have || d * best_c < best_d * c)
                best_c = c, best_d = d, have = 1;
        }
    }
    pair[0] = best_c;
    pair[1] = best_d;
}

/* The angle (degrees) of a pair: atan2(|a x b|, a . b), accurate at every
 * angle (unlike acos of the cosine). */
static double pair_angle(const double pair[2])
{
    if (pair[0] == 0)
        return pair[1] < 0 ? 180 : 0;
    return dltcal__atan2(pair[0], pair[1]) * 180 / PI;
}

/* Whether the pair's angle is below min_deg; the angle is computed only
 * when neither tan(x) < 2x (0 < x <= 1.16) nor a right or obtuse angle
 * can tell. */
static int too_parallel(const double pair[2], double min_deg)
{
    const double x = min_deg * PI / 180;
    if (x <= 1.16 && pair[1] > 0 && pair[0] >= 2 * x * pair[1])
        return 0;
    if (x <= PI / 2 && pair[1] <= 0 && pair[0] > 0)
        return 0;
    return pair_angle(pair) < min_deg;
}

/* J^T J's determinant and leading minors (upper triangle): whether the
 * covariance exists; its cofactors into c (may be NULL). */
static int invertible(const double A[9], double *det, double c[6])
{
    const double a = A[0], b = A[1], cc = A[2], d = A[4], e = A[5], f = A[8];
    const double c00 = d * f - e * e, c01 = cc * e - b * f, c02 = b * e - cc * d;
    *det = a * c00 + b * c01 + cc * c02;
    if (c) {
        c[0] = c00, c[1] = c01, c[2] = c02;
        c[3] = a * f - cc * cc, c[4] = b * cc - a * e, c[5] = a * d - b * b;
    }
    return *det > 0 && a > 0 && a * d - b * b > 0;
}

/* The covariance of X for sigma_px from J^T J (upper triangle), into r:
 * the inverse by its cofactors. */
static int covariance(const double A[9], double sigma_px, dltcal_triangulation *r)
{
    double det, c[6];
    if (!invertible(A, &det, c))
        return DLTCAL_ERAYS;
    const double s = sigma_px * sigma_px / det;
    const double inv[3][3] = {{c[0], c[1], c[2]}, {c[1], c[3], c[4]}, {c[2], c[4], c[5]}};
    for (int j = 0; j < 3; j++)
        for (int k = 0; k < 3; k++)
            r->cov[j][k] = s * inv[j][k];
    for (int k = 0; k < 3; k++)
        r->sigma[k] = dltcal__sqrt(r->cov[k][k]);
    return DLTCAL_OK;
}

/* The depth of X in camera c (> 0: in front); sign is det_sign(c). */
DLTCAL__INLINE double depth_of(const dltcal_rig_camera *c, const double X[3], double sign)
{
    const double *m = c->has_lens ? &c->pose.R[2][0] : &c->P.m[2][0];
    const double w = c->has_lens ? c->pose.t[2] : m[3];
    return (c->has_lens ? 1 : sign) * (m[0] * X[0] + m[1] * X[1] + m[2] * X[2] + w);
}

/* What a point's status needs: the cameras that have it behind them,
 * the widest pair of rays (pair_angle's pair) and whether J^T J is
 * invertible (the covariance exists). */
typedef struct {
    size_t n_behind, behind_camera;
    double pair[2];
    int invertible;
} verdict;

/* The verdict of X (world) with J^T J (world units, upper triangle). */
static void judge_status(size_t ncams, const dltcal_rig_camera *cams, const dltcal_point2 *q,
                         const frame *f, const double X[3], const double JtJ[9], verdict *v)
{
    v->n_behind = v->behind_camera = 0;
    for (size_t i = 0; i < ncams; i++) {
        if (!seen(&q[i]))
            continue;
        const double sign = i < TRI_CACHE ? f->cc->sign[i] : det_sign(&cams[i]);
        if (!(depth_of(&cams[i], X, sign) > 0) && v->n_behind++ == 0)
            v->behind_camera = i;
    }
    widest_pair(ncams, cams, q, f, X, v->pair);
    double det;
    v->invertible = invertible(JtJ, &det, NULL);
}

/* What a result reports besides the status: the residuals (camera_px, may
 * be NULL, too), the ray angle of the verdict's pair, the uncertainty of
 * X from J^T J. Into r (r->ncams set). */
static int judge_report(size_t ncams, const dltcal_rig_camera *cams, const dltcal_point2 *q,
                        const double X[3], const double JtJ[9], double sigma_px,
                        const verdict *v, dltcal_triangulation *r, double *camera_px)
{
    double sum = 0, max2 = 0;
    for (size_t i = 0; i < ncams; i++) {
        if (camera_px)
            camera_px[i] = nan_value();
        if (!seen(&q[i]))
            continue;
        double p[2];
        project(&cams[i], X, p, NULL, NULL, 1);
        const double e2 = (p[0] - q[i].u) * (p[0] - q[i].u) +
                          (p[1] - q[i].v) * (p[1] - q[i].v);
        sum += e2;
        max2 = e2 > max2 ? e2 : max2;
        if (camera_px)
            camera_px[i] = dltcal__sqrt(e2);
    }
    r->max_px = dltcal__sqrt(max2);
    r->rms_px = dltcal__sqrt(sum / (double)r->ncams);
    r->dltdv_res_px = dltcal__sqrt(sum / (double)(2 * r->ncams - 3));
    r->max_ray_angle_deg = pair_angle(v->pair);
    return covariance(JtJ, sigma_px, r);
}

/* The points every camera sees, TRI_LANES at a time (see TRI_LANES):
 * linear() and refine() lane by lane, in the frame of every camera (the
 * cache's), with the same operations in the same order on every lane and
 * every instruction set (the loops over the lanes hold no control flow:
 * selects, and divisions guarded so that no lane divides by zero). */
typedef struct {
    size_t n;                                            /* lanes in use */
    double u[TRI_ALL][TRI_LANES], v[TRI_ALL][TRI_LANES]; /* the pixels */
} lanes_in;

typedef struct {
    double X[3][TRI_LANES];  /* X' */
    double A[6][TRI_LANES];  /* J^T J at X' (00 01 02 11 12 22) */
    double g[3][TRI_LANES];  /* J^T r */
    double cost[TRI_LANES];
    double ok[TRI_LANES];    /* 1, or 0 for DLTCAL_ERAYS */
    double over[TRI_LANES];  /* 1: a row not finite (DLTCAL_ENONFINITE) */
    double it[TRI_LANES];    /* iterations */
    /* the verdict (judge_status's, in the frame) */
    double behind[TRI_LANES], first[TRI_LANES], pc[TRI_LANES], pd[TRI_LANES],
        inv[TRI_LANES];
} lanes;

/* solve3, without branches: returns 1.0 if every pivot is positive (x is
 * then solve3's, bit for bit), else 0.0 (x finite but meaningless). */
DLTCAL__INLINE double solve3_lane(double a0, double a1, double a2, double a4, double a5,
                                  double a8, double b0, double b1, double b2, double *x0,
                                  double *x1, double *x2)
{
    const double d0 = a0, p0 = d0 > 0 ? d0 : 1;
    const double i0 = 1 / p0, l10 = a1 * i0, l20 = a2 * i0;
    const double d1 = a4 - l10 * a1, p1 = d1 > 0 ? d1 : 1;
    const double i1 = 1 / p1, l21 = (a5 - l20 * a1) * i1;
    const double d2 = a8 - l20 * a2 - l21 * l21 * d1, p2 = d2 > 0 ? d2 : 1;
    const double y0 = b0, y1 = b1 - l10 * y0, y2 = b2 - l20 * y0 - l21 * y1;
    *x2 = y2 / p2;
    *x1 = y1 * i1 - l21 * *x2;
    *x0 = y0 * i0 - l10 * *x1 - l20 * *x2;
    return (double)((d0 > 0) & (d1 > 0) & (d2 > 0));
}

/* cost_at on every lane at X (the lanes' X'), with J^T J and J^T r. */
DLTCAL__INLINE void lanes_cost(const cam_cache *cc, size_t ncams, const lanes_in *px,
                               const double (*X)[TRI_LANES], double *cost,
                               double (*A)[TRI_LANES], double (*g)[TRI_LANES])
{
    for (int l = 0; l < TRI_LANES; l++) {
        cost[l] = 0;
        for (int k = 0; k < 6; k++)
            A[k][l] = 0;
        g[0][l] = g[1][l] = g[2][l] = 0;
    }
    for (size_t i = 0; i < ncams; i++) {
        const double(*m)[4] = cc->Pf[i];
        for (int l = 0; l < TRI_LANES; l++) {
            const double x = X[0][l], y = X[1][l], z = X[2][l];
            const double h0 = m[0][0] * x + m[0][1] * y + m[0][2] * z + m[0][3];
            const double h1 = m[1][0] * x + m[1][1] * y + m[1][2] * z + m[1][3];
            const double h2 = m[2][0] * x + m[2][1] * y + m[2][2] * z + m[2][3];
            const double iz = 1 / (h2 != 0 ? h2 : 1) + (h2 != 0 ? 0 : dltcal__inf());
            const double u = h0 * iz, v = h1 * iz;
            const double J0 = (m[0][0] - u * m[2][0]) * iz, J1 = (m[0][1] - u * m[2][1]) * iz,
                         J2 = (m[0][2] - u * m[2][2]) * iz, J3 = (m[1][0] - v * m[2][0]) * iz,
                         J4 = (m[1][1] - v * m[2][1]) * iz, J5 = (m[1][2] - v * m[2][2]) * iz;
            const double r0 = u - px->u[i][l], r1 = v - px->v[i][l];
            cost[l] += r0 * r0 + r1 * r1;
            A[0][l] += J0 * J0 + J3 * J3;
            A[1][l] += J0 * J1 + J3 * J4;
            A[2][l] += J0 * J2 + J3 * J5;
            A[3][l] += J1 * J1 + J4 * J4;
            A[4][l] += J1 * J2 + J4 * J5;
            A[5][l] += J2 * J2 + J5 * J5;
            g[0][l] += J0 * r0 + J3 * r1;
            g[1][l] += J1 * r0 + J4 * r1;
            g[2][l] += J2 * r0 + J5 * r1;
        }
    }
}

/* linear() on every lane, in the frame (rows from P'), into ln->X, ln->ok. */
DLTCAL__INLINE void lanes_linear(const cam_cache *cc, size_t ncams, const lanes_in *px,
                                 lanes *ln)
{
    /* the normal equations in ln->A and ln->g, for the while */
    for (int l = 0; l < TRI_LANES; l++) {
        for (int k = 0; k < 6; k++)
            ln->A[k][l] = 0;
        ln->g[0][l] = ln->g[1][l] = ln->g[2][l] = 0;
        ln->over[l] = 0;
    }
    for (size_t i = 0; i < ncams; i++) {
        const double(*m)[4] = cc->Pf[i];
        for (int r = 0; r < 2; r++)
            for (int l = 0; l < TRI_LANES; l++) {
                const double w = r ? px->v[i][l] : px->u[i][l];
                const double a0 = w * m[2][0] - m[r][0], a1 = w * m[2][1] - m[r][1],
                             a2 = w * m[2][2] - m[r][2], rhs = -(w * m[2][3] - m[r][3]);
                const double n2 = a0 * a0 + a1 * a1 + a2 * a2;
                const int fin = dltcal__fabs(n2) <= DBL_MAX;
                ln->over[l] = fin ? ln->over[l] : 1;
                const double s = (fin & (n2 > 0)) ? 1 / (n2 > 0 ? n2 : 1) : 0;
                const double wa0 = a0 * s, wa1 = a1 * s, wa2 = a2 * s;
                ln->A[0][l] += wa0 * a0;
                ln->A[1][l] += wa0 * a1;
                ln->A[2][l] += wa0 * a2;
                ln->A[3][l] += wa1 * a1;
                ln->A[4][l] += wa1 * a2;
                ln->A[5][l] += wa2 * a2;
                ln->g[0][l] += wa0 * rhs;
                ln->g[1][l] += wa1 * rhs;
                ln->g[2][l] += wa2 * rhs;
            }
    }
    for (int l = 0; l < TRI_LANES; l++) {
        double x0, x1, x2;
        const double ok = solve3_lane(ln->A[0][l], ln->A[1][l], ln->A[2][l], ln->A[3][l],
                                      ln->A[4][l], ln->A[5][l], ln->g[0][l], ln->g[1][l],
                                      ln->g[2][l], &x0, &x1, &x2);
        const double fin = ok * (1 - ln->over[l]) *
                           (double)((dltcal__fabs(x0) <= DBL_MAX) &
                                    (dltcal__fabs(x1) <= DBL_MAX) &
                                    (dltcal__fabs(x2) <= DBL_MAX));
        ln->ok[l] = fin;
        /* a lane that failed goes on at the frame's centre, harmlessly */
        ln->X[0][l] = fin != 0 ? x0 : 0;
        ln->X[1][l] = fin != 0 ? x1 : 0;
        ln->X[2][l] = fin != 0 ? x2 : 0;
    }
}

/* The first half of a round of refine() on every lane still active (act):
 * the damped step and its tests; the trial points into Xt, act to the
 * lanes whose trial is to be evaluated. Returns whether any is. */
DLTCAL__INLINE int lanes_step(const cam_cache *cc, lanes *ln, double *act,
                              const double *lambda, double Xt[3][TRI_LANES],
                              double tiny[TRI_LANES])
{
    const double *c = cc->c, d = cc->d;
    int going = 0;
    for (int l = 0; l < TRI_LANES; l++) {
        const double lm = lambda[l];
        double s0, s1, s2;
        const double sok = solve3_lane(ln->A[0][l] + lm * ln->A[0][l], ln->A[1][l],
                                       ln->A[2][l], ln->A[3][l] + lm * ln->A[3][l],
                                       ln->A[4][l], ln->A[5][l] + lm * ln->A[5][l],
                                       ln->g[0][l], ln->g[1][l], ln->g[2][l], &s0, &s1, &s2);
        const double a = act[l], alive = a * sok;
        ln->ok[l] = ln->ok[l] * (1 - a * (1 - sok));
        ln->it[l] += a;
        const double x0 = ln->X[0][l], x1 = ln->X[1][l], x2 = ln->X[2][l];
        /* refine()'s tests in world units: X = c + d X', a step d s */
        const double size = dltcal__fabs(c[0] + d * x0) + dltcal__fabs(c[1] + d * x1) +
                            dltcal__fabs(c[2] + d * x2) + d;
        const double len = d * (dltcal__fabs(s0) + dltcal__fabs(s1) + dltcal__fabs(s2));
        const double stop = (double)(len <= 1e-14 * size);
        const double take = (1 - stop) * (double)((lm == 0) & (len <= TRI_ACCEPT * size));
        const double go = alive * (1 - stop) * (1 - take);
        /* the step taken unevaluated; the trial at the step where one
         * goes on, else at X (harmless) */
        ln->X[0][l] = alive * take != 0 ? x0 - s0 : x0;
        ln->X[1][l] = alive * take != 0 ? x1 - s1 : x1;
        ln->X[2][l] = alive * take != 0 ? x2 - s2 : x2;
        Xt[0][l] = go != 0 ? x0 - s0 : ln->X[0][l];
        Xt[1][l] = go != 0 ? x1 - s1 : ln->X[1][l];
        Xt[2][l] = go != 0 ? x2 - s2 : ln->X[2][l];
        tiny[l] = (double)((lm == 0) & (s0 * ln->g[0][l] + s1 * ln->g[1][l] +
                                              s2 * ln->g[2][l] <=
                                          1e-8 * ln->cost[l]));
        act[l] = go;
        going |= go != 0;
    }
    return going;
}

/* The second half: the trials' cost and their acceptance. */
DLTCAL__INLINE void lanes_take(const cam_cache *cc, size_t ncams, int max_iter,
                               const lanes_in *px, lanes *ln, double *act, double *lambda,
                               const double Xt[3][TRI_LANES], const double tiny[TRI_LANES])
{
    double At[6][TRI_LANES], gt[3][TRI_LANES], ct[TRI_LANES];
    lanes_cost(cc, ncams, px, Xt, ct, At, gt);
    for (int l = 0; l < TRI_LANES; l++) {
        const double a = act[l], c = ct[l];
        const double take = a * (double)((tiny[l] != 0) | ((c < ln->cost[l]) & (c - c == 0)));
        for (int k = 0; k < 3; k++) {
            ln->X[k][l] = take != 0 ? Xt[k][l] : ln->X[k][l];
            ln->g[k][l] = take != 0 ? gt[k][l] : ln->g[k][l];
        }
        for (int k = 0; k < 6; k++)
            ln->A[k][l] = take != 0 ? At[k][l] : ln->A[k][l];
        ln->cost[l] = take != 0 ? c : ln->cost[l];
        const double lm = lambda[l], down = lm * 0.1 < 1e-9 ? 0 : lm * 0.1,
                     up = lm == 0 ? 1e-6 : lm * 10;
        lambda[l] = take != 0 ? down : (a != 0 ? up : lm);
        const double more = a * (double)((take != 0) | (up <= 1e12));
        act[l] = more * (double)((ln->it[l] < max_iter) & (ln->cost[l] > 0));
    }
}

/* judge_status on every lane, in the frame: the depths from P', the rays
 * from the centres in the frame (cc->Cf; the pair scaled by 1 / d^2,
 * which no test of it sees), J^T J' (d^2 J^T J: the same signs). */
DLTCAL__INLINE void lanes_verdict(const cam_cache *cc, size_t ncams, lanes *ln)
{
    for (int l = 0; l < TRI_LANES; l++)
        ln->behind[l] = ln->first[l] = 0;
    for (size_t i = 0; i < ncams; i++) {
        const double *m = cc->Pf[i][2], sign = cc->sign[i];
        for (int l = 0; l < TRI_LANES; l++) {
            const double depth =
                sign * (m[0] * ln->X[0][l] + m[1] * ln->X[1][l] + m[2] * ln->X[2][l] + m[3]);
            const double back = (double)!(depth > 0);
            ln->first[l] = back * (double)(ln->behind[l] == 0) != 0 ? (double)i : ln->first[l];
            ln->behind[l] += back;
        }
    }
    /* widest_pair's choice, d c' < d' c (c = |a x b|, primes: the best so
     * far), decided on c^2 (a square root in the loop would keep it from
     * vectorizing: errno): by the signs of the two sides, else by their
     * squares. The square root of the best, after. */
    for (int l = 0; l < TRI_LANES; l++)
        ln->pc[l] = 0, ln->pd[l] = 1, ln->inv[l] = 0;
    for (size_t i = 0; i + 1 < ncams; i++)
        for (size_t j = i + 1; j < ncams; j++) {
            const double *ci = cc->Cf[i], *cj = cc->Cf[j];
            const int first = i == 0 && j == 1; /* the first pair: no best yet */
            for (int l = 0; l < TRI_LANES; l++) {
                const double a[3] = {ln->X[0][l] - ci[0], ln->X[1][l] - ci[1],
                                     ln->X[2][l] - ci[2]};
                const double b[3] = {ln->X[0][l] - cj[0], ln->X[1][l] - cj[1],
                                     ln->X[2][l] - cj[2]};
                double x[3];
                dltcal__cross3(a, b, x);
                const double c2 = dltcal__dot3(x, x), d = dltcal__dot3(a, b);
                const double pc2 = ln->pc[l], pd = ln->pd[l];
                const int lneg = (d < 0) & (pc2 > 0), rneg = (pd < 0) & (c2 > 0);
                const double l2 = d * d * pc2, r2 = pd * pd * c2;
                const int less = (lneg & !rneg) | (!lneg & !rneg & (l2 < r2)) |
                                 (lneg & rneg & (l2 > r2));
                const int wider = first | less;
                ln->pc[l] = wider ? c2 : pc2;
                ln->pd[l] = wider ? d : pd;
            }
        }
    for (int l = 0; l < TRI_LANES; l++)
        ln->pc[l] = dltcal__sqrt(ln->pc[l]);
    for (int l = 0; l < TRI_LANES; l++) {
        const double a = ln->A[0][l], b = ln->A[1][l], e = ln->A[2][l], d = ln->A[3][l],
                     f = ln->A[4][l], h = ln->A[5][l];
        const double c00 = d * h - f * f, c01 = e * f - b * h, c02 = b * f - e * d;
        const double det = a * c00 + b * c01 + e * c02;
        ln->inv[l] = (double)((det > 0) & (a > 0) & (a * d - b * b > 0));
    }
}

/* The lanes' points px: the linear solution and, unless linear, refine()'s
 * steps, in the cache's frame, and their verdicts, into out. The work is
 * on the stack (the compiler may then select into it lane by lane). (Not
 * static: target_clones wants an external name; hidden. Cloned for AVX2
 * and AVX-512.) */
void dltcal__triangulate_lanes(const cam_cache *cc, size_t ncams, int linear, int max_iter,
                               const lanes_in *px, lanes *out);
DLTCAL__HOT DLTCAL__NOINLINE void dltcal__triangulate_lanes(const cam_cache *cc, size_t ncams, int linear,
                                           int max_iter, const lanes_in *px, lanes *out)
{
    lanes w, *ln = &w;
    lanes_linear(cc, ncams, px, ln);
    lanes_cost(cc, ncams, px, (const double(*)[TRI_LANES])ln->X, ln->cost, ln->A, ln->g);
    double act[TRI_LANES], lambda[TRI_LANES];
    int any = 0;
    for (int l = 0; l < TRI_LANES; l++) {
        ln->it[l] = 0;
        lambda[l] = 0;
        const double c = ln->cost[l]; /* not finite: lane_end's DLTCAL_ENONFINITE */
        act[l] = linear ? 0 : ln->ok[l] * (double)((max_iter > 0) & (c > 0) & (c - c == 0));
        any |= act[l] != 0;
    }
    for (int round = 0; round < max_iter && any; round++) {
        double Xt[3][TRI_LANES], tiny[TRI_LANES];
        /* When no lane's trial is to be evaluated (each stopped, or took
         * its step unevaluated), the second half would change nothing. */
        if (!lanes_step(cc, ln, act, lambda, Xt, tiny))
            break;
        lanes_take(cc, ncams, max_iter, px, ln, act, lambda,
                   (const double(*)[TRI_LANES])Xt, tiny);
        any = 0;
        for (int l = 0; l < TRI_LANES; l++)
            any |= act[l] != 0;
    }
    lanes_verdict(cc, ncams, ln);
    *out = w;
}

static int check_options(const dltcal_triangulate_options *o)
{
    return o && (o->max_iterations < 0 || !(o->sigma_px >= 0) ||
                 !(o->min_ray_angle_deg >= 0))
               ? DLTCAL_EINVAL
               : DLTCAL_OK;
}

static int check_cameras(size_t ncams, const dltcal_rig_camera *cams)
{
    for (size_t i = 0; i < ncams; i++) {
        int st = camera_ok(&cams[i]);
        if (st != DLTCAL_OK)
            return st;
    }
    return DLTCAL_OK;
}

/* A result to fill: all of it when full, else what the status needs. */
static void clear(dltcal_triangulation *r, int full)
{
    const dltcal_triangulation zero = {0};
    if (full) {
        *r = zero;
        return;
    }
    r->ncams = r->n_behind = r->behind_camera = 0;
    r->iterations = 0;
}

/* A point's first look: DLTCAL_ENONFINITE for an infinite pixel; *all
 * (out): every camera sees it and the call has their frame (the lanes). */
static int point_start(size_t ncams, const cam_cache *cc, const dltcal_point2 *q, int *all)
{
    int st = DLTCAL_OK;
    size_t n = 0;
    for (size_t i = 0; i < ncams; i++) {
        const int s = seen(&q[i]);
        if (s && (!dltcal__isfinite(q[i].u) || !dltcal__isfinite(q[i].v)))
            st = DLTCAL_ENONFINITE;
        n += (size_t)s;
    }
    *all = TRI_USE_LANES && st == DLTCAL_OK && cc->all && n == ncams;
    return st;
}

/* The maximum iterations opt asks. */
static int max_iter_of(const dltcal_triangulate_options *opt)
{
    return opt && opt->max_iterations ? opt->max_iterations : TRI_MAX_ITER;
}

/* X (world) of a point on its own: its frame f (out), the linear start
 * and, unless opt asks for the linear solution, refine(); J^T J at X
 * into JtJ. A cost that is not finite (pixels so far off that their
 * squares overflow) is DLTCAL_ENONFINITE: never a point with an infinite
 * residual. */
static int point_alone(size_t ncams, const dltcal_rig_camera *cams, const dltcal_point2 *q,
                       const dltcal_triangulate_options *opt, frame *f, double X[3],
                       double JtJ[9], size_t *nseen, int *iterations)
{
    int st = make_frame(ncams, cams, f->cc, q, f->c, &f->d, nseen);
    double Jtr[3], cost;
    if (st == DLTCAL_OK)
        st = linear(ncams, cams, q, f, X);
    if (st == DLTCAL_OK && !(opt && opt->linear))
        st = refine(ncams, cams, q, max_iter_of(opt), f->d, X, iterations, JtJ, &cost);
    else if (st == DLTCAL_OK)
        cost = cost_at(ncams, cams, q, X, JtJ, Jtr);
    if (st == DLTCAL_OK && !dltcal__isfinite(cost))
        st = DLTCAL_ENONFINITE;
    return st;
}

/* The minimum angle between rays that opt asks. */
static double min_angle_of(const dltcal_triangulate_options *opt)
{
    return opt && opt->min_ray_angle_deg > 0 ? opt->min_ray_angle_deg : TRI_MIN_ANGLE_DEG;
}

/* A point's last checks after its report (st: its status so far): rays
 * too parallel, a camera it is behind; X (or NaN) into Xout. Returns the
 * status. */
DLTCAL__INLINE int point_last(const dltcal_triangulate_options *opt, const double X[3],
                              const verdict *v, int st, dltcal_point3 *Xout)
{
    if (st == DLTCAL_OK && too_parallel(v->pair, min_angle_of(opt)))
        st = DLTCAL_ERAYS;
    if (st == DLTCAL_OK && v->n_behind)
        st = DLTCAL_EBEHIND;
    const int keep = st == DLTCAL_OK || st == DLTCAL_EBEHIND;
    Xout->x = keep ? X[0] : nan_value();
    Xout->y = keep ? X[1] : nan_value();
    Xout->z = keep ? X[2] : nan_value();
    return st;
}

/* What follows X (st: DLTCAL_OK so far, or the point's failure) and its
 * verdict v: with full, the report; the status; X written (NaN unless
 * DLTCAL_OK or DLTCAL_EBEHIND). r is scratch when full is 0. */
static int point_end(size_t ncams, const dltcal_rig_camera *cams, const dltcal_point2 *q,
                     const dltcal_triangulate_options *opt, int full, const double X[3],
                     const double JtJ[9], const verdict *v, size_t nseen, int iterations,
                     int st, dltcal_point3 *Xout, dltcal_triangulation *r, double *camera_px)
{
    clear(r, full);
    r->ncams = nseen;
    r->iterations = iterations;
    if (st == DLTCAL_OK) {
        r->n_behind = v->n_behind;
        r->behind_camera = v->behind_camera;
        st = v->invertible ? DLTCAL_OK : DLTCAL_ERAYS;
        if (full)
            st = judge_report(ncams, cams, q, X, JtJ,
                              opt && opt->sigma_px > 0 ? opt->sigma_px : 1, v, r, camera_px);
    }
    for (size_t i = 0; st != DLTCAL_OK && camera_px && i < ncams; i++)
        camera_px[i] = nan_value();
    return r->status = point_last(opt, X, v, st, Xout);
}

/* One point, the options and cameras already checked, on its own. */
static DLTCAL__NOINLINE int triangulate_alone(size_t ncams, const dltcal_rig_camera *cams,
                             const cam_cache *cc, const dltcal_point2 *q, int st,
                             const dltcal_triangulate_options *opt, int full,
                             dltcal_point3 *Xout, dltcal_triangulation *r, double *camera_px)
{
    frame f;
    f.cc = cc;
    double X[3] = {0, 0, 0}, JtJ[9];
    size_t nseen = 0;
    int iterations = 0;
    verdict v;
    if (st == DLTCAL_OK)
        st = point_alone(ncams, cams, q, opt, &f, X, JtJ, &nseen, &iterations);
    if (st == DLTCAL_OK)
        judge_status(ncams, cams, q, &f, X, JtJ, &v);
    return point_end(ncams, cams, q, opt, full, X, JtJ, &v, nseen, iterations, st, Xout, r,
                     camera_px);
}

/* Lane l's point after dltcal__triangulate_lanes: X into the world (X),
 * what its status needs (v) and its status so far. */
DLTCAL__INLINE int lane_point(const cam_cache *cc, const lanes *ln, int l, double X[3],
                              verdict *v)
{
    for (int k = 0; k < 3; k++)
        X[k] = cc->c[k] + cc->d * ln->X[k][l];
    int st = ln->over[l] != 0 ? DLTCAL_ENONFINITE : ln->ok[l] != 0 ? DLTCAL_OK : DLTCAL_ERAYS;
    if (st == DLTCAL_OK && (!finite_n(X, 3) || !dltcal__isfinite(ln->cost[l])))
        st = DLTCAL_ENONFINITE;
    v->n_behind = (size_t)ln->behind[l];
    v->behind_camera = (size_t)ln->first[l];
    v->pair[0] = ln->pc[l];
    v->pair[1] = ln->pd[l];
    v->invertible = ln->inv[l] != 0;
    return st;
}

/* Lane l's point when no report is wanted: its status, and X (or NaN)
 * into Xout, by the rules of the reported path (point_end's). Inlined in
 * the batch's loop over the lanes. */
DLTCAL__INLINE int lane_last(const cam_cache *cc, const lanes *ln, int l,
                             const dltcal_triangulate_options *opt, dltcal_point3 *Xout)
{
    double X[3];
    verdict v;
    int st = lane_point(cc, ln, l, X, &v);
    if (st == DLTCAL_OK && !v.invertible)
        st = DLTCAL_ERAYS;
    return point_last(opt, X, &v, st, Xout);
}

/* Lane l's point after dltcal__triangulate_lanes: X and J^T J into the
 * world, its status (r scratch when full is 0). */
static DLTCAL__NOINLINE int lane_end(size_t ncams, const dltcal_rig_camera *cams, const cam_cache *cc,
                    const lanes *ln, int l, const dltcal_point2 *q,
                    const dltcal_triangulate_options *opt, int full, dltcal_point3 *Xout,
                    dltcal_triangulation *r, double *camera_px)
{
    if (!full)
        return r->status = lane_last(cc, ln, l, opt, Xout);
    double X[3], JtJ[9] = {0}, s = 1 / (cc->d * cc->d);
    verdict v;
    const int st = lane_point(cc, ln, l, X, &v);
    static const int at[6] = {0, 1, 2, 4, 5, 8}; /* J' = d J in the frame */
    for (int k = 0; k < 6; k++)
        JtJ[at[k]] = ln->A[k][l] * s;
    return point_end(ncams, cams, q, opt, full, X, JtJ, &v, ncams, (int)ln->it[l], st, Xout,
                     r, camera_px);
}

/* The lanes' points px solved into ln; the unused lanes repeat lane 0. */
static void solve_lanes(const cam_cache *cc, size_t ncams,
                        const dltcal_triangulate_options *opt, lanes_in *px, lanes *ln)
{
    for (size_t l = px->n; l < TRI_LANES; l++)
        for (size_t i = 0; i < ncams; i++) {
            px->u[i][l] = px->u[i][0];
            px->v[i][l] = px->v[i][0];
        }
    dltcal__triangulate_lanes(cc, ncams, opt && opt->linear, max_iter_of(opt), px, ln);
}

/* Add q to the next lane. */
static void to_lane(size_t ncams, const dltcal_point2 *q, lanes_in *ln)
{
    for (size_t i = 0; i < ncams; i++) {
        ln->u[i][ln->n] = q[i].u;
        ln->v[i][ln->n] = q[i].v;
    }
    ln->n++;
}

int dltcal_triangulate(size_t ncams, const dltcal_rig_camera *cams,
                       const dltcal_point2 *pixels,
                       const dltcal_triangulate_options *opt, dltcal_point3 *Xout,
                       dltcal_triangulation *result, double *camera_px)
{
    dltcal_triangulation tmp, *r = result ? result : &tmp;
    const dltcal_triangulation zero = {0};
    *r = zero;
    if (!cams || !pixels || !Xout || ncams == 0 || check_options(opt) != DLTCAL_OK)
        return r->status = DLTCAL_EINVAL;
    int st = check_cameras(ncams, cams);
    if (st != DLTCAL_OK) {
        Xout->x = Xout->y = Xout->z = nan_value();
        return r->status = st;
    }
    cam_cache cc;
    cache_cameras(ncams, cams, &cc);
    const int full = result || camera_px;
    int all;
    st = point_start(ncams, &cc, pixels, &all);
    if (!all)
        return triangulate_alone(ncams, cams, &cc, pixels, st, opt, full, Xout, r, camera_px);
    lanes_in px;
    lanes ln;
    px.n = 0;
    to_lane(ncams, pixels, &px);
    solve_lanes(&cc, ncams, opt, &px, &ln);
    return lane_end(ncams, cams, &cc, &ln, 0, pixels, opt, full, Xout, r, camera_px);
}

/* dltcal_triangulate_batch's points, the arguments checked: those every
 * camera sees TRI_LANES at a time, the others on their own. Not inlined:
 * its cache and lanes stay out of its caller's frame (firmware). */
static DLTCAL__NOINLINE int triangulate_points(size_t ncams, const dltcal_rig_camera *cams,
                                               size_t npoints, const dltcal_point2 *pixels,
                                               const dltcal_triangulate_options *opt,
                                               dltcal_point3 *X,
                                               dltcal_triangulation *results,
                                               size_t *nfailed)
{
    size_t failed = 0, idx[TRI_LANES] = {0};
    cam_cache cc;
    cache_cameras(ncams, cams, &cc);
    lanes_in px;
    lanes ln;
    px.n = 0;
    dltcal_triangulation scratch;
    for (size_t i = 0; i <= npoints; i++) {
        /* the lanes when full, and at the end */
        if (px.n == TRI_LANES || (i == npoints && px.n > 0)) {
            solve_lanes(&cc, ncams, opt, &px, &ln);
            for (size_t l = 0; l < px.n; l++) {
                const size_t k = idx[l];
                if (results)
                    failed += lane_end(ncams, cams, &cc, &ln, (int)l, pixels + k * ncams, opt,
                                       1, &X[k], &results[k], NULL) != DLTCAL_OK;
                else
                    failed += lane_last(&cc, &ln, (int)l, opt, &X[k]) != DLTCAL_OK;
            }
            px.n = 0;
        }
        if (i == npoints)
            break;
        const dltcal_point2 *q = pixels + i * ncams;
        int all;
        const int pst = point_start(ncams, &cc, q, &all);
        if (all) {
            idx[px.n] = i;
            to_lane(ncams, q, &px);
        } else {
            failed += triangulate_alone(ncams, cams, &cc, q, pst, opt, results != NULL, &X[i],
                                        results ? &results[i] : &scratch, NULL) != DLTCAL_OK;
        }
    }
    if (nfailed)
        *nfailed = failed;
    return DLTCAL_OK;
}

int dltcal_triangulate_batch(size_t ncams, const dltcal_rig_camera *cams,
                             size_t npoints, const dltcal_point2 *pixels,
                             const dltcal_triangulate_options *opt,
                             dltcal_point3 *X, dltcal_triangulation *results,
                             size_t *nfailed)
{
    if (!cams || !pixels || !X || ncams == 0 || check_options(opt) != DLTCAL_OK)
        return DLTCAL_EINVAL;
    int st = check_cameras(ncams, cams);
    if (st != DLTCAL_OK)
        return st;
    return triangulate_points(ncams, cams, npoints, pixels, opt, X, results, nfailed);
}

/* Each clone of the lanes' pass (for the test that they agree). */
#ifdef DLTCAL__CLONES
#define CLONE_DECL_(isa, name)                                                 \
    void lanes_##name(const cam_cache *, size_t, int, int, const lanes_in *,   \
                      lanes *) __asm__("dltcal__triangulate_lanes." isa);
CLONE_DECL_("default", base)
CLONE_DECL_("arch_x86_64_v3", v3)
CLONE_DECL_("arch_x86_64_v4", v4)
#undef CLONE_DECL_

static int same_lanes(const lanes *a, const lanes *b)
{
    const unsigned char *x = (const void *)a, *y = (const void *)b;
    for (size_t i = 0; i < sizeof *a; i++)
        if (x[i] != y[i])
            return 0;
    return 1;
}
#endif

int dltcal__triangulate_clones_agree(size_t ncams, const dltcal_rig_camera *cams,
                                     size_t npoints, const dltcal_point2 *pixels,
                                     int linear)
{
    cam_cache cc;
    if (ncams == 0 || npoints == 0 || npoints > TRI_LANES ||
        check_cameras(ncams, cams) != DLTCAL_OK)
        return -2;
    cache_cameras(ncams, cams, &cc);
    if (!cc.all)
        return -2;
#ifdef DLTCAL__CLONES
    lanes_in px;
    lanes base, o;
    px.n = 0;
    for (size_t i = 0; i < npoints; i++)
        to_lane(ncams, pixels + i * ncams, &px);
    for (size_t l = px.n; l < TRI_LANES; l++)
        for (size_t i = 0; i < ncams; i++) {
            px.u[i][l] = px.u[i][0];
            px.v[i][l] = px.v[i][0];
        }
    lanes_base(&cc, ncams, linear, TRI_MAX_ITER, &px, &base);
    int compared = 1;
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v3")) {
        lanes_v3(&cc, ncams, linear, TRI_MAX_ITER, &px, &o);
        if (!same_lanes(&base, &o))
            return -1;
        compared++;
    }
    if (__builtin_cpu_supports("x86-64-v4")) {
        lanes_v4(&cc, ncams, linear, TRI_MAX_ITER, &px, &o);
        if (!same_lanes(&base, &o))
            return -1;
        compared++;
    }
    return compared;
#else
    (void)pixels, (void)linear;
    return 0;
#endif
}
