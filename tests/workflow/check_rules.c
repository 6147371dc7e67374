/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_rules.c: rules the README promises, each asserted where the code
 * keeps it, found missing by the mutation harness (tests/tree/mutants.txt):
 * the AprilTag shift on every coordinate, the 17 digits of the layout
 * writer and of the command's numbers, the model writer's and reader's
 * refusals, a board point off its plane with outliers rejected, six
 * distinct world points, the lens calibration's bad options. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dltcal.h"
#include "dltcal_workflow.h"
#include "testutil.h"

#define NB_RULES 36 /* a 6 x 6 board */

static char dir[64];

static const char *tmp_path(const char *name)
{
    static char p[128];
    if (!dir[0]) {
        snprintf(dir, sizeof dir, "/tmp/check_rules.XXXXXX");
        ck_assert_ptr_nonnull(mkdtemp(dir));
    }
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return p;
}

static const char *write_tmp(const char *name, const char *text)
{
    const char *p = tmp_path(name);
    FILE *f = fopen(p, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
    return p;
}

/* Every coordinate of a detection (the centre and the four corners, u and
 * v) moves by -DLTCAL_APRILTAG_OFFSET, once; with mrcal_pixels by nothing. */
START_TEST(test_apriltag_shift_every_coordinate)
{
    const char *p = write_tmp("det.vnl",
        "# path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt ylt\n"
        "a.png 1 - - - - - - - - - - - - -\n"
        "a.png - 0 100 3 10.25 20.75 1.5 2.25 3.75 4.5 5.125 6.875 7.0625 8.9375\n");
    static const double in[10] = {10.25, 20.75, 1.5, 2.25, 3.75, 4.5, 5.125, 6.875,
                                  7.0625, 8.9375};
    static const char *name[10] = {"centre u", "centre v", "corner 0 u", "corner 0 v",
                                   "corner 1 u", "corner 1 v", "corner 2 u",
                                   "corner 2 v", "corner 3 u", "corner 3 v"};
    for (int mrcal_pixels = 0; mrcal_pixels < 2; mrcal_pixels++) {
        dltcal_detections d;
        dltcal_error err;
        ck_assert_int_eq(dltcal_detections_read(p, mrcal_pixels, &d, &err), DLTCAL_OK);
        ck_assert_uint_eq(d.nimages, 1);
        ck_assert_uint_eq(d.images[0].ntags, 1);
        const dltcal_tag *t = &d.images[0].tags[0];
        const double got[10] = {t->centre.u, t->centre.v, t->p[0].u, t->p[0].v,
                                t->p[1].u, t->p[1].v, t->p[2].u, t->p[2].v,
                                t->p[3].u, t->p[3].v};
        const double shift = mrcal_pixels ? 0 : 0.5;
        for (int k = 0; k < 10; k++)
            ck_assert_msg(got[k] == in[k] - shift,
                          "%s read as %.17g from %.17g: moved by %g, not -%g (%s)",
                          name[k], got[k], in[k], got[k] - in[k], shift,
                          mrcal_pixels ? "mrcal's pixels: no shift" : "AprilTag's pixels");
        dltcal_detections_free(&d);
    }
}
END_TEST

/* A layout written and read again is the same to the last bit (%.17g). */
START_TEST(test_layout_round_trip_bits)
{
    dltcal_layout_point pts[4];
    tu_rng r;
    tu_seed(&r, 17);
    for (int i = 0; i < 4; i++) {
        pts[i].tag_id = 5;
        pts[i].corner = i;
        pts[i].X.x = tu_uniform(&r, -1, 1) / 3;
        pts[i].X.y = tu_uniform(&r, -1, 1) * 1e-7;
        pts[i].X.z = tu_uniform(&r, 100, 1000) / 7;
    }
    dltcal_layout l = {0};
    l.n = 4;
    l.points = pts;
    dltcal_error err;
    const char *p = tmp_path("layout.vnl");
    ck_assert_int_eq(dltcal_layout_write(p, &l, NULL, &err), DLTCAL_OK);
    dltcal_layout back;
    ck_assert_int_eq(dltcal_layout_read(p, &back, &err), DLTCAL_OK);
    ck_assert_uint_eq(back.n, 4);
    for (int i = 0; i < 4; i++) {
        const dltcal_layout_point *q = dltcal_layout_find(&back, 5, i);
        ck_assert_ptr_nonnull(q);
        const double a[3] = {pts[i].X.x, pts[i].X.y, pts[i].X.z};
        const double b[3] = {q->X.x, q->X.y, q->X.z};
        for (int k = 0; k < 3; k++)
            ck_assert_msg(a[k] == b[k], "corner %d coordinate %d: wrote %.17g, read %.17g",
                          i, k, a[k], b[k]);
    }
    dltcal_layout_free(&back);
}
END_TEST

/* `dltcal decompose` prints every number with 17 significant digits: what
 * it prints reads back as the library's double, bit for bit. */
START_TEST(test_command_numbers_17_digits)
{
    tu_rng r;
    tu_seed(&r, 1717);
    dltcal_camera cam;
    double w, h;
    tu_random_camera(&r, 1, &cam, &w, &h);
    dltcal_projection P;
    dltcal_compose(&cam, &P);
    const char *p = tmp_path("P.txt");
    FILE *f = fopen(p, "w");
    ck_assert_ptr_nonnull(f);
    for (int i = 0; i < 3; i++)
        fprintf(f, "%.17g %.17g %.17g %.17g\n", P.m[i][0], P.m[i][1], P.m[i][2], P.m[i][3]);
    fclose(f);
    dltcal_camera want;
    ck_assert_int_eq(dltcal_decompose(&P, &want, NULL), DLTCAL_OK);
    char cmd[512];
    snprintf(cmd, sizeof cmd, "%s decompose %s", DLTCAL_BIN, p);
    FILE *out = popen(cmd, "r");
    ck_assert_ptr_nonnull(out);
    char line[4096];
    int found = 0;
    while (fgets(line, sizeof line, out)) {
        if (strncmp(line, "chosen ", 7) != 0)
            continue;
        found = 1;
        const double v[5] = {want.fx, want.fy, want.skew, want.cx, want.cy};
        static const char *name[5] = {"fx", "fy", "skew", "cx", "cy"};
        char *s = line + 7;
        for (int k = 0; k < 5; k++) {
            char *end;
            const double x = strtod(s, &end);
            ck_assert_msg(end != s, "dltcal decompose: no number for %s in '%s'", name[k],
                          line);
            ck_assert_msg(x == v[k], "dltcal decompose printed %s as %.17g; it is %.17g "
                          "(fewer than 17 digits?)", name[k], x, v[k]);
            s = end;
        }
    }
    ck_assert_int_eq(pclose(out), 0);
    ck_assert_msg(found, "dltcal decompose printed no 'chosen' row");
}
END_TEST

/* The model writer refuses a non-finite number, naming it; the reader
 * refuses extrinsics of 7 numbers, naming the line. */
START_TEST(test_model_refusals)
{
    double in[4] = {1000, 1000, NAN, 480};
    dltcal_model m = {0};
    snprintf(m.lensmodel, sizeof m.lensmodel, "LENSMODEL_PINHOLE");
    m.nintrinsics = 4;
    m.intrinsics = in;
    m.imagersize[0] = 1280;
    m.imagersize[1] = 960;
    dltcal_error err = {0};
    const char *p = tmp_path("nan.cameramodel");
    ck_assert_int_eq(dltcal_model_write(p, &m, NULL, &err), DLTCAL_EINVAL);
    ck_assert_msg(strstr(err.message, "intrinsic 2") != NULL,
                  "the message does not name intrinsic 2: '%s'", err.message);
    ck_assert_msg(access(p, F_OK) != 0, "a refused model was written anyway");
    static const char *seven =
        "{'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1000, 1000, 640, 480],\n"
        "'extrinsics': [0, 0, 0, 0, 0, 0, 1],\n'imagersize': [1280, 960]}\n";
    dltcal_model back;
    memset(&err, 0, sizeof err);
    ck_assert_int_eq(dltcal_model_parse(seven, strlen(seven), "seven", &back, &err),
                     DLTCAL_EPARSE);
    ck_assert_msg(strstr(err.message, "seven:2:") && strstr(err.message, "7 numbers"),
                  "extrinsics of 7 numbers: '%s'", err.message);
}
END_TEST

/* A board point off z = 0 is DLTCAL_EINVAL with outliers rejected too
 * (RANSAC must not quietly drop it as an outlier). */
START_TEST(test_planar_off_plane_with_outliers)
{
    enum { NV = 3 };
    static dltcal_point3 w[NV][NB_RULES];
    static dltcal_point2 q[NV][NB_RULES];
    static unsigned char out[NV][NB_RULES];
    dltcal_lens_view v[NV];
    memset(v, 0, sizeof v);
    dltcal_camera cam = {0};
    cam.fx = cam.fy = 800;
    cam.cx = 320;
    cam.cy = 240;
    for (int j = 0; j < NV; j++) {
        /* Rx(0.2 j) Ry(0.3 (j + 1)), written out. */
        const double a = 0.3 * (j + 1), c = cos(a), s = sin(a);
        const double cb = cos(0.2 * j), sb = sin(0.2 * j);
        const double M[3][3] = {{c, 0, s}, {sb * s, cb, -sb * c}, {-cb * s, sb, cb * c}};
        memcpy(cam.R, M, sizeof M);
        cam.t[0] = -0.1;
        cam.t[1] = -0.1;
        cam.t[2] = 0.8;
        for (int i = 0; i < NB_RULES; i++) {
            w[j][i].x = 0.04 * (i % 6);
            w[j][i].y = 0.04 * (i / 6);
            w[j][i].z = 0;
        }
        dltcal_project_world(&cam, NB_RULES, w[j], q[j]);
        v[j].n = NB_RULES;
        v[j].world = w[j];
        v[j].image = q[j];
        v[j].outlier = out[j];
    }
    w[1][5].z = 0.01;
    dltcal_lens_options opt = {0};
    dltcal_lens lens;
    dltcal_lens_report rep;
    for (int reject = 0; reject < 2; reject++) {
        opt.reject_outliers = reject;
        const int st = dltcal_calibrate_planar(NV, v, &opt, &lens, &rep);
        ck_assert_msg(st == DLTCAL_EINVAL, "a board point off z = 0, outliers %s: %s",
                      reject ? "rejected" : "kept", dltcal_status_name(st));
    }
}
END_TEST

/* Six points, two of them the same world point: five distinct, too few. */
START_TEST(test_six_distinct)
{
    tu_rng r;
    tu_seed(&r, 6);
    dltcal_camera cam;
    double w, h;
    tu_random_camera(&r, 0, &cam, &w, &h);
    dltcal_point3 world[6];
    dltcal_point2 image[6];
    tu_points_in_view(&r, &cam, w, h, 6, world);
    world[5] = world[2];
    dltcal_project_world(&cam, 6, world, image);
    image[5].u += 1; /* the same point seen elsewhere */
    dltcal_projection P;
    const int st = dltcal_estimate(6, world, image, &P, NULL);
    ck_assert_msg(st == DLTCAL_ETOOFEW, "6 points, 5 of them distinct: %s, not too-few",
                  dltcal_status_name(st));
}
END_TEST

/* Each bad option of dltcal_calibrate_lens is DLTCAL_EINVAL, before any
 * work: a negative count or limit, a confidence outside [0, 1), a k_sigma
 * below 0, an unknown fixed bit. */
START_TEST(test_lens_bad_options)
{
    tu_rng r;
    tu_seed(&r, 44);
    dltcal_camera cam;
    double w, h;
    tu_random_camera(&r, 0, &cam, &w, &h);
    enum { N = 40 };
    dltcal_point3 world[N];
    dltcal_point2 image[N];
    unsigned char out[N];
    tu_points_in_view(&r, &cam, w, h, N, world);
    dltcal_project_world(&cam, N, world, image);
    dltcal_lens_view v;
    memset(&v, 0, sizeof v);
    v.n = N;
    v.world = world;
    v.image = image;
    v.outlier = out;
    dltcal_lens lens;
    dltcal_lens_report rep;
    dltcal_lens_options good = {0};
    good.reject_outliers = 1;
    ck_assert_int_eq(dltcal_calibrate_lens(1, &v, &good, &lens, &rep), DLTCAL_OK);
    static const char *what[7] = {"k_sigma -1", "ransac_px -1", "confidence 1",
                                  "confidence -0.5", "max_iterations -1",
                                  "ransac_max_iterations -1", "fixed bit 30"};
    for (int k = 0; k < 7; k++) {
        dltcal_lens_options o = good;
        switch (k) {
        case 0: o.k_sigma = -1; break;
        case 1: o.ransac_px = -1; break;
        case 2: o.confidence = 1; break;
        case 3: o.confidence = -0.5; break;
        case 4: o.max_iterations = -1; break;
        case 5: o.ransac_max_iterations = -1; break;
        default: o.fixed = 1u << 30; break;
        }
        const int st = dltcal_calibrate_lens(1, &v, &o, &lens, &rep);
        ck_assert_msg(st == DLTCAL_EINVAL, "option %s: %s, not EINVAL", what[k],
                      dltcal_status_name(st));
    }
    /* A cut that leaves no point (k_sigma tiny; RANSAC at its default
     * limit keeps them all first): less than half the view agrees, so
     * too-many-outliers, naming the view. */
    dltcal_lens_options o = good;
    o.k_sigma = 1e-9;
    tu_add_noise(&r, 0.3, N, image);
    const int st = dltcal_calibrate_lens(1, &v, &o, &lens, &rep);
    ck_assert_msg(st == DLTCAL_EOUTLIERS && rep.bad_view == 0,
                  "a cut leaving no point: %s (view %zu), not too-many-outliers in view 0",
                  dltcal_status_name(st), rep.bad_view);
}
END_TEST

/* Two views: 200 good points, and N1 points of which nmoved are moved
 * off px pixels (RANSAC's limit 30 px keeps them at first, the cut takes
 * them out). Returns the status; *kept: view 1's points kept. */
static int cut_view(int N1, int nmoved, double px, size_t *kept, size_t *bad_view)
{
    tu_rng r;
    tu_seed(&r, 45);
    dltcal_camera cam;
    double w, h;
    tu_random_camera(&r, 0, &cam, &w, &h);
    enum { N0 = 200, MAX1 = 32 };
    static dltcal_point3 w0[N0], w1[MAX1];
    static dltcal_point2 q0[N0], q1[MAX1];
    static unsigned char o0[N0], o1[MAX1];
    tu_points_in_view(&r, &cam, w, h, N0, w0);
    tu_points_in_view(&r, &cam, w, h, (size_t)N1, w1);
    dltcal_project_world(&cam, N0, w0, q0);
    dltcal_project_world(&cam, (size_t)N1, w1, q1);
    tu_add_noise(&r, 0.1, N0, q0);
    for (int i = 0; i < nmoved; i++) {
        const double a = tu_uniform(&r, 0, 6.283185307179586);
        q1[i * N1 / nmoved].u += px * cos(a);
        q1[i * N1 / nmoved].v += px * sin(a);
    }
    dltcal_lens_view v[2];
    memset(v, 0, sizeof v);
    v[0].n = N0, v[0].world = w0, v[0].image = q0, v[0].outlier = o0;
    v[1].n = (size_t)N1, v[1].world = w1, v[1].image = q1, v[1].outlier = o1;
    dltcal_lens_options o = {0};
    o.reject_outliers = 1;
    o.ransac_px = 30;
    dltcal_lens lens;
    dltcal_lens_report rep;
    const int st = dltcal_calibrate_lens(2, v, &o, &lens, &rep);
    *kept = 0;
    for (int i = 0; i < N1; i++)
        *kept += !o1[i];
    *bad_view = rep.bad_view;
    return st;
}

/* A view that the cut leaves with fewer than 6 points and less than half
 * of its own (8 points, 4 of them 10 px off): DLTCAL_EOUTLIERS naming that
 * view, never a pose fitted to what is left. */
START_TEST(test_cut_leaves_too_few)
{
    size_t kept, bad;
    const int st = cut_view(8, 4, 10, &kept, &bad);
    ck_assert_msg(st == DLTCAL_EOUTLIERS && bad == 1 && kept < 4,
                  "view 1 cut to %zu points: %s (bad view %zu), not too-many-outliers in "
                  "view 1", kept, dltcal_status_name(st), bad);
}
END_TEST

/* A view that keeps 6 or more points but less than half (20 points, 11 of
 * them 20 px off; 9 kept): too-many-outliers too, not a camera fitted to
 * a minority. */
START_TEST(test_cut_leaves_minority)
{
    size_t kept, bad;
    const int st = cut_view(20, 11, 20, &kept, &bad);
    ck_assert_msg(st == DLTCAL_EOUTLIERS && bad == 1 && kept >= 6 && 2 * kept < 20,
                  "view 1 cut to %zu of 20 points: %s (bad view %zu), not "
                  "too-many-outliers in view 1", kept, dltcal_status_name(st), bad);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("rules");
    TCase *tc = tcase_create("rules");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_apriltag_shift_every_coordinate);
    tcase_add_test(tc, test_layout_round_trip_bits);
    tcase_add_test(tc, test_command_numbers_17_digits);
    tcase_add_test(tc, test_model_refusals);
    tcase_add_test(tc, test_planar_off_plane_with_outliers);
    tcase_add_test(tc, test_six_distinct);
    tcase_add_test(tc, test_lens_bad_options);
    tcase_add_test(tc, test_cut_leaves_too_few);
    tcase_add_test(tc, test_cut_leaves_minority);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int rc = tu_run(suite());
    if (dir[0]) {
        char cmd[128];
        snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
        if (system(cmd) != 0)
            rc = 1;
    }
    return rc;
}
