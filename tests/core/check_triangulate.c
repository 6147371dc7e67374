/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_triangulate.c: dltcal_triangulate and its batch form put noise-free
 * points back exactly from 2 to 8 cameras (3x4 P or lens cameras), use
 * every camera's two rows, reach the minimum, report the residuals by
 * their definitions and sigmas that match a Monte Carlo spread, and name
 * each failure (unseen, behind, parallel rays). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dltcal.h"
#include "testutil.h"
#include "triangulate.h"

#define MAXC 8

/* A camera at C looking at target (x right, y down in the image). */
static void look_at(const double C[3], const double target[3], double R[3][3],
                    double t[3])
{
    double z[3], x[3], n;
    for (int k = 0; k < 3; k++)
        z[k] = target[k] - C[k];
    n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (int k = 0; k < 3; k++)
        z[k] /= n;
    const double a[3] = {0.3, 0.1, 1};
    x[0] = a[1] * z[2] - a[2] * z[1];
    x[1] = a[2] * z[0] - a[0] * z[2];
    x[2] = a[0] * z[1] - a[1] * z[0];
    n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (int k = 0; k < 3; k++) {
        R[0][k] = x[k] / n;
        R[2][k] = z[k];
    }
    R[1][0] = z[1] * R[0][2] - z[2] * R[0][1];
    R[1][1] = z[2] * R[0][0] - z[0] * R[0][2];
    R[1][2] = z[0] * R[0][1] - z[1] * R[0][0];
    for (int r = 0; r < 3; r++)
        t[r] = -(R[r][0] * C[0] + R[r][1] * C[1] + R[r][2] * C[2]);
}

/* A pinhole camera (with skew) of a rig around the origin, as a P of
 * random scale and sign, and its intrinsics for the reference projection. */
static void rig_P_camera(tu_rng *r, dltcal_rig_camera *c, dltcal_camera *cam)
{
    double C[3] = {tu_uniform(r, -3, 3), tu_uniform(r, -3, 3), tu_uniform(r, 1, 3)};
    const double target[3] = {tu_uniform(r, -0.2, 0.2), tu_uniform(r, -0.2, 0.2), 0};
    cam->fx = tu_uniform(r, 800, 2000);
    cam->fy = cam->fx * tu_uniform(r, 0.95, 1.05);
    cam->skew = cam->fx * tu_uniform(r, -0.01, 0.01);
    cam->cx = tu_uniform(r, 600, 700);
    cam->cy = tu_uniform(r, 450, 520);
    look_at(C, target, cam->R, cam->t);
    memset(c, 0, sizeof *c);
    dltcal_compose(cam, &c->P);
    const double s = tu_uniform(r, 0.01, 100) * (tu_uniform(r, 0, 1) < 0.5 ? -1 : 1);
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 4; k++)
            c->P.m[i][k] *= s;
}

/* A lens camera (OPENCV5, sometimes with skew) of the same kind of rig. */
static void rig_lens_camera(tu_rng *r, dltcal_rig_camera *c)
{
    double C[3] = {tu_uniform(r, -3, 3), tu_uniform(r, -3, 3), tu_uniform(r, 1, 3)};
    const double target[3] = {0, 0, 0};
    memset(c, 0, sizeof *c);
    c->has_lens = 1;
    c->lens.lensmodel = DLTCAL_LENS_OPENCV5;
    double *p = c->lens.p;
    p[DLTCAL_PARAM_FX] = tu_uniform(r, 800, 2000);
    p[DLTCAL_PARAM_FY] = p[DLTCAL_PARAM_FX] * tu_uniform(r, 0.95, 1.05);
    p[DLTCAL_PARAM_CX] = tu_uniform(r, 600, 700);
    p[DLTCAL_PARAM_CY] = tu_uniform(r, 450, 520);
    p[DLTCAL_PARAM_K1] = tu_uniform(r, -0.3, 0.1);
    p[DLTCAL_PARAM_K2] = tu_uniform(r, -0.05, 0.1);
    p[DLTCAL_PARAM_P1] = tu_uniform(r, -0.002, 0.002);
    p[DLTCAL_PARAM_P2] = tu_uniform(r, -0.002, 0.002);
    p[DLTCAL_PARAM_K3] = tu_uniform(r, -0.01, 0.01);
    p[DLTCAL_PARAM_SKEW] = tu_uniform(r, 0, 1) < 0.5 ? 0 : tu_uniform(r, -5, 5);
    look_at(C, target, c->pose.R, c->pose.t);
}

static void pixel_of(const dltcal_rig_camera *c, const dltcal_camera *cam,
                     const dltcal_point3 *X, dltcal_point2 *q)
{
    if (c->has_lens)
        ck_assert_int_eq(dltcal_project_world_lens(&c->lens, &c->pose, 1, X, q),
                         DLTCAL_OK);
    else
        tu_project_mrcal(cam, 1, X, q); /* independent of the library */
}

static double dist(const dltcal_point3 *a, const dltcal_point3 *b)
{
    return sqrt((a->x - b->x) * (a->x - b->x) + (a->y - b->y) * (a->y - b->y) +
                (a->z - b->z) * (a->z - b->z));
}

static dltcal_point3 random_point(tu_rng *r)
{
    return (dltcal_point3){tu_uniform(r, -0.4, 0.4), tu_uniform(r, -0.4, 0.4),
                           tu_uniform(r, -0.4, 0.4)};
}

/* Noise-free rigs of 2 to 8 cameras: the point comes back to 1e-9 of the
 * rig's size, refined and linear. */
static void exact_rigs(int lens, int linear)
{
    tu_rng r;
    tu_seed(&r, 100 + lens * 2 + linear);
    double worst = 0;
    dltcal_triangulate_options opt = {0};
    opt.linear = linear;
    for (int nc = 2; nc <= MAXC; nc++)
        for (int trial = 0; trial < 20; trial++) {
            dltcal_rig_camera cams[MAXC];
            dltcal_camera K[MAXC];
            for (int i = 0; i < nc; i++) {
                if (lens && i % 3 != 2)
                    rig_lens_camera(&r, &cams[i]);
                else
                    rig_P_camera(&r, &cams[i], &K[i]);
            }
            dltcal_point3 X = random_point(&r), got;
            dltcal_point2 q[MAXC];
            for (int i = 0; i < nc; i++)
                pixel_of(&cams[i], &K[i], &X, &q[i]);
            dltcal_triangulation res;
            ck_assert_int_eq(dltcal_triangulate(nc, cams, q, &opt, &got, &res, NULL),
                             DLTCAL_OK);
            ck_assert_int_eq(res.ncams, nc);
            const double e = dist(&X, &got) / 3;
            worst = e > worst ? e : worst;
        }
    printf("triangulate: %s %s cameras, 2..8 per rig: worst error %.2g of the rig size\n",
           linear ? "linear" : "refined", lens ? "lens and P" : "P", worst);
    ck_assert(worst <= 1e-9);
}

START_TEST(test_exact_P) { exact_rigs(0, 0); }
END_TEST
START_TEST(test_exact_lens) { exact_rigs(1, 0); }
END_TEST
START_TEST(test_exact_linear) { exact_rigs(0, 1); exact_rigs(1, 1); }
END_TEST

/* A rig of four cameras seeing one point; q gets its exact pixels. */
static void four_cameras(tu_rng *r, dltcal_rig_camera cams[4], dltcal_point3 *X,
                         dltcal_point2 q[4])
{
    dltcal_camera K[4];
    for (int i = 0; i < 4; i++)
        rig_P_camera(r, &cams[i], &K[i]);
    *X = random_point(r);
    for (int i = 0; i < 4; i++)
        pixel_of(&cams[i], &K[i], X, &q[i]);
}

START_TEST(test_missing)
{
    tu_rng r;
    tu_seed(&r, 7);
    dltcal_rig_camera cams[4];
    dltcal_point3 X, got;
    dltcal_point2 q[4], m[4];
    four_cameras(&r, cams, &X, q);
    for (int gone = 0; gone < 4; gone++) {
        memcpy(m, q, sizeof q);
        m[gone].u = NAN; /* NaN in either coordinate means unseen */
        if (gone % 2)
            m[gone].v = NAN;
        double px[4];
        dltcal_triangulation res;
        ck_assert_int_eq(dltcal_triangulate(4, cams, m, NULL, &got, &res, px), DLTCAL_OK);
        ck_assert_int_eq(res.ncams, 3);
        ck_assert(isnan(px[gone]));
        for (int i = 0; i < 4; i++)
            ck_assert(i == gone || px[i] <= 1e-6);
        ck_assert(dist(&X, &got) <= 1e-9);
    }
    for (int i = 0; i < 4; i++)
        m[i].u = m[i].v = NAN;
    ck_assert_int_eq(dltcal_triangulate(4, cams, m, NULL, &got, NULL, NULL), DLTCAL_EUNSEEN);
    ck_assert(isnan(got.x) && isnan(got.y) && isnan(got.z));
    m[2] = q[2]; /* one camera is not enough */
    ck_assert_int_eq(dltcal_triangulate(4, cams, m, NULL, &got, NULL, NULL), DLTCAL_EUNSEEN);
}
END_TEST

START_TEST(test_behind)
{
    tu_rng r;
    tu_seed(&r, 8);
    dltcal_rig_camera cams[4];
    dltcal_camera K[4];
    for (int i = 0; i < 4; i++)
        rig_P_camera(&r, &cams[i], &K[i]);
    /* Behind camera 2: its centre minus its optical axis. */
    double C[3];
    for (int k = 0; k < 3; k++)
        C[k] = -(K[2].R[0][k] * K[2].t[0] + K[2].R[1][k] * K[2].t[1] +
                 K[2].R[2][k] * K[2].t[2]);
    dltcal_point3 X = {C[0] - 0.5 * K[2].R[2][0], C[1] - 0.5 * K[2].R[2][1],
                       C[2] - 0.5 * K[2].R[2][2]},
                  got;
    dltcal_point2 q[4];
    for (int i = 0; i < 4; i++)
        pixel_of(&cams[i], &K[i], &X, &q[i]);
    dltcal_triangulation res;
    ck_assert_int_eq(dltcal_triangulate(4, cams, q, NULL, &got, &res, NULL), DLTCAL_EBEHIND);
    ck_assert_int_eq(res.behind_camera, 2);
    ck_assert_int_eq(res.n_behind, 1);
    ck_assert(dist(&X, &got) <= 1e-9); /* written, for the caller to see */
}
END_TEST

START_TEST(test_parallel)
{
    dltcal_rig_camera cams[2];
    dltcal_camera K = {1000, 1000, 0, 640, 480, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 5}};
    memset(cams, 0, sizeof cams);
    dltcal_compose(&K, &cams[0].P);
    K.t[0] = -1e-6; /* the second centre a micrometre away: 1e-5 degrees */
    dltcal_compose(&K, &cams[1].P);
    dltcal_point3 X = {0.1, 0.2, 0}, got;
    dltcal_point2 q[2];
    dltcal_project_world(&K, 1, &X, &q[1]);
    K.t[0] = 0;
    dltcal_project_world(&K, 1, &X, &q[0]);
    dltcal_triangulation res;
    ck_assert_int_eq(dltcal_triangulate(2, cams, q, NULL, &got, &res, NULL), DLTCAL_ERAYS);
    /* The same centre twice: nothing to intersect. */
    cams[1] = cams[0];
    ck_assert_int_eq(dltcal_triangulate(2, cams, q, NULL, &got, &res, NULL), DLTCAL_ERAYS);
    ck_assert(isnan(got.x));
}
END_TEST

/* The largest angle between rays, on geometry with a known answer. */
START_TEST(test_ray_angle)
{
    dltcal_rig_camera cams[2];
    memset(cams, 0, sizeof cams);
    double C0[3] = {-1, 0, 0}, C1[3] = {1, 0, 0}, target[3] = {0, 0, 1};
    dltcal_camera K = {1000, 1000, 0, 640, 480, {{0}}, {0}};
    dltcal_point2 q[2];
    dltcal_point3 X = {0, 0, 1}, got;
    look_at(C0, target, K.R, K.t);
    dltcal_compose(&K, &cams[0].P);
    dltcal_project_world(&K, 1, &X, &q[0]);
    look_at(C1, target, K.R, K.t);
    dltcal_compose(&K, &cams[1].P);
    dltcal_project_world(&K, 1, &X, &q[1]);
    dltcal_triangulation res;
    ck_assert_int_eq(dltcal_triangulate(2, cams, q, NULL, &got, &res, NULL), DLTCAL_OK);
    ck_assert(fabs(res.max_ray_angle_deg - 90) <= 1e-9);
    X.z = sqrt(3); /* the rays now meet at 60 degrees */
    look_at(C0, (double[3]){0, 0, sqrt(3)}, K.R, K.t);
    dltcal_compose(&K, &cams[0].P);
    dltcal_project_world(&K, 1, &X, &q[0]);
    look_at(C1, (double[3]){0, 0, sqrt(3)}, K.R, K.t);
    dltcal_compose(&K, &cams[1].P);
    dltcal_project_world(&K, 1, &X, &q[1]);
    ck_assert_int_eq(dltcal_triangulate(2, cams, q, NULL, &got, &res, NULL), DLTCAL_OK);
    ck_assert(fabs(res.max_ray_angle_deg - 60) <= 1e-9);
}
END_TEST

/* Every row counts: with two cameras, moving camera 0's v moves the point
 * (a solver that let camera 1's u row overwrite camera 0's v row, as
 * Argus's uv_to_xyz indexes them, would not see the change). */
START_TEST(test_rows_of_both_cameras)
{
    tu_rng r;
    tu_seed(&r, 9);
    dltcal_rig_camera cams[2];
    dltcal_camera K[2];
    for (int i = 0; i < 2; i++)
        rig_P_camera(&r, &cams[i], &K[i]);
    dltcal_point3 X = random_point(&r), a, b;
    dltcal_point2 q[2];
    for (int i = 0; i < 2; i++)
        pixel_of(&cams[i], &K[i], &X, &q[i]);
    dltcal_triangulate_options lin = {1, 0, 0, 0};
    ck_assert_int_eq(dltcal_triangulate(2, cams, q, &lin, &a, NULL, NULL), DLTCAL_OK);
    ck_assert(dist(&a, &X) <= 1e-9);
    q[0].v += 2;
    ck_assert_int_eq(dltcal_triangulate(2, cams, q, &lin, &b, NULL, NULL), DLTCAL_OK);
    ck_assert(dist(&a, &b) >= 1e-4);
    ck_assert_int_eq(dltcal_triangulate(2, cams, q, NULL, &b, NULL, NULL), DLTCAL_OK);
    ck_assert(dist(&a, &b) >= 1e-4);
}
END_TEST

/* A camera whose principal plane holds the world origin (P34 = 0: the
 * 11-coefficient form cannot hold it) triangulates like any other. */
START_TEST(test_p34_zero)
{
    dltcal_rig_camera cams[2];
    memset(cams, 0, sizeof cams);
    dltcal_camera K = {1200, 1190, 0.5, 640, 480, {{0}}, {0}};
    double C0[3] = {3, 0, 0}, C1[3] = {0, -3, 1};
    look_at(C0, (double[3]){3, 1, 0}, K.R, K.t); /* looks along +y */
    dltcal_compose(&K, &cams[0].P);
    ck_assert(fabs(cams[0].P.m[2][3]) <= 1e-15);
    dltcal_point3 X = {2.9, 2, 0.1}, got;
    dltcal_point2 q[2];
    dltcal_project_world(&K, 1, &X, &q[0]);
    look_at(C1, (double[3]){2.9, 2, 0.1}, K.R, K.t);
    dltcal_compose(&K, &cams[1].P);
    dltcal_project_world(&K, 1, &X, &q[1]);
    ck_assert_int_eq(dltcal_triangulate(2, cams, q, NULL, &got, NULL, NULL), DLTCAL_OK);
    ck_assert(dist(&X, &got) <= 1e-9);
}
END_TEST

/* The gradient of the reprojection error at the refined point, relative:
 * |J^T r| / (|J| |r|), for P cameras (J written out here). */
static double relative_gradient(int nc, const dltcal_rig_camera *cams,
                                const dltcal_point2 *q, const dltcal_point3 *X)
{
    double g[3] = {0, 0, 0}, jj = 0, rr = 0, x[4] = {X->x, X->y, X->z, 1};
    for (int i = 0; i < nc; i++) {
        const double(*m)[4] = cams[i].P.m;
        double h[3];
        for (int k = 0; k < 3; k++)
            h[k] = m[k][0] * x[0] + m[k][1] * x[1] + m[k][2] * x[2] + m[k][3];
        const double res[2] = {h[0] / h[2] - q[i].u, h[1] / h[2] - q[i].v};
        rr += res[0] * res[0] + res[1] * res[1];
        for (int k = 0; k < 3; k++) {
            double ju = (m[0][k] - h[0] / h[2] * m[2][k]) / h[2];
            double jv = (m[1][k] - h[1] / h[2] * m[2][k]) / h[2];
            g[k] += ju * res[0] + jv * res[1];
            jj += ju * ju + jv * jv;
        }
    }
    return sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) / sqrt(jj * rr);
}

START_TEST(test_minimum)
{
    tu_rng r;
    tu_seed(&r, 10);
    double worst = 0;
    for (int trial = 0; trial < 200; trial++) {
        int nc = 2 + trial % 7;
        dltcal_rig_camera cams[MAXC];
        dltcal_camera K[MAXC];
        dltcal_point2 q[MAXC];
        for (int i = 0; i < nc; i++)
            rig_P_camera(&r, &cams[i], &K[i]);
        dltcal_point3 X = random_point(&r), got, lin;
        for (int i = 0; i < nc; i++)
            pixel_of(&cams[i], &K[i], &X, &q[i]);
        tu_add_noise(&r, 1.0, (size_t)nc, q);
        dltcal_triangulation rl, rf;
        dltcal_triangulate_options o = {1, 0, 0, 0};
        ck_assert_int_eq(dltcal_triangulate(nc, cams, q, &o, &lin, &rl, NULL), DLTCAL_OK);
        ck_assert_int_eq(dltcal_triangulate(nc, cams, q, NULL, &got, &rf, NULL), DLTCAL_OK);
        ck_assert(rf.rms_px <= rl.rms_px * (1 + 1e-12));
        double gr = relative_gradient(nc, cams, q, &got);
        worst = gr > worst ? gr : worst;
    }
    printf("triangulate: refined point, worst relative gradient %.2g\n", worst);
    ck_assert(worst <= 1e-9);
}
END_TEST

/* The residuals by their definitions, from the per-camera errors. */
START_TEST(test_residuals)
{
    tu_rng r;
    tu_seed(&r, 11);
    dltcal_rig_camera cams[4];
    dltcal_point3 X, got;
    dltcal_point2 q[4];
    four_cameras(&r, cams, &X, q);
    tu_add_noise(&r, 2.0, 4, q);
    double px[4], sum = 0, mx = 0;
    dltcal_triangulation res;
    ck_assert_int_eq(dltcal_triangulate(4, cams, q, NULL, &got, &res, px), DLTCAL_OK);
    for (int i = 0; i < 4; i++) {
        sum += px[i] * px[i];
        mx = px[i] > mx ? px[i] : mx;
    }
    ck_assert(sum > 0.1);
    ck_assert(fabs(res.rms_px - sqrt(sum / 4)) <= 1e-12 * res.rms_px);
    ck_assert(fabs(res.dltdv_res_px - sqrt(sum / 5)) <= 1e-12 * res.dltdv_res_px);
    ck_assert(fabs(res.max_px - mx) <= 1e-12 * mx);
    ck_assert(res.iterations >= 1);
}
END_TEST

/* The predicted sigmas against the spread of 2000 noisy draws (seeded).
 * The sampled SD's relative standard error is 1/sqrt(2 * 2000) = 1.6 %:
 * a 10 % band is 6 of them. */
START_TEST(test_sigma)
{
    tu_rng r;
    tu_seed(&r, 12);
    dltcal_rig_camera cams[3];
    dltcal_camera K[3];
    for (int i = 0; i < 3; i++)
        rig_P_camera(&r, &cams[i], &K[i]);
    dltcal_point3 X = {0.1, -0.05, 0.2};
    dltcal_point2 q0[3], q[3];
    for (int i = 0; i < 3; i++)
        pixel_of(&cams[i], &K[i], &X, &q0[i]);
    const double noise = 0.5;
    dltcal_triangulate_options opt = {0, noise, 0, 0};
    dltcal_triangulation res;
    dltcal_point3 got;
    ck_assert_int_eq(dltcal_triangulate(3, cams, q0, &opt, &got, &res, NULL), DLTCAL_OK);
    const int N = 2000;
    double s[3] = {0, 0, 0}, ss[3] = {0, 0, 0};
    for (int t = 0; t < N; t++) {
        memcpy(q, q0, sizeof q);
        tu_add_noise(&r, noise, 3, q);
        ck_assert_int_eq(dltcal_triangulate(3, cams, q, NULL, &got, NULL, NULL), DLTCAL_OK);
        double d[3] = {got.x - X.x, got.y - X.y, got.z - X.z};
        for (int k = 0; k < 3; k++) {
            s[k] += d[k];
            ss[k] += d[k] * d[k];
        }
    }
    for (int k = 0; k < 3; k++) {
        double sd = sqrt(ss[k] / N - (s[k] / N) * (s[k] / N));
        printf("triangulate: sigma %c predicted %.4g, sampled %.4g (ratio %.3f)\n",
               "XYZ"[k], res.sigma[k], sd, res.sigma[k] / sd);
        ck_assert(fabs(res.sigma[k] / sd - 1) <= 0.10);
        ck_assert(fabs(res.cov[k][k] - res.sigma[k] * res.sigma[k]) <= 1e-12 * res.cov[k][k]);
    }
}
END_TEST

START_TEST(test_errors)
{
    tu_rng r;
    tu_seed(&r, 13);
    dltcal_rig_camera cams[4];
    dltcal_point3 X, got;
    dltcal_point2 q[4];
    four_cameras(&r, cams, &X, q);
    ck_assert_int_eq(dltcal_triangulate(4, NULL, q, NULL, &got, NULL, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_triangulate(4, cams, NULL, NULL, &got, NULL, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_triangulate(4, cams, q, NULL, NULL, NULL, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_triangulate(0, cams, q, NULL, &got, NULL, NULL), DLTCAL_EINVAL);
    dltcal_triangulate_options bad = {0, -1, 0, 0};
    ck_assert_int_eq(dltcal_triangulate(4, cams, q, &bad, &got, NULL, NULL), DLTCAL_EINVAL);
    bad = (dltcal_triangulate_options){0, 0, 0, -1};
    ck_assert_int_eq(dltcal_triangulate(4, cams, q, &bad, &got, NULL, NULL), DLTCAL_EINVAL);
    dltcal_rig_camera c[4];
    memcpy(c, cams, sizeof c);
    c[1].has_lens = 1; /* a lens camera with fx = fy = 0 */
    ck_assert_int_eq(dltcal_triangulate(4, c, q, NULL, &got, NULL, NULL), DLTCAL_EINVAL);
    c[1].lens.lensmodel = (dltcal_lensmodel)99;
    ck_assert_int_eq(dltcal_triangulate(4, c, q, NULL, &got, NULL, NULL), DLTCAL_EINVAL);
    /* issue 22's rule: what a caller gives is checked for what a camera
     * is (a negative fx mirrors, an R that is not a rotation shears) */
    const dltcal_pose I = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 5}};
    const double Rbad[3][3][3] = {{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}},
                                  {{2, 0, 0}, {0, 2, 0}, {0, 0, 2}},
                                  {{1, 1e-8, 0}, {0, 1, 0}, {0, 0, 1}}};
    c[1].lens = (dltcal_lens){DLTCAL_LENS_PINHOLE, {-1000, 1000, 640, 480}};
    c[1].pose = I;
    ck_assert_int_eq(dltcal_triangulate(4, c, q, NULL, &got, NULL, NULL), DLTCAL_EINVAL);
    c[1].lens.p[0] = 1000;
    for (int k = 0; k < 3; k++) {
        memcpy(c[1].pose.R, Rbad[k], sizeof Rbad[k]);
        ck_assert_int_eq(dltcal_triangulate(4, c, q, NULL, &got, NULL, NULL), DLTCAL_EINVAL);
    }
    c[1].pose = I;
    ck_assert_int_ne(dltcal_triangulate(4, c, q, NULL, &got, NULL, NULL), DLTCAL_EINVAL);
    memcpy(c, cams, sizeof c);
    c[3].P.m[1][2] = INFINITY;
    ck_assert_int_eq(dltcal_triangulate(4, c, q, NULL, &got, NULL, NULL), DLTCAL_ENONFINITE);
    memcpy(c, cams, sizeof c);
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            c[0].P.m[i][k] = 0;
    ck_assert_int_eq(dltcal_triangulate(4, c, q, NULL, &got, NULL, NULL), DLTCAL_ESINGULAR);
    dltcal_point2 m[4];
    memcpy(m, q, sizeof m);
    m[2].v = -INFINITY;
    ck_assert_int_eq(dltcal_triangulate(4, cams, m, NULL, &got, NULL, NULL), DLTCAL_ENONFINITE);
}
END_TEST

/* Issue 22, item 6: finite pixels so far off (1e154 to 1e308) that the
 * squares of their residuals overflow gave DLTCAL_OK with an infinite
 * rms. A residual that is not finite is never ok: DLTCAL_ENONFINITE, from
 * the single call and the batch, refined and linear, for P cameras (the
 * lanes of every camera's frame) and lens cameras, in u or v of any
 * camera; and an ok point's rms is always finite. */
START_TEST(test_absurd_pixels)
{
    static const double far[] = {1e154,  1.2e154, 1.4e154, 2e154, 1e155, 1e180,
                                 1e200,  1e250,   1e300,   1e308, -1e308, -1.4e154};
    tu_rng r;
    tu_seed(&r, 15);
    int refused = 0, ok = 0;
    for (int lens = 0; lens < 2; lens++)
        for (int linear = 0; linear < 2; linear++) {
            dltcal_rig_camera cams[3];
            dltcal_camera K[3];
            for (int i = 0; i < 3; i++) {
                if (lens && i != 1)
                    rig_lens_camera(&r, &cams[i]);
                else
                    rig_P_camera(&r, &cams[i], &K[i]);
            }
            const dltcal_point3 X = random_point(&r);
            dltcal_point2 good[3];
            for (int i = 0; i < 3; i++)
                pixel_of(&cams[i], &K[i], &X, &good[i]);
            dltcal_triangulate_options o = {0};
            o.linear = linear;
            for (size_t f = 0; f < sizeof far / sizeof far[0]; f++)
                for (int k = 0; k < 6; k++) {
                    dltcal_point2 q[3];
                    memcpy(q, good, sizeof q);
                    if (k % 2)
                        q[k / 2].v = far[f];
                    else
                        q[k / 2].u = far[f];
                    dltcal_point3 got, batch[2];
                    dltcal_triangulation res, rb[2];
                    const int st = dltcal_triangulate(3, cams, q, &o, &got, &res, NULL);
                    ck_assert_msg(st != DLTCAL_OK || isfinite(res.rms_px),
                                  "lens %d linear %d pixel %g: ok with rms %g", lens, linear,
                                  far[f], res.rms_px);
                    ck_assert_msg(fabs(far[f]) < 1e180 || st == DLTCAL_ENONFINITE,
                                  "lens %d linear %d pixel %g in camera %d: status %d", lens,
                                  linear, far[f], k / 2, st);
                    dltcal_point2 two[6];
                    memcpy(two, good, sizeof good);
                    memcpy(two + 3, q, sizeof q);
                    size_t failed = 0;
                    ck_assert_int_eq(dltcal_triangulate_batch(3, cams, 2, two, &o, batch, rb,
                                                              &failed),
                                     DLTCAL_OK);
                    ck_assert_int_eq(rb[0].status, DLTCAL_OK);
                    ck_assert_int_eq(rb[1].status, st);
                    ck_assert_int_eq(failed, st != DLTCAL_OK);
                    refused += st == DLTCAL_ENONFINITE;
                    ok += st == DLTCAL_OK;
                }
        }
    printf("triangulate: absurd pixels: %d refused as non-finite, %d ok (finite rms)\n",
           refused, ok);
    ck_assert_int_gt(refused, 100);
}
END_TEST

/* The points every camera sees take the lanes (every camera's frame, the
 * P cameras moved into it); the others the general path. The two agree:
 * on 400 noisy points of rigs of 2 to 8 P cameras, refined and linear,
 * the same status and X within 1e-11 of the rig's size, whichever path
 * (a ninth camera that does not see the point sends it the general
 * way). And every clone of the lanes' pass gives the same bytes. */
START_TEST(test_lanes)
{
    tu_rng r;
    tu_seed(&r, 16);
    double worst = 0;
    int clones = 0;
    for (int trial = 0; trial < 400; trial++) {
        const int nc = 2 + trial % 7, linear = trial % 2;
        dltcal_rig_camera cams[MAXC + 1];
        dltcal_camera K[MAXC + 1];
        dltcal_point2 q[MAXC + 1], many[8 * MAXC];
        for (int i = 0; i <= nc; i++)
            rig_P_camera(&r, &cams[i], &K[i]);
        const dltcal_point3 X = random_point(&r);
        for (int i = 0; i < nc; i++)
            pixel_of(&cams[i], &K[i], &X, &q[i]);
        tu_add_noise(&r, 1.0, (size_t)nc, q);
        q[nc].u = q[nc].v = NAN; /* the extra camera does not see it */
        dltcal_triangulate_options o = {0};
        o.linear = linear;
        dltcal_point3 a, b;
        dltcal_triangulation ra, rb;
        const int sa = dltcal_triangulate(nc, cams, q, &o, &a, &ra, NULL);
        const int sb = dltcal_triangulate(nc + 1, cams, q, &o, &b, &rb, NULL);
        ck_assert_int_eq(sa, sb);
        ck_assert_int_eq(ra.ncams, rb.ncams);
        if (sa == DLTCAL_OK) {
            const double e = dist(&a, &b) / 3;
            worst = e > worst ? e : worst;
            ck_assert(fabs(ra.rms_px - rb.rms_px) <= 1e-9 * (1 + rb.rms_px));
        }
        for (int p = 0; p < 8; p++) {
            const dltcal_point3 Y = random_point(&r);
            for (int i = 0; i < nc; i++)
                pixel_of(&cams[i], &K[i], &Y, &many[p * nc + i]);
        }
        tu_add_noise(&r, 1.0, (size_t)(8 * nc), many);
        const int agree = dltcal__triangulate_clones_agree(nc, cams, 1 + trial % 8, many,
                                                           linear);
        ck_assert_msg(agree >= 0, "rig %d (%d cameras): the lanes' clones differ (%d)", trial,
                      nc, agree);
        clones = agree;
    }
    printf("triangulate: the lanes and the general path within %.2g of the rig's size; "
           "%d clones of the lanes' pass, the same bytes\n", worst, clones);
    ck_assert(worst <= 1e-11);
}
END_TEST

/* The batch tests' scene: BATCH_CAMS P cameras (cams, out) and np points
 * drawn in the cube of half side h, their pixels in q (point-major) with
 * sigma px of noise. */
#define BATCH_CAMS 3
static void batch_scene(tu_rng *r, int np, double h, double sigma,
                        dltcal_rig_camera cams[BATCH_CAMS], dltcal_point2 *q)
{
    dltcal_camera K[BATCH_CAMS];
    for (int i = 0; i < BATCH_CAMS; i++)
        rig_P_camera(r, &cams[i], &K[i]);
    for (int p = 0; p < np; p++) {
        dltcal_point3 w;
        w.x = tu_uniform(r, -h, h);
        w.y = tu_uniform(r, -h, h);
        w.z = tu_uniform(r, -h, h);
        for (int i = 0; i < BATCH_CAMS; i++)
            pixel_of(&cams[i], &K[i], &w, &q[p * BATCH_CAMS + i]);
    }
    tu_add_noise(r, sigma, (size_t)np * BATCH_CAMS, q);
}

/* The batch form is the single form, point by point, bit for bit. */
START_TEST(test_batch)
{
    tu_rng r;
    tu_seed(&r, 14);
    enum { NP = 50, NC = BATCH_CAMS };
    dltcal_rig_camera cams[NC];
    static dltcal_point2 q[NP * NC];
    static dltcal_point3 X[NP];
    static dltcal_triangulation res[NP];
    batch_scene(&r, NP, 0.4, 0.3, cams, q);
    q[7 * NC + 0].u = q[7 * NC + 1].v = NAN; /* point 7: one camera only */
    size_t nfailed = 99;
    ck_assert_int_eq(dltcal_triangulate_batch(NC, cams, NP, q, NULL, X, res, &nfailed),
                     DLTCAL_OK);
    ck_assert_int_eq(nfailed, 1);
    ck_assert_int_eq(res[7].status, DLTCAL_EUNSEEN);
    ck_assert(isnan(X[7].x));
    for (int p = 0; p < NP; p++) {
        dltcal_point3 one;
        dltcal_triangulation r1;
        int st = dltcal_triangulate(NC, cams, &q[p * NC], NULL, &one, &r1, NULL);
        ck_assert_int_eq(st, res[p].status);
        ck_assert(memcmp(&one, &X[p], sizeof one) == 0);
        ck_assert(memcmp(&r1, &res[p], sizeof r1) == 0);
    }
    ck_assert_int_eq(dltcal_triangulate_batch(NC, NULL, NP, q, NULL, X, res, NULL),
                     DLTCAL_EINVAL);
    /* a singular P camera fails the call, as the header says, not each point */
    cams[1].P.m[2][0] = cams[1].P.m[2][1] = cams[1].P.m[2][2] = 0;
    ck_assert_int_eq(dltcal_triangulate_batch(NC, cams, NP, q, NULL, X, res, NULL),
                     DLTCAL_ESINGULAR);
}
END_TEST

/* Without reports (results NULL, the lanes' lean end) the batch gives
 * the bytes of X and the count of failures it gives with them: on points
 * in a 12 m box around a rig of 3 P cameras, many behind one of them,
 * some with a non-finite pixel, refined and linear, at the default least
 * angle between rays and at 20 degrees; each status of the lean end's
 * rules (ok, behind, rays too parallel, not finite) is met. */
START_TEST(test_batch_without_reports)
{
    tu_rng r;
    tu_seed(&r, 17);
    enum { NP = 300, NC = BATCH_CAMS };
    dltcal_rig_camera cams[NC];
    static dltcal_point2 q[NP * NC];
    static dltcal_point3 X[NP], Xr[NP];
    static dltcal_triangulation res[NP];
    batch_scene(&r, NP, 6, 0.5, cams, q);
    for (int p = 0; p < NP; p += 23)
        q[p * NC + p % NC].v = INFINITY;
    int seen[4] = {0};
    for (int linear = 0; linear < 2; linear++)
        for (int wide = 0; wide < 2; wide++) {
            dltcal_triangulate_options o = {0};
            o.linear = linear;
            o.min_ray_angle_deg = wide ? 20 : 0;
            size_t nr = 0, nn = 0;
            ck_assert_int_eq(dltcal_triangulate_batch(NC, cams, NP, q, &o, Xr, res, &nr),
                             DLTCAL_OK);
            ck_assert_int_eq(dltcal_triangulate_batch(NC, cams, NP, q, &o, X, NULL, &nn),
                             DLTCAL_OK);
            ck_assert_uint_eq(nn, nr);
            ck_assert(memcmp(X, Xr, sizeof X) == 0);
            for (int p = 0; p < NP; p++) {
                const int st = res[p].status;
                seen[0] += st == DLTCAL_OK;
                seen[1] += st == DLTCAL_EBEHIND;
                seen[2] += st == DLTCAL_ERAYS;
                seen[3] += st == DLTCAL_ENONFINITE;
            }
        }
    printf("triangulate: the batch without reports, the same bytes: %d ok, %d behind, "
           "%d rays too parallel, %d not finite\n", seen[0], seen[1], seen[2], seen[3]);
    for (int k = 0; k < 4; k++)
        ck_assert_int_gt(seen[k], 0);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("triangulate");
    TCase *tc = tcase_create("triangulate");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_exact_P);
    tcase_add_test(tc, test_exact_lens);
    tcase_add_test(tc, test_exact_linear);
    tcase_add_test(tc, test_missing);
    tcase_add_test(tc, test_behind);
    tcase_add_test(tc, test_parallel);
    tcase_add_test(tc, test_ray_angle);
    tcase_add_test(tc, test_rows_of_both_cameras);
    tcase_add_test(tc, test_p34_zero);
    tcase_add_test(tc, test_minimum);
    tcase_add_test(tc, test_residuals);
    tcase_add_test(tc, test_sigma);
    tcase_add_test(tc, test_errors);
    tcase_add_test(tc, test_absurd_pixels);
    tcase_add_test(tc, test_lanes);
    tcase_add_test(tc, test_batch);
    tcase_add_test(tc, test_batch_without_reports);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
