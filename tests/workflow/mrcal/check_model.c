/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_model.c: dltcal's .cameramodel files (src/workflow/mrcal/model.c)
 * read in mrcal's readers as they were written, and mrcal's in ours; the
 * extrinsics are mrcal's rt_cam_ref, checked against mrcal's own rotation
 * (mrcal_R_from_r, mrcal.R_from_r) and projection of posed points, never
 * against dltcal's Rodrigues code. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <mrcal/mrcal.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static char dir[256];
static int have_python; /* /usr/bin/python3: set while the suite is built */

static void make_dir(void)
{
    snprintf(dir, sizeof dir, "/tmp/dltcal-models-XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(dir));
}

/* mrcal's C reader on our files, then mrcal_project against dltcal_project_world. */
START_TEST(test_mrcal_reads_ours)
{
    make_dir();
    tu_rng r;
    tu_seed(&r, 90);
    double worst = 0;
    for (int trial = 0; trial < 100; trial++) {
        dltcal_camera cam;
        double w, h;
        tu_random_camera(&r, 0, &cam, &w, &h);
        dltcal_model m;
        ck_assert_int_eq(dltcal_model_from_camera(&cam, (unsigned)w, (unsigned)h, &m, NULL),
                         DLTCAL_OK);
        char path[512];
        snprintf(path, sizeof path, "%s/c%d.cameramodel", dir, trial);
        dltcal_error err = {0};
        ck_assert_int_eq(dltcal_model_write(path, &m, "from check_models", &err), DLTCAL_OK);
        mrcal_cameramodel_t *mm = mrcal_read_cameramodel_file(path);
        ck_assert_msg(mm != NULL, "mrcal cannot read %s", path);
        ck_assert_int_eq(mm->lensmodel.type, MRCAL_LENSMODEL_PINHOLE);
        for (int k = 0; k < 4; k++)
            ck_assert(mm->intrinsics[k] == m.intrinsics[k]); /* %.17g: every bit */
        for (int k = 0; k < 6; k++)
            ck_assert(mm->rt_cam_ref[k] == m.extrinsics[k]);
        ck_assert(mm->imagersize[0] == m.imagersize[0] && mm->imagersize[1] == m.imagersize[1]);

        /* The same pixels: mrcal_project on mrcal's reading of the file,
         * dltcal_project_world on the camera it came from. */
        dltcal_point3 X[50];
        dltcal_point2 q[50];
        tu_points_in_view(&r, &cam, w, h, 50, X);
        dltcal_project_world(&cam, 50, X, q);
        /* The rotation through mrcal's own mrcal_R_from_r: the camera's R. */
        double R[9];
        mrcal_R_from_r(R, NULL, mm->rt_cam_ref);
        for (int k = 0; k < 9; k++)
            ck_assert_msg(fabs(R[k] - cam.R[k / 3][k % 3]) <= 1e-12,
                          "trial %d: mrcal_R_from_r(r)[%d] %.17g, the camera's R %.17g", trial,
                          k, R[k], cam.R[k / 3][k % 3]);
        for (int i = 0; i < 50; i++) {
            /* x_cam = R X + t as mrcal reads rt_cam_ref, then mrcal_project. */
            mrcal_point3_t p;
            mrcal_transform_point_rt(p.xyz, NULL, NULL, mm->rt_cam_ref, &X[i].x);
            mrcal_point2_t qm;
            ck_assert(mrcal_project(&qm, NULL, NULL, &p, 1, &mm->lensmodel, mm->intrinsics));
            double e = hypot(qm.x - q[i].u, qm.y - q[i].v);
            ck_assert_msg(e <= 1e-9, "trial %d point %d: %g px apart", trial, i, e);
            worst = e > worst ? e : worst;
        }
        mrcal_free_cameramodel(&mm);
        dltcal_model_free(&m);
        unlink(path);
    }
    printf("  mrcal_project on mrcal's reading of our files vs dltcal_project_world: %.1e px\n", worst);
}
END_TEST

/* World points for the projections through python3-mrcal. */
#define NX 4
static const dltcal_point3 PX[NX] = {
    {0.1, -0.2, 0.3}, {1.5, 0.7, -0.4}, {-0.8, 0.25, 1.1}, {0.6, -1.2, -0.9}};

/* A python3-mrcal program: "read PATH" or "write PATH r0 r1 r2 t0 t1 t2"
 * (a pinhole model with those extrinsics, written by mrcal). Either way it
 * then reads PATH with mrcal and prints mrcal.R_from_r(r) (9 numbers) and
 * the pixels of the points PX through mrcal.transform_point_rt(rt, X) and
 * mrcal.project (2 NX numbers). */
static const char *const pose_py =
    "import sys, mrcal, numpy as np\n"
    "mode, path = sys.argv[1], sys.argv[2]\n"
    "if mode == 'write':\n"
    "    rt = np.array([float(x) for x in sys.argv[3:9]])\n"
    "    mrcal.cameramodel(intrinsics=('LENSMODEL_PINHOLE', np.array([1200., 1190, 640.5, "
    "479.25])),\n"
    "                      extrinsics_rt_fromref=rt, imagersize=(1280, 960)).write(path)\n"
    "m = mrcal.cameramodel(path)\n"
    "rt = m.extrinsics_rt_fromref()\n"
    "X = np.array([[0.1, -0.2, 0.3], [1.5, 0.7, -0.4], [-0.8, 0.25, 1.1], [0.6, -1.2, -0.9]])\n"
    "q = mrcal.project(mrcal.transform_point_rt(rt, X), *m.intrinsics())\n"
    "print(*['%.17g' % v for v in mrcal.R_from_r(rt[:3]).ravel()],\n"
    "      *['%.17g' % v for v in q.ravel()])\n";

/* Run pose_py on path (args: "read" or "write r0 ... t2"): R and q (out). */
static void python_pose(const char *path, const char *args, double R[9], dltcal_point2 *q)
{
    char script[512], cmd[2048];
    snprintf(script, sizeof script, "%s/pose.py", dir);
    FILE *f = fopen(script, "w");
    ck_assert_ptr_nonnull(f);
    fputs(pose_py, f);
    fclose(f);
    const char *mode = strncmp(args, "write", 5) ? "read" : "write";
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s %s %s %s", script, mode, path,
             strcmp(mode, "write") ? "" : args + 5);
    FILE *p = popen(cmd, "r");
    ck_assert_ptr_nonnull(p);
    int got = 0;
    for (int k = 0; k < 9; k++)
        got += fscanf(p, "%lf", &R[k]);
    for (int i = 0; i < NX; i++)
        got += fscanf(p, "%lf %lf", &q[i].u, &q[i].v);
    int status = pclose(p);
    ck_assert_msg(got == 9 + 2 * NX && status == 0, "python3-mrcal on %s: %d numbers", path,
                  got);
}

/* cam's R equals mrcal's R_from_r of the file's r, and dltcal's pixels of
 * PX equal mrcal's (transform_point_rt, then project). */
static void same_pose(const dltcal_camera *cam, const double R[9], const dltcal_point2 *qm,
                      const char *what)
{
    for (int k = 0; k < 9; k++)
        ck_assert_msg(fabs(R[k] - cam->R[k / 3][k % 3]) <= 1e-12,
                      "%s: mrcal.R_from_r(r)[%d] %.17g, dltcal's R %.17g", what, k, R[k],
                      cam->R[k / 3][k % 3]);
    dltcal_point2 q[NX];
    dltcal_project_world(cam, NX, PX, q);
    for (int i = 0; i < NX; i++) {
        const double e = hypot(q[i].u - qm[i].u, q[i].v - qm[i].v);
        ck_assert_msg(e <= 1e-9, "%s: point %d: dltcal (%.6f, %.6f), mrcal.project (%.6f, "
                      "%.6f)", what, i, q[i].u, q[i].v, qm[i].u, qm[i].v);
    }
}

/* Debian's python3-mrcal reads our files to the same numbers, the same
 * rotation (mrcal.R_from_r) and the same pixels (mrcal.project of the
 * world points moved by mrcal.transform_point_rt). */
START_TEST(test_python_mrcal_reads_ours)
{
    make_dir();
    dltcal_camera cam = {1234.5678901234567, 1230.1, 0, 640.25, 479.75,
                         {{0.36, 0.48, -0.8}, {-0.8, 0.6, 0}, {0.48, 0.64, 0.6}},
                         {0.1, -0.2, 3.3}};
    dltcal_model m;
    ck_assert_int_eq(dltcal_model_from_camera(&cam, 1280, 960, &m, NULL), DLTCAL_OK);
    char path[512], cmd[1024];
    snprintf(path, sizeof path, "%s/py.cameramodel", dir);
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_model_write(path, &m, NULL, &err), DLTCAL_OK);
    snprintf(cmd, sizeof cmd,
             "/usr/bin/python3 -c \"import mrcal, sys; c = mrcal.cameramodel('%s'); "
             "l, i = c.intrinsics(); print(l, *[repr(float(x)) for x in i], "
             "*[repr(float(x)) for x in c.extrinsics_rt_fromref()], *c.imagersize())\"",
             path);
    FILE *p = popen(cmd, "r");
    ck_assert_ptr_nonnull(p);
    char lens[64];
    double v[10];
    unsigned size[2];
    int got = fscanf(p, "%63s %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %u %u", lens, &v[0],
                     &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &size[0],
                     &size[1]);
    int status = pclose(p);
    ck_assert_msg(got == 13 && status == 0, "python3-mrcal could not read %s (%d fields)", path,
                  got);
    ck_assert_str_eq(lens, "LENSMODEL_PINHOLE");
    for (int k = 0; k < 4; k++)
        ck_assert(v[k] == m.intrinsics[k]);
    for (int k = 0; k < 6; k++)
        ck_assert(v[4 + k] == m.extrinsics[k]);
    ck_assert(size[0] == 1280 && size[1] == 960);
    double R[9];
    dltcal_point2 qm[NX];
    python_pose(path, "read", R, qm);
    same_pose(&cam, R, qm, "our file in python3-mrcal");
    dltcal_model_free(&m);
}
END_TEST

/* A model python3-mrcal writes with a known pose, read by ours: the camera
 * has mrcal's rotation and projects as mrcal does. */
START_TEST(test_we_read_mrcal_pose)
{
    make_dir();
    char path[512];
    snprintf(path, sizeof path, "%s/pose.cameramodel", dir);
    double R[9];
    dltcal_point2 qm[NX];
    python_pose(path, "write 0.3 -0.5 0.2 0.1 -0.2 3.3", R, qm);
    dltcal_model m;
    dltcal_error err = {0};
    ck_assert_msg(dltcal_model_read(path, &m, &err) == DLTCAL_OK, "%s", err.message);
    dltcal_camera cam;
    ck_assert_int_eq(dltcal_model_to_camera(&m, &cam), DLTCAL_OK);
    ck_assert(cam.t[0] == 0.1 && cam.t[1] == -0.2 && cam.t[2] == 3.3);
    same_pose(&cam, R, qm, "mrcal's file in dltcal");
    dltcal_model_free(&m);
}
END_TEST

/* Files mrcal writes, through its C writer and its Python API, read by ours. */
START_TEST(test_we_read_mrcals)
{
    make_dir();
    char path[512];
    snprintf(path, sizeof path, "%s/fromc.cameramodel", dir);
    mrcal_cameramodel_t *mm = malloc(sizeof *mm + 12 * sizeof(double));
    memset(mm, 0, sizeof *mm);
    mm->lensmodel.type = MRCAL_LENSMODEL_OPENCV8;
    const double intr[12] = {1761.5, 1761.25, 1965.75, 1087.5, -0.0125, 0.0359, 0, 0.0005,
                             0.0197, 0.0148, -0.0562, 0.05};
    memcpy(mm->intrinsics, intr, sizeof intr);
    const double rt[6] = {0.02, -0.3, -0.01, 1, 2, -3};
    memcpy(mm->rt_cam_ref, rt, sizeof rt);
    mm->imagersize[0] = 4000;
    mm->imagersize[1] = 2200;
    ck_assert(mrcal_write_cameramodel_file(path, mm));
    free(mm);
    dltcal_model m;
    dltcal_error err = {0};
    ck_assert_msg(dltcal_model_read(path, &m, &err) == DLTCAL_OK, "%s", err.message);
    ck_assert_str_eq(m.lensmodel, "LENSMODEL_OPENCV8");
    ck_assert_int_eq(m.nintrinsics, 12);
    for (int k = 0; k < 12; k++) /* mrcal's %f keeps 6 decimals */
        ck_assert_msg(fabs(m.intrinsics[k] - intr[k]) <= 5e-7, "intrinsic %d", k);
    ck_assert(m.imagersize[0] == 4000);
    dltcal_model_free(&m);

    if (!have_python)
        return;
    snprintf(path, sizeof path, "%s/frompy.cameramodel", dir);
    char cmd[1024];
    snprintf(cmd, sizeof cmd,
             "/usr/bin/python3 -c \"import mrcal, numpy as np; mrcal.cameramodel("
             "intrinsics=('LENSMODEL_OPENCV5', np.array([1000., 1001, 640, 480, -0.1, 0.01, "
             "0.001, -0.002, 0.003])), extrinsics_rt_fromref=np.array([0.1, 0.2, 0.3, 1, 2, 3.]), "
             "imagersize=(1280, 960)).write('%s')\"",
             path);
    ck_assert_int_eq(system(cmd), 0);
    ck_assert_msg(dltcal_model_read(path, &m, &err) == DLTCAL_OK, "%s", err.message);
    ck_assert_str_eq(m.lensmodel, "LENSMODEL_OPENCV5");
    ck_assert_int_eq(m.nintrinsics, 9);
    ck_assert(m.intrinsics[1] == 1001 && m.extrinsics[5] == 3);
    dltcal_model_free(&m);
}
END_TEST

/* Issue 22, item 24: a key given twice was refused only while the first
 * came among the first 64 keys; now wherever it comes. More than 4096
 * keys: not a model. */
START_TEST(test_duplicate_key_anywhere)
{
    const size_t cap = 4200 * 24 + 256;
    char *text = malloc(cap);
    for (int n = 70; n <= 4100; n += 4030) {
        size_t len = (size_t)snprintf(text, cap, "{ 'lensmodel': 'LENSMODEL_PINHOLE',\n");
        for (int i = 0; i < n; i++)
            len += (size_t)snprintf(text + len, cap - len, "'k%d': %d,\n", i, i);
        len += (size_t)snprintf(text + len, cap - len,
                                "'intrinsics': [1, 1, 0, 0], 'extrinsics': [0,0,0,0,0,0],\n"
                                "'imagersize': [2, 2], 'k%d': 0 }\n", n - 1);
        dltcal_model m;
        dltcal_error err = {0};
        ck_assert_int_eq(dltcal_model_parse(text, len, "dup", &m, &err), DLTCAL_EPARSE);
        if (n == 70)
            ck_assert_msg(strstr(err.message, "dup:73: a duplicate key: k69"), "%s", err.message);
        else
            ck_assert_msg(strstr(err.message, "more than 4096 keys"), "%s", err.message);
    }
    free(text);
}
END_TEST

/* The writer quotes what is not its own: a comment's carriage return
 * (a line break to Python's reader) or escape sequence cannot end the
 * comment, and a lens model must be one mrcal knows (it is written inside
 * the dict as it is: a quote in it would write another key). */
START_TEST(test_writer_quotes)
{
    char path[300];
    make_dir();
    snprintf(path, sizeof path, "%s/q.cameramodel", dir);
    double p[4] = {1000, 1000, 640, 480};
    dltcal_model m = {"LENSMODEL_PINHOLE", 4, p, {0, 0, 0, 0, 0, 5}, {1280, 960}}, back;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_model_write(path, &m, "from a\r'imagersize': [1, 1],\033[2J\nline 2",
                                        &err),
                     DLTCAL_OK);
    ck_assert_int_eq(dltcal_model_read(path, &back, &err), DLTCAL_OK);
    ck_assert(back.imagersize[0] == 1280 && back.intrinsics[0] == 1000);
    dltcal_model_free(&back);
    FILE *f = fopen(path, "r");
    char text[2048] = {0};
    ck_assert(f && fread(text, 1, sizeof text - 1, f) > 0);
    fclose(f);
    ck_assert_msg(strstr(text, "# from a\\x0d'imagersize': [1, 1],\\x1b[2J\n# line 2\n") &&
                      !strchr(text, '\r') && !strchr(text, '\033'),
                  "%s", text);
    snprintf(m.lensmodel, sizeof m.lensmodel, "LENSMODEL_PINHOLE', 'x': 1, '");
    ck_assert_int_eq(dltcal_model_write(path, &m, NULL, &err), DLTCAL_EINVAL);
    ck_assert_msg(strstr(err.message, "not a lens model of mrcal's"), "%s", err.message);
    snprintf(m.lensmodel, sizeof m.lensmodel, "LENSMODEL_OPENCV4");
    ck_assert_int_eq(dltcal_model_write(path, &m, NULL, &err), DLTCAL_EINVAL);
    unlink(path);
    rmdir(dir);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("models");
    TCase *tc = tcase_create("mrcal");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_mrcal_reads_ours);
    have_python = tu_need("/usr/bin/python3", "python3-mrcal's reader and writer");
    if (have_python) {
        tcase_add_test(tc, test_python_mrcal_reads_ours);
        tcase_add_test(tc, test_we_read_mrcal_pose);
    }
    tcase_add_test(tc, test_we_read_mrcals);
    tcase_add_test(tc, test_duplicate_key_anywhere);
    tcase_add_test(tc, test_writer_quotes);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
