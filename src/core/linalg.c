/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* linalg.c: small dense linear algebra for the core (see linalg.h). */
#include <float.h>
#include "linalg.h"

void dltcal__mat3_mul(double A[3][3], double B[3][3], double out[3][3])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
}

void dltcal__quat_to_rot(double w, double x, double y, double z,
                         double R[3][3])
{
    double s = 2.0 / (w * w + x * x + y * y + z * z);
    double xx = x * x * s, yy = y * y * s, zz = z * z * s;
    double xy = x * y * s, xz = x * z * s, yz = y * z * s;
    double wx = w * x * s, wy = w * y * s, wz = w * z * s;
    R[0][0] = 1 - yy - zz; R[0][1] = xy - wz;     R[0][2] = xz + wy;
    R[1][0] = xy + wz;     R[1][1] = 1 - xx - zz; R[1][2] = yz - wx;
    R[2][0] = xz - wy;     R[2][1] = yz + wx;     R[2][2] = 1 - xx - yy;
}

void dltcal__rot_update(double R[3][3], const double d[3])
{
    double D[3][3], out[3][3];
    dltcal__quat_to_rot(1.0, 0.5 * d[0], 0.5 * d[1], 0.5 * d[2], D);
    dltcal__mat3_mul(D, R, out);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[i][j] = out[i][j];
}

#define PI 3.14159265358979323846

/* atan2(y, x) for x, y >= 0, not both 0. */
static double angle_of(double y, double x)
{
    const int swapped = y > x; /* atan2(y, x) = pi/2 - atan2(x, y) */
    double t = swapped ? x / y : y / x, sum = 0;
    int halvings = 0;
    while (t > 0.1) {
        t = t / (1 + dltcal__sqrt(1 + t * t));
        halvings++;
    }
    double term = t, t2 = t * t;
    for (int k = 1; k < 40 && dltcal__fabs(term) > 1e-18 * t; k += 2) {
        sum += term / k;
        term *= -t2;
    }
    sum *= (double)(1 << halvings);
    return swapped ? PI / 2 - sum : sum;
}

double dltcal__atan2(double y, double x)
{
    if (y == 0)
        return x < 0 ? PI : 0;
    return x >= 0 ? angle_of(y, x) : PI - angle_of(y, -x);
}

int dltcal__scatter(size_t n, const dltcal_point3 *p, double c[3], double axes[3][3],
                    double ev[3])
{
    double sum[3] = {0, 0, 0}, C[9] = {0}, V[9];
    for (size_t i = 0; i < n; i++) {
        if (!dltcal__isfinite(p[i].x) || !dltcal__isfinite(p[i].y) ||
            !dltcal__isfinite(p[i].z))
            return DLTCAL_ENONFINITE;
        sum[0] += p[i].x, sum[1] += p[i].y, sum[2] += p[i].z;
    }
    for (int k = 0; k < 3; k++)
        c[k] = sum[k] / (double)n;
    for (size_t i = 0; i < n; i++) {
        const double d[3] = {p[i].x - c[0], p[i].y - c[1], p[i].z - c[2]};
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                C[3 * a + b] += d[a] * d[b];
    }
    for (int k = 0; k < 9; k++)
        if (!dltcal__isfinite(C[k]))
            return DLTCAL_ENONFINITE;
    /* C is symmetric positive semidefinite: its SVD is its eigensystem.
     * (A 3x3 settles in a few sweeps; the answer is taken as it is.) */
    (void)dltcal__svd_jacobi(3, C, ev, V);
    for (int k = 0; k < 3; k++)
        for (int j = 0; j < 3; j++)
            axes[k][j] = V[3 * j + k];
    dltcal__cross3(axes[0], axes[1], axes[2]);
    return DLTCAL_OK;
}

/* sin and cos of h, |h| <= pi / 2: the series at h / 2 (below 0.8, where
 * they converge fast), then the double angle. */
static void sincos_half(double h, double *s, double *c)
{
    const double a = 0.5 * h, a2 = a * a;
    double sa = 0, ca = 0, ts = a, tc = 1;
    for (int k = 1; k < 40; k += 2) {
        sa += ts;
        ca += tc;
        if (dltcal__fabs(ts) <= 1e-18 && dltcal__fabs(tc) <= 1e-18)
            break;
        tc *= -a2 / (double)(k * (k + 1));       /* a^(k+1) / (k+1)! */
        ts *= -a2 / (double)((k + 1) * (k + 2)); /* a^(k+2) / (k+2)! */
    }
    *s = 2 * sa * ca;
    *c = (ca - sa) * (ca + sa);
}

void dltcal__rotvec_to_matrix(const double r[3], double R[3][3])
{
    const double theta = dltcal__sqrt(dltcal__dot3(r, r));
    const double turns = theta / (2 * PI);
    if (!(turns < 4503599627370496.0)) { /* 2^52: NaN, infinite, or no */
        const double nan = dltcal__inf() - dltcal__inf(); /* angle left */
        dltcal__quat_to_rot(nan, nan, nan, nan, R);
        return;
    }
    if (!(theta > 0)) {
        dltcal__quat_to_rot(1, 0, 0, 0, R);
        return;
    }
    /* The angle into [-pi, pi] about the same axis. */
    const double a = theta - 2 * PI * (double)(long long)(turns + 0.5);
    double s, c;
    sincos_half(0.5 * a, &s, &c);
    const double k = s / theta; /* sin(a / 2) per unit of r */
    dltcal__quat_to_rot(c, k * r[0], k * r[1], k * r[2], R);
}

void dltcal__matrix_to_quat(const double R[3][3], double q[4])
{
    const double tr = R[0][0] + R[1][1] + R[2][2];
    int big = 0; /* w x y z, each times 4 times the largest of them */
    for (int i = 0; i < 3; i++)
        if (R[i][i] > (big ? R[big - 1][big - 1] : tr))
            big = i + 1;
    if (big == 0) {
        q[0] = 1 + tr;
        q[1] = R[2][1] - R[1][2];
        q[2] = R[0][2] - R[2][0];
        q[3] = R[1][0] - R[0][1];
    } else {
        const int i = big - 1, j = (i + 1) % 3, k = (i + 2) % 3;
        q[0] = R[k][j] - R[j][k];
        q[1 + i] = 1 + R[i][i] - R[j][j] - R[k][k];
        q[1 + j] = R[i][j] + R[j][i];
        q[1 + k] = R[i][k] + R[k][i];
    }
    const double n = dltcal__sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const double f = (q[0] < 0 ? -1 : 1) / n; /* w >= 0 */
    for (int m = 0; m < 4; m++)
        q[m] *= f;
}

void dltcal__matrix_to_rotvec(const double R[3][3], double r[3])
{
    double q[4];
    dltcal__matrix_to_quat(R, q);
    const double v = dltcal__sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(v > 0)) {
        r[0] = r[1] = r[2] = 0;
        return;
    }
    const double f = 2 * dltcal__atan2(v, q[0]) / v;
    for (int m = 0; m < 3; m++)
        r[m] = f * q[1 + m];
}

/* The dot product of columns p and q of the n x n row-major a. */
static double col_dot(size_t n, const double *a, size_t p, size_t q)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += a[i * n + p] * a[i * n + q];
    return s;
}

/* Apply the plane rotation [c s; -s c] to columns p and q of m. */
static void rotate_cols(size_t n, double *m, size_t p, size_t q, double c,
                        double s)
{
    for (size_t i = 0; i < n; i++) {
        double x = m[i * n + p], y = m[i * n + q];
        m[i * n + p] = c * x - s * y;
        m[i * n + q] = s * x + c * y;
    }
}

static void swap_cols(size_t n, double *m, size_t p, size_t q)
{
    for (size_t i = 0; i < n; i++) {
        double t = m[i * n + p];
        m[i * n + p] = m[i * n + q];
        m[i * n + q] = t;
    }
}

int dltcal__svd_jacobi(size_t n, double *a, double *sv, double *v)
{
    /* Columns count as orthogonal when |cos| <= sqrt(n) eps, LAPACK's
     * dgesvj criterion: below it, rounding in the dot products can keep a
     * pair rotating for ever. */
    const double tol = dltcal__sqrt((double)n) * DBL_EPSILON;
    int sweep;

    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            v[i * n + j] = (i == j);
    /* A column below eps |A| is zero to working precision: rotating it
     * further only chases rounding (and would not end). */
    double negligible = 0;
    for (size_t j = 0; j < n; j++)
        negligible += col_dot(n, a, j, j);
    negligible *= DBL_EPSILON * DBL_EPSILON;

    for (sweep = 1; sweep <= 64; sweep++) {
        int rotated = 0;
        for (size_t p = 0; p + 1 < n; p++) {
            for (size_t q = p + 1; q < n; q++) {
                double alpha = col_dot(n, a, p, p);
                double beta = col_dot(n, a, q, q);
                double gamma = col_dot(n, a, p, q);
                /* Orthogonal to working precision, or one column is zero. */
                if (!(dltcal__fabs(gamma) > tol * dltcal__sqrt(alpha * beta)) ||
                    !(alpha > negligible && beta > negligible))
                    continue;
                rotated = 1;
                double zeta = (beta - alpha) / (2.0 * gamma);
                double t;
                if (dltcal__fabs(zeta) > 1e150)
                    t = 0.5 / zeta;
                else
                    t = (zeta >= 0 ? 1.0 : -1.0) /
                        (dltcal__fabs(zeta) + dltcal__sqrt(1.0 + zeta * zeta));
                double c = 1.0 / dltcal__sqrt(1.0 + t * t);
                double s = c * t;
                rotate_cols(n, a, p, q, c, s);
                rotate_cols(n, v, p, q, c, s);
            }
        }
        if (!rotated)
            break;
    }

    for (size_t j = 0; j < n; j++)
        sv[j] = dltcal__sqrt(col_dot(n, a, j, j));
    /* Selection sort, descending: n is small. */
    for (size_t j = 0; j + 1 < n; j++) {
        size_t best = j;
        for (size_t k = j + 1; k < n; k++)
            if (sv[k] > sv[best])
                best = k;
        if (best != j) {
            double t = sv[j];
            sv[j] = sv[best];
            sv[best] = t;
            swap_cols(n, a, j, best);
            swap_cols(n, v, j, best);
        }
    }
    return sweep <= 64 ? sweep : -1;
}

int dltcal__cholesky(size_t n, double *a, int semidefinite)
{
    for (size_t j = 0; j < n; j++) {
        double d = a[j * n + j];
        for (size_t k = 0; k < j; k++)
            d -= a[j * n + k] * a[j * n + k];
        if (!(d > 0)) {
            if (!semidefinite || d != d)
                return -1;
            for (size_t i = j; i < n; i++)
                a[i * n + j] = 0;
            continue;
        }
        d = dltcal__sqrt(d);
        a[j * n + j] = d;
        for (size_t i = j + 1; i < n; i++) {
            double s = a[i * n + j];
            for (size_t k = 0; k < j; k++)
                s -= a[i * n + k] * a[j * n + k];
            a[i * n + j] = s / d;
        }
    }
    return 0;
}

void dltcal__cholesky_solve(size_t n, const double *l, const double *b,
                            double *x)
{
    for (size_t i = 0; i < n; i++) {
        double s = b[i];
        for (size_t k = 0; k < i; k++)
            s -= l[i * n + k] * x[k];
        x[i] = s / l[i * n + i];
    }
    for (size_t i = n; i-- > 0;) {
        double s = x[i];
        for (size_t k = i + 1; k < n; k++)
            s -= l[k * n + i] * x[k];
        x[i] = s / l[i * n + i];
    }
}
