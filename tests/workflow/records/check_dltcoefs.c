/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_dltcoefs.c: the DLT coefficient files and camera profiles of the
 * motion-capture tools (src/workflow/records/dltcoefs.c, profile.c) are
 * read as DLTdv and Argus write them and written so that they read back
 * exactly, in every pixel convention; what a file cannot hold is refused
 * by name. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static char dir[] = "/tmp/check_dltfiles.XXXXXX";

static void setup(void) { ck_assert_ptr_nonnull(mkdtemp(dir)); }
static void teardown(void)
{
    char cmd[64];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    ck_assert_int_eq(system(cmd), 0);
}

static int parse(const char *text, int rows, size_t *n, double **L, dltcal_error *e)
{
    return dltcal_dlt_parse(text, strlen(text), "t.csv", rows, n, L, e);
}

/* As DLTdv and Argus write them: commas, CRLF, any number format. */
START_TEST(test_parse)
{
    char text[1024] = "";
    for (int r = 0; r < 11; r++) {
        char line[64];
        snprintf(line, sizeof line, "%d.5, -%d.25e-2 ,%d\r\n", r, r + 1, 100 * r);
        strcat(text, line);
    }
    size_t n;
    double *L;
    dltcal_error e = {0};
    ck_assert_int_eq(parse(text, 11, &n, &L, &e), DLTCAL_OK);
    ck_assert_int_eq(n, 3);
    for (int r = 0; r < 11; r++) {
        ck_assert(L[0 * 11 + r] == r + 0.5);
        char want[32];
        snprintf(want, sizeof want, "-%d.25e-2", r + 1);
        ck_assert(L[1 * 11 + r] == strtod(want, NULL)); /* strtod's rounding */
        ck_assert(L[2 * 11 + r] == 100 * r);
    }
    dltcal_free(L);
}
END_TEST

static void refused(const char *text, int rows, int status, const char *words)
{
    size_t n = 99;
    double *L = (double *)1;
    dltcal_error e = {0};
    ck_assert_int_eq(parse(text, rows, &n, &L, &e), status);
    ck_assert_ptr_null(L);
    ck_assert_int_eq(n, 0);
    if (!strstr(e.message, words))
        ck_abort_msg("message '%s' lacks '%s'", e.message, words);
}

START_TEST(test_refused)
{
    const char *ten = "1\n2\n3\n4\n5\n6\n7\n8\n9\n10\n";
    refused(ten, 11, DLTCAL_EPARSE, "t.csv:10: 10 rows");
    refused("1\n2\n3\n4\n5\n6\n7\n8\n9\n10\n11\n12\n", 11, DLTCAL_EPARSE,
            "t.csv:12: more than 11 rows");
    refused("1,2\n2,3\n3\n", 11, DLTCAL_EPARSE, "t.csv:3: 1 columns, but the first row has 2");
    refused("1\n2\nabc\n", 11, DLTCAL_EPARSE, "t.csv:3: field 1 is not a number");
    refused("1\n2,nan\n", 11, DLTCAL_EPARSE, "t.csv:2: field 2 is not finite");
    refused("1\n2,1e999\n", 11, DLTCAL_EPARSE, "t.csv:2: field 2 is not finite");
    refused("", 11, DLTCAL_EPARSE, "0 rows");
    refused("1\n2\n", 9, DLTCAL_EINVAL, "invalid argument");
    /* A NUL inside a number must not truncate it. */
    size_t n;
    double *L;
    dltcal_error e = {0};
    const char nul[] = "1\n2\n3\0" "5\n4\n5\n6\n7\n8\n9\n10\n11\n";
    ck_assert_int_eq(dltcal_dlt_parse(nul, sizeof nul - 1, "t.csv", 11, &n, &L, &e),
                     DLTCAL_EPARSE);
    ck_assert(strstr(e.message, "t.csv:3: a NUL byte") != NULL);
    ck_assert_int_eq(dltcal_dlt_read("/nonexistent/dlt.csv", 11, &n, &L, &e), DLTCAL_EIO);
}
END_TEST

/* Cameras out and back in every convention: exact to 1e-12. */
START_TEST(test_round_trip)
{
    static const dltcal_pixels convs[] = {DLTCAL_PIXELS_OPENCV, DLTCAL_PIXELS_MATLAB,
                                          DLTCAL_PIXELS_BOTTOM_LEFT,
                                          DLTCAL_PIXELS_BOTTOM_LEFT_0};
    tu_rng r;
    tu_seed(&r, 31);
    enum { NC = 5 };
    dltcal_projection P[NC], *back;
    double heights[NC];
    for (int i = 0; i < NC; i++) {
        dltcal_camera cam;
        double w;
        tu_random_camera(&r, 1, &cam, &w, &heights[i]);
        dltcal_compose(&cam, &P[i]);
    }
    char path[128];
    snprintf(path, sizeof path, "%s/dlt.csv", dir);
    for (size_t c = 0; c < sizeof convs / sizeof convs[0]; c++) {
        dltcal_error e = {0};
        size_t n;
        ck_assert_int_eq(dltcal_dlt_write_cameras(path, convs[c], NC, heights, NC, P, &e),
                         DLTCAL_OK);
        ck_assert_int_eq(dltcal_dlt_read_cameras(path, convs[c], NC, heights, &n, &back, &e),
                         DLTCAL_OK);
        ck_assert_int_eq(n, NC);
        for (int i = 0; i < NC; i++)
            for (int k = 0; k < 12; k++) {
                double want = (&P[i].m[0][0])[k] / P[i].m[2][3];
                double got = (&back[i].m[0][0])[k];
                ck_assert(fabs(got - want) <= 1e-12 * fmax(1, fabs(want)));
            }
        dltcal_free(back);
    }
    /* The file: 11 lines of NC comma-separated numbers. */
    FILE *f = fopen(path, "r");
    ck_assert_ptr_nonnull(f);
    char line[1024];
    int lines = 0;
    while (fgets(line, sizeof line, f)) {
        int commas = 0;
        for (char *p = line; *p; p++)
            commas += *p == ',';
        ck_assert_int_eq(commas, NC - 1);
        lines++;
    }
    fclose(f);
    ck_assert_int_eq(lines, 11);
}
END_TEST

START_TEST(test_cameras_refused)
{
    dltcal_projection P[2] = {{{{1000, 0, 320, 5}, {0, 1000, 240, 3}, {0, 0, 1, 2}}},
                              {{{1000, 0, 320, 0}, {0, 1000, 240, 0}, {0, 0, 1, 0}}}};
    char path[128];
    snprintf(path, sizeof path, "%s/origin.csv", dir);
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_dlt_write_cameras(path, DLTCAL_PIXELS_OPENCV, 0, NULL, 2, P, &e),
                     DLTCAL_EORIGIN);
    ck_assert(strstr(e.message, "camera 2: the world origin") != NULL);
    ck_assert_int_eq(access(path, F_OK), -1); /* nothing written */
    ck_assert_int_eq(dltcal_dlt_write_cameras(path, DLTCAL_PIXELS_BOTTOM_LEFT, 0, NULL, 1, P,
                                              &e),
                     DLTCAL_EINVAL);
    ck_assert(strstr(e.message, "'bottom-left' flips y") != NULL);
    const double two[2] = {480, 0};
    ck_assert_int_eq(dltcal_dlt_write_cameras(path, DLTCAL_PIXELS_BOTTOM_LEFT, 3, two, 1, P,
                                              &e),
                     DLTCAL_EINVAL);
    ck_assert_int_eq(access(path, F_OK), -1);
    double L[8] = {1, 2, 3, 4, 5, 6, 7, NAN};
    ck_assert_int_eq(dltcal_dlt_write(path, 8, 1, L, &e), DLTCAL_EINVAL);
    ck_assert(strstr(e.message, "camera 1: coefficient 8 is not finite") != NULL);
}
END_TEST

/* A plane's 8 coefficients, as written and read. */
START_TEST(test_dlt8_file)
{
    double L[16], *got;
    for (int i = 0; i < 16; i++)
        L[i] = (i - 7.25) / 3;
    char path[128];
    snprintf(path, sizeof path, "%s/dlt8.csv", dir);
    dltcal_error e = {0};
    size_t n;
    ck_assert_int_eq(dltcal_dlt_write(path, 8, 2, L, &e), DLTCAL_OK);
    ck_assert_int_eq(dltcal_dlt_read(path, 8, &n, &got, &e), DLTCAL_OK);
    ck_assert_int_eq(n, 2);
    ck_assert(memcmp(got, L, sizeof L) == 0); /* %.17g reads back exactly */
    dltcal_free(got);
    ck_assert_int_eq(dltcal_dlt_read(path, 11, &n, &got, &e), DLTCAL_EPARSE);
}
END_TEST

/* The camera profile: the fields in each convention, the y flip's sign of
 * t1, the move of a profile that cannot hold fx != fy or a skew, the
 * models refused, and the file as written. */
START_TEST(test_profile)
{
    dltcal_lens L = {DLTCAL_LENS_OPENCV5, {1000, 1000, 630.25, 500.5, -0.2, 0.05, 0.001,
                                           -0.0005, 0.01, 0, 0, 0, 0}};
    dltcal_profile p;
    double move = -1;
    ck_assert_int_eq(dltcal_profile_from_lens(&L, 1280, 1024, DLTCAL_PIXELS_MATLAB, &p, &move),
                     DLTCAL_OK);
    ck_assert(p.f == 1000 && p.cx == 631.25 && p.cy == 501.5 && p.aspect == 1);
    ck_assert(p.width == 1280 && p.height == 1024 && p.t1 == 0.001 && p.t2 == -0.0005);
    ck_assert(p.k1 == -0.2 && p.k2 == 0.05 && p.k3 == 0.01);
    ck_assert(move <= 1e-12); /* fx = fy, no skew: exact */
    ck_assert_int_eq(
        dltcal_profile_from_lens(&L, 1280, 1024, DLTCAL_PIXELS_BOTTOM_LEFT, &p, NULL),
        DLTCAL_OK);
    ck_assert(p.cx == 631.25 && p.cy == 1024 - 500.5 && p.t1 == -0.001 && p.t2 == -0.0005);
    L.p[DLTCAL_PARAM_FY] = 1001; /* one focal length cannot hold fx != fy */
    ck_assert_int_eq(dltcal_profile_from_lens(&L, 1280, 1024, DLTCAL_PIXELS_OPENCV, &p, &move),
                     DLTCAL_OK);
    ck_assert(p.f == 1000.5 && move > 0.01 && move < 0.1); /* 0.042 px */
    L.p[DLTCAL_PARAM_FY] = 1000;
    L.p[DLTCAL_PARAM_SKEW] = 2;
    ck_assert_int_eq(dltcal_profile_from_lens(&L, 1280, 1024, DLTCAL_PIXELS_OPENCV, &p, &move),
                     DLTCAL_OK);
    ck_assert(move > 0.05 && move < 1); /* 0.13 px */
    L.lensmodel = DLTCAL_LENS_OPENCV8;
    ck_assert_int_eq(dltcal_profile_from_lens(&L, 1280, 1024, DLTCAL_PIXELS_OPENCV, &p, &move),
                     DLTCAL_EUNSUPPORTED);
    ck_assert_int_eq(dltcal_profile_from_lens(&L, 0, 1024, DLTCAL_PIXELS_OPENCV, &p, &move),
                     DLTCAL_EINVAL);
    const dltcal_profile two[2] = {{1000, 1280, 1024, 631.25, 501.5, 1, -0.2, 0.05, 0.001,
                                    -0.0005, 0.01},
                                   {0.1, 2, 3, 4, 5, 1, 0, 0, 0, 0, 0}};
    char path[128], text[512] = {0};
    snprintf(path, sizeof path, "%s/p-profile.txt", dir);
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_profile_write(path, 2, two, &e), DLTCAL_OK);
    FILE *f = fopen(path, "r");
    ck_assert_ptr_nonnull(f);
    ck_assert(fread(text, 1, sizeof text - 1, f) > 0);
    fclose(f);
    ck_assert_str_eq(text, "1 1000 1280 1024 631.25 501.5 1 -0.20000000000000001 "
                           "0.050000000000000003 0.001 -0.00050000000000000001 "
                           "0.01\n2 0.10000000000000001 2 3 4 5 1 0 0 0 0 0\n");
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("dltfiles");
    TCase *tc = tcase_create("dltfiles");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_parse);
    tcase_add_test(tc, test_refused);
    tcase_add_test(tc, test_round_trip);
    tcase_add_test(tc, test_cameras_refused);
    tcase_add_test(tc, test_dlt8_file);
    tcase_add_test(tc, test_profile);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
