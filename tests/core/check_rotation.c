/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_rotation.c: Rodrigues vectors and rotation matrices
 * (src/core/rotation.c): exp([r]x) written out at angles across (0, pi],
 * the inverse at the same angles and near pi, and vectors that hold no
 * rotation (NaN, infinity, 2^52 turns and more) give NaN, not the
 * identity. */
#include <check.h>
#include <math.h>
#include <stdio.h>

#define PI 3.14159265358979323846

#include "dltcal.h"
#include "testutil.h"

/* exp([r]x) by Rodrigues' formula, in long double. */
static void expected(const double r[3], long double R[3][3])
{
    const long double th = sqrtl((long double)r[0] * r[0] + (long double)r[1] * r[1] +
                                 (long double)r[2] * r[2]);
    const long double k[3] = {r[0] / th, r[1] / th, r[2] / th};
    const long double s = sinl(th), c = 1 - cosl(th);
    const long double K[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            long double kk = 0;
            for (int m = 0; m < 3; m++)
                kk += K[i][m] * K[m][j];
            R[i][j] = (i == j) + s * K[i][j] + c * kk;
        }
}

START_TEST(test_round_trip)
{
    tu_rng g;
    tu_seed(&g, 4242);
    double worst = 0, worst_back = 0;
    for (int trial = 0; trial < 2000; trial++) {
        double a[3], r[3], R[3][3], back[3];
        for (int k = 0; k < 3; k++)
            a[k] = tu_uniform(&g, -1, 1);
        const double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        /* angles over (0, pi), the last 100 within 1e-6 of pi */
        const double angle = trial < 1900 ? tu_uniform(&g, 1e-9, PI)
                                          : PI - tu_uniform(&g, 0, 1e-6);
        for (int k = 0; k < 3; k++)
            r[k] = a[k] / n * angle;
        long double E[3][3];
        expected(r, E);
        dltcal_rodrigues_to_matrix(r, R);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                worst = fmax(worst, (double)fabsl(R[i][j] - E[i][j]));
        dltcal_matrix_to_rodrigues(R, back);
        for (int k = 0; k < 3; k++)
            worst_back = fmax(worst_back, fabs(back[k] - r[k]));
    }
    printf("rotation: 2000 vectors, R within %.2g of Rodrigues' formula, back within %.2g\n",
           worst, worst_back);
    ck_assert_msg(worst <= 4e-15, "R %g off", worst); /* about 5 eps seen */
    /* near pi too (Shepperd: from the largest quaternion component) */
    ck_assert_msg(worst_back <= 1e-12, "back %g off", worst_back);
}
END_TEST

/* A turn and a whole number of turns about an axis are the identity and
 * the rotation itself, to the rounding of the angle. */
START_TEST(test_turns)
{
    const double r0[3] = {0, 0, 0}, quarter[3] = {0, 0, PI / 2},
                 many[3] = {0, 0, PI / 2 + 2 * PI * 1000};
    double R[3][3], Q[3][3];
    dltcal_rodrigues_to_matrix(r0, R);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            ck_assert(R[i][j] == (i == j));
    dltcal_rodrigues_to_matrix(quarter, Q);
    dltcal_rodrigues_to_matrix(many, R);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            ck_assert_msg(fabs(R[i][j] - Q[i][j]) <= 1e-12, "(%d, %d): %g", i, j,
                          R[i][j] - Q[i][j]);
    ck_assert(fabs(Q[0][1] + 1) <= 1e-16 && fabs(Q[1][0] - 1) <= 1e-16);
}
END_TEST

/* A vector with a NaN or an infinity, or of 2^52 turns and more (where a
 * double holds nothing of the angle but whole turns), has no rotation: R
 * is all NaN, so that what uses it fails its finiteness checks. (It was the
 * identity: dltcal.from_mrcal turned a NaN rotation into none.) */
START_TEST(test_no_rotation)
{
    const double nan = NAN, inf = INFINITY, big = 2 * PI * 4503599627370496.0;
    const double bad[][3] = {{nan, 0, 0}, {0, 0, nan}, {inf, 0, 0}, {0, -inf, 0},
                             {big, 0, 0}, {0, 1e300, 0}, {1e200, 1e200, 1e200}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        double R[3][3];
        dltcal_rodrigues_to_matrix(bad[k], R);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                ck_assert_msg(isnan(R[i][j]), "vector %zu: R(%d, %d) = %g", k, i, j, R[i][j]);
    }
    /* just below 2^52 turns: still a rotation */
    const double below[3] = {0, 0, 2 * PI * 4503599627370495.0};
    double R[3][3];
    dltcal_rodrigues_to_matrix(below, R);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            ck_assert(isfinite(R[i][j]));
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("rotation");
    TCase *tc = tcase_create("rotation");
    tcase_add_test(tc, test_round_trip);
    tcase_add_test(tc, test_turns);
    tcase_add_test(tc, test_no_rotation);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
