/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_tracks.c: tracks (src/workflow/records/tracks.c) are read as they
 * are written, whatever the order of the rows, into sparse sightings
 * whose memory grows with the observations; a point keeps its number; a
 * malformed file is refused at the right line, never crashes. */
#define _GNU_SOURCE /* mallinfo2 */
#include <check.h>
#include <fcntl.h>
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static int parse(const char *text, size_t ncams, dltcal_tracks *t, dltcal_error *e)
{
    return dltcal_tracks_parse(text, strlen(text), "t", ncams, t, e);
}

/* Rows in any order: sightings by frame then point, cameras ascending,
 * each frame's sightings one range. */
START_TEST(test_vnlog_sparse)
{
    static const char text[] = "# frame point camera u v\n"
                               "7 2 2 72.2 72.02\n"
                               "3 5 1 35.1 35.01\n"
                               "7 2 1 72.1 72.01\n"
                               "3 2 2 32.2 32.02\n"
                               "## a comment\n"
                               "7 5 2 - -\n"
                               "3 5 2 35.2 35.02\n";
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(parse(text, 2, &t, &e), DLTCAL_OK);
    ck_assert_int_eq(t.format, DLTCAL_TRACKS_VNLOG);
    ck_assert_uint_eq(t.ncams, 2);
    ck_assert_uint_eq(t.nframes, 2);
    ck_assert(t.frame[0] == 3 && t.frame[1] == 7);
    ck_assert_uint_eq(t.npoints, 2); /* 5 named by a row of '-' too */
    ck_assert(t.point[0] == 2 && t.point[1] == 5);
    ck_assert_uint_eq(t.nsightings, 3);
    ck_assert_uint_eq(t.nobs, 5);
    ck_assert(t.frame_first[0] == 0 && t.frame_first[1] == 2 && t.frame_first[2] == 3);
    const dltcal_sighting *s = t.sighting;
    ck_assert(s[0].frame == 0 && s[0].point == 0 && s[0].first == 0 && s[0].n == 1);
    ck_assert(s[1].frame == 0 && s[1].point == 1 && s[1].first == 1 && s[1].n == 2);
    ck_assert(s[2].frame == 1 && s[2].point == 0 && s[2].first == 3 && s[2].n == 2);
    ck_assert(t.obs[0].camera == 1 && t.obs[0].q.u == 32.2);
    ck_assert(t.obs[1].camera == 0 && t.obs[1].q.v == 35.01);
    ck_assert(t.obs[2].camera == 1 && t.obs[2].q.u == 35.2);
    ck_assert(t.obs[3].camera == 0 && t.obs[4].camera == 1 && t.obs[4].q.v == 72.02);
    ck_assert_uint_eq(dltcal_tracks_find(&t, 0, 1), 1);
    ck_assert_uint_eq(dltcal_tracks_find(&t, 1, 0), 2);
    ck_assert_uint_eq(dltcal_tracks_find(&t, 1, 1), 3); /* none: nsightings */
    ck_assert_uint_eq(dltcal_tracks_find(&t, 2, 0), 3);
    dltcal_tracks_free(&t);
    ck_assert(t.sighting == NULL && t.nobs == 0);
    dltcal_tracks_free(NULL);
}
END_TEST

/* Issue 22, item 2: '-' (the manual's unseen) in u or v crashed the
 * reader (SIGSEGV); it is unseen there, and refused by line in frame,
 * point or camera. */
START_TEST(test_dash)
{
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(parse("# frame point camera u v\n1 1 1 - 5\n1 1 2 3 -\n1 2 1 4 4\n", 2,
                           &t, &e),
                     DLTCAL_OK);
    ck_assert_uint_eq(t.nobs, 1);
    ck_assert_uint_eq(t.npoints, 2);
    dltcal_tracks_free(&t);
    static const char *const bad[] = {"# frame point camera u v\n1 1 1 2 3\n- 1 1 2 3\n",
                                      "# frame point camera u v\n1 1 1 2 3\n1 - 1 2 3\n",
                                      "# frame point camera u v\n1 1 1 2 3\n1 1 - 2 3\n"};
    for (int k = 0; k < 3; k++) {
        ck_assert_int_eq(parse(bad[k], 2, &t, &e), DLTCAL_EPARSE);
        ck_assert_msg(strstr(e.message, "t:3: ") && strstr(e.message, "'-'"), "%s", e.message);
        ck_assert(t.sighting == NULL && t.frame == NULL);
    }
    ck_assert_int_eq(parse("# frame point camera u v\n1 1 1 - -\n", 2, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "no observations"), "%s", e.message);
}
END_TEST

/* Issue 22, item 4: an xypts.csv point keeps the N of its ptN (a file
 * holding only pt7 came out as point 1), in any column order. */
START_TEST(test_xypts_numbers)
{
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(parse("pt7_cam1_X,pt7_cam1_Y,pt7_cam2_X,pt7_cam2_Y\n1,2,3,4\n", 2, &t, &e),
                     DLTCAL_OK);
    ck_assert_int_eq(t.format, DLTCAL_TRACKS_XYPTS);
    ck_assert(t.npoints == 1 && t.point[0] == 7);
    dltcal_tracks_free(&t);
    static const char argus[] = "\"Track 10_cam_2_y\",Track 10_cam_1_x,Track 2_cam_1_x,"
                                "Track 2_cam_1_y,Track 10_cam_1_y,Track 2_cam_2_x,"
                                "Track 2_cam_2_y,Track 10_cam_2_x\n"
                                "4,1,5,6,2,7,8,3\n";
    ck_assert_int_eq(parse(argus, 2, &t, &e), DLTCAL_OK);
    ck_assert(t.npoints == 2 && t.point[0] == 2 && t.point[1] == 10);
    ck_assert_uint_eq(t.nobs, 4);
    ck_assert(t.obs[0].q.u == 5 && t.obs[0].q.v == 6 && t.obs[1].q.u == 7);
    ck_assert(t.obs[2].q.u == 1 && t.obs[2].q.v == 2 && t.obs[3].q.u == 3 && t.obs[3].q.v == 4);
    dltcal_tracks_free(&t);
    ck_assert_int_eq(parse("cam_cam1_X,cam_cam1_Y\n1,2\n", 1, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "no point number"), "%s", e.message);
}
END_TEST

/* Issue 22, item 5: a column given twice (pt1_cam1_X twice, no
 * pt1_cam1_Y) was accepted: refused, naming both; a missing one named. */
START_TEST(test_xypts_columns)
{
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(parse("pt1_cam1_X,pt1_cam1_X\n1,2\n", 1, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "columns 1 and 2 are both point 1 camera 1's X"), "%s",
                  e.message);
    ck_assert_int_eq(parse("pt1_cam1_X,pt1_cam1_Y,pt1_cam2_X,pt2_cam1_X,pt2_cam1_Y,"
                           "pt2_cam2_X,pt2_cam2_Y,pt1_cam2_Y,pt1_cam2_Y\n1,2,3,4,5,6,7,8,9\n",
                           2, &t, &e),
                     DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "columns 8 and 9"), "%s", e.message);
    ck_assert_int_eq(parse("pt1_cam1_X,pt1_cam1_Y,pt1_cam2_X\n1,2,3\n", 2, &t, &e),
                     DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "point 1 has no Y column for camera 2"), "%s", e.message);
    ck_assert_int_eq(parse("pt1_cam2_X,pt1_cam2_Y,pt2_cam1_X,pt2_cam1_Y,pt2_cam2_X,pt2_cam2_Y\n"
                           "1,2,3,4,5,6\n",
                           2, &t, &e),
                     DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "point 1 has no X column for camera 1"), "%s", e.message);
    ck_assert_int_eq(parse("pt1_cam3_X,pt1_cam3_Y\n1,2\n", 2, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "names camera 3, but there are 2"), "%s", e.message);
}
END_TEST

/* Issue 22, item 14: a data error names its line (the header is line 1;
 * blank lines and CRLF count); a row after a blank line is refused, since
 * each row is a frame; blank lines at the end are not frames. */
START_TEST(test_xypts_lines)
{
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(parse("pt1_cam1_X,pt1_cam1_Y\r\n1,2\r\n3,4\r\n5,x\r\n", 1, &t, &e),
                     DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "t:4: field 2"), "%s", e.message);
    ck_assert_int_eq(e.line, 4);
    ck_assert_int_eq(parse("pt1_cam1_X,pt1_cam1_Y\n1,2\n\n3,4\n", 1, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "t:4: a row after the blank line 3"), "%s", e.message);
    ck_assert_int_eq(parse("pt1_cam1_X,pt1_cam1_Y\n1,2\nNaN,4\n,\n7,8\n\n\n", 1, &t, &e),
                     DLTCAL_OK);
    ck_assert_uint_eq(t.nframes, 4);
    ck_assert(t.frame[0] == 1 && t.frame[3] == 4);
    ck_assert_uint_eq(t.nsightings, 2); /* frames 2 and 3 unseen */
    ck_assert(t.sighting[1].frame == 3 && t.obs[1].q.u == 7);
    dltcal_tracks_free(&t);
    ck_assert_int_eq(parse("pt1_cam1_X,pt1_cam1_Y\n1,2\n3\n", 1, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "t:3: 1 fields, but the header has 2"), "%s", e.message);
    ck_assert_int_eq(parse("pt1_cam1_X,pt1_cam1_Y\n1,inf\n", 1, &t, &e), DLTCAL_EPARSE);
    ck_assert_int_eq(parse("pt1_cam1_X,pt1_cam1_Y\n", 1, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "a header and no frames"), "%s", e.message);
}
END_TEST

/* The bytes the heap holds now. */
static size_t heap(void) { return mallinfo2().uordblks; }

/* Issue 22, item 10: 5000 (frame i, point i) pairs took a dense 5000 x
 * 5000 table (6.7 GB with the output's): the tracks hold the
 * observations, about 100 bytes each, whatever frames x points is. */
START_TEST(test_sparse_memory)
{
    const int n = 5000;
    char *text = malloc((size_t)n * 64 + 64), *p = text;
    p += sprintf(p, "# frame point camera u v\n");
    for (int i = 1; i <= n; i++)
        p += sprintf(p, "%d %d 1 %d.5 2\n%d %d 2 3 %d.25\n", i, i, i, i, i, i);
    const size_t before = heap();
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_tracks_parse(text, (size_t)(p - text), "t", 2, &t, &e), DLTCAL_OK);
    const size_t used = heap() - before;
    ck_assert(t.nframes == (size_t)n && t.npoints == (size_t)n);
    ck_assert(t.nsightings == (size_t)n && t.nobs == 2 * (size_t)n);
    ck_assert_msg(used <= 100 * 2 * (size_t)n, "%zu bytes for %d observations", used, 2 * n);
    ck_assert(t.obs[2 * n - 1].q.v == n + 0.25);
    dltcal_tracks_free(&t);
    free(text);
}
END_TEST

/* Issue 22, item 10: the header's columns were matched to the points
 * already seen one by one (2e5 points took 120 s): sorted instead. */
START_TEST(test_header_many_points)
{
    const size_t n = 200000;
    char *text = malloc(n * 48 + 16), *p = text;
    for (size_t i = 1; i <= n; i++)
        p += sprintf(p, "%spt%zu_cam1_X,pt%zu_cam1_Y", i > 1 ? "," : "", n + 1 - i, n + 1 - i);
    *p++ = '\n';
    for (size_t i = 1; i <= n; i++)
        p += sprintf(p, "%s%zu,1", i > 1 ? "," : "", i);
    *p++ = '\n';
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_tracks_parse(text, (size_t)(p - text), "t", 1, &t, &e), DLTCAL_OK);
    ck_assert(t.npoints == n && t.point[n - 1] == (long)n && t.nobs == n);
    ck_assert(t.obs[0].q.u == (double)n && t.obs[n - 1].q.u == 1);
    dltcal_tracks_free(&t);
    free(text);
}
END_TEST

/* An observation given twice is named by both its lines; the arguments
 * and a NUL byte are refused. */
START_TEST(test_refused)
{
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(parse("# frame point camera u v\n1 1 1 2 3\n2 1 1 2 3\n1 1 1 4 5\n", 2, &t,
                           &e),
                     DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "t:4: frame 1 point 1 camera 1 seen twice (line 2 too)"),
                  "%s", e.message);
    ck_assert_int_eq(parse("# frame point camera u v\n1 1 3 2 3\n", 2, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "the cameras are 1 to 2"), "%s", e.message);
    ck_assert_int_eq(parse("# frame point camera u v\n1 1 1 2 nan\n", 2, &t, &e), DLTCAL_EPARSE);
    ck_assert_int_eq(parse("# frame camera u v\n1 1 2 3\n", 2, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "no column 'point'"), "%s", e.message);
    ck_assert_int_eq(dltcal_tracks_parse("# f\0", 4, "t", 2, &t, &e), DLTCAL_EPARSE);
    ck_assert_int_eq(parse("# frame point camera u v\n", 0, &t, &e), DLTCAL_EINVAL);
    ck_assert_int_eq(parse("# frame point camera u v\n", 65536, &t, &e), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_tracks_parse(NULL, 0, "t", 2, &t, &e), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_tracks_read(NULL, 2, &t, &e), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_tracks_read("/nonexistent/t.vnl", 2, &t, &e), DLTCAL_EIO);
}
END_TEST

/* Issue 22, item 10: an input larger than its kind's limit is refused by
 * name before it is read (a file's size), or when the limit is reached
 * (a pipe). */
START_TEST(test_size_limit)
{
    char path[] = "/tmp/check_tracks.XXXXXX";
    const int fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(ftruncate(fd, (off_t)DLTCAL_MAX_TRACKS_BYTES + 1), 0);
    close(fd);
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_tracks_read(path, 2, &t, &e), DLTCAL_EPARSE);
    unlink(path);
    ck_assert_msg(strstr(e.message, "larger than 2 GiB, the limit for tracks "
                                    "(DLTCAL_MAX_TRACKS_BYTES"),
                  "%s", e.message);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("tracks");
    TCase *tc = tcase_create("tracks");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_vnlog_sparse);
    tcase_add_test(tc, test_dash);
    tcase_add_test(tc, test_xypts_numbers);
    tcase_add_test(tc, test_xypts_columns);
    tcase_add_test(tc, test_xypts_lines);
    tcase_add_test(tc, test_sparse_memory);
    tcase_add_test(tc, test_header_many_points);
    tcase_add_test(tc, test_refused);
    tcase_add_test(tc, test_size_limit);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
