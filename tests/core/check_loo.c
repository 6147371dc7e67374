/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_loo.c: dltcal_estimate_loo, the leave-one-out residuals of the
 * DLT, against the same DLT solved point by point without each point. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dltcal.h"
#include "dlt.h"
#include "testutil.h"

#define N 40

/* Point i's error under the DLT of the others, solved from scratch in
 * the frame nm (the reference of the moment downdate). */
static double brute(size_t n, const dltcal_point3 *X, const dltcal_point2 *q, size_t i,
                    const dltcal__norm *nm)
{
    static dltcal_point3 Xo[N];
    static dltcal_point2 qo[N];
    size_t k = 0;
    for (size_t j = 0; j < n; j++)
        if (j != i)
            Xo[k] = X[j], qo[k++] = q[j];
    dltcal__moments m;
    dltcal__moments_sum(k, Xo, qo, nm, &m);
    double sv[12], v[144], pn[12];
    ck_assert_int_eq(dltcal__dlt_spectrum(&m, sv, v), DLTCAL_OK);
    for (int j = 0; j < 12; j++)
        pn[j] = v[j * 12 + 11];
    dltcal_projection P;
    dltcal__denormalize(nm, pn, &P);
    double h[3];
    for (int r = 0; r < 3; r++)
        h[r] = P.m[r][0] * X[i].x + P.m[r][1] * X[i].y + P.m[r][2] * X[i].z + P.m[r][3];
    return hypot(h[0] / h[2] - q[i].u, h[1] / h[2] - q[i].v);
}

static void scene(tu_rng *r, dltcal_point3 *X, dltcal_point2 *q, size_t n)
{
    dltcal_camera cam;
    double w, h;
    tu_random_camera(r, 1, &cam, &w, &h);
    tu_points_in_view(r, &cam, w, h, n, X);
    tu_project_mrcal(&cam, n, X, q);
    tu_add_noise(r, 0.5, n, q);
}

START_TEST(test_against_brute_force)
{
    tu_rng r;
    tu_seed(&r, 61);
    double worst = 0, worst_own = 0;
    for (int trial = 0; trial < 30; trial++) {
        dltcal_point3 X[N];
        dltcal_point2 q[N];
        double loo[N];
        scene(&r, X, q, N);
        ck_assert_int_eq(dltcal_estimate_loo(N, X, q, loo), DLTCAL_OK);
        dltcal__dlt all;
        ck_assert_int_eq(dltcal__dlt_run(N, X, q, &all, NULL, 0), DLTCAL_OK);
        for (size_t i = 0; i < N; i++) {
            const double b = brute(N, X, q, i, &all.nm);
            worst = fmax(worst, fabs(loo[i] - b) / (b + 1e-3));
            /* the public DLT of the others, in its own frame: the same
             * within what the frame changes */
            dltcal_point3 Xo[N];
            dltcal_point2 qo[N];
            size_t k = 0;
            for (size_t j = 0; j < N; j++)
                if (j != i)
                    Xo[k] = X[j], qo[k++] = q[j];
            dltcal_projection P;
            ck_assert_int_eq(dltcal_estimate(k, Xo, qo, &P, NULL), DLTCAL_OK);
            double h[3];
            for (int c = 0; c < 3; c++)
                h[c] = P.m[c][0] * X[i].x + P.m[c][1] * X[i].y + P.m[c][2] * X[i].z +
                       P.m[c][3];
            const double own = hypot(h[0] / h[2] - q[i].u, h[1] / h[2] - q[i].v);
            worst_own = fmax(worst_own, fabs(loo[i] - own));
        }
    }
    printf("loo: against the same DLT solved without each point: %.2g relative; "
           "against dltcal_estimate of the others: %.2g px\n", worst, worst_own);
    ck_assert(worst <= 1e-6);
    ck_assert(worst_own <= 0.01); /* measured 2.5e-4 px */
}
END_TEST

/* A mis-clicked point stands out: the largest leave-one-out residual, and
 * larger than its residual in the fit of all points. */
START_TEST(test_misclick)
{
    tu_rng r;
    tu_seed(&r, 62);
    dltcal_point3 X[N];
    dltcal_point2 q[N];
    double loo[N];
    scene(&r, X, q, N);
    q[17].u += 10;
    ck_assert_int_eq(dltcal_estimate_loo(N, X, q, loo), DLTCAL_OK);
    dltcal_projection P;
    ck_assert_int_eq(dltcal_estimate(N, X, q, &P, NULL), DLTCAL_OK);
    double h[3];
    for (int c = 0; c < 3; c++)
        h[c] = P.m[c][0] * X[17].x + P.m[c][1] * X[17].y + P.m[c][2] * X[17].z + P.m[c][3];
    const double own = hypot(h[0] / h[2] - q[17].u, h[1] / h[2] - q[17].v);
    for (size_t i = 0; i < N; i++)
        ck_assert(i == 17 || loo[i] < loo[17]);
    ck_assert(loo[17] > own && loo[17] >= 8);
}
END_TEST

START_TEST(test_small_and_errors)
{
    tu_rng r;
    tu_seed(&r, 63);
    dltcal_point3 X[N];
    dltcal_point2 q[N];
    double loo[N];
    scene(&r, X, q, N);
    ck_assert_int_eq(dltcal_estimate_loo(6, X, q, loo), DLTCAL_OK);
    for (int i = 0; i < 6; i++)
        ck_assert(isnan(loo[i])); /* five points do not make a DLT */
    ck_assert_int_eq(dltcal_estimate_loo(6, NULL, q, loo), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_estimate_loo(6, X, q, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_estimate_loo(5, X, q, loo), DLTCAL_ETOOFEW);
    for (int i = 0; i < N; i++)
        X[i].z = 0; /* a plane */
    ck_assert_int_eq(dltcal_estimate_loo(N, X, q, loo), DLTCAL_ECOPLANAR);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("loo");
    TCase *tc = tcase_create("loo");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_against_brute_force);
    tcase_add_test(tc, test_misclick);
    tcase_add_test(tc, test_small_and_errors);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
