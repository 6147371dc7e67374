/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* reduced.c: the DLT's null vector from a 4x4 problem.
 *
 * The normal matrix has the blocks N = [S 0 -A; 0 S -B; -A -B C] (4x4
 * each: S the moments of h, A of u h, B of v h, C of (u^2 + v^2) h; all
 * symmetric). Its smallest eigenpair N p = lambda p, p = (p1, p2, p3),
 * gives p1 = (S - lambda)^-1 A p3, p2 = (S - lambda)^-1 B p3, and p3 an
 * eigenvector of G(lambda) = C - A (S - lambda)^-1 A - B (S - lambda)^-1 B
 * with the eigenvalue lambda itself. Below the smallest eigenvalue of S,
 * f(lambda) = mu_min(G(lambda)) - lambda is decreasing and concave, with
 * f(0) >= 0 and f' = -(1 + |p1|^2 + |p2|^2) for a unit p3: Newton's method
 * from 0 steps past the root once, then comes back to it from above,
 * quadratically. (The plain iteration lambda <- mu_min(G(lambda)) has the
 * slope |p1|^2 + |p2|^2 at the root, which exceeds 1 for normalized data,
 * and diverges.) The 4x4 homogeneous problem at lambda = 0, where G is the
 * Schur complement of N and positive semidefinite, goes to the built-in
 * Jacobi SVD (in every build: on a 4x4, dgesvd's call and setup cost
 * more than all of Jacobi's rotations), whose smallest singular vector is
 * there the smallest eigenvector. Past the root G(lambda) - lambda is
 * indefinite and a singular value would drop the sign of its negative
 * eigenvalue: each later lambda moves p3 by one shifted inverse iteration
 * on the 4x4 (a few dozen operations), its eigenvalue the Rayleigh
 * quotient, with its sign.
 *
 * The same congruence bounds eigenvalue counts: for t below the smallest
 * eigenvalue of S, N - t I has as many negative eigenvalues as G(t) - t I
 * (Sylvester's law of inertia on blockdiag(S - t, S - t, G(t) - t)), and
 * that at most one is negative is proved by a Cholesky factorization once
 * p3's direction is lifted. */
#include <float.h>
#include "dlt.h"
#include "linalg.h"

/* Newton steps allowed before the 12x12 path takes over. */
#define NEWTON_STEPS 12

/* dltcal__reduced_three_below: how far above the rounding of G (relative
 * to C's diagonal) a diagonal entry must stand. */
#define THREE_BELOW_MARGIN 1e-8

/* L with L L^T = S - lambda, Y = L^-1 A, Z = L^-1 B: all row-major 4x4. */
typedef struct {
    double l[16], y[16], z[16];
} elim;

/* On x86-64 the 4x4 kernels are written for the compiler to unroll and
 * to take the columns side by side: the same operations in the same order
 * as dltcal__cholesky(4, ...) and a column at a time, so the same bits.
 * The firmware programs keep the compact loops (the Cortex-M7 pinhole
 * program has no bytes to spare). */
#if defined(__x86_64__)
#define MIRROR_G 1

/* dltcal__cholesky(4, a, 0) == 0, unrolled. */
static int cholesky4(double *restrict a)
{
    for (int j = 0; j < 4; j++) {
        double d = a[j * 4 + j];
        for (int k = 0; k < j; k++)
            d -= a[j * 4 + k] * a[j * 4 + k];
        if (!(d > 0))
            return 0;
        d = dltcal__sqrt(d);
        a[j * 4 + j] = d;
        for (int i = j + 1; i < 4; i++) {
            double s = a[i * 4 + j];
            for (int k = 0; k < j; k++)
                s -= a[i * 4 + k] * a[j * 4 + k];
            a[i * 4 + j] = s / d;
        }
    }
    return 1;
}

/* y = L^-1 b for the 4 columns of the 4x4 b, side by side. */
static void forward4(const double *restrict l, double (*restrict b)[4],
                     double *restrict y)
{
    for (int i = 0; i < 4; i++) {
        const double d = l[i * 4 + i];
        double s[4];
        for (int c = 0; c < 4; c++)
            s[c] = b[i][c];
        for (int k = 0; k < i; k++)
            for (int c = 0; c < 4; c++)
                s[c] -= l[i * 4 + k] * y[k * 4 + c];
        for (int c = 0; c < 4; c++)
            y[i * 4 + c] = s[c] / d;
    }
}
#else
#define MIRROR_G 0

static int cholesky4(double *a)
{
    return dltcal__cholesky(4, a, 0) == 0;
}

/* y = L^-1 b for the 4 columns of the 4x4 b. */
static void forward4(const double *restrict l, double (*restrict b)[4],
                     double *restrict y)
{
    for (int c = 0; c < 4; c++)
        for (int i = 0; i < 4; i++) {
            double s = b[i][c];
            for (int k = 0; k < i; k++)
                s -= l[i * 4 + k] * y[k * 4 + c];
            y[i * 4 + c] = s / l[i * 4 + i];
        }
}
#endif

/* G(lambda) - shift I into g; 0 when S - lambda is not positive definite
 * (then the 12x12 path decides). With g NULL, only that test (the
 * factor alone). */
static int schur(double M[4][4][4], double lambda, double shift, elim *e,
                 double *g)
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            e->l[i * 4 + j] = M[0][i][j] - (i == j) * lambda;
    if (!cholesky4(e->l))
        return 0;
    if (!g)
        return 1;
    forward4(e->l, M[1], e->y);
    forward4(e->l, M[2], e->z);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            /* G is symmetric to the last bit (y_ki y_kj = y_kj y_ki): on
             * x86-64 its lower triangle is the upper one mirrored. */
            if (MIRROR_G && j < i) {
                g[i * 4 + j] = g[j * 4 + i];
                continue;
            }
            double t = M[3][i][j] - (i == j) * shift;
            for (int k = 0; k < 4; k++)
                t -= e->y[k * 4 + i] * e->y[k * 4 + j] +
                     e->z[k * 4 + i] * e->z[k * 4 + j];
            g[i * 4 + j] = t;
        }
    return 1;
}

/* S - 2 lambda > 0: S - lambda is then at least as well conditioned as S
 * (its smallest eigenvalue at least half of S's), as the elimination
 * needs. l is the factor of S - lambda. */
static int margin_ok(double M[4][4][4], double lambda, const double l[16])
{
#if defined(__x86_64__)
    /* First without a factorization, on x86-64 (a chain of square roots
     * and divisions, a tenth of the reduction's time): S - 2 lambda =
     * L (I - lambda L^-1 L^-T) L^T is positive definite when lambda
     * |L^-1|_F^2 < 1, and its factorization then succeeds when that holds
     * with room (1e-3) and L's condition is far from rounding (|L|_F^2
     * |L^-1|_F^2 < 1e8: the smallest eigenvalue of S - 2 lambda is then
     * above 1e-11 |S|, the computed L^-1 within 1e-11 of its own). Else the
     * factorization decides. */
    double x[16] = {0}, f = 0, n2 = 0;
    for (int i = 0; i < 4; i++)
        x[i * 4 + i] = 1 / l[i * 4 + i];
    for (int j = 0; j < 4; j++)
        for (int i = j + 1; i < 4; i++) {
            double s = 0;
            for (int k = j; k < i; k++)
                s += l[i * 4 + k] * x[k * 4 + j];
            x[i * 4 + j] = -s * x[i * 4 + i];
        }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j <= i; j++) {
            f += x[i * 4 + j] * x[i * 4 + j];
            n2 += l[i * 4 + j] * l[i * 4 + j];
        }
    if (lambda * f * (1 + 1e-3) < 1 && n2 * f < 1e8)
        return 1;
#else
    (void)l;
#endif
    elim e;
    return schur(M, 2 * lambda, 0, &e, 0);
}

int dltcal__reduced_margin(const dltcal__moments *m, double lambda,
                           int factor_only)
{
    double M[4][4][4];
    elim e;
    dltcal__moments_blocks(m, M);
    if (factor_only)
        return schur(M, 2 * lambda, 0, &e, 0);
    return schur(M, lambda, 0, &e, 0) && margin_ok(M, lambda, e.l);
}

/* x = L^-T (Y q): (S - lambda)^-1 A q for Y = L^-1 A. */
static void back4(const double *restrict l, const double *restrict y,
                  const double *restrict q, double *restrict x)
{
    for (int i = 0; i < 4; i++) {
        double s = 0;
        for (int k = 0; k < 4; k++)
            s += y[i * 4 + k] * q[k];
        x[i] = s;
    }
    for (int i = 4; i-- > 0;) {
        double s = x[i];
        for (int k = i + 1; k < 4; k++)
            s -= l[k * 4 + i] * x[k];
        x[i] = s / l[i * 4 + i];
    }
}

/* One step of inverse iteration on the 4x4 g with the shift sigma, by
 * Gaussian elimination with partial pivoting: q <- (g - sigma)^-1 q
 * normalized, mu its Rayleigh quotient. 0 if that is not finite. */
static int inverse4(const double g[16], double sigma, double q[4], double *mu)
{
    double a[4][5], scale = dltcal__fabs(sigma);
    for (int k = 0; k < 16; k++)
        scale += dltcal__fabs(g[k]);
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++)
            a[i][j] = g[i * 4 + j] - (i == j) * sigma;
        a[i][4] = q[i];
    }
    for (int c = 0; c < 4; c++) {
        int piv = c;
        for (int i = c + 1; i < 4; i++)
            piv = dltcal__fabs(a[i][c]) > dltcal__fabs(a[piv][c]) ? i : piv;
        for (int j = c; j < 5; j++) {
            double t = a[c][j];
            a[c][j] = a[piv][j];
            a[piv][j] = t;
        }
        /* sigma an eigenvalue to rounding: a pivot of rounding size
         * instead of zero gives the same direction (as LAPACK's inverse
         * iteration does). */
        if (a[c][c] == 0)
            a[c][c] = DBL_EPSILON * scale;
        for (int i = c + 1; i < 4; i++) {
            double f = a[i][c] / a[c][c];
            for (int j = c; j < 5; j++)
                a[i][j] -= f * a[c][j];
        }
    }
    double y[4], norm = 0;
    for (int i = 4; i-- > 0;) {
        double t = a[i][4];
        for (int j = i + 1; j < 4; j++)
            t -= a[i][j] * y[j];
        y[i] = t / a[i][i];
    }
    /* Scale first: y may be near overflow when sigma is an eigenvalue. */
    double big = 0;
    for (int i = 0; i < 4; i++)
        big = dltcal__fabs(y[i]) > big ? dltcal__fabs(y[i]) : big;
    if (!(big > 0) || !dltcal__isfinite(big))
        return 0;
    for (int i = 0; i < 4; i++) {
        y[i] /= big;
        norm += y[i] * y[i];
    }
    norm = 1.0 / dltcal__sqrt(norm);
    double r = 0;
    for (int i = 0; i < 4; i++)
        q[i] = y[i] * norm;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            r += q[i] * g[i * 4 + j] * q[j];
    *mu = r;
    return 1;
}

/* p1 = (S - lambda)^-1 A p3 and p2 likewise, from the elimination e and
 * p[8..11] = p3; returns 1 + |p1|^2 + |p2|^2 (-f' for a unit p3). */
static double complete(const elim *e, double p[12])
{
    back4(e->l, e->y, p + 8, p);
    back4(e->l, e->z, p + 8, p + 4);
    double d = 1;
    for (int k = 0; k < 8; k++)
        d += p[k] * p[k];
    return d;
}

/* The start: lambda = 0, where G is the Schur complement of the 12x12,
 * positive semidefinite: its smallest singular vector is its smallest
 * eigenvector (a negative eigenvalue there is rounding, and smallest in
 * magnitude too), found by dltcal__svd_jacobi; mu its Rayleigh quotient,
 * with its sign. */
static int start(double M[4][4][4], elim *e, double p[12], double *mu)
{
    double g[16], a[16], sv[4], q[16], r = 0;
    if (!schur(M, 0, 0, e, g))
        return 0;
    for (int k = 0; k < 16; k++)
        a[k] = g[k];
    if (dltcal__svd_jacobi(4, a, sv, q) < 0)
        return 0;
    for (int i = 0; i < 4; i++)
        p[8 + i] = q[i * 4 + 3];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            r += p[8 + i] * g[i * 4 + j] * p[8 + j];
    *mu = r;
    return 1;
}

/* Not inlined, also under link-time optimization (as the helpers of
 * dltcal__reduced_one_below): their 12x12 work stays out of the caller's
 * frame. */
DLTCAL__NOINLINE int dltcal__reduced_null(const dltcal__moments *m,
                                          double pn[12], double *lambda)
{
    double M[4][4][4], p[12], g[16], mu, l = 0;
    elim e;
    dltcal__moments_blocks(m, M);
    const double hi = dltcal__normal_bound(m);
    if (!start(M, &e, p, &mu))
        return 0;
    /* Newton on f(lambda) = mu_min(G(lambda)) - lambda; at each new lambda
     * one shifted inverse iteration moves p3 to G's new smallest
     * eigenvector (the shift, lambda, is within |f| of its eigenvalue and
     * far below the next, which is at least lambda11). Converged when the
     * step is at the rounding level of N's eigenvalues (eps |N|): p is then
     * that of the last lambda. */
    int done = 0;
    for (int it = 0; it <= NEWTON_STEPS; it++) {
        double d = complete(&e, p);
        if (done) {
            double s = 0;
            for (int k = 0; k < 12; k++)
                s += p[k] * p[k];
            s = 1.0 / dltcal__sqrt(s);
            for (int k = 0; k < 12; k++)
                pn[k] = p[k] * s;
            *lambda = l;
            return 1;
        }
        double step = (mu - l) / d;
        if (!dltcal__isfinite(step))
            return 0;
        l += step;
        if (!(l >= 0))
            l = 0; /* rounding at a zero eigenvalue */
        if (!schur(M, l, 0, &e, g) || !inverse4(g, l, p + 8, &mu))
            return 0;
        done = dltcal__fabs(step) <= 1e-14 * l + 8 * DBL_EPSILON * hi &&
               margin_ok(M, l, e.l);
    }
    return 0;
}

DLTCAL__NOINLINE int dltcal__reduced_one_below(const dltcal__moments *m,
                                               double t, const double pn[12])
{
    double M[4][4][4], g[16], q[4], norm = 0, gamma = t;
    elim e;
    dltcal__moments_blocks(m, M);
    if (!schur(M, t, t, &e, g) || !margin_ok(M, t, e.l))
        return 0;
    for (int i = 0; i < 4; i++) {
        norm += pn[8 + i] * pn[8 + i];
        gamma += dltcal__fabs(g[i * 4 + i]);
    }
    if (!(norm > 0))
        return 0;
    for (int i = 0; i < 4; i++)
        q[i] = pn[8 + i] / dltcal__sqrt(norm);
    /* G(t) - t + gamma q q^T positive definite, with pivots clear of
     * rounding: then G(t) - t has at most one negative eigenvalue (a
     * positive semidefinite rank-one term lifts at most one), and so has
     * N - t. */
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            g[i * 4 + j] += gamma * q[i] * q[j];
    if (!cholesky4(g))
        return 0;
    for (int j = 0; j < 4; j++)
        if (!(g[j * 4 + j] * g[j * 4 + j] > 64 * DBL_EPSILON * gamma))
            return 0;
    return 1;
}

DLTCAL__NOINLINE int dltcal__reduced_three_below(const dltcal__moments *m,
                                                 double t)
{
    double M[4][4][4], g[16];
    elim e;
    dltcal__moments_blocks(m, M);
    if (!schur(M, t, t, &e, g) || !margin_ok(M, t, e.l))
        return 0;
    /* A diagonal entry of G(t) - t above its rounding (the elimination's
     * error is about eps cond(S) |C|, and cond(S) <= 3 / planarity, which
     * the caller keeps >= 1e-4): G(t) - t has a positive eigenvalue, so at
     * most three negative ones, and N - t as many. */
    for (int i = 0; i < 4; i++)
        if (g[i * 4 + i] > THREE_BELOW_MARGIN * M[3][i][i])
            return 1;
    return 0;
}
