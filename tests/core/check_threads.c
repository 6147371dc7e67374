/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_threads.c: the core is reentrant. dltcal_calibrate,
 * dltcal_calibrate_lens (with RANSAC), dltcal_calibrate_planar and
 * dltcal_triangulate_batch (what dltcal calibrate and triangulate --jobs
 * run on their threads) run from 8 threads at once give, bit for bit, what
 * one thread gives. Run it under
 * ThreadSanitizer with `make check SANITIZE=thread`. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <pthread.h>
#include <string.h>

#include "dltcal.h"
#include "testutil.h"

#define NT 8
#define NPT 60
#define NV 4

typedef struct {
    dltcal_point3 rig[NPT], board[NV][NPT];
    dltcal_point2 rig_q[NPT], board_q[NV][NPT];
    dltcal_rig_camera cams[2];
    dltcal_point2 pair_q[NPT * 2]; /* the rig's points in cams, point-major */
} scene;

typedef struct {
    dltcal_camera cam;
    dltcal_lens lens, planar;
    dltcal_pose poses[NV];
    dltcal_point3 X[NPT];     /* triangulated from cams */
    int st[4];
} answer;

static scene S;

/* A noisy 3D rig and a flat board in NV poses, of one OPENCV4 camera. */
static void make_scene(void)
{
    tu_rng r;
    tu_seed(&r, 41);
    dltcal_lens lens = {DLTCAL_LENS_OPENCV4, {900, 905, 320, 240, -0.1, 0.02, 1e-3, -1e-3}};
    dltcal_pose pose = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {-0.5, -0.5, 3}};
    for (int i = 0; i < NPT; i++)
        S.rig[i] = (dltcal_point3){tu_uniform(&r, 0, 1), tu_uniform(&r, 0, 1),
                                   tu_uniform(&r, 0, 1)};
    ck_assert_int_eq(dltcal_project_world_lens(&lens, &pose, NPT, S.rig, S.rig_q), DLTCAL_OK);
    tu_add_noise(&r, 0.3, NPT, S.rig_q);
    S.rig_q[7].u += 40; /* an outlier for RANSAC */
    for (int v = 0; v < NV; v++) {
        /* about y by a, and for odd views about x by 0.3 after (these
         * were once 3x3s that were not rotations, which the projection
         * took without a word) */
        const double a = 0.35 * (v - 1.5), b = v % 2 ? 0.3 : 0;
        const double R[3][3] = {{cos(a), 0, sin(a)},
                                {sin(b) * sin(a), cos(b), -sin(b) * cos(a)},
                                {-cos(b) * sin(a), sin(b), cos(b) * cos(a)}};
        dltcal_pose bp;
        memcpy(bp.R, R, sizeof R);
        bp.t[0] = -0.4, bp.t[1] = -0.3, bp.t[2] = 2.5;
        for (int i = 0; i < NPT; i++)
            S.board[v][i] = (dltcal_point3){0.1 * (i % 10), 0.1 * (i / 10), 0};
        ck_assert_int_eq(dltcal_project_world_lens(&lens, &bp, NPT, S.board[v], S.board_q[v]),
                         DLTCAL_OK);
        tu_add_noise(&r, 0.3, NPT, S.board_q[v]);
    }
    for (int k = 0; k < 2; k++) {
        dltcal_point2 q[NPT];
        S.cams[k].has_lens = 1;
        S.cams[k].lens = lens;
        S.cams[k].pose = pose;
        S.cams[k].pose.t[0] -= 0.8 * k;
        ck_assert_int_eq(dltcal_project_world_lens(&lens, &S.cams[k].pose, NPT, S.rig, q),
                         DLTCAL_OK);
        tu_add_noise(&r, 0.3, NPT, q);
        for (int i = 0; i < NPT; i++)
            S.pair_q[2 * i + k] = q[i];
    }
}

static void *solve(void *out)
{
    answer *a = out;
    unsigned char outlier[NV][NPT];
    dltcal_lens_view views[NV];
    a->st[0] = dltcal_calibrate(NPT, S.rig, S.rig_q, NULL, &a->cam, NULL);
    memset(views, 0, sizeof views);
    views[0].n = NPT, views[0].world = S.rig, views[0].image = S.rig_q;
    views[0].outlier = outlier[0];
    dltcal_lens_options lo = {0};
    lo.lensmodel = DLTCAL_LENS_OPENCV4;
    lo.reject_outliers = 1;
    a->st[1] = dltcal_calibrate_lens(1, views, &lo, &a->lens, NULL);
    memset(views, 0, sizeof views);
    for (int v = 0; v < NV; v++) {
        views[v].n = NPT, views[v].world = S.board[v], views[v].image = S.board_q[v];
        views[v].outlier = outlier[v];
    }
    a->st[2] = dltcal_calibrate_planar(NV, views, &lo, &a->planar, NULL);
    for (int v = 0; v < NV; v++)
        a->poses[v] = views[v].pose;
    size_t bad = 1;
    a->st[3] = dltcal_triangulate_batch(2, S.cams, NPT, S.pair_q, NULL, a->X, NULL, &bad);
    a->st[3] = a->st[3] ? a->st[3] : (int)bad;
    return NULL;
}

START_TEST(test_threads)
{
    make_scene();
    static answer one, many[NT];
    memset(&one, 0, sizeof one);
    memset(many, 0, sizeof many);
    solve(&one);
    ck_assert_int_eq(one.st[0], DLTCAL_OK);
    ck_assert_int_eq(one.st[1], DLTCAL_OK);
    ck_assert_int_eq(one.st[2], DLTCAL_OK);
    ck_assert_int_eq(one.st[3], 0);
    ck_assert(fabs(one.X[3].x - S.rig[3].x) <= 0.05);
    ck_assert(fabs(one.lens.p[DLTCAL_PARAM_FX] - 900) <= 5);
    pthread_t th[NT];
    for (int i = 0; i < NT; i++)
        ck_assert_int_eq(pthread_create(&th[i], NULL, solve, &many[i]), 0);
    for (int i = 0; i < NT; i++)
        ck_assert_int_eq(pthread_join(th[i], NULL), 0);
    for (int i = 0; i < NT; i++)
        ck_assert_msg(memcmp(&many[i], &one, sizeof one) == 0,
                      "thread %d's answer differs from one thread's", i);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("threads");
    TCase *tc = tcase_create("threads");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_threads);
    suite_add_tcase(s, tc);
    return tu_run(s);
}
