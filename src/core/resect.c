/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* resect.c: a calibrated camera's pose from rays to known points
 * (rig_geometry.h): the normalized DLT on the rays, or, for coplanar
 * points, the plane's homography. */
#include "rig_geometry.h"
#include "dlt.h"
#include "linalg.h"
#include "planar.h"
#include "portable.h"

/* The points' scatter: below LINE_RATIO (second over largest eigenvalue)
 * they are on a line; with 4 or 5 points, below THIN_RATIO (smallest over
 * largest) they are taken as coplanar (the DLT would need 6). */
#define LINE_RATIO 1e-12
#define THIN_RATIO 1e-2
/* The polish: at most POLISH_ITER Levenberg-Marquardt steps on the rays'
 * reprojection error over the pose; a step below POLISH_STOP (radians and
 * the rig's unit over its size) is the last, and so is one that predicts
 * a gain below POLISH_GAIN of the cost. */
#define POLISH_ITER 20
#define POLISH_STOP 1e-13
#define POLISH_GAIN 1e-12

/* The homography's second smallest singular value over its largest: below
 * this H is not determined. Rays whose scatter (second over largest
 * eigenvalue, in their Hartley frame) is below RAY_LINE_RATIO are on a
 * line, exactly or nearly (planar.c's edge-on test): the plane passes
 * through the camera centre. */
#define H_FLOOR 1e-9
#define RAY_LINE_RATIO 1e-8

/* The points' centroid and the axes of their scatter: B's rows, the
 * eigenvectors by decreasing eigenvalue ev, a right-handed frame. */
typedef struct {
    double c[3], B[3][3], ev[3];
} scatter;

static int scatter_of(size_t n, const dltcal_point3 *X, scatter *s)
{
    const int st = dltcal__scatter(n, X, s->c, s->B, s->ev);
    if (st != DLTCAL_OK)
        return st;
    return s->ev[1] > LINE_RATIO * s->ev[0] ? DLTCAL_OK : DLTCAL_ECOPLANAR;
}

/* The rotation nearest M (det M > 0) and the scale: M = U S V^T, R = U V^T,
 * scale tr S / 3. 0 when M is singular. */
static double nearest_rotation(double M[3][3], double R[3][3])
{
    double a[9], sv[3], V[9];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            a[3 * r + c] = M[r][c];
    if (dltcal__svd_jacobi(3, a, sv, V) < 0 || !(sv[2] > 0))
        return 0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            double x = 0;
            for (int k = 0; k < 3; k++)
                x += a[3 * r + k] / sv[k] * V[3 * c + k];
            R[r][c] = x;
        }
    return (sv[0] + sv[1] + sv[2]) / 3;
}

/* The pose by the DLT on the rays. DLTCAL_EMIRRORED from the DLT (a point
 * behind) leaves its solution written: the verdict here is the majority. */
static int dlt_pose(size_t n, const dltcal_point3 *X, const dltcal_point2 *x,
                    dltcal_pose *pose)
{
    dltcal__dlt d;
    int st = dltcal__dlt_run(n, X, x, &d, NULL, 0);
    if (st == DLTCAL_EMIRRORED && 2 * dltcal__count_behind(n, X, &d.nm, d.pn) <= n)
        st = DLTCAL_OK;
    if (st != DLTCAL_OK)
        return st;
    dltcal_projection P;
    dltcal__denormalize(&d.nm, d.pn, &P);
    double M[3][3], R[3][3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            M[r][c] = P.m[r][c];
    const double s = nearest_rotation(M, R);
    if (!(s > 0) || !dltcal__isfinite(s))
        return DLTCAL_ESINGULAR;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            pose->R[r][c] = R[r][c];
        pose->t[r] = P.m[r][3] / s;
    }
    return DLTCAL_OK;
}

/* Point i in the plane's frame, scaled by w: w (B (X - c)), z dropped. */
static void in_plane(const scatter *s, const dltcal_point3 *X, double w, double p[3])
{
    const double d[3] = {X->x - s->c[0], X->y - s->c[1], X->z - s->c[2]};
    p[0] = w * dltcal__dot3(s->B[0], d);
    p[1] = w * dltcal__dot3(s->B[1], d);
    p[2] = 1;
}

/* The homography H (row-major, rays ~ H (p, 1), p in the plane's frame)
 * by the normalized linear method. Its own frame holds the 9x9s. */
static DLTCAL__NOINLINE int plane_homography(size_t n, const dltcal_point3 *X,
                                             const dltcal_point2 *x, const scatter *s,
                                             double H[9])
{
    dltcal__frame2 f;
    int st = dltcal__ray_frame(n, x, &f);
    if (st != DLTCAL_OK)
        return st;
    double suu = 0, suv = 0, svv = 0;
    for (size_t i = 0; i < n; i++) {
        const double u = f.s * (x[i].u - f.c[0]), v = f.s * (x[i].v - f.c[1]);
        suu += u * u, suv += u * v, svv += v * v;
    }
    /* The 2x2 scatter's eigenvalues m +- r: their ratio. */
    const double m = 0.5 * (suu + svv), d = 0.5 * (suu - svv);
    const double r = dltcal__sqrt(d * d + suv * suv);
    if (!(m - r > RAY_LINE_RATIO * (m + r)))
        return DLTCAL_EDEGENERATE;
    /* The plane's coordinates are centred; their RMS distance to sqrt(2). */
    const double w = dltcal__sqrt(2 * (double)n / (s->ev[0] + s->ev[1]));
    double R[81] = {0}, sv[9], V[81];
    for (size_t i = 0; i < n; i++) {
        double p[3], a[9], b[9];
        in_plane(s, &X[i], w, p);
        const double u = f.s * (x[i].u - f.c[0]), v = f.s * (x[i].v - f.c[1]);
        for (int k = 0; k < 3; k++) {
            a[k] = p[k], a[3 + k] = 0, a[6 + k] = -u * p[k];
            b[k] = 0, b[3 + k] = p[k], b[6 + k] = -v * p[k];
        }
        dltcal__givens9(R, a);
        dltcal__givens9(R, b);
    }
    st = dltcal__svd9(R, sv, V);
    if (st != DLTCAL_OK)
        return st;
    if (!dltcal__isfinite(sv[0]) || !dltcal__isfinite(sv[7]))
        return DLTCAL_ENONFINITE;
    if (!(sv[7] > H_FLOOR * sv[0]))
        return DLTCAL_EDEGENERATE;
    /* H = Tr^-1 Hn Tp: Tp = diag(w, w, 1), Tr^-1 = [1/s 0 cx; 0 1/s cy; 0 0 1]. */
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            H[3 * r + c] = V[9 * (3 * r + c) + 8] * (c < 2 ? w : 1);
    for (int c = 0; c < 3; c++) {
        H[c] = H[c] / f.s + f.c[0] * H[6 + c];
        H[3 + c] = H[3 + c] / f.s + f.c[1] * H[6 + c];
    }
    return DLTCAL_OK;
}

/* The pose from the plane's homography: the board pose of planar.c with
 * K = I, moved from the plane's frame to the world. */
static int plane_pose(size_t n, const dltcal_point3 *X, const dltcal_point2 *x,
                      const scatter *s, dltcal_pose *pose)
{
    double H[9];
    int st = plane_homography(n, X, x, s, H);
    if (st != DLTCAL_OK)
        return st;
    const double K[5] = {1, 1, 0, 0, 0};
    dltcal_pose pp;
    dltcal__pose_from_homography(H, K, &pp);
    /* x_cam = Rp B (X - c) + tp. */
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            pose->R[r][c] = pp.R[r][0] * s->B[0][c] + pp.R[r][1] * s->B[1][c] +
                            pp.R[r][2] * s->B[2][c];
    for (int r = 0; r < 3; r++)
        pose->t[r] = pp.t[r] - dltcal__dot3(pose->R[r], s->c);
    size_t behind = 0;
    for (size_t i = 0; i < n; i++) {
        const double Xi[3] = {X[i].x, X[i].y, X[i].z};
        behind += !(dltcal__dot3(pose->R[2], Xi) + pose->t[2] > 0);
    }
    for (int k = 0; k < 9; k++)
        if (!dltcal__isfinite(pose->R[k / 3][k % 3]) || !dltcal__isfinite(pose->t[k % 3]))
            return DLTCAL_ENONFINITE;
    return 2 * behind > n ? DLTCAL_EMIRRORED : DLTCAL_OK;
}

/* The cost sum |x_i - proj(R (X_i - c) + t)|^2 over the points in front
 * (*front, out, counts them), and (JtJ not NULL) its normal equations over
 * (small rotation d, t): c_cam = Rot(d) R (X - c) + t,
 * d c_cam / d(d, t) = [-[p]x | I], p = R (X - c). */
static double pose_cost(size_t n, const dltcal_point3 *X, const dltcal_point2 *x,
                        const double c[3], double R[3][3], const double t[3],
                        double JtJ[36], double Jtr[6], size_t *front)
{
    double cost = 0;
    *front = 0;
    if (JtJ)
        for (int k = 0; k < 36; k++)
            JtJ[k] = k < 6 ? (Jtr[k] = 0) : 0;
    for (size_t i = 0; i < n; i++) {
        const double d[3] = {X[i].x - c[0], X[i].y - c[1], X[i].z - c[2]};
        double p[3];
        dltcal__mat3_vec((const double(*)[3])R, d, p);
        const double q[3] = {p[0] + t[0], p[1] + t[1], p[2] + t[2]};
        if (!(q[2] > 0))
            continue;
        ++*front;
        const double iz = 1 / q[2], u = q[0] * iz, v = q[1] * iz;
        const double r[2] = {u - x[i].u, v - x[i].v};
        cost += r[0] * r[0] + r[1] * r[1];
        if (!JtJ)
            continue;
        /* d(u, v)/d q = [iz 0 -u iz; 0 iz -v iz], times [-[p]x | I] */
        const double a[3] = {iz, 0, -u * iz}, b[3] = {0, iz, -v * iz};
        double J[2][6];
        const double *rows[2] = {a, b};
        for (int k = 0; k < 2; k++) {
            const double *g = rows[k];
            J[k][0] = p[1] * g[2] - p[2] * g[1]; /* -g . (p x e_j) = (p x g)_j */
            J[k][1] = p[2] * g[0] - p[0] * g[2];
            J[k][2] = p[0] * g[1] - p[1] * g[0];
            J[k][3] = g[0], J[k][4] = g[1], J[k][5] = g[2];
        }
        for (int j = 0; j < 6; j++) {
            Jtr[j] += J[0][j] * r[0] + J[1][j] * r[1];
            for (int k = 0; k <= j; k++)
                JtJ[6 * j + k] += J[0][j] * J[0][k] + J[1][j] * J[1][k];
        }
    }
    return cost;
}

/* Levenberg-Marquardt on the pose from the linear answer, in the frame
 * centred on the points (c): a step is kept only when it lowers the cost
 * and puts no point behind the camera that was in front (leaving a point
 * out of the cost must not pay), so the polish never ends worse than its
 * start. */
static void polish(size_t n, const dltcal_point3 *X, const dltcal_point2 *x,
                   const double c[3], double size, dltcal_pose *pose)
{
    double R[3][3], t[3], JtJ[36], Jtr[6], lambda = 1e-6;
    for (int r = 0; r < 3; r++) {
        for (int k = 0; k < 3; k++)
            R[r][k] = pose->R[r][k];
        t[r] = pose->t[r] + dltcal__dot3(pose->R[r], c);
    }
    size_t front, ft;
    double cost = pose_cost(n, X, x, c, R, t, JtJ, Jtr, &front);
    for (int it = 0; it < POLISH_ITER && cost > 0; it++) {
        double A[36], step[6];
        for (int j = 0; j < 6; j++)
            for (int k = 0; k < 6; k++)
                A[6 * j + k] = j >= k ? JtJ[6 * j + k] : JtJ[6 * k + j];
        for (int j = 0; j < 6; j++)
            A[7 * j] *= 1 + lambda;
        if (dltcal__cholesky(6, A, 0) != 0)
            break;
        dltcal__cholesky_solve(6, A, Jtr, step);
        double Rt[3][3], tt[3], JtJt[36], Jtrt[6];
        const double d[3] = {-step[0], -step[1], -step[2]};
        for (int r = 0; r < 3; r++) {
            for (int k = 0; k < 3; k++)
                Rt[r][k] = R[r][k];
            tt[r] = t[r] - step[3 + r];
        }
        dltcal__rot_update(Rt, d);
        /* A Gauss-Newton step that predicts a gain at the cost's rounding
         * is the end: the cost cannot see it. */
        double gain = 0;
        for (int k = 0; k < 6; k++)
            gain += step[k] * Jtr[k];
        if (!(gain > POLISH_GAIN * cost))
            break;
        const double ct = pose_cost(n, X, x, c, Rt, tt, JtJt, Jtrt, &ft);
        if (!(ct < cost) || !dltcal__isfinite(ct) || ft < front) {
            if ((lambda *= 10) > 1e6)
                break;
            continue;
        }
        for (int r = 0; r < 3; r++) {
            for (int k = 0; k < 3; k++)
                R[r][k] = Rt[r][k];
            t[r] = tt[r];
        }
        for (int k = 0; k < 36; k++)
            JtJ[k] = JtJt[k];
        for (int k = 0; k < 6; k++)
            Jtr[k] = Jtrt[k];
        cost = ct;
        lambda = lambda * 0.1 < 1e-12 ? 1e-12 : lambda * 0.1;
        double len = 0;
        for (int k = 0; k < 6; k++)
            len += dltcal__fabs(step[k]) * (k < 3 ? 1 : 1 / size);
        if (len <= POLISH_STOP)
            break;
    }
    for (int r = 0; r < 3; r++) {
        for (int k = 0; k < 3; k++)
            pose->R[r][k] = R[r][k];
        pose->t[r] = t[r] - dltcal__dot3(R[r], c);
    }
}

/* *to = *from, without a call to memcpy (freestanding builds). */
static void copy_pose(const dltcal_pose *from, dltcal_pose *to)
{
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            to->R[r][c] = from->R[r][c];
        to->t[r] = from->t[r];
    }
}

/* The linear answer, and the points' scatter (s, out). */
static int linear_resect(size_t n, const dltcal_point3 *X, const dltcal_point2 *x,
                         dltcal_pose *pose, scatter *sc)
{
    if (!X || !x || !pose)
        return DLTCAL_EINVAL;
    if (n < 4)
        return DLTCAL_ETOOFEW;
    for (size_t i = 0; i < n; i++)
        if (!dltcal__isfinite(x[i].u) || !dltcal__isfinite(x[i].v))
            return DLTCAL_ENONFINITE;
    int st = scatter_of(n, X, sc);
    if (st != DLTCAL_OK)
        return st;
    const scatter s = *sc;
    const int thin = s.ev[2] <= THIN_RATIO * s.ev[0];
    if (n >= 6) {
        dltcal_pose p;
        st = dlt_pose(n, X, x, &p);
        if (st == DLTCAL_OK)
            copy_pose(&p, pose);
        if (st != DLTCAL_ECOPLANAR && !(st == DLTCAL_ETOOFEW && thin))
            return st;
    } else if (!thin) {
        return DLTCAL_ETOOFEW;
    }
    dltcal_pose p;
    st = plane_pose(n, X, x, &s, &p);
    if (st == DLTCAL_OK)
        copy_pose(&p, pose);
    return st;
}

int dltcal__resect(size_t n, const dltcal_point3 *X, const dltcal_point2 *x,
                   dltcal_pose *pose)
{
    scatter s;
    const int st = linear_resect(n, X, x, pose, &s);
    if (st == DLTCAL_OK)
        polish(n, X, x, s.c, dltcal__sqrt(s.ev[0] + s.ev[1] + s.ev[2] + 1e-300), pose);
    return st;
}
