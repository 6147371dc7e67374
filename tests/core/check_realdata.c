/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_realdata.c: on real data with a published answer the core gives
 * that answer: the Georgia Tech handout's M and camera centre, OpenCV's
 * calibrateCamera on the same photographs' pixels (tests/data/gatech), and
 * OpenCV's distortion on Heikkila's rig (tests/data/heikkila). The data is
 * optional (../shared/data, no licence to store it here): each test is a
 * SKIP line without it. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "dltcal.h"
#include "testutil.h"

static size_t load_pairs(const char *dir, const char *f3, const char *f2,
                         dltcal_point3 *world, dltcal_point2 *image, size_t max)
{
    double a[3 * 64], b[2 * 64];
    char p3[512], p2[512];
    snprintf(p3, sizeof p3, "%s/gatech-ps3-dlt/%s", dir, f3);
    snprintf(p2, sizeof p2, "%s/gatech-ps3-dlt/%s", dir, f2);
    size_t n3 = tu_read_table(p3, 3, a, max), n2 = tu_read_table(p2, 2, b, max);
    ck_assert_msg(n3 == n2 && n3 > 0, "%s: %zu rows, %s: %zu", p3, n3, p2, n2);
    for (size_t i = 0; i < n3; i++) {
        world[i].x = a[3 * i];
        world[i].y = a[3 * i + 1];
        world[i].z = a[3 * i + 2];
        image[i].u = b[2 * i];
        image[i].v = b[2 * i + 1];
    }
    return n3;
}

/* The handout's M_normA, C_normA and its example projection. */
START_TEST(test_gatech_normalized)
{
    const char *dir = tu_data_dir();
    ck_assert_ptr_nonnull(dir);
    static const double M[3][4] = {{-0.4583, 0.2947, 0.0139, -0.0040},
                                   {0.0509, 0.0546, 0.5410, 0.0524},
                                   {-0.1090, -0.1784, 0.0443, -0.5968}};
    dltcal_point3 world[64];
    dltcal_point2 image[64];
    size_t n = load_pairs(dir, "pts3d-norm.txt", "pts2d-norm-pic_a.txt", world,
                          image, 64);
    ck_assert_uint_eq(n, 20);
    dltcal_projection P;
    dltcal_report rep;
    ck_assert_int_eq(dltcal_estimate(n, world, image, &P, &rep), DLTCAL_OK);
    /* Up to scale: to the published matrix's norm and sign. */
    double pm = 0, pp = 0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) {
            pm += P.m[r][c] * M[r][c];
            pp += P.m[r][c] * P.m[r][c];
        }
    double mm = 0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++)
            mm += M[r][c] * M[r][c];
    double s = (pm > 0 ? 1 : -1) * sqrt(mm / pp), worst = 0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) {
            double d = fabs(s * P.m[r][c] - M[r][c]);
            worst = d > worst || d != d ? d : worst;
        }
    printf("  gatech normalized set: largest difference from M_normA %.1e\n", worst);
    /* Printed with 4 decimals: within one unit of the last digit. */
    ck_assert_msg(worst <= 1e-4, "M differs from the handout by %g", worst);

    /* The camera centre C = -Q^-1 m4 = -R^T t. */
    dltcal_camera cam;
    ck_assert_int_eq(dltcal_decompose(&P, &cam, NULL), DLTCAL_OK);
    double C[3];
    for (int k = 0; k < 3; k++)
        C[k] = -(cam.R[0][k] * cam.t[0] + cam.R[1][k] * cam.t[1] + cam.R[2][k] * cam.t[2]);
    static const double Cpub[3] = {-1.5125, -2.3515, 0.2826};
    for (int k = 0; k < 3; k++)
        ck_assert_msg(fabs(C[k] - Cpub[k]) <= 5e-4, "C[%d] = %.5f, published %.4f", k,
                      C[k], Cpub[k]);
    /* The handout's example: (1.2323, 1.4421, 0.4506) -> (0.1419, -0.4518). */
    dltcal_point3 X = {1.2323, 1.4421, 0.4506};
    dltcal_point2 q;
    dltcal_project_world(&cam, 1, &X, &q);
    ck_assert_msg(fabs(q.u - 0.1419) <= 1e-4 && fabs(q.v + 0.4518) <= 1e-4,
                  "projected to (%.5f, %.5f)", q.u, q.v);
}
END_TEST

/* The real rig in two photographs (integer pixels) against OpenCV's
 * calibrateCamera on the same points with the same model (zero skew, no
 * distortion; computed once and stored, with its script, in
 * tests/data/gatech). Both minimize the same reprojection error: measured
 * agreement leaves room for the solvers' stopping rules and OpenCV's float32 copies of the points: measured 2e-7 on the
 * intrinsics and 1.5e-6 on the RMS, so 1e-6 and 1e-5 (the reported sigmas
 * are 10 px and more: any wrong answer is far outside). */
START_TEST(test_gatech_pixels)
{
    const char *dir = tu_data_dir();
    ck_assert_ptr_nonnull(dir);
    const char *pics[2] = {"pts2d-pic_a.txt", "pts2d-pic_b.txt"};
    double ref[2 * 6];
    ck_assert_uint_eq(tu_read_table(DLTCAL_TESTDATA "/gatech/opencv_calibrateCamera.txt",
                                    6, ref, 2), 2);
    for (int k = 0; k < 2; k++) {
        dltcal_point3 world[64];
        dltcal_point2 image[64];
        size_t n = load_pairs(dir, "pts3d.txt", pics[k], world, image, 64);
        ck_assert_uint_eq(n, 20);
        dltcal_camera cam;
        dltcal_report rep;
        ck_assert_int_eq(dltcal_calibrate(n, world, image, NULL, &cam, &rep), DLTCAL_OK);
        printf("  gatech %s: fx %.1f fy %.1f cx %.1f cy %.1f, RMS %.3f px (DLT %.3f)\n",
               pics[k], cam.fx, cam.fy, cam.cx, cam.cy, rep.rms_px, rep.rms_dlt_px);
        const double *o = &ref[6 * k + 1];
        const double got[5] = {cam.fx, cam.fy, cam.cx, cam.cy, rep.rms_px};
        static const char *name[5] = {"fx", "fy", "cx", "cy", "RMS"};
        for (int j = 0; j < 5; j++) {
            const double rel = fabs(got[j] - o[j]) / o[j];
            printf("    %-3s %.6f vs OpenCV %.6f (%.1e relative)\n", name[j], got[j],
                   o[j], rel);
            ck_assert_msg(rel <= (j < 4 ? 1e-6 : 1e-5), "%s %s: %.9g, OpenCV %.9g", pics[k], name[j],
                          got[j], o[j]);
        }
        ck_assert_msg(cam.skew == 0, "%s: skew %g (the refined camera has none)",
                      pics[k], cam.skew);
    }
}
END_TEST

/* Heikkila's 3D rig (491 points, 768 x 576) with LENSMODEL_OPENCV5 against
 * OpenCV's calibrateCamera on the same points (computed once and stored,
 * with its script, in tests/data/heikkila). */
START_TEST(test_heikkila_distortion)
{
    const char *dir = tu_data_dir();
    ck_assert_ptr_nonnull(dir);
    enum { N = 491 };
    static double rows[5 * N];
    static dltcal_point3 world[N];
    static dltcal_point2 image[N];
    char path[512];
    snprintf(path, sizeof path, "%s/heikkila-oulu/data3d.txt", dir);
    ck_assert_uint_eq(tu_read_table(path, 5, rows, N), N);
    for (int i = 0; i < N; i++) {
        world[i].x = rows[5 * i];
        world[i].y = rows[5 * i + 1];
        world[i].z = rows[5 * i + 2];
        image[i].u = rows[5 * i + 3];
        image[i].v = rows[5 * i + 4];
    }
    double ref[10];
    ck_assert_uint_eq(tu_read_table(DLTCAL_TESTDATA "/heikkila/opencv_calibrateCamera.txt",
                                    10, ref, 1), 1);
    dltcal_lens_view v = {0};
    v.n = N;
    v.world = world;
    v.image = image;
    dltcal_lens_options opt = {0};
    dltcal_lens lens;
    dltcal_lens_report rep;
    ck_assert_int_eq(dltcal_calibrate_lens(1, &v, &opt, &lens, &rep), DLTCAL_OK);
    const double rms_pinhole = rep.rms_px;
    opt.lensmodel = DLTCAL_LENS_OPENCV5;
    ck_assert_int_eq(dltcal_calibrate_lens(1, &v, &opt, &lens, &rep), DLTCAL_OK);
    printf("  Heikkila 3D rig: RMS %.4f px pinhole, %.4f px OPENCV5 (OpenCV %.4f)\n",
           rms_pinhole, rep.rms_px, ref[9]);
    ck_assert_msg(rep.rms_px < 0.1, "RMS %g", rep.rms_px);
    /* The same minimum as OpenCV's: measured 2.3e-7 relative on the
     * intrinsics (OpenCV works on float32 copies of the points), 1e-5 is
     * 1/20 of a sigma; the distortion coefficients within 1e-3 of their
     * sigma (measured at most 8e-5 sigma: k3, 6e-6 of a sigma of 0.08). */
    static const char *name[9] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
    for (int k = 0; k < 9; k++) {
        const double d = fabs(lens.p[k] - ref[k]), rel = d / fabs(ref[k]);
        printf("    %s %.6g vs OpenCV %.6g (%.2e %s, sigma %.3g)\n", name[k], lens.p[k],
               ref[k], k < 4 ? rel : d, k < 4 ? "relative" : "absolute", rep.sigma[k]);
        ck_assert_msg(k < 4 ? rel <= 1e-5 : d <= 1e-3 * rep.sigma[k],
                      "%s %.9g vs OpenCV %.9g", name[k],
                      lens.p[k], ref[k]);
    }
    ck_assert_msg(fabs(rep.rms_px - ref[9]) <= 1e-5 * ref[9], "RMS %.9g vs OpenCV %.9g",
                  rep.rms_px, ref[9]);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("realdata");
    TCase *tc = tcase_create("gatech");
    /* Without the data these tests are not run (tu_need says SKIP). */
    const char *gatech = tu_data("gatech-ps3-dlt");
    tu_add_test_if(tc, test_gatech_normalized, gatech, "the Georgia Tech PS3 set");
    tu_add_test_if(tc, test_gatech_pixels, gatech, "the Georgia Tech PS3 set");
    tu_add_test_if(tc, test_heikkila_distortion, tu_data("heikkila-oulu/data3d.txt"),
                   "Heikkila's 3D rig");
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
