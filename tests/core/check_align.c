/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_align.c: a rig's scale, origin and axes: the similarity fit, axis
 * points, a plane, gravity, and the wand's lengths with final cameras. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dltcal.h"
#include "dltcal_workflow.h"
#include "testutil.h"

#define MAXN 1000

static double det3(double R[3][3])
{
    return R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
           R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
           R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
}

/* |A^T B - I| (Frobenius). */
static double rot_err(double A[3][3], double B[3][3])
{
    double e = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double m = 0;
            for (int k = 0; k < 3; k++)
                m += A[k][i] * B[k][j];
            e += (m - (i == j)) * (m - (i == j));
        }
    return sqrt(e);
}

/* |R^T R - I|: how far from orthonormal. */
static double orth_err(double R[3][3])
{
    return rot_err(R, R);
}

/* y = s R x + t. */
static dltcal_point3 map(double s, double R[3][3], const double t[3], const dltcal_point3 *x)
{
    const double v[3] = {x->x, x->y, x->z};
    double y[3];
    for (int r = 0; r < 3; r++)
        y[r] = s * (R[r][0] * v[0] + R[r][1] * v[1] + R[r][2] * v[2]) + t[r];
    const dltcal_point3 p = {y[0], y[1], y[2]};
    return p;
}

static dltcal_point3 apply_alignment(const dltcal_alignment *a, const dltcal_point3 *x)
{
    return map(a->s, (double(*)[3])a->R, a->t, x);
}

static double dist(const dltcal_point3 *a, const dltcal_point3 *b)
{
    return sqrt((a->x - b->x) * (a->x - b->x) + (a->y - b->y) * (a->y - b->y) +
                (a->z - b->z) * (a->z - b->z));
}

static void random_cloud(tu_rng *g, size_t n, double spread, const double c[3],
                         dltcal_point3 *p)
{
    for (size_t i = 0; i < n; i++) {
        p[i].x = c[0] + spread * tu_uniform(g, -1, 1);
        p[i].y = c[1] + spread * tu_uniform(g, -1, 1);
        p[i].z = c[2] + spread * tu_uniform(g, -1, 1);
    }
}

static void add_noise3(tu_rng *g, double sigma, size_t n, dltcal_point3 *p)
{
    for (size_t i = 0; i < n; i++) {
        p[i].x += sigma * tu_normal(g);
        p[i].y += sigma * tu_normal(g);
        p[i].z += sigma * tu_normal(g);
    }
}

/* --- the similarity ----------------------------------------------------------- */

/* A random similarity; from: a cloud around c (far from the origin with
 * UTM-sized c); to = s R from + t. */
typedef struct {
    double s, R[3][3], t[3];
    size_t n;
    dltcal_point3 from[MAXN], to[MAXN];
} sim_case;

static void make_sim(tu_rng *g, size_t n, const double c[3], sim_case *k)
{
    k->n = n;
    k->s = exp(tu_uniform(g, -3, 3));
    tu_random_rotation(g, k->R);
    for (int r = 0; r < 3; r++)
        k->t[r] = tu_uniform(g, -100, 100);
    random_cloud(g, n, 5, c, k->from);
    for (size_t i = 0; i < n; i++)
        k->to[i] = map(k->s, k->R, k->t, &k->from[i]);
}

START_TEST(test_similarity_exact)
{
    tu_rng g;
    tu_seed(&g, 11);
    static sim_case k;
    const double near[3] = {0, 0, 0}, utm[3] = {512345.6, 5123456.7, 310.2};
    double worst[2] = {0, 0};
    for (int draw = 0; draw < 60; draw++) {
        const size_t n = draw % 3 == 0 ? 3 : draw % 3 == 1 ? 10 : 200;
        make_sim(&g, n, draw % 2 ? utm : near, &k);
        dltcal_alignment a;
        ck_assert_int_eq(dltcal_align_similarity(n, k.from, k.to, NULL, &a), DLTCAL_OK);
        ck_assert_uint_eq(a.n, n);
        ck_assert(fabs(det3(a.R) - 1) <= 1e-12 && orth_err(a.R) <= 1e-12);
        /* the residual, the scale and the mapping itself, all relative */
        const double e = fabs(a.s / k.s - 1) + rot_err(a.R, k.R);
        worst[draw % 2] = e > worst[draw % 2] ? e : worst[draw % 2];
        /* the rounding of to's coordinates (UTM-sized: 5e6 s) */
        const double size = k.s * (5 + fabs(k.from[0].x) + fabs(k.from[0].y)) + 100;
        ck_assert(a.rms <= 1e-14 * size && a.max <= 1e-14 * size && a.angle_deg == 0);
        for (size_t i = 0; i < n; i++) {
            const dltcal_point3 y = apply_alignment(&a, &k.from[i]);
            ck_assert(dist(&y, &k.to[i]) <= 1e-14 * size);
        }
    }
    /* UTM-sized coordinates (5e6, a spread of 5) hold 1e-16 of 5e6 / 5 */
    fprintf(stderr, "align: similarity, noise-free worst |s / s0 - 1| + |R^T R0 - I| %.2g "
            "(near the origin), %.2g (5e6 away)\n", worst[0], worst[1]);
    ck_assert(worst[0] <= 1e-13 && worst[1] <= 1e-8);
}
END_TEST

/* Sum of w |to - (s R from + t)|^2 for a fit. */
static double cost_of(const sim_case *k, const double *w, double s, double R[3][3],
                      const double t[3])
{
    double c = 0;
    for (size_t i = 0; i < k->n; i++) {
        const dltcal_point3 y = map(s, R, t, &k->from[i]);
        const double d = dist(&y, &k->to[i]);
        c += (w ? w[i] : 1) * d * d;
    }
    return c;
}

/* With noise the fit is the least-squares one: no small change of s, R or
 * t lowers the cost; weights act as repetitions; weight 0 drops a pair. */
START_TEST(test_similarity_noisy)
{
    tu_rng g;
    tu_seed(&g, 12);
    static sim_case k;
    static double w[MAXN];
    const double c[3] = {10, -20, 30};
    for (int draw = 0; draw < 20; draw++) {
        make_sim(&g, 40, c, &k);
        add_noise3(&g, 0.01 * k.s, k.n, k.to);
        for (size_t i = 0; i < k.n; i++)
            w[i] = tu_uniform(&g, 0.2, 3);
        dltcal_alignment a;
        ck_assert_int_eq(dltcal_align_similarity(k.n, k.from, k.to, w, &a), DLTCAL_OK);
        const double best = cost_of(&k, w, a.s, a.R, a.t);
        for (int m = 0; m < 7; m++)
            for (int sign = -1; sign <= 1; sign += 2) {
                double R[3][3], t[3] = {a.t[0], a.t[1], a.t[2]}, s = a.s;
                memcpy(R, a.R, sizeof R);
                const double h = 1e-4;
                if (m < 3) {
                    double d[3] = {0, 0, 0}, D[3][3], M[3][3];
                    d[m] = sign * h;
                    dltcal_rodrigues_to_matrix(d, D);
                    for (int i = 0; i < 3; i++)
                        for (int j = 0; j < 3; j++)
                            M[i][j] = D[i][0] * R[0][j] + D[i][1] * R[1][j] + D[i][2] * R[2][j];
                    memcpy(R, M, sizeof R);
                } else if (m < 6) {
                    t[m - 3] += sign * h * k.s;
                } else {
                    s *= 1 + sign * h;
                }
                ck_assert(cost_of(&k, w, s, R, t) > best);
            }
        const double sum_w = 40 * 1.6;
        (void)sum_w;
        /* the weighted RMS as documented */
        double sw = 0;
        for (size_t i = 0; i < k.n; i++)
            sw += w[i];
        ck_assert(fabs(a.rms - sqrt(best / sw)) <= 1e-12 * a.rms);
    }
    /* weight 0 drops a gross outlier; weight 2 is the pair twice */
    make_sim(&g, 30, c, &k);
    add_noise3(&g, 0.01 * k.s, k.n, k.to);
    for (size_t i = 0; i < k.n; i++)
        w[i] = 1;
    k.to[5].x += 100 * k.s;
    w[5] = 0;
    w[7] = 2;
    dltcal_alignment a, b;
    ck_assert_int_eq(dltcal_align_similarity(k.n, k.from, k.to, w, &a), DLTCAL_OK);
    ck_assert_uint_eq(a.n, 29);
    ck_assert(a.max_index != 5);
    k.from[5] = k.from[7], k.to[5] = k.to[7];
    w[5] = w[7] = 1;
    ck_assert_int_eq(dltcal_align_similarity(k.n, k.from, k.to, w, &b), DLTCAL_OK);
    ck_assert(fabs(a.s - b.s) <= 1e-12 * a.s && rot_err(a.R, b.R) <= 1e-12);
    ck_assert(fabs(a.rms - b.rms) <= 1e-12 * a.rms);
    /* the largest residual and its pair */
    k.to[11].y += 0.5 * k.s;
    ck_assert_int_eq(dltcal_align_similarity(k.n, k.from, k.to, NULL, &a), DLTCAL_OK);
    ck_assert_uint_eq(a.max_index, 11);
    ck_assert(a.max >= 0.3 * k.s);
}
END_TEST

/* A mirrored set (a y flip) needs a reflection: EMIRRORED, never the
 * reflection; a coplanar mirrored set is a rotation (no way to tell). */
START_TEST(test_similarity_mirrored)
{
    tu_rng g;
    tu_seed(&g, 13);
    static sim_case k;
    const double c[3] = {1, 2, 3};
    for (int draw = 0; draw < 20; draw++) {
        make_sim(&g, 25, c, &k);
        for (size_t i = 0; i < k.n; i++)
            k.to[i].y = -k.to[i].y;
        if (draw % 2)
            add_noise3(&g, 0.01 * k.s, k.n, k.to);
        dltcal_alignment a;
        ck_assert_int_eq(dltcal_align_similarity(k.n, k.from, k.to, NULL, &a), DLTCAL_EMIRRORED);
        ck_assert(fabs(det3(a.R) - 1) <= 1e-12);
    }
    /* on a plane: the reflection through it is a rotation's fit too */
    make_sim(&g, 25, c, &k);
    for (size_t i = 0; i < k.n; i++) {
        k.from[i].z = 3;
        k.to[i] = map(k.s, k.R, k.t, &k.from[i]);
        k.to[i].y = -k.to[i].y;
    }
    dltcal_alignment a;
    ck_assert_int_eq(dltcal_align_similarity(k.n, k.from, k.to, NULL, &a), DLTCAL_OK);
    ck_assert(fabs(det3(a.R) - 1) <= 1e-12 && a.rms <= 1e-9 * k.s);
}
END_TEST

START_TEST(test_similarity_errors)
{
    tu_rng g;
    tu_seed(&g, 14);
    static sim_case k;
    static double w[MAXN];
    const double c[3] = {0, 0, 0};
    make_sim(&g, 20, c, &k);
    dltcal_alignment a;
    ck_assert_int_eq(dltcal_align_similarity(20, NULL, k.to, NULL, &a), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, NULL, NULL, &a), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, k.to, NULL, NULL), DLTCAL_EINVAL);
    for (size_t i = 0; i < 20; i++)
        w[i] = 1;
    w[4] = -1;
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, k.to, w, &a), DLTCAL_EINVAL);
    w[4] = NAN;
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, k.to, w, &a), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_similarity(2, k.from, k.to, NULL, &a), DLTCAL_ETOOFEW);
    for (size_t i = 0; i < 20; i++)
        w[i] = i < 2;
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, k.to, w, &a), DLTCAL_ETOOFEW);
    k.to[3].z = NAN;
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, k.to, w, &a), DLTCAL_ETOOFEW);
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, k.to, NULL, &a), DLTCAL_ENONFINITE);
    /* a NaN in a pair of weight 0 takes no part */
    for (size_t i = 0; i < 20; i++)
        w[i] = i != 3;
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, k.to, w, &a), DLTCAL_OK);
    /* on a line: exactly, and within the residual */
    make_sim(&g, 20, c, &k);
    for (size_t i = 0; i < 20; i++) {
        const double s = tu_uniform(&g, -3, 3);
        k.from[i].x = 1 + s, k.from[i].y = 2 - 2 * s, k.from[i].z = 0.5 * s;
        k.to[i] = map(k.s, k.R, k.t, &k.from[i]);
    }
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, k.to, NULL, &a), DLTCAL_EDEGENERATE);
    for (size_t i = 0; i < 20; i++)
        k.from[i].z += 1e-4 * tu_normal(&g);
    add_noise3(&g, 0.05 * k.s, 20, k.to);
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, k.to, NULL, &a), DLTCAL_EDEGENERATE);
    /* one point for all */
    for (size_t i = 0; i < 20; i++)
        k.from[i] = k.from[0];
    ck_assert_int_eq(dltcal_align_similarity(20, k.from, k.to, NULL, &a), DLTCAL_EDEGENERATE);
}
END_TEST

/* --- axis points ---------------------------------------------------------------- */

/* The old frame's point of new-frame point p under the frame (Q, o):
 * X = Q^T p + o. */
static dltcal_point3 old_of(double Q[3][3], const double o[3], double x, double y, double z)
{
    const double p[3] = {x, y, z};
    dltcal_point3 X;
    X.x = Q[0][0] * p[0] + Q[1][0] * p[1] + Q[2][0] * p[2] + o[0];
    X.y = Q[0][1] * p[0] + Q[1][1] * p[1] + Q[2][1] * p[2] + o[1];
    X.z = Q[0][2] * p[0] + Q[1][2] * p[1] + Q[2][2] * p[2] + o[2];
    return X;
}

START_TEST(test_axes)
{
    tu_rng g;
    tu_seed(&g, 21);
    dltcal_alignment a;
    for (int draw = 0; draw < 50; draw++) {
        double Q[3][3], o[3];
        tu_random_rotation(&g, Q);
        for (int k = 0; k < 3; k++)
            o[k] = tu_uniform(&g, -10, 10);
        dltcal_point3 p[4];
        p[0] = old_of(Q, o, 0, 0, 0);
        p[1] = old_of(Q, o, tu_uniform(&g, 0.5, 3), 0, 0);
        /* +y side, not at right angles to x: y is taken perpendicular */
        p[2] = old_of(Q, o, tu_uniform(&g, -1, 1), tu_uniform(&g, 0.5, 3), 0);
        p[3] = old_of(Q, o, 0, 0, tu_uniform(&g, 0.5, 3));
        ck_assert_int_eq(dltcal_align_axes(4, p, &a), DLTCAL_OK);
        ck_assert(rot_err(a.R, Q) <= 1e-12 && a.s == 1);
        for (int k = 0; k < 4; k++) {
            const dltcal_point3 q = apply_alignment(&a, &p[k]);
            const double off[4][3] = {{0, 0, 0}, {0, 1, 1}, {0, 0, 1}, {1, 1, 0}};
            /* the origin at 0, +x on the x axis, +y in the x-y plane, +z on z */
            ck_assert(fabs(q.x * off[k][0]) + fabs(q.y * off[k][1]) + fabs(q.z * off[k][2]) <=
                      1e-12 * 20);
        }
        ck_assert(a.angle_deg >= 0 && a.angle_deg < 90);
        ck_assert_int_eq(dltcal_align_axes(3, p, &a), DLTCAL_OK);
        ck_assert(rot_err(a.R, Q) <= 1e-12);
        /* +z on the wrong side: mirrored */
        p[3] = old_of(Q, o, 0.1, 0.2, -1);
        ck_assert_int_eq(dltcal_align_axes(4, p, &a), DLTCAL_EMIRRORED);
        p[3] = old_of(Q, o, 0.1, 0.2, 0);
        ck_assert_int_eq(dltcal_align_axes(4, p, &a), DLTCAL_EDEGENERATE);
    }
    /* the departure from right angles */
    double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const double zero[3] = {0, 0, 0};
    dltcal_point3 p[4] = {old_of(I, zero, 0, 0, 0), old_of(I, zero, 2, 0, 0),
                          old_of(I, zero, 1, 1, 0), old_of(I, zero, 0, 0, 1)};
    ck_assert_int_eq(dltcal_align_axes(4, p, &a), DLTCAL_OK);
    ck_assert(fabs(a.angle_deg - 45) <= 1e-12);
    p[3] = old_of(I, zero, 1, 0, 1);
    p[2] = old_of(I, zero, 0, 1, 0);
    ck_assert_int_eq(dltcal_align_axes(4, p, &a), DLTCAL_OK);
    ck_assert(fabs(a.angle_deg - 45) <= 1e-12);
    /* 1 point: the origin alone; 2: x, the old y kept as near as it can be */
    p[0] = old_of(I, zero, 5, -6, 7);
    ck_assert_int_eq(dltcal_align_axes(1, p, &a), DLTCAL_OK);
    ck_assert(rot_err(a.R, I) == 0 && a.t[0] == -5 && a.t[1] == 6 && a.t[2] == -7);
    p[1] = old_of(I, zero, 6, -6, 8); /* x along (1, 0, 1) */
    ck_assert_int_eq(dltcal_align_axes(2, p, &a), DLTCAL_OK);
    ck_assert(fabs(a.R[0][0] - sqrt(0.5)) <= 1e-15 && fabs(a.R[0][2] - sqrt(0.5)) <= 1e-15);
    ck_assert(fabs(a.R[1][1] - 1) <= 1e-15); /* y untouched: it is already square to x */
    ck_assert(fabs(det3(a.R) - 1) <= 1e-15);
    p[1] = old_of(I, zero, 5, -4, 7); /* x along the old y: the old z is kept */
    ck_assert_int_eq(dltcal_align_axes(2, p, &a), DLTCAL_OK);
    ck_assert(fabs(a.R[0][1] - 1) <= 1e-15 && fabs(a.R[2][2] - 1) <= 1e-15);
    ck_assert(fabs(det3(a.R) - 1) <= 1e-15);
    /* errors */
    ck_assert_int_eq(dltcal_align_axes(0, p, &a), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_axes(5, p, &a), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_axes(2, NULL, &a), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_axes(2, p, NULL), DLTCAL_EINVAL);
    p[1] = p[0];
    ck_assert_int_eq(dltcal_align_axes(2, p, &a), DLTCAL_EDEGENERATE);
    p[1] = old_of(I, zero, 6, -6, 7);
    p[2] = old_of(I, zero, 9, -6, 7); /* on the x axis */
    ck_assert_int_eq(dltcal_align_axes(3, p, &a), DLTCAL_EDEGENERATE);
    p[2].y = INFINITY;
    ck_assert_int_eq(dltcal_align_axes(3, p, &a), DLTCAL_ENONFINITE);
}
END_TEST

/* --- a plane ---------------------------------------------------------------------- */

START_TEST(test_plane)
{
    tu_rng g;
    tu_seed(&g, 31);
    static dltcal_point3 pts[MAXN];
    dltcal_alignment a;
    for (int draw = 0; draw < 40; draw++) {
        double Q[3][3], o[3];
        tu_random_rotation(&g, Q);
        for (int k = 0; k < 3; k++)
            o[k] = tu_uniform(&g, -10, 10);
        const size_t n = draw % 2 ? 3 : 200;
        const double noise = n == 3 || draw % 4 < 2 ? 0 : 0.002;
        for (size_t i = 0; i < n; i++)
            pts[i] = old_of(Q, o, tu_uniform(&g, -2, 2), tu_uniform(&g, -2, 2),
                            noise * tu_normal(&g));
        /* cameras above the floor (new z > 0), one of them below */
        dltcal_point3 C[4];
        for (int k = 0; k < 4; k++)
            C[k] = old_of(Q, o, tu_uniform(&g, -3, 3), tu_uniform(&g, -3, 3),
                          k == 3 ? -1 : tu_uniform(&g, 1, 3));
        ck_assert_int_eq(dltcal_align_plane(n, pts, 4, C, &a), DLTCAL_OK);
        ck_assert(fabs(det3(a.R) - 1) <= 1e-12 && orth_err(a.R) <= 1e-12);
        /* z is Q's z (the floor's normal, towards the cameras) */
        const double cz = a.R[2][0] * Q[2][0] + a.R[2][1] * Q[2][1] + a.R[2][2] * Q[2][2];
        ck_assert(cz >= 1 - (noise ? 1e-4 : 1e-12));
        double sq = 0, mx = 0;
        for (size_t i = 0; i < n; i++) {
            const dltcal_point3 q = apply_alignment(&a, &pts[i]);
            sq += q.z * q.z;
            mx = fabs(q.z) > mx ? fabs(q.z) : mx;
        }
        ck_assert(fabs(a.rms - sqrt(sq / (double)n)) <= 1e-12 + 1e-9 * a.rms);
        ck_assert(fabs(a.max - mx) <= 1e-12 + 1e-9 * mx);
        ck_assert(noise ? a.rms >= 0.5 * noise && a.rms <= 1.5 * noise : a.rms <= 1e-12);
        for (int k = 0; k < 3; k++) {
            const dltcal_point3 q = apply_alignment(&a, &C[k]);
            ck_assert(q.z > 0);
        }
        /* the majority below: z turns */
        dltcal_point3 D[3] = {old_of(Q, o, 0, 0, -2), old_of(Q, o, 1, 0, -1),
                              old_of(Q, o, 0, 1, 5)};
        ck_assert_int_eq(dltcal_align_plane(n, pts, 3, D, &a), DLTCAL_OK);
        ck_assert(a.R[2][0] * Q[2][0] + a.R[2][1] * Q[2][1] + a.R[2][2] * Q[2][2] <= -0.99);
        /* a tie: the signed distances decide */
        ck_assert_int_eq(dltcal_align_plane(n, pts, 2, D + 1, &a), DLTCAL_OK);
        ck_assert(a.R[2][0] * Q[2][0] + a.R[2][1] * Q[2][1] + a.R[2][2] * Q[2][2] >= 0.99);
    }
    /* the old x laid into the plane; the origin at the centroid */
    const double zero[3] = {0, 0, 0};
    double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (size_t i = 0; i < 4; i++)
        pts[i] = old_of(I, zero, i % 2 ? 1 : -1, i / 2 ? 1 : -1, 2 + 0.5 * (i % 2 ? 1 : -1));
    const dltcal_point3 C = {0, 0, 10};
    ck_assert_int_eq(dltcal_align_plane(4, pts, 1, &C, &a), DLTCAL_OK);
    ck_assert(fabs(a.R[0][0] - 2 / sqrt(5)) <= 1e-15 && fabs(a.R[0][2] - 1 / sqrt(5)) <= 1e-15);
    ck_assert(fabs(a.R[1][1] - 1) <= 1e-15);
    /* the plane z = 2 + x / 2 through (0, 0, 2): t = -R (0, 0, 2) */
    ck_assert(fabs(a.t[0] + 2 / sqrt(5)) + fabs(a.t[1]) + fabs(a.t[2] + 4 / sqrt(5)) <= 1e-14);
    /* errors */
    ck_assert_int_eq(dltcal_align_plane(4, pts, 0, &C, &a), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_plane(4, NULL, 1, &C, &a), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_plane(4, pts, 1, NULL, &a), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_plane(4, pts, 1, &C, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_plane(2, pts, 1, &C, &a), DLTCAL_ETOOFEW);
    const dltcal_point3 in_plane[2] = {{0, 0, 2}, {0, 0, 2}};
    ck_assert_int_eq(dltcal_align_plane(4, pts, 2, in_plane, &a), DLTCAL_EDEGENERATE);
    const dltcal_point3 bad = {0, NAN, 1};
    ck_assert_int_eq(dltcal_align_plane(4, pts, 1, &bad, &a), DLTCAL_ENONFINITE);
    for (size_t i = 0; i < 10; i++)
        pts[i] = old_of(I, zero, 0.3 * (double)i, 0.1 * (double)i, -0.2 * (double)i);
    ck_assert_int_eq(dltcal_align_plane(10, pts, 1, &C, &a), DLTCAL_EDEGENERATE);
    pts[3].z = -INFINITY;
    ck_assert_int_eq(dltcal_align_plane(10, pts, 1, &C, &a), DLTCAL_ENONFINITE);
}
END_TEST

/* --- gravity ------------------------------------------------------------------------ */

/* A throw in the frame (Q, o): g = -9.81 along Q's z, at 100 frames per
 * second from frame f0, every position noisy by sigma (m). */
static void make_throw(tu_rng *g, double Q[3][3], size_t n, double sigma, double *time,
                       dltcal_point3 *track)
{
    const double o[3] = {tu_uniform(g, -1, 1), tu_uniform(g, -1, 1), tu_uniform(g, -1, 1)};
    const double v[3] = {tu_uniform(g, -2, 2), tu_uniform(g, -2, 2), tu_uniform(g, 0, 3)};
    const double f0 = tu_uniform(g, 0, 1000);
    for (size_t i = 0; i < n; i++) {
        const double t = (f0 + (double)i) / 100, s = t - f0 / 100;
        track[i] = old_of(Q, o, v[0] * s + sigma * tu_normal(g), v[1] * s + sigma * tu_normal(g),
                          v[2] * s - 9.81 * s * s / 2 + sigma * tu_normal(g));
        time[i] = t;
    }
}

START_TEST(test_gravity)
{
    tu_rng g;
    tu_seed(&g, 41);
    static dltcal_point3 track[MAXN];
    static double time[MAXN], gs[400], sgs[400];
    dltcal_alignment a;
    double Q[3][3], gm, sg;
    for (int draw = 0; draw < 20; draw++) {
        tu_random_rotation(&g, Q);
        make_throw(&g, Q, 40, 0, time, track);
        ck_assert_int_eq(dltcal_align_gravity(40, time, track, &a, &gm, &sg), DLTCAL_OK);
        ck_assert(fabs(gm - 9.81) <= 1e-9 && a.rms <= 1e-12);
        /* z up: Q's z */
        const double cz = a.R[2][0] * Q[2][0] + a.R[2][1] * Q[2][1] + a.R[2][2] * Q[2][2];
        ck_assert(cz >= 1 - 1e-12 && fabs(det3(a.R) - 1) <= 1e-12);
        ck_assert(a.t[0] == 0 && a.t[1] == 0 && a.t[2] == 0 && a.s == 1);
    }
    /* with 2 mm of noise over 0.3 s: |g| within its sigma, honestly */
    double mean = 0, var = 0, msig = 0;
    for (int draw = 0; draw < 400; draw++) {
        tu_random_rotation(&g, Q);
        make_throw(&g, Q, 30, 0.002, time, track);
        /* frames where the ball was not seen */
        track[4].x = NAN, track[17].z = NAN;
        ck_assert_int_eq(dltcal_align_gravity(30, time, track, &a, &gs[draw], &sgs[draw]),
                         DLTCAL_OK);
        ck_assert_uint_eq(a.n, 28);
        ck_assert(a.rms >= 0.002 && a.rms <= 0.005);
        mean += gs[draw] / 400;
        msig += sgs[draw] / 400;
    }
    for (int draw = 0; draw < 400; draw++)
        var += (gs[draw] - mean) * (gs[draw] - mean) / 399;
    fprintf(stderr, "align: gravity from 28 noisy positions: |g| %.3f (sd %.3f, sigma %.3f)\n",
            mean, sqrt(var), msig);
    ck_assert(fabs(mean - 9.81) <= 3 * sqrt(var / 400));
    ck_assert(fabs(sqrt(var) / msig - 1) <= 0.15);
    /* not accelerating: a constant velocity, exact and noisy */
    for (size_t i = 0; i < 30; i++) {
        track[i].x = 1 + 0.5 * time[i], track[i].y = 2 - time[i], track[i].z = 3 + 0.1 * time[i];
    }
    ck_assert_int_eq(dltcal_align_gravity(30, time, track, &a, &gm, NULL), DLTCAL_EDEGENERATE);
    for (size_t i = 0; i < 30; i++)
        track[i].z += 0.002 * tu_normal(&g);
    ck_assert_int_eq(dltcal_align_gravity(30, time, track, &a, NULL, NULL), DLTCAL_EDEGENERATE);
    /* too short: 3 positions, or 5 at 3 distinct times */
    make_throw(&g, Q, 30, 0, time, track);
    ck_assert_int_eq(dltcal_align_gravity(3, time, track, &a, NULL, NULL), DLTCAL_ETOOFEW);
    time[3] = time[1], time[4] = time[2]; /* seen again at those times */
    track[3] = track[1], track[4] = track[2];
    ck_assert_int_eq(dltcal_align_gravity(5, time, track, &a, NULL, NULL), DLTCAL_ETOOFEW);
    ck_assert_int_eq(dltcal_align_gravity(6, time, track, &a, NULL, NULL), DLTCAL_OK);
    for (size_t i = 0; i < 27; i++)
        track[i].y = NAN;
    ck_assert_int_eq(dltcal_align_gravity(30, time, track, &a, NULL, NULL), DLTCAL_ETOOFEW);
    /* errors */
    make_throw(&g, Q, 30, 0, time, track);
    ck_assert_int_eq(dltcal_align_gravity(30, NULL, track, &a, NULL, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_gravity(30, time, NULL, &a, NULL, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_align_gravity(30, time, track, NULL, NULL, NULL), DLTCAL_EINVAL);
    track[8].y = INFINITY;
    ck_assert_int_eq(dltcal_align_gravity(30, time, track, &a, NULL, NULL), DLTCAL_ENONFINITE);
    track[8].y = 0;
    time[9] = NAN;
    ck_assert_int_eq(dltcal_align_gravity(30, time, track, &a, NULL, NULL), DLTCAL_ENONFINITE);
    /* frames 1e-300 s apart (--fps 1e300): T^2 underflowed to 0 and g was
     * divided by it (UBSan: float-divide-by-zero) */
    make_throw(&g, Q, 30, 0, time, track);
    for (size_t i = 0; i < 30; i++)
        time[i] = 1e-300 * (double)i;
    ck_assert_int_eq(dltcal_align_gravity(30, time, track, &a, NULL, NULL), DLTCAL_EINVAL);
    for (size_t i = 0; i < 30; i++)
        time[i] = 1e-150 * (double)i; /* T^2 about 2e-298: still a parabola */
    ck_assert_int_ne(dltcal_align_gravity(30, time, track, &a, NULL, NULL), DLTCAL_EINVAL);
}
END_TEST

/* --- the wand ------------------------------------------------------------------------- */

#define NCAM 4
#define NWAND 300

typedef struct {
    dltcal_rig rig;
    dltcal_rig_camera_state cams[DLTCAL_RIG_MAX_CAMERAS + 1];
    dltcal_rig_body bodies[NWAND + 5];
    dltcal_rig_obs obs[(NWAND + 5) * 2 * NCAM];
    unsigned char outlier[(NWAND + 5) * 2 * NCAM];
    dltcal_rig_camera tcams[DLTCAL_RIG_MAX_CAMERAS + 1];
    double lengths[NWAND + 5];
} wand_rig;

/* A camera at C looking at the origin. */
static void look_at(const double C[3], dltcal_pose *p)
{
    double z[3] = {-C[0], -C[1], -C[2]}, n = sqrt(C[0] * C[0] + C[1] * C[1] + C[2] * C[2]);
    for (int k = 0; k < 3; k++)
        z[k] /= n;
    const double up[3] = {0.1, 0.2, 1};
    double x[3] = {up[1] * z[2] - up[2] * z[1], up[2] * z[0] - up[0] * z[2],
                   up[0] * z[1] - up[1] * z[0]};
    n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (int k = 0; k < 3; k++)
        p->R[0][k] = x[k] / n, p->R[2][k] = z[k];
    p->R[1][0] = z[1] * p->R[0][2] - z[2] * p->R[0][1];
    p->R[1][1] = z[2] * p->R[0][0] - z[0] * p->R[0][2];
    p->R[1][2] = z[0] * p->R[0][1] - z[1] * p->R[0][0];
    for (int r = 0; r < 3; r++)
        p->t[r] = -(p->R[r][0] * C[0] + p->R[r][1] * C[1] + p->R[r][2] * C[2]);
}

/* NCAM OPENCV5 cameras around a 2 m volume; nwand instants of a wand of
 * length L, each end seen by every camera (noise_px of pixel noise). */
static void make_wand_rig(tu_rng *g, size_t nwand, double L, double noise_px, wand_rig *w)
{
    memset(w, 0, sizeof *w);
    w->rig.ncams = NCAM;
    w->rig.cams = w->cams;
    w->rig.bodies = w->bodies;
    w->rig.obs = w->obs;
    w->rig.wand_length = L;
    for (int k = 0; k < NCAM; k++) {
        dltcal_lens *lens = &w->cams[k].lens;
        lens->lensmodel = DLTCAL_LENS_OPENCV5;
        lens->p[DLTCAL_PARAM_FX] = tu_uniform(g, 900, 1400);
        lens->p[DLTCAL_PARAM_FY] = lens->p[DLTCAL_PARAM_FX] * tu_uniform(g, 0.98, 1.02);
        lens->p[DLTCAL_PARAM_CX] = 640, lens->p[DLTCAL_PARAM_CY] = 480;
        lens->p[DLTCAL_PARAM_K1] = tu_uniform(g, -0.2, 0.05);
        lens->p[DLTCAL_PARAM_K2] = tu_uniform(g, -0.02, 0.05);
        const double a = 2 * 3.14159265358979 * k / NCAM;
        const double C[3] = {4 * cos(a), 4 * sin(a), tu_uniform(g, 1, 2.5)};
        look_at(C, &w->cams[k].pose);
    }
    size_t o = 0;
    for (size_t b = 0; b < nwand; b++) {
        double c[3], d[3], n = 0;
        for (int k = 0; k < 3; k++) {
            c[k] = tu_uniform(g, -0.8, 0.8);
            d[k] = tu_normal(g);
            n += d[k] * d[k];
        }
        dltcal_rig_body *body = &w->bodies[b];
        body->kind = DLTCAL_RIG_WAND;
        body->first = o;
        for (int end = 0; end < 2; end++) {
            const double h = (end ? 0.5 : -0.5) * L / sqrt(n);
            const dltcal_point3 X = {c[0] + h * d[0], c[1] + h * d[1], c[2] + h * d[2]};
            for (unsigned k = 0; k < NCAM; k++) {
                dltcal_point2 q;
                ck_assert_int_eq(
                    dltcal_project_world_lens(&w->cams[k].lens, &w->cams[k].pose, 1, &X, &q),
                    DLTCAL_OK);
                w->obs[o].camera = k;
                w->obs[o].mark = (unsigned)end;
                w->obs[o].q.u = q.u + noise_px * tu_normal(g);
                w->obs[o].q.v = q.v + noise_px * tu_normal(g);
                o++;
            }
        }
        body->n = o - body->first;
    }
    w->rig.nbodies = nwand;
    w->rig.nobs = o;
}

START_TEST(test_wand_exact)
{
    tu_rng g;
    tu_seed(&g, 51);
    static wand_rig w;
    make_wand_rig(&g, NWAND, 0.75, 0, &w);
    dltcal_rig_wand_stats s;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_OK);
    ck_assert_uint_eq(s.n, NWAND);
    ck_assert_uint_eq(s.n_failed, 0);
    ck_assert(fabs(s.mean - 0.75) <= 1e-10 && fabs(s.median - 0.75) <= 1e-10);
    ck_assert(s.sd <= 1e-10 && s.score_pct <= 1e-8 && fabs(s.scale - 1) <= 1e-10);
    ck_assert(s.min <= s.median && s.median <= s.max && s.max - s.min <= 1e-10);
    for (size_t b = 0; b < NWAND; b++)
        ck_assert(fabs(w.lengths[b] - 0.75) <= 1e-10);
    /* the cameras written are the rig's, as lens cameras */
    for (int k = 0; k < NCAM; k++) {
        ck_assert(w.tcams[k].has_lens);
        ck_assert(memcmp(&w.tcams[k].lens, &w.cams[k].lens, sizeof w.tcams[k].lens) == 0);
        ck_assert(memcmp(&w.tcams[k].pose, &w.cams[k].pose, sizeof w.tcams[k].pose) == 0);
    }
    /* the bodies' own x are never read: poison them */
    for (size_t b = 0; b < NWAND; b++)
        for (int k = 0; k < 6; k++)
            w.bodies[b].x[k] = NAN;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_OK);
    ck_assert(fabs(s.median - 0.75) <= 1e-10);
}
END_TEST

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* With noise: each length is dltcal_triangulate's; the statistics are the
 * lengths'; a rig at twice the scale gets scale 1/2; a runaway instant
 * moves the mean, not the median. */
START_TEST(test_wand_noisy)
{
    tu_rng g;
    tu_seed(&g, 52);
    static wand_rig w;
    static double sorted[NWAND + 5];
    make_wand_rig(&g, NWAND, 0.75, 0.3, &w);
    dltcal_rig_wand_stats s;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_OK);
    double sum = 0;
    for (size_t b = 0; b < NWAND; b++) {
        dltcal_point2 e[2][NCAM];
        for (size_t i = w.bodies[b].first; i < w.bodies[b].first + w.bodies[b].n; i++)
            e[w.obs[i].mark][w.obs[i].camera] = w.obs[i].q;
        dltcal_point3 X0, X1;
        ck_assert_int_eq(dltcal_triangulate(NCAM, w.tcams, e[0], NULL, &X0, NULL, NULL), 0);
        ck_assert_int_eq(dltcal_triangulate(NCAM, w.tcams, e[1], NULL, &X1, NULL, NULL), 0);
        ck_assert(w.lengths[b] == dist(&X0, &X1));
        sorted[b] = w.lengths[b];
        sum += w.lengths[b];
    }
    qsort(sorted, NWAND, sizeof *sorted, cmp_double);
    ck_assert(s.median == 0.5 * sorted[NWAND / 2 - 1] + 0.5 * sorted[NWAND / 2]);
    ck_assert(fabs(s.mean - sum / NWAND) <= 1e-15);
    double ss = 0;
    for (size_t b = 0; b < NWAND; b++)
        ss += (w.lengths[b] - s.mean) * (w.lengths[b] - s.mean);
    ck_assert(fabs(s.sd - sqrt(ss / (NWAND - 1))) <= 1e-15);
    ck_assert(fabs(s.score_pct - 100 * s.sd / s.mean) <= 1e-12);
    ck_assert(s.min == sorted[0] && s.max == sorted[NWAND - 1]);
    ck_assert(s.sd > 0 && s.score_pct < 1);
    ck_assert(fabs(s.scale - 0.75 / s.median) <= 1e-15);
    /* twice the scale: the rig's translations doubled */
    for (int k = 0; k < NCAM; k++)
        for (int r = 0; r < 3; r++)
            w.cams[k].pose.t[r] *= 2;
    dltcal_rig_wand_stats s2;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s2), DLTCAL_OK);
    ck_assert(fabs(s2.scale - 0.5 * s.scale) <= 1e-9);
    for (int k = 0; k < NCAM; k++)
        for (int r = 0; r < 3; r++)
            w.cams[k].pose.t[r] /= 2;
    /* a runaway: one instant's end 1 matched to a point 0.4 m away in
     * every camera */
    const size_t b = 17, first = w.bodies[b].first;
    {
        dltcal_point2 e1[NCAM];
        for (size_t i = first; i < first + w.bodies[b].n; i++)
            if (w.obs[i].mark == 1)
                e1[w.obs[i].camera] = w.obs[i].q;
        dltcal_point3 X;
        ck_assert_int_eq(dltcal_triangulate(NCAM, w.tcams, e1, NULL, &X, NULL, NULL), 0);
        X.x += 0.3, X.y -= 0.2, X.z += 0.17;
        for (size_t i = first; i < first + w.bodies[b].n; i++)
            if (w.obs[i].mark == 1)
                ck_assert_int_eq(dltcal_project_world_lens(&w.cams[w.obs[i].camera].lens,
                                                           &w.cams[w.obs[i].camera].pose, 1,
                                                           &X, &w.obs[i].q),
                                 DLTCAL_OK);
    }
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s2), DLTCAL_OK);
    fprintf(stderr, "align: a runaway wand instant (%.3f) moves the mean by %.2g, the median "
            "by %.2g (sd %.2g)\n", w.lengths[b], s2.mean - s.mean, s2.median - s.median, s.sd);
    ck_assert(fabs(s2.median - s.median) <= 0.05 * s.sd);
    ck_assert(fabs(s2.mean - s.mean) >= 5 * fabs(s2.median - s.median));
    ck_assert(fabs(s2.mean - s.mean) >= s.sd);
    /* observations flagged as outliers are left out: end 1 of the instant
     * in all cameras but one, which then cannot triangulate it */
    w.rig.outlier = w.outlier;
    for (size_t i = first; i < first + w.bodies[b].n; i++)
        w.outlier[i] = w.obs[i].mark == 1 && w.obs[i].camera != 2;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s2), DLTCAL_OK);
    ck_assert(isnan(w.lengths[b]) && s2.n == NWAND - 1 && s2.n_failed == 1);
    /* flagged in one camera: the other three measure it */
    for (size_t i = first; i < first + w.bodies[b].n; i++)
        w.outlier[i] = w.obs[i].mark == 1 && w.obs[i].camera == 2;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s2), DLTCAL_OK);
    ck_assert(s2.n == NWAND && fabs(w.lengths[b] - 0.75) >= 0.2);
}
END_TEST

START_TEST(test_wand_errors)
{
    tu_rng g;
    tu_seed(&g, 53);
    static wand_rig w;
    make_wand_rig(&g, 3, 0.5, 0, &w);
    dltcal_rig_wand_stats s;
    /* a point body and a board: NaN lengths, no part */
    w.bodies[3].kind = DLTCAL_RIG_POINT;
    w.bodies[3].first = 0, w.bodies[3].n = 1;
    w.rig.nbodies = 4;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_OK);
    ck_assert(isnan(w.lengths[3]) && s.n == 3);
    /* an end seen by one camera only: that instant fails, the others count */
    const size_t f1 = w.bodies[1].first;
    for (size_t i = f1 + 1; i < f1 + NCAM; i++)
        w.obs[i].q.u = NAN;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_OK);
    ck_assert(s.n == 2 && s.n_failed == 1 && isnan(w.lengths[1]));
    /* no instant left: ETOOFEW */
    w.rig.nbodies = 2;
    w.bodies[0].n = NCAM + 1;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s),
                     DLTCAL_ETOOFEW);
    make_wand_rig(&g, 3, 0.5, 0, &w);
    ck_assert_int_eq(dltcal_rig_wand_lengths(NULL, w.tcams, NULL, w.lengths, &s), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, NULL, NULL, w.lengths, &s), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, NULL, &s), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, NULL),
                     DLTCAL_EINVAL);
    w.rig.ncams = 0;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_EINVAL);
    w.rig.ncams = DLTCAL_RIG_MAX_CAMERAS + 1;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_EINVAL);
    w.rig.ncams = NCAM;
    w.obs[2].camera = NCAM;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_EINVAL);
    w.obs[2].camera = 2;
    w.obs[2].mark = 2;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_EINVAL);
    w.obs[2].mark = 0;
    w.obs[2].camera = 1; /* camera 1 sees end 0 twice */
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_EINVAL);
    w.obs[2].camera = 2;
    w.bodies[2].n = 3 * 2 * NCAM; /* beyond obs */
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s), DLTCAL_EINVAL);
    w.bodies[2].n = 2 * NCAM;
    const dltcal_triangulate_options bad = {0, -1, 0, 0};
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, &bad, w.lengths, &s), DLTCAL_EINVAL);
    w.cams[1].pose.t[0] = NAN;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s),
                     DLTCAL_ENONFINITE);
    w.cams[1].pose.t[0] = 0;
    w.obs[5].q.v = INFINITY;
    ck_assert_int_eq(dltcal_rig_wand_lengths(&w.rig, w.tcams, NULL, w.lengths, &s),
                     DLTCAL_ENONFINITE);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("align");
    TCase *tc = tcase_create("align");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_similarity_exact);
    tcase_add_test(tc, test_similarity_noisy);
    tcase_add_test(tc, test_similarity_mirrored);
    tcase_add_test(tc, test_similarity_errors);
    tcase_add_test(tc, test_axes);
    tcase_add_test(tc, test_plane);
    tcase_add_test(tc, test_gravity);
    tcase_add_test(tc, test_wand_exact);
    tcase_add_test(tc, test_wand_noisy);
    tcase_add_test(tc, test_wand_errors);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
