/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_profile.c: the camera profiles read back (dltcal's, easyWand's and
 * DLTdv 8's rows, Argus's sba profile), their lens in each pixel
 * convention, and every malformed file named by its line. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static char dir[] = "/tmp/check_profile.XXXXXX";

static void setup(void) { ck_assert_ptr_nonnull(mkdtemp(dir)); }
static void teardown(void)
{
    char cmd[64];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    ck_assert_int_eq(system(cmd), 0);
}

/* text written to DIR/name; the path into path[256]. */
static void put(const char *name, const char *text, char *path)
{
    snprintf(path, 256, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
}

/* What dltcal_profile_write() writes reads back bit for bit, and its lens
 * is the lens it was made of, in every convention (t1's sign included). */
START_TEST(test_round_trip)
{
    const dltcal_lens L = {DLTCAL_LENS_OPENCV5, {1000, 1000, 630.25, 500.5, -0.2, 0.05, 0.001,
                                                 -0.0005, 0.01, 0, 0, 0, 0}};
    for (int conv = 0; conv < 4; conv++) {
        dltcal_profile p[2], *back = NULL;
        ck_assert_int_eq(dltcal_profile_from_lens(&L, 1280, 1024, (dltcal_pixels)conv, &p[0],
                                                  NULL), DLTCAL_OK);
        p[1] = p[0];
        p[1].f = 2000;
        char path[256];
        snprintf(path, sizeof path, "%s/p%d.txt", dir, conv);
        dltcal_error e = {0};
        ck_assert_int_eq(dltcal_profile_write(path, 2, p, &e), DLTCAL_OK);
        size_t n = 0;
        ck_assert_int_eq(dltcal_profile_read(path, &n, &back, &e), DLTCAL_OK);
        ck_assert_uint_eq(n, 2);
        ck_assert(memcmp(&back[0], &p[0], sizeof p[0]) == 0);
        ck_assert(back[1].f == 2000);
        dltcal_lens got;
        ck_assert_int_eq(dltcal_lens_from_profile(&back[0], (dltcal_pixels)conv, &got),
                         DLTCAL_OK);
        ck_assert_int_eq(got.lensmodel, DLTCAL_LENS_OPENCV5);
        for (int k = 0; k < DLTCAL_NPARAMS; k++)
            ck_assert(fabs(got.p[k] - L.p[k]) <= 1e-12 * (1 + fabs(L.p[k])));
        dltcal_free(back);
    }
}
END_TEST

/* easyWand's rows with commas and a flag in the seventh column, an aspect
 * ratio, the smallest lens model; Argus's 17 columns. */
START_TEST(test_tools)
{
    char path[256];
    put("ew.csv", "# easyWand\n1,1200,1920,1080,959.5,539.5,1,0,0,0,0,0\r\n"
                  "2,1100,1920,1080,960,540,0,-0.1,0.02,0,0,0\r\n"
                  "3 1100 1920 1080 960 540 1.01 -0.1 0.02 0 0.001 0.003\n", path);
    dltcal_profile *p = NULL;
    size_t n = 0;
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_profile_read(path, &n, &p, &e), DLTCAL_OK);
    ck_assert_uint_eq(n, 3);
    dltcal_lens l[3];
    for (int i = 0; i < 3; i++)
        ck_assert_int_eq(dltcal_lens_from_profile(&p[i], DLTCAL_PIXELS_MATLAB, &l[i]),
                         DLTCAL_OK);
    ck_assert_int_eq(l[0].lensmodel, DLTCAL_LENS_PINHOLE);
    ck_assert(l[0].p[DLTCAL_PARAM_CX] == 958.5 && l[0].p[DLTCAL_PARAM_CY] == 538.5);
    ck_assert_int_eq(l[1].lensmodel, DLTCAL_LENS_OPENCV4);
    ck_assert(l[1].p[DLTCAL_PARAM_FY] == 1100); /* 0: a flag, not an aspect */
    ck_assert_int_eq(l[2].lensmodel, DLTCAL_LENS_OPENCV5);
    ck_assert(l[2].p[DLTCAL_PARAM_FY] == 1100 * 1.01 && l[2].p[DLTCAL_PARAM_K3] == 0.003);
    dltcal_free(p);
    put("argus-sba-profile.txt",
        "1500 640 512 1 0 -0.1 0.01 0.001 0.002 0.003 1 0 0 0 0 0 0\n"
        "1400 650 500 1 0 0 0 0 0 0 0.7071 0.7071 0 0 1 2 3\n", path);
    ck_assert_int_eq(dltcal_profile_read(path, &n, &p, &e), DLTCAL_OK);
    ck_assert_uint_eq(n, 2);
    ck_assert(p[0].f == 1500 && p[0].width == 1280 && p[0].height == 1024);
    ck_assert(p[0].k1 == -0.1 && p[0].k2 == 0.01 && p[0].t1 == 0.001 && p[0].t2 == 0.002 &&
              p[0].k3 == 0.003);
    ck_assert_int_eq(dltcal_lens_from_profile(&p[0], DLTCAL_PIXELS_BOTTOM_LEFT_0, &l[0]),
                     DLTCAL_OK);
    ck_assert(l[0].p[DLTCAL_PARAM_CY] == 1024 - 1 - 512 && l[0].p[DLTCAL_PARAM_P1] == -0.001);
    ck_assert_int_eq(dltcal_lens_from_profile(&p[1], DLTCAL_PIXELS_OPENCV, &l[1]), DLTCAL_OK);
    ck_assert_int_eq(l[1].lensmodel, DLTCAL_LENS_PINHOLE);
    dltcal_free(p);
}
END_TEST

/* Each malformed file: the status and the line in the message. */
START_TEST(test_refused)
{
    static const struct {
        const char *text;
        int st;
        const char *says;
    } bad[] = {
        {"1 1 2 3 4 5 1 0 0 0 0\n", DLTCAL_EPARSE, "t.txt:1: 11 numbers"},
        {"1 1000 640 480 320 240 1 0 0 0 0 0\n3 1000 640 480 320 240 1 0 0 0 0 0\n",
         DLTCAL_EPARSE, "t.txt:2: cam# 3 on row 2"},
        {"1 1000 640 480 320 240 1 0 0 0 0 0\n1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17\n",
         DLTCAL_EPARSE, "t.txt:2: 17 numbers, but the first row has 12"},
        {"1500 640 512 1 0.5 0 0 0 0 0 1 0 0 0 0 0 0\n", DLTCAL_EUNSUPPORTED,
         "t.txt:1: a skew of 0.5"},
        {"1 1000 640 x 320 240 1 0 0 0 0 0\n", DLTCAL_EPARSE, "t.txt:1: field 4 is not"},
        {"1 -1000 640 480 320 240 1 0 0 0 0 0\n", DLTCAL_EPARSE, "t.txt:1: the focal"},
        {"# nothing\n\n", DLTCAL_EPARSE, "no camera profile row"},
        /* an image size beyond --imagersize's: it wrapped in the rig's
         * (unsigned) sizes, and a model said 1410065408 */
        {"1 1000 1280 1e10 640 512 1 0 0 0 0 0\n", DLTCAL_EPARSE,
         "t.txt:1: an image of 1280 x 10000000000 pixels: at most 1000000"},
        {"1 1000 4294967296.4 1024 640 512 1 0 0 0 0 0\n", DLTCAL_EPARSE, "t.txt:1: an image"},
        {"1 1000 1000000.5 1024 640 512 1 0 0 0 0 0\n", DLTCAL_EPARSE, "t.txt:1: an image"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char path[256];
        put("t.txt", bad[i].text, path);
        dltcal_profile *p = (dltcal_profile *)1;
        size_t n = 7;
        dltcal_error e = {0};
        ck_assert_int_eq(dltcal_profile_read(path, &n, &p, &e), bad[i].st);
        ck_assert_msg(strstr(e.message, bad[i].says), "%s", e.message);
        ck_assert(p == NULL && n == 0);
    }
    dltcal_error e = {0};
    size_t n;
    dltcal_profile *p;
    char path[256];
    put("t.txt", "1 1000 1000000 1000000 640 512 1 0 0 0 0 0\n", path); /* the largest */
    ck_assert_int_eq(dltcal_profile_read(path, &n, &p, &e), DLTCAL_OK);
    ck_assert(n == 1 && p[0].width == 1000000);
    dltcal_free(p);
    ck_assert_int_eq(dltcal_profile_read(NULL, &n, &p, &e), DLTCAL_EINVAL);
    const dltcal_profile z = {0};
    dltcal_lens l;
    ck_assert_int_eq(dltcal_lens_from_profile(&z, DLTCAL_PIXELS_OPENCV, &l), DLTCAL_EINVAL);
    dltcal_profile q = {1000, 640, 480, 320, 240, 1, NAN, 0, 0, 0, 0};
    ck_assert_int_eq(dltcal_lens_from_profile(&q, DLTCAL_PIXELS_OPENCV, &l), DLTCAL_ENONFINITE);
    q.k1 = 0;
    q.height = 0;
    ck_assert_int_eq(dltcal_lens_from_profile(&q, DLTCAL_PIXELS_BOTTOM_LEFT, &l), DLTCAL_EINVAL);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("profile");
    TCase *tc = tcase_create("profile");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_round_trip);
    tcase_add_test(tc, test_tools);
    tcase_add_test(tc, test_refused);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
