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
/* The homography's second smallest singular value over its largest: below
 * this H is not determined. Rays whose scatter (second over largest
 * eigenvalue, in their Hartley frame) is below RAY_LINE_RATIO are on a
 * line, exactly or nearly (planar.c's edge-on test): the plane passes
 * through the camera centre. */
#define H_FLOOR 1e-9
#define RAY_LINE_RATIO 1e-8

/* The points' centroid and the axes of their scatter: B's columns, the
 * eigenvectors by decreasing eigenvalue ev, B a rotation. */
typedef struct {
    double c[3], B[3][3], ev[3];
} scatter;

static int scatter_of(size_t n, const dltcal_point3 *X, scatter *s)
{
    double sum[3] = {0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        if (!dltcal__isfinite(X[i].x) || !dltcal__isfinite(X[i].y) ||
            !dltcal__isfinite(X[i].z))
            return DLTCAL_ENONFINITE;
        sum[0] += X[i].x, sum[1] += X[i].y, sum[2] += X[i].z;
    }
    for (int k = 0; k < 3; k++)
        s->c[k] = sum[k] / (double)n;
    double C[9] = {0}, V[9];
    for (size_t i = 0; i < n; i++) {
        const double d[3] = {X[i].x - s->c[0], X[i].y - s->c[1], X[i].z - s->c[2]};
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                C[3 * a + b] += d[a] * d[b];
    }
    for (int k = 0; k < 9; k++)
        if (!dltcal__isfinite(C[k]))
            return DLTCAL_ENONFINITE;
    /* C is symmetric positive semidefinite: its SVD is its eigensystem. */
    if (dltcal__svd_jacobi(3, C, s->ev, V) < 0)
        return DLTCAL_ESOLVER;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            s->B[a][b] = V[3 * a + b];
    if (dltcal__det3(s->B[0], s->B[1], s->B[2]) < 0)
        for (int a = 0; a < 3; a++)
            s->B[a][2] = -s->B[a][2];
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

/* Point i in the plane's frame, scaled by w: w (B^T (X - c)), z dropped. */
static void in_plane(const scatter *s, const dltcal_point3 *X, double w, double p[3])
{
    const double d[3] = {X->x - s->c[0], X->y - s->c[1], X->z - s->c[2]};
    p[0] = w * (s->B[0][0] * d[0] + s->B[1][0] * d[1] + s->B[2][0] * d[2]);
    p[1] = w * (s->B[0][1] * d[0] + s->B[1][1] * d[1] + s->B[2][1] * d[2]);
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
    /* x_cam = Rp B^T (X - c) + tp. */
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            pose->R[r][c] = pp.R[r][0] * s->B[c][0] + pp.R[r][1] * s->B[c][1] +
                            pp.R[r][2] * s->B[c][2];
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

/* *to = *from, without a call to memcpy (freestanding builds). */
static void copy_pose(const dltcal_pose *from, dltcal_pose *to)
{
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            to->R[r][c] = from->R[r][c];
        to->t[r] = from->t[r];
    }
}

int dltcal__resect(size_t n, const dltcal_point3 *X, const dltcal_point2 *x,
                   dltcal_pose *pose)
{
    if (!X || !x || !pose)
        return DLTCAL_EINVAL;
    if (n < 4)
        return DLTCAL_ETOOFEW;
    for (size_t i = 0; i < n; i++)
        if (!dltcal__isfinite(x[i].u) || !dltcal__isfinite(x[i].v))
            return DLTCAL_ENONFINITE;
    scatter s;
    int st = scatter_of(n, X, &s);
    if (st != DLTCAL_OK)
        return st;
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
