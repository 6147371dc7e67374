/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_filebatch.c: files written together (dltcal_file_batch): nothing
 * in place before the commit, everything after it, no temporary left;
 * a failure halfway leaves no new file; a rename that fails undoes the
 * new files before it; the mode is the umask's. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static char dir[256];

static void make_dir(void)
{
    snprintf(dir, sizeof dir, "/tmp/dltcal-batch-XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(dir));
}

static void remove_dir(void)
{
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
}

/* dir/name, in one of 4 rotating buffers. */
static const char *at(const char *name)
{
    static char path[4][512];
    static int k;
    k = (k + 1) % 4;
    snprintf(path[k], sizeof path[k], "%s/%s", dir, name);
    return path[k];
}

/* The contents of dir/name ("" when absent), in a static buffer. */
static const char *contents(const char *name)
{
    static char text[4096];
    text[0] = 0;
    FILE *f = fopen(at(name), "r");
    if (f) {
        size_t n = fread(text, 1, sizeof text - 1, f);
        text[n] = 0;
        fclose(f);
    }
    return text;
}

static int exists(const char *name)
{
    struct stat sb;
    return lstat(at(name), &sb) == 0;
}

/* Entries of dir whose name has needle. */
static int count(const char *needle)
{
    DIR *d = opendir(dir);
    ck_assert_ptr_nonnull(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += strstr(e->d_name, needle) != NULL;
    closedir(d);
    return n;
}

static void add(dltcal_file_batch *b, const char *name, const char *text)
{
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_file_batch_add(b, at(name), text, strlen(text), &err), DLTCAL_OK);
}

START_TEST(test_commit)
{
    make_dir();
    FILE *f = fopen(at("old"), "w");
    fputs("old contents", f);
    fclose(f);
    ck_assert_int_eq(mkdir(at("sub"), 0777), 0);
    ck_assert_int_eq(symlink("sub/real", at("link")), 0); /* a second folder */
    const mode_t mask = umask(022);
    dltcal_file_batch b = {0};
    add(&b, "new", "new file");
    add(&b, "old", "replaced");
    add(&b, "link", "through the link");
    ck_assert_uint_eq(b.n, 3);
    /* nothing in place before the commit */
    ck_assert(!exists("new") && !exists("sub/real"));
    ck_assert_str_eq(contents("old"), "old contents");
    ck_assert_int_eq(count(".dltcal-tmp-"), 2); /* and one in sub */
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_file_batch_commit(&b, &err), DLTCAL_OK);
    umask(mask);
    ck_assert_uint_eq(b.n, 0);
    ck_assert_ptr_null(b.temp);
    ck_assert_str_eq(contents("new"), "new file");
    ck_assert_str_eq(contents("old"), "replaced");
    ck_assert_str_eq(contents("sub/real"), "through the link");
    struct stat sb;
    ck_assert_int_eq(lstat(at("link"), &sb), 0);
    ck_assert(S_ISLNK(sb.st_mode));
    ck_assert_int_eq(stat(at("new"), &sb), 0);
    ck_assert_int_eq(sb.st_mode & 0777, 0644);
    ck_assert_int_eq(count(".dltcal-tmp-"), 0);
    remove_dir();
}
END_TEST

/* Many files: the syncs on several threads, every file in place. */
START_TEST(test_many)
{
    make_dir();
    dltcal_file_batch b = {0};
    char name[32], text[32];
    for (int i = 0; i < 300; i++) {
        snprintf(name, sizeof name, "f%03d", i);
        snprintf(text, sizeof text, "file %d", i);
        add(&b, name, text);
    }
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_file_batch_commit(&b, &err), DLTCAL_OK);
    for (int i = 0; i < 300; i++) {
        snprintf(name, sizeof name, "f%03d", i);
        snprintf(text, sizeof text, "file %d", i);
        ck_assert_str_eq(contents(name), text);
    }
    ck_assert_int_eq(count(".dltcal-tmp-"), 0);
    ck_assert_int_eq(count("f"), 300);
    remove_dir();
}
END_TEST

/* Batches filled apart, merged in a chosen order, committed as one: the
 * files in place in the merged order (the later of two for one path
 * wins), the sources emptied; a bad merge gives both up. */
START_TEST(test_merge)
{
    make_dir();
    dltcal_file_batch b = {0}, part[3] = {{0}};
    add(&part[0], "a", "first a");
    add(&part[1], "b", "b");
    add(&part[1], "c", "c");
    add(&part[2], "a", "second a");
    dltcal_error err = {0};
    dltcal_file_batch empty = {0};
    ck_assert_int_eq(dltcal_file_batch_merge(&b, &empty, &err), DLTCAL_OK);
    ck_assert_uint_eq(b.n, 0);
    for (int k = 0; k < 3; k++) {
        ck_assert_int_eq(dltcal_file_batch_merge(&b, &part[k], &err), DLTCAL_OK);
        ck_assert_uint_eq(part[k].n, 0);
        ck_assert_ptr_null(part[k].temp);
    }
    ck_assert_uint_eq(b.n, 4);
    ck_assert(!exists("a") && !exists("b"));
    ck_assert_int_eq(count(".dltcal-tmp-"), 4);
    ck_assert_int_eq(dltcal_file_batch_commit(&b, &err), DLTCAL_OK);
    ck_assert_str_eq(contents("a"), "second a");
    ck_assert_str_eq(contents("b"), "b");
    ck_assert_str_eq(contents("c"), "c");
    ck_assert_int_eq(count(".dltcal-tmp-"), 0);
    add(&b, "d", "d");
    ck_assert_int_eq(dltcal_file_batch_merge(&b, &b, &err), DLTCAL_EINVAL);
    ck_assert_uint_eq(b.n, 0);
    add(&part[0], "e", "e");
    ck_assert_int_eq(dltcal_file_batch_merge(NULL, &part[0], &err), DLTCAL_EINVAL);
    ck_assert_uint_eq(part[0].n, 0);
    ck_assert(!exists("d") && !exists("e"));
    ck_assert_int_eq(count(".dltcal-tmp-"), 0);
    remove_dir();
}
END_TEST

/* A file that cannot be added halfway: the batch is given up, nothing
 * new, nothing left; so are a device and a folder. */
START_TEST(test_add_fails)
{
    make_dir();
    const char *bad[] = {"missing/x", "sub", "null"};
    ck_assert_int_eq(mkdir(at("sub"), 0777), 0);
    ck_assert_int_eq(symlink("/dev/null", at("null")), 0);
    const char *why[] = {"cannot create a file beside it", "a directory",
                         "a character device"};
    for (int k = 0; k < 3; k++) {
        dltcal_file_batch b = {0};
        add(&b, "a", "a");
        add(&b, "b", "b");
        dltcal_error err = {0};
        ck_assert_int_eq(dltcal_file_batch_add(&b, at(bad[k]), "c", 1, &err), DLTCAL_EIO);
        ck_assert_ptr_nonnull(strstr(err.message, bad[k]));
        ck_assert_ptr_nonnull(strstr(err.message, why[k]));
        ck_assert_uint_eq(b.n, 0);
        ck_assert(!exists("a") && !exists("b"));
        ck_assert_int_eq(count(".dltcal-tmp-"), 0);
        /* an emptied batch commits nothing */
        ck_assert_int_eq(dltcal_file_batch_commit(&b, &err), DLTCAL_OK);
    }
    dltcal_file_batch b = {0};
    add(&b, "a", "a");
    dltcal_file_batch_abort(&b);
    ck_assert(!exists("a"));
    ck_assert_int_eq(count(".dltcal-tmp-"), 0);
    remove_dir();
}
END_TEST

/* A rename that fails (the path became a folder that is not empty after
 * the add): the new file before it is removed again, the replaced one
 * keeps its new contents, the folder stays, no temporary is left. */
START_TEST(test_rename_fails)
{
    make_dir();
    FILE *f = fopen(at("old"), "w");
    fputs("old contents", f);
    fclose(f);
    dltcal_file_batch b = {0};
    add(&b, "new", "new file");
    add(&b, "old", "replaced");
    add(&b, "later", "never");
    add(&b, "after", "never");
    ck_assert_int_eq(mkdir(at("later"), 0777), 0);
    f = fopen(at("later/inside"), "w");
    fclose(f);
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_file_batch_commit(&b, &err), DLTCAL_EIO);
    ck_assert_ptr_nonnull(strstr(err.message, "later: cannot write"));
    ck_assert(!exists("new") && !exists("after"));
    ck_assert_str_eq(contents("old"), "replaced");
    ck_assert(exists("later/inside"));
    ck_assert_int_eq(count(".dltcal-tmp-"), 0);
    remove_dir();
}
END_TEST

/* dltcal_model_write_batch writes what dltcal_model_write writes; a bad
 * model gives the batch up. */
START_TEST(test_model_batch)
{
    make_dir();
    double intr[4] = {1000, 1001, 640, 480};
    dltcal_model m = {0};
    strcpy(m.lensmodel, "LENSMODEL_PINHOLE");
    m.nintrinsics = 4;
    m.intrinsics = intr;
    m.extrinsics[0] = 0.1;
    m.extrinsics[5] = 3;
    m.imagersize[0] = 1280;
    m.imagersize[1] = 960;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_model_write(at("alone.cameramodel"), &m, "c", &err), DLTCAL_OK);
    dltcal_file_batch b = {0};
    ck_assert_int_eq(dltcal_model_write_batch(&b, at("b1.cameramodel"), &m, NULL, "c", &err),
                     DLTCAL_OK);
    intr[1] = NAN;
    ck_assert_int_eq(dltcal_model_write_batch(&b, at("b2.cameramodel"), &m, NULL, "c", &err),
                     DLTCAL_EINVAL);
    ck_assert_uint_eq(b.n, 0);
    ck_assert_int_eq(count(".dltcal-tmp-"), 0);
    intr[1] = 1001;
    ck_assert_int_eq(dltcal_model_write_batch(&b, at("b3.cameramodel"), &m, NULL, "c", &err),
                     DLTCAL_OK);
    ck_assert_int_eq(dltcal_file_batch_commit(&b, &err), DLTCAL_OK);
    char alone[4096];
    snprintf(alone, sizeof alone, "%s", contents("alone.cameramodel"));
    ck_assert(strlen(alone) > 100);
    ck_assert_str_eq(contents("b3.cameramodel"), alone);
    ck_assert(!exists("b1.cameramodel") && !exists("b2.cameramodel"));
    remove_dir();
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("filebatch");
    TCase *tc = tcase_create("batch");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_commit);
    tcase_add_test(tc, test_many);
    tcase_add_test(tc, test_merge);
    tcase_add_test(tc, test_add_fails);
    tcase_add_test(tc, test_rename_fails);
    tcase_add_test(tc, test_model_batch);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
