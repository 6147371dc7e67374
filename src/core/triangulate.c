/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* triangulate.c: one world point from its pixels in several calibrated
 * cameras: a linear start from every camera's two rows in a normalised
 * system, then Gauss-Newton (damped when a step does not pay) on the
 * reprojection error, through each camera's lens model. */
#include "dltcal.h"
#include "lens.h"
#include "linalg.h"
#include "portable.h"
#include "rig_geometry.h"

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

/* What the cameras of a call have whatever the point: the centres and
 * det signs of the first TRI_CACHE cameras (the others are computed where
 * needed). */
typedef struct {
    double C[TRI_CACHE][3];
    double sign[TRI_CACHE];
    int status[TRI_CACHE];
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

static void cache_cameras(size_t ncams, const dltcal_rig_camera *cams, cam_cache *cc)
{
    for (size_t i = 0; i < ncams && i < TRI_CACHE; i++) {
        cc->status[i] = centre(&cams[i], cc->C[i]);
        cc->sign[i] = det_sign(&cams[i]);
    }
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

static int make_frame(size_t ncams, const dltcal_rig_camera *cams,
                      const dltcal_point2 *q, frame *f, size_t *nseen)
{
    double C[3], C0[3] = {0, 0, 0}, sum[3] = {0, 0, 0}, ss = 0;
    size_t n = 0;
    for (size_t i = 0; i < ncams; i++) {
        if (!seen(&q[i]))
            continue;
        int st = centre_of(f->cc, cams, i, C);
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
        f->c[k] = C0[k] + sum[k] / (double)n;
        mean2 += (sum[k] / (double)n) * (sum[k] / (double)n);
    }
    const double var = ss / (double)n - mean2;
    f->d = var > 0 ? dltcal__sqrt(var) : 0;
    return f->d > 0 ? DLTCAL_OK : DLTCAL_ERAYS;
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
 * J^T J at the last X evaluated (within TRI_ACCEPT of the X returned). */
static int refine(size_t ncams, const dltcal_rig_camera *cams, const dltcal_point2 *q,
                  int max_iter, double scale, double X[3], int *iterations, double JtJ[9])
{
    double Jtr[3], lambda = 0;
    double cost = cost_at(ncams, cams, q, X, JtJ, Jtr);
    int it = 0;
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

/* What a point's status needs (the depths, the widest pair of rays into
 * pair, J^T J invertible) and, when full, what its result reports: the residuals, the
 * ray angle, the uncertainty of X (J^T J given). Into r. */
static int judge(size_t ncams, const dltcal_rig_camera *cams, const dltcal_point2 *q,
                 const frame *f, const double X[3], const double JtJ[9], double sigma_px,
                 int full, dltcal_triangulation *r, double *camera_px, double pair[2])
{
    double sum = 0, max2 = 0;
    for (size_t i = 0; i < ncams; i++) {
        if (camera_px)
            camera_px[i] = nan_value();
        if (!seen(&q[i]))
            continue;
        const double sign = i < TRI_CACHE ? f->cc->sign[i] : det_sign(&cams[i]);
        if (!(depth_of(&cams[i], X, sign) > 0) && r->n_behind++ == 0)
            r->behind_camera = i;
        if (!full)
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
    widest_pair(ncams, cams, q, f, X, pair);
    if (!full) {
        double det;
        return invertible(JtJ, &det, NULL) ? DLTCAL_OK : DLTCAL_ERAYS;
    }
    r->max_px = dltcal__sqrt(max2);
    r->rms_px = dltcal__sqrt(sum / (double)r->ncams);
    r->dltdv_res_px = dltcal__sqrt(sum / (double)(2 * r->ncams - 3));
    r->max_ray_angle_deg = pair_angle(pair);
    return covariance(JtJ, sigma_px, r);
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

/* One point, the options and cameras already checked. With full 0 only
 * X and the status are asked for (r is scratch): the residuals, the
 * covariance and the ray angle's value are skipped, nothing else. */
static int triangulate_point(size_t ncams, const dltcal_rig_camera *cams,
                             const cam_cache *cc, const dltcal_point2 *q,
                             const dltcal_triangulate_options *opt, int full,
                             dltcal_point3 *Xout, dltcal_triangulation *r,
                             double *camera_px)
{
    clear(r, full);
    Xout->x = Xout->y = Xout->z = nan_value();
    int st = DLTCAL_OK;
    for (size_t i = 0; i < ncams && st == DLTCAL_OK; i++)
        if (seen(&q[i]) && (!dltcal__isfinite(q[i].u) || !dltcal__isfinite(q[i].v)))
            st = DLTCAL_ENONFINITE;
    frame f;
    f.cc = cc;
    if (st == DLTCAL_OK)
        st = make_frame(ncams, cams, q, &f, &r->ncams);
    double X[3], JtJ[9], Jtr[3], pair[2];
    if (st == DLTCAL_OK)
        st = linear(ncams, cams, q, &f, X);
    if (st == DLTCAL_OK && !(opt && opt->linear))
        st = refine(ncams, cams, q,
                    opt && opt->max_iterations ? opt->max_iterations : TRI_MAX_ITER, f.d,
                    X, &r->iterations, JtJ);
    else if (st == DLTCAL_OK)
        cost_at(ncams, cams, q, X, JtJ, Jtr);
    if (st == DLTCAL_OK)
        st = judge(ncams, cams, q, &f, X, JtJ, opt && opt->sigma_px > 0 ? opt->sigma_px : 1,
                   full, r, camera_px, pair);
    const double min_angle =
        opt && opt->min_ray_angle_deg > 0 ? opt->min_ray_angle_deg : TRI_MIN_ANGLE_DEG;
    if (st == DLTCAL_OK && too_parallel(pair, min_angle))
        st = DLTCAL_ERAYS;
    if (st == DLTCAL_OK && r->n_behind)
        st = DLTCAL_EBEHIND;
    if (st == DLTCAL_OK || st == DLTCAL_EBEHIND) {
        Xout->x = X[0];
        Xout->y = X[1];
        Xout->z = X[2];
    }
    return r->status = st;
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
    return triangulate_point(ncams, cams, &cc, pixels, opt, result || camera_px, Xout, r,
                             camera_px);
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
    size_t failed = 0;
    cam_cache cc;
    cache_cameras(ncams, cams, &cc);
    for (size_t i = 0; i < npoints; i++) {
        dltcal_triangulation r;
        failed += triangulate_point(ncams, cams, &cc, pixels + i * ncams, opt,
                                    results != NULL, &X[i], results ? &results[i] : &r,
                                    NULL) != DLTCAL_OK;
    }
    if (nfailed)
        *nfailed = failed;
    return DLTCAL_OK;
}
