/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_status.c: every status code of dltcal.h has an input that provokes
 * it, and the report names the point or view at fault. Spans the core. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "dltcal.h"
#include "dlt.h"
#include "testutil.h"

#define N 40

static dltcal_camera cam0;
static dltcal_point3 world[N];
static dltcal_point2 image[N];

/* A plain camera looking at points in camera coordinates x_cam[i]. */
static void setup_camera(void)
{
    tu_rng r;
    tu_seed(&r, 30);
    cam0.fx = 1000;
    cam0.fy = 1010;
    cam0.skew = 0;
    cam0.cx = 640;
    cam0.cy = 480;
    tu_random_rotation(&r, cam0.R);
    cam0.t[0] = 0.3;
    cam0.t[1] = -0.2;
    cam0.t[2] = 1.0;
}

/* world = R^T (x_cam - t), pixels through mrcal. */
static void from_camera_frame(size_t n, const double (*xc)[3])
{
    for (size_t i = 0; i < n; i++) {
        double p[3] = {xc[i][0] - cam0.t[0], xc[i][1] - cam0.t[1],
                       xc[i][2] - cam0.t[2]};
        world[i].x = cam0.R[0][0] * p[0] + cam0.R[1][0] * p[1] + cam0.R[2][0] * p[2];
        world[i].y = cam0.R[0][1] * p[0] + cam0.R[1][1] * p[1] + cam0.R[2][1] * p[2];
        world[i].z = cam0.R[0][2] * p[0] + cam0.R[1][2] * p[1] + cam0.R[2][2] * p[2];
    }
    tu_project_mrcal(&cam0, n, world, image);
}

static void good_scene(uint64_t seed)
{
    tu_rng r;
    tu_seed(&r, seed);
    setup_camera();
    tu_points_in_view(&r, &cam0, 1280, 960, N, world);
    tu_project_mrcal(&cam0, N, world, image);
}

/* Points on the plane n.x = d (camera frame), tilted, seen in the image;
 * thickness: relative spread off the plane. */
static void plane_scene(uint64_t seed, size_t n, double thickness)
{
    static double xc[N][3];
    tu_rng r;
    tu_seed(&r, seed);
    setup_camera();
    const double nrm[3] = {0.3, -0.4, 0.866};
    for (size_t i = 0; i < n; i++) {
        double u = tu_uniform(&r, 0, 1279), v = tu_uniform(&r, 0, 959);
        double ray[3] = {(u - cam0.cx) / cam0.fx, (v - cam0.cy) / cam0.fy, 1};
        double z = 5.0 / (nrm[0] * ray[0] + nrm[1] * ray[1] + nrm[2] * ray[2]);
        z *= 1 + thickness * tu_uniform(&r, -1, 1);
        for (int k = 0; k < 3; k++)
            xc[i][k] = z * ray[k];
    }
    from_camera_frame(n, (const double(*)[3])xc);
}

static int estimate_status(size_t n, dltcal_report *rep)
{
    dltcal_projection P;
    return dltcal_estimate(n, world, image, &P, rep);
}

static int calibrate_status(size_t n)
{
    dltcal_camera c;
    return dltcal_calibrate(n, world, image, NULL, &c, NULL);
}

START_TEST(test_ok_is_zero)
{
    ck_assert_int_eq(DLTCAL_OK, 0);
    good_scene(31);
    ck_assert_int_eq(estimate_status(N, NULL), DLTCAL_OK);
    ck_assert_int_eq(calibrate_status(N), DLTCAL_OK);
}
END_TEST

START_TEST(test_einval)
{
    good_scene(32);
    dltcal_projection P;
    dltcal_camera c;
    ck_assert_int_eq(dltcal_estimate(N, NULL, image, &P, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_estimate(N, world, NULL, &P, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_estimate(N, world, image, NULL, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_decompose(NULL, &c, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_estimate(N, world, image, &P, NULL), DLTCAL_OK);
    ck_assert_int_eq(dltcal_decompose(&P, NULL, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_calibrate(N, NULL, image, NULL, &c, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_calibrate(N, world, NULL, NULL, &c, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_calibrate(N, world, image, NULL, NULL, NULL), DLTCAL_EINVAL);
    dltcal_options bad = {0};
    bad.max_iterations = -1;
    ck_assert_int_eq(dltcal_calibrate(N, world, image, &bad, &c, NULL), DLTCAL_EINVAL);
    /* The void functions ignore NULL instead of crashing. */
    dltcal_compose(NULL, &P);
    dltcal_compose(&c, NULL);
    dltcal_project_world(NULL, N, world, image);
    dltcal_project_world(&cam0, N, NULL, image);
    dltcal_project_world(&cam0, N, world, NULL);
}
END_TEST

START_TEST(test_etoofew)
{
    good_scene(33);
    ck_assert_int_eq(estimate_status(5, NULL), DLTCAL_ETOOFEW);
    ck_assert_int_eq(calibrate_status(5), DLTCAL_ETOOFEW);
    ck_assert_int_eq(estimate_status(0, NULL), DLTCAL_ETOOFEW);
    /* 6 points, two of them the same: 5 distinct. */
    world[4] = world[1];
    image[4] = image[1];
    ck_assert_int_eq(estimate_status(6, NULL), DLTCAL_ETOOFEW);
    ck_assert_int_eq(calibrate_status(6), DLTCAL_ETOOFEW);
    /* A seventh distinct one makes 6. */
    world[4] = world[6];
    image[4] = image[6];
    world[6].x += 0.25;
    tu_project_mrcal(&cam0, 7, world, image);
    ck_assert_int_eq(estimate_status(7, NULL), DLTCAL_OK);
}
END_TEST

/* NaN, +Inf and -Inf in each of the five coordinates. LAPACK was seen to
 * hang on Inf: the alarm (and check's timeout) turns a hang into a failure. */
START_TEST(test_enonfinite)
{
    const double bad[3] = {NAN, INFINITY, -INFINITY};
    alarm(20);
    for (int b = 0; b < 3; b++) {
        for (int coord = 0; coord < 5; coord++) {
            for (int fn = 0; fn < 4; fn++) {
                good_scene(34);
                /* Point 0 too: the provisional frame's origin. */
                const size_t at = fn < 2 ? 7 : 0;
                double *slot[5] = {&world[at].x, &world[at].y, &world[at].z,
                                   &image[at].u, &image[at].v};
                *slot[coord] = bad[b];
                dltcal_report rep;
                int st;
                if (fn % 2 == 0) {
                    st = estimate_status(N, &rep);
                    ck_assert_uint_eq(rep.bad_index, at);
                } else {
                    dltcal_camera c;
                    st = dltcal_calibrate(N, world, image, NULL, &c, &rep);
                    ck_assert_uint_eq(rep.bad_index, at);
                }
                ck_assert_msg(st == DLTCAL_ENONFINITE, "value %d coordinate %d: %s",
                              b, coord, dltcal_strerror(st));
            }
        }
    }
    /* Finite input whose sums overflow. */
    good_scene(34);
    for (int i = 0; i < N; i++)
        world[i].x *= 1e300;
    dltcal_report rep;
    ck_assert_int_eq(estimate_status(N, &rep), DLTCAL_ENONFINITE);
    ck_assert_uint_eq(rep.bad_index, N);
    /* decompose: a non-finite P. */
    dltcal_projection P;
    dltcal_camera c;
    dltcal_compose(&cam0, &P);
    P.m[1][3] = NAN;
    ck_assert_int_eq(dltcal_decompose(&P, &c, NULL), DLTCAL_ENONFINITE);
    P.m[1][3] = -INFINITY;
    ck_assert_int_eq(dltcal_decompose(&P, &c, NULL), DLTCAL_ENONFINITE);
    alarm(0);
}
END_TEST

START_TEST(test_ecoplanar)
{
    dltcal_report rep;
    plane_scene(35, N, 0);
    ck_assert_int_eq(estimate_status(N, &rep), DLTCAL_ECOPLANAR);
    ck_assert_msg(rep.planarity < 1e-12, "planarity %g", rep.planarity);
    ck_assert_int_eq(calibrate_status(N), DLTCAL_ECOPLANAR);
    /* With 0.5 px of noise the plane is still a plane. */
    for (uint64_t seed = 0; seed < 50; seed++) {
        tu_rng r;
        tu_seed(&r, 100 + seed);
        plane_scene(36 + seed, N, 0);
        tu_add_noise(&r, 0.5, N, image);
        ck_assert_int_eq(estimate_status(N, NULL), DLTCAL_ECOPLANAR);
    }
    /* A 1 %-thick slab with 0.5 px noise: coplanar within the noise
     * (DESIGN.md: it would give a perfect residual and fx 20 % off). */
    for (uint64_t seed = 0; seed < 50; seed++) {
        tu_rng r;
        tu_seed(&r, 200 + seed);
        plane_scene(300 + seed, N, 0.01);
        tu_add_noise(&r, 0.5, N, image);
        int st = estimate_status(N, &rep);
        ck_assert_msg(st == DLTCAL_ECOPLANAR, "seed %d: %s (gap %g)", (int)seed,
                      dltcal_strerror(st), rep.gap);
    }
    /* Collinear points. */
    static double xc[N][3];
    for (int i = 0; i < N; i++) {
        double s = 2.0 * i / (N - 1);
        xc[i][0] = -1 + s;
        xc[i][1] = -0.5 + 0.6 * s;
        xc[i][2] = 4 + 0.5 * s;
    }
    setup_camera();
    from_camera_frame(N, (const double(*)[3])xc);
    ck_assert_int_eq(estimate_status(N, NULL), DLTCAL_ECOPLANAR);
    ck_assert_ptr_nonnull(strstr(dltcal_strerror(DLTCAL_ECOPLANAR), "non-planar"));
}
END_TEST

START_TEST(test_edegenerate)
{
    static double xc[N][3];
    dltcal_report rep;
    setup_camera();
    /* A twisted cubic through the camera centre (the camera-frame origin):
     * a linear image of (s, s^2, s^3) shifted to pass through 0 at s = -2. */
    for (int i = 0; i < N; i++) {
        double s = -1 + 2.0 * i / (N - 1);
        double c[3] = {s + 2, s * s - 4, s * s * s + 8};
        xc[i][0] = c[0] - 0.25 * c[2];
        xc[i][1] = c[1] + 0.4 * c[2];
        xc[i][2] = c[2];
    }
    from_camera_frame(N, (const double(*)[3])xc);
    int st = estimate_status(N, &rep);
    ck_assert_msg(st == DLTCAL_EDEGENERATE, "cubic: %s", dltcal_strerror(st));
    ck_assert_msg(rep.singular[10] <= 1e-6 * rep.singular[0], "s11/s1 %g",
                  rep.singular[10] / rep.singular[0]);
    tu_rng r;
    tu_seed(&r, 37);
    tu_add_noise(&r, 0.5, N, image);
    ck_assert_int_eq(estimate_status(N, NULL), DLTCAL_EDEGENERATE);
    ck_assert_int_eq(calibrate_status(N), DLTCAL_EDEGENERATE);

    /* A plane and a line through the camera centre. */
    plane_scene(38, N, 0);
    for (int i = 0; i < N; i++) {
        double p[3] = {world[i].x, world[i].y, world[i].z};
        for (int k = 0; k < 3; k++)
            xc[i][k] = cam0.R[k][0] * p[0] + cam0.R[k][1] * p[1] +
                       cam0.R[k][2] * p[2] + cam0.t[k];
    }
    for (int i = N / 2; i < N; i++) {
        double s = 0.4 + 0.05 * i;
        xc[i][0] = 0.2 * s;
        xc[i][1] = -0.1 * s;
        xc[i][2] = s;
    }
    from_camera_frame(N, (const double(*)[3])xc);
    st = estimate_status(N, &rep);
    ck_assert_msg(st == DLTCAL_EDEGENERATE, "plane+line: %s", dltcal_strerror(st));

    /* Every pixel the same: all points on one ray. */
    good_scene(39);
    for (int i = 0; i < N; i++)
        image[i] = image[0];
    ck_assert_int_eq(estimate_status(N, NULL), DLTCAL_EDEGENERATE);
}
END_TEST

START_TEST(test_esingular)
{
    dltcal_projection P;
    dltcal_camera c;
    setup_camera();
    dltcal_compose(&cam0, &P);
    for (int k = 0; k < 3; k++)
        P.m[2][k] = P.m[0][k] + 2 * P.m[1][k];
    ck_assert_int_eq(dltcal_decompose(&P, &c, NULL), DLTCAL_ESINGULAR);
    memset(&P, 0, sizeof P);
    ck_assert_int_eq(dltcal_decompose(&P, &c, NULL), DLTCAL_ESINGULAR);
    /* An affine camera (third row 0 0 0 1) is not finite either. */
    dltcal_compose(&cam0, &P);
    P.m[2][0] = P.m[2][1] = P.m[2][2] = 0;
    P.m[2][3] = 1;
    ck_assert_int_eq(dltcal_decompose(&P, &c, NULL), DLTCAL_ESINGULAR);
}
END_TEST

START_TEST(test_emirrored)
{
    dltcal_report rep;
    /* A left-handed world: x flipped, pixels kept. */
    good_scene(40);
    for (int i = 0; i < N; i++)
        world[i].x = -world[i].x;
    ck_assert_int_eq(estimate_status(N, &rep), DLTCAL_EMIRRORED);
    ck_assert_uint_eq(rep.n_behind, N);
    ck_assert_int_eq(calibrate_status(N), DLTCAL_EMIRRORED);
    /* A mirrored image. */
    good_scene(41);
    for (int i = 0; i < N; i++)
        image[i].u = 1279 - image[i].u;
    ck_assert_int_eq(estimate_status(N, &rep), DLTCAL_EMIRRORED);
    ck_assert_uint_eq(rep.n_behind, N);
    ck_assert_ptr_nonnull(strstr(dltcal_strerror(DLTCAL_EMIRRORED), "left-handed"));
}
END_TEST

/* DESIGN.md: with 6 points and 0.5 px noise, noise alone can flip det P33;
 * that is an error, never a camera with the scene behind it. With 40
 * points it does not happen. (In this scene, a 2000 px lens looking at
 * points 4 to 6 units deep, about 0.3 % of 6-point draws flip.) */
START_TEST(test_noise_flips_are_errors)
{
    tu_rng r;
    tu_seed(&r, 42);
    dltcal_camera c = {0};
    c.fx = c.fy = 2000;
    c.cx = 640;
    c.cy = 480;
    c.R[0][0] = c.R[1][1] = c.R[2][2] = 1;
    int flips[2] = {0, 0};
    for (int draw = 0; draw < 4000; draw++) {
        for (int big = 0; big < 2; big++) {
            size_t n = big ? N : 6;
            for (size_t i = 0; i < n; i++) {
                double z = tu_uniform(&r, 4, 6);
                world[i].x = (tu_uniform(&r, 0, 1279) - c.cx) / c.fx * z;
                world[i].y = (tu_uniform(&r, 0, 959) - c.cy) / c.fy * z;
                world[i].z = z;
            }
            tu_project_mrcal(&c, n, world, image);
            tu_add_noise(&r, 0.5, n, image);
            dltcal_report rep;
            int st = estimate_status(n, &rep);
            if (st == DLTCAL_OK)
                ck_assert_uint_eq(rep.n_behind, 0);
            else if (st == DLTCAL_EMIRRORED)
                flips[big]++;
            else
                ck_assert_msg(!big && (st == DLTCAL_EDEGENERATE || st == DLTCAL_ECOPLANAR), "%s",
                              dltcal_strerror(st));
        }
    }
    ck_assert_int_eq(flips[1], 0);
    ck_assert_int_gt(flips[0], 0);
    printf("  6 points, 0.5 px: %d of 4000 draws flipped (EMIRRORED)\n", flips[0]);
}
END_TEST

START_TEST(test_elapack)
{
    /* dgesvd cannot be made to fail with finite input of this size, so the
     * translation of its INFO is tested directly. */
    ck_assert_int_eq(dltcal__lapack_status(0), DLTCAL_OK);
    ck_assert_int_eq(dltcal__lapack_status(-4), DLTCAL_ESOLVER);
    ck_assert_int_eq(dltcal__lapack_status(3), DLTCAL_ESOLVER);
}
END_TEST

/* Rigs: cameras {0, 1} and {2, 3} that see different points. */
static int rig_halves(void *ctx, size_t body, const dltcal_rig_obs *o)
{
    (void)ctx;
    return (body < 30) == (o->camera < 2);
}

static void *rig_work(const dltcal_rig *rig, size_t *size)
{
    *size = dltcal_rig_work_size(rig->ncams, 13 * rig->ncams + 6 * rig->ncams, rig->nobs);
    void *w = malloc(*size);
    ck_assert_ptr_nonnull(w);
    return w;
}

START_TEST(test_edisconnected)
{
    const tu_rig_spec spec = {TU_RIG_POINTS, 4, 60, 0, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    tu_rng r;
    tu_seed(&r, 90);
    tu_rig_make(&r, &spec, &t);
    tu_rig_keep(&t, rig_halves, NULL);
    size_t size;
    void *w = rig_work(&t.rig, &size);
    dltcal_rig_report rep;
    ck_assert_int_eq(dltcal_rig_start(&t.rig, w, size, &rep), DLTCAL_EDISCONNECTED);
    ck_assert_int_eq(rep.ncomponents, 2);
    ck_assert_int_eq(t.rig.cams[1].component, 0);
    ck_assert_int_eq(t.rig.cams[2].component, 1);
    ck_assert_str_eq(dltcal_status_name(DLTCAL_EDISCONNECTED), "disconnected");
    free(w);
    tu_rig_free(&t);
}
END_TEST

/* One iteration from a start 5 cm and 0.05 rad off: the cap, far from the
 * minimum. */
START_TEST(test_ediverged)
{
    const tu_rig_spec spec = {TU_RIG_WAND, 3, 40, 10, DLTCAL_LENS_PINHOLE, 0, 0};
    tu_rig t;
    tu_rng r;
    tu_seed(&r, 91);
    tu_rig_make(&r, &spec, &t);
    t.rig.cams[0].fix_pose = 1;
    for (size_t k = 1; k < 3; k++)
        for (int i = 0; i < 3; i++)
            t.rig.cams[k].pose.t[i] += 0.05 * tu_normal(&r);
    size_t size;
    void *w = rig_work(&t.rig, &size);
    dltcal_rig_options o = {0};
    o.max_iterations = 1;
    dltcal_rig_report rep;
    ck_assert_int_eq(dltcal_rig_refine(&t.rig, &o, w, size, &rep), DLTCAL_EDIVERGED);
    ck_assert_str_eq(dltcal_status_name(DLTCAL_EDIVERGED), "diverged");
    free(w);
    tu_rig_free(&t);
}
END_TEST

START_TEST(test_strerror)
{
#define CODE_(name, value, word, message) name,
    static const int codes[] = {DLTCAL_STATUS_LIST(CODE_)};
#undef CODE_
    const char *unknown = dltcal_strerror(12345);
    ck_assert_ptr_nonnull(unknown);
    ck_assert_ptr_nonnull(dltcal_strerror(-999));
    for (size_t i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        const char *m = dltcal_strerror(codes[i]);
        ck_assert_ptr_nonnull(m);
        ck_assert(strlen(m) > 5);
        ck_assert_str_ne(m, unknown);
        if (i > 0)
            ck_assert_int_lt(codes[i], 0);
        const char *w = dltcal_status_name(codes[i]);
        ck_assert(strlen(w) > 1 && !strchr(w, ' '));
        ck_assert_str_ne(w, dltcal_status_name(12345));
        for (size_t j = 0; j < i; j++) {
            ck_assert_str_ne(m, dltcal_strerror(codes[j]));
            ck_assert_str_ne(w, dltcal_status_name(codes[j]));
        }
    }
    ck_assert_str_eq(dltcal_status_name(DLTCAL_ETOOFEW), "too-few-points");
    ck_assert_str_eq(dltcal_status_name(12345), "failed");
    ck_assert_str_eq(dltcal_version(), DLTCAL_VERSION_STRING);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("status");
    TCase *tc = tcase_create("codes");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_ok_is_zero);
    tcase_add_test(tc, test_einval);
    tcase_add_test(tc, test_etoofew);
    tcase_add_test(tc, test_enonfinite);
    tcase_add_test(tc, test_ecoplanar);
    tcase_add_test(tc, test_edegenerate);
    tcase_add_test(tc, test_esingular);
    tcase_add_test(tc, test_emirrored);
    tcase_add_test(tc, test_noise_flips_are_errors);
    tcase_add_test(tc, test_elapack);
    tcase_add_test(tc, test_edisconnected);
    tcase_add_test(tc, test_ediverged);
    tcase_add_test(tc, test_strerror);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
