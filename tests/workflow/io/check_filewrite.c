/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_filewrite.c: a file written whole (src/workflow/io/filewrite.c)
 * replaces the old one keeping its permissions, and a new one gets the
 * umask's; a FIFO is refused, never replaced; dltcal_file_check says so
 * before anything is written. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dltcal_workflow.h"
#include "testutil.h"

static char dir[] = "/tmp/check_filewrite.XXXXXX";

static void setup(void) { ck_assert_ptr_nonnull(mkdtemp(dir)); }
static void teardown(void)
{
    char cmd[64];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    ck_assert_int_eq(system(cmd), 0);
}

static mode_t mode_of(const char *path)
{
    struct stat sb;
    ck_assert_int_eq(stat(path, &sb), 0);
    return sb.st_mode & 07777;
}

/* Issue 22, item 22: a file replaced went from 0600 to 0644. */
START_TEST(test_mode_kept)
{
    char path[64], fifo[64];
    snprintf(path, sizeof path, "%s/private.txt", dir);
    snprintf(fifo, sizeof fifo, "%s/fifo", dir);
    dltcal_error e = {0};
    const mode_t mask = umask(022);
    ck_assert_int_eq(dltcal_file_write(path, "a\n", 2, &e), DLTCAL_OK);
    ck_assert_int_eq(mode_of(path), 0644);
    for (mode_t m = 0600; m <= 0640; m += 040) {
        ck_assert_int_eq(chmod(path, m), 0);
        ck_assert_int_eq(dltcal_file_write(path, "b\n", 2, &e), DLTCAL_OK);
        ck_assert_int_eq(mode_of(path), m);
    }
    dltcal_file_batch b = {0};
    ck_assert_int_eq(chmod(path, 0604), 0);
    ck_assert_int_eq(dltcal_file_batch_add(&b, path, "c\n", 2, &e), DLTCAL_OK);
    ck_assert_int_eq(dltcal_file_batch_commit(&b, &e), DLTCAL_OK);
    ck_assert_int_eq(mode_of(path), 0604);
    ck_assert_int_eq(mkfifo(fifo, 0600), 0);
    ck_assert_int_eq(dltcal_file_write(fifo, "d\n", 2, &e), DLTCAL_EIO);
    ck_assert_msg(strstr(e.message, "a FIFO"), "%s", e.message);
    umask(mask);
}
END_TEST

/* dltcal_file_check: what dltcal_file_write would refuse, said without
 * writing (calibrate-rig ran its whole solve before finding out). */
START_TEST(test_check)
{
    char reg[64], none[64], sub[64], link_dev[64], link_new[64], nofolder[64];
    snprintf(reg, sizeof reg, "%s/there.txt", dir);
    snprintf(none, sizeof none, "%s/not-yet.txt", dir);
    snprintf(sub, sizeof sub, "%s/folder", dir);
    snprintf(link_dev, sizeof link_dev, "%s/to-null", dir);
    snprintf(link_new, sizeof link_new, "%s/to-new", dir);
    snprintf(nofolder, sizeof nofolder, "%s/no/such.txt", dir);
    dltcal_error e = {0};
    ck_assert_int_eq(dltcal_file_write(reg, "a\n", 2, &e), DLTCAL_OK);
    ck_assert_int_eq(mkdir(sub, 0700), 0);
    ck_assert_int_eq(symlink("/dev/null", link_dev), 0);
    ck_assert_int_eq(symlink("new.txt", link_new), 0); /* dangling: written through */
    const char *ok[] = {reg, none, link_new, "-"};
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++)
        ck_assert_msg(dltcal_file_check(ok[i], &e) == DLTCAL_OK, "%s: %s", ok[i], e.message);
    const struct {
        const char *path, *says;
    } bad[] = {{sub, "a directory"}, {"/dev/null", "a character device"},
               {link_dev, "a character device"}, {nofolder, "there is no folder"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ck_assert_int_eq(dltcal_file_check(bad[i].path, &e), DLTCAL_EIO);
        ck_assert_msg(strstr(e.message, bad[i].says) && strstr(e.message, bad[i].path),
                      "%s: %s", bad[i].path, e.message);
    }
    ck_assert_int_eq(dltcal_file_check(NULL, &e), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_file_check("", &e), DLTCAL_EINVAL);
    ck_assert(access(none, F_OK) != 0); /* nothing written */
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("filewrite");
    TCase *tc = tcase_create("filewrite");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_mode_kept);
    tcase_add_test(tc, test_check);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
