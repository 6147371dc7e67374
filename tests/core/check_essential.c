/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_essential.c: the geometry of a rig's start (src/core/rig_geometry.h):
 * the undistortion, the essential matrix and the relative pose, the
 * calibrated resection, the order statistics without storage. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dltcal.h"
#include "dltcal_workflow.h"
#include "lens.h"
#include "rig_geometry.h"
#include "testutil.h"

#define MAXN 400
#define F_PX 1000.0 /* the focal length the pixel noise is for */

/* A rotation by the angle |r| (radians) about r. */
static void rotation(const double r[3], double R[3][3])
{
    dltcal_rodrigues_to_matrix(r, R);
}

static void random_small_rotation(tu_rng *g, double max_rad, double R[3][3])
{
    double r[3], n = 0;
    for (int k = 0; k < 3; k++) {
        r[k] = tu_normal(g);
        n += r[k] * r[k];
    }
    const double a = tu_uniform(g, 0, max_rad) / sqrt(n);
    for (int k = 0; k < 3; k++)
        r[k] *= a;
    rotation(r, R);
}

/* |R_a^T R_b - I| (Frobenius), and the angle between unit vectors. */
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

static double dir_err(const double a[3], const double b[3])
{
    const double na = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double nb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    double d = 0;
    for (int k = 0; k < 3; k++)
        d += (a[k] / na - b[k] / nb) * (a[k] / na - b[k] / nb);
    return sqrt(d);
}

/* x = R X + t. */
static void apply(double R[3][3], const double t[3], const double X[3], double x[3])
{
    for (int r = 0; r < 3; r++)
        x[r] = R[r][0] * X[0] + R[r][1] * X[1] + R[r][2] * X[2] + t[r];
}

/* A two-view scene: camera 1 at the origin, camera 2 at pose (R, t) with
 * |t| = 1, n points in front of both, at depths 3 to 6 baselines, in a
 * box (relief 0: a plane z = 4.5 in camera 1); their rays, with noise_px
 * of pixel noise at F_PX. */
typedef struct {
    size_t n;
    double R[3][3], t[3];
    double X[MAXN][3];
    dltcal_point2 x1[MAXN], x2[MAXN];
} scene2;

static void make_scene(tu_rng *g, size_t n, double relief, double noise_px, scene2 *s)
{
    s->n = n;
    random_small_rotation(g, 0.5, s->R);
    /* a baseline mostly sideways, as rigs have them */
    double C2[3] = {tu_uniform(g, -1, 1), tu_uniform(g, -0.3, 0.3), tu_uniform(g, -0.3, 0.3)};
    const double nc = sqrt(C2[0] * C2[0] + C2[1] * C2[1] + C2[2] * C2[2]);
    for (int k = 0; k < 3; k++)
        C2[k] /= nc;
    for (int r = 0; r < 3; r++)
        s->t[r] = -(s->R[r][0] * C2[0] + s->R[r][1] * C2[1] + s->R[r][2] * C2[2]);
    for (size_t i = 0; i < n; i++) {
        double *X = s->X[i], x[3];
        for (;;) {
            X[2] = 4.5 + relief * tu_uniform(g, -1.5, 1.5);
            X[0] = X[2] * tu_uniform(g, -0.4, 0.4);
            X[1] = X[2] * tu_uniform(g, -0.3, 0.3);
            apply(s->R, s->t, X, x);
            if (x[2] > 0.5 && fabs(x[0] / x[2]) < 0.6 && fabs(x[1] / x[2]) < 0.45)
                break;
        }
        s->x1[i].u = X[0] / X[2] + noise_px / F_PX * tu_normal(g);
        s->x1[i].v = X[1] / X[2] + noise_px / F_PX * tu_normal(g);
        s->x2[i].u = x[0] / x[2] + noise_px / F_PX * tu_normal(g);
        s->x2[i].v = x[1] / x[2] + noise_px / F_PX * tu_normal(g);
    }
}

/* --- undistortion ---------------------------------------------------------- */

static void lens_of(dltcal_lens *L, dltcal_lensmodel m, const double *p, int np, double skew)
{
    memset(L, 0, sizeof *L);
    L->lensmodel = m;
    for (int i = 0; i < np; i++)
        L->p[i] = p[i];
    L->p[DLTCAL_PARAM_SKEW] = skew;
}

/* The pixel of the ray (x, y, 1) through L, skew included. */
static dltcal_point2 pixel_of(const dltcal_lens *L, double x, double y)
{
    double q[2];
    dltcal__lens_point(dltcal_lensmodel_nparams(L->lensmodel), L->p, x, y, 1, q, NULL, NULL);
    const double s = L->p[DLTCAL_PARAM_SKEW] / L->p[DLTCAL_PARAM_FY];
    const dltcal_point2 p = {q[0] + s * (q[1] - L->p[DLTCAL_PARAM_CY]), q[1]};
    return p;
}

START_TEST(test_undistort_round_trip)
{
    static const double p8[12] = {1000, 990, 640, 480, -0.1, 0.03, 0.001, 0.0005,
                                  -0.01, 0.002, 0.001, -0.001};
    static const double p5[9] = {1200, 1190, 640, 470, -0.25, 0.08, 0.001, -0.0007, -0.01};
    static const double p4[4] = {900, 905, 650, 470};
    dltcal_lens L[4];
    lens_of(&L[0], DLTCAL_LENS_OPENCV8, p8, 12, 0);
    lens_of(&L[1], DLTCAL_LENS_OPENCV5, p5, 9, 3.5);
    lens_of(&L[2], DLTCAL_LENS_OPENCV4, p5, 8, 0);
    lens_of(&L[3], DLTCAL_LENS_PINHOLE, p4, 4, -2);
    tu_rng g;
    tu_seed(&g, 101);
    double worst = 0;
    for (int m = 0; m < 4; m++)
        for (int i = 0; i < 500; i++) {
            const double x = tu_uniform(&g, -0.55, 0.55), y = tu_uniform(&g, -0.4, 0.4);
            const dltcal_point2 q = pixel_of(&L[m], x, y);
            dltcal_point2 r;
            ck_assert_int_eq(dltcal__undistort(&L[m], &q, &r), DLTCAL_OK);
            const double e = fabs(r.u - x) + fabs(r.v - y);
            worst = e > worst ? e : worst;
        }
    ck_assert(worst <= 1e-13);
}
END_TEST

START_TEST(test_undistort_failures)
{
    static const double p5[9] = {1000, 1000, 640, 480, -0.5, 0, 0, 0, 0};
    dltcal_lens L;
    lens_of(&L, DLTCAL_LENS_OPENCV5, p5, 9, 0);
    dltcal_point2 q = {NAN, 100}, x;
    ck_assert_int_eq(dltcal__undistort(&L, &q, &x), DLTCAL_ENONFINITE);
    q.u = INFINITY;
    ck_assert_int_eq(dltcal__undistort(&L, &q, &x), DLTCAL_ENONFINITE);
    /* k1 = -0.5: r (1 - 0.5 r^2) peaks at r = 0.816 (0.544 there): a pixel
     * beyond that radius has no preimage. */
    q.u = 640 + 1000 * 0.7;
    q.v = 480;
    ck_assert_int_eq(dltcal__undistort(&L, &q, &x), DLTCAL_ENONFINITE);
    ck_assert(isfinite(x.u) || isnan(x.u)); /* written */
    /* Newton settles on a preimage past the fold (a strong OPENCV8 lens, a
     * pixel far out, found by search): converged, but no inverse */
    static const double p8[12] = {1000, 1000, 640, 480, -1.07146, 0.724212, 0.0488642,
                                  -0.0266429, -0.0537712, 0.321376, -0.0206097, 0.00419501};
    dltcal_lens L8;
    lens_of(&L8, DLTCAL_LENS_OPENCV8, p8, 12, 0);
    const dltcal_point2 far = {862.193413, -494.275819};
    ck_assert_int_eq(dltcal__undistort(&L8, &far, &x), DLTCAL_ENONFINITE);
    const dltcal_point2 back = pixel_of(&L8, x.u, x.v);
    ck_assert(fabs(back.u - far.u) + fabs(back.v - far.v) <= 1e-9); /* it is a preimage */
    /* inside the fold it inverts */
    q.u = 640 + 1000 * 0.5;
    ck_assert_int_eq(dltcal__undistort(&L, &q, &x), DLTCAL_OK);
    ck_assert(fabs(x.u * (1 - 0.5 * x.u * x.u) - 0.5) <= 1e-14);
}
END_TEST

/* --- the essential matrix and the relative pose ---------------------------- */

START_TEST(test_exact_pose)
{
    tu_rng g;
    tu_seed(&g, 202);
    static scene2 s;
    double worst_R = 0, worst_t = 0, worst_e = 0;
    const size_t sizes[] = {8, 9, 12, 30, 100, 400};
    for (int draw = 0; draw < 60; draw++) {
        make_scene(&g, sizes[draw % 6], 1, 0, &s);
        dltcal_pose pose;
        dltcal__two_view info;
        ck_assert_int_eq(dltcal__relative_pose(s.n, s.x1, s.x2, &pose, &info), DLTCAL_OK);
        ck_assert_uint_eq(info.n, s.n);
        ck_assert_uint_eq(info.n_front, s.n);
        ck_assert(info.median_angle_deg > 1 && info.median_angle_deg < 30);
        ck_assert(info.planarity > 1e-3);
        const double eR = rot_err(pose.R, s.R), et = dir_err(pose.t, s.t);
        worst_R = eR > worst_R ? eR : worst_R;
        worst_t = et > worst_t ? et : worst_t;
        ck_assert(fabs(pose.t[0] * pose.t[0] + pose.t[1] * pose.t[1] +
                       pose.t[2] * pose.t[2] - 1) <= 1e-14);
        /* E: x2^T E x1 = 0, singular values 1, 1, 0 */
        double E[3][3];
        ck_assert_int_eq(dltcal__essential(s.n, s.x1, s.x2, E, NULL), DLTCAL_OK);
        for (size_t i = 0; i < s.n; i++) {
            const double a[3] = {s.x1[i].u, s.x1[i].v, 1}, b[3] = {s.x2[i].u, s.x2[i].v, 1};
            double r = 0;
            for (int p = 0; p < 3; p++)
                for (int q = 0; q < 3; q++)
                    r += b[p] * E[p][q] * a[q];
            worst_e = fabs(r) > worst_e ? fabs(r) : worst_e;
        }
        double EEt[3][3], tr = 0, tr2 = 0;
        for (int p = 0; p < 3; p++)
            for (int q = 0; q < 3; q++) {
                EEt[p][q] = 0;
                for (int k = 0; k < 3; k++)
                    EEt[p][q] += E[p][k] * E[q][k];
            }
        for (int p = 0; p < 3; p++) {
            tr += EEt[p][p];
            for (int q = 0; q < 3; q++)
                tr2 += EEt[p][q] * EEt[q][p];
        }
        /* singular values (1, 1, 0): trace(E E^T) = 2, trace((E E^T)^2) = 2 */
        ck_assert(fabs(tr - 2) <= 1e-13 && fabs(tr2 - 2) <= 1e-13);
    }
    ck_assert(worst_R <= 1e-12);
    ck_assert(worst_t <= 1e-12);
    fprintf(stderr, "essential: noise-free worst |R^T R - I| %.3g, t %.3g, x2^T E x1 %.3g\n",
            worst_R, worst_t, worst_e);
    ck_assert(worst_e <= 3e-13);
}
END_TEST

/* With 0.5 px of noise the right decomposition is chosen in every draw,
 * and the errors are those of the noise: over these scenes a two-view
 * bundle adjustment (the gold standard) has a median |R^T R' - I| of
 * 0.0021, the linear method 0.0034, OpenCV's five-point RANSAC 0.016 and
 * LMedS 0.0069 (measured with scipy and cv2 on scenes drawn alike;
 * check_essential's reference test holds them on stored draws). */
START_TEST(test_noisy_pose)
{
    tu_rng g;
    tu_seed(&g, 303);
    static scene2 s;
    double sum_R = 0, sum_t = 0;
    for (int draw = 0; draw < 100; draw++) {
        make_scene(&g, 100, 1, 0.5, &s);
        dltcal_pose pose;
        dltcal__two_view info;
        ck_assert_int_eq(dltcal__relative_pose(s.n, s.x1, s.x2, &pose, &info), DLTCAL_OK);
        ck_assert(info.n_front >= 95);
        const double eR = rot_err(pose.R, s.R), et = dir_err(pose.t, s.t);
        ck_assert(eR <= 0.08 && et <= 0.15);
        sum_R += eR;
        sum_t += et;
    }
    ck_assert(sum_R / 100 <= 0.008);
    ck_assert(sum_t / 100 <= 0.015);
}
END_TEST

START_TEST(test_deterministic)
{
    tu_rng g;
    tu_seed(&g, 404);
    static scene2 s;
    make_scene(&g, 200, 1, 0.5, &s);
    dltcal_pose a, b;
    dltcal__two_view ia, ib;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    ck_assert_int_eq(dltcal__relative_pose(s.n, s.x1, s.x2, &a, &ia), DLTCAL_OK);
    ck_assert_int_eq(dltcal__relative_pose(s.n, s.x1, s.x2, &b, &ib), DLTCAL_OK);
    ck_assert(memcmp(&a, &b, sizeof a) == 0);
    ck_assert(memcmp(&ia, &ib, sizeof ia) == 0);
}
END_TEST

/* A planar scene and a pure rotation make the homography fit: ECOPLANAR,
 * exact and with noise, whatever n; a scene with relief passes from
 * n = 20 on with noise (with fewer it may be named ECOPLANAR or
 * EDEGENERATE: the noise level cannot be told from 1 to 11 spare rows),
 * at any n without. */
START_TEST(test_planar)
{
    tu_rng g;
    tu_seed(&g, 505);
    static scene2 s;
    const size_t sizes[] = {9, 12, 20, 50, 200};
    int planar = 0, relief = 0, relief_small = 0;
    double worst_planarity = 0, least_relief = 1;
    for (int draw = 0; draw < 400; draw++) {
        const size_t n = sizes[draw % 5];
        const double noise = (draw / 5) % 2 ? 0.5 : 0;
        dltcal__two_view info;
        dltcal_pose pose;
        make_scene(&g, n, 0, noise, &s); /* the plane z = 4.5 */
        planar += dltcal__relative_pose(n, s.x1, s.x2, &pose, &info) == DLTCAL_ECOPLANAR;
        worst_planarity = info.planarity > worst_planarity ? info.planarity : worst_planarity;
        make_scene(&g, n, 1, noise, &s);
        const int st = dltcal__relative_pose(n, s.x1, s.x2, &pose, &info);
        if (n >= 20)
            least_relief = info.planarity < least_relief ? info.planarity : least_relief;
        if (noise == 0 || n >= 20)
            relief += st == DLTCAL_OK;
        else
            relief_small += st == DLTCAL_OK || st == DLTCAL_ECOPLANAR ||
                            st == DLTCAL_EDEGENERATE;
        if (st == DLTCAL_OK)
            ck_assert(rot_err(pose.R, s.R) <= 0.1);
    }
    ck_assert_int_eq(planar, 400);
    ck_assert_int_eq(relief, 320);
    ck_assert_int_eq(relief_small, 80);
    ck_assert(worst_planarity <= 5e-3);
    ck_assert(least_relief >= 5 * worst_planarity);
    /* a pure rotation: every ray pair is related by R alone */
    make_scene(&g, 50, 1, 0, &s);
    for (size_t i = 0; i < s.n; i++) {
        double x[3];
        const double X[3] = {s.x1[i].u, s.x1[i].v, 1}, zero[3] = {0, 0, 0};
        apply(s.R, zero, X, x);
        s.x2[i].u = x[0] / x[2];
        s.x2[i].v = x[1] / x[2];
    }
    dltcal__two_view info;
    double E[3][3];
    ck_assert_int_eq(dltcal__essential(s.n, s.x1, s.x2, E, &info), DLTCAL_ECOPLANAR);
    ck_assert(info.planarity <= 1e-12);
    /* 8 correspondences show no noise level: only an exact plane is seen */
    make_scene(&g, 8, 0, 0, &s);
    ck_assert_int_eq(dltcal__essential(8, s.x1, s.x2, E, &info), DLTCAL_ECOPLANAR);
    ck_assert(info.singular[8] <= 1e-14);
}
END_TEST

START_TEST(test_errors)
{
    tu_rng g;
    tu_seed(&g, 606);
    static scene2 s;
    make_scene(&g, 40, 1, 0, &s);
    double E[3][3];
    dltcal_pose pose;
    dltcal__two_view info;
    ck_assert_int_eq(dltcal__essential(7, s.x1, s.x2, E, &info), DLTCAL_ETOOFEW);
    ck_assert_int_eq(dltcal__relative_pose(7, s.x1, s.x2, &pose, NULL), DLTCAL_ETOOFEW);
    ck_assert_int_eq(dltcal__essential(40, NULL, s.x2, E, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal__essential(40, s.x1, s.x2, NULL, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal__relative_pose(40, s.x1, s.x2, NULL, NULL), DLTCAL_EINVAL);
    const dltcal_point2 keep = s.x2[17];
    s.x2[17].v = NAN;
    ck_assert_int_eq(dltcal__relative_pose(40, s.x1, s.x2, &pose, &info), DLTCAL_ENONFINITE);
    s.x2[17].v = INFINITY;
    ck_assert_int_eq(dltcal__essential(40, s.x1, s.x2, E, &info), DLTCAL_ENONFINITE);
    s.x2[17] = keep;
    s.x1[3].u = -INFINITY;
    ck_assert_int_eq(dltcal__essential(40, s.x1, s.x2, E, &info), DLTCAL_ENONFINITE);
    /* every ray of a view the same */
    for (size_t i = 0; i < 40; i++)
        s.x1[i] = s.x1[0];
    ck_assert_int_eq(dltcal__essential(40, s.x1, s.x2, E, &info), DLTCAL_EDEGENERATE);
}
END_TEST

/* Half the points in front of both cameras, the others behind both: no
 * decomposition puts most of them in front. */
START_TEST(test_mirrored)
{
    tu_rng g;
    tu_seed(&g, 707);
    static scene2 s;
    make_scene(&g, 60, 1, 0, &s);
    for (size_t i = 0; i < s.n; i += 2) {
        double *X = s.X[i], x[3];
        const double Y[3] = {-X[0] * 20, -X[1] * 20, -X[2] * 20};
        apply(s.R, s.t, Y, x);
        ck_assert(x[2] < 0);
        s.x1[i].u = Y[0] / Y[2];
        s.x1[i].v = Y[1] / Y[2];
        s.x2[i].u = x[0] / x[2];
        s.x2[i].v = x[1] / x[2];
    }
    dltcal_pose pose;
    dltcal__two_view info;
    ck_assert_int_eq(dltcal__relative_pose(s.n, s.x1, s.x2, &pose, &info), DLTCAL_EMIRRORED);
    ck_assert(2 * info.n_front <= s.n);
    ck_assert(info.n_front >= 25);
}
END_TEST

/* --- the calibrated resection ---------------------------------------------- */

/* n points in front of a camera at a random pose; their rays. planar: on a
 * plane (tilted, not through the camera). */
typedef struct {
    size_t n;
    dltcal_pose pose;
    dltcal_point3 X[MAXN];
    dltcal_point2 x[MAXN];
} view1;

/* The world point whose camera-frame point is c: X = R^T (c - t). */
static dltcal_point3 world_of(dltcal_pose *p, const double c[3])
{
    double X[3];
    for (int k = 0; k < 3; k++)
        X[k] = p->R[0][k] * (c[0] - p->t[0]) + p->R[1][k] * (c[1] - p->t[1]) +
               p->R[2][k] * (c[2] - p->t[2]);
    const dltcal_point3 w = {X[0], X[1], X[2]};
    return w;
}

/* Point i moved through the camera centre to behind it: the same ray. */
static void put_behind(view1 *v, size_t i)
{
    double c[3], X[3] = {v->X[i].x, v->X[i].y, v->X[i].z};
    apply(v->pose.R, v->pose.t, X, c);
    for (int k = 0; k < 3; k++)
        c[k] = -c[k];
    v->X[i] = world_of(&v->pose, c);
}

static void make_view(tu_rng *g, size_t n, int planar, double noise_px, view1 *v)
{
    v->n = n;
    tu_random_rotation(g, v->pose.R);
    double d[3]; /* the camera's centre */
    for (int k = 0; k < 3; k++)
        d[k] = tu_uniform(g, -20, 20);
    for (int r = 0; r < 3; r++)
        v->pose.t[r] = -(v->pose.R[r][0] * d[0] + v->pose.R[r][1] * d[1] +
                         v->pose.R[r][2] * d[2]);
    /* camera-frame points, then to the world: X = R^T (x - t) */
    const double depth = tu_uniform(g, 2, 10);
    double a[3] = {tu_uniform(g, -0.3, 0.3), tu_uniform(g, -0.3, 0.3), 1};
    for (size_t i = 0; i < n; i++) {
        double x[3];
        x[0] = tu_uniform(g, -0.5, 0.5);
        x[1] = tu_uniform(g, -0.4, 0.4);
        /* depth along the ray: on the plane a . (x z) = depth, or anywhere */
        const double z = planar ? depth / (a[0] * x[0] + a[1] * x[1] + 1)
                                : depth * tu_uniform(g, 0.6, 1.6);
        const double c[3] = {x[0] * z, x[1] * z, z};
        v->X[i] = world_of(&v->pose, c);
        v->x[i].u = x[0] + noise_px / F_PX * tu_normal(g);
        v->x[i].v = x[1] + noise_px / F_PX * tu_normal(g);
    }
}

static double pose_err(dltcal_pose *a, dltcal_pose *b, double *et)
{
    double d = 0, n = 0;
    for (int k = 0; k < 3; k++) {
        d += (a->t[k] - b->t[k]) * (a->t[k] - b->t[k]);
        n += b->t[k] * b->t[k];
    }
    *et = sqrt(d / n);
    return rot_err(a->R, b->R);
}

START_TEST(test_resect_exact)
{
    tu_rng g;
    tu_seed(&g, 808);
    static view1 v;
    double worst_R = 0, worst_t = 0;
    const size_t sizes[] = {6, 7, 10, 50, 400};
    for (int draw = 0; draw < 100; draw++) {
        const int planar = draw % 2;
        const size_t n = planar ? (draw % 4 == 1 ? 4 : 30) : sizes[(draw / 2) % 5];
        make_view(&g, n, planar, 0, &v);
        dltcal_pose p;
        ck_assert_int_eq(dltcal__resect(n, v.X, v.x, &p), DLTCAL_OK);
        double et;
        const double eR = pose_err(&p, &v.pose, &et);
        worst_R = eR > worst_R ? eR : worst_R;
        worst_t = et > worst_t ? et : worst_t;
    }
    fprintf(stderr, "essential: resection, noise-free worst |R^T R - I| %.3g, |t - t0| / |t0| "
            "%.3g\n", worst_R, worst_t);
    ck_assert(worst_R <= 1e-12);
    ck_assert(worst_t <= 1e-12);
}
END_TEST

START_TEST(test_resect_noisy)
{
    tu_rng g;
    tu_seed(&g, 909);
    static view1 v;
    double sum[2] = {0, 0};
    for (int draw = 0; draw < 100; draw++) {
        const int planar = draw % 2;
        make_view(&g, 60, planar, 0.5, &v);
        dltcal_pose p;
        ck_assert_int_eq(dltcal__resect(v.n, v.X, v.x, &p), DLTCAL_OK);
        double et;
        const double eR = pose_err(&p, &v.pose, &et);
        ck_assert(eR <= 0.01 && et <= 0.02);
        sum[planar] += eR;
    }
    ck_assert(sum[0] / 50 <= 2e-3 && sum[1] / 50 <= 2e-3);
}
END_TEST

START_TEST(test_resect_errors)
{
    tu_rng g;
    tu_seed(&g, 1010);
    static view1 v;
    dltcal_pose p;
    make_view(&g, 30, 0, 0, &v);
    ck_assert_int_eq(dltcal__resect(30, NULL, v.x, &p), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal__resect(30, v.X, NULL, &p), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal__resect(30, v.X, v.x, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal__resect(3, v.X, v.x, &p), DLTCAL_ETOOFEW);
    ck_assert_int_eq(dltcal__resect(5, v.X, v.x, &p), DLTCAL_ETOOFEW); /* not flat */
    v.x[4].u = NAN;
    ck_assert_int_eq(dltcal__resect(30, v.X, v.x, &p), DLTCAL_ENONFINITE);
    v.x[4].u = 0;
    v.X[9].z = INFINITY;
    ck_assert_int_eq(dltcal__resect(30, v.X, v.x, &p), DLTCAL_ENONFINITE);
    /* collinear points */
    for (size_t i = 0; i < 30; i++) {
        v.X[i].x = 1 + 0.1 * (double)i, v.X[i].y = 2 - 0.2 * (double)i, v.X[i].z = 3;
        v.x[i].u = 0.01 * (double)i, v.x[i].v = 0.02;
    }
    ck_assert_int_eq(dltcal__resect(30, v.X, v.x, &p), DLTCAL_ECOPLANAR);
    /* every point behind the camera: a mirrored world */
    make_view(&g, 30, 0, 0, &v);
    for (size_t i = 0; i < 30; i++)
        put_behind(&v, i);
    ck_assert_int_eq(dltcal__resect(30, v.X, v.x, &p), DLTCAL_EMIRRORED);
    /* one point behind among 30 is the caller's outlier, not a mirror */
    make_view(&g, 30, 0, 0, &v);
    put_behind(&v, 7);
    ck_assert_int_eq(dltcal__resect(30, v.X, v.x, &p), DLTCAL_OK);
    /* a plane through the camera centre: its rays on a line */
    make_view(&g, 30, 1, 0, &v);
    for (size_t i = 0; i < 30; i++) {
        const double s = tu_uniform(&g, -0.4, 0.4), z = tu_uniform(&g, 2, 6);
        const double c[3] = {s * z, 0.1 * s * z, z};
        v.X[i] = world_of(&v.pose, c);
        v.x[i].u = s, v.x[i].v = 0.1 * s;
    }
    ck_assert_int_eq(dltcal__resect(30, v.X, v.x, &p), DLTCAL_EDEGENERATE);
}
END_TEST

/* --- against the textbook methods, on stored draws ------------------------ */

/* tests/data/essential (make_reference.py): noisy two-view draws with the
 * poses of Hartley and Zisserman's normalized 8-point algorithm (numpy,
 * with cv2.recoverPose), OpenCV's findEssentialMat (RANSAC and LMedS) and
 * a two-view bundle adjustment; one-view draws with OpenCV's EPnP and
 * iterative solvePnP. */
#define REF_PAIRS 2000
#define REF_POSES 40
#define REF_VIEWS 800
#define REF_RESECTS 30

static int cmp_double(const void *a, const void *b);

static double median_of(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Row r's pose at column c: a rotation vector, then t. */
static void pose_at(const double *row, int c, dltcal_pose *p)
{
    dltcal_rodrigues_to_matrix(row + c, p->R);
    for (int k = 0; k < 3; k++)
        p->t[k] = row[c + 3 + k];
}

START_TEST(test_reference_pose)
{
    static double pairs[REF_PAIRS * 5], poses[REF_POSES * 33];
    static dltcal_point2 x1[MAXN], x2[MAXN];
    const size_t np = tu_read_table(DLTCAL_TESTDATA "/essential/pairs.txt", 5, pairs, REF_PAIRS);
    const size_t nd = tu_read_table(DLTCAL_TESTDATA "/essential/poses.txt", 33, poses, REF_POSES);
    ck_assert_uint_eq(nd, REF_POSES);
    /* errors |R^T R' - I| and |t - t'| against the truth: dltcal, numpy8,
     * cvransac, cvlmeds, gold */
    static double eR[5][REF_POSES], et[5][REF_POSES];
    size_t used = 0, named = 0, row = 0;
    double worst_same = 0, named_err[REF_POSES], least_named = 1;
    for (size_t d = 0; d < nd; d++) {
        const double *ref = &poses[33 * d];
        size_t n = 0;
        for (; row < np && pairs[5 * row] == (double)d; row++, n++) {
            x1[n].u = pairs[5 * row + 1], x1[n].v = pairs[5 * row + 2];
            x2[n].u = pairs[5 * row + 3], x2[n].v = pairs[5 * row + 4];
        }
        ck_assert_uint_eq(n, (size_t)ref[1]);
        dltcal_pose p, truth, other;
        dltcal__two_view info;
        const int st = dltcal__relative_pose(n, x1, x2, &p, &info);
        /* 12 noisy correspondences may be named rather than risked */
        /* 12 noisy correspondences may be named rather than risked: where
         * they barely determine the pose (below: numpy's 8-point errs there) */
        pose_at(ref, 3, &truth);
        if (st != DLTCAL_OK && n == 12 && (st == DLTCAL_ECOPLANAR || st == DLTCAL_EDEGENERATE)) {
            pose_at(ref, 9, &other);
            named_err[named++] = rot_err(other.R, truth.R);
            continue;
        }
        ck_assert_int_eq(st, DLTCAL_OK);
        eR[0][used] = rot_err(p.R, truth.R);
        et[0][used] = dir_err(p.t, truth.t);
        for (int m = 1; m < 5; m++) {
            pose_at(ref, 3 + 6 * m, &other);
            eR[m][used] = rot_err(other.R, truth.R);
            et[m][used] = dir_err(other.t, truth.t);
        }
        /* the same algorithm as numpy8: the same pose to its rounding */
        pose_at(ref, 9, &other);
        const double same = rot_err(p.R, other.R) + dir_err(p.t, other.t);
        worst_same = same > worst_same ? same : worst_same;
        used++;
    }
    ck_assert_uint_eq(row, np);
    ck_assert(used >= 30);
    double mR[5], mt[5];
    for (int m = 0; m < 5; m++) {
        mR[m] = median_of(eR[m], used);
        mt[m] = median_of(et[m], used);
    }
    for (size_t k = 0; k < named; k++)
        least_named = named_err[k] < least_named ? named_err[k] : least_named;
    fprintf(stderr,
            "essential: %zu stored draws: median |R^T R' - I| dltcal %.4f, "
            "numpy 8-point %.4f, OpenCV RANSAC %.4f, LMedS %.4f, bundle adjustment %.4f; "
            "t %.4f %.4f %.4f %.4f %.4f; dltcal - numpy8 <= %.2g; %zu named (numpy8 "
            "errs >= %.3f there)\n",
            used, mR[0], mR[1], mR[2], mR[3], mR[4], mt[0], mt[1], mt[2], mt[3], mt[4],
            worst_same, named, least_named);
    ck_assert(named == 0 || least_named >= 2 * mR[1]);
    ck_assert(worst_same <= 1e-8);
    ck_assert(mR[0] <= mR[2] && mR[0] <= mR[3]);
    ck_assert(mt[0] <= mt[2] && mt[0] <= mt[3]);
    ck_assert(mR[0] <= 3 * mR[4] && mt[0] <= 3 * mt[4]);
}
END_TEST

START_TEST(test_reference_resect)
{
    static double views[REF_VIEWS * 6], ref[REF_RESECTS * 21];
    static dltcal_point3 X[MAXN];
    static dltcal_point2 x[MAXN];
    const size_t nv = tu_read_table(DLTCAL_TESTDATA "/essential/views.txt", 6, views, REF_VIEWS);
    const size_t nd = tu_read_table(DLTCAL_TESTDATA "/essential/resect.txt", 21, ref,
                                    REF_RESECTS);
    ck_assert_uint_eq(nd, REF_RESECTS);
    static double eR[3][REF_RESECTS], et[3][REF_RESECTS];
    size_t row = 0;
    double worst_it = 0; /* dltcal against OpenCV's iterative solvePnP */
    for (size_t d = 0; d < nd; d++) {
        const double *r = &ref[21 * d];
        size_t n = 0;
        for (; row < nv && views[6 * row] == (double)d; row++, n++) {
            X[n].x = views[6 * row + 1], X[n].y = views[6 * row + 2], X[n].z = views[6 * row + 3];
            x[n].u = views[6 * row + 4], x[n].v = views[6 * row + 5];
        }
        ck_assert_uint_eq(n, (size_t)r[1]);
        dltcal_pose p, truth;
        ck_assert_int_eq(dltcal__resect(n, X, x, &p), DLTCAL_OK);
        pose_at(r, 3, &truth);
        eR[0][d] = pose_err(&p, &truth, &et[0][d]);
        for (int m = 1; m < 3; m++) {
            dltcal_pose o;
            pose_at(r, 3 + 6 * m, &o);
            eR[m][d] = pose_err(&o, &truth, &et[m][d]);
        }
        dltcal_pose it;
        pose_at(r, 15, &it);
        double et_it;
        const double d_it = pose_err(&p, &it, &et_it) + et_it;
        worst_it = d_it > worst_it ? d_it : worst_it;
    }
    ck_assert_uint_eq(row, nv);
    double mR[3], mt[3];
    for (int m = 0; m < 3; m++) {
        mR[m] = median_of(eR[m], nd);
        mt[m] = median_of(et[m], nd);
    }
    fprintf(stderr,
            "essential: resection, median |R^T R' - I| dltcal %.4f, EPnP %.4f, iterative "
            "%.4f; |t - t'| / |t| %.4f %.4f %.4f; dltcal - iterative <= %.2g\n",
            mR[0], mR[1], mR[2], mt[0], mt[1], mt[2], worst_it);
    /* both minimize the rays' reprojection error: the same minimum */
    ck_assert(worst_it <= 1e-6);
    ck_assert(mR[0] <= mR[1] && mt[0] <= mt[1]);
}
END_TEST

/* --- order statistics ------------------------------------------------------- */

static double from_array(const void *ctx, size_t i)
{
    return ((const double *)ctx)[i];
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

START_TEST(test_select)
{
    static double v[5000], sorted[5000];
    tu_rng g;
    tu_seed(&g, 1111);
    const size_t sizes[] = {1, 2, 3, 16, 17, 33, 100, 1001, 5000};
    for (int s = 0; s < 9; s++) {
        const size_t n = sizes[s];
        for (int kind = 0; kind < 4; kind++) {
            size_t m = 0;
            for (size_t i = 0; i < n; i++) {
                v[i] = kind == 0   ? tu_uniform(&g, -1, 1)
                       : kind == 1 ? (double)tu_index(&g, 3) /* many equal */
                       : kind == 2 ? exp(30 * tu_normal(&g)) /* wide range */
                                   : (i % 3 ? tu_normal(&g) : NAN);
                if (isfinite(v[i]))
                    sorted[m++] = v[i];
            }
            qsort(sorted, m, sizeof *sorted, cmp_double);
            for (size_t k = 0; k < m; k += 1 + m / 7) {
                double out;
                ck_assert_int_eq(dltcal__kth(n, from_array, v, k, &out), DLTCAL_OK);
                ck_assert(out == sorted[k]);
            }
            double med;
            size_t count;
            if (m == 0) {
                ck_assert_int_eq(dltcal__median(n, from_array, v, &med, &count), DLTCAL_ETOOFEW);
                continue;
            }
            ck_assert_int_eq(dltcal__median(n, from_array, v, &med, &count), DLTCAL_OK);
            ck_assert_uint_eq(count, m);
            const double want = m % 2 ? sorted[m / 2]
                                      : 0.5 * sorted[m / 2 - 1] + 0.5 * sorted[m / 2];
            ck_assert(med == want);
            ck_assert_int_eq(dltcal__kth(n, from_array, v, m, &med), DLTCAL_ETOOFEW);
        }
    }
    /* extremes that would overflow hi - lo */
    const double big[4] = {-1.7e308, 1.7e308, 0, 1e308};
    double out;
    ck_assert_int_eq(dltcal__kth(4, from_array, big, 2, &out), DLTCAL_OK);
    ck_assert(out == 1e308);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("essential");
    TCase *tc = tcase_create("essential");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_undistort_round_trip);
    tcase_add_test(tc, test_undistort_failures);
    tcase_add_test(tc, test_exact_pose);
    tcase_add_test(tc, test_noisy_pose);
    tcase_add_test(tc, test_deterministic);
    tcase_add_test(tc, test_planar);
    tcase_add_test(tc, test_errors);
    tcase_add_test(tc, test_mirrored);
    tcase_add_test(tc, test_resect_exact);
    tcase_add_test(tc, test_resect_noisy);
    tcase_add_test(tc, test_resect_errors);
    tcase_add_test(tc, test_reference_pose);
    tcase_add_test(tc, test_reference_resect);
    tcase_add_test(tc, test_select);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
