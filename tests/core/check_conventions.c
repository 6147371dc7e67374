/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_conventions.c: each pixel convention's transform (DLTdv, DLTcal,
 * easyWand, Argus) is exact and its own inverse, on pixels and on P; a rig
 * calibrated in y-up pixels decomposes right only once converted; the 11
 * and 8 DLT coefficients are P and the homography, exactly. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "dltcal.h"
#include "testutil.h"

static const dltcal_pixels ALL[] = {DLTCAL_PIXELS_OPENCV, DLTCAL_PIXELS_MATLAB,
                                    DLTCAL_PIXELS_BOTTOM_LEFT,
                                    DLTCAL_PIXELS_BOTTOM_LEFT_0};
#define NALL (sizeof ALL / sizeof ALL[0])

START_TEST(test_names)
{
    const char *names[] = {"opencv", "matlab", "bottom-left", "bottom-left-0"};
    const int flips[] = {0, 0, 1, 1};
    for (size_t i = 0; i < NALL; i++) {
        dltcal_pixels c;
        ck_assert_str_eq(dltcal_pixels_name(ALL[i]), names[i]);
        ck_assert_int_eq(dltcal_pixels_from_name(names[i], &c), DLTCAL_OK);
        ck_assert_int_eq(c, ALL[i]);
        ck_assert_int_eq(dltcal_pixels_needs_height(ALL[i]), flips[i]);
    }
    dltcal_pixels c;
    ck_assert_int_eq(dltcal_pixels_from_name("bottom-left-1", &c), DLTCAL_EUNSUPPORTED);
    ck_assert_int_eq(dltcal_pixels_from_name(NULL, &c), DLTCAL_EINVAL);
    ck_assert_ptr_null(dltcal_pixels_name((dltcal_pixels)17));
    ck_assert_int_eq(dltcal_pixels_needs_height((dltcal_pixels)17), -1);
}
END_TEST

/* Each convention's formula, written out, on a pixel and back. */
START_TEST(test_pixels)
{
    const double H = 480;
    const dltcal_point2 q = {10.25, 20.5};
    const dltcal_point2 want[] = {{10.25, 20.5}, {11.25, 21.5}, {11.25, 459.5},
                                  {10.25, 458.5}};
    for (size_t i = 0; i < NALL; i++) {
        dltcal_point2 e, back;
        double T[3][3];
        ck_assert_int_eq(dltcal_point2_to_convention(ALL[i], H, 1, &q, &e), DLTCAL_OK);
        ck_assert(e.u == want[i].u && e.v == want[i].v);
        ck_assert_int_eq(dltcal_point2_from_convention(ALL[i], H, 1, &e, &back), DLTCAL_OK);
        ck_assert(back.u == q.u && back.v == q.v);
        ck_assert_int_eq(dltcal_pixels_transform(ALL[i], H, T), DLTCAL_OK);
        ck_assert(T[0][0] * q.u + T[0][1] * q.v + T[0][2] == e.u);
        ck_assert(T[1][0] * q.u + T[1][1] * q.v + T[1][2] == e.v);
        ck_assert(T[2][0] == 0 && T[2][1] == 0 && T[2][2] == 1);
    }
    dltcal_point2 e;
    ck_assert_int_eq(dltcal_point2_to_convention(DLTCAL_PIXELS_BOTTOM_LEFT, 0, 1, &q, &e),
                     DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_point2_to_convention(DLTCAL_PIXELS_BOTTOM_LEFT_0, NAN, 1, &q, &e),
                     DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_point2_to_convention(DLTCAL_PIXELS_MATLAB, 0, 1, &q, &e), DLTCAL_OK);
    ck_assert_int_eq(dltcal_point2_from_convention(DLTCAL_PIXELS_MATLAB, 0, 1, NULL, &e),
                     DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_pixels_transform((dltcal_pixels)9, 480, NULL), DLTCAL_EINVAL);
}
END_TEST

static double rel_diff(const double *a, const double *b, int n)
{
    double d = 0, m = 0;
    for (int i = 0; i < n; i++) {
        d = fmax(d, fabs(a[i] - b[i]));
        m = fmax(m, fabs(b[i]));
    }
    return d / m;
}

/* A P moved into each convention projects to the moved pixels, and comes
 * back to itself. */
START_TEST(test_projection)
{
    tu_rng r;
    tu_seed(&r, 21);
    for (int trial = 0; trial < 100; trial++) {
        dltcal_camera cam;
        double w, h;
        tu_random_camera(&r, 1, &cam, &w, &h);
        dltcal_point3 X[20];
        dltcal_point2 q[20];
        tu_points_in_view(&r, &cam, w, h, 20, X);
        dltcal_project_world(&cam, 20, X, q);
        dltcal_projection P, Pc, back;
        dltcal_compose(&cam, &P);
        for (size_t i = 0; i < NALL; i++) {
            ck_assert_int_eq(dltcal_projection_to_convention(ALL[i], h, &P, &Pc), DLTCAL_OK);
            ck_assert(Pc.m[2][3] == P.m[2][3]);
            ck_assert_int_eq(dltcal_projection_from_convention(ALL[i], h, &Pc, &back), DLTCAL_OK);
            ck_assert(rel_diff(&back.m[0][0], &P.m[0][0], 12) <= 1e-12);
            for (int k = 0; k < 20; k++) {
                dltcal_point2 e;
                dltcal_point2_to_convention(ALL[i], h, 1, &q[k], &e);
                const double *m0 = Pc.m[0], *m1 = Pc.m[1], *m2 = Pc.m[2];
                double z = m2[0] * X[k].x + m2[1] * X[k].y + m2[2] * X[k].z + m2[3];
                double u = (m0[0] * X[k].x + m0[1] * X[k].y + m0[2] * X[k].z + m0[3]) / z;
                double v = (m1[0] * X[k].x + m1[1] * X[k].y + m1[2] * X[k].z + m1[3]) / z;
                ck_assert(fabs(u - e.u) <= 1e-9 * (1 + fabs(e.u)));
                ck_assert(fabs(v - e.v) <= 1e-9 * (1 + fabs(e.v)));
            }
        }
    }
}
END_TEST

/* A rig calibrated in y-up pixels: its P, converted, decomposes into the
 * right-handed camera it came from; decomposed as it stands, it gives a
 * camera with the scene behind it (the mirror the header warns of). */
START_TEST(test_y_up_rig)
{
    tu_rng r;
    tu_seed(&r, 22);
    for (int trial = 0; trial < 50; trial++) {
        dltcal_camera cam, got, naive;
        double w, h;
        tu_random_camera(&r, 1, &cam, &w, &h);
        dltcal_point3 X[10];
        tu_points_in_view(&r, &cam, w, h, 10, X);
        dltcal_projection P, Pup, Pin;
        dltcal_compose(&cam, &P);
        ck_assert_int_eq(dltcal_projection_to_convention(DLTCAL_PIXELS_BOTTOM_LEFT, h, &P, &Pup),
                         DLTCAL_OK);
        ck_assert_int_eq(dltcal_projection_from_convention(DLTCAL_PIXELS_BOTTOM_LEFT, h, &Pup, &Pin),
                         DLTCAL_OK);
        ck_assert_int_eq(dltcal_decompose(&Pin, &got, NULL), DLTCAL_OK);
        ck_assert(tu_camera_err(&got, &cam) <= 1e-9);
        ck_assert_int_eq(dltcal_decompose(&Pup, &naive, NULL), DLTCAL_OK);
        size_t behind = 0;
        for (int k = 0; k < 10; k++) {
            const double *r3 = naive.R[2];
            behind += r3[0] * X[k].x + r3[1] * X[k].y + r3[2] * X[k].z + naive.t[2] <= 0;
        }
        ck_assert_int_eq(behind, 10);
    }
}
END_TEST

START_TEST(test_dlt11)
{
    tu_rng r;
    tu_seed(&r, 23);
    for (int trial = 0; trial < 100; trial++) {
        dltcal_camera cam;
        tu_random_camera(&r, 1, &cam, NULL, NULL);
        dltcal_projection P, back;
        dltcal_compose(&cam, &P);
        double L[11], scaled[12];
        ck_assert_int_eq(dltcal_dlt11_from_projection(&P, L), DLTCAL_OK);
        ck_assert_int_eq(dltcal_projection_from_dlt11(L, &back), DLTCAL_OK);
        ck_assert(back.m[2][3] == 1);
        for (int i = 0; i < 12; i++)
            scaled[i] = (&P.m[0][0])[i] / P.m[2][3];
        ck_assert(rel_diff(&back.m[0][0], scaled, 12) <= 1e-15);
        /* L as the tools write it: u = (L1 X + L2 Y + L3 Z + L4) / (...). */
        ck_assert(L[0] == P.m[0][0] / P.m[2][3] && L[8] == P.m[2][0] / P.m[2][3]);
    }
    dltcal_projection P = {{{1000, 0, 320, 0}, {0, 1000, 240, 0}, {0, 0, 1, 0}}};
    double L[11];
    ck_assert_int_eq(dltcal_dlt11_from_projection(&P, L), DLTCAL_EORIGIN);
    P.m[2][3] = 1e-13; /* below the rounding of P's elements */
    ck_assert_int_eq(dltcal_dlt11_from_projection(&P, L), DLTCAL_EORIGIN);
    P.m[2][3] = 1e-9;
    ck_assert_int_eq(dltcal_dlt11_from_projection(&P, L), DLTCAL_OK);
    P.m[1][1] = NAN;
    ck_assert_int_eq(dltcal_dlt11_from_projection(&P, L), DLTCAL_ENONFINITE);
    ck_assert_int_eq(dltcal_dlt11_from_projection(NULL, L), DLTCAL_EINVAL);
    L[3] = INFINITY;
    ck_assert_int_eq(dltcal_projection_from_dlt11(L, &P), DLTCAL_ENONFINITE);
    ck_assert_int_eq(dltcal_projection_from_dlt11(NULL, &P), DLTCAL_EINVAL);
}
END_TEST

START_TEST(test_dlt8)
{
    dltcal_homography H = {{{900, 12, 310}, {-4, 905, 250}, {0.01, -0.02, 2}}}, back;
    double L[8];
    ck_assert_int_eq(dltcal_dlt8_from_homography(&H, L), DLTCAL_OK);
    ck_assert(L[0] == 450 && L[7] == -0.01);
    ck_assert_int_eq(dltcal_homography_from_dlt8(L, &back), DLTCAL_OK);
    for (int i = 0; i < 9; i++)
        ck_assert(fabs((&back.m[0][0])[i] - (&H.m[0][0])[i] / 2) <= 1e-15 * 450);
    dltcal_homography Hc, Hb;
    for (size_t i = 0; i < NALL; i++) {
        ck_assert_int_eq(dltcal_homography_to_convention(ALL[i], 480, &H, &Hc), DLTCAL_OK);
        ck_assert_int_eq(dltcal_homography_from_convention(ALL[i], 480, &Hc, &Hb), DLTCAL_OK);
        ck_assert(rel_diff(&Hb.m[0][0], &H.m[0][0], 9) <= 1e-15);
    }
    H.m[2][2] = 0;
    ck_assert_int_eq(dltcal_dlt8_from_homography(&H, L), DLTCAL_EORIGIN);
    ck_assert_int_eq(dltcal_homography_from_dlt8(NULL, &H), DLTCAL_EINVAL);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("conventions");
    TCase *tc = tcase_create("conventions");
    tcase_add_test(tc, test_names);
    tcase_add_test(tc, test_pixels);
    tcase_add_test(tc, test_projection);
    tcase_add_test(tc, test_y_up_rig);
    tcase_add_test(tc, test_dlt11);
    tcase_add_test(tc, test_dlt8);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
