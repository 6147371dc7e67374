/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_calibrate_lens.c: dltcal_calibrate_lens (src/core/calibrate_lens.c)
 * recovers a lens camera from views of a 3D target within the sigmas it
 * reports, finds planted outliers without cutting good points, and names
 * every bad input by its status. Synthetic views of a 3D rig through
 * mrcal_project with LENSMODEL_OPENCV5, the sigmas against the truth and
 * against Monte Carlo, held parameters and poses. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mrcal/mrcal.h>

#include "dltcal.h"
#include "testutil.h"

#define W 1280
#define H 960
#define RIG 300       /* three faces of 10 x 10 points, pitch 5 cm */
#define MAXV 5

typedef struct {
    size_t n;
    dltcal_point3 world[RIG];
    dltcal_point2 image[RIG];    /* observed */
    dltcal_point2 truth[RIG];    /* noise-free */
    unsigned char planted[RIG];  /* 1: moved 20..80 px */
    unsigned char outlier[RIG];
    dltcal_pose pose;            /* true */
} view_data;

/* The rig: a box corner, points at 0.025 + 0.05 k on each face. */
static void rig(dltcal_point3 *p)
{
    int k = 0;
    for (int face = 0; face < 3; face++)
        for (int a = 0; a < 10; a++)
            for (int b = 0; b < 10; b++) {
                double c[3];
                c[face] = 0;
                c[(face + 1) % 3] = 0.025 + 0.05 * a;
                c[(face + 2) % 3] = 0.025 + 0.05 * b;
                p[k].x = c[0];
                p[k].y = c[1];
                p[k].z = c[2];
                k++;
            }
}

/* True OPENCV5 intrinsics: k1 in -0.3..0.3, the rest of a real lens's size. */
static void random_lens(tu_rng *r, dltcal_lens *lens)
{
    memset(lens, 0, sizeof *lens);
    lens->lensmodel = DLTCAL_LENS_OPENCV5;
    lens->p[DLTCAL_PARAM_FX] = tu_uniform(r, 900, 1100);
    lens->p[DLTCAL_PARAM_FY] = lens->p[DLTCAL_PARAM_FX] * tu_uniform(r, 0.98, 1.02);
    lens->p[DLTCAL_PARAM_CX] = 640 + tu_uniform(r, -20, 20);
    lens->p[DLTCAL_PARAM_CY] = 480 + tu_uniform(r, -20, 20);
    lens->p[DLTCAL_PARAM_K1] = tu_uniform(r, -0.3, 0.3);
    lens->p[DLTCAL_PARAM_K2] = tu_uniform(r, -0.1, 0.1);
    lens->p[DLTCAL_PARAM_P1] = tu_uniform(r, -1e-3, 1e-3);
    lens->p[DLTCAL_PARAM_P2] = tu_uniform(r, -1e-3, 1e-3);
    lens->p[DLTCAL_PARAM_K3] = tu_uniform(r, -0.02, 0.02);
}

/* A camera 0.55..0.8 m from the rig's centre, looking at it from the
 * octant that sees all three faces, with a random roll. */
static void random_pose(tu_rng *r, dltcal_pose *pose)
{
    const double m[3] = {0.25, 0.25, 0.25};
    double u[3], s = 0;
    for (int k = 0; k < 3; k++) {
        u[k] = tu_uniform(r, 0.4, 1);
        s += u[k] * u[k];
    }
    const double d = tu_uniform(r, 0.55, 0.8) / sqrt(s);
    double C[3], z[3], x[3], y[3], a[3] = {tu_normal(r), tu_normal(r), tu_normal(r)};
    for (int k = 0; k < 3; k++) {
        C[k] = m[k] + d * u[k];
        z[k] = -u[k] / sqrt(s);
    }
    /* x = a - (a.z) z, normalized; y = z x x. */
    double az = a[0] * z[0] + a[1] * z[1] + a[2] * z[2], nx = 0;
    for (int k = 0; k < 3; k++) {
        x[k] = a[k] - az * z[k];
        nx += x[k] * x[k];
    }
    for (int k = 0; k < 3; k++)
        x[k] /= sqrt(nx);
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    for (int k = 0; k < 3; k++) {
        pose->R[0][k] = x[k];
        pose->R[1][k] = y[k];
        pose->R[2][k] = z[k];
    }
    for (int i = 0; i < 3; i++)
        pose->t[i] = -(pose->R[i][0] * C[0] + pose->R[i][1] * C[1] +
                       pose->R[i][2] * C[2]);
}

/* The rig seen through lens by a random pose, through mrcal_project:
 * the points inside the image, 0.3 px noise, a fraction of them moved. */
static void make_view(tu_rng *r, const dltcal_lens *lens, double outliers,
                      view_data *v)
{
    static const mrcal_lensmodel_type_t mtype[4] = {
        MRCAL_LENSMODEL_PINHOLE, MRCAL_LENSMODEL_OPENCV4, MRCAL_LENSMODEL_OPENCV5,
        MRCAL_LENSMODEL_OPENCV8};
    const mrcal_lensmodel_t lm = {.type = mtype[lens->lensmodel]};
    dltcal_point3 all[RIG];
    rig(all);
    random_pose(r, &v->pose);
    v->n = 0;
    for (int i = 0; i < RIG; i++) {
        mrcal_point3_t p;
        mrcal_point2_t q;
        for (int k = 0; k < 3; k++)
            p.xyz[k] = v->pose.R[k][0] * all[i].x + v->pose.R[k][1] * all[i].y +
                       v->pose.R[k][2] * all[i].z + v->pose.t[k];
        ck_assert(mrcal_project(&q, NULL, NULL, &p, 1, &lm, lens->p));
        if (p.xyz[2] <= 0 || q.x < 0 || q.x > W - 1 || q.y < 0 || q.y > H - 1)
            continue;
        v->world[v->n] = all[i];
        v->truth[v->n].u = q.x;
        v->truth[v->n].v = q.y;
        v->n++;
    }
    memcpy(v->image, v->truth, v->n * sizeof v->image[0]);
    tu_add_noise(r, 0.3, v->n, v->image);
    memset(v->planted, 0, sizeof v->planted);
    tu_plant_outliers(r, outliers, 20, 80, v->n, v->image, v->planted);
}

static void load_views(size_t nv, view_data *data, dltcal_lens_view *views)
{
    memset(views, 0, nv * sizeof views[0]);
    for (size_t j = 0; j < nv; j++) {
        views[j].n = data[j].n;
        views[j].world = data[j].world;
        views[j].image = data[j].image;
        views[j].outlier = data[j].outlier;
    }
}

/* Test 2: 5 % outliers of 20..80 px, 0.3 px noise, OPENCV5, 1 and 5 views. */
static void outlier_run(size_t nv, int seeds)
{
    static view_data data[MAXV];
    dltcal_lens_view views[MAXV];
    int clean = 0, within = 0;
    double worst_z = 0;
    for (int seed = 0; seed < seeds; seed++) {
        tu_rng r;
        tu_seed(&r, 4000 + 100 * nv + (uint64_t)seed);
        dltcal_lens truth, got;
        random_lens(&r, &truth);
        for (size_t j = 0; j < nv; j++)
            make_view(&r, &truth, 0.05, &data[j]);
        load_views(nv, data, views);
        dltcal_lens_options opt = {0};
        opt.lensmodel = DLTCAL_LENS_OPENCV5;
        opt.reject_outliers = 1;
        opt.seed = (unsigned long)seed;
        dltcal_lens_report rep;
        ck_assert_int_eq(dltcal_calibrate_lens(nv, views, &opt, &got, &rep), DLTCAL_OK);
        size_t missed = 0, wrong = 0, planted = 0;
        for (size_t j = 0; j < nv; j++)
            for (size_t i = 0; i < data[j].n; i++) {
                planted += data[j].planted[i];
                missed += data[j].planted[i] && !data[j].outlier[i];
                wrong += !data[j].planted[i] && data[j].outlier[i];
            }
        ck_assert_uint_eq(rep.n_outliers, planted - missed + wrong);
        clean += missed == 0 && wrong == 0;
        int ok = 1;
        for (int k = 0; k < 9; k++) {
            const double z = fabs(got.p[k] - truth.p[k]) / rep.sigma[k];
            ck_assert_msg(isfinite(z) && rep.sigma[k] > 0, "seed %d param %d", seed, k);
            ok &= z <= 3;
            if (z > worst_z)
                worst_z = z;
        }
        within += ok;
        ck_assert_msg(rep.rms_px < 0.5 && rep.sigma_px > 0.2 && rep.sigma_px < 0.4,
                      "seed %d: rms %g sigma %g", seed, rep.rms_px, rep.sigma_px);
    }
    printf("  %zu view(s), %d seeds: outliers exactly found in %d, all 9 "
           "intrinsics within 3 sigma in %d (worst %.2f sigma)\n",
           nv, seeds, clean, within, worst_z);
    ck_assert_int_ge(clean * 100, 95 * seeds);
    ck_assert_int_ge(within * 100, 95 * seeds);
}

START_TEST(test_outliers_one_view) { outlier_run(1, 60); }
END_TEST

START_TEST(test_outliers_five_views) { outlier_run(5, 40); }
END_TEST

/* Test 3: 10000 noise draws on one geometry; the predicted sigmas of fx,
 * fy, cx, cy and k1 against the spread of the estimates. With D draws the
 * sampled SD's relative standard error is 1/sqrt(2D), 0.71 % here; the
 * band is 3 % either side of 1 (measured 0.997..1.004: more than 3.5
 * standard errors of margin), so a 5 % bias in the predicted sigmas (a
 * wrong count of degrees of freedom, a Jacobian term missing) lands
 * outside, by 2 % or more. Seeded: the same numbers every run. */
START_TEST(test_monte_carlo)
{
    enum { NV = 3 };
    const int DRAWS = tu_draws(10000);
    static view_data data[NV];
    dltcal_lens_view views[NV];
    tu_rng r;
    tu_seed(&r, 77);
    dltcal_lens truth;
    random_lens(&r, &truth);
    truth.p[DLTCAL_PARAM_K1] = -0.2;
    for (int j = 0; j < NV; j++)
        make_view(&r, &truth, 0, &data[j]);
    static const int param[5] = {DLTCAL_PARAM_FX, DLTCAL_PARAM_FY, DLTCAL_PARAM_CX,
                                 DLTCAL_PARAM_CY, DLTCAL_PARAM_K1};
    double sum[5] = {0}, sum2[5] = {0}, pred[5] = {0};
    for (int d = 0; d < DRAWS; d++) {
        for (int j = 0; j < NV; j++) {
            memcpy(data[j].image, data[j].truth, data[j].n * sizeof data[j].image[0]);
            tu_add_noise(&r, 0.3, data[j].n, data[j].image);
        }
        load_views(NV, data, views);
        dltcal_lens_options opt = {0};
        opt.lensmodel = DLTCAL_LENS_OPENCV5;
        dltcal_lens got;
        dltcal_lens_report rep;
        ck_assert_int_eq(dltcal_calibrate_lens(NV, views, &opt, &got, &rep), DLTCAL_OK);
        for (int k = 0; k < 5; k++) {
            const double e = got.p[param[k]] - truth.p[param[k]];
            sum[k] += e;
            sum2[k] += e * e;
            pred[k] += rep.sigma[param[k]] * rep.sigma[param[k]];
        }
    }
    for (int k = 0; k < 5; k++) {
        const double mean = sum[k] / DRAWS;
        const double sampled = sqrt((sum2[k] - DRAWS * mean * mean) / (DRAWS - 1));
        const double predicted = sqrt(pred[k] / DRAWS);
        printf("  %-3s predicted %.4g, sampled %.4g (ratio %.3f)\n",
               dltcal_param_name(param[k]), predicted, sampled, predicted / sampled);
        ck_assert_msg(fabs(predicted / sampled - 1) <= tu_band(0.03),
                      "%s: predicted %g vs sampled %g",
                      dltcal_param_name(param[k]), predicted, sampled);
    }
}
END_TEST

/* Without noise the truth comes back, shared over the views. */
START_TEST(test_exact)
{
    static view_data data[MAXV];
    dltcal_lens_view views[MAXV];
    tu_rng r;
    tu_seed(&r, 5);
    for (int model = 0; model < 4; model++) {
        dltcal_lens truth, got;
        random_lens(&r, &truth);
        truth.lensmodel = model;
        for (int k = dltcal_lensmodel_nparams(model); k < DLTCAL_NPARAMS; k++)
            truth.p[k] = 0;
        for (int j = 0; j < MAXV; j++) {
            make_view(&r, &truth, 0, &data[j]);
            memcpy(data[j].image, data[j].truth, data[j].n * sizeof data[j].image[0]);
        }
        load_views(MAXV, data, views);
        dltcal_lens_options opt = {0};
        opt.lensmodel = model;
        dltcal_lens_report rep;
        ck_assert_int_eq(dltcal_calibrate_lens(MAXV, views, &opt, &got, &rep), DLTCAL_OK);
        ck_assert_int_eq(got.lensmodel, model);
        /* OPENCV8's rational radial term makes its coefficients nearly
         * redundant over a real field of view: for it, only the pixels
         * must come back. */
        for (int k = 0; k < 4 && model < DLTCAL_LENS_OPENCV8; k++)
            ck_assert_msg(fabs(got.p[k] - truth.p[k]) <= 1e-7 * truth.p[k],
                          "model %d param %d: %.17g vs %.17g", model, k, got.p[k], truth.p[k]);
        for (int k = 4; k < DLTCAL_NPARAMS && model < DLTCAL_LENS_OPENCV8; k++)
            ck_assert_msg(fabs(got.p[k] - truth.p[k]) <= 1e-7, "model %d param %d", model, k);
        ck_assert(rep.rms_px < 1e-6);
        ck_assert_uint_eq(rep.views_used, MAXV);
        for (int j = 0; j < MAXV; j++) {
            ck_assert_int_eq(views[j].status, DLTCAL_OK);
            for (int a = 0; a < 3; a++) {
                ck_assert(fabs(views[j].pose.t[a] - data[j].pose.t[a]) < 1e-8);
                for (int b = 0; b < 3; b++)
                    ck_assert(fabs(views[j].pose.R[a][b] - data[j].pose.R[a][b]) < 1e-8);
            }
        }
        /* dltcal_project_world_lens reproduces the noise-free pixels. */
        dltcal_point2 q[RIG];
        ck_assert_int_eq(dltcal_project_world_lens(&got, &views[0].pose, data[0].n,
                                             data[0].world, q), DLTCAL_OK);
        for (size_t i = 0; i < data[0].n; i++)
            ck_assert(hypot(q[i].u - data[0].truth[i].u, q[i].v - data[0].truth[i].v) < 1e-6);
    }
}
END_TEST

/* The rational model's valley (bundle.c, projective_step): OPENCV8 fitted
 * to one view of an OPENCV5 lens, where k1..k3 and k4..k6 grow together
 * toward the bottom (k2 and k5 near 1500 here). Straight steps in the k's
 * crept there in 86 iterations (this scene, found among 60 drawn as
 * test_exact's, was the slowest that ended at the same minimum); steps
 * along the projective chart take 40. Both end at one RMS, to 1e-9. */
START_TEST(test_rational_valley)
{
    static view_data data;
    dltcal_lens_view view;
    tu_rng r;
    tu_seed(&r, 7005);
    dltcal_lens truth, got;
    random_lens(&r, &truth);
    make_view(&r, &truth, 0, &data);
    load_views(1, &data, &view);
    dltcal_lens_options opt = {0};
    opt.lensmodel = DLTCAL_LENS_OPENCV8;
    dltcal_lens_report rep;
    ck_assert_int_eq(dltcal_calibrate_lens(1, &view, &opt, &got, &rep), DLTCAL_OK);
    printf("  OPENCV8 valley: %d iterations, RMS %.10f px, k2 %.4g k5 %.4g\n",
           rep.iterations, rep.rms_px, got.p[DLTCAL_PARAM_K2], got.p[DLTCAL_PARAM_K5]);
    ck_assert_msg(rep.iterations <= 60, "%d iterations", rep.iterations);
    ck_assert_msg(fabs(rep.rms_px - 0.4061633135) <= 1e-9, "RMS %.12f", rep.rms_px);
    ck_assert(fabs(got.p[DLTCAL_PARAM_K2]) > 10 && fabs(got.p[DLTCAL_PARAM_K5]) > 10);
}
END_TEST

/* Held intrinsics stay at their start, bit for bit; held poses too. */
START_TEST(test_fixed)
{
    static view_data data[2];
    dltcal_lens_view views[2];
    tu_rng r;
    tu_seed(&r, 9);
    dltcal_lens truth, start, got;
    random_lens(&r, &truth);
    for (int j = 0; j < 2; j++)
        make_view(&r, &truth, 0, &data[j]);
    load_views(2, data, views);
    start = truth;
    start.p[DLTCAL_PARAM_FX] += 3;
    start.p[DLTCAL_PARAM_K2] = 0.05;
    start.p[DLTCAL_PARAM_P1] = 0;
    views[1].fix_pose = 1;
    views[1].pose = data[1].pose;
    views[1].pose.t[0] += 1e-3;
    const dltcal_pose held = views[1].pose;
    dltcal_lens_options opt = {0};
    opt.lensmodel = DLTCAL_LENS_OPENCV5;
    opt.start = &start;
    opt.fixed = 1u << DLTCAL_PARAM_FX | 1u << DLTCAL_PARAM_K2 | 1u << DLTCAL_PARAM_P1;
    dltcal_lens_report rep;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, &rep), DLTCAL_OK);
    ck_assert(got.p[DLTCAL_PARAM_FX] == start.p[DLTCAL_PARAM_FX]);
    ck_assert(got.p[DLTCAL_PARAM_K2] == start.p[DLTCAL_PARAM_K2]);
    ck_assert(got.p[DLTCAL_PARAM_P1] == 0);
    ck_assert(got.p[DLTCAL_PARAM_SKEW] == 0);
    ck_assert(got.p[DLTCAL_PARAM_FY] != start.p[DLTCAL_PARAM_FY]);
    ck_assert(memcmp(&views[1].pose, &held, sizeof held) == 0);
    ck_assert(rep.sigma[DLTCAL_PARAM_FX] == 0 && rep.sigma[DLTCAL_PARAM_K2] == 0);
    ck_assert(rep.sigma[DLTCAL_PARAM_FY] > 0 && isfinite(rep.sigma[DLTCAL_PARAM_FY]));
    ck_assert(views[1].sigma_t[0] == 0 && views[0].sigma_t[0] > 0);
    ck_assert_int_eq(rep.n_params, 6 + 6);
}
END_TEST

/* The skew: free, it is estimated (Zhang's convention, on the distorted
 * point); the projection applies it the same way. */
START_TEST(test_skew)
{
    static view_data data[3];
    dltcal_lens_view views[3];
    tu_rng r;
    tu_seed(&r, 12);
    dltcal_lens truth, got;
    random_lens(&r, &truth);
    truth.p[DLTCAL_PARAM_SKEW] = 2.5;
    for (int j = 0; j < 3; j++) {
        make_view(&r, &truth, 0, &data[j]);
        /* mrcal has no skew: apply it to the noise-free pixels. */
        for (size_t i = 0; i < data[j].n; i++) {
            const double yd = (data[j].truth[i].v - truth.p[DLTCAL_PARAM_CY]) /
                              truth.p[DLTCAL_PARAM_FY];
            data[j].truth[i].u += 2.5 * yd;
        }
        memcpy(data[j].image, data[j].truth, data[j].n * sizeof data[j].image[0]);
    }
    load_views(3, data, views);
    dltcal_lens_options opt = {0};
    opt.lensmodel = DLTCAL_LENS_OPENCV5;
    opt.free_skew = 1;
    dltcal_lens_report rep;
    ck_assert_int_eq(dltcal_calibrate_lens(3, views, &opt, &got, &rep), DLTCAL_OK);
    ck_assert_msg(fabs(got.p[DLTCAL_PARAM_SKEW] - 2.5) < 1e-6, "%g", got.p[DLTCAL_PARAM_SKEW]);
    dltcal_point2 q[RIG];
    ck_assert_int_eq(dltcal_project_world_lens(&got, &views[2].pose, data[2].n, data[2].world, q),
                     DLTCAL_OK);
    for (size_t i = 0; i < data[2].n; i++)
        ck_assert(hypot(q[i].u - data[2].truth[i].u, q[i].v - data[2].truth[i].v) < 1e-6);
}
END_TEST

START_TEST(test_names)
{
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        ck_assert_int_eq(dltcal_param_from_name(dltcal_param_name(k)), k);
    ck_assert_str_eq(dltcal_param_name(DLTCAL_PARAM_P2), "p2");
    ck_assert_ptr_null(dltcal_param_name(DLTCAL_NPARAMS));
    ck_assert_ptr_null(dltcal_param_name(-1));
    ck_assert_int_eq(dltcal_param_from_name("k7"), -1);
    ck_assert_int_eq(dltcal_param_from_name(NULL), -1);
}
END_TEST

/* Every status dltcal_calibrate_lens returns, provoked. */
START_TEST(test_errors)
{
    static view_data data[2];
    dltcal_lens_view views[2];
    tu_rng r;
    tu_seed(&r, 3);
    dltcal_lens truth, got;
    dltcal_lens_report rep;
    random_lens(&r, &truth);
    for (int j = 0; j < 2; j++)
        make_view(&r, &truth, 0, &data[j]);
    dltcal_lens_options opt = {0};

    load_views(2, data, views);
    ck_assert_int_eq(dltcal_calibrate_lens(0, views, NULL, &got, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_calibrate_lens(2, NULL, NULL, &got, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, NULL, NULL, NULL), DLTCAL_EINVAL);
    opt.lensmodel = 9;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, NULL), DLTCAL_EINVAL);
    opt.lensmodel = 0;
    opt.confidence = 1;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, NULL), DLTCAL_EINVAL);
    opt.confidence = 0;
    opt.k_sigma = NAN;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, NULL), DLTCAL_EINVAL);
    opt.k_sigma = 0;
    opt.fixed = 1u << DLTCAL_NPARAMS;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, NULL), DLTCAL_EINVAL);
    opt.fixed = 0;
    /* A start that is no camera (it was refined into a lens with fx 0) */
    dltcal_lens bad_start = truth;
    opt.start = &bad_start;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, NULL), DLTCAL_OK);
    bad_start.p[DLTCAL_PARAM_FX] = 0;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_calibrate_planar(2, views, &opt, &got, NULL), DLTCAL_EINVAL);
    bad_start = truth;
    bad_start.p[DLTCAL_PARAM_SKEW] = INFINITY;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, NULL), DLTCAL_EINVAL);
    bad_start = truth;
    bad_start.p[DLTCAL_PARAM_K1] = NAN; /* of the model: OPENCV4's */
    opt.lensmodel = DLTCAL_LENS_OPENCV4;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, NULL), DLTCAL_EINVAL);
    opt.lensmodel = DLTCAL_LENS_PINHOLE; /* beyond the pinhole's: still refused */
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, NULL), DLTCAL_EINVAL);
    opt.lensmodel = 0;
    opt.start = NULL;
    opt.reject_outliers = 1;
    views[1].outlier = NULL;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, &rep), DLTCAL_EINVAL);
    ck_assert_uint_eq(rep.bad_view, 1);
    opt.reject_outliers = 0;

    /* Too few points in one view; skipped on request. */
    load_views(2, data, views);
    views[0].n = 5;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, NULL, &got, &rep), DLTCAL_ETOOFEW);
    ck_assert_uint_eq(rep.bad_view, 0);
    opt.skip_bad_views = 1;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, &rep), DLTCAL_OK);
    ck_assert_int_eq(views[0].status, DLTCAL_ETOOFEW);
    ck_assert_int_eq(views[1].status, DLTCAL_OK);
    ck_assert_uint_eq(rep.views_used, 1);
    opt.skip_bad_views = 0;

    /* More parameters than residuals: OPENCV8 from 8 points in one view. */
    static dltcal_point3 w8[2][8];
    static dltcal_point2 q8[2][8];
    load_views(2, data, views);
    for (int j = 0; j < 2; j++) {
        for (size_t i = 0; i < 8; i++) {
            w8[j][i] = data[j].world[i * data[j].n / 8];
            q8[j][i] = data[j].image[i * data[j].n / 8];
        }
        views[j].n = 8;
        views[j].world = w8[j];
        views[j].image = q8[j];
    }
    opt.lensmodel = DLTCAL_LENS_OPENCV8; /* 16 residuals, 12 + 6 unknowns */
    ck_assert_int_eq(dltcal_calibrate_lens(1, views, &opt, &got, &rep), DLTCAL_ETOOFEW);
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, &rep), DLTCAL_OK);
    opt.lensmodel = 0;

    /* A NaN. */
    load_views(2, data, views);
    data[1].image[3].v = NAN;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, NULL, &got, &rep), DLTCAL_ENONFINITE);
    ck_assert_uint_eq(rep.bad_view, 1);
    data[1].image[3] = data[1].truth[3];

    /* A flat view: its DLT's ECOPLANAR. */
    static dltcal_point3 flat[RIG];
    memcpy(flat, data[0].world, sizeof flat);
    for (int i = 0; i < RIG; i++)
        flat[i].z = 0;
    views[0].world = flat;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, NULL, &got, &rep), DLTCAL_ECOPLANAR);
    /* RANSAC says so too (every sample is coplanar), not "too few". */
    opt.reject_outliers = 1;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, &rep), DLTCAL_ECOPLANAR);
    opt.reject_outliers = 0;
    views[0].world = data[0].world;

    /* A held pose that puts the rig behind the camera. */
    load_views(2, data, views);
    views[1].fix_pose = 1;
    views[1].pose = data[1].pose;
    for (int a = 0; a < 3; a++) {
        views[1].pose.R[1][a] = -views[1].pose.R[1][a];
        views[1].pose.R[2][a] = -views[1].pose.R[2][a];
    }
    for (int a = 1; a < 3; a++)
        views[1].pose.t[a] = -views[1].pose.t[a];
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, NULL, &got, &rep), DLTCAL_EMIRRORED);

    /* An outlier cut that leaves fewer than 6 points: k sigma tiny. */
    load_views(2, data, views);
    opt.reject_outliers = 1;
    opt.k_sigma = 1e-9;
    opt.ransac_px = 1e-9;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, &rep), DLTCAL_ETOOFEW);
}
END_TEST

/* The progress callback: every accepted step, rounds counted, the RMS
 * falling within a round. */
typedef struct {
    int calls, last_round, last_iteration;
    double last_rms;
    int bad;
} progress_log;

static void on_progress(void *ctx, int round, int iteration, double rms)
{
    progress_log *l = ctx;
    if (!isfinite(rms) || round < l->last_round ||
        (round == l->last_round && (iteration != l->last_iteration + 1 || rms > l->last_rms)))
        l->bad++;
    if (round != l->last_round && iteration != 1)
        l->bad++;
    l->calls++;
    l->last_round = round;
    l->last_iteration = iteration;
    l->last_rms = rms;
}

START_TEST(test_progress)
{
    static view_data data[2];
    dltcal_lens_view views[2];
    tu_rng r;
    tu_seed(&r, 21);
    dltcal_lens truth, got;
    random_lens(&r, &truth);
    for (int j = 0; j < 2; j++)
        make_view(&r, &truth, 0.05, &data[j]);
    load_views(2, data, views);
    progress_log log = {0, 0, 0, 0, 0};
    dltcal_lens_options opt = {0};
    opt.lensmodel = DLTCAL_LENS_OPENCV5;
    opt.reject_outliers = 1;
    opt.progress = on_progress;
    opt.progress_ctx = &log;
    dltcal_lens_report rep;
    ck_assert_int_eq(dltcal_calibrate_lens(2, views, &opt, &got, &rep), DLTCAL_OK);
    ck_assert_int_gt(log.calls, 2);
    ck_assert_int_eq(log.bad, 0);
    ck_assert_int_eq(log.last_round, rep.rounds);
    ck_assert(fabs(log.last_rms - rep.rms_px) < 1e-9);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("calibrate_lens");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, test_outliers_one_view);
    tcase_add_test(tc, test_outliers_five_views);
    tcase_add_test(tc, test_monte_carlo);
    tcase_add_test(tc, test_exact);
    tcase_add_test(tc, test_rational_valley);
    tcase_add_test(tc, test_fixed);
    tcase_add_test(tc, test_skew);
    tcase_add_test(tc, test_names);
    tcase_add_test(tc, test_progress);
    tcase_add_test(tc, test_errors);
    suite_add_tcase(s, tc);
    return tu_run(s);
}
