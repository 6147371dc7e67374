/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* essential.c: two views' essential matrix by the normalized linear
 * (8-point) method, and the relative pose it holds (rig_geometry.h).
 *
 * Each correspondence gives one row a = x2n (x) x1n (Kronecker) of the
 * n x 9 system A e = 0, in Hartley frames of the two ray sets. The rows
 * are rotated one at a time into a 9x9 triangular R with R^T R = A^T A
 * (Givens): memory does not grow with n, and R's singular values are A's
 * to working precision (A^T A's square roots would resolve only 1e-8 of
 * the largest). */
#include "rig_geometry.h"
#include "dlt.h"
#include "linalg.h"
#include "portable.h"
#include "random.h"

/* How the spectrum is judged (as estimate.c judges the DLT's): a planar
 * scene or a pure rotation makes a homography H fit every correspondence,
 * and then every E = [t]x H solves the system: three null directions, so
 * that s7, s8 and s9 all fall to the noise. s7 must stand above the noise
 * level s9 by gap(n) and above the rounding (E_FLOOR s1; R's singular
 * values resolve about 1e-16 s1); s8 above the same floor (or another rank
 * loss, a critical surface). With n = 8 the system has no row to show the
 * noise (s9 = 0) and only the floor judges.
 *
 * On a plane with noise, s7 / s9 is the condition number of an
 * (n - 6) x 3 block of noise, whose tail falls as x^-(n - 8): heavy for few
 * correspondences. Measured (4000 planar scenes each, 0.5 px at f = 1000),
 * its 99.9th percentile: 1.9e4 at n = 9, 92 at 10, 20 at 12, 10 at 14, 4.8
 * at 20, 3.1 at 30, 2.1 at 100. gap(n) = E_GAP 1000^(1/(n - 8)) keeps a
 * plane's false pass near 1e-3 at every n (4000, 126, 23, 13, 7.1, 5.5,
 * 4.3 there); a scene of depth 3 to 6 baselines gives s7 / s9 of 64 to 150
 * (median) with that noise, so that from about n = 12 on it passes. */
#define E_GAP 4.0
#define E_LN_TAIL 6.907755278982137 /* ln 1000 */
#define E_FLOOR 1e-9

/* E_GAP e^(E_LN_TAIL / (n - 8)) without libm: the series after halving
 * the argument below 0.5, then squared back. */
static double gap_for(size_t n)
{
    if (n <= 8)
        return E_GAP;
    double x = E_LN_TAIL / (double)(n - 8), e = 1, term = 1;
    int halvings = 0;
    while (x > 0.5) {
        x /= 2;
        halvings++;
    }
    for (int k = 1; k < 20; k++) {
        term *= x / k;
        e += term;
    }
    while (halvings-- > 0)
        e *= e;
    return E_GAP * e;
}

/* A spread below this fraction of the rays' magnitude is rounding: every
 * ray the same. */
#define SPREAD_FLOOR 1e-12

int dltcal__ray_frame(size_t n, const dltcal_point2 *x, dltcal__frame2 *f)
{
    double su = 0, sv = 0;
    for (size_t i = 0; i < n; i++) {
        if (!dltcal__isfinite(x[i].u) || !dltcal__isfinite(x[i].v))
            return DLTCAL_ENONFINITE;
        su += x[i].u;
        sv += x[i].v;
    }
    f->c[0] = su / (double)n;
    f->c[1] = sv / (double)n;
    double d = 0;
    for (size_t i = 0; i < n; i++) {
        const double du = x[i].u - f->c[0], dv = x[i].v - f->c[1];
        d += du * du + dv * dv;
    }
    if (!dltcal__isfinite(d) || !dltcal__isfinite(f->c[0]) || !dltcal__isfinite(f->c[1]))
        return DLTCAL_ENONFINITE;
    const double size = 1 + dltcal__fabs(f->c[0]) + dltcal__fabs(f->c[1]);
    if (!(d > (double)n * (SPREAD_FLOOR * size) * (SPREAD_FLOOR * size)))
        return DLTCAL_EDEGENERATE; /* every ray the same */
    f->s = dltcal__sqrt(2 * (double)n / d);
    return DLTCAL_OK;
}

void dltcal__givens9(double R[81], double a[9])
{
    for (int k = 0; k < 9; k++) {
        if (a[k] == 0)
            continue;
        const double r = R[9 * k + k], h = dltcal__sqrt(r * r + a[k] * a[k]);
        const double c = r / h, s = a[k] / h;
        for (int j = k; j < 9; j++) {
            const double p = R[9 * k + j], q = a[j];
            R[9 * k + j] = c * p + s * q;
            a[j] = c * q - s * p;
        }
    }
}

/* The normalized system's spectrum sv and its null vector e (the right
 * singular vector of sv[8]), through its triangular factor. Its own frame
 * holds the 9x9s. */
static DLTCAL__NOINLINE int null_vector(size_t n, const dltcal_point2 *x1,
                                        const dltcal_point2 *x2, const dltcal__frame2 *f1,
                                        const dltcal__frame2 *f2, double sv[9], double e[9])
{
    double R[81], V[81];
    for (int k = 0; k < 81; k++)
        R[k] = 0;
    for (size_t i = 0; i < n; i++) {
        const double p[3] = {f1->s * (x1[i].u - f1->c[0]), f1->s * (x1[i].v - f1->c[1]), 1};
        const double q[3] = {f2->s * (x2[i].u - f2->c[0]), f2->s * (x2[i].v - f2->c[1]), 1};
        double a[9];
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                a[3 * r + c] = q[r] * p[c];
        dltcal__givens9(R, a);
    }
    const int st = dltcal__svd9(R, sv, V);
    for (int k = 0; k < 9; k++)
        e[k] = V[9 * k + 8];
    return st;
}

/* Its own frame (a copy of R). */
DLTCAL__NOINLINE int dltcal__svd9(const double R[81], double sv[9], double V[81])
{
    double a[81];
    for (int k = 0; k < 81; k++)
        a[k] = R[k];
    return dltcal__svd_small(9, a, sv, V);
}

/* The spectrum's verdict for n correspondences. */
static int judge(const double sv[9], size_t n)
{
    for (int k = 0; k < 9; k++)
        if (!dltcal__isfinite(sv[k]))
            return DLTCAL_ENONFINITE;
    double floor = gap_for(n) * sv[8];
    floor = floor > E_FLOOR * sv[0] ? floor : E_FLOOR * sv[0];
    if (!(sv[6] > floor))
        return DLTCAL_ECOPLANAR;
    return sv[7] > floor ? DLTCAL_OK : DLTCAL_EDEGENERATE;
}

/* The unit null vector e of the system as E = T2^T En T1 (ray frames). */
static void denormalize(const double e[9], const dltcal__frame2 *f1, const dltcal__frame2 *f2,
                        double E[3][3])
{
    /* T = [s 0 -s cx; 0 s -s cy; 0 0 1]: En T1, then T2^T (En T1). */
    double M[3][3];
    for (int r = 0; r < 3; r++) {
        M[r][0] = e[3 * r] * f1->s;
        M[r][1] = e[3 * r + 1] * f1->s;
        M[r][2] = e[3 * r + 2] - f1->s * (e[3 * r] * f1->c[0] + e[3 * r + 1] * f1->c[1]);
    }
    for (int c = 0; c < 3; c++) {
        E[0][c] = f2->s * M[0][c];
        E[1][c] = f2->s * M[1][c];
        E[2][c] = M[2][c] - f2->s * (M[0][c] * f2->c[0] + M[1][c] * f2->c[1]);
    }
}

/* E's two leading singular pairs as proper bases: U = [u1 u2 u1 x u2],
 * V = [v1 v2 v1 x v2] (columns), so that the essential matrix with both
 * singular values 1 is u1 v1^T + u2 v2^T. */
static int essential_bases(double E[3][3], double U[3][3], double V[3][3])
{
    double a[9], sv[3], v[9];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            a[3 * r + c] = E[r][c];
    if (dltcal__svd_jacobi(3, a, sv, v) < 0 || !(sv[1] > 0))
        return DLTCAL_EDEGENERATE;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 2; c++) {
            U[r][c] = a[3 * r + c] / sv[c];
            V[r][c] = v[3 * r + c];
        }
    for (int k = 0; k < 3; k++) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        U[k][2] = U[i][0] * U[j][1] - U[j][0] * U[i][1];
        V[k][2] = V[i][0] * V[j][1] - V[j][0] * V[i][1];
    }
    return DLTCAL_OK;
}

/* The solve both entry points share: U and V of the essential matrix. */
static int solve(size_t n, const dltcal_point2 *x1, const dltcal_point2 *x2,
                 double U[3][3], double V[3][3], dltcal__two_view *info)
{
    if (info) {
        const dltcal__two_view zero = {0};
        *info = zero;
        info->n = n;
    }
    if (!x1 || !x2)
        return DLTCAL_EINVAL;
    if (n < 8)
        return DLTCAL_ETOOFEW;
    dltcal__frame2 f1, f2;
    int st = dltcal__ray_frame(n, x1, &f1);
    if (st == DLTCAL_OK)
        st = dltcal__ray_frame(n, x2, &f2);
    if (st != DLTCAL_OK)
        return st;
    double sv[9], e[9], E[3][3];
    st = null_vector(n, x1, x2, &f1, &f2, sv, e);
    if (st != DLTCAL_OK)
        return st;
    if (info) {
        for (int k = 0; k < 9; k++)
            info->singular[k] = sv[k];
        const double d = sv[6] * sv[6] - sv[8] * sv[8];
        info->planarity = d > 0 && sv[0] > 0 ? dltcal__sqrt(d) / sv[0] : 0;
    }
    st = judge(sv, n);
    if (st != DLTCAL_OK)
        return st;
    denormalize(e, &f1, &f2, E);
    return essential_bases(E, U, V);
}

int dltcal__essential(size_t n, const dltcal_point2 *x1, const dltcal_point2 *x2,
                      double E[3][3], dltcal__two_view *info)
{
    double U[3][3], V[3][3];
    const int st = solve(n, x1, x2, U, V, info);
    if (st != DLTCAL_OK || !E)
        return st == DLTCAL_OK ? DLTCAL_EINVAL : st;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            E[r][c] = U[r][0] * V[c][0] + U[r][1] * V[c][1];
    return DLTCAL_OK;
}

/* The two rotations of E = U diag(1,1,0) V^T: U W V^T and U W^T V^T with
 * W = [0 -1 0; 1 0 0; 0 0 1], i.e. +-(u2 v1^T - u1 v2^T) + u3 v3^T. */
static void rotations(double U[3][3], double V[3][3], double Ra[3][3],
                      double Rb[3][3])
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            const double w = U[r][1] * V[c][0] - U[r][0] * V[c][1];
            const double z = U[r][2] * V[c][2];
            Ra[r][c] = w + z;
            Rb[r][c] = -w + z;
        }
}

/* The signs of the depths of correspondence i under (R, t): z1 of x1 in
 * camera 1 and z2 of x2 in camera 2, with z2 x2 = z1 R x1 + t in the least
 * squares sense (numerators over the positive determinant). 0 when the
 * rays are parallel (the point at infinity: no side). */
static int sides(double R[3][3], const double t[3], const dltcal_point2 *p,
                 const dltcal_point2 *q)
{
    const double x1[3] = {p->u, p->v, 1}, b[3] = {q->u, q->v, 1};
    double a[3];
    dltcal__mat3_vec((const double(*)[3])R, x1, a);
    const double aa = dltcal__dot3(a, a), bb = dltcal__dot3(b, b), ab = dltcal__dot3(a, b);
    const double at = dltcal__dot3(a, t), bt = dltcal__dot3(b, t);
    const double det = aa * bb - ab * ab;
    if (!(det > 1e-12 * aa * bb))
        return 0;
    const double z1 = ab * bt - at * bb, z2 = aa * bt - ab * at;
    if (z1 > 0 && z2 > 0)
        return 1;
    return z1 < 0 && z2 < 0 ? -1 : 0;
}

/* What the median of the ray angles reads: correspondence i's |a - b|^2
 * for the unit rays a (camera 1's) and b (camera 2's, in camera 1's
 * axes): 4 sin^2(angle / 2), monotone in the angle. */
typedef struct {
    const dltcal_point2 *x1, *x2;
    double (*R)[3];
} ray_pairs;

static double ray_gap(const void *ctx, size_t i)
{
    const ray_pairs *c = ctx;
    const double p[3] = {c->x1[i].u, c->x1[i].v, 1}, q[3] = {c->x2[i].u, c->x2[i].v, 1};
    double b[3];
    for (int k = 0; k < 3; k++) /* R^T q */
        b[k] = c->R[0][k] * q[0] + c->R[1][k] * q[1] + c->R[2][k] * q[2];
    const double np = dltcal__norm3(p), nb = dltcal__norm3(b);
    double d = 0;
    for (int k = 0; k < 3; k++)
        d += (p[k] / np - b[k] / nb) * (p[k] / np - b[k] / nb);
    return d;
}

#define PI 3.14159265358979323846

static double median_angle_deg(size_t n, const dltcal_point2 *x1, const dltcal_point2 *x2,
                               double R[3][3])
{
    const ray_pairs ctx = {x1, x2, R};
    double d2 = 0;
    if (dltcal__median(n, ray_gap, &ctx, &d2, NULL) != DLTCAL_OK)
        return 0;
    const double h = dltcal__sqrt(d2) / 2; /* sin(angle / 2) */
    return 2 * dltcal__atan2(h, dltcal__sqrt(h < 1 ? 1 - h * h : 0)) * 180 / PI;
}

int dltcal__relative_pose(size_t n, const dltcal_point2 *x1, const dltcal_point2 *x2,
                          dltcal_pose *pose, dltcal__two_view *info)
{
    double U[3][3], V[3][3], Rc[2][3][3];
    int st = solve(n, x1, x2, U, V, info);
    if (st == DLTCAL_OK && !pose)
        st = DLTCAL_EINVAL;
    if (st != DLTCAL_OK)
        return st;
    rotations(U, V, Rc[0], Rc[1]);
    const double t[3] = {U[0][2], U[1][2], U[2][2]};
    /* count[2 r + s]: in front of both under rotation r, translation +-t. */
    size_t count[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < n; i++)
        for (int r = 0; r < 2; r++) {
            const int side = sides(Rc[r], t, &x1[i], &x2[i]);
            count[2 * r] += side > 0;
            count[2 * r + 1] += side < 0;
        }
    int best = 0;
    for (int k = 1; k < 4; k++)
        best = count[k] > count[best] ? k : best;
    const double sign = best % 2 ? -1 : 1;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            pose->R[r][c] = Rc[best / 2][r][c];
        pose->t[r] = sign * t[r];
    }
    if (info) {
        info->n_front = count[best];
        info->median_angle_deg = median_angle_deg(n, x1, x2, pose->R);
    }
    return 2 * count[best] > n ? DLTCAL_OK : DLTCAL_EMIRRORED;
}

/* --- the robust relative pose ------------------------------------------- */

/* Least median of squares over 8-correspondence samples: samples drawn,
 * correspondences each sample's median is taken over (evenly spaced: the
 * time does not grow with n), the inliers' band in robust sigmas (no
 * Gaussian noise reaches it: clean data keep every correspondence), and
 * the least sigma (ray units, far below any noise: noise-free data keep
 * their exact fits). */
#define LMEDS_SAMPLES 300
#define LMEDS_SUBSET 512
#define LMEDS_BAND 4.0
#define LMEDS_SIGMA_FLOOR 1e-12
#define LMEDS_GROSS 10.0 /* robust sigmas: no Gaussian noise reaches it */

/* Sampson's squared distance of correspondence i from x2^T E x1 = 0; with
 * step > 0, of correspondence i * step / LMEDS_SUBSET's (the subset). */
typedef struct {
    const dltcal_point2 *x1, *x2;
    double E[3][3];
    size_t n;
    int subset;
} sampson_ctx;

static double sampson_at(const void *ctx, size_t i)
{
    const sampson_ctx *c = ctx;
    if (c->subset)
        i = (size_t)((double)i * (double)c->n / LMEDS_SUBSET);
    const double a[3] = {c->x1[i].u, c->x1[i].v, 1}, b[3] = {c->x2[i].u, c->x2[i].v, 1};
    double ea[3], eb[3], num = 0;
    for (int r = 0; r < 3; r++) {
        ea[r] = c->E[r][0] * a[0] + c->E[r][1] * a[1] + c->E[r][2];
        eb[r] = c->E[0][r] * b[0] + c->E[1][r] * b[1] + c->E[2][r];
        num += b[r] * ea[r];
    }
    const double den = ea[0] * ea[0] + ea[1] * ea[1] + eb[0] * eb[0] + eb[1] * eb[1];
    return den > 0 ? num * num / den : dltcal__inf();
}

/* Eight distinct indices below n into idx, drawn with *rng. */
static void draw_eight(size_t n, uint64_t *rng, size_t idx[8])
{
    for (int k = 0; k < 8; k++) {
        int fresh;
        do {
            idx[k] = (size_t)(dltcal__random_unit(rng) * (double)n);
            fresh = idx[k] < n;
            for (int j = 0; j < k; j++)
                fresh &= idx[j] != idx[k];
        } while (!fresh);
    }
}

/* The E of the sample with the least median Sampson distance (over the
 * subset when n is larger) into c->E; returns 0, or -1 when no sample
 * could be solved. */
static int least_median(sampson_ctx *c, uint64_t *rng)
{
    const size_t n = c->n, m = n > LMEDS_SUBSET ? LMEDS_SUBSET : n;
    double best = dltcal__inf(), E[3][3];
    for (int s = 0; s < LMEDS_SAMPLES; s++) {
        size_t idx[8];
        dltcal_point2 y1[8], y2[8];
        draw_eight(n, rng, idx);
        for (int k = 0; k < 8; k++) {
            y1[k] = c->x1[idx[k]];
            y2[k] = c->x2[idx[k]];
        }
        sampson_ctx t = *c;
        t.subset = n > LMEDS_SUBSET;
        if (dltcal__essential(8, y1, y2, t.E, 0) != DLTCAL_OK)
            continue;
        double med;
        if (dltcal__kth(m, sampson_at, &t, m / 2, &med) == DLTCAL_OK && med < best) {
            best = med;
            for (int r = 0; r < 3; r++)
                for (int k = 0; k < 3; k++)
                    E[r][k] = t.E[r][k];
        }
    }
    if (!(best < dltcal__inf()))
        return -1;
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++)
            c->E[r][k] = E[r][k];
    return 0;
}

int dltcal__relative_pose_robust(size_t n, dltcal_point2 *x1, dltcal_point2 *x2,
                                 dltcal_pose *pose, dltcal__two_view *info, size_t *inliers)
{
    *inliers = 0;
    if (n < 2 * 8)
        return DLTCAL_ETOOFEW;
    uint64_t rng = 0x6c6d656473u ^ (uint64_t)n; /* the same samples for the same data */
    sampson_ctx c = {x1, x2, {{0}}, n, 0};
    if (least_median(&c, &rng) != 0)
        return DLTCAL_EDEGENERATE;
    /* Rousseeuw's scale, from the median over every correspondence. */
    double med;
    if (dltcal__kth(n, sampson_at, &c, n / 2, &med) != DLTCAL_OK)
        return DLTCAL_EDEGENERATE;
    double sigma = 1.4826 * (1 + 5.0 / (double)(n - 8)) * dltcal__sqrt(med);
    sigma = sigma > LMEDS_SIGMA_FLOOR ? sigma : LMEDS_SIGMA_FLOOR;
    const double band = LMEDS_BAND * LMEDS_BAND * sigma * sigma;
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (sampson_at(&c, i) <= band) {
            const dltcal_point2 a = x1[i], b = x2[i];
            x1[m] = a;
            x2[m++] = b;
        }
    *inliers = m;
    return dltcal__relative_pose(m, x1, x2, pose, info);
}

size_t dltcal__relative_pose_gross(size_t n, const dltcal_point2 *x1, const dltcal_point2 *x2,
                                   const dltcal_pose *pose)
{
    sampson_ctx c = {x1, x2, {{0}}, n, 0};
    const double *t = pose->t;
    const double T[3][3] = {{0, -t[2], t[1]}, {t[2], 0, -t[0]}, {-t[1], t[0], 0}};
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++)
            c.E[r][k] = T[r][0] * pose->R[0][k] + T[r][1] * pose->R[1][k] +
                        T[r][2] * pose->R[2][k];
    double med;
    if (n < 2 * 8 || dltcal__kth(n, sampson_at, &c, n / 2, &med) != DLTCAL_OK)
        return 0;
    double sigma = 1.4826 * dltcal__sqrt(med);
    sigma = sigma > LMEDS_SIGMA_FLOOR ? sigma : LMEDS_SIGMA_FLOOR;
    const double gross = LMEDS_GROSS * LMEDS_GROSS * sigma * sigma;
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        m += !(sampson_at(&c, i) <= gross);
    return m;
}
