/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_xyzpts.c: DLTdv's xyzpts.csv and xyzres.csv from triangulated
 * tracks (src/workflow/records/xyzpts.c) keep each frame in its row, are
 * written both or neither, and stay a size the tracks justify; the wand
 * is measured over the frames that have both ends. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static char dir[] = "/tmp/check_xyzpts.XXXXXX";

static void setup(void) { ck_assert_ptr_nonnull(mkdtemp(dir)); }
static void teardown(void)
{
    char cmd[64];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    ck_assert_int_eq(system(cmd), 0);
}

static const char *in_dir(const char *name)
{
    static char buf[4][128];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

static char *slurp(const char *path)
{
    static char text[4096];
    FILE *f = fopen(path, "r");
    if (!f)
        return NULL;
    const size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = 0;
    return text;
}

/* Tracks, and a result per sighting: X = (frame, point, 0.5), status ok
 * but for the point numbered bad. */
static void triangulated(const char *text, size_t ncams, long bad, dltcal_tracks *t,
                         dltcal_point3 **X, dltcal_triangulation **res)
{
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_tracks_parse(text, strlen(text), "t", ncams, t, &e), DLTCAL_OK);
    *X = calloc(t->nsightings + 1, sizeof **X);
    *res = calloc(t->nsightings + 1, sizeof **res);
    for (size_t s = 0; s < t->nsightings; s++) {
        const long f = t->frame[t->sighting[s].frame], p = t->point[t->sighting[s].point];
        (*X)[s] = (dltcal_point3){(double)f, (double)p, 0.5};
        (*res)[s].status = p == bad ? DLTCAL_EUNSEEN : DLTCAL_OK;
        (*res)[s].dltdv_res_px = 0.25;
    }
}

/* Issue 22, item 9: frames 1 and 3 became rows 1 and 2, and DLTdv reads
 * rows as frames: a NaN row for every frame missing, from frame 1 (or the
 * first, when it is below 1). */
START_TEST(test_frames_kept)
{
    dltcal_tracks t;
    dltcal_point3 *X;
    dltcal_triangulation *res;
    triangulated("# frame point camera u v\n1 4 1 1 1\n1 4 2 1 1\n3 2 1 1 1\n3 2 2 1 1\n"
                 "3 4 1 1 1\n3 4 2 1 1\n",
                 2, -1, &t, &X, &res);
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_xyzpts_write(in_dir("xyzpts.csv"), in_dir("xyzres.csv"), &t, X,
                                         res, &e),
                     DLTCAL_OK);
    ck_assert_str_eq(slurp(in_dir("xyzpts.csv")), "pt2_X,pt2_Y,pt2_Z,pt4_X,pt4_Y,pt4_Z\n"
                                                  "NaN,NaN,NaN,1,4,0.5\n"
                                                  "NaN,NaN,NaN,NaN,NaN,NaN\n"
                                                  "3,2,0.5,3,4,0.5\n");
    ck_assert_str_eq(slurp(in_dir("xyzres.csv")), "pt2_dltres,pt4_dltres\nNaN,0.25\n"
                                                  "NaN,NaN\n0.25,0.25\n");
    dltcal_tracks_free(&t);
    free(X);
    free(res);
    /* frames from 0, and from 5: rows from 0, and from 1 */
    triangulated("# frame point camera u v\n0 1 1 1 1\n0 1 2 1 1\n5 1 1 1 1\n5 1 2 1 1\n", 2,
                 -1, &t, &X, &res);
    ck_assert_int_eq(dltcal_xyzpts_write(in_dir("z.csv"), NULL, &t, X, res, &e), DLTCAL_OK);
    ck_assert_str_eq(slurp(in_dir("z.csv")), "pt1_X,pt1_Y,pt1_Z\n0,1,0.5\nNaN,NaN,NaN\n"
                                             "NaN,NaN,NaN\nNaN,NaN,NaN\nNaN,NaN,NaN\n5,1,0.5\n");
    ck_assert_ptr_null(slurp(in_dir("xyzres.csv.none")));
    dltcal_tracks_free(&t);
    free(X);
    free(res);
    triangulated("# frame point camera u v\n5 1 1 1 1\n5 1 2 1 1\n", 2, 1, &t, &X, &res);
    ck_assert_int_eq(dltcal_xyzpts_write(NULL, in_dir("r.csv"), &t, X, res, &e), DLTCAL_OK);
    ck_assert_str_eq(slurp(in_dir("r.csv")), "pt1_dltres\nNaN\nNaN\nNaN\nNaN\nNaN\n");
    dltcal_tracks_free(&t);
    free(X);
    free(res);
}
END_TEST

/* Issue 22, item 15: xyzpts.csv was written, then the exit was 2 because
 * xyzres.csv could not be: both or neither. */
START_TEST(test_both_or_neither)
{
    dltcal_tracks t;
    dltcal_point3 *X;
    dltcal_triangulation *res;
    triangulated("# frame point camera u v\n1 1 1 1 1\n1 1 2 1 1\n", 2, -1, &t, &X, &res);
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_xyzpts_write(in_dir("xyzpts.csv"), in_dir("no/xyzres.csv"), &t, X,
                                         res, &e),
                     DLTCAL_EIO);
    ck_assert_msg(strstr(e.message, "no/xyzres.csv"), "%s", e.message);
    struct stat sb;
    ck_assert_int_ne(stat(in_dir("xyzpts.csv"), &sb), 0);
    /* the batch: nothing in place before the commit */
    dltcal_file_batch b = {0};
    ck_assert_int_eq(dltcal_xyzpts_write_batch(&b, in_dir("a.csv"), in_dir("b.csv"), &t, X, res,
                                               &e),
                     DLTCAL_OK);
    ck_assert_int_ne(stat(in_dir("a.csv"), &sb), 0);
    ck_assert_int_eq(dltcal_file_batch_commit(&b, &e), DLTCAL_OK);
    ck_assert_int_eq(stat(in_dir("a.csv"), &sb), 0);
    ck_assert_int_eq(stat(in_dir("b.csv"), &sb), 0);
    ck_assert_int_eq(dltcal_xyzpts_write(NULL, NULL, &t, X, res, &e), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_xyzpts_write(in_dir("c.csv"), NULL, NULL, X, res, &e),
                     DLTCAL_EINVAL);
    dltcal_tracks_free(&t);
    free(X);
    free(res);
}
END_TEST

/* Issue 22, item 10: DLTdv's table is frames x points; for 5000 (frame
 * i, point i) pairs it would be 25 M cells of NaN: refused by name, the
 * vnlog holding the same points. */
START_TEST(test_too_sparse)
{
    const int n = 5000;
    char *text = malloc((size_t)n * 48 + 64), *p = text;
    p += sprintf(p, "# frame point camera u v\n");
    for (int i = 1; i <= n; i++)
        p += sprintf(p, "%d %d 1 1 2\n%d %d 2 3 4\n", i, i, i, i);
    dltcal_tracks t;
    dltcal_point3 *X;
    dltcal_triangulation *res;
    triangulated(text, 2, -1, &t, &X, &res);
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_xyzpts_write(in_dir("x.csv"), NULL, &t, X, res, &e), DLTCAL_EINVAL);
    ck_assert_msg(strstr(e.message, "frames 1 to 5000 x 5000 points") &&
                      strstr(e.message, "mostly empty"),
                  "%s", e.message);
    struct stat sb;
    ck_assert_int_ne(stat(in_dir("x.csv"), &sb), 0);
    dltcal_tracks_free(&t);
    free(X);
    free(res);
    free(text);
    /* frames far apart: the rows between them would be as many */
    triangulated("# frame point camera u v\n1 1 1 1 1\n1 1 2 1 1\n"
                 "9000000000 1 1 1 1\n9000000000 1 2 1 1\n",
                 2, -1, &t, &X, &res);
    ck_assert_int_eq(dltcal_xyzpts_write(in_dir("x.csv"), NULL, &t, X, res, &e), DLTCAL_EINVAL);
    ck_assert_msg(strstr(e.message, "to 9000000000"), "%s", e.message);
    dltcal_tracks_free(&t);
    free(X);
    free(res);
}
END_TEST

/* The wand: the frames with both ends triangulated, by point index. */
START_TEST(test_wand)
{
    dltcal_tracks t;
    dltcal_point3 *X;
    dltcal_triangulation *res;
    triangulated("# frame point camera u v\n1 1 1 1 1\n1 1 2 1 1\n1 2 1 1 1\n1 2 2 1 1\n"
                 "2 1 1 1 1\n2 1 2 1 1\n3 1 1 1 1\n3 1 2 1 1\n3 2 1 1 1\n3 2 2 1 1\n",
                 2, -1, &t, &X, &res);
    for (size_t s = 0; s < t.nsightings; s++) /* lengths 2 and 6 */
        X[s] = (dltcal_point3){
            t.sighting[s].point == 1 ? 2.0 * (double)t.frame[t.sighting[s].frame] : 0, 0, 0};
    dltcal_wand w;
    ck_assert_int_eq(dltcal_wand_measure(&t, X, res, 0, 1, 4, &w), DLTCAL_OK);
    ck_assert_uint_eq(w.frames, 2);
    ck_assert(fabs(w.mean - 4) <= 1e-15 && fabs(w.sd - sqrt(8)) <= 1e-14);
    ck_assert(fabs(w.scale - 1) <= 1e-15 && fabs(w.score_pct - 100 * sqrt(8) / 4) <= 1e-12);
    res[1].status = res[4].status = DLTCAL_EBEHIND;
    ck_assert_int_eq(dltcal_wand_measure(&t, X, res, 0, 1, 4, &w), DLTCAL_ETOOFEW);
    ck_assert_uint_eq(w.frames, 0);
    ck_assert_int_eq(dltcal_wand_measure(&t, X, res, 0, 0, 4, &w), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_wand_measure(&t, X, res, 0, 2, 4, &w), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_wand_measure(&t, X, res, 0, 1, INFINITY, &w), DLTCAL_EINVAL);
    dltcal_tracks_free(&t);
    free(X);
    free(res);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("xyzpts");
    TCase *tc = tcase_create("xyzpts");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_frames_kept);
    tcase_add_test(tc, test_both_or_neither);
    tcase_add_test(tc, test_too_sparse);
    tcase_add_test(tc, test_wand);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
