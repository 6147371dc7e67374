/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_statistics.c: the residuals and the predicted spreads (sigmas)
 * that the core reports agree with the spread of seeded Monte Carlo draws,
 * at 0.1, 1 and 5 px of noise. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "dltcal.h"
#include "testutil.h"

#define N 50

/* The sigma bands (tests issue, item 3). With D draws the sampled SD's
 * relative standard error is 1/sqrt(2D): 0.35 % at the 40000 draws of the
 * 1 px case. Its bands are 3 % either side of the expected ratio: more
 * than 8 standard errors, plus what the first-order prediction itself
 * misses (measured: the refined camera's ratios 0.998..1.004, the DLT's
 * 0.986..0.990); a 5 % bias in either direction lands outside (the DLT's
 * noise degrees of freedom 2n - 11 -> 2n is one: 5.7 %, ratios 1.04..1.05).
 * The DLT's ratio is expected at 0.99, not 1: its noise estimate comes from
 * its own residuals, 1.1 % above the optimum's (the mean RMS lines), so
 * its predicted sigmas are that much high. The 0.1 and 5 px cases (4000
 * draws, 1.1 %) check that the prediction scales with the noise, in bands
 * of 6 %. The generator is seeded: the numbers are the same every run. */
#define DRAWS_MAIN 40000
#define DRAWS_SCALE 4000
#define BAND_MAIN 0.03
#define BAND_SCALE 0.06
#define DLT_CENTRE 0.99

typedef struct {
    double sum, sum_sq;
    int count;
} stat;

static void add(stat *s, double x)
{
    s->sum += x;
    s->sum_sq += x * x;
    s->count++;
}
static double mean(const stat *s) { return s->sum / s->count; }
static double sdev(const stat *s)
{
    double m = mean(s);
    return sqrt((s->sum_sq / s->count - m * m) * s->count / (s->count - 1));
}

static void within(const char *what, double got, double want, double lo,
                   double hi)
{
    double ratio = got / want;
    printf("    %-28s %10.4g / %10.4g = %.3f\n", what, got, want, ratio);
    ck_assert_msg(ratio >= lo && ratio <= hi, "%s: %g vs %g (ratio %g)", what,
                  got, want, ratio);
}

/* RMS reprojection error of cam over the n points (px). */
static double rms_of(const dltcal_camera *cam, size_t n, const dltcal_point3 *world,
                     const dltcal_point2 *image)
{
    static dltcal_point2 q[N];
    dltcal_project_world(cam, n, world, q);
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += (q[i].u - image[i].u) * (q[i].u - image[i].u) +
             (q[i].v - image[i].v) * (q[i].v - image[i].v);
    return sqrt(s / (double)n);
}

/* The refinement of dltcal_calibrate (zero skew) against its start, the
 * DLT's camera with the skew dropped, and against the truth (a zero-skew
 * camera too): a least-squares minimum is below both. (Not against the
 * DLT's own RMS: with its free skew that is lower in about 16 % of draws,
 * by up to 6 %.) */
static void check_refined(size_t n, const dltcal_point3 *world, const dltcal_point2 *image,
                          const dltcal_camera *truth, const dltcal_camera *dlt,
                          const dltcal_report *rep)
{
    dltcal_camera start = *dlt;
    start.skew = 0;
    const double rms_start = rms_of(&start, n, world, image);
    const double rms_truth = rms_of(truth, n, world, image);
    ck_assert_msg(rep->refined == 1 && rep->rms_px <= rms_start * (1 + 1e-12),
                  "refined %d: RMS %.9g px, its start %.9g px", rep->refined, rep->rms_px,
                  rms_start);
    ck_assert_msg(rep->rms_px <= rms_truth * (1 + 1e-9), "refined RMS %.9g px above the "
                  "truth's %.9g px", rep->rms_px, rms_truth);
}

static void monte_carlo(double sigma, int TRIALS, double band)
{
    tu_rng r;
    tu_seed(&r, 50);
    dltcal_camera truth = {0};
    truth.fx = 1200;
    truth.fy = 1180;
    truth.cx = 650;
    truth.cy = 470;
    tu_random_rotation(&r, truth.R);
    truth.t[0] = 0.5;
    truth.t[1] = -0.3;
    truth.t[2] = 2;
    static dltcal_point3 world[N];
    static dltcal_point2 exact[N], image[N];
    tu_points_in_view(&r, &truth, 1280, 960, N, world);
    tu_project_mrcal(&truth, N, world, exact);

    /* [0]: the DLT, [1]: the refined zero-skew camera */
    stat rms[2] = {{0}}, fx[2] = {{0}}, fy[2] = {{0}}, cx[2] = {{0}},
         cy[2] = {{0}}, pfx[2] = {{0}}, pfy[2] = {{0}}, pcx[2] = {{0}},
         pcy[2] = {{0}};
    for (int trial = 0; trial < TRIALS; trial++) {
        for (int i = 0; i < N; i++)
            image[i] = exact[i];
        tu_add_noise(&r, sigma, N, image);
        dltcal_projection P;
        dltcal_camera cam[2];
        dltcal_report rep[2];
        ck_assert_int_eq(dltcal_estimate(N, world, image, &P, &rep[0]), DLTCAL_OK);
        ck_assert_int_eq(dltcal_decompose(&P, &cam[0], NULL), DLTCAL_OK);
        ck_assert_int_eq(dltcal_calibrate(N, world, image, NULL, &cam[1], &rep[1]),
                         DLTCAL_OK);
        check_refined(N, world, image, &truth, &cam[0], &rep[1]);
        for (int k = 0; k < 2; k++) {
            add(&rms[k], rep[k].rms_px);
            add(&fx[k], cam[k].fx);
            add(&fy[k], cam[k].fy);
            add(&cx[k], cam[k].cx);
            add(&cy[k], cam[k].cy);
            add(&pfx[k], rep[k].sigma_fx);
            add(&pfy[k], rep[k].sigma_fy);
            add(&pcx[k], rep[k].sigma_cx);
            add(&pcy[k], rep[k].sigma_cy);
        }
    }
    printf("  sigma %g px, %d trials of %d points:\n", sigma, TRIALS, N);
    within("mean RMS, DLT", mean(&rms[0]),
           sigma * sqrt(2) * sqrt(1 - 11.0 / (2 * N)), 0.95, 1.05);
    within("mean RMS, refined", mean(&rms[1]),
           sigma * sqrt(2) * sqrt(1 - 10.0 / (2 * N)), 0.95, 1.05);
    const char *name[2] = {"DLT", "refined"};
    for (int k = 0; k < 2; k++) {
        char label[64];
        snprintf(label, sizeof label, "spread/predicted fx, %s", name[k]);
        const double c = k == 0 ? DLT_CENTRE : 1, lo = c - band, hi = c + band;
        within(label, sdev(&fx[k]), mean(&pfx[k]), lo, hi);
        snprintf(label, sizeof label, "spread/predicted fy, %s", name[k]);
        within(label, sdev(&fy[k]), mean(&pfy[k]), lo, hi);
        snprintf(label, sizeof label, "spread/predicted cx, %s", name[k]);
        within(label, sdev(&cx[k]), mean(&pcx[k]), lo, hi);
        snprintf(label, sizeof label, "spread/predicted cy, %s", name[k]);
        within(label, sdev(&cy[k]), mean(&pcy[k]), lo, hi);
    }
}

START_TEST(test_sigma_0_1) { monte_carlo(0.1, DRAWS_SCALE, BAND_SCALE); }
END_TEST
START_TEST(test_sigma_1) { monte_carlo(1.0, DRAWS_MAIN, BAND_MAIN); }
END_TEST
START_TEST(test_sigma_5) { monte_carlo(5.0, DRAWS_SCALE, BAND_SCALE); }
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("statistics");
    TCase *tc = tcase_create("monte-carlo");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_sigma_0_1);
    tcase_add_test(tc, test_sigma_1);
    tcase_add_test(tc, test_sigma_5);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
