/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_deeplabcut.c: DeepLabCut's CSV (src/workflow/records/deeplabcut.c),
 * one file per camera, single- and multi-animal, is read into the tracks
 * with each point matched across the files by its name, a point below the
 * likelihood unseen; what is not DeepLabCut's tracks is refused by row. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static int parse(size_t n, const char *const *texts, double min, dltcal_tracks *t,
                 dltcal_error *e)
{
    size_t lens[4];
    const char *names[4] = {"cam1.csv", "cam2.csv", "cam3.csv", "cam4.csv"};
    for (size_t k = 0; k < n; k++)
        lens[k] = strlen(texts[k]);
    return dltcal_deeplabcut_parse(n, texts, lens, names, min, t, e);
}

/* The observation of point number p in frame number f, camera c, or NULL. */
static const dltcal_track_obs *obs(const dltcal_tracks *t, long f, long p, unsigned c)
{
    for (size_t fi = 0; fi < t->nframes; fi++)
        for (size_t pi = 0; t->frame[fi] == f && pi < t->npoints; pi++) {
            const size_t s = t->point[pi] == p ? dltcal_tracks_find(t, fi, pi) : t->nsightings;
            for (size_t o = s < t->nsightings ? t->sighting[s].first : 0;
                 s < t->nsightings && o < t->sighting[s].first + t->sighting[s].n; o++)
                if (t->obs[o].camera == c)
                    return &t->obs[o];
        }
    return NULL;
}

static const char cam1[] =
    "scorer,DLC_resnet50_labJan1shuffle1_1000,DLC_resnet50_labJan1shuffle1_1000,"
    "DLC_resnet50_labJan1shuffle1_1000,DLC_resnet50_labJan1shuffle1_1000,"
    "DLC_resnet50_labJan1shuffle1_1000,DLC_resnet50_labJan1shuffle1_1000\n"
    "bodyparts,nose,nose,nose,tail,tail,tail\n"
    "coords,x,y,likelihood,x,y,likelihood\n"
    "0,10.5,20.25,0.99,30,40,0.2\n"
    "1,11.5,21.25,0.98,,,\n"
    "2,NaN,NaN,0.1,31,41,0.95\r\n";
/* the same points in the other order, and frame 3 only here */
static const char cam2[] = "scorer,s,s,s,s,s,s\n"
                           "bodyparts,tail,tail,tail,nose,nose,nose\n"
                           "coords,likelihood,x,y,x,y,likelihood\n"
                           "0,0.9,130,140,110.5,120.25,0.97\n"
                           "2,0.5,131,141,112.5,122.25,nan\n"
                           "3,0.7,132,142,113,123,0.9\n";

/* Single animal: the points matched by name, frames as written (from 0),
 * below 0.5, NaN or empty unseen. */
START_TEST(test_single_animal)
{
    const char *const texts[2] = {cam1, cam2};
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(parse(2, texts, 0.5, &t, &e), DLTCAL_OK);
    ck_assert_int_eq(t.format, DLTCAL_TRACKS_DEEPLABCUT);
    ck_assert(t.ncams == 2 && t.npoints == 2 && t.nframes == 4);
    ck_assert(t.point[0] == 1 && t.point[1] == 2);
    ck_assert_str_eq(t.point_name[0], "nose");
    ck_assert_str_eq(t.point_name[1], "tail");
    ck_assert(t.frame[0] == 0 && t.frame[3] == 3);
    const dltcal_track_obs *o = obs(&t, 0, 1, 0);
    ck_assert(o && o->q.u == 10.5 && o->q.v == 20.25);
    ck_assert(obs(&t, 0, 2, 0) == NULL); /* likelihood 0.2 */
    o = obs(&t, 0, 2, 1);
    ck_assert(o && o->q.u == 130 && o->q.v == 140);
    o = obs(&t, 0, 1, 1);
    ck_assert(o && o->q.u == 110.5);
    ck_assert(obs(&t, 1, 2, 0) == NULL); /* empty */
    ck_assert(obs(&t, 2, 1, 0) == NULL); /* NaN */
    ck_assert(obs(&t, 2, 1, 1) == NULL); /* likelihood NaN */
    ck_assert(obs(&t, 2, 2, 1) && obs(&t, 2, 2, 0));
    ck_assert(obs(&t, 3, 1, 1) && !obs(&t, 3, 1, 0));
    ck_assert_uint_eq(t.nobs, 8);
    dltcal_tracks_free(&t);
    ck_assert_int_eq(parse(2, texts, 0, &t, &e), DLTCAL_OK);
    ck_assert_uint_eq(t.nobs, 9); /* 0: the likelihood 0.2 kept */
    dltcal_tracks_free(&t);
}
END_TEST

/* Multi-animal: individuals' body parts are "individual/bodypart",
 * numbered as the first file names them, matched by name in the others;
 * a point only the second file names comes after. */
START_TEST(test_multi_animal)
{
    static const char a[] = "scorer,s,s,s,s,s,s,s,s,s\n"
                            "individuals,m1,m1,m1,m2,m2,m2,single,single,single\n"
                            "bodyparts,snout,snout,snout,snout,snout,snout,lamp,lamp,lamp\n"
                            "coords,x,y,likelihood,x,y,likelihood,x,y,likelihood\n"
                            "5,1,2,1,3,4,1,5,6,1\n";
    static const char b[] = "scorer,s,s,s,s,s,s,s,s,s\n"
                            "individuals,m2,m2,m2,m3,m3,m3,m1,m1,m1\n"
                            "bodyparts,snout,snout,snout,ear,ear,ear,snout,snout,snout\n"
                            "coords,x,y,likelihood,x,y,likelihood,x,y,likelihood\n"
                            "5,13,14,1,17,18,1,11,12,1\n";
    const char *const texts[2] = {a, b};
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(parse(2, texts, 0, &t, &e), DLTCAL_OK);
    ck_assert_uint_eq(t.npoints, 4);
    ck_assert_str_eq(t.point_name[0], "m1/snout");
    ck_assert_str_eq(t.point_name[1], "m2/snout");
    ck_assert_str_eq(t.point_name[2], "single/lamp");
    ck_assert_str_eq(t.point_name[3], "m3/ear");
    ck_assert(obs(&t, 5, 1, 1) && obs(&t, 5, 1, 1)->q.u == 11);
    ck_assert(obs(&t, 5, 2, 1) && obs(&t, 5, 2, 1)->q.u == 13);
    ck_assert(obs(&t, 5, 4, 1) && !obs(&t, 5, 4, 0));
    ck_assert(obs(&t, 5, 3, 0) && !obs(&t, 5, 3, 1));
    dltcal_tracks_free(&t);
}
END_TEST

/* What is not DeepLabCut's tracks: named by file and row. */
START_TEST(test_refused)
{
    static const struct {
        const char *text, *want;
    } bad[] = {
        {"pt1_cam1_X,pt1_cam1_Y\n1,2\n", "cam1.csv:1: the first field is 'pt1_cam1_X', not 'scorer'"},
        {"scorer,s,s,s\nbodyparts,a,a,a\n", "2 header rows"},
        {"scorer,s,s,s\nbodyparts,a,a,a\nx,x,y,likelihood\n0,1,2,1\n", "cam1.csv:3: the first field is 'x', not 'coords'"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y\n0,1,2,1\n", "cam1.csv:3: 3 fields, but the scorer row has 4"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y,z\n", "column 4: coords 'z'"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y,x\n", "columns 2 and 4 are both a's x"},
        {"scorer,s,s,s\nbodyparts,a,a,b\ncoords,x,y,likelihood\n", "a has no likelihood column"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,y,likelihood,likelihood\n", "a has no x column"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y,likelihood\nlabeled-data/v/img001.png,1,2,1\n",
         "cam1.csv:4: the frame 'labeled-data/v/img001.png' is not a whole number"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y,likelihood\n-1,1,2,1\n", "the frame '-1'"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y,likelihood\n0,1,2,1\n0,1,2,1\n",
         "cam1.csv:5: frame 0 given twice (line 4 too)"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y,likelihood\n0,1,2\n", "cam1.csv:4: 3 fields, but the header has 4"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y,likelihood\n0,1,two,1\n", "field 3 is not a number"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y,likelihood\n0,1,inf,1\n", "field 3 is not a number"},
        {"scorer\nbodyparts\ncoords\n0\n", "no points in the header"},
        {"scorer,s,s,s\nbodyparts,a,a,a\ncoords,x,y,likelihood\n0,,,\n", "no observations"},
    };
    dltcal_tracks t;
    dltcal_error e = {0};
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
        const char *const texts[1] = {bad[k].text};
        ck_assert_int_eq(parse(1, texts, 0, &t, &e), DLTCAL_EPARSE);
        ck_assert_msg(strstr(e.message, bad[k].want), "%zu: %s", k, e.message);
        ck_assert(t.sighting == NULL && t.point_name == NULL);
    }
    const char *const nul[1] = {"scorer,s\0"};
    size_t len = 9;
    const char *name = "n.csv";
    ck_assert_int_eq(dltcal_deeplabcut_parse(1, nul, &len, &name, 0, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "NUL"), "%s", e.message);
    const char *const good[1] = {cam1};
    ck_assert_int_eq(parse(1, good, -0.5, &t, &e), DLTCAL_EINVAL);
    ck_assert_int_eq(parse(1, good, NAN, &t, &e), DLTCAL_EINVAL);
    ck_assert_int_eq(parse(0, good, 0, &t, &e), DLTCAL_EINVAL);
    /* a DeepLabCut file read as other tracks says what it is */
    ck_assert_int_eq(dltcal_tracks_parse(cam1, strlen(cam1), "c.csv", 2, &t, &e), DLTCAL_EPARSE);
    ck_assert_msg(strstr(e.message, "DeepLabCut's CSV holds one camera's tracks"), "%s",
                  e.message);
}
END_TEST

/* From files: standard input at most once; a missing file named. */
START_TEST(test_read)
{
    char dir[] = "/tmp/check_deeplabcut.XXXXXX", path[2][64];
    ck_assert_ptr_nonnull(mkdtemp(dir));
    const char *texts[2] = {cam1, cam2}, *paths[2] = {path[0], path[1]};
    for (int k = 0; k < 2; k++) {
        snprintf(path[k], sizeof path[k], "%s/c%d.csv", dir, k);
        FILE *f = fopen(path[k], "w");
        ck_assert(f && fputs(texts[k], f) >= 0 && fclose(f) == 0);
    }
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_deeplabcut_read(2, paths, 0.5, &t, &e), DLTCAL_OK);
    ck_assert(t.nobs == 8 && t.npoints == 2);
    dltcal_tracks_free(&t);
    const char *dashes[2] = {"-", "-"};
    ck_assert_int_eq(dltcal_deeplabcut_read(2, dashes, 0, &t, &e), DLTCAL_EINVAL);
    ck_assert_msg(strstr(e.message, "given twice"), "%s", e.message);
    unlink(path[1]);
    ck_assert_int_eq(dltcal_deeplabcut_read(2, paths, 0, &t, &e), DLTCAL_EIO);
    ck_assert_msg(strstr(e.message, "c1.csv: cannot open"), "%s", e.message);
    unlink(path[0]);
    rmdir(dir);
}
END_TEST

/* Many points: the header is matched by sorting (1e5 points). */
START_TEST(test_many_points)
{
    const size_t n = 100000;
    char *text = malloc(n * 64 + 64), *p = text;
    p += sprintf(p, "scorer");
    for (size_t i = 0; i < 3 * n; i++)
        p += sprintf(p, ",s");
    p += sprintf(p, "\nbodyparts");
    for (size_t i = 0; i < n; i++)
        p += sprintf(p, ",b%zu,b%zu,b%zu", i, i, i);
    p += sprintf(p, "\ncoords");
    for (size_t i = 0; i < n; i++)
        p += sprintf(p, ",x,y,likelihood");
    p += sprintf(p, "\n7");
    for (size_t i = 0; i < n; i++)
        p += sprintf(p, ",%zu,1,1", i);
    *p++ = '\n';
    const char *texts[1] = {text};
    dltcal_tracks t;
    dltcal_error e = {0};
    ck_assert_int_eq(parse(1, texts, 0, &t, &e), DLTCAL_OK);
    ck_assert(t.npoints == n && t.nobs == n && t.frame[0] == 7);
    ck_assert_str_eq(t.point_name[n - 1], "b99999");
    ck_assert(t.obs[n - 1].q.u == (double)(n - 1));
    dltcal_tracks_free(&t);
    free(text);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("deeplabcut");
    TCase *tc = tcase_create("deeplabcut");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_single_animal);
    tcase_add_test(tc, test_multi_animal);
    tcase_add_test(tc, test_refused);
    tcase_add_test(tc, test_read);
    tcase_add_test(tc, test_many_points);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
