/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* compat_0_2.c DIR: every function of 0.2.0 that 0.3.0 renamed or whose
 * arguments it reordered, called the way a program linked against 0.2.0
 * calls it (the kept names bound to their DLTCAL_0 version, the renamed
 * by their old names), gives what its 0.3.0 form gives: the same status,
 * the same results, the same bytes written. One "ok" or "FAIL" line each;
 * DIR holds the files written. Built against the shared libraries and run
 * by tests/tree/check_abi.sh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compat.h"        /* src/core: the core's 0.2.0 names */
#include "compat/compat.h" /* src/workflow: the workflow library's */

DLTCAL__V0_LIST(DLTCAL__V0_BIND)

static int failed;
static const char *dir;

static void say(int ok, const char *old, const char *now)
{
    printf("%s compat: %s as 0.2.0 called it gives what %s gives\n",
           ok ? "ok" : "FAIL", old, now);
    failed |= !ok;
}

static const char *path(const char *name)
{
    static char buf[8][1024];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

static void put(const char *name, const char *text)
{
    FILE *f = fopen(path(name), "w");
    if (!f || fputs(text, f) < 0 || fclose(f) != 0) {
        printf("FAIL compat: cannot write %s\n", path(name));
        exit(1);
    }
}

/* 1 if the files a and b (in dir) hold the same bytes. */
static int same_file(const char *a, const char *b)
{
    FILE *f = fopen(path(a), "rb"), *g = fopen(path(b), "rb");
    int same = f && g, c, d;
    while (same && ((c = getc(f)) != EOF) | ((d = getc(g)) != EOF))
        same = c == d;
    if (f)
        fclose(f);
    if (g)
        fclose(g);
    return same;
}

static int same_model(const dltcal_model *a, const dltcal_model *b)
{
    return !strcmp(a->lensmodel, b->lensmodel) && a->nintrinsics == b->nintrinsics &&
           !memcmp(a->intrinsics, b->intrinsics, (size_t)a->nintrinsics * sizeof(double)) &&
           !memcmp(a->extrinsics, b->extrinsics, sizeof a->extrinsics) &&
           !memcmp(a->imagersize, b->imagersize, sizeof a->imagersize);
}

static int same_views(const dltcal_views *a, const dltcal_views *b)
{
    int same = a->nviews == b->nviews;
    for (size_t j = 0; same && j < a->nviews; j++) {
        const dltcal_view *u = &a->views[j], *v = &b->views[j];
        same = u->n == v->n && !strcmp(u->name, v->name) &&
               !memcmp(u->world, v->world, u->n * sizeof *u->world) &&
               !memcmp(u->image, v->image, u->n * sizeof *u->image);
    }
    return same;
}

static const dltcal_camera CAM = {1000, 1010, 0, 640, 480,
                                  {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0.1, 0.2, 5}};

static void core(void)
{
    const dltcal_point2 q[2] = {{1.5, 2.5}, {100, 200}};
    dltcal_point2 a[2], b[2];
    dltcal_projection P, Pa, Pb;
    dltcal_homography H = {{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}}}, Ha, Hb;
    dltcal_compose(&CAM, &P);
    const dltcal_pixels c = DLTCAL_PIXELS_BOTTOM_LEFT;
    say(dltcal_pixels_export(c, 960, 2, q, a) == dltcal_point2_to_convention(c, 960, 2, q, b) &&
            !memcmp(a, b, sizeof a), "dltcal_pixels_export", "dltcal_point2_to_convention");
    say(dltcal_pixels_import(c, 960, 2, q, a) == dltcal_point2_from_convention(c, 960, 2, q, b) &&
            !memcmp(a, b, sizeof a), "dltcal_pixels_import", "dltcal_point2_from_convention");
    say(dltcal_projection_export(c, 960, &P, &Pa) ==
            dltcal_projection_to_convention(c, 960, &P, &Pb) && !memcmp(&Pa, &Pb, sizeof Pa),
        "dltcal_projection_export", "dltcal_projection_to_convention");
    say(dltcal_projection_import(c, 960, &P, &Pa) ==
            dltcal_projection_from_convention(c, 960, &P, &Pb) && !memcmp(&Pa, &Pb, sizeof Pa),
        "dltcal_projection_import", "dltcal_projection_from_convention");
    say(dltcal_homography_export(c, 960, &H, &Ha) ==
            dltcal_homography_to_convention(c, 960, &H, &Hb) && !memcmp(&Ha, &Hb, sizeof Ha),
        "dltcal_homography_export", "dltcal_homography_to_convention");
    say(dltcal_homography_import(c, 960, &H, &Ha) ==
            dltcal_homography_from_convention(c, 960, &H, &Hb) && !memcmp(&Ha, &Hb, sizeof Ha),
        "dltcal_homography_import", "dltcal_homography_from_convention");
}

/* Models: made, written, read, converted. */
static void models(void)
{
    dltcal_error e = {0};
    dltcal_model m0, m1, r0, r1;
    double s0, s1;
    int ok = dltcal__v0_model_from_camera(&m0, &CAM, 1280, 960, &s0) ==
             dltcal_model_from_camera(&CAM, 1280, 960, &m1, &s1);
    say(ok && s0 == s1 && same_model(&m0, &m1), "dltcal_model_from_camera", "dltcal_model_from_camera");
    dltcal_lens lens;
    dltcal_pose pose;
    dltcal_model l0, l1;
    dltcal_lens_from_camera(&CAM, &lens, &pose);
    ok = dltcal__v0_model_from_lens(&l0, &lens, &pose, 1280, 960, &s0) ==
         dltcal_model_from_lens(&lens, &pose, 1280, 960, &l1, &s1);
    say(ok && same_model(&l0, &l1), "dltcal_model_from_lens", "dltcal_model_from_lens");
    ok = dltcal__v0_model_write(&m0, path("m0.cameramodel"), "c", &e) == DLTCAL_OK &&
         dltcal_model_write(path("m1.cameramodel"), &m0, "c", &e) == DLTCAL_OK;
    say(ok && same_file("m0.cameramodel", "m1.cameramodel"), "dltcal_model_write", "dltcal_model_write");
    ok = dltcal__v0_model_write_board(&m0, NULL, path("b0.cameramodel"), "c", &e) == DLTCAL_OK &&
         dltcal_model_write_board(path("b1.cameramodel"), &m0, NULL, "c", &e) == DLTCAL_OK;
    say(ok && same_file("b0.cameramodel", "b1.cameramodel"), "dltcal_model_write_board",
        "dltcal_model_write_board");
    dltcal_file_batch b = {0};
    ok = dltcal__v0_model_write_batch(&b, &m0, NULL, path("w0.cameramodel"), "c", &e) == DLTCAL_OK &&
         dltcal_model_write_batch(&b, path("w1.cameramodel"), &m0, NULL, "c", &e) == DLTCAL_OK &&
         dltcal_file_batch_commit(&b, &e) == DLTCAL_OK;
    say(ok && same_file("w0.cameramodel", "w1.cameramodel"), "dltcal_model_write_batch",
        "dltcal_model_write_batch");
    ok = dltcal__v0_model_read(&r0, path("m1.cameramodel"), &e) == DLTCAL_OK &&
         dltcal_model_read(path("m1.cameramodel"), &r1, &e) == DLTCAL_OK;
    say(ok && same_model(&r0, &r1), "dltcal_model_read", "dltcal_model_read");
    dltcal_model_free(&r0);
    dltcal_model_free(&r1);
    static const char text[] = "{'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1, 2, 3, 4],"
                               " 'extrinsics': [0, 0, 0, 0, 0, 1], 'imagersize': [10, 20]}\n";
    ok = dltcal_model_read_string(&r0, text, sizeof text - 1, "t", &e) == DLTCAL_OK &&
         dltcal_model_parse(text, sizeof text - 1, "t", &r1, &e) == DLTCAL_OK;
    say(ok && same_model(&r0, &r1), "dltcal_model_read_string", "dltcal_model_parse");
    dltcal_model_free(&r0);
    dltcal_model_free(&r1);
    dltcal_xcamera c0, c1;
    ok = dltcal__v0_xcamera_from_model(&c0, &m0, "cam0", &e) == DLTCAL_OK &&
         dltcal_xcamera_from_model(&m0, "cam0", &c1, &e) == DLTCAL_OK;
    say(ok && !memcmp(&c0, &c1, sizeof c0), "dltcal_xcamera_from_model", "dltcal_xcamera_from_model");
    ok = dltcal__v0_xcamera_to_model(&r0, &c0, &e) == DLTCAL_OK &&
         dltcal_xcamera_to_model(&c0, &r1, &e) == DLTCAL_OK;
    say(ok && same_model(&r0, &r1), "dltcal_xcamera_to_model", "dltcal_xcamera_to_model");
    dltcal_model_free(&r0);
    dltcal_model_free(&r1);
    dltcal_model_free(&m0);
    dltcal_model_free(&m1);
    dltcal_model_free(&l0);
    dltcal_model_free(&l1);
}

/* Other programs' files: written by both, read by both. */
typedef int (*old_writer)(const char *, const dltcal_xcamera *, size_t, dltcal_error *);
typedef int (*new_writer)(const char *, size_t, const dltcal_xcamera *, dltcal_error *);
typedef int (*old_reader)(const char *, dltcal_xcamera **, size_t *, dltcal_error *);
typedef int (*new_reader)(const char *, size_t *, dltcal_xcamera **, dltcal_error *);

static int opencv_old(const char *p, const dltcal_xcamera *c, size_t n, dltcal_error *e)
{
    (void)n;
    return dltcal_export_opencv(p, c, 0.25, 0, e);
}
static int opencv_new(const char *p, size_t n, const dltcal_xcamera *c, dltcal_error *e)
{
    (void)n;
    return dltcal_opencv_write(p, c, 0.25, 0, e);
}
static int ros_old(const char *p, const dltcal_xcamera *c, size_t n, dltcal_error *e)
{
    (void)n;
    return dltcal_export_ros(p, c, e);
}
static int ros_new(const char *p, size_t n, const dltcal_xcamera *c, dltcal_error *e)
{
    (void)n;
    return dltcal_ros_write(p, c, e);
}
static int colmap_old(const char *p, const dltcal_xcamera *c, size_t n, dltcal_error *e)
{
    return dltcal_export_colmap(p, path("images0.txt"), c, n, e);
}
static int colmap_new(const char *p, size_t n, const dltcal_xcamera *c, dltcal_error *e)
{
    return dltcal_colmap_write(p, path("images1.txt"), n, c, e);
}
static int colmap_in_old(const char *p, dltcal_xcamera **c, size_t *n, dltcal_error *e)
{
    return dltcal_import_colmap(p, path("images1.txt"), c, n, e);
}
static int colmap_in_new(const char *p, size_t *n, dltcal_xcamera **c, dltcal_error *e)
{
    return dltcal_colmap_read(p, path("images1.txt"), n, c, e);
}

static void formats(void)
{
    const struct {
        const char *old_name, *new_name, *in_old, *in_new;
        old_writer wo;
        new_writer wn;
        old_reader ro;
        new_reader rn;
    } f[] = {
        {"dltcal_export_opencv", "dltcal_opencv_write", "dltcal_import_opencv",
         "dltcal_opencv_read", opencv_old, opencv_new, dltcal_import_opencv, dltcal_opencv_read},
        {"dltcal_export_ros", "dltcal_ros_write", "dltcal_import_ros", "dltcal_ros_read",
         ros_old, ros_new, dltcal_import_ros, dltcal_ros_read},
        {"dltcal_export_colmap", "dltcal_colmap_write", "dltcal_import_colmap",
         "dltcal_colmap_read", colmap_old, colmap_new, colmap_in_old, colmap_in_new},
        {"dltcal_export_kalibr", "dltcal_kalibr_write", "dltcal_import_kalibr",
         "dltcal_kalibr_read", dltcal_export_kalibr, dltcal_kalibr_write, dltcal_import_kalibr,
         dltcal_kalibr_read},
        {"dltcal_export_anipose", "dltcal_anipose_write", "dltcal_import_anipose",
         "dltcal_anipose_read", dltcal_export_anipose, dltcal_anipose_write,
         dltcal_import_anipose, dltcal_anipose_read},
    };
    dltcal_error e = {0};
    dltcal_xcamera c[2] = {{"cam0", {DLTCAL_LENS_OPENCV4, {900, 910, 320, 240, -0.1, 0.01, 1e-3, -1e-3}},
                            {0, 0, 0, 0, 0, 0}, {640, 480}},
                           {"cam1", {DLTCAL_LENS_OPENCV4, {800, 810, 330, 250, -0.2, 0.02, 2e-3, -2e-3}},
                            {0.1, -0.2, 0.05, 1, 0.5, 0.25}, {640, 480}}};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        int ok = f[i].wo(path("x0"), c, 2, &e) == DLTCAL_OK &&
                 f[i].wn(path("x1"), 2, c, &e) == DLTCAL_OK;
        say(ok && same_file("x0", "x1") && (i != 2 || same_file("images0.txt", "images1.txt")),
            f[i].old_name, f[i].new_name);
        dltcal_xcamera *a = NULL, *b = NULL;
        size_t na = 0, nb = 0;
        ok = f[i].ro(path("x1"), &a, &na, &e) == DLTCAL_OK &&
             f[i].rn(path("x1"), &nb, &b, &e) == DLTCAL_OK;
        say(ok && na == nb && !memcmp(a, b, na * sizeof *a), f[i].in_old, f[i].in_new);
        free(a); /* as 0.2.0 said */
        dltcal_free(b);
    }
}

/* dltcal's own records. */
static void records(void)
{
    dltcal_error e = {0};
    put("points.vnl", "# X Y Z u v\n0 0 0 1 2\n1 0 0 3 4\n0 1 0 5 6\n");
    dltcal_vnlog *v0, *v1;
    int ok = dltcal__v0_vnlog_open(&v0, path("points.vnl"), &e) == DLTCAL_OK &&
             dltcal_vnlog_open(path("points.vnl"), &v1, &e) == DLTCAL_OK;
    say(ok && dltcal_vnlog_columns(v0) == 5 && dltcal_vnlog_column(v0, "u") ==
            dltcal_vnlog_column(v1, "u"), "dltcal_vnlog_open", "dltcal_vnlog_open");
    dltcal_vnlog_close(v0);
    dltcal_vnlog_close(v1);
    static const char vt[] = "# a b\n1 2\n";
    ok = dltcal_vnlog_open_string(&v0, vt, sizeof vt - 1, "t", &e) == DLTCAL_OK &&
         dltcal_vnlog_open_text(vt, sizeof vt - 1, "t", &v1, &e) == DLTCAL_OK;
    say(ok && dltcal_vnlog_next(v0, &e) == 1 && dltcal_vnlog_next(v1, &e) == 1 &&
            !strcmp(dltcal_vnlog_field(v0, 1), dltcal_vnlog_field(v1, 1)),
        "dltcal_vnlog_open_string", "dltcal_vnlog_open_text");
    dltcal_vnlog_close(v0);
    dltcal_vnlog_close(v1);

    dltcal_views w0, w1;
    ok = dltcal__v0_points_read(&w0, path("points.vnl"), &e) == DLTCAL_OK &&
         dltcal_points_read(path("points.vnl"), &w1, &e) == DLTCAL_OK;
    say(ok && same_views(&w0, &w1), "dltcal_points_read", "dltcal_points_read");
    dltcal_views_free(&w0);
    dltcal_views_free(&w1);
    put("corners.vnl", "# filename x y level\na.png 1 2 0\na.png 3 4 1\nb.png - - -\n");
    ok = dltcal__v0_corners_read(&w0, path("corners.vnl"), 0.5, 2, 1, &e) == DLTCAL_OK &&
         dltcal_corners_read(path("corners.vnl"), 0.5, 2, 1, &w1, &e) == DLTCAL_OK;
    say(ok && same_views(&w0, &w1), "dltcal_corners_read", "dltcal_corners_read");
    dltcal_views_free(&w0);
    dltcal_views_free(&w1);

    put("layout.vnl", "# tag_id corner X Y Z\n3 0 0 0 0\n3 1 1 0 0\n3 2 1 1 0\n3 3 0 1 0\n");
    dltcal_layout l0, l1;
    ok = dltcal__v0_layout_read(&l0, path("layout.vnl"), &e) == DLTCAL_OK &&
         dltcal_layout_read(path("layout.vnl"), &l1, &e) == DLTCAL_OK;
    say(ok && l0.n == l1.n && !memcmp(l0.points, l1.points, l0.n * sizeof *l0.points),
        "dltcal_layout_read", "dltcal_layout_read");
    ok = dltcal__v0_layout_write(&l0, path("l0.vnl"), "c", &e) == DLTCAL_OK &&
         dltcal_layout_write(path("l1.vnl"), &l0, "c", &e) == DLTCAL_OK;
    say(ok && same_file("l0.vnl", "l1.vnl"), "dltcal_layout_write", "dltcal_layout_write");

    put("det.vnl", "# path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt ylt\n"
                   "img.png 2 - - - - - - - - - - - - -\n"
                   "img.png - 0 100 3 10.5 20.5 1 2 3 4 5 6 7 8\n"
                   "img.png - 0 90 9 10.5 20.5 1 2 3 4 5 6 7 8\n");
    dltcal_detections d0, d1;
    ok = dltcal__v0_detections_read(&d0, path("det.vnl"), 0, &e) == DLTCAL_OK &&
         dltcal_detections_read(path("det.vnl"), 0, &d1, &e) == DLTCAL_OK;
    say(ok && d0.nimages == d1.nimages && d0.images[0].ntags == d1.images[0].ntags &&
            !memcmp(d0.images[0].tags, d1.images[0].tags, d0.images[0].ntags * sizeof(dltcal_tag)),
        "dltcal_detections_read", "dltcal_detections_read");
    char *n0, *n1;
    ok = dltcal__v0_views_from_detections(&w0, &d0, &l0, &n0) == DLTCAL_OK &&
         dltcal_views_from_detections(&d0, &l0, &w1, &n1) == DLTCAL_OK;
    say(ok && same_views(&w0, &w1) && n0 && n1 && !strcmp(n0, n1), "dltcal_views_from_detections",
        "dltcal_views_from_detections");
    free(n0); /* as 0.2.0 said */
    dltcal_free(n1);
    dltcal_views_free(&w0);
    dltcal_views_free(&w1);
    dltcal_detections_free(&d0);
    dltcal_detections_free(&d1);
    dltcal_layout_free(&l0);
    dltcal_layout_free(&l1);

    dltcal_detector *t0 = NULL, *t1 = NULL;
    ok = dltcal__v0_detector_create(&t0, NULL, &e) == DLTCAL_OK &&
         dltcal_detector_create(NULL, &t1, &e) == DLTCAL_OK;
    say(ok && t0 && t1, "dltcal_detector_create", "dltcal_detector_create");
    dltcal_detector_free(t0);
    dltcal_detector_free(t1);

    put("P.txt", "1 0 0 1\n0 1 0 2\n0 0 1 3\n");
    dltcal_projection P0, P1;
    ok = dltcal__v0_projection_read(&P0, path("P.txt"), &e) == DLTCAL_OK &&
         dltcal_projection_read(path("P.txt"), &P1, &e) == DLTCAL_OK;
    say(ok && !memcmp(&P0, &P1, sizeof P0), "dltcal_projection_read", "dltcal_projection_read");
    static const char pt[] = "1 2 3 4 5 6 7 8 9 10 11\n";
    ok = dltcal_projection_read_string(&P0, pt, sizeof pt - 1, "t", &e) == DLTCAL_OK &&
         dltcal_projection_parse(pt, sizeof pt - 1, "t", &P1, &e) == DLTCAL_OK;
    say(ok && !memcmp(&P0, &P1, sizeof P0), "dltcal_projection_read_string",
        "dltcal_projection_parse");
}

/* 1 if 0.2.0's dense table a holds the sparse tracks b: every
 * observation in its cell, NaN in every other. */
static int same_tracks(const dltcal__v0_tracks *a, const dltcal_tracks *b)
{
    if (a->nframes != b->nframes || a->npoints != b->npoints || a->ncams != b->ncams ||
        memcmp(a->frame, b->frame, a->nframes * sizeof *a->frame) ||
        memcmp(a->point, b->point, a->npoints * sizeof *a->point))
        return 0;
    size_t seen = 0;
    for (size_t i = 0; i < a->nframes * a->npoints * a->ncams; i++)
        seen += a->q[i].u == a->q[i].u;
    for (size_t s = 0; s < b->nsightings; s++)
        for (size_t o = b->sighting[s].first; o < b->sighting[s].first + b->sighting[s].n; o++) {
            const size_t cell = b->sighting[s].frame * a->npoints + b->sighting[s].point;
            if (memcmp(&a->q[cell * a->ncams + b->obs[o].camera], &b->obs[o].q,
                       sizeof b->obs[o].q))
                return 0;
        }
    return seen == b->nobs;
}

/* 0.2.0's xyzpts and wand, a value per cell (NaN where no sighting),
 * against 0.3.0's, a value per sighting. */
static void tracks_out(const dltcal__v0_tracks *t0, const dltcal_tracks *t1)
{
    dltcal_error e = {0};
    const size_t cells = t0->nframes * t0->npoints;
    dltcal_point3 X0[8], X1[8];
    dltcal_triangulation r0[8] = {{0}}, r1[8] = {{0}};
    for (size_t i = 0; i < cells && i < 8; i++) {
        X0[i] = (dltcal_point3){0.5 * (double)i, 1, 2 + (double)i * (double)i};
        r0[i].status = DLTCAL_EUNSEEN;
    }
    for (size_t s = 0; s < t1->nsightings && s < 8; s++) {
        const size_t cell = t1->sighting[s].frame * t1->npoints + t1->sighting[s].point;
        r0[cell].status = r1[s].status = DLTCAL_OK;
        r0[cell].dltdv_res_px = r1[s].dltdv_res_px = 0.25 * (double)s;
        X1[s] = X0[cell];
    }
    int ok = cells <= 8 &&
             dltcal__v0_xyzpts_write(path("xyz0.csv"), path("res0.csv"), t0, X0, r0, &e) ==
                 DLTCAL_OK &&
             dltcal_xyzpts_write(path("xyz1.csv"), path("res1.csv"), t1, X1, r1, &e) ==
                 DLTCAL_OK;
    say(ok && same_file("xyz0.csv", "xyz1.csv") && same_file("res0.csv", "res1.csv"),
        "dltcal_xyzpts_write", "dltcal_xyzpts_write");
    dltcal_wand w0, w1;
    ok = dltcal__v0_wand_measure(t0, X0, r0, 0, 1, 2, &w0) == DLTCAL_OK &&
         dltcal_wand_measure(t1, X1, r1, 0, 1, 2, &w1) == DLTCAL_OK;
    say(ok && !memcmp(&w0, &w1, sizeof w0) && w0.frames == 2, "dltcal_wand_measure",
        "dltcal_wand_measure");
}

static void tracks(void)
{
    dltcal_error e = {0};
    static const char text[] = "# frame point camera u v\n1 1 1 10 20\n1 1 2 30 40\n"
                               "1 2 1 12 22\n1 2 2 32 42\n2 1 1 11 21\n2 1 2 31 41\n"
                               "2 2 2 33 43\n2 2 1 13 23\n3 1 1 14 24\n";
    put("tracks.vnl", text);
    dltcal__v0_tracks t0;
    dltcal_tracks t1;
    int ok = dltcal__v0_tracks_read(&t0, path("tracks.vnl"), 2, &e) == DLTCAL_OK &&
             dltcal_tracks_read(path("tracks.vnl"), 2, &t1, &e) == DLTCAL_OK;
    say(ok && same_tracks(&t0, &t1), "dltcal_tracks_read", "dltcal_tracks_read");
    if (ok)
        tracks_out(&t0, &t1);
    dltcal__v0_tracks_free(&t0);
    say(t0.q == NULL && t0.nframes == 0, "dltcal_tracks_free", "dltcal_tracks_free");
    dltcal_tracks_free(&t1);
    ok = dltcal__v0_tracks_parse(&t0, text, sizeof text - 1, "t", 2, &e) == DLTCAL_OK &&
         dltcal_tracks_parse(text, sizeof text - 1, "t", 2, &t1, &e) == DLTCAL_OK;
    say(ok && same_tracks(&t0, &t1), "dltcal_tracks_parse", "dltcal_tracks_parse");
    dltcal__v0_tracks_free(&t0);
    dltcal_tracks_free(&t1);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: compat_0_2 DIR\n");
        return 2;
    }
    dir = argv[1];
    core();
    models();
    formats();
    records();
    tracks();
    return failed;
}
