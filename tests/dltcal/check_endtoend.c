/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_endtoend.c: a slip of the pixel convention cannot pass: images
 * rendered from known cameras, detected by dltcal detect and by the
 * apriltag command and calibrated by dltcal calibrate, give the cameras
 * back; and dltcal's detector finds every tag of AprilTag's own regression
 * photographs (tests/data/apriltag-test) where the library's own test
 * expects it. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "render.h"
#include "scene.h"
#include "testutil.h"

static double angle_deg(const dltcal_camera *a, const dltcal_camera *b)
{
    double tr = 0;
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            tr += a->R[k][i] * b->R[k][i];
    double c = (tr - 1) / 2;
    return acos(c > 1 ? 1 : c < -1 ? -1 : c) * 180 / 3.141592653589793;
}

/* Render camera `seed`, detect with `detector` (a command line that takes
 * the image and prints detections), calibrate with dltcal, compare. */
static void through(const char *dir, const char *detector, uint64_t seed)
{
    char path[512], cmd[2048];
    dltcal_error err = {0};
    dltcal_layout rig;
    ck_assert_int_eq(scene_rig(&rig), DLTCAL_OK);
    snprintf(path, sizeof path, "%s/rig.vnl", dir);
    ck_assert_int_eq(dltcal_layout_write(path, &rig, NULL, &err), DLTCAL_OK);
    dltcal_model truth;
    ck_assert_int_eq(scene_camera(seed, &rig, &truth), DLTCAL_OK);
    render_options opt = {0};
    opt.noise = 2;
    opt.seed = seed + 100;
    render_image im;
    ck_assert_int_eq(render_tags(&truth, &rig, &opt, &im, &err), DLTCAL_OK);
    snprintf(path, sizeof path, "%s/cam%llu.pgm", dir, (unsigned long long)seed);
    ck_assert_int_eq(render_write_pgm(&im, path, &err), DLTCAL_OK);
    free(im.pixels);
    dltcal_layout_free(&rig);

    snprintf(cmd, sizeof cmd,
             "%s %s > %s/det.vnl && %s calibrate --target %s/rig.vnl %s/det.vnl "
             "-o %s/est.cameramodel > %s/summary.vnl",
             detector, path, dir, DLTCAL_BIN, dir, dir, dir, dir);
    ck_assert_msg(system(cmd) == 0, "failed: %s", cmd);
    snprintf(path, sizeof path, "%s/est.cameramodel", dir);
    dltcal_model est;
    ck_assert_msg(dltcal_model_read(path, &est, &err) == DLTCAL_OK, "%s", err.message);
    dltcal_camera a, b;
    ck_assert_int_eq(dltcal_model_to_camera(&truth, &a), DLTCAL_OK);
    ck_assert_int_eq(dltcal_model_to_camera(&est, &b), DLTCAL_OK);
    double efx = fabs(b.fx - a.fx) / a.fx, efy = fabs(b.fy - a.fy) / a.fy;
    double ecx = fabs(b.cx - a.cx), ecy = fabs(b.cy - a.cy), erot = angle_deg(&a, &b);
    printf("  camera %llu via %-22.22s fx %.1e fy %.1e cx %.3f cy %.3f px, R %.4f deg\n",
           (unsigned long long)seed, detector, efx, efy, ecx, ecy, erot);
    ck_assert_msg(efx <= 5e-4 && efy <= 5e-4, "focal lengths %g %g off", efx, efy);
    /* The pixel convention: measured worst 0.109 px (camera 25, cy, via the
     * apriltag command) over the 12 rendered cameras, with and without
     * LAPACK; 0.15 px leaves 0.04 px. A detector shift of 0.25 px instead
     * of AprilTag's 0.5 px was measured at 0.329 px. */
    ck_assert_msg(ecx <= 0.15 && ecy <= 0.15, "principal point %g %g px off (the pixel "
                  "convention: at most 0.15 px)", ecx, ecy);
    ck_assert_msg(erot <= 0.05, "rotation %g deg off", erot);
    dltcal_model_free(&truth);
    dltcal_model_free(&est);
}

static char tmp[256];
static int have_mrcal_calibrate; /* set while the suite is built */

START_TEST(test_rendered_dltcal_detect)
{
    snprintf(tmp, sizeof tmp, "/tmp/dltcal-e2e-XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(tmp));
    char detector[512];
    snprintf(detector, sizeof detector, "%s detect", DLTCAL_BIN);
    for (uint64_t seed = 10; seed < 16; seed++)
        through(tmp, detector, seed);
}
END_TEST

START_TEST(test_rendered_apriltag_command)
{
    snprintf(tmp, sizeof tmp, "/tmp/dltcal-e2e-XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(tmp));
    for (uint64_t seed = 20; seed < 26; seed++)
        through(tmp, "/usr/bin/apriltag --vnlog", seed);
}
END_TEST

/* One distorting camera (LENSMODEL_OPENCV5) rendered from 5 poses, detected
 * by dltcal detect, calibrated by dltcal calibrate --shared-intrinsics
 * --lensmodel LENSMODEL_OPENCV5 (distortion issue): every view's model has
 * the true intrinsics, within the detector's noise. */
START_TEST(test_rendered_shared_opencv5)
{
    enum { NV = 5 };
    static const double dist[5] = {-0.12, 0.05, 2e-4, -1e-4, 0};
    snprintf(tmp, sizeof tmp, "/tmp/dltcal-e2e-XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(tmp));
    char path[512], cmd[4096];
    dltcal_error err = {0};
    dltcal_layout rig;
    ck_assert_int_eq(scene_rig(&rig), DLTCAL_OK);
    snprintf(path, sizeof path, "%s/rig.vnl", tmp);
    ck_assert_int_eq(dltcal_layout_write(path, &rig, NULL, &err), DLTCAL_OK);
    dltcal_model truth;
    ck_assert_int_eq(scene_camera(30, &rig, &truth), DLTCAL_OK);
    double in[9];
    memcpy(in, truth.intrinsics, 4 * sizeof in[0]);
    memcpy(in + 4, dist, sizeof dist);
    size_t len = (size_t)snprintf(cmd, sizeof cmd, "%s detect", DLTCAL_BIN);
    for (int j = 0; j < NV; j++) {
        dltcal_model m;
        ck_assert_int_eq(scene_camera(30 + (uint64_t)j, &rig, &m), DLTCAL_OK);
        free(m.intrinsics);
        m.intrinsics = in;
        m.nintrinsics = 9;
        snprintf(m.lensmodel, sizeof m.lensmodel, "LENSMODEL_OPENCV5");
        render_options opt = {0};
        opt.noise = 2;
        opt.seed = 300 + (uint64_t)j;
        opt.supersample = 2; /* through the lens, each sample is an unprojection */
        render_image im;
        ck_assert_int_eq(render_tags(&m, &rig, &opt, &im, &err), DLTCAL_OK);
        snprintf(path, sizeof path, "%s/view%d.pgm", tmp, j);
        ck_assert_int_eq(render_write_pgm(&im, path, &err), DLTCAL_OK);
        free(im.pixels);
        len += (size_t)snprintf(cmd + len, sizeof cmd - len, " %s", path);
    }
    snprintf(cmd + len, sizeof cmd - len,
             " > %s/det.vnl && %s calibrate --target %s/rig.vnl %s/det.vnl --shared-intrinsics "
             "--lensmodel LENSMODEL_OPENCV5 --outdir %s/models > %s/summary.vnl",
             tmp, DLTCAL_BIN, tmp, tmp, tmp, tmp);
    ck_assert_msg(system(cmd) == 0, "failed: %s", cmd);

    snprintf(path, sizeof path, "%s/summary.vnl", tmp);
    dltcal_vnlog *v;
    ck_assert_int_eq(dltcal_vnlog_open(path, &v, &err), DLTCAL_OK);
    static const char *const col[9] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
    int rows = 0;
    while (dltcal_vnlog_next(v, &err) == 1) {
        ck_assert_str_eq(dltcal_vnlog_field(v, dltcal_vnlog_column(v, "status")), "ok");
        for (int k = 0; k < 9; k++) {
            char sname[16];
            double x, s;
            snprintf(sname, sizeof sname, "sigma_%s", col[k]);
            ck_assert_int_eq(dltcal_vnlog_number(v, dltcal_vnlog_column(v, col[k]), &x, &err),
                             DLTCAL_OK);
            ck_assert_int_eq(dltcal_vnlog_number(v, dltcal_vnlog_column(v, sname), &s, &err),
                             DLTCAL_OK);
            if (rows == 0)
                printf("  shared OPENCV5, %d views: %-2s %12.6f truth %12.6f (%5.2f sigma)\n",
                       NV, col[k], x, in[k], (x - in[k]) / s);
            ck_assert_msg(s > 0 && fabs(x - in[k]) <= 4 * s, "%s %g vs %g, sigma %g", col[k],
                          x, in[k], s);
        }
        rows++;
    }
    dltcal_vnlog_close(v);
    ck_assert_int_eq(rows, NV);
    /* The models: the shared intrinsics, each with its own pose. */
    for (int j = 0; j < NV; j++) {
        dltcal_model est, m;
        snprintf(path, sizeof path, "%s/models/view%d.cameramodel", tmp, j);
        ck_assert_msg(dltcal_model_read(path, &est, &err) == DLTCAL_OK, "%s", err.message);
        ck_assert_str_eq(est.lensmodel, "LENSMODEL_OPENCV5");
        ck_assert_int_eq(scene_camera(30 + (uint64_t)j, &rig, &m), DLTCAL_OK);
        for (int k = 0; k < 3; k++)
            ck_assert_msg(fabs(est.extrinsics[k] - m.extrinsics[k]) < 1e-3, "view %d r", j);
        for (int k = 3; k < 6; k++)
            ck_assert_msg(fabs(est.extrinsics[k] - m.extrinsics[k]) < 2e-3, "view %d t", j);
        dltcal_model_free(&est);
        dltcal_model_free(&m);
    }
    truth.nintrinsics = 4;
    dltcal_model_free(&truth);
    dltcal_layout_free(&rig);
}
END_TEST

/* A flat AprilTag board (the rig's floor: 6 x 6 tags) seen by one OPENCV4
 * camera from 6 poses (planar issue, test 4): dltcal detect, then dltcal
 * calibrate --target runs the planar method and finds the truth; dltcal
 * corners then feeds mrcal-calibrate-cameras, which finds it too. */
START_TEST(test_rendered_flat_board)
{
    enum { NV = 6 };
    static const double dist[4] = {-0.1, 0.02, 0, 0};
    snprintf(tmp, sizeof tmp, "/tmp/dltcal-e2e-XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(tmp));
    char path[512], cmd[4096];
    dltcal_error err = {0};
    dltcal_layout rig, floor_;
    ck_assert_int_eq(scene_rig(&rig), DLTCAL_OK);
    floor_.points = malloc(rig.n * sizeof *floor_.points);
    floor_.n = 0;
    for (size_t i = 0; i < rig.n; i++)
        if (rig.points[i].X.z == 0 && rig.points[i].X.x > 0 && rig.points[i].X.y > 0)
            floor_.points[floor_.n++] = rig.points[i];
    ck_assert_uint_eq(floor_.n, 36 * 4);
    snprintf(path, sizeof path, "%s/floor.vnl", tmp);
    ck_assert_int_eq(dltcal_layout_write(path, &floor_, NULL, &err), DLTCAL_OK);
    dltcal_model truth;
    ck_assert_int_eq(scene_camera(60, &rig, &truth), DLTCAL_OK);
    double in[8];
    memcpy(in, truth.intrinsics, 4 * sizeof in[0]);
    memcpy(in + 4, dist, sizeof dist);
    size_t len = (size_t)snprintf(cmd, sizeof cmd, "%s detect", DLTCAL_BIN);
    for (int j = 0; j < NV; j++) {
        dltcal_model m;
        ck_assert_int_eq(scene_camera(60 + (uint64_t)j, &rig, &m), DLTCAL_OK);
        free(m.intrinsics);
        m.intrinsics = in;
        m.nintrinsics = 8;
        snprintf(m.lensmodel, sizeof m.lensmodel, "LENSMODEL_OPENCV4");
        render_options opt = {0};
        opt.noise = 2;
        opt.seed = 600 + (uint64_t)j;
        opt.supersample = 2;
        render_image im;
        ck_assert_int_eq(render_tags(&m, &rig, &opt, &im, &err), DLTCAL_OK);
        snprintf(path, sizeof path, "%s/view%d.pgm", tmp, j);
        ck_assert_int_eq(render_write_pgm(&im, path, &err), DLTCAL_OK);
        free(im.pixels);
        len += (size_t)snprintf(cmd + len, sizeof cmd - len, " %s", path);
    }
    snprintf(cmd + len, sizeof cmd - len,
             " > %s/det.vnl && %s calibrate --target %s/floor.vnl %s/det.vnl "
             "--lensmodel LENSMODEL_OPENCV4 > %s/summary.vnl 2> %s/notes.txt",
             tmp, DLTCAL_BIN, tmp, tmp, tmp, tmp);
    ck_assert_msg(system(cmd) == 0, "failed: %s", cmd);
    snprintf(path, sizeof path, "%s/summary.vnl", tmp);
    dltcal_vnlog *v;
    ck_assert_int_eq(dltcal_vnlog_open(path, &v, &err), DLTCAL_OK);
    static const char *const col[6] = {"fx", "fy", "cx", "cy", "k1", "k2"};
    double sigma[6] = {0};
    int rows = 0;
    while (dltcal_vnlog_next(v, &err) == 1) {
        ck_assert_str_eq(dltcal_vnlog_field(v, dltcal_vnlog_column(v, "status")), "ok");
        ck_assert_str_eq(dltcal_vnlog_field(v, dltcal_vnlog_column(v, "method")), "planar");
        for (int k = 0; k < 6 && rows == 0; k++) {
            char sname[16];
            double x, sg;
            snprintf(sname, sizeof sname, "sigma_%s", col[k]);
            ck_assert_int_eq(dltcal_vnlog_number(v, dltcal_vnlog_column(v, col[k]), &x, &err),
                             DLTCAL_OK);
            ck_assert_int_eq(dltcal_vnlog_number(v, dltcal_vnlog_column(v, sname), &sg, &err),
                             DLTCAL_OK);
            printf("  flat board, %d views, planar method: %-2s %12.6f truth %12.6f (%5.2f "
                   "sigma)\n", NV, col[k], x, in[k], (x - in[k]) / sg);
            fflush(stdout);
            sigma[k] = sg;
            ck_assert_msg(sg > 0 && fabs(x - in[k]) <= 4 * sg, "%s %g vs %g, sigma %g", col[k],
                          x, in[k], sg);
        }
        rows++;
    }
    dltcal_vnlog_close(v);
    ck_assert_int_eq(rows, NV);

    /* dltcal corners, then mrcal-calibrate-cameras on them. */
    if (have_mrcal_calibrate) {
        /* Through mrcal_calibrate_seeded.py: the tool starts its extra
         * distortion terms from numpy's unseeded generator. */
        char src[512];
        ck_assert_ptr_nonnull(getcwd(src, sizeof src));
        snprintf(cmd, sizeof cmd,
                 "%s corners --board %s/floor.vnl %s/det.vnl > %s/corners.vnl 2> %s/board.txt && "
                 "grep -q -- '--object-width-n 6 --object-height-n 6 --object-spacing 0.1' "
                 "%s/board.txt && cd %s && /usr/bin/python3 %s/tests/dltcal/mrcal_calibrate_seeded.py 0 "
                 "--corners-cache corners.vnl "
                 "--lensmodel LENSMODEL_OPENCV4 --focal %.1f --object-spacing 0.1 "
                 "--object-width-n 6 --imagersize 1280 960 --outdir %s '*view*.pgm' "
                 "> mrcal.log 2>&1",
                 DLTCAL_BIN, tmp, tmp, tmp, tmp, tmp, tmp, src, in[0], tmp);
        ck_assert_msg(system(cmd) == 0, "failed: %s", cmd);
        dltcal_model m;
        snprintf(path, sizeof path, "%s/camera-0.cameramodel", tmp);
        ck_assert_msg(dltcal_model_read(path, &m, &err) == DLTCAL_OK, "%s", err.message);
        printf("  mrcal-calibrate-cameras on dltcal corners: fx %.3f fy %.3f cx %.3f cy %.3f "
               "k1 %.5f (truth %.3f %.3f %.3f %.3f %.5f)\n", m.intrinsics[0], m.intrinsics[1],
               m.intrinsics[2], m.intrinsics[3], m.intrinsics[4], in[0], in[1], in[2], in[3],
               in[4]);
        /* mrcal sees one corner per tag, a quarter of dltcal's points:
         * twice dltcal's sigmas, and 4 of those. */
        for (int k = 0; k < 5; k++)
            ck_assert_msg(fabs(m.intrinsics[k] - in[k]) < 8 * sigma[k], "mrcal's %s: %g vs %g",
                          col[k], m.intrinsics[k], in[k]);
        dltcal_model_free(&m);
    }
    truth.nintrinsics = 4;
    dltcal_model_free(&truth);
    free(floor_.points);
    dltcal_layout_free(&rig);
}
END_TEST

/* AprilTag's regression images with the upstream test's settings (no
 * decimation, no edge refinement, AprilTag's own JPEG decoder): every
 * reference detection found, its corners within 0.2 px. */
START_TEST(test_apriltag_regression_images)
{
    const char *dir = DLTCAL_TESTDATA;
    static const char *const names[3] = {"33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c",
                                         "34139872896_defdb2f8d9_c"};
    dltcal_detect_options opt = {0};
    opt.no_refine_edges = 1;
    opt.apriltag_jpeg = 1;
    dltcal_detector *det;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_detector_create(&opt, &det, &err), DLTCAL_OK);
    double worst = 0;
    for (int i = 0; i < 3; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/apriltag-test/%s.txt", dir, names[i]);
        FILE *f = fopen(path, "r");
        ck_assert_ptr_nonnull(f);
        snprintf(path, sizeof path, "%s/apriltag-test/%s.jpg", dir, names[i]);
        dltcal_tag_image img;
        ck_assert_msg(dltcal_detector_detect(det, path, &img, &err) == DLTCAL_OK, "%s",
                      err.message);
        int nref = 0, id;
        double p[8];
        while (fscanf(f, "%d, (%lf %lf), (%lf %lf), (%lf %lf), (%lf %lf)", &id, &p[0], &p[1],
                      &p[2], &p[3], &p[4], &p[5], &p[6], &p[7]) == 9) {
            nref++;
            /* The detection of this id whose corners are nearest. */
            double best = 1e30;
            for (size_t k = 0; k < img.ntags; k++) {
                if (img.tags[k].id != id)
                    continue;
                double e = 0;
                for (int c = 0; c < 4; c++) {
                    double du = img.tags[k].p[c].u + DLTCAL_APRILTAG_OFFSET - p[2 * c];
                    double dv = img.tags[k].p[c].v + DLTCAL_APRILTAG_OFFSET - p[2 * c + 1];
                    e = fmax(e, fmax(fabs(du), fabs(dv)));
                }
                best = fmin(best, e);
            }
            ck_assert_msg(best <= 0.2, "%s: tag %d near (%.1f, %.1f): corners %g px off",
                          names[i], id, p[0], p[1], best);
            worst = fmax(worst, best);
        }
        fclose(f);
        ck_assert_msg((size_t)nref == img.ntags, "%s: %zu detections, %d in the reference",
                      names[i], img.ntags, nref);
        dltcal_tag_image_free(&img);
    }
    dltcal_detector_free(det);
    printf("  AprilTag regression images: every reference tag, corners within %.3f px\n", worst);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("endtoend");
    TCase *tc = tcase_create("rendered");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_rendered_dltcal_detect);
    tu_add_test_if(tc, test_rendered_apriltag_command, "/usr/bin/apriltag",
                   "the apriltag command");
    tcase_add_test(tc, test_rendered_shared_opencv5);
    have_mrcal_calibrate = tu_need("/usr/bin/mrcal-calibrate-cameras",
                                   "the mrcal half of test_rendered_flat_board");
    tcase_add_test(tc, test_rendered_flat_board);
    tcase_add_test(tc, test_apriltag_regression_images);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
