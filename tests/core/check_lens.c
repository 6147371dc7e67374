/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_lens.c: the core's lens models are mrcal's: dltcal_project_camframe
 * equals mrcal_project to 1e-9 px for every model, and its analytic
 * Jacobians agree with central differences and with mrcal's. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mrcal/mrcal.h>

#include "dltcal.h"
#include "testutil.h"

#define N 200

/* Random intrinsics of a lens model, coefficients in a plausible range. */
static void random_intrinsics(tu_rng *r, int model, double *in)
{
    in[0] = tu_uniform(r, 300, 3000);
    in[1] = in[0] * tu_uniform(r, 0.9, 1.1);
    in[2] = tu_uniform(r, 300, 2000);
    in[3] = tu_uniform(r, 200, 1500);
    int np = dltcal_lensmodel_nparams(model);
    static const double scale[8] = {0.3, 0.1, 0.01, 0.01, 0.05, 0.2, 0.05, 0.02};
    for (int i = 4; i < np; i++)
        in[i] = scale[i - 4] * tu_uniform(r, -1, 1);
}

static void random_points(tu_rng *r, dltcal_point3 *p)
{
    for (int i = 0; i < N; i++) {
        double z = tu_uniform(r, 0.5, 20);
        p[i].x = z * tu_uniform(r, -0.8, 0.8);
        p[i].y = z * tu_uniform(r, -0.6, 0.6);
        p[i].z = z;
    }
}

START_TEST(test_equals_mrcal)
{
    static const mrcal_lensmodel_type_t mtype[4] = {
        MRCAL_LENSMODEL_PINHOLE, MRCAL_LENSMODEL_OPENCV4, MRCAL_LENSMODEL_OPENCV5,
        MRCAL_LENSMODEL_OPENCV8};
    tu_rng r;
    tu_seed(&r, 110);
    for (int model = 0; model < 4; model++) {
        int np = dltcal_lensmodel_nparams(model);
        mrcal_lensmodel_t lm = {.type = mtype[model]};
        ck_assert_int_eq(mrcal_lensmodel_num_params(&lm), np);
        double worst_q = 0, worst_j = 0;
        for (int trial = 0; trial < 50; trial++) {
            double in[DLTCAL_MAX_INTRINSICS];
            dltcal_point3 p[N];
            random_intrinsics(&r, model, in);
            random_points(&r, p);
            static dltcal_point2 q[N];
            static double dqdp[N * 6], dqdi[N * 2 * DLTCAL_MAX_INTRINSICS];
            ck_assert_int_eq(dltcal_project_camframe(model, in, N, p, q, dqdp, dqdi), DLTCAL_OK);
            static mrcal_point3_t mp[N], mdqdp[N * 2];
            static mrcal_point2_t mq[N];
            static double mdqdi[N * 2 * DLTCAL_MAX_INTRINSICS];
            for (int i = 0; i < N; i++) {
                mp[i].x = p[i].x;
                mp[i].y = p[i].y;
                mp[i].z = p[i].z;
            }
            ck_assert(mrcal_project(mq, mdqdp, mdqdi, mp, N, &lm, in));
            for (int i = 0; i < N; i++) {
                double e = hypot(q[i].u - mq[i].x, q[i].v - mq[i].y);
                ck_assert_msg(e <= 1e-9, "%s trial %d point %d: %g px from mrcal",
                              dltcal_lensmodel_name(model), trial, i, e);
                worst_q = fmax(worst_q, e);
                for (int c = 0; c < 2; c++) {
                    const double *m3 = &mdqdp[2 * i + c].x;
                    for (int k = 0; k < 3; k++) {
                        double d = fabs(dqdp[6 * i + 3 * c + k] - m3[k]);
                        ck_assert_msg(d <= 1e-7 * (1 + fabs(m3[k])), "dq/dp %d %d", c, k);
                        worst_j = fmax(worst_j, d / (1 + fabs(m3[k])));
                    }
                    for (int k = 0; k < np; k++) {
                        double a = dqdi[(2 * i + c) * np + k], b = mdqdi[(2 * i + c) * np + k];
                        ck_assert_msg(fabs(a - b) <= 1e-7 * (1 + fabs(b)), "%s dq/dintr %d %d: %g vs %g",
                                      dltcal_lensmodel_name(model), c, k, a, b);
                        worst_j = fmax(worst_j, fabs(a - b) / (1 + fabs(b)));
                    }
                }
            }
        }
        printf("  %-18s pixels within %.1e of mrcal_project, Jacobians within %.1e\n",
               dltcal_lensmodel_name(model), worst_q, worst_j);
    }
}
END_TEST

/* The analytic Jacobians against central differences of the projection. */
START_TEST(test_jacobians_central_differences)
{
    tu_rng r;
    tu_seed(&r, 111);
    for (int model = 0; model < 4; model++) {
        int np = dltcal_lensmodel_nparams(model);
        for (int trial = 0; trial < 200; trial++) {
            double in[DLTCAL_MAX_INTRINSICS], dqdi[2 * DLTCAL_MAX_INTRINSICS], dqdp[6];
            dltcal_point3 p[N];
            random_intrinsics(&r, model, in);
            random_points(&r, p);
            dltcal_point2 q, qa, qb;
            ck_assert_int_eq(dltcal_project_camframe(model, in, 1, p, &q, dqdp, dqdi), DLTCAL_OK);
            for (int k = 0; k < np; k++) {
                double h = 1e-6 * (k < 4 ? in[k] : 1), save = in[k];
                in[k] = save + h;
                dltcal_project_camframe(model, in, 1, p, &qa, NULL, NULL);
                in[k] = save - h;
                dltcal_project_camframe(model, in, 1, p, &qb, NULL, NULL);
                in[k] = save;
                double du = (qa.u - qb.u) / (2 * h), dv = (qa.v - qb.v) / (2 * h);
                double tol = 1e-5 * (1 + fabs(du) + fabs(dv));
                ck_assert_msg(fabs(du - dqdi[k]) <= tol && fabs(dv - dqdi[np + k]) <= tol,
                              "%s intrinsic %d: analytic %g %g, differences %g %g",
                              dltcal_lensmodel_name(model), k, dqdi[k], dqdi[np + k], du, dv);
            }
            double *c = &p[0].x;
            for (int k = 0; k < 3; k++) {
                double h = 1e-6 * (1 + fabs(c[k])), save = c[k];
                c[k] = save + h;
                dltcal_project_camframe(model, in, 1, p, &qa, NULL, NULL);
                c[k] = save - h;
                dltcal_project_camframe(model, in, 1, p, &qb, NULL, NULL);
                c[k] = save;
                double du = (qa.u - qb.u) / (2 * h), dv = (qa.v - qb.v) / (2 * h);
                double tol = 1e-5 * (1 + fabs(du) + fabs(dv));
                ck_assert_msg(fabs(du - dqdp[k]) <= tol && fabs(dv - dqdp[3 + k]) <= tol,
                              "%s point coordinate %d", dltcal_lensmodel_name(model), k);
            }
        }
    }
}
END_TEST

START_TEST(test_names)
{
    for (int model = 0; model < 4; model++) {
        dltcal_lensmodel m;
        ck_assert_int_eq(dltcal_lensmodel_from_name(dltcal_lensmodel_name(model), &m), DLTCAL_OK);
        ck_assert_int_eq(m, model);
    }
    dltcal_lensmodel m;
    ck_assert_int_eq(dltcal_lensmodel_from_name("LENSMODEL_CAHVOR", &m), DLTCAL_EUNSUPPORTED);
    ck_assert_int_eq(dltcal_lensmodel_from_name(NULL, &m), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_lensmodel_nparams(7), -1);
    ck_assert_ptr_null(dltcal_lensmodel_name(-1));
    double in[4] = {1, 1, 0, 0};
    dltcal_point3 p = {0, 0, 1};
    dltcal_point2 q;
    ck_assert_int_eq(dltcal_project_camframe(9, in, 1, &p, &q, NULL, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_project_camframe(0, NULL, 1, &p, &q, NULL, NULL), DLTCAL_EINVAL);
    /* Pinhole agrees with dltcal_project_world. */
    dltcal_camera cam = {1000, 990, 0, 320, 240, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0}};
    dltcal_point3 X = {0.3, -0.2, 2};
    dltcal_point2 a, b;
    double intr[4] = {1000, 990, 320, 240};
    dltcal_project_world(&cam, 1, &X, &a);
    dltcal_project_camframe(DLTCAL_LENS_PINHOLE, intr, 1, &X, &b, NULL, NULL);
    ck_assert(fabs(a.u - b.u) <= 1e-12 && fabs(a.v - b.v) <= 1e-12);
}
END_TEST

/* The parameters' names, each the inverse of the other, in mrcal's order. */
START_TEST(test_param_names)
{
    static const char *const mrcal_order[] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1",
                                              "p2", "k3", "k4", "k5", "k6", "skew"};
    ck_assert_int_eq(sizeof mrcal_order / sizeof mrcal_order[0], DLTCAL_NPARAMS);
    for (int i = 0; i < DLTCAL_NPARAMS; i++) {
        ck_assert_str_eq(dltcal_param_name(i), mrcal_order[i]);
        ck_assert_int_eq(dltcal_param_from_name(mrcal_order[i]), i);
    }
    ck_assert_int_eq(dltcal_param_from_name("skew"), DLTCAL_PARAM_SKEW);
    ck_assert_int_eq(dltcal_param_from_name("k6"), DLTCAL_PARAM_K6);
    ck_assert_ptr_null(dltcal_param_name(DLTCAL_NPARAMS));
    ck_assert_ptr_null(dltcal_param_name(-1));
    ck_assert_int_eq(dltcal_param_from_name("k7"), -1);
    ck_assert_int_eq(dltcal_param_from_name("f"), -1);
    ck_assert_int_eq(dltcal_param_from_name(NULL), -1);
}
END_TEST

/* A camera as a lens and a pose projects as the camera does, and comes
 * back bit for bit. */
START_TEST(test_camera_lens)
{
    const dltcal_camera cam = {1000, 990, 2.5, 320, 240,
                               {{0.36, 0.48, -0.8}, {-0.8, 0.6, 0}, {0.48, 0.64, 0.6}},
                               {0.1, -0.2, 3}};
    dltcal_lens lens;
    dltcal_pose pose;
    ck_assert_int_eq(dltcal_lens_from_camera(&cam, &lens, &pose), DLTCAL_OK);
    ck_assert_int_eq(lens.lensmodel, DLTCAL_LENS_PINHOLE);
    ck_assert(lens.p[DLTCAL_PARAM_SKEW] == 2.5 && lens.p[DLTCAL_PARAM_K1] == 0);
    const dltcal_point3 X[2] = {{0.3, -0.2, 2}, {-1, 0.5, 1}};
    dltcal_point2 a[2], b[2];
    dltcal_project_world(&cam, 2, X, a);
    ck_assert_int_eq(dltcal_project_world_lens(&lens, &pose, 2, X, b), DLTCAL_OK);
    for (int i = 0; i < 2; i++)
        ck_assert(fabs(a[i].u - b[i].u) <= 1e-9 && fabs(a[i].v - b[i].v) <= 1e-9);
    dltcal_camera back;
    ck_assert_int_eq(dltcal_camera_from_lens(&lens, &pose, &back), DLTCAL_OK);
    ck_assert(memcmp(&back, &cam, sizeof cam) == 0);
    lens.lensmodel = DLTCAL_LENS_OPENCV4;
    ck_assert_int_eq(dltcal_camera_from_lens(&lens, &pose, &back), DLTCAL_EUNSUPPORTED);
    ck_assert_int_eq(dltcal_camera_from_lens(NULL, &pose, &back), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_lens_from_camera(&cam, &lens, NULL), DLTCAL_EINVAL);
}
END_TEST

/* dltcal_project_world_lens projects what a camera is and names the
 * rest; the pixels are not written then. */
START_TEST(test_project_checks)
{
    const dltcal_lens good = {DLTCAL_LENS_OPENCV5, {1000, 990, 320, 240, -0.1}};
    const dltcal_pose pose = {{{0.36, 0.48, -0.8}, {-0.8, 0.6, 0}, {0.48, 0.64, 0.6}},
                              {0.1, -0.2, 3}};
    const dltcal_point3 X = {0.3, -0.2, 2};
    dltcal_point2 q;
    ck_assert_int_eq(dltcal_project_world_lens(&good, &pose, 1, &X, &q), DLTCAL_OK);
    ck_assert(isfinite(q.u) && isfinite(q.v));
    struct {
        int param;        /* the intrinsic changed, or -1: the pose's R[1][1] */
        double value;
        int status;
        const char *what;
    } cases[] = {
        {DLTCAL_PARAM_FX, 0, DLTCAL_EINVAL, "fx 0"},
        {DLTCAL_PARAM_FY, -990, DLTCAL_EINVAL, "fy negative"},
        {DLTCAL_PARAM_K1, NAN, DLTCAL_ENONFINITE, "k1 NaN"},
        {DLTCAL_PARAM_SKEW, INFINITY, DLTCAL_ENONFINITE, "an infinite skew"},
        {-1, 0.6 * 1.001, DLTCAL_EINVAL, "R sheared by 1e-3"},
        {-1, NAN, DLTCAL_ENONFINITE, "R NaN"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        dltcal_lens l = good;
        dltcal_pose p = pose;
        if (cases[k].param >= 0)
            l.p[cases[k].param] = cases[k].value;
        else
            p.R[1][1] = cases[k].value;
        dltcal_point2 out = {-7, -7};
        ck_assert_int_eq(dltcal_project_world_lens(&l, &p, 1, &X, &out), cases[k].status);
        ck_assert(out.u == -7 && out.v == -7);
        printf("  project world lens: %s: %s\n", cases[k].what,
               dltcal_status_name(cases[k].status));
    }
    dltcal_lens unknown = good;
    unknown.lensmodel = 99;
    ck_assert_int_eq(dltcal_project_world_lens(&unknown, &pose, 1, &X, &q), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_project_world_lens(NULL, &pose, 1, &X, &q), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_project_world_lens(&good, NULL, 1, &X, &q), DLTCAL_EINVAL);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("lens");
    TCase *tc = tcase_create("models");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_equals_mrcal);
    tcase_add_test(tc, test_jacobians_central_differences);
    tcase_add_test(tc, test_names);
    tcase_add_test(tc, test_param_names);
    tcase_add_test(tc, test_camera_lens);
    tcase_add_test(tc, test_project_checks);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
