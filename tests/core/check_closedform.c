/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_closedform.c: each closed form is exact on exact data by itself,
 * with no refinement after it to hide an error: Zhang's K from exact
 * homographies, the homography and the DLT from exact points, the
 * decomposition of a composed P, and RANSAC's inlier mask before any cut.
 * Calls the internal functions (-Isrc/core; the suites link the static
 * library). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dltcal.h"
#include "dlt.h"
#include "planar.h"
#include "ransac.h"
#include "testutil.h"

#define NVIEW 5
#define NB 49 /* a 7 x 7 board, 5 cm pitch */

static const char *const KNAME[5] = {"fx", "fy", "skew", "cx", "cy"};

/* K (fx fy skew cx cy) against the truth, each within tol px. */
static void expect_k(const char *what, const double got[5], const double want[5],
                     double tol)
{
    for (int k = 0; k < 5; k++)
        ck_assert_msg(fabs(got[k] - want[k]) <= tol,
                      "%s: %s = %.12g, true %.12g (off by %.3g px, limit %g)", what,
                      KNAME[k], got[k], want[k], got[k] - want[k], tol);
}

/* A board pose: tilted by up to 0.6 rad about a random axis in the board's
 * plane, rolled, its centre 0.5..1 m in front. */
static void board_pose(tu_rng *r, dltcal_pose *pose)
{
    const double a = tu_uniform(r, 0, 6.283185307179586), t = tu_uniform(r, 0.2, 0.6);
    const double roll = tu_uniform(r, -0.5, 0.5);
    const double ax[3] = {cos(a), sin(a), 0};
    /* Rodrigues of the tilt, then the roll about z. */
    const double c = cos(t), s = sin(t);
    double T[3][3], Z[3][3] = {{cos(roll), -sin(roll), 0}, {sin(roll), cos(roll), 0},
                               {0, 0, 1}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            T[i][j] = (i == j ? c : 0) + (1 - c) * ax[i] * ax[j];
    T[0][2] += s * ax[1];
    T[2][0] -= s * ax[1];
    T[1][2] -= s * ax[0];
    T[2][1] += s * ax[0];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            pose->R[i][j] = Z[i][0] * T[0][j] + Z[i][1] * T[1][j] + Z[i][2] * T[2][j];
    const double d = tu_uniform(r, 0.5, 1.0);
    for (int i = 0; i < 3; i++)
        pose->t[i] = (i == 2 ? d : tu_uniform(r, -0.1, 0.1)) -
                     0.15 * (pose->R[i][0] + pose->R[i][1]);
}

/* H = s K [r1 r2 t], row-major. */
static void exact_h(const double K[5], const dltcal_pose *p, double s, double H[9])
{
    for (int col = 0; col < 3; col++) {
        const double x = col < 2 ? p->R[0][col] : p->t[0];
        const double y = col < 2 ? p->R[1][col] : p->t[1];
        const double z = col < 2 ? p->R[2][col] : p->t[2];
        H[col] = s * (K[0] * x + K[2] * y + K[3] * z);
        H[3 + col] = s * (K[1] * y + K[4] * z);
        H[6 + col] = s * z;
    }
}

/* The board's points through K and a pose, exactly. */
static void board_view(const double K[5], const dltcal_pose *p, dltcal_point3 *w,
                       dltcal_point2 *q)
{
    for (int i = 0; i < NB; i++) {
        w[i].x = 0.05 * (i % 7);
        w[i].y = 0.05 * (i / 7);
        w[i].z = 0;
        double c[3];
        for (int k = 0; k < 3; k++)
            c[k] = p->R[k][0] * w[i].x + p->R[k][1] * w[i].y + p->t[k];
        const double x = c[0] / c[2], y = c[1] / c[2];
        q[i].u = K[0] * x + K[2] * y + K[3];
        q[i].v = K[1] * y + K[4];
    }
}

static void zhang_case(const double K[5], int zero_skew, size_t nviews, uint64_t seed)
{
    tu_rng r;
    tu_seed(&r, seed);
    dltcal_lens_view v[NVIEW + 1];
    static dltcal_point3 w[NVIEW][NB];
    static dltcal_point2 q[NVIEW][NB];
    memset(v, 0, sizeof v);
    for (size_t j = 0; j < nviews; j++) {
        dltcal_pose p;
        board_pose(&r, &p);
        /* The pixels set the closed form's image frame only. */
        board_view(K, &p, w[j], q[j]);
        v[j].n = NB;
        v[j].world = w[j];
        v[j].image = q[j];
        /* Any scale, either sign: a homography is defined up to scale. */
        const double s = tu_uniform(&r, 0.1, 10) * (j % 2 ? -1 : 1);
        exact_h(K, &p, s, v[j].work_.H);
        v[j].status = DLTCAL_OK;
    }
    /* A failed view, its H garbage: it must not count. */
    for (int k = 0; k < 9; k++)
        v[nviews].work_.H[k] = (double)(k * k) - 3;
    v[nviews].status = DLTCAL_ECOPLANAR;
    double got[5];
    ck_assert_int_eq(dltcal__zhang(nviews + 1, v, zero_skew, got), DLTCAL_OK);
    char what[80];
    snprintf(what, sizeof what, "Zhang's closed form, %zu exact views%s", nviews,
             zero_skew ? ", skew held at 0" : "");
    printf("  %s: fx %.9f fy %.9f skew %.3g cx %.9f cy %.9f\n", what, got[0], got[1],
           got[2], got[3], got[4]);
    expect_k(what, got, K, 1e-6);
}

START_TEST(test_zhang_exact_homographies)
{
    static const double K0[5] = {1000, 1010, 0, 640, 480};
    static const double K1[5] = {812.5, 790.25, 3.5, 300.75, 260.5};
    zhang_case(K0, 1, 2, 1);
    zhang_case(K0, 1, 5, 2);
    zhang_case(K0, 0, 3, 3);
    zhang_case(K1, 0, 5, 4);
    /* Too few views for the unknowns: named, not a guess. */
    dltcal_lens_view v[2];
    double got[5];
    memset(v, 0, sizeof v);
    ck_assert_int_eq(dltcal__zhang(2, v, 0, got), DLTCAL_EVIEWS);
    ck_assert_int_eq(dltcal__zhang(1, v, 1, got), DLTCAL_EVIEWS);
}
END_TEST

/* Distance of A from the nearest multiple of B (n numbers), relative. */
static double up_to_scale(const double *a, const double *b, int n)
{
    double ab = 0, bb = 0, aa = 0, e = 0;
    for (int k = 0; k < n; k++) {
        ab += a[k] * b[k];
        bb += b[k] * b[k];
        aa += a[k] * a[k];
    }
    const double s = ab / bb;
    for (int k = 0; k < n; k++)
        e += (a[k] - s * b[k]) * (a[k] - s * b[k]);
    return sqrt(e / aa);
}

/* The homography of exact board points is K [r1 r2 t] up to scale, and
 * Zhang's K of those homographies is the truth: the whole planar start
 * with nothing refined. */
START_TEST(test_homography_and_zhang_from_points)
{
    static const double K[5] = {950, 960, 0, 330, 250};
    static dltcal_point3 w[NVIEW][NB];
    static dltcal_point2 q[NVIEW][NB];
    dltcal_lens_view v[NVIEW];
    memset(v, 0, sizeof v);
    tu_rng r;
    tu_seed(&r, 16);
    for (int j = 0; j < NVIEW; j++) {
        dltcal_pose p;
        board_pose(&r, &p);
        board_view(K, &p, w[j], q[j]);
        double want[9];
        exact_h(K, &p, 1, want);
        ck_assert_int_eq(dltcal__homography(NB, w[j], q[j], v[j].work_.H), DLTCAL_OK);
        const double e = up_to_scale(v[j].work_.H, want, 9);
        ck_assert_msg(e <= 1e-10, "view %d: the homography is %.3g off K [r1 r2 t]", j, e);
        v[j].status = DLTCAL_OK;
        v[j].n = NB;
        v[j].world = w[j];
        v[j].image = q[j];
    }
    /* A point off the plane z = 0: refused, not fitted. */
    double H[9];
    w[0][4].z = 1e-3;
    ck_assert_msg(dltcal__homography(NB, w[0], q[0], H) == DLTCAL_EINVAL,
                  "a board point off z = 0 was not refused");
    w[0][4].z = 0;
    for (int zero_skew = 0; zero_skew < 2; zero_skew++) {
        double got[5];
        ck_assert_int_eq(dltcal__zhang(NVIEW, v, zero_skew, got), DLTCAL_OK);
        expect_k(zero_skew ? "Zhang from exact points, skew held"
                           : "Zhang from exact points",
                 got, K, 1e-6);
    }
}
END_TEST

/* The DLT of exact points is the composed P, up to scale, before any
 * refinement; its decomposition is the camera. */
START_TEST(test_dlt_exact_points)
{
    tu_rng r;
    tu_seed(&r, 1616);
    for (int trial = 0; trial < 50; trial++) {
        dltcal_camera cam, got;
        double w, h;
        tu_random_camera(&r, trial % 2, &cam, &w, &h);
        enum { N = 30 };
        dltcal_point3 world[N];
        dltcal_point2 image[N];
        tu_points_in_view(&r, &cam, w, h, N, world);
        dltcal_project_world(&cam, N, world, image);
        dltcal_projection P, truth;
        dltcal_report rep;
        ck_assert_int_eq(dltcal_estimate(N, world, image, &P, &rep), DLTCAL_OK);
        dltcal_compose(&cam, &truth);
        const double e = up_to_scale(&P.m[0][0], &truth.m[0][0], 12);
        ck_assert_msg(e <= 1e-9, "trial %d: the DLT of exact points is %.3g off P", trial,
                      e);
        ck_assert_msg(rep.rms_px <= 1e-6, "trial %d: RMS %g px on exact points", trial,
                      rep.rms_px);
        ck_assert_int_eq(dltcal_decompose(&P, &got, NULL), DLTCAL_OK);
        const double kg[5] = {got.fx, got.fy, got.skew, got.cx, got.cy};
        const double kt[5] = {cam.fx, cam.fy, cam.skew, cam.cx, cam.cy};
        expect_k("the DLT of exact points, decomposed", kg, kt, 1e-5);
    }
}
END_TEST

/* compose, then decompose, with P scaled by either sign: the camera comes
 * back (the sign of det P33 picks the solution that reproduces P); the
 * twin does not reproduce P. */
START_TEST(test_decompose_composed)
{
    tu_rng r;
    tu_seed(&r, 3);
    static const double scales[4] = {1, 3.75, -1, -0.02};
    for (int trial = 0; trial < 200; trial++) {
        dltcal_camera cam, got, twin;
        double w, h;
        tu_random_camera(&r, 1, &cam, &w, &h);
        dltcal_projection P;
        dltcal_compose(&cam, &P);
        const double s = scales[trial % 4];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 4; j++)
                P.m[i][j] *= s;
        ck_assert_int_eq(dltcal_decompose(&P, &got, &twin), DLTCAL_OK);
        const double kg[5] = {got.fx, got.fy, got.skew, got.cx, got.cy};
        const double kt[5] = {cam.fx, cam.fy, cam.skew, cam.cx, cam.cy};
        expect_k("decompose(compose(cam))", kg, kt, 1e-8 * cam.fx);
        double eR = 0, et = 0;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++)
                eR = fmax(eR, fabs(got.R[i][j] - cam.R[i][j]));
            et = fmax(et, fabs(got.t[i] - cam.t[i]) / (1 + fabs(cam.t[i])));
        }
        ck_assert_msg(eR <= 1e-12 && et <= 1e-12,
                      "trial %d (P scaled by %g): R off by %g, t by %g: the sign rule "
                      "chose the twin?", trial, s, eR, et);
        dltcal_projection Q, T;
        dltcal_compose(&got, &Q);
        dltcal_compose(&twin, &T);
        ck_assert_msg(up_to_scale(&Q.m[0][0], &P.m[0][0], 12) <= 1e-12,
                      "trial %d: the chosen solution does not reproduce P", trial);
        ck_assert_msg(up_to_scale(&T.m[0][0], &P.m[0][0], 12) >= 1e-3,
                      "trial %d: the twin reproduces P", trial);
    }
}
END_TEST

/* A 3D scene of n points through a pinhole camera, 0.3 px noise, and
 * every tenth point moved by 12..38 px: between RANSAC's default limit of
 * 8 px and 40. */
enum { NR = 120 };
typedef struct {
    dltcal_point3 world[NR];
    dltcal_point2 image[NR];
    unsigned char planted[NR], outlier[NR];
    dltcal_camera cam;
} scene;

static void outlier_scene(uint64_t seed, scene *s)
{
    tu_rng r;
    tu_seed(&r, seed);
    double w, h;
    tu_random_camera(&r, 0, &s->cam, &w, &h);
    tu_points_in_view(&r, &s->cam, w, h, NR, s->world);
    dltcal_project_world(&s->cam, NR, s->world, s->image);
    tu_add_noise(&r, 0.3, NR, s->image);
    for (int i = 0; i < NR; i++) {
        s->planted[i] = i % 10 == 3;
        if (s->planted[i])
            tu_displace(&r, 12, 38, &s->image[i]);
    }
}

static void expect_mask(const char *what, int trial, const scene *s)
{
    for (int i = 0; i < NR; i++)
        ck_assert_msg(s->outlier[i] == s->planted[i],
                      "%s, trial %d: point %d %s (planted: %s)", what, trial, i,
                      s->outlier[i] ? "marked an outlier" : "kept as an inlier",
                      s->planted[i] ? "moved 12..38 px" : "0.3 px noise");
}

/* RANSAC's own classification, called directly with the 8 px limit: the
 * planted points exactly, nothing else. */
START_TEST(test_ransac_mask)
{
    static scene s;
    for (int trial = 0; trial < 20; trial++) {
        outlier_scene(900 + (uint64_t)trial, &s);
        dltcal_lens_view v;
        memset(&v, 0, sizeof v);
        v.n = NR;
        v.world = s.world;
        v.image = s.image;
        v.outlier = s.outlier;
        double c[3] = {0, 0, 0};
        for (int i = 0; i < NR; i++) {
            c[0] += s.world[i].x / NR;
            c[1] += s.world[i].y / NR;
            c[2] += s.world[i].z / NR;
        }
        const dltcal__ransac_setup rs = {8, 0.999, 2000, 6, dltcal__minimal_dlt, NULL};
        uint64_t rng = (uint64_t)trial;
        dltcal_projection P;
        size_t inliers;
        int it;
        ck_assert_int_eq(dltcal__ransac(&v, c, &rs, &rng, &P, &inliers, &it), DLTCAL_OK);
        ck_assert_uint_eq(inliers, NR - NR / 10);
        expect_mask("RANSAC at 8 px", trial, &s);
    }
}
END_TEST

/* The same through dltcal_calibrate_lens with RANSAC's default limit and
 * a cut of k_sigma = 20 (6 px at 0.3 px noise): the cut keeps what RANSAC
 * decided (it readmits only within max(k sigma, limit)), so the mask is
 * RANSAC's. A default limit of 40 px would take the planted points in, the
 * noise estimate would grow with them, and the cut would keep them. */
START_TEST(test_lens_default_ransac_limit)
{
    static scene s;
    for (int trial = 0; trial < 20; trial++) {
        outlier_scene(700 + (uint64_t)trial, &s);
        dltcal_lens_view v;
        memset(&v, 0, sizeof v);
        v.n = NR;
        v.world = s.world;
        v.image = s.image;
        v.outlier = s.outlier;
        dltcal_lens_options opt = {0};
        opt.reject_outliers = 1;
        opt.k_sigma = 20;
        opt.seed = (unsigned long)trial;
        dltcal_lens lens;
        dltcal_lens_report rep;
        ck_assert_int_eq(dltcal_calibrate_lens(1, &v, &opt, &lens, &rep), DLTCAL_OK);
        expect_mask("dltcal_calibrate_lens, default RANSAC limit, k_sigma 20", trial, &s);
        ck_assert_msg(rep.sigma_px <= 0.4, "trial %d: noise %g px (0.3 planted)", trial,
                      rep.sigma_px);
    }
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("closedform");
    TCase *tc = tcase_create("exact");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_zhang_exact_homographies);
    tcase_add_test(tc, test_homography_and_zhang_from_points);
    tcase_add_test(tc, test_dlt_exact_points);
    tcase_add_test(tc, test_decompose_composed);
    tcase_add_test(tc, test_ransac_mask);
    tcase_add_test(tc, test_lens_default_ransac_limit);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
