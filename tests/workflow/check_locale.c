/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_locale.c: the workflow library reads and writes numbers the C way
 * whatever locale its caller set: under de_DE (decimal comma) "1.5" is
 * still 1.5 and 1000.5 is still written "1000.5". */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static char dir[] = "/tmp/check_locale.XXXXXX";

/* A comma locale, made with localedef into dir (LOCPATH), and set. */
static int comma_locale(void)
{
    char cmd[256];
    if (!mkdtemp(dir))
        return 0;
    snprintf(cmd, sizeof cmd,
             "localedef -i de_DE -f UTF-8 %s/de_DE.UTF-8 > /dev/null 2>&1", dir);
    if (system(cmd) != 0)
        return 0;
    setenv("LOCPATH", dir, 1);
    if (!setlocale(LC_ALL, "de_DE.UTF-8"))
        return 0;
    char s[16];
    snprintf(s, sizeof s, "%.1f", 1.5);
    return strcmp(s, "1,5") == 0; /* the locale is really in force */
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    ck_assert_ptr_nonnull(f);
    static char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return buf;
}

START_TEST(test_readers)
{
    dltcal_error err = {0};
    dltcal_model m;
    static const char model[] = "{ 'lensmodel': 'LENSMODEL_PINHOLE', "
                                "'intrinsics': [1000.5, 1001.25, 320.5, 240.75], "
                                "'extrinsics': [0, 0, 0, 0.5, 0, 0], "
                                "'imagersize': [640, 480] }\n";
    ck_assert_int_eq(dltcal_model_parse(model, sizeof model - 1, "m", &m, &err),
                     DLTCAL_OK);
    ck_assert(m.intrinsics[0] == 1000.5 && m.intrinsics[3] == 240.75 &&
              m.extrinsics[3] == 0.5);
    dltcal_model_free(&m);
    dltcal_projection P;
    static const char p[] = "1000.5 0 320.25 0 0 1000 240 0 0 0 1 5.5";
    ck_assert_int_eq(dltcal_projection_parse(p, sizeof p - 1, "p", &P, &err),
                     DLTCAL_OK);
    ck_assert(P.m[0][0] == 1000.5 && P.m[2][3] == 5.5);
    dltcal_vnlog *v;
    static const char vn[] = "# a b\n1.5 2.25\n";
    ck_assert_int_eq(dltcal_vnlog_open_text(vn, sizeof vn - 1, "v", &v, &err), DLTCAL_OK);
    ck_assert_int_eq(dltcal_vnlog_next(v, &err), 1);
    double x;
    ck_assert_int_eq(dltcal_vnlog_number(v, 1, &x, &err), DLTCAL_OK);
    ck_assert(x == 2.25);
    dltcal_vnlog_close(v);
    size_t n;
    double *L;
    static const char dlt[] = "1.5\n2.5\n3.5\n4.5\n5.5\n6.5\n7.5\n8.5\n9.5\n10.5\n11.5\n";
    ck_assert_int_eq(dltcal_dlt_parse(dlt, sizeof dlt - 1, "d", 11, &n, &L, &err), DLTCAL_OK);
    ck_assert(L[10] == 11.5);
    free(L);
    dltcal_tracks t;
    static const char xy[] = "pt1_cam1_X,pt1_cam1_Y,pt1_cam2_X,pt1_cam2_Y\n1.5,2.5,3.5,4.5\n";
    ck_assert_int_eq(dltcal_tracks_parse(xy, sizeof xy - 1, "x", 2, &t, &err), DLTCAL_OK);
    ck_assert(t.nobs == 2 && t.obs[1].q.v == 4.5);
    dltcal_tracks_free(&t);
}
END_TEST

START_TEST(test_writers)
{
    dltcal_error err = {0};
    char path[128];
    double intr[4] = {1000.5, 1001.25, 320.5, 240.75};
    dltcal_model m = {"LENSMODEL_PINHOLE", 4, intr, {0, 0, 0, 0.5, 0, 0}, {640, 480}};
    snprintf(path, sizeof path, "%s/m.cameramodel", dir);
    ck_assert_int_eq(dltcal_model_write(path, &m, NULL, &err), DLTCAL_OK);
    ck_assert(strstr(slurp(path), "1000.5") && !strstr(slurp(path), "1000,5"));
    dltcal_layout_point pts[1] = {{3, 1, {0.25, 1.5, 0}, 0}};
    dltcal_layout l = {1, pts};
    snprintf(path, sizeof path, "%s/l.vnl", dir);
    ck_assert_int_eq(dltcal_layout_write(path, &l, NULL, &err), DLTCAL_OK);
    ck_assert(strstr(slurp(path), "0.25 1.5") != NULL);
    double L[11] = {1.5, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
    snprintf(path, sizeof path, "%s/d.csv", dir);
    ck_assert_int_eq(dltcal_dlt_write(path, 11, 1, L, &err), DLTCAL_OK);
    ck_assert(strncmp(slurp(path), "1.5\n", 4) == 0);
    /* and what was written reads back the same, still under de_DE */
    dltcal_model back;
    snprintf(path, sizeof path, "%s/m.cameramodel", dir);
    ck_assert_int_eq(dltcal_model_read(path, &back, &err), DLTCAL_OK);
    ck_assert(back.intrinsics[1] == 1001.25);
    dltcal_model_free(&back);
    /* the caller's locale is left as it was */
    char s[16];
    snprintf(s, sizeof s, "%.1f", 1.5);
    ck_assert_str_eq(s, "1,5");
}
END_TEST

int main(void)
{
    Suite *s = suite_create("locale");
    TCase *tc = tcase_create("locale");
    if (comma_locale()) {
        tcase_add_test(tc, test_readers);
        tcase_add_test(tc, test_writers);
    } else {
        tu_skip("no de_DE locale could be made with localedef (Debian's locales)");
    }
    suite_add_tcase(s, tc);
    int st = tu_run(s);
    char cmd[64];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0)
        return 1;
    return st;
}
