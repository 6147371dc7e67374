/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_formats.c: the other programs' camera files (OpenCV, ROS, COLMAP,
 * Kalibr, Anipose): round trips bit for bit, the refusals of the writers,
 * and the readers' errors on broken and hostile input. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static char dir[] = "/tmp/check_formats.XXXXXX";
static char path[256], images[256];

static void setup(void)
{
    strcpy(dir, "/tmp/check_formats.XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/file", dir);
    snprintf(images, sizeof images, "%s/images.txt", dir);
}

static void teardown(void)
{
    char cmd[64];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    ck_assert_int_eq(system(cmd), 0);
}

/* Write len bytes of text to p. */
static void put(const char *p, const char *text, size_t len)
{
    FILE *f = fopen(p, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(text, 1, len, f), len);
    ck_assert_int_eq(fclose(f), 0);
}

/* A camera of lens model m with numbers that %.6g would not keep. */
static dltcal_xcamera camera(tu_rng *r, dltcal_lensmodel m, const char *name)
{
    dltcal_xcamera c;
    memset(&c, 0, sizeof c);
    snprintf(c.name, sizeof c.name, "%s", name);
    c.lens.lensmodel = m;
    c.lens.p[0] = tu_uniform(r, 800, 1200);
    c.lens.p[1] = tu_uniform(r, 800, 1200);
    c.lens.p[2] = tu_uniform(r, 600, 680);
    c.lens.p[3] = tu_uniform(r, 440, 520);
    for (int k = 4; k < dltcal_lensmodel_nparams(m); k++)
        c.lens.p[k] = tu_uniform(r, -0.05, 0.05);
    for (int k = 0; k < 6; k++)
        c.rt[k] = tu_uniform(r, -0.5, 0.5);
    c.imagersize[0] = 1280;
    c.imagersize[1] = 960;
    return c;
}

typedef int (*importer)(const char *, size_t *, dltcal_xcamera **, dltcal_error *);

/* The lens and image size of a and b are the same doubles. */
static void same_lens(const dltcal_xcamera *a, const dltcal_xcamera *b)
{
    ck_assert_int_eq(a->lens.lensmodel, b->lens.lensmodel);
    ck_assert(memcmp(a->lens.p, b->lens.p, sizeof a->lens.p) == 0);
    ck_assert_uint_eq(a->imagersize[0], b->imagersize[0]);
    ck_assert_uint_eq(a->imagersize[1], b->imagersize[1]);
}

static int colmap_in(const char *p, size_t *n, dltcal_xcamera **c, dltcal_error *e)
{
    return dltcal_colmap_read(p, images, n, c, e);
}

/* export -> import: the lens bit for bit, the pose where the format has it. */
START_TEST(test_round_trips)
{
    tu_rng r;
    tu_seed(&r, 13);
    for (int m = DLTCAL_LENS_PINHOLE; m <= DLTCAL_LENS_OPENCV8; m++) {
        dltcal_xcamera c[2] = {camera(&r, (dltcal_lensmodel)m, "a"),
                               camera(&r, (dltcal_lensmodel)m, "b")}, *back;
        dltcal_error e = {0};
        size_t n;
        for (int xml = 0; xml <= 1; xml++) {
            ck_assert_int_eq(dltcal_opencv_write(path, c, 0.5, xml, &e), DLTCAL_OK);
            ck_assert_int_eq(dltcal_opencv_read(path, &n, &back, &e), DLTCAL_OK);
            ck_assert_uint_eq(n, 1);
            same_lens(&c[0], back);
            dltcal_free(back);
        }
        ck_assert_int_eq(dltcal_ros_write(path, c, &e), DLTCAL_OK);
        ck_assert_int_eq(dltcal_ros_read(path, &n, &back, &e), DLTCAL_OK);
        same_lens(&c[0], back);
        ck_assert_str_eq(back->name, "a");
        dltcal_free(back);
        ck_assert_int_eq(dltcal_colmap_write(path, images, 2, c, &e), DLTCAL_OK);
        ck_assert_int_eq(colmap_in(path, &n, &back, &e), DLTCAL_OK);
        ck_assert_uint_eq(n, 2);
        for (size_t i = 0; i < 2; i++) {
            same_lens(&c[i], &back[i]);
            for (int k = 0; k < 6; k++)
                ck_assert(fabs(back[i].rt[k] - c[i].rt[k]) <= 1e-14);
        }
        dltcal_free(back);
        if (m <= DLTCAL_LENS_OPENCV5) {
            ck_assert_int_eq(dltcal_anipose_write(path, 2, c, &e), DLTCAL_OK);
            ck_assert_int_eq(dltcal_anipose_read(path, &n, &back, &e), DLTCAL_OK);
            ck_assert_uint_eq(n, 2);
            ck_assert(memcmp(back[1].rt, c[1].rt, sizeof c[1].rt) == 0);
            same_lens(&c[1], &back[1]);
            dltcal_free(back);
        }
        if (m <= DLTCAL_LENS_OPENCV4) {
            ck_assert_int_eq(dltcal_kalibr_write(path, 2, c, &e), DLTCAL_OK);
            ck_assert_int_eq(dltcal_kalibr_read(path, &n, &back, &e), DLTCAL_OK);
            ck_assert_uint_eq(n, 2);
            same_lens(&c[1], &back[1]);
            dltcal_free(back);
        }
    }
}
END_TEST

/* Kalibr's chain: cam0 at the origin, cam1's pose through T_cn_cnm1. */
START_TEST(test_kalibr_chain)
{
    tu_rng r;
    tu_seed(&r, 14);
    dltcal_xcamera c[3] = {camera(&r, DLTCAL_LENS_OPENCV4, "a"),
                           camera(&r, DLTCAL_LENS_OPENCV4, "b"),
                           camera(&r, DLTCAL_LENS_PINHOLE, "c")}, *back;
    memset(c[0].rt, 0, sizeof c[0].rt);
    dltcal_error e = {0};
    size_t n;
    ck_assert_int_eq(dltcal_kalibr_write(path, 3, c, &e), DLTCAL_OK);
    ck_assert_int_eq(dltcal_kalibr_read(path, &n, &back, &e), DLTCAL_OK);
    ck_assert_uint_eq(n, 3);
    ck_assert_str_eq(back[2].name, "cam2");
    for (size_t i = 0; i < 3; i++)
        for (int k = 0; k < 6; k++)
            ck_assert(fabs(back[i].rt[k] - c[i].rt[k]) <= 1e-12);
    dltcal_free(back);
}
END_TEST

/* What a format cannot hold is refused by name, and nothing is written. */
START_TEST(test_refused)
{
    tu_rng r;
    tu_seed(&r, 15);
    dltcal_xcamera c = camera(&r, DLTCAL_LENS_OPENCV4, "a");
    dltcal_error e = {0};
    c.lens.p[DLTCAL_PARAM_SKEW] = 0.25;
    int st[5] = {dltcal_opencv_write(path, &c, NAN, 0, &e), dltcal_ros_write(path, &c, &e),
                 dltcal_colmap_write(path, images, 1, &c, &e),
                 dltcal_kalibr_write(path, 1, &c, &e), dltcal_anipose_write(path, 1, &c, &e)};
    for (int i = 0; i < 5; i++)
        ck_assert_int_eq(st[i], DLTCAL_EUNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(e.message, "skew of 0.25"));
    ck_assert_int_ne(access(path, F_OK), 0);
    ck_assert_int_ne(access(images, F_OK), 0);
    dltcal_model m;
    ck_assert_int_eq(dltcal_xcamera_to_model(&c, &m, &e), DLTCAL_EUNSUPPORTED);
    c = camera(&r, DLTCAL_LENS_OPENCV5, "a");
    ck_assert_int_eq(dltcal_kalibr_write(path, 1, &c, &e), DLTCAL_EUNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(e.message, "LENSMODEL_OPENCV5"));
    c = camera(&r, DLTCAL_LENS_OPENCV8, "a");
    ck_assert_int_eq(dltcal_anipose_write(path, 1, &c, &e), DLTCAL_EUNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(e.message, "LENSMODEL_OPENCV8"));
    c.lens.p[5] = NAN;
    ck_assert_int_eq(dltcal_opencv_write(path, &c, NAN, 1, &e), DLTCAL_EINVAL);
    ck_assert_ptr_nonnull(strstr(e.message, "non-finite k2"));
    c = camera(&r, DLTCAL_LENS_OPENCV4, "two words");
    ck_assert_int_eq(dltcal_colmap_write(path, images, 1, &c, &e), DLTCAL_EINVAL);
    ck_assert_ptr_nonnull(strstr(e.message, "one word"));
    ck_assert_int_ne(access(path, F_OK), 0);
    ck_assert_int_eq(dltcal_kalibr_write(path, 0, &c, &e), DLTCAL_EINVAL);
}
END_TEST

#define CV_HEAD "%YAML 1.1\n---\nimage_width: 640\nimage_height: 480\n"
#define CV_K "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n" \
             "  data: [500.0, 0, 320, 0, 500, 240, 0, 0, 1]\n"
#define CV_D "distortion_coefficients: !!opencv-matrix\n  rows: 5\n  cols: 1\n  dt: d\n" \
             "  data: [0.1, 0, 0, 0, 0]\n"
#define XML_HEAD "<?xml version=\"1.0\"?>\n<opencv_storage>\n"
#define XML_SIZE "<image_width>640</image_width>\n<image_height>480</image_height>\n"
#define XML_MAT(name, rows, cols, dt, data) \
    "<" name " type_id=\"opencv-matrix\">\n  <rows>" rows "</rows>\n  <cols>" cols \
    "</cols>\n  <dt>" dt "</dt>\n  <data>\n    " data "</data></" name ">\n"
#define XML_K XML_MAT("camera_matrix", "3", "3", "d", "500. 0. 320. 0. 500. 240. 0. 0. 1.")
#define XML_D XML_MAT("distortion_coefficients", "5", "1", "d", "1.0e-01 0. 0. 0. 0.")
#define XML_END "</opencv_storage>\n"
#define XML_GOOD XML_HEAD XML_SIZE XML_K XML_D XML_END
#define ROS_D "distortion_model: plumb_bob\n" \
              "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0.1, 0, 0, 0, 0]\n"
#define KALIBR_CAM "  camera_model: pinhole\n  intrinsics: [500.0, 500.0, 320.0, 240.0]\n" \
                   "  distortion_model: radtan\n  distortion_coeffs: [0.1, 0, 0, 0]\n" \
                   "  resolution: [640, 480]\n"
#define KALIBR0 "cam0:\n" KALIBR_CAM
#define ANI "[cam_0]\nname = \"a\"\nsize = [640, 480]\n" \
            "matrix = [[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]]\n" \
            "distortions = [0.1, 0.0, 0.0, 0.0, 0.0]\n"
#define ANI_RT "rotation = [0.1, 0.2, 0.3]\ntranslation = [1.0, 2.0, 3.0]\n"
#define COLMAP_CAM "1 OPENCV 640 480 500 500 320.5 240.5 0.1 0 0 0\n"
#define COLMAP_IMG "1 1 0 0 0 0 0 0 1 a.png\n\n"

/* A broken file, its format, and what the message must say. */
static const struct {
    importer read;
    const char *text;
    int status;
    const char *says;
} broken[] = {
    {dltcal_opencv_read, CV_HEAD CV_K CV_D, DLTCAL_OK, ""},
    {dltcal_opencv_read, "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n" CV_K CV_D,
     DLTCAL_OK, ""},
    {dltcal_opencv_read, CV_HEAD CV_D, DLTCAL_EPARSE, "no 'camera_matrix'"},
    {dltcal_opencv_read, CV_HEAD CV_K CV_D CV_D, DLTCAL_EPARSE, "twice"},
    {dltcal_opencv_read, CV_HEAD CV_K, DLTCAL_EPARSE, "no 'distortion_coefficients'"},
    {dltcal_opencv_read, CV_HEAD "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n"
     "  data: [500.0, 0, 320, 0, 500, 240, 0, 0]\n" CV_D, DLTCAL_EPARSE, "but 8 numbers"},
    {dltcal_opencv_read, CV_HEAD "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n"
     "  data: [500.0, 0, 320, 0, 500, 240, 0, 1, 1]\n" CV_D, DLTCAL_EPARSE, "not [fx s cx"},
    {dltcal_opencv_read, CV_HEAD "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n"
     "  data: [nan, 0, 320, 0, 500, 240, 0, 0, 1]\n" CV_D, DLTCAL_EPARSE, "not a finite"},
    {dltcal_opencv_read, CV_HEAD CV_K "distortion_coefficients:\n  rows: 6\n  cols: 1\n"
     "  data: [0, 0, 0, 0, 0, 1]\n", DLTCAL_EUNSUPPORTED, "6 of them"},
    {dltcal_opencv_read, "%YAML 1.1\n---\nimage_width: 1e20\nimage_height: 480\n" CV_K CV_D,
     DLTCAL_EPARSE, "image_width: not a positive whole number"},
    {dltcal_opencv_read, CV_HEAD "camera_matrix: [1, 2", DLTCAL_EPARSE, "not YAML"},
    {dltcal_opencv_read, "", DLTCAL_EPARSE, "expected a mapping"},
    {dltcal_opencv_read, "- 1\n- 2\n", DLTCAL_EPARSE, "expected a mapping"},
    {dltcal_opencv_read, CV_HEAD CV_K "distortion_coefficients: !!opencv-matrix\n  rows: 14\n"
     "  cols: 1\n  dt: d\n  data: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]\n",
     DLTCAL_EUNSUPPORTED, "14 of them (dltcal reads 0, 4, 5 or 8; no dltcal lens model"},
    {dltcal_opencv_read, XML_GOOD, DLTCAL_OK, ""},
    {dltcal_opencv_read, "<opencv_storage>" XML_K XML_SIZE XML_D "</opencv_storage>", DLTCAL_OK,
     ""},
    {dltcal_opencv_read, XML_HEAD "<!-- writeComment()\n-->" XML_SIZE XML_K "<!-- k3 -->"
     XML_D XML_END, DLTCAL_OK, ""},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_MAT("distortion_coefficients", "5", "1",
     "d", "0.1 <!-- 0.2 --> 0 0 0 0") XML_END, DLTCAL_EPARSE,
     ":16: not OpenCV's XML: a comment inside text"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_MAT("distortion_coefficients", "5", "1",
     "d", "\n<!-- x -->\n0.1 0 0 0 0") XML_END, DLTCAL_EPARSE,
     ":18: not OpenCV's XML: text and elements mixed"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K "<!-- a -- b -->" XML_D XML_END, DLTCAL_EPARSE,
     ":11: not OpenCV's XML: '--' inside a comment"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K "<!-- a " XML_D XML_END, DLTCAL_EPARSE,
     ":11: not OpenCV's XML: an unterminated comment"},
    {dltcal_opencv_read, "<!-- c -->" XML_HEAD XML_SIZE XML_K XML_D XML_END, DLTCAL_EPARSE,
     ":1: not OpenCV's XML: a comment outside <opencv_storage>"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_MAT("distortion_coefficients", "5", "1",
     "d", "<![CDATA[0.1 0 0 0 0]]>") XML_END, DLTCAL_EPARSE, ":16: not OpenCV's XML: a CDATA"},
    {dltcal_opencv_read, "<?xml version=\"1.0\"?>\n<!DOCTYPE a [<!ENTITY k \"0.1\">]>\n"
     "<opencv_storage>" XML_SIZE XML_K XML_D XML_END, DLTCAL_EPARSE, ":2: not OpenCV's XML: a DOCTYPE"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_MAT("distortion_coefficients", "5", "1",
     "d", "&#49; 0 0 0 0") XML_END, DLTCAL_EPARSE, ":16: not OpenCV's XML: an entity"},
    {dltcal_opencv_read, XML_HEAD "<?php x ?>" XML_SIZE XML_K XML_D XML_END, DLTCAL_EPARSE,
     ":3: not OpenCV's XML: a processing instruction"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_MAT("distortion_coefficients", "5", "1",
     "d", "1e999 0 0 0 0") XML_END, DLTCAL_EPARSE, ":16: distortion_coefficients: not a finite number (number 1)"},
    {dltcal_opencv_read, XML_HEAD "<image_width>99999999999999999999</image_width>\n"
     "<image_height>480</image_height>\n" XML_K XML_D XML_END, DLTCAL_EPARSE,
     ":3: image_width: not a positive whole number"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_D XML_D XML_END, DLTCAL_EPARSE,
     ":17: 'distortion_coefficients' twice"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE "<image_width>640</image_width>\n" XML_K XML_D XML_END,
     DLTCAL_EPARSE, ":5: 'image_width' twice"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_MAT("camera_matrix", "3", "3", "f",
     "500. 0. 320. 0. 500. 240. 0. 0. 1.") XML_D XML_END, DLTCAL_EPARSE,
     ":8: camera_matrix: dt is not d"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_MAT("camera_matrix", "3", "2", "d",
     "500. 0. 320. 0. 500. 240. 0. 0. 1.") XML_D XML_END, DLTCAL_EPARSE,
     ":9: camera_matrix: 3 x 2, but 9 numbers"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_MAT("camera_matrix", "3", "3", "d",
     "500. 0. 320. 0. 500. 240. 0. 0. 1. 7") XML_D XML_END, DLTCAL_EPARSE,
     ":10: camera_matrix: more than 9 numbers"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_MAT("distortion_coefficients", "12", "1",
     "d", "0 0 0 0 0 0 0 0 0 0 0 1") XML_END, DLTCAL_EUNSUPPORTED,
     ":11: distortion_coefficients: 12 of them (dltcal reads 0, 4, 5 or 8; no dltcal lens model"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_MAT("distortion_coefficients", "1", "6",
     "d", "0 0 0 0 0 1") XML_END, DLTCAL_EUNSUPPORTED, "6 of them"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_END, DLTCAL_EPARSE,
     ":2: opencv_storage: no 'distortion_coefficients'"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE "<camera_matrix>\n  <rows>3</rows></camera_matrix>\n"
     XML_D XML_END, DLTCAL_EPARSE, ":5: camera_matrix: not type_id=\"opencv-matrix\""},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_D "<x a=\"1\">2</x>" XML_END, DLTCAL_EPARSE,
     ":17: not OpenCV's XML: an attribute other than one type_id"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_D "<x>1<y>2</y></x>" XML_END, DLTCAL_EPARSE,
     ":17: not OpenCV's XML: text and elements mixed"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_D "<x><y>2</y></z>" XML_END, DLTCAL_EPARSE,
     ":17: not OpenCV's XML: an end tag that does not match"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_K XML_D
     "<a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a>1</a></a></a></a></a></a></a></a></a></a>"
     "</a></a></a></a></a></a>" XML_END, DLTCAL_EPARSE, "nested too deep"},
    {dltcal_opencv_read, XML_GOOD "<opencv_storage></opencv_storage>\n", DLTCAL_EPARSE,
     ":18: not OpenCV's XML: more after </opencv_storage>"},
    {dltcal_opencv_read, "<?xml version=\"1.1\"?>\n<opencv_storage>" XML_SIZE XML_K XML_D XML_END,
     DLTCAL_EPARSE, ":1: not OpenCV's XML: <?xml ...?> without version=\"1.0\""},
    {dltcal_opencv_read, "<opencv_storage_x>" XML_SIZE XML_K XML_D "</opencv_storage_x>",
     DLTCAL_EPARSE, ":1: not OpenCV's XML: expected <opencv_storage>"},
    {dltcal_opencv_read, "<camera_matrix/>", DLTCAL_EPARSE, ":1: not OpenCV's XML: expected <opencv_storage>"},
    {dltcal_ros_read, "image_width: 640\nimage_height: 480\n" CV_K ROS_D, DLTCAL_OK, ""},
    {dltcal_ros_read, "image_width: 640\nimage_height: 480\n" CV_K
     "distortion_model: equidistant\n" CV_D, DLTCAL_EUNSUPPORTED, "'equidistant'"},
    {dltcal_kalibr_read, KALIBR0, DLTCAL_OK, ""},
    {dltcal_kalibr_read, "cam0:\n  camera_model: omni\n", DLTCAL_EUNSUPPORTED, "'omni'"},
    {dltcal_kalibr_read, KALIBR0 "cam1:\n" KALIBR_CAM, DLTCAL_EPARSE, "no 'T_cn_cnm1'"},
    {dltcal_kalibr_read, KALIBR0 "cam1:\n  T_cn_cnm1:\n  - [2, 0, 0, 0]\n  - [0, 1, 0, 0]\n"
     "  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n" KALIBR_CAM, DLTCAL_EPARSE, "not a 4x4 rigid"},
    {dltcal_kalibr_read, "cam0: 3\n", DLTCAL_EPARSE, "expected a mapping"},
    {dltcal_anipose_read, ANI ANI_RT "[metadata]\nadjusted = false\nerror = 0.5\n",
     DLTCAL_OK, ""},
    {dltcal_anipose_read, ANI, DLTCAL_EPARSE, "no 'rotation'"},
    {dltcal_anipose_read, ANI ANI_RT "rotation = [0, 0, 0]\n", DLTCAL_EPARSE, "twice"},
    {dltcal_anipose_read, ANI "rotation = [inf, 0, 0]\n", DLTCAL_EPARSE, "not a finite"},
    {dltcal_anipose_read, "[cam_0]\nname = \"a\n", DLTCAL_EPARSE, "unterminated string"},
    {dltcal_anipose_read, "[[cam]]\n", DLTCAL_EPARSE, "arrays of tables"},
    {dltcal_anipose_read, "[cam_0]\na.b = 1\n", DLTCAL_EPARSE, "dotted keys"},
    {dltcal_anipose_read, "[cam_0]\nx = [[[1]]]\n", DLTCAL_EPARSE, "nested too deep"},
    {dltcal_anipose_read, "[cam_0]\nx = [1, 2\n", DLTCAL_EPARSE, "expected ',' or ']'"},
    {dltcal_anipose_read, ANI ANI_RT "x = 1 2\n", DLTCAL_EPARSE, "more after the value"},
    {dltcal_anipose_read, "# nothing\n", DLTCAL_EPARSE, "no camera table"},
    {colmap_in, COLMAP_CAM, DLTCAL_OK, ""},
    {colmap_in, "1 SIMPLE_RADIAL_FISHEYE 640 480 1 2 3 4\n", DLTCAL_EUNSUPPORTED,
     "a camera model dltcal does not read"},
    {colmap_in, "1 OPENCV 640 480 500 500 320.5\n", DLTCAL_EPARSE, "takes 8 parameters; 3"},
    {colmap_in, COLMAP_CAM COLMAP_CAM, DLTCAL_EPARSE, "CAMERA_ID 1 twice"},
    {colmap_in, "1 PINHOLE 0 480 500 500 320 240\n", DLTCAL_EPARSE, "positive integers"},
    {colmap_in, "1 PINHOLE 640 480 500 x 320 240\n", DLTCAL_EPARSE, "field 6: not a finite"},
    {colmap_in, "# only a comment\n", DLTCAL_EPARSE, "no camera"},
    /* issue 22, item 13: impossible focal lengths, each format */
    {dltcal_opencv_read, CV_HEAD "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n"
     "  data: [0, 0, 320, 0, 500, 240, 0, 0, 1]\n" CV_D, DLTCAL_EPARSE,
     "camera 1 (): fx 0, fy 500: a focal length must be positive"},
    {dltcal_opencv_read, XML_HEAD XML_SIZE XML_MAT("camera_matrix", "3", "3", "d",
     "500. 0. 320. 0. -500. 240. 0. 0. 1.") XML_D XML_END, DLTCAL_EPARSE, "fy -500"},
    {dltcal_ros_read, "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n"
     "  cols: 3\n  data: [-1, 0, 320, 0, 500, 240, 0, 0, 1]\n" ROS_D, DLTCAL_EPARSE, "fx -1"},
    {colmap_in, "1 PINHOLE 640 480 0 500 320 240\n", DLTCAL_EPARSE, "fx 0, fy 500"},
    {colmap_in, "1 SIMPLE_PINHOLE 640 480 -7 320 240\n", DLTCAL_EPARSE, "fx -7, fy -7"},
    {dltcal_anipose_read, "[cam_0]\nname = \"a\"\nsize = [640, 480]\n"
     "matrix = [[-500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]]\n"
     "distortions = [0.1, 0.0, 0.0, 0.0, 0.0]\n" ANI_RT, DLTCAL_EPARSE, "fx -500"},
    {dltcal_kalibr_read, "cam0:\n  camera_model: pinhole\n  intrinsics: [0.0, 500.0, 320.0, "
     "240.0]\n  distortion_model: radtan\n  distortion_coeffs: [0.1, 0, 0, 0]\n"
     "  resolution: [640, 480]\n", DLTCAL_EPARSE, "fx 0, fy 500"},
    /* issue 22, item 17: control characters in a camera's name */
    {dltcal_ros_read, "image_width: 640\nimage_height: 480\n" CV_K ROS_D
     "camera_name: \"\\e[2Jcam\"\n", DLTCAL_EPARSE, "camera 1: a control character in its name"},
    {dltcal_ros_read, "image_width: 640\nimage_height: 480\n" CV_K ROS_D
     "camera_name: \"cam\\nfake line\"\n", DLTCAL_EPARSE, "a control character"},
    {dltcal_anipose_read, "[cam_0]\nname = \"\\u001b[31mred\"\nsize = [640, 480]\n"
     "matrix = [[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]]\n"
     "distortions = [0.1, 0.0, 0.0, 0.0, 0.0]\n" ANI_RT, DLTCAL_EPARSE, "a control character"},
    {colmap_in, "1 PINHOLE 640 480 500 500 320 240\n", DLTCAL_OK, ""},
    /* issue 23, item 7: every TOML basic-string escape (python3-toml writes \t) */
    {dltcal_anipose_read, "[cam_0]\nname = \"caf\\u00e9 \\U0001F600 \\\"q\\\" \\\\\"\nsize = [640, 480]\n"
     "matrix = [[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]]\n"
     "distortions = [0.1, 0.0, 0.0, 0.0, 0.0]\n" ANI_RT "[metadata]\nnote = \"a\\tb\\r\\n\\b\\f\"\n",
     DLTCAL_OK, ""},
    {dltcal_anipose_read, "[cam_0]\nname = \"\\uD800\"\n", DLTCAL_EPARSE, "not one of TOML's"},
    {dltcal_anipose_read, "[cam_0]\nname = \"\\x41\"\n", DLTCAL_EPARSE, "not one of TOML's"},
    {dltcal_anipose_read, "[cam_0]\nname = \"\\U00110000\"\n", DLTCAL_EPARSE, "not one of TOML's"},
    {dltcal_anipose_read, "[cam_0]\nname = \"a\\u0000b\"\n", DLTCAL_EPARSE, "a NUL in a string"},
    /* issue 22, item 18: Kalibr's cameras after a gap in the chain */
    {dltcal_kalibr_read, KALIBR0 "cam2:\n" KALIBR_CAM, DLTCAL_EPARSE,
     ":7: cam2, but no cam1: Kalibr's chain"},
    {dltcal_kalibr_read, KALIBR0 "cam1:\n  T_cn_cnm1:\n  - [-1, 0, 0, 0]\n  - [0, 1, 0, 0]\n"
     "  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n" KALIBR_CAM, DLTCAL_EPARSE, "a reflection"},
    /* issue 22, item 10: YAML nested deep (libyaml's loader is quadratic in it) */
    {dltcal_opencv_read, "a: [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n",
     DLTCAL_EPARSE, ":1: nested deeper than 32"},
};

/* A camera matrix whose skew is -0 (found by fuzz_ros:
 * tests/fuzz/corpus/ros/fuzz-negative-zero-skew.yaml) is the camera
 * without skew, +0: the writers write its skew as 0, so -0 read as such
 * came back with another bit. ROS, OpenCV's YAML and Anipose's TOML, read,
 * written and read again: the same bytes. */
typedef int (*skew_reader)(const char *, size_t *, dltcal_xcamera **, dltcal_error *);
static int ros_one(const dltcal_xcamera *c, dltcal_error *e)
{
    return dltcal_ros_write(path, c, e);
}
static int cv_one(const dltcal_xcamera *c, dltcal_error *e)
{
    return dltcal_opencv_write(path, c, NAN, 0, e);
}
static int anipose_one(const dltcal_xcamera *c, dltcal_error *e)
{
    return dltcal_anipose_write(path, 1, c, e);
}

START_TEST(test_negative_zero_skew)
{
    static const char *text[3] = {
        "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
        "  data: [500.0, -0.0, 320, 0, 500, 240, 0, 0, 1]\n" ROS_D,
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
        "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
        "  data: [500.0, -0.0, 320, 0, 500, 240, 0, 0, 1]\n" CV_D,
        "[cam_0]\nname = \"a\"\nsize = [640, 480]\n"
        "matrix = [[500.0, -0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]]\n"
        "distortions = [0.1, 0.0, 0.0, 0.0, 0.0]\n" ANI_RT};
    static const skew_reader read[3] = {dltcal_ros_read, dltcal_opencv_read,
                                        dltcal_anipose_read};
    static int (*const write[3])(const dltcal_xcamera *, dltcal_error *) = {
        ros_one, cv_one, anipose_one};
    for (int f = 0; f < 3; f++) {
        dltcal_error e = {0};
        dltcal_xcamera *c, *back;
        size_t n;
        put(path, text[f], strlen(text[f]));
        ck_assert_msg(read[f](path, &n, &c, &e) == DLTCAL_OK, "%d: %s", f, e.message);
        ck_assert(c->lens.p[DLTCAL_PARAM_SKEW] == 0 && !signbit(c->lens.p[DLTCAL_PARAM_SKEW]));
        ck_assert_int_eq(write[f](c, &e), DLTCAL_OK);
        ck_assert_int_eq(read[f](path, &n, &back, &e), DLTCAL_OK);
        ck_assert(memcmp(back->lens.p, c->lens.p, sizeof c->lens.p) == 0);
        dltcal_free(back);
        dltcal_free(c);
    }
}
END_TEST

/* Each broken file gives its status and says what is wrong; the NUL byte
 * and the truncated copies of the good ones are errors too, never a crash. */
START_TEST(test_broken)
{
    const size_t i = (size_t)_i;
    dltcal_error e = {0};
    dltcal_xcamera *c = NULL;
    size_t n = 7;
    put(path, broken[i].text, strlen(broken[i].text));
    put(images, COLMAP_IMG, strlen(COLMAP_IMG));
    int st = broken[i].read(path, &n, &c, &e);
    ck_assert_msg(st == broken[i].status, "case %zu: %d (%s)", i, st, e.message);
    ck_assert_msg(strstr(e.message, broken[i].says), "case %zu: '%s'", i, e.message);
    if (st != DLTCAL_OK) {
        ck_assert_ptr_null(c);
        ck_assert_uint_eq(n, 0);
        ck_assert_ptr_nonnull(strstr(e.message, path));
    }
    dltcal_free(c);
    const size_t len = strlen(broken[i].text);
    for (size_t cut = 0; st == DLTCAL_OK && cut < len; cut += 7) {
        put(path, broken[i].text, cut);
        int s2 = broken[i].read(path, &n, &c, &e);
        dltcal_free(c);
        c = NULL;
        ck_assert(s2 == DLTCAL_OK || s2 == DLTCAL_EPARSE || s2 == DLTCAL_EUNSUPPORTED);
    }
    if (st == DLTCAL_OK && len > 10) {
        char *t = malloc(len);
        memcpy(t, broken[i].text, len);
        t[10] = '\0';
        put(path, t, len);
        free(t);
        ck_assert_int_eq(broken[i].read(path, &n, &c, &e), DLTCAL_EPARSE);
        ck_assert_ptr_nonnull(strstr(e.message, "NUL byte"));
    }
}
END_TEST

/* Every truncation of a good XML file (but the trailing newline) and a NUL
 * byte at every fourth place are refused, with the file and a line (but
 * the empty file, which is no line of anything). */
START_TEST(test_xml_cuts)
{
    static const char good[] = XML_GOOD;
    const size_t len = sizeof good - 1;
    char prefix[300], *t = malloc(len);
    snprintf(prefix, sizeof prefix, "%s:", path);
    for (size_t cut = 0; cut <= 2 * len; cut += cut < len ? 1 : 4) {
        dltcal_error e = {0};
        dltcal_xcamera *c = NULL;
        size_t n = 7;
        memcpy(t, good, len);
        if (cut <= len) {
            put(path, good, cut);
        } else {
            t[cut - len - 1] = '\0';
            put(path, t, len);
        }
        int st = dltcal_opencv_read(path, &n, &c, &e);
        if (cut == len - 1 || cut == len) {
            ck_assert_msg(st == DLTCAL_OK, "cut %zu: %s", cut, e.message);
            dltcal_free(c);
            continue;
        }
        ck_assert_msg(st == DLTCAL_EPARSE, "cut %zu: %d (%s)", cut, st, e.message);
        ck_assert_ptr_null(c);
        ck_assert_uint_eq(n, 0);
        const char *at = strstr(e.message, prefix); /* the empty file has no line */
        ck_assert_msg(at && (cut == 0 || (at[strlen(prefix)] >= '1' && at[strlen(prefix)] <= '9')),
                      "cut %zu: no line in '%s'", cut, e.message);
    }
    free(t);
}
END_TEST

/* A skew read from a file has no place in mrcal's models; a lens model the
 * core lacks has none in the formats. */
START_TEST(test_models)
{
    static const char ani[] = "[cam_0]\nname = \"a\"\nsize = [640, 480]\n"
                              "matrix = [[500.0, 0.5, 320.0], [0.0, 500.0, 240.0], [0, 0, 1]]\n"
                              "distortions = [0, 0, 0, 0, 0]\n" ANI_RT;
    dltcal_error e = {0};
    dltcal_xcamera *c, x;
    dltcal_model m;
    size_t n;
    put(path, ani, strlen(ani));
    ck_assert_int_eq(dltcal_anipose_read(path, &n, &c, &e), DLTCAL_OK);
    ck_assert(c[0].lens.p[DLTCAL_PARAM_SKEW] == 0.5);
    ck_assert_int_eq(c[0].lens.lensmodel, DLTCAL_LENS_PINHOLE);
    ck_assert_int_eq(dltcal_xcamera_to_model(&c[0], &m, &e), DLTCAL_EUNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(e.message, "skew"));
    c[0].lens.p[DLTCAL_PARAM_SKEW] = 0;
    ck_assert_int_eq(dltcal_xcamera_to_model(&c[0], &m, &e), DLTCAL_OK);
    ck_assert_str_eq(m.lensmodel, "LENSMODEL_PINHOLE");
    ck_assert_int_eq(dltcal_xcamera_from_model(&m, "a", &x, &e), DLTCAL_OK);
    ck_assert(memcmp(x.rt, c[0].rt, sizeof x.rt) == 0);
    dltcal_model_free(&m);
    dltcal_free(c);
    static const char cahvor[] = "{'lensmodel': 'LENSMODEL_CAHVOR', 'intrinsics': [1, 1, 1, 1,"
                                 " 0, 0, 0, 0, 0], 'extrinsics': [0, 0, 0, 0, 0, 0],"
                                 " 'imagersize': [640, 480]}\n";
    ck_assert_int_eq(dltcal_model_parse(cahvor, strlen(cahvor), "c", &m, &e), DLTCAL_OK);
    ck_assert_int_eq(dltcal_xcamera_from_model(&m, "c", &x, &e), DLTCAL_EUNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(e.message, "LENSMODEL_CAHVOR"));
    dltcal_model_free(&m);
}
END_TEST

static char locdir[] = "/tmp/check_formats_locale.XXXXXX";

/* A decimal-comma locale made with localedef into locdir (LOCPATH), before
 * the tests (localedef is slow on a busy machine). Returns 1 if in force. */
static int comma_locale(void)
{
    char cmd[256], s[16];
    if (!mkdtemp(locdir))
        return 0;
    snprintf(cmd, sizeof cmd,
             "localedef -i de_DE -f UTF-8 %s/de_DE.UTF-8 > /dev/null 2>&1", locdir);
    if (system(cmd) != 0)
        return 0;
    setenv("LOCPATH", locdir, 1);
    if (!setlocale(LC_ALL, "de_DE.UTF-8"))
        return 0;
    snprintf(s, sizeof s, "%.1f", 1.5);
    setlocale(LC_ALL, "C");
    return strcmp(s, "1,5") == 0;
}

/* Under a decimal-comma locale, every writer still writes C numbers and every reader reads them. */
START_TEST(test_locale)
{
    ck_assert_ptr_nonnull(setlocale(LC_ALL, "de_DE.UTF-8"));
    tu_rng r;
    tu_seed(&r, 16);
    dltcal_xcamera c[2] = {camera(&r, DLTCAL_LENS_OPENCV4, "a"),
                           camera(&r, DLTCAL_LENS_OPENCV4, "b")}, *back;
    dltcal_error e = {0};
    size_t n;
    char buf[4096] = "";
    ck_assert_int_eq(dltcal_opencv_write(path, c, 0.5, 0, &e), DLTCAL_OK);
    FILE *f = fopen(path, "r");
    ck_assert_ptr_nonnull(f);
    buf[fread(buf, 1, sizeof buf - 1, f)] = '\0';
    fclose(f);
    ck_assert_ptr_nonnull(strstr(buf, "avg_reprojection_error: 0.5\n"));
    ck_assert_int_eq(dltcal_opencv_read(path, &n, &back, &e), DLTCAL_OK);
    same_lens(&c[0], back);
    dltcal_free(back);
    ck_assert_int_eq(dltcal_colmap_write(path, images, 2, c, &e), DLTCAL_OK);
    ck_assert_int_eq(colmap_in(path, &n, &back, &e), DLTCAL_OK);
    same_lens(&c[1], &back[1]);
    dltcal_free(back);
    ck_assert_int_eq(dltcal_anipose_write(path, 2, c, &e), DLTCAL_OK);
    ck_assert_int_eq(dltcal_anipose_read(path, &n, &back, &e), DLTCAL_OK);
    same_lens(&c[1], &back[1]);
    dltcal_free(back);
    ck_assert_int_eq(dltcal_kalibr_write(path, 2, c, &e), DLTCAL_OK);
    ck_assert_int_eq(dltcal_kalibr_read(path, &n, &back, &e), DLTCAL_OK);
    same_lens(&c[1], &back[1]);
    dltcal_free(back);
}
END_TEST

/* Issue 22, item 18: an images.txt whose images lack their 2D points
 * lines swallowed every other image; the line after an image must be its
 * points. */
START_TEST(test_colmap_points_lines)
{
    static const char two[] = "1 1 0 0 0 0 0 0 1 a.png\n2 1 0 0 0 0 0 0 1 b.png\n";
    static const char good[] = "1 1 0 0 0 0 0 0 1 a.png\n\n2 1 0 0 0 0 0 0 1 b.png\n"
                               "1.5 2.5 -1 3 4 7\n";
    dltcal_error e = {0};
    dltcal_xcamera *c = NULL;
    size_t n = 0;
    put(path, COLMAP_CAM, strlen(COLMAP_CAM));
    put(images, two, strlen(two));
    ck_assert_int_eq(dltcal_colmap_read(path, images, &n, &c, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "images.txt:2: the line after an image holds its 2D "
                                    "points, X Y POINT3D_ID each; 10 fields"),
                  "%s", e.message);
    put(images, good, strlen(good));
    ck_assert_int_eq(dltcal_colmap_read(path, images, &n, &c, &e), DLTCAL_OK);
    ck_assert_uint_eq(n, 2);
    ck_assert_str_eq(c[1].name, "b.png");
    dltcal_free(c);
}
END_TEST

/* Issue 22, item 19: OPENCV5 with k3 = 0 came back OPENCV4 through
 * OpenCV's file (whose length says the model); the formats of one fixed
 * length give back the smallest model that projects the same. */
START_TEST(test_model_kept)
{
    tu_rng r;
    tu_seed(&r, 19);
    dltcal_xcamera c = camera(&r, DLTCAL_LENS_OPENCV5, "a"), *back;
    c.lens.p[8] = 0; /* k3 */
    dltcal_error e = {0};
    size_t n;
    for (int xml = 0; xml <= 1; xml++) {
        ck_assert_int_eq(dltcal_opencv_write(path, &c, NAN, xml, &e), DLTCAL_OK);
        ck_assert_int_eq(dltcal_opencv_read(path, &n, &back, &e), DLTCAL_OK);
        same_lens(&c, back);
        dltcal_free(back);
    }
    ck_assert_int_eq(dltcal_anipose_write(path, 1, &c, &e), DLTCAL_OK);
    ck_assert_int_eq(dltcal_anipose_read(path, &n, &back, &e), DLTCAL_OK);
    ck_assert_int_eq(back->lens.lensmodel, DLTCAL_LENS_OPENCV4);
    ck_assert(memcmp(back->lens.p, c.lens.p, sizeof c.lens.p) == 0);
    dltcal_free(back);
    /* the writers refuse what is not a camera (item 13: exported again) */
    c.lens.p[0] = 0;
    ck_assert_int_eq(dltcal_opencv_write(path, &c, NAN, 0, &e), DLTCAL_EINVAL);
    ck_assert_msg(strstr(e.message, "a focal length must be positive"), "%s", e.message);
    c.lens.p[0] = 500;
    snprintf(c.name, sizeof c.name, "a\033[2J");
    ck_assert_int_eq(dltcal_ros_write(path, &c, &e), DLTCAL_EINVAL);
    ck_assert_msg(strstr(e.message, "a control character in its name"), "%s", e.message);
    snprintf(c.name, sizeof c.name, "caf\351");
    ck_assert_int_eq(dltcal_anipose_write(path, 1, &c, &e), DLTCAL_EUNSUPPORTED);
    ck_assert_msg(strstr(e.message, "UTF-8"), "%s", e.message);
    snprintf(c.name, sizeof c.name, "say \"hi\" \\ #1");
    ck_assert_int_eq(dltcal_ros_write(path, &c, &e), DLTCAL_OK);
    ck_assert_int_eq(dltcal_ros_read(path, &n, &back, &e), DLTCAL_OK);
    ck_assert_str_eq(back->name, c.name);
    dltcal_free(back);
    ck_assert_int_eq(dltcal_anipose_write(path, 1, &c, &e), DLTCAL_OK);
    ck_assert_int_eq(dltcal_anipose_read(path, &n, &back, &e), DLTCAL_OK);
    ck_assert_str_eq(back->name, c.name);
    dltcal_free(back);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("formats");
    TCase *tc = tcase_create("formats");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 60); /* a hang guard: the machine may be loaded */
    tcase_add_test(tc, test_round_trips);
    tcase_add_test(tc, test_kalibr_chain);
    tcase_add_test(tc, test_refused);
    tcase_add_test(tc, test_negative_zero_skew);
    tcase_add_test(tc, test_models);
    tcase_add_test(tc, test_xml_cuts);
    tcase_add_test(tc, test_colmap_points_lines);
    tcase_add_test(tc, test_model_kept);
    if (comma_locale())
        tcase_add_test(tc, test_locale);
    else
        tu_skip("formats: no de_DE locale could be made with localedef (Debian's locales)");
    tcase_add_loop_test(tc, test_broken, 0, (int)(sizeof broken / sizeof *broken));
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int st = tu_run(suite());
    char cmd[64];
    snprintf(cmd, sizeof cmd, "rm -rf %s", locdir);
    if (system(cmd) != 0)
        st = 1;
    return st;
}
