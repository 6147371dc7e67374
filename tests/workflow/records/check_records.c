/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_records.c: the readers of dltcal's own records
 * (src/workflow/records/: vnlog, layouts, points, detections, corners,
 * projections; and models and image sizes beside them) read what the
 * writers write and real files of other programs, and name every bad input
 * by file and line; out of memory is a status, not a crash. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static char tmpdir[256];

static void make_tmpdir(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/dltcal-check-XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(tmpdir));
}

static const char *write_tmp(const char *name, const char *text)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
    return path;
}

/* The status and the message's place: "name:line:". */
static void expect_error(int st, int want, const dltcal_error *err, const char *where,
                         const char *words)
{
    ck_assert_msg(st == want, "status %d (%s), wanted %d: %s", st, dltcal_strerror(st), want,
                  err->message);
    ck_assert_msg(strstr(err->message, where) != NULL, "'%s' does not say '%s'", err->message,
                  where);
    if (words)
        ck_assert_msg(strstr(err->message, words) != NULL, "'%s' does not say '%s'",
                      err->message, words);
}

START_TEST(test_vnlog)
{
    static const char text[] = "## a comment\n"
                               "# a b c\n"
                               "1 2.5 x\n"
                               "\n"
                               "## another\n"
                               "- 4 y\n";
    dltcal_vnlog *v;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_vnlog_open_text(text, sizeof text - 1, "t", &v, &err), DLTCAL_OK);
    ck_assert_int_eq(dltcal_vnlog_columns(v), 3);
    ck_assert_int_eq(dltcal_vnlog_column(v, "b"), 1);
    ck_assert_int_eq(dltcal_vnlog_column(v, "z"), -1);
    ck_assert_int_eq(dltcal_vnlog_next(v, &err), 1);
    double x;
    ck_assert_int_eq(dltcal_vnlog_number(v, 1, &x, &err), DLTCAL_OK);
    ck_assert(x == 2.5);
    ck_assert_str_eq(dltcal_vnlog_field(v, 2), "x");
    expect_error(dltcal_vnlog_number(v, 2, &x, &err), DLTCAL_EPARSE, &err, "t:3:", "'c'");
    ck_assert_int_eq(dltcal_vnlog_next(v, &err), 1);
    ck_assert_ptr_null(dltcal_vnlog_field(v, 0));
    expect_error(dltcal_vnlog_number(v, 0, &x, &err), DLTCAL_EPARSE, &err, "t:6:", "empty");
    ck_assert_int_eq(dltcal_vnlog_next(v, &err), 0);
    dltcal_vnlog_close(v);

    /* Rows with the wrong number of fields, and no legend. */
    static const char bad[] = "# a b\n1 2\n3\n";
    ck_assert_int_eq(dltcal_vnlog_open_text(bad, sizeof bad - 1, "bad.vnl", &v, &err), DLTCAL_OK);
    ck_assert_int_eq(dltcal_vnlog_next(v, &err), 1);
    expect_error(dltcal_vnlog_next(v, &err), DLTCAL_EPARSE, &err, "bad.vnl:3:", "1 fields");
    dltcal_vnlog_close(v);
    static const char nolegend[] = "1 2 3\n";
    expect_error(dltcal_vnlog_open_text(nolegend, sizeof nolegend - 1, "n.vnl", &v, &err),
                 DLTCAL_EPARSE, &err, "n.vnl:1:", "legend");
    expect_error(dltcal_vnlog_open_text("", 0, "empty.vnl", &v, &err), DLTCAL_EPARSE, &err,
                 "empty.vnl", "no legend");
    static const char inf[] = "# a\ninf\n1e999\nnan\n";
    ck_assert_int_eq(dltcal_vnlog_open_text(inf, sizeof inf - 1, "i", &v, &err), DLTCAL_OK);
    for (int line = 2; line <= 4; line++) {
        char where[16];
        snprintf(where, sizeof where, "i:%d:", line);
        ck_assert_int_eq(dltcal_vnlog_next(v, &err), 1);
        expect_error(dltcal_vnlog_number(v, 0, &x, &err), DLTCAL_EPARSE, &err, where, "finite");
    }
    dltcal_vnlog_close(v);
}
END_TEST

START_TEST(test_missing_files)
{
    dltcal_error err = {0};
    dltcal_vnlog *v;
    dltcal_model m;
    dltcal_layout l;
    dltcal_detections d;
    dltcal_views views;
    dltcal_projection P;
    unsigned w, h;
    const char *nope = "/nonexistent/file.vnl";
    expect_error(dltcal_vnlog_open(nope, &v, &err), DLTCAL_EIO, &err, nope, "No such file");
    expect_error(dltcal_model_read(nope, &m, &err), DLTCAL_EIO, &err, nope, NULL);
    expect_error(dltcal_layout_read(nope, &l, &err), DLTCAL_EIO, &err, nope, NULL);
    expect_error(dltcal_detections_read(nope, 0, &d, &err), DLTCAL_EIO, &err, nope, NULL);
    expect_error(dltcal_points_read(nope, &views, &err), DLTCAL_EIO, &err, nope, NULL);
    expect_error(dltcal_projection_read(nope, &P, &err), DLTCAL_EIO, &err, nope, NULL);
    expect_error(dltcal_image_size(nope, &w, &h, &err), DLTCAL_EIO, &err, nope, NULL);
    /* A directory is not readable as a file either. */
    make_tmpdir();
    expect_error(dltcal_vnlog_open(tmpdir, &v, &err), DLTCAL_EIO, &err, tmpdir, NULL);
    /* Writing where one cannot. */
    dltcal_camera cam = {1000, 1000, 0, 320, 240, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 1}};
    ck_assert_int_eq(dltcal_model_from_camera(&cam, 640, 480, &m, NULL), DLTCAL_OK);
    expect_error(dltcal_model_write("/nonexistent/dir/x.cameramodel", &m, NULL, &err),
                 DLTCAL_EIO, &err, "/nonexistent/dir/x.cameramodel", NULL);
    dltcal_model_free(&m);
}
END_TEST

START_TEST(test_model_round_trip)
{
    make_tmpdir();
    tu_rng r;
    tu_seed(&r, 80);
    for (int trial = 0; trial < 200; trial++) {
        dltcal_camera cam;
        double w, h;
        tu_random_camera(&r, 0, &cam, &w, &h);
        dltcal_model m, back;
        ck_assert_int_eq(dltcal_model_from_camera(&cam, (unsigned)w, (unsigned)h, &m, NULL),
                         DLTCAL_OK);
        char path[512];
        snprintf(path, sizeof path, "%s/m.cameramodel", tmpdir);
        dltcal_error err = {0};
        ck_assert_int_eq(dltcal_model_write(path, &m, "a test\nof comments", &err), DLTCAL_OK);
        ck_assert_int_eq(dltcal_model_read(path, &back, &err), DLTCAL_OK);
        ck_assert_str_eq(back.lensmodel, "LENSMODEL_PINHOLE");
        ck_assert_int_eq(back.nintrinsics, 4);
        for (int k = 0; k < 4; k++)
            ck_assert(back.intrinsics[k] == m.intrinsics[k]); /* every bit */
        for (int k = 0; k < 6; k++)
            ck_assert(back.extrinsics[k] == m.extrinsics[k]);
        ck_assert(back.imagersize[0] == m.imagersize[0] && back.imagersize[1] == m.imagersize[1]);
        dltcal_camera again;
        ck_assert_int_eq(dltcal_model_to_camera(&back, &again), DLTCAL_OK);
        ck_assert_msg(tu_camera_err(&again, &cam) <= 1e-14, "rodrigues round trip %g",
                      tu_camera_err(&again, &cam));
        dltcal_model_free(&m);
        dltcal_model_free(&back);
    }
    /* Rotations near pi keep their axis. */
    double rv[3] = {0, 3.14159265, 0}, R[3][3], r2[3];
    dltcal_rodrigues_to_matrix(rv, R);
    dltcal_matrix_to_rodrigues(R, r2);
    ck_assert(fabs(r2[0]) < 1e-9 && fabs(fabs(r2[1]) - 3.14159265) < 1e-7 && fabs(r2[2]) < 1e-9);
}
END_TEST

START_TEST(test_model_samples)
{
    const char *dir = DLTCAL_TESTDATA;
    static const char *const files[] = {
        "cam0.opencv8.cameramodel", "cam1.opencv8.cameramodel", "cam0.splined.cameramodel",
        "pinhole-narrow-yawed-left.cameramodel", "pinhole-narrow-yawed-right.cameramodel",
        "opencv8-0.cameramodel"};
    static const int counts[] = {12, 12, 356, 4, 4, 12};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/mrcal-samples/%s", dir, files[i]);
        dltcal_model m;
        dltcal_error err = {0};
        int st = dltcal_model_read(path, &m, &err);
        ck_assert_msg(st == DLTCAL_OK, "%s", err.message);
        ck_assert_int_eq(m.nintrinsics, counts[i]);
        dltcal_model_free(&m);
    }
    /* The published values of the real model. */
    char path[512];
    snprintf(path, sizeof path, "%s/mrcal-samples/opencv8-0.cameramodel", dir);
    dltcal_model m;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_model_read(path, &m, &err), DLTCAL_OK);
    ck_assert(m.intrinsics[0] == 2073.872915 && m.intrinsics[11] == 0.001407513313);
    ck_assert(m.imagersize[0] == 6016 && m.imagersize[1] == 4016);
    dltcal_model_free(&m);
}
END_TEST

/* Every way a model file can be wrong, named with file and line. */
START_TEST(test_model_rejects)
{
    static const struct {
        const char *what, *text, *where, *words;
        int status;
    } cases[] = {
        {"trailing garbage",
         "{'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1,1,1,1], 'extrinsics': "
         "[0,0,0,0,0,0], 'imagersize': [10, 10]}\nextra\n",
         "m:2:", "after the closing", DLTCAL_EPARSE},
        {"a duplicate key",
         "{\n'lensmodel': 'LENSMODEL_PINHOLE',\n'intrinsics': [1,1,1,1],\n"
         "'intrinsics': [1,1,1,1],\n'extrinsics': [0,0,0,0,0,0], 'imagersize': [10, 10]}\n",
         "m:4:", "duplicate key: intrinsics", DLTCAL_EPARSE},
        {"a missing key",
         "{'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1,1,1,1], 'imagersize': [10, 10]}\n",
         "m:", "no 'extrinsics'", DLTCAL_EPARSE},
        {"the wrong number of intrinsics",
         "{'lensmodel': 'LENSMODEL_OPENCV8',\n 'intrinsics': [1,1,1,1,0,0,0],\n"
         " 'extrinsics': [0,0,0,0,0,0], 'imagersize': [10, 10]}\n",
         "m:2:", "needs 12 intrinsics; the file gives 7", DLTCAL_EPARSE},
        {"a non-finite number",
         "{'lensmodel': 'LENSMODEL_PINHOLE',\n 'intrinsics': [1,nan,1,1],\n"
         " 'extrinsics': [0,0,0,0,0,0], 'imagersize': [10, 10]}\n",
         "m:2:", "non-finite number: nan", DLTCAL_EPARSE},
        {"an infinite number",
         "{'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1,1e999,1,1],\n"
         " 'extrinsics': [0,0,0,0,0,0], 'imagersize': [10, 10]}\n",
         "m:1:", "non-finite number: 1e999", DLTCAL_EPARSE},
        {"six extrinsics",
         "{'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1,1,1,1],\n"
         " 'extrinsics': [0,0,0,0,0], 'imagersize': [10, 10]}\n",
         "m:2:", "5 numbers, not 6", DLTCAL_EPARSE},
        {"an unknown lens model",
         "{'lensmodel': 'LENSMODEL_FISHEYE_9000', 'intrinsics': [1,1,1,1],\n"
         " 'extrinsics': [0,0,0,0,0,0], 'imagersize': [10, 10]}\n",
         "m:1:", "unknown lens model", DLTCAL_EUNSUPPORTED},
        {"no closing brace",
         "{'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1,1,1,1],\n", "m:", "ends",
         DLTCAL_EPARSE},
        {"deep nesting", "{'x': [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]}",
         "m:1:", "too deep", DLTCAL_EPARSE},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        dltcal_model m;
        dltcal_error err = {0};
        int st = dltcal_model_parse(cases[i].text, strlen(cases[i].text), "m", &m, &err);
        ck_assert_msg(st == cases[i].status, "%s: status %d: %s", cases[i].what, st, err.message);
        ck_assert_msg(strstr(err.message, cases[i].where) && strstr(err.message, cases[i].words),
                      "%s: the message '%s' should say '%s' and '%s'", cases[i].what,
                      err.message, cases[i].where, cases[i].words);
        ck_assert_ptr_null(m.intrinsics);
    }
}
END_TEST

START_TEST(test_projection_text)
{
    dltcal_projection P;
    dltcal_error err = {0};
    static const char ok[] = "# P\n1 0 0 0\n0 1 0 0 # row 2\n0 0 1 5\n";
    ck_assert_int_eq(dltcal_projection_parse(ok, sizeof ok - 1, "p", &P, &err), DLTCAL_OK);
    ck_assert(P.m[2][3] == 5 && P.m[1][1] == 1);
    /* 11 numbers are the DLT coefficients L1..L11, with P34 = 1. */
    static const char eleven[] = "1000 0 320 4 0 1000 240 5 0 0 0.5\n";
    ck_assert_int_eq(dltcal_projection_parse(eleven, sizeof eleven - 1, "p", &P, &err),
                     DLTCAL_OK);
    ck_assert(P.m[0][3] == 4 && P.m[1][3] == 5 && P.m[2][2] == 0.5 && P.m[2][3] == 1);
    static const char ten[] = "1 0 0 0 0 1 0 0 0 0\n";
    expect_error(dltcal_projection_parse(ten, sizeof ten - 1, "p", &P, &err),
                 DLTCAL_EPARSE, &err, "p:", "10 numbers");
    static const char nul[] = "1000 0 32\0" "0 0 0 1000 240 0 0 0 1 5";
    expect_error(dltcal_projection_parse(nul, sizeof nul - 1, "p", &P, &err),
                 DLTCAL_EPARSE, &err, "p:1:", "NUL byte");
    static const char thirteen[] = "1 0 0 0\n0 1 0 0\n0 0 1 5\n7\n";
    expect_error(dltcal_projection_parse(thirteen, sizeof thirteen - 1, "p", &P, &err),
                 DLTCAL_EPARSE, &err, "p:4:", "13th");
    static const char word[] = "1 0 0 0\n0 one 0 0\n0 0 1 5\n";
    expect_error(dltcal_projection_parse(word, sizeof word - 1, "p", &P, &err),
                 DLTCAL_EPARSE, &err, "p:2:", "'one'");
    static const char nan[] = "1 0 0 0 0 1 0 0 0 0 1 nan\n";
    expect_error(dltcal_projection_parse(nan, sizeof nan - 1, "p", &P, &err),
                 DLTCAL_EPARSE, &err, "p:1:", "not finite");
}
END_TEST

START_TEST(test_points_layout_detections)
{
    make_tmpdir();
    dltcal_error err = {0};
    dltcal_views views;
    const char *p = write_tmp("pts.vnl", "# image X Y Z u v\n"
                                         "a.png 0 0 0 1 2\nb.png 1 0 0 3 4\na.png 0 1 0 5 6\n");
    ck_assert_int_eq(dltcal_points_read(p, &views, &err), DLTCAL_OK);
    ck_assert_uint_eq(views.nviews, 2);
    ck_assert_str_eq(views.views[0].name, "a.png");
    ck_assert_uint_eq(views.views[0].n, 2);
    ck_assert(views.views[0].image[1].u == 5 && views.views[0].origin[1].line == 4);
    dltcal_views_free(&views);
    p = write_tmp("one.vnl", "# X Y Z u v\n0 0 0 1 2\n");
    ck_assert_int_eq(dltcal_points_read(p, &views, &err), DLTCAL_OK);
    ck_assert_uint_eq(views.nviews, 1);
    ck_assert_str_eq(views.views[0].name, "");
    dltcal_views_free(&views);
    p = write_tmp("nox.vnl", "# image Y Z u v\na 0 0 1 2\n");
    expect_error(dltcal_points_read(p, &views, &err), DLTCAL_EPARSE, &err, "nox.vnl", "'X'");
    p = write_tmp("badrow.vnl", "# X Y Z u v\n0 0 0 1 2\n0 0 0 1\n");
    expect_error(dltcal_points_read(p, &views, &err), DLTCAL_EPARSE, &err, "badrow.vnl:3:", NULL);

    /* Layouts. */
    dltcal_layout l;
    p = write_tmp("l.vnl", "# tag_id corner X Y Z\n3 1 1 0 0\n3 0 0 0 0\n");
    ck_assert_int_eq(dltcal_layout_read(p, &l, &err), DLTCAL_OK);
    ck_assert_ptr_nonnull(dltcal_layout_find(&l, 3, 1));
    ck_assert(dltcal_layout_find(&l, 3, 1)->X.x == 1);
    ck_assert_ptr_null(dltcal_layout_find(&l, 3, 2));
    dltcal_layout_free(&l);
    p = write_tmp("dup.vnl", "# tag_id corner X Y Z\n3 1 1 0 0\n4 0 0 0 0\n3 1 2 0 0\n");
    expect_error(dltcal_layout_read(p, &l, &err), DLTCAL_EPARSE, &err, "dup.vnl:4:",
                 "tag 3 corner 1 is given twice (also on line 2)");
    p = write_tmp("corner.vnl", "# tag_id corner X Y Z\n3 4 1 0 0\n");
    expect_error(dltcal_layout_read(p, &l, &err), DLTCAL_EPARSE, &err, "corner.vnl:2:", "0 to 3");

    /* Detections: summary rows, tag rows, the conversion to mrcal's pixels. */
    static const char *det_text =
        "# path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt ylt\n"
        "img.png 2 - - - - - - - - - - - - -\n"
        "img.png - 0 100 3 10.5 20.5 1 2 3 4 5 6 7 8\n"
        "img.png - 0 90 9 10.5 20.5 1 2 3 4 5 6 7 8\n"
        "empty.png 0 - - - - - - - - - - - - -\n";
    p = write_tmp("det.vnl", det_text);
    dltcal_detections d;
    ck_assert_int_eq(dltcal_detections_read(p, 0, &d, &err), DLTCAL_OK);
    ck_assert_uint_eq(d.nimages, 2);
    ck_assert_uint_eq(d.images[0].ntags, 2);
    ck_assert_uint_eq(d.images[1].ntags, 0);
    ck_assert(d.images[0].tags[0].centre.u == 10 && d.images[0].tags[0].p[3].v == 7.5);
    ck_assert(d.images[0].tags[0].line == 3);
    dltcal_detections_free(&d);
    ck_assert_int_eq(dltcal_detections_read(p, 1, &d, &err), DLTCAL_OK);
    ck_assert(d.images[0].tags[0].centre.u == 10.5); /* already mrcal's */

    /* The join: tag 9 is not in the layout (noted, not fatal); the empty
     * image still gets its (empty) view. */
    p = write_tmp("l2.vnl", "# tag_id corner X Y Z\n3 0 0 0 0\n3 1 1 0 0\n3 2 1 1 0\n3 3 0 1 0\n");
    ck_assert_int_eq(dltcal_layout_read(p, &l, &err), DLTCAL_OK);
    char *notes;
    ck_assert_int_eq(dltcal_views_from_detections(&d, &l, &views, &notes), DLTCAL_OK);
    ck_assert_uint_eq(views.nviews, 2);
    ck_assert_uint_eq(views.views[0].n, 4);
    ck_assert_uint_eq(views.views[1].n, 0);
    ck_assert_int_eq(views.views[0].origin[2].corner, 2);
    ck_assert_int_eq(views.views[0].origin[2].tag_id, 3);
    ck_assert_ptr_nonnull(notes);
    ck_assert_ptr_nonnull(strstr(notes, "tag 9 (line 4) is not in the layout"));
    dltcal_free(notes);
    dltcal_views_free(&views);
    dltcal_detections_free(&d);

    /* The same tag twice in one image: both left out, and said. */
    p = write_tmp("twice.vnl",
                  "# path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt ylt\n"
                  "i.png - 0 100 3 10 20 1 2 3 4 5 6 7 8\n"
                  "i.png - 0 100 3 50 20 1 2 3 4 5 6 7 8\n");
    ck_assert_int_eq(dltcal_detections_read(p, 0, &d, &err), DLTCAL_OK);
    ck_assert_int_eq(dltcal_views_from_detections(&d, &l, &views, &notes), DLTCAL_OK);
    ck_assert_uint_eq(views.views[0].n, 0);
    ck_assert_ptr_nonnull(strstr(notes, "tag 3 is detected twice (lines 2 and 3)"));
    dltcal_free(notes);
    dltcal_views_free(&views);
    dltcal_detections_free(&d);
    dltcal_layout_free(&l);

    /* Malformed detection rows. */
    p = write_tmp("baddet.vnl",
                  "# path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt ylt\n"
                  "i.png - 0 100 3 10 20 1 2 3 4 5 6 7 x\n");
    expect_error(dltcal_detections_read(p, 0, &d, &err), DLTCAL_EPARSE, &err, "baddet.vnl:2:",
                 "'ylt'");
    p = write_tmp("nocol.vnl", "# path id\ni.png 3\n");
    expect_error(dltcal_detections_read(p, 0, &d, &err), DLTCAL_EPARSE, &err, "nocol.vnl",
                 "apriltag --vnlog");
}
END_TEST

START_TEST(test_image_size)
{
    make_tmpdir();
    dltcal_error err = {0};
    unsigned w, h;
    const char *p = write_tmp("a.pgm", "P5\n# c\n640 480\n255\n");
    ck_assert_int_eq(dltcal_image_size(p, &w, &h, &err), DLTCAL_OK);
    ck_assert(w == 640 && h == 480);
    p = write_tmp("t.txt", "hello");
    expect_error(dltcal_image_size(p, &w, &h, &err), DLTCAL_EUNSUPPORTED, &err, "t.txt", "PNG");
}
END_TEST

/* Real photographs: JPEGs of OpenCV's and AprilTag's (tests/data), a
 * PNG of Bouguet's (../shared/data, optional). */
static void size_is(const char *path, unsigned want_w, unsigned want_h)
{
    dltcal_error err = {0};
    unsigned w, h;
    ck_assert_msg(dltcal_image_size(path, &w, &h, &err) == DLTCAL_OK, "%s", err.message);
    ck_assert_msg(w == want_w && h == want_h, "%s: %u x %u", path, w, h);
}

START_TEST(test_image_size_real)
{
    size_is(DLTCAL_TESTDATA "/opencv-left/left01.jpg", 640, 480);
    size_is(DLTCAL_TESTDATA "/apriltag-test/34085369442_304b6bafd9_c.jpg", 799, 533);
}
END_TEST

START_TEST(test_image_size_real_png)
{
    size_is(tu_data("bouguet-calib-example/Image1.png"), 640, 480);
}
END_TEST

START_TEST(test_detector)
{
    dltcal_error err = {0};
    dltcal_detector *d;
    dltcal_detect_options opt = {0};
    opt.family = "tag99h99";
    expect_error(dltcal_detector_create(&opt, &d, &err), DLTCAL_EUNSUPPORTED, &err, "detect",
                 "unknown tag family 'tag99h99'");
    opt.family = NULL;
    opt.decimate = 0.5;
    expect_error(dltcal_detector_create(&opt, &d, &err), DLTCAL_EINVAL, &err, "detect",
                 "decimate");
    ck_assert_int_eq(dltcal_detector_create(NULL, &d, &err), DLTCAL_OK);
    dltcal_tag_image img;
    expect_error(dltcal_detector_detect(d, "/nonexistent.png", &img, &err), DLTCAL_EIO, &err,
                 "/nonexistent.png", "cannot open");
    make_tmpdir();
    const char *p = write_tmp("junk.png", "not an image at all");
    expect_error(dltcal_detector_detect(d, p, &img, &err), DLTCAL_EIO, &err, "junk.png",
                 "cannot decode");
    dltcal_detector_free(d);
}
END_TEST

/* Out of memory is a status, not a crash: the address space is capped in
 * a child, then a large vnlog is read. (Not run under ASan, which needs
 * terabytes of address space of its own.) */
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
START_TEST(test_out_of_memory)
{
    make_tmpdir();
    char path[512];
    snprintf(path, sizeof path, "%s/big.vnl", tmpdir);
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs("# image X Y Z u v\n", f);
    for (int i = 0; i < 1000000; i++)
        fprintf(f, "image%d.png %d 0 0 1 2\n", i % 50000, i);
    fclose(f);
    /* 24 MiB of address space beyond what the process has now; the file
     * alone is 30 MiB. */
    long pages = 0;
    FILE *statm = fopen("/proc/self/statm", "r");
    ck_assert_ptr_nonnull(statm);
    ck_assert_int_eq(fscanf(statm, "%ld", &pages), 1);
    fclose(statm);
    rlim_t cap = (rlim_t)pages * (rlim_t)sysconf(_SC_PAGESIZE) + (24u << 20);
    struct rlimit lim = {cap, cap};
    ck_assert_int_eq(setrlimit(RLIMIT_AS, &lim), 0);
    dltcal_views views;
    dltcal_error err = {0};
    int st = dltcal_points_read(path, &views, &err);
    ck_assert_msg(st == DLTCAL_ENOMEM, "status %d: %s", st, err.message);
    ck_assert_ptr_nonnull(strstr(err.message, "out of memory"));
}
END_TEST
#endif

/* mrcal's corners: the grid, the weights 2^-level, the missing corners,
 * the images without a board, and the errors. */
START_TEST(test_corners)
{
    make_tmpdir();
    dltcal_views v;
    dltcal_error err = {0};
    const char *p = write_tmp("corners.vnl",
                              "## mrgingham\n# filename x y level\n"
                              "a.png 10 20 0\na.png 30 21 1\na.png 50 22 -\n"
                              "a.png 11 40 0\na.png - - -\na.png 52 43 2\n"
                              "b.png - - -\n"
                              "c.png 12 20 0\nc.png 35 25 0\nc.png 55 30 0\n"
                              "c.png 12 45 -1\nc.png 36 50 0\nc.png -1 55 0\n");
    ck_assert_int_eq(dltcal_corners_read(p, 0.5, 3, 2, &v, &err), DLTCAL_OK);
    ck_assert_uint_eq(v.nviews, 2); /* b.png has no board */
    ck_assert_str_eq(v.views[0].name, "a.png");
    ck_assert_uint_eq(v.views[0].n, 4);
    ck_assert_uint_eq(v.views[1].n, 4);
    ck_assert(v.views[0].weight[0] == 1 && v.views[0].weight[1] == 0.5 &&
              v.views[0].weight[3] == 0.25);
    /* Corner 5 of a.png: row 1, column 2. */
    ck_assert(v.views[0].world[3].x == 1.0 && v.views[0].world[3].y == 0.5 &&
              v.views[0].world[3].z == 0);
    ck_assert(v.views[0].image[3].u == 52 && v.views[0].image[3].v == 43);
    ck_assert_int_eq(v.views[0].origin[3].corner, 5);
    ck_assert_int_eq(v.views[0].origin[3].line, 8);
    dltcal_views_free(&v);
    /* Without the level column every weight is 1. */
    p = write_tmp("nolevel.vnl", "# filename x y\na.png 1 2\na.png 3 4\n");
    ck_assert_int_eq(dltcal_corners_read(p, 1, 2, 1, &v, &err), DLTCAL_OK);
    ck_assert(v.views[0].n == 2 && v.views[0].weight[1] == 1);
    dltcal_views_free(&v);

    p = write_tmp("short.vnl", "# filename x y level\na.png 1 2 0\na.png 3 4 0\n");
    expect_error(dltcal_corners_read(p, 1, 3, 1, &v, &err), DLTCAL_EPARSE, &err, "short.vnl:2:",
                 "has 2 corner rows, but the board has 3");
    p = write_tmp("twice.vnl", "# filename x y\na.png 1 2\nb.png 3 4\na.png 5 6\n");
    expect_error(dltcal_corners_read(p, 1, 1, 1, &v, &err), DLTCAL_EPARSE, &err, "twice.vnl:4:",
                 "appears twice");
    p = write_tmp("long.vnl", "# filename x y\na.png 1 2\na.png 3 4\n");
    expect_error(dltcal_corners_read(p, 1, 1, 1, &v, &err), DLTCAL_EPARSE, &err, "long.vnl:3:",
                 "more than the board's 1");
    p = write_tmp("legend.vnl", "# image u v\na.png 1 2\n");
    expect_error(dltcal_corners_read(p, 1, 1, 1, &v, &err), DLTCAL_EPARSE, &err, "legend.vnl",
                 "filename x y");
    expect_error(dltcal_corners_read(p, 0, 1, 1, &v, &err), DLTCAL_EINVAL, &err, "legend.vnl",
                 "positive spacing");
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("workflow");
    TCase *tc = tcase_create("files");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_vnlog);
    tcase_add_test(tc, test_missing_files);
    tcase_add_test(tc, test_model_round_trip);
    tcase_add_test(tc, test_model_samples);
    tcase_add_test(tc, test_model_rejects);
    tcase_add_test(tc, test_projection_text);
    tcase_add_test(tc, test_points_layout_detections);
    tcase_add_test(tc, test_image_size);
    tcase_add_test(tc, test_image_size_real);
    tu_add_test_if(tc, test_image_size_real_png, tu_data("bouguet-calib-example/Image1.png"),
                   "a PNG photograph");
    tcase_add_test(tc, test_detector);
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    tu_skip("test_out_of_memory: the sanitizers' allocators need far more address space "
            "than the limit it sets");
#else
    tcase_add_test(tc, test_out_of_memory);
#endif
    tcase_add_test(tc, test_corners);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
