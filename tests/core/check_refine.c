/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_refine.c: the refinement of dltcal_calibrate reaches mrcal's
 * optimum on stored noisy rigs (tests/data/refine), is never worse than
 * its start, stops at the minimum, computes only what is asked for, gives
 * the same bytes on every instruction set, and keeps each option of
 * dltcal_calibrate. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dltcal.h"
#include "bundle.h"
#include "testutil.h"

#define NMAX 500

static double rms_of(const dltcal_camera *cam, size_t n,
                     const dltcal_point3 *world, const dltcal_point2 *image)
{
    static dltcal_point2 q[NMAX];
    dltcal_project_world(cam, n, world, q);
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += (q[i].u - image[i].u) * (q[i].u - image[i].u) +
             (q[i].v - image[i].v) * (q[i].v - image[i].v);
    return sqrt(s / n);
}

/* The stored data sets refined by mrcal's optimizer (python3-mrcal, points
 * fixed, no regularization): tests/data/make_refine_reference.py. */
START_TEST(test_matches_mrcal_optimizer)
{
    static double rows[NMAX * 5];
    static dltcal_point3 world[NMAX];
    static dltcal_point2 image[NMAX];
    for (int k = 0; k < 5; k++) {
        char path[256];
        snprintf(path, sizeof path, "%s/refine/set%d.vnl", DLTCAL_TESTDATA, k);
        size_t n = tu_read_table(path, 5, rows, NMAX);
        ck_assert_msg(n >= 30, "%s: %zu rows", path, n);
        for (size_t i = 0; i < n; i++) {
            world[i].x = rows[5 * i];
            world[i].y = rows[5 * i + 1];
            world[i].z = rows[5 * i + 2];
            image[i].u = rows[5 * i + 3];
            image[i].v = rows[5 * i + 4];
        }
        double ref[16];
        snprintf(path, sizeof path, "%s/refine/set%d.ref", DLTCAL_TESTDATA, k);
        ck_assert_uint_eq(tu_read_table(path, 16, ref, 1), 1);
        dltcal_camera want = {0};
        want.fx = ref[0];
        want.fy = ref[1];
        want.cx = ref[2];
        want.cy = ref[3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                want.R[i][j] = ref[4 + 3 * i + j];
        for (int i = 0; i < 3; i++)
            want.t[i] = ref[13 + i];

        dltcal_camera got;
        dltcal_report rep;
        ck_assert_int_eq(dltcal_calibrate(n, world, image, NULL, &got, &rep), DLTCAL_OK);
        ck_assert(got.skew == 0);
        double e = tu_camera_err(&got, &want);
        printf("  set%d (%zu points): fx %.6f vs mrcal %.6f, largest difference %.2e, "
               "%d iterations\n", k, n, got.fx, want.fx, e, rep.iterations);
        ck_assert_msg(e <= 1e-6, "set%d: dltcal and mrcal differ by %g", k, e);
        ck_assert(rep.refined);
        /* The reported RMS is the RMS of the returned camera. */
        double rms = rms_of(&got, n, world, image);
        ck_assert_msg(fabs(rep.rms_px - rms) <= 1e-9 * rms, "%g vs %g", rep.rms_px, rms);
        /* mrcal's optimum is no better than ours. */
        ck_assert(rms <= rms_of(&want, n, world, image) * (1 + 1e-9));
    }
}
END_TEST

/* Refinement never ends worse than its start, whatever the cap. A trial
 * whose DLT is refused (a few noisy points may be judged degenerate or
 * mirrored) is skipped, counted and bounded: measured 0 of 300 (with and
 * without LAPACK), allowed MAX_SKIPPED. */
#define TRIALS 300
#define MAX_SKIPPED 3
START_TEST(test_never_worse)
{
    static dltcal_point3 world[NMAX];
    static dltcal_point2 image[NMAX];
    tu_rng r;
    tu_seed(&r, 60);
    int skipped = 0;
    for (int trial = 0; trial < TRIALS; trial++) {
        dltcal_camera truth, dlt, cam;
        double w, h;
        tu_random_camera(&r, trial % 3 == 0, &truth, &w, &h);
        size_t n = 6 + tu_index(&r, 100);
        tu_points_in_view(&r, &truth, w, h, n, world);
        tu_project_mrcal(&truth, n, world, image);
        tu_add_noise(&r, tu_uniform(&r, 0.1, 3), n, image);
        dltcal_options opt = {0};
        opt.no_refine = 1;
        int st = dltcal_calibrate(n, world, image, &opt, &dlt, NULL);
        if (st != DLTCAL_OK) {
            ck_assert_msg(st == DLTCAL_EDEGENERATE || st == DLTCAL_EMIRRORED,
                          "trial %d (%zu points): %s", trial, n, dltcal_strerror(st));
            skipped++;
            continue;
        }
        dltcal_camera start = dlt;
        start.skew = 0;
        double rms_start = rms_of(&start, n, world, image);
        for (int cap = 1; cap <= 3; cap += 2) {
            opt.no_refine = 0;
            opt.max_iterations = cap;
            dltcal_report rep;
            ck_assert_int_eq(dltcal_calibrate(n, world, image, &opt, &cam, &rep),
                             DLTCAL_OK);
            ck_assert_int_le(rep.iterations, cap);
            double rms = rms_of(&cam, n, world, image);
            ck_assert_msg(rms <= rms_start, "trial %d cap %d: %.17g > %.17g", trial,
                          cap, rms, rms_start);
        }
    }
    printf("  never worse than its start: %d trials, %d skipped (at most %d)\n", TRIALS,
           skipped, MAX_SKIPPED);
    ck_assert_msg(skipped <= MAX_SKIPPED, "%d of %d trials skipped (at most %d)", skipped,
                  TRIALS, MAX_SKIPPED);
}
END_TEST

START_TEST(test_options)
{
    static dltcal_point3 world[100];
    static dltcal_point2 image[100];
    tu_rng r;
    tu_seed(&r, 61);
    dltcal_camera truth, cam, dlt;
    double w, h;
    tu_random_camera(&r, 1, &truth, &w, &h);
    truth.skew = 0.01 * truth.fx;
    tu_points_in_view(&r, &truth, w, h, 100, world);
    tu_project_mrcal(&truth, 100, world, image);
    tu_add_noise(&r, 0.3, 100, image);

    /* Default: skew held at zero. */
    dltcal_report rep;
    ck_assert_int_eq(dltcal_calibrate(100, world, image, NULL, &cam, &rep), DLTCAL_OK);
    ck_assert(cam.skew == 0 && rep.sigma_skew == 0);
    /* Free skew: estimated, with its sigma; the truth within 4 sigma. */
    dltcal_options opt = {0};
    opt.free_skew = 1;
    ck_assert_int_eq(dltcal_calibrate(100, world, image, &opt, &cam, &rep), DLTCAL_OK);
    ck_assert(rep.sigma_skew > 0);
    ck_assert_msg(fabs(cam.skew - truth.skew) <= 4 * rep.sigma_skew, "skew %g vs %g +- %g",
                  cam.skew, truth.skew, rep.sigma_skew);
    /* No refinement: the DLT's decomposition, as dltcal_estimate gives it. */
    opt.no_refine = 1;
    ck_assert_int_eq(dltcal_calibrate(100, world, image, &opt, &cam, &rep), DLTCAL_OK);
    ck_assert_int_eq(rep.iterations, 0);
    dltcal_projection P;
    ck_assert_int_eq(dltcal_estimate(100, world, image, &P, NULL), DLTCAL_OK);
    ck_assert_int_eq(dltcal_decompose(&P, &dlt, NULL), DLTCAL_OK);
    ck_assert(tu_camera_err(&cam, &dlt) <= 1e-15);
    ck_assert(rep.rms_px == rep.rms_dlt_px);
}
END_TEST

/* From the DLT the refinement takes Gauss-Newton steps: noise-free data
 * end at the DLT's own answer or one step later (it took 8 steps), noisy
 * data in at most 3 (it took 4), and both at the same minimum as the
 * damped steps that the iteration cap of 1 allows step by step. */
START_TEST(test_few_steps)
{
    static dltcal_point3 world[NMAX];
    static dltcal_point2 image[NMAX];
    tu_rng r;
    tu_seed(&r, 62);
    for (int trial = 0; trial < 20; trial++) {
        dltcal_camera truth, cam;
        double w, h;
        tu_random_camera(&r, 0, &truth, &w, &h);
        const size_t n = 50 + tu_index(&r, 400);
        tu_points_in_view(&r, &truth, w, h, n, world);
        tu_project_mrcal(&truth, n, world, image);
        dltcal_report rep;
        ck_assert_int_eq(dltcal_calibrate(n, world, image, NULL, &cam, &rep), DLTCAL_OK);
        ck_assert_msg(rep.iterations <= 1, "noise-free: %d steps", rep.iterations);
        ck_assert(tu_camera_err(&cam, &truth) <= 1e-9);
        tu_add_noise(&r, 0.5, n, image);
        ck_assert_int_eq(dltcal_calibrate(n, world, image, NULL, &cam, &rep), DLTCAL_OK);
        ck_assert_msg(rep.iterations >= 1 && rep.iterations <= 3, "noisy: %d steps",
                      rep.iterations);
        /* Step by step (a cap of 1, restarted from each result would
         * restart from the DLT; so: a cap of 2, 3, ... 10) to the same
         * minimum. */
        dltcal_options opt = {0};
        opt.max_iterations = 10;
        dltcal_camera again;
        ck_assert_int_eq(dltcal_calibrate(n, world, image, &opt, &again, NULL), DLTCAL_OK);
        ck_assert(tu_camera_err(&cam, &again) <= 1e-12);
    }
}
END_TEST

/* The report's residual statistics are those of the camera returned (the
 * refinement keeps them from its last pass over the points, or computes
 * them again when that pass was of a step refused), whatever cap stops
 * it. */
START_TEST(test_report_of_answer)
{
    static dltcal_point3 world[NMAX];
    static dltcal_point2 image[NMAX], q[NMAX];
    tu_rng r;
    tu_seed(&r, 64);
    for (int trial = 0; trial < 30; trial++) {
        dltcal_camera truth, cam;
        double w, h;
        tu_random_camera(&r, 0, &truth, &w, &h);
        const size_t n = 20 + tu_index(&r, 400);
        tu_points_in_view(&r, &truth, w, h, n, world);
        tu_project_mrcal(&truth, n, world, image);
        tu_add_noise(&r, tu_uniform(&r, 0.01, 2), n, image);
        for (int cap = 0; cap <= 4; cap++) {
            dltcal_options opt = {0};
            opt.max_iterations = cap; /* 0: the default */
            dltcal_report rep;
            ck_assert_int_eq(dltcal_calibrate(n, world, image, &opt, &cam, &rep),
                             DLTCAL_OK);
            dltcal_project_world(&cam, n, world, q);
            double top = 0, s = 0;
            for (size_t i = 0; i < n; i++) {
                const double du = q[i].u - image[i].u, dv = q[i].v - image[i].v;
                s += du * du + dv * dv;
                top = fmax(top, sqrt(du * du + dv * dv));
            }
            const size_t k = rep.max_index;
            ck_assert(k < n);
            const double at = hypot(q[k].u - image[k].u, q[k].v - image[k].v);
            ck_assert_msg(fabs(rep.max_px - top) <= 1e-9 * (1 + top) &&
                              fabs(at - top) <= 1e-9 * (1 + top) &&
                              fabs(rep.rms_px - sqrt(s / n)) <= 1e-9 * (1 + rep.rms_px),
                          "trial %d cap %d: max %.17g (at %zu: %.17g) for %.17g, rms "
                          "%.17g for %.17g",
                          trial, cap, rep.max_px, k, at, top, rep.rms_px, sqrt(s / n));
        }
    }
}
END_TEST

/* The sigmas are computed only for a report, and leaving them out changes
 * nothing else: the same camera, to the bit. */
START_TEST(test_sigmas_only_when_asked)
{
    static dltcal_point3 world[300];
    static dltcal_point2 image[300];
    tu_rng r;
    tu_seed(&r, 63);
    dltcal_camera truth, a, b;
    double w, h;
    tu_random_camera(&r, 1, &truth, &w, &h);
    tu_points_in_view(&r, &truth, w, h, 300, world);
    tu_project_mrcal(&truth, 300, world, image);
    tu_add_noise(&r, 0.4, 300, image);
    dltcal_report rep;
    dltcal_options opt = {0};
    for (opt.free_skew = 0; opt.free_skew <= 1; opt.free_skew++) {
        ck_assert_int_eq(dltcal_calibrate(300, world, image, &opt, &a, &rep), DLTCAL_OK);
        ck_assert_int_eq(dltcal_calibrate(300, world, image, &opt, &b, NULL), DLTCAL_OK);
        ck_assert(memcmp(&a, &b, sizeof a) == 0);
        ck_assert(rep.sigma_fx > 0 && rep.sigma_cy > 0 && rep.sigma_fx < 10);
    }
    /* In the core: no sigmas unless asked. */
    dltcal_lens_view v = {0};
    v.n = 300;
    v.world = world;
    v.image = image;
    dltcal_lens lens;
    dltcal_lens_from_camera(&b, &lens, &v.pose);
    dltcal__bundle_setup setup = {DLTCAL_LENS_PINHOLE, dltcal__param_bits(4, 1), 5,
                                  0, 0, 0, 0, 0};
    dltcal__bundle_info info;
    ck_assert_int_eq(dltcal__bundle_load(&v), DLTCAL_OK);
    ck_assert_int_eq(dltcal__bundle(1, &v, &setup, lens.p, &info), DLTCAL_OK);
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        ck_assert(info.sigma[k] == 0);
    ck_assert(v.sigma_r[0] == 0 && v.sigma_t[2] == 0);
    dltcal__bundle_sigmas(1, &v, &setup, lens.p, &info);
    ck_assert(info.sigma[DLTCAL_PARAM_FX] > 0 && v.sigma_r[0] > 0 && v.sigma_t[2] > 0);
    ck_assert(fabs(info.sigma[DLTCAL_PARAM_FX] - rep.sigma_fx) <= 1e-9 * rep.sigma_fx);
}
END_TEST

/* Started at its own minimum the refinement stops after one refused step
 * whose predicted gain is rounding, instead of raising the damping through
 * 19 more passes over the points (found by make bench: a scene where
 * dltcal_calibrate took 14 ms at n = 10^5 instead of 5). The scene is one
 * whose start (dltcal_calibrate's answer) is a minimum to the last bit of
 * the cost: from others, a first step gains 1e-14 of it by rounding and
 * the run ends on that gain, not on a refused step (seed 64 did, until the
 * linearization summed its lanes over the whole view). */
START_TEST(test_stops_at_minimum)
{
    static dltcal_point3 world[300];
    static dltcal_point2 image[300];
    tu_rng r;
    tu_seed(&r, 60);
    dltcal_camera truth, cam;
    double w, h;
    tu_random_camera(&r, 1, &truth, &w, &h);
    tu_points_in_view(&r, &truth, w, h, 300, world);
    tu_project_mrcal(&truth, 300, world, image);
    tu_add_noise(&r, 0.4, 300, image);
    ck_assert_int_eq(dltcal_calibrate(300, world, image, NULL, &cam, NULL), DLTCAL_OK);
    dltcal_lens_view v = {0};
    v.n = 300;
    v.world = world;
    v.image = image;
    dltcal_lens lens;
    dltcal_lens_from_camera(&cam, &lens, &v.pose);
    dltcal__bundle_setup setup = {DLTCAL_LENS_PINHOLE, dltcal__param_bits(4, 0), 100,
                                  0, 0, 0, 0, 0};
    dltcal__bundle_info info;
    ck_assert_int_eq(dltcal__bundle_load(&v), DLTCAL_OK);
    ck_assert_int_eq(dltcal__bundle(1, &v, &setup, lens.p, &info), DLTCAL_OK);
    ck_assert_msg(info.evaluations == info.iterations + 1,
                  "%d trial costs for %d iterations", info.evaluations, info.iterations);
    ck_assert(info.cost <= info.cost_start && info.cost >= 0);
    ck_assert(fabs(lens.p[DLTCAL_PARAM_FX] - cam.fx) <= 1e-9 * cam.fx);
    ck_assert(v.rms_px > 0 && v.max_px >= v.rms_px);
    /* Without the statistics (dltcal_calibrate without a report) the same
     * answer, and the pass that would restore them after the refused step
     * is not made: they are left as they were. */
    dltcal_lens_view v2 = {0};
    v2.n = 300;
    v2.world = world;
    v2.image = image;
    dltcal_lens lens2;
    dltcal_lens_from_camera(&cam, &lens2, &v2.pose);
    setup.no_stats = 1;
    dltcal__bundle_info info2;
    ck_assert_int_eq(dltcal__bundle_load(&v2), DLTCAL_OK);
    ck_assert_int_eq(dltcal__bundle(1, &v2, &setup, lens2.p, &info2), DLTCAL_OK);
    ck_assert(memcmp(lens2.p, lens.p, sizeof lens.p) == 0);
    ck_assert(memcmp(&v2.pose, &v.pose, sizeof v.pose) == 0);
    ck_assert(info2.cost == info.cost && info2.n_behind == info.n_behind);
    ck_assert(v2.rms_px == 0 && v2.max_px == 0);
}
END_TEST

/* The passes over the points give the same bytes on every instruction set
 * the CPU runs (the baseline, AVX2, AVX-512 clones), for every lens model,
 * with weights, outliers, a point behind the camera and a partial chunk. */
START_TEST(test_clones_agree)
{
    enum { N = 1001 };
    static dltcal_point3 world[N];
    static dltcal_point2 image[N];
    static double weight[N];
    static unsigned char outlier[N];
    tu_rng r;
    tu_seed(&r, 64);
    dltcal_camera truth;
    tu_noisy_view(&r, 0.5, N, &truth, world, image);
    for (size_t i = 0; i < N; i++) {
        weight[i] = tu_uniform(&r, 0.5, 2);
        outlier[i] = tu_index(&r, 10) == 0;
    }
    /* A point behind the camera: through the centre and beyond. */
    const double C[3] = {
        -(truth.R[0][0] * truth.t[0] + truth.R[1][0] * truth.t[1] + truth.R[2][0] * truth.t[2]),
        -(truth.R[0][1] * truth.t[0] + truth.R[1][1] * truth.t[1] + truth.R[2][1] * truth.t[2]),
        -(truth.R[0][2] * truth.t[0] + truth.R[1][2] * truth.t[1] + truth.R[2][2] * truth.t[2])};
    world[7].x = 2 * C[0] - world[7].x;
    world[7].y = 2 * C[1] - world[7].y;
    world[7].z = 2 * C[2] - world[7].z;
    outlier[7] = 0;
    const dltcal_lensmodel models[] = {DLTCAL_LENS_PINHOLE, DLTCAL_LENS_OPENCV4,
                                       DLTCAL_LENS_OPENCV5, DLTCAL_LENS_OPENCV8};
    int ran = 0;
    for (int m = 0; m < 4; m++) {
        dltcal_lens_view v = {0};
        v.n = N;
        v.world = world;
        v.image = image;
        v.weight = weight;
        v.outlier = outlier;
        dltcal_lens lens;
        dltcal_lens_from_camera(&truth, &lens, &v.pose);
        const double k[8] = {-0.2, 0.08, 4e-4, -3e-4, -0.01, 0.02, -0.01, 0.005};
        for (int j = 4; j < dltcal_lensmodel_nparams(models[m]); j++)
            lens.p[j] = k[j - 4];
        ck_assert_int_eq(dltcal__bundle_load(&v), DLTCAL_OK);
        ran = dltcal__bundle_clones_agree(&v, models[m], lens.p);
        ck_assert_msg(ran >= 0, "%s: the clones differ", dltcal_lensmodel_name(models[m]));
    }
    printf("  passes over the points: %d clone%s run, the same bytes\n", ran,
           ran == 1 ? "" : "s");
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("refine");
    TCase *tc = tcase_create("lm");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_matches_mrcal_optimizer);
    tcase_add_test(tc, test_never_worse);
    tcase_add_test(tc, test_options);
    tcase_add_test(tc, test_few_steps);
    tcase_add_test(tc, test_report_of_answer);
    tcase_add_test(tc, test_sigmas_only_when_asked);
    tcase_add_test(tc, test_stops_at_minimum);
    tcase_add_test(tc, test_clones_agree);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
