/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* align.c: a rig's scale, origin and axes (dltcal.h, "Rigs: scale, origin
 * and axes"): a similarity fit to reference points, the frame of axis
 * points, of a plane, of gravity. Every frame is right-handed. */
#include <float.h>
#include "dltcal.h"
#include "linalg.h"
#include "portable.h"

#define PI 3.14159265358979323846
/* A kept axis within this of the given one (squared sine: 6 degrees) is
 * replaced by the next. */
#define PARALLEL_SIN2 0.01
/* A spread below this fraction of the coordinates' size is rounding. */
#define SPREAD_FLOOR 1e-12
/* The similarity's reflection: the rotation's RMS residual above this
 * many times the reflection's. */
#define MIRROR_RATIO 2.0
/* Gravity: |g| above this many sigmas. */
#define G_SIGMAS 5.0

static int finite3(const dltcal_point3 *p)
{
    return dltcal__isfinite(p->x) && dltcal__isfinite(p->y) && dltcal__isfinite(p->z);
}

static void vec_of(const dltcal_point3 *p, double v[3])
{
    v[0] = p->x, v[1] = p->y, v[2] = p->z;
}

/* v / |v|; 0 when v is 0. */
static double unit(double v[3])
{
    const double n = dltcal__norm3(v);
    if (n > 0)
        for (int k = 0; k < 3; k++)
            v[k] /= n;
    return n;
}

static void identity(dltcal_alignment *a)
{
    const dltcal_alignment zero = {0};
    *a = zero;
    a->s = 1;
    for (int k = 0; k < 3; k++)
        a->R[k][k] = 1;
}

/* R's row k is the unit d; row j = (k + 1) % 3 is the old axis j made
 * perpendicular to d (or, within 6 degrees of d, the old axis m = (k + 2)
 * % 3 is, and row j follows), and the third completes a right-handed
 * frame: e_m = e_k x e_j, e_j = e_m x e_k. */
static void frame_from(int k, const double d[3], double R[3][3])
{
    const int j = (k + 1) % 3, m = (k + 2) % 3;
    int keep = j;
    double a[3];
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < 3; i++)
            a[i] = (i == keep) - d[keep] * d[i];
        if (dltcal__dot3(a, a) >= PARALLEL_SIN2)
            break;
        keep = m;
    }
    unit(a);
    for (int i = 0; i < 3; i++)
        R[k][i] = d[i], R[keep][i] = a[i];
    if (keep == j)
        dltcal__cross3(R[k], R[j], R[m]);
    else
        dltcal__cross3(R[m], R[k], R[j]);
}

/* The weighted centroids, total weight and count of the pairs. */
typedef struct {
    double cx[3], cy[3], w;
    size_t n;
} pair_sums;

static int check_pairs(size_t n, const dltcal_point3 *from, const dltcal_point3 *to,
                       const double *weight, pair_sums *ps)
{
    double sx[3] = {0, 0, 0}, sy[3] = {0, 0, 0}, sw = 0;
    size_t used = 0;
    for (size_t i = 0; i < n; i++) {
        const double w = weight ? weight[i] : 1;
        if (!(w >= 0) || !dltcal__isfinite(w))
            return DLTCAL_EINVAL;
        if (w == 0)
            continue;
        if (!finite3(&from[i]) || !finite3(&to[i]))
            return DLTCAL_ENONFINITE;
        double x[3], y[3];
        vec_of(&from[i], x);
        vec_of(&to[i], y);
        for (int k = 0; k < 3; k++)
            sx[k] += w * x[k], sy[k] += w * y[k];
        sw += w;
        used++;
    }
    if (used < 3)
        return DLTCAL_ETOOFEW;
    for (int k = 0; k < 3; k++)
        ps->cx[k] = sx[k] / sw, ps->cy[k] = sy[k] / sw;
    ps->w = sw;
    ps->n = used;
    return dltcal__isfinite(ps->cx[0] + ps->cx[1] + ps->cx[2] + ps->cy[0] + ps->cy[1] +
                            ps->cy[2])
               ? DLTCAL_OK
               : DLTCAL_ENONFINITE;
}

/* The fit's residuals |to - (s R from + t)| into a; returns the RMS. */
static double residuals(size_t n, const dltcal_point3 *from, const dltcal_point3 *to,
                        const double *weight, const pair_sums *ps, dltcal_alignment *a)
{
    double sum = 0;
    a->max = 0;
    a->max_index = 0;
    for (size_t i = 0; i < n; i++) {
        const double w = weight ? weight[i] : 1;
        if (w == 0)
            continue;
        double x[3], y[3], p[3], e2 = 0;
        vec_of(&from[i], x);
        vec_of(&to[i], y);
        for (int k = 0; k < 3; k++)
            x[k] -= ps->cx[k];
        dltcal__mat3_vec((const double(*)[3])a->R, x, p);
        for (int k = 0; k < 3; k++)
            e2 += (y[k] - ps->cy[k] - a->s * p[k]) * (y[k] - ps->cy[k] - a->s * p[k]);
        sum += w * e2;
        if (e2 > a->max * a->max)
            a->max = dltcal__sqrt(e2), a->max_index = i;
    }
    return a->rms = dltcal__sqrt(sum / ps->w);
}

/* The pairs' cross-covariance S = sum w (y - cy)(x - cx)^T / sum w, and
 * the spreads sum w |x - cx|^2 / sum w and the same of y. */
static void cross_covariance(size_t n, const dltcal_point3 *from, const dltcal_point3 *to,
                             const double *weight, const pair_sums *ps, double S[9],
                             double *vx, double *vy)
{
    for (int k = 0; k < 9; k++)
        S[k] = 0;
    *vx = *vy = 0;
    for (size_t i = 0; i < n; i++) {
        const double w = weight ? weight[i] : 1;
        if (w == 0)
            continue;
        double x[3], y[3];
        vec_of(&from[i], x);
        vec_of(&to[i], y);
        for (int k = 0; k < 3; k++)
            x[k] -= ps->cx[k], y[k] -= ps->cy[k];
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                S[3 * r + c] += w * y[r] * x[c];
        *vx += w * dltcal__dot3(x, x);
        *vy += w * dltcal__dot3(y, y);
    }
    for (int k = 0; k < 9; k++)
        S[k] /= ps->w;
    *vx /= ps->w;
    *vy /= ps->w;
}

/* S = U D V^T; the rotation U diag(1, 1, sign) V^T with its scale
 * (d1 + d2 + sign d3) / vx into a, for sign = +-1. u3 and v3 complete
 * proper bases (u1 x u2, v1 x v2); *mirror is then whether S's own third
 * pair turns the other way (the best orthogonal map a reflection). */
static int umeyama(const double S[9], double vx, int sign, dltcal_alignment *a,
                   int *mirror, double d[3])
{
    double A[9], V[9], U[9];
    for (int k = 0; k < 9; k++)
        A[k] = S[k];
    (void)dltcal__svd_jacobi(3, A, d, V); /* a 3x3 settles: taken as it is */
    if (!(d[1] > 0))
        return DLTCAL_EDEGENERATE;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 2; c++)
            U[3 * r + c] = A[3 * r + c] / d[c];
    const double u1[3] = {U[0], U[3], U[6]}, u2[3] = {U[1], U[4], U[7]};
    const double v1[3] = {V[0], V[3], V[6]}, v2[3] = {V[1], V[4], V[7]};
    double u3[3], v3[3];
    dltcal__cross3(u1, u2, u3);
    dltcal__cross3(v1, v2, v3);
    /* S's third left vector is A's third column over d3: it and u3 agree
     * in sign exactly when S's own V and U turn the same way. */
    const double own = d[2] > 0 ? (A[2] * u3[0] + A[5] * u3[1] + A[8] * u3[2]) *
                                      (V[2] * v3[0] + V[5] * v3[1] + V[8] * v3[2])
                                : 0;
    *mirror = own < 0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            a->R[r][c] = u1[r] * v1[c] + u2[r] * v2[c] + sign * u3[r] * v3[c];
    const double d3 = *mirror ? -d[2] : d[2];
    a->s = (d[0] + d[1] + sign * d3) / vx;
    return a->s > 0 && dltcal__isfinite(a->s) ? DLTCAL_OK : DLTCAL_EDEGENERATE;
}

int dltcal_align_similarity(size_t n, const dltcal_point3 *from, const dltcal_point3 *to,
                            const double *weight, dltcal_alignment *a)
{
    if (!from || !to || !a)
        return DLTCAL_EINVAL;
    identity(a);
    pair_sums ps;
    int st = check_pairs(n, from, to, weight, &ps);
    if (st != DLTCAL_OK)
        return st;
    double S[9], vx, vy, d[3];
    cross_covariance(n, from, to, weight, &ps, S, &vx, &vy);
    if (!dltcal__isfinite(vx) || !dltcal__isfinite(vy))
        return DLTCAL_ENONFINITE;
    const double size = 1 + dltcal__fabs(ps.cx[0]) + dltcal__fabs(ps.cx[1]) +
                        dltcal__fabs(ps.cx[2]);
    if (!(vx > SPREAD_FLOOR * SPREAD_FLOOR * size * size) || !(vy > 0))
        return DLTCAL_EDEGENERATE;
    int mirror;
    st = umeyama(S, vx, 1, a, &mirror, d);
    a->n = ps.n;
    if (st != DLTCAL_OK)
        return st;
    if (!(d[1] > SPREAD_FLOOR * d[0]))
        return DLTCAL_EDEGENERATE; /* on a line, exactly */
    const double rms = residuals(n, from, to, weight, &ps, a), d1 = d[1];
    for (int r = 0; r < 3; r++)
        a->t[r] = ps.cy[r] - a->s * dltcal__dot3(a->R[r], ps.cx);
    if (mirror) {
        dltcal_alignment refl;
        umeyama(S, vx, -1, &refl, &mirror, d);
        const double rrefl = residuals(n, from, to, weight, &ps, &refl);
        /* Beyond the rounding of the coordinates (coplanar sets: both fit) */
        const double size = dltcal__sqrt(vy) + dltcal__fabs(ps.cy[0]) +
                            dltcal__fabs(ps.cy[1]) + dltcal__fabs(ps.cy[2]);
        if (rms > MIRROR_RATIO * rrefl + SPREAD_FLOOR * size)
            return DLTCAL_EMIRRORED;
    }
    /* The second axis's RMS spread of from, mapped (d2 = s lambda2): within
     * the residual the rotation about the line is not determined. */
    return dltcal__sqrt(a->s * d1) > rms ? DLTCAL_OK : DLTCAL_EDEGENERATE;
}

/* --- axis points ----------------------------------------------------------- */

/* The angle (degrees) between a and b. */
static double angle_deg(const double a[3], const double b[3])
{
    double c[3];
    dltcal__cross3(a, b, c);
    return dltcal__atan2(dltcal__norm3(c), dltcal__dot3(a, b)) * 180 / PI;
}

int dltcal_align_axes(size_t n, const dltcal_point3 *axis, dltcal_alignment *a)
{
    if (!axis || !a || n == 0 || n > 4)
        return DLTCAL_EINVAL;
    identity(a);
    double p[4][3];
    for (size_t i = 0; i < n; i++) {
        if (!finite3(&axis[i]))
            return DLTCAL_ENONFINITE;
        vec_of(&axis[i], p[i]);
        for (int k = 0; k < 3 && i > 0; k++)
            p[i][k] -= p[0][k];
    }
    const double size = 1 + dltcal__fabs(p[0][0]) + dltcal__fabs(p[0][1]) +
                        dltcal__fabs(p[0][2]);
    a->n = n;
    if (n >= 2) {
        double x[3] = {p[1][0], p[1][1], p[1][2]};
        if (!(unit(x) > SPREAD_FLOOR * size))
            return DLTCAL_EDEGENERATE;
        frame_from(0, x, a->R);
    }
    if (n >= 3) {
        double y[3];
        const double along = dltcal__dot3(p[2], a->R[0]);
        for (int k = 0; k < 3; k++)
            y[k] = p[2][k] - along * a->R[0][k];
        if (!(unit(y) > SPREAD_FLOOR * size))
            return DLTCAL_EDEGENERATE;
        for (int k = 0; k < 3; k++)
            a->R[1][k] = y[k];
        dltcal__cross3(a->R[0], a->R[1], a->R[2]);
        const double off = angle_deg(a->R[0], p[2]) - 90;
        a->angle_deg = off < 0 ? -off : off;
    }
    for (int r = 0; r < 3; r++)
        a->t[r] = -dltcal__dot3(a->R[r], p[0]);
    if (n == 4) {
        const double up = dltcal__dot3(p[3], a->R[2]), len = dltcal__norm3(p[3]);
        if (!(dltcal__fabs(up) > SPREAD_FLOOR * (len + size)))
            return DLTCAL_EDEGENERATE;
        const double tilt = angle_deg(a->R[2], p[3]);
        a->angle_deg = tilt > a->angle_deg ? tilt : a->angle_deg;
        if (up < 0)
            return DLTCAL_EMIRRORED;
    }
    return DLTCAL_OK;
}

/* --- a plane ---------------------------------------------------------------- */

/* The points' plane: centroid c, normal z (the scatter's third axis).
 * DLTCAL_EDEGENERATE when they are on a line or in one point. */
static int plane_of(size_t n, const dltcal_point3 *pts, double c[3], double z[3])
{
    double B[3][3], ev[3];
    const int st = dltcal__scatter(n, pts, c, B, ev);
    if (st != DLTCAL_OK)
        return st;
    for (int k = 0; k < 3; k++)
        z[k] = B[2][k];
    /* ev are squared spreads: rounding leaves about 1e-16 ev[0] in ev[1] */
    const double size = 1 + dltcal__fabs(c[0]) + dltcal__fabs(c[1]) + dltcal__fabs(c[2]);
    return ev[1] > SPREAD_FLOOR * ev[0] &&
                   ev[0] > (double)n * (SPREAD_FLOOR * size) * (SPREAD_FLOOR * size)
               ? DLTCAL_OK
               : DLTCAL_EDEGENERATE;
}

int dltcal_align_plane(size_t n, const dltcal_point3 *points, size_t ncentres,
                       const dltcal_point3 *centres, dltcal_alignment *a)
{
    if (!points || !centres || !a || ncentres == 0)
        return DLTCAL_EINVAL;
    identity(a);
    if (n < 3)
        return DLTCAL_ETOOFEW;
    double c[3], z[3], sum = 0;
    int st = plane_of(n, points, c, z);
    if (st != DLTCAL_OK)
        return st;
    long side = 0;
    for (size_t i = 0; i < ncentres; i++) {
        if (!finite3(&centres[i]))
            return DLTCAL_ENONFINITE;
        const double d[3] = {centres[i].x - c[0], centres[i].y - c[1], centres[i].z - c[2]};
        const double h = dltcal__dot3(d, z);
        side += h > 0 ? 1 : h < 0 ? -1 : 0;
        sum += h;
    }
    if (side == 0 && !(sum != 0))
        return DLTCAL_EDEGENERATE;
    if (side < 0 || (side == 0 && sum < 0))
        for (int k = 0; k < 3; k++)
            z[k] = -z[k];
    frame_from(2, z, a->R);
    double sq = 0;
    for (size_t i = 0; i < n; i++) {
        const double d[3] = {points[i].x - c[0], points[i].y - c[1], points[i].z - c[2]};
        const double h = dltcal__fabs(dltcal__dot3(d, z));
        sq += h * h;
        if (h > a->max)
            a->max = h, a->max_index = i;
    }
    for (int r = 0; r < 3; r++)
        a->t[r] = -dltcal__dot3(a->R[r], c);
    a->n = n;
    a->rms = dltcal__sqrt(sq / (double)n);
    return DLTCAL_OK;
}

/* --- gravity ---------------------------------------------------------------- */

/* The track's frame of reference: the mean time t0 and half-range T of
 * the seen positions (tau = (t - t0) / T in [-1, 1]), the first seen
 * position p0, the count and the number of distinct times. */
typedef struct {
    double t0, T, p0[3];
    size_t n, distinct;
} track_frame;

static int seen3(const dltcal_point3 *p)
{
    return p->x == p->x && p->y == p->y && p->z == p->z;
}

static int track_frame_of(size_t n, const double *time, const dltcal_point3 *track,
                          track_frame *f)
{
    double lo = 0, hi = 0, first[4]; /* the first 4 distinct times */
    f->n = f->distinct = 0;
    for (size_t i = 0; i < n; i++) {
        if (!dltcal__isfinite(time[i]))
            return DLTCAL_ENONFINITE;
        if (!seen3(&track[i]))
            continue;
        if (!finite3(&track[i]))
            return DLTCAL_ENONFINITE;
        if (f->n == 0)
            vec_of(&track[i], f->p0), lo = hi = time[i];
        int fresh = f->distinct < 4;
        for (size_t j = 0; j < f->distinct && fresh; j++)
            fresh = first[j] != time[i];
        if (fresh)
            first[f->distinct++] = time[i];
        lo = time[i] < lo ? time[i] : lo;
        hi = time[i] > hi ? time[i] : hi;
        f->n++;
    }
    if (f->distinct < 4)
        return DLTCAL_ETOOFEW;
    f->t0 = 0.5 * lo + 0.5 * hi;
    f->T = 0.5 * hi - 0.5 * lo;
    if (!(f->T > 0) || !dltcal__isfinite(f->T))
        return DLTCAL_ENONFINITE;
    /* g divides by T^2: times within about 1e-154 of each other underflow */
    return f->T * f->T >= DBL_MIN ? DLTCAL_OK : DLTCAL_EINVAL;
}

/* Solve the symmetric positive definite 3x3 M x = b (upper triangle of M
 * read, M = [m0 m1 m2; . m4 m5; . . m8]) by Cholesky; the inverse's
 * diagonal entry of tau^2 into *m22. Returns 0, or -1. */
static int solve3_spd(const double M[9], double b[3][3], double x[3][3], double *m22)
{
    double A[9], inv[3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            A[3 * r + c] = r <= c ? M[3 * r + c] : M[3 * c + r];
    if (dltcal__cholesky(3, A, 0) != 0)
        return -1;
    for (int k = 0; k < 3; k++)
        dltcal__cholesky_solve(3, A, b[k], x[k]);
    const double e2[3] = {0, 0, 1};
    dltcal__cholesky_solve(3, A, e2, inv);
    *m22 = inv[2];
    return 0;
}

int dltcal_align_gravity(size_t n, const double *time, const dltcal_point3 *track,
                         dltcal_alignment *a, double *g, double *sigma_g)
{
    if (!time || !track || !a)
        return DLTCAL_EINVAL;
    identity(a);
    track_frame f;
    int st = track_frame_of(n, time, track, &f);
    if (st != DLTCAL_OK)
        return st;
    /* Normal equations of [1 tau tau^2] for each coordinate (b[k]). */
    double M[9] = {0}, b[3][3] = {{0}}, coef[3][3], m22;
    for (size_t i = 0; i < n; i++) {
        if (!seen3(&track[i]))
            continue;
        const double tau = (time[i] - f.t0) / f.T, h[3] = {1, tau, tau * tau};
        double p[3];
        vec_of(&track[i], p);
        for (int r = 0; r < 3; r++) {
            for (int c = r; c < 3; c++)
                M[3 * r + c] += h[r] * h[c];
            for (int k = 0; k < 3; k++)
                b[k][r] += h[r] * (p[k] - f.p0[k]);
        }
    }
    if (solve3_spd(M, b, coef, &m22) != 0)
        return DLTCAL_ETOOFEW;
    double sq = 0, spread = 0, gv[3];
    for (size_t i = 0; i < n; i++) {
        if (!seen3(&track[i]))
            continue;
        const double tau = (time[i] - f.t0) / f.T;
        double e2 = 0, p[3];
        vec_of(&track[i], p);
        for (int k = 0; k < 3; k++) {
            const double d = p[k] - f.p0[k];
            const double r = d - (coef[k][0] + tau * (coef[k][1] + tau * coef[k][2]));
            e2 += r * r;
            spread = dltcal__fabs(d) > spread ? dltcal__fabs(d) : spread;
        }
        sq += e2;
        if (e2 > a->max * a->max)
            a->max = dltcal__sqrt(e2), a->max_index = i;
    }
    /* X = c0 + c1 tau + c2 tau^2 with tau = (t - t0) / T: g = 2 c2 / T^2. */
    for (int k = 0; k < 3; k++)
        gv[k] = 2 * coef[k][2] / (f.T * f.T);
    const double gm = dltcal__norm3(gv);
    /* Each coordinate's c2 has variance sigma^2 m22, sigma^2 the residual
     * per coordinate over its 3 (n - 3) degrees of freedom. */
    const double var = sq / (3 * (double)(f.n - 3));
    const double sg = 2 * dltcal__sqrt(var * m22) / (f.T * f.T);
    a->n = f.n;
    a->rms = dltcal__sqrt(sq / (double)f.n);
    if (g)
        *g = gm;
    if (sigma_g)
        *sigma_g = sg;
    if (!dltcal__isfinite(gm) || !dltcal__isfinite(sg))
        return DLTCAL_ENONFINITE;
    /* The drop over the track (|g| T^2 / 2) must stand above the noise and
     * above the rounding of the positions. */
    if (!(gm > G_SIGMAS * sg) || !(gm * f.T * f.T > 2 * SPREAD_FLOOR * spread))
        return DLTCAL_EDEGENERATE;
    double up[3] = {-gv[0] / gm, -gv[1] / gm, -gv[2] / gm};
    frame_from(2, up, a->R);
    return DLTCAL_OK;
}
