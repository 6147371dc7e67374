/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_caliscope.c: caliscope's xy.csv as one view per camera and
 * instant (its columns found by name, obj_loc_z optional), every malformed
 * file named by its line, and the real session's counts. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static char dir[] = "/tmp/check_caliscope.XXXXXX";

static void setup(void) { ck_assert_ptr_nonnull(mkdtemp(dir)); }
static void teardown(void)
{
    char cmd[64];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    ck_assert_int_eq(system(cmd), 0);
}

static void put(const char *text, char *path)
{
    snprintf(path, 256, "%s/xy.csv", dir);
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
}

static const char header[] = "sync_index,cam_id,frame_index,frame_time,object_id,"
                             "keypoint_id,img_loc_x,img_loc_y,obj_loc_x,obj_loc_y\n";

START_TEST(test_views)
{
    char path[256], text[1024];
    snprintf(text, sizeof text, "%s"
             "416,1,413,48033.0,0,0,710.5,507.25,0.054,0.054\n"
             "416,1,413,48033.0,0,1,711.5,465.5,0.108,0.054\r\n"
             "416,3,410,48033.0,0,0,100,200,0.054,0.054\n"
             "\n"
             "417,1,414,48034.0,0,3,1,2,0.054,0.108\n", header);
    put(text, path);
    dltcal_views v;
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_caliscope_read(path, &v, &e), DLTCAL_OK);
    ck_assert_uint_eq(v.nviews, 3);
    ck_assert_str_eq(v.views[0].name, "sync416-cam1");
    ck_assert_str_eq(v.views[1].name, "sync416-cam3");
    ck_assert_str_eq(v.views[2].name, "sync417-cam1");
    ck_assert_uint_eq(v.views[0].n, 2);
    ck_assert(v.views[0].image[1].u == 711.5 && v.views[0].image[1].v == 465.5);
    ck_assert(v.views[0].world[1].x == 0.108 && v.views[0].world[1].y == 0.054 &&
              v.views[0].world[1].z == 0);
    ck_assert_int_eq(v.views[0].origin[1].line, 3);
    ck_assert_int_eq(v.views[2].origin[0].line, 6);
    ck_assert_ptr_null(v.views[0].weight);
    dltcal_views_free(&v);
    /* a newer layout: other columns, in another order, obj_loc_z */
    put("cam_id,sync_index,point_id,img_loc_y,img_loc_x,obj_loc_x,obj_loc_y,obj_loc_z\n"
        "0,5,7,20.5,10.5,1,2,3\n", path);
    ck_assert_int_eq(dltcal_caliscope_read(path, &v, &e), DLTCAL_OK);
    ck_assert_str_eq(v.views[0].name, "sync5-cam0");
    ck_assert(v.views[0].image[0].u == 10.5 && v.views[0].image[0].v == 20.5 &&
              v.views[0].world[0].z == 3);
    dltcal_views_free(&v);
}
END_TEST

START_TEST(test_refused)
{
    static const struct {
        const char *rows;
        const char *says;
    } bad[] = {
        {"416,1,413,48033.0,0,0,710.5,507.25,0.054\n", "xy.csv:2: not 10 fields"},
        {"416,1,413,48033.0,0,0,x,507.25,0.054,0.054\n", "xy.csv:2: img_loc_x: not a finite"},
        {"416,-1,413,48033.0,0,0,1,507.25,0.054,0.054\n", "xy.csv:2: cam_id: not a whole"},
        {"41.5,1,413,48033.0,0,0,1,507.25,0.054,0.054\n", "xy.csv:2: sync_index: not a whole"},
        {"416,1,413,48033.0,0,0,inf,507.25,0.054,0.054\n", "xy.csv:2: img_loc_x"},
        {"", "xy.csv:1: no observations"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char path[256], text[1024];
        snprintf(text, sizeof text, "%s%s", header, bad[i].rows);
        put(text, path);
        dltcal_views v;
        dltcal_error e = {0};
        ck_assert_int_eq(dltcal_caliscope_read(path, &v, &e), DLTCAL_EPARSE);
        ck_assert_msg(strstr(e.message, bad[i].says), "%s", e.message);
        ck_assert_uint_eq(v.nviews, 0);
    }
    char path[256];
    put("sync_index,cam_id,img_loc_x,img_loc_y,obj_loc_x\n", path);
    dltcal_views v;
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_caliscope_read(path, &v, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "no column 'obj_loc_y'"), "%s", e.message);
    ck_assert_int_eq(dltcal_caliscope_read(NULL, &v, &e), DLTCAL_EINVAL);
}
END_TEST

/* caliscope's 4-camera session: 1725 corners, as its README counts them. */
START_TEST(test_session)
{
    const char *path = tu_data("caliscope-4cam/calibration/extrinsic/xy.csv");
    dltcal_views v;
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_caliscope_read(path, &v, &e), DLTCAL_OK);
    size_t per[4] = {0}, total = 0;
    for (size_t i = 0; i < v.nviews; i++) {
        const char *cam = strstr(v.views[i].name, "-cam");
        ck_assert_ptr_nonnull(cam);
        per[atoi(cam + 4)] += v.views[i].n;
        total += v.views[i].n;
    }
    ck_assert_uint_eq(total, 1725);
    ck_assert(per[0] == 433 && per[1] == 529 && per[2] == 484 && per[3] == 279);
    dltcal_views_free(&v);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("caliscope");
    TCase *tc = tcase_create("caliscope");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_views);
    tcase_add_test(tc, test_refused);
    tu_add_test_if(tc, test_session, tu_data("caliscope-4cam/calibration/extrinsic/xy.csv"),
                   "caliscope's 4-camera session");
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
