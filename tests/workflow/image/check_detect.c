/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_detect.c: the tag families: one list (DLTCAL_TAG_FAMILY_LIST) for
 * the detector, its error message and dltcal_tag_family_name(). */
#include <check.h>
#include <stdio.h>
#include <string.h>

#include "dltcal_workflow.h"
#include "testutil.h"

#define NAME_(f) #f,
static const char *const listed[] = {DLTCAL_TAG_FAMILY_LIST(NAME_)};
#undef NAME_
#define NLISTED (sizeof listed / sizeof listed[0])

START_TEST(test_names)
{
    ck_assert_int_eq(NLISTED, 9);
    ck_assert_str_eq(dltcal_tag_family_name(0), "tag36h11"); /* the default */
    for (size_t i = 0; i < NLISTED; i++)
        ck_assert_str_eq(dltcal_tag_family_name(i), listed[i]);
    ck_assert_ptr_null(dltcal_tag_family_name(NLISTED));
    ck_assert_ptr_null(dltcal_tag_family_name((size_t)-1));
}
END_TEST

/* Every family named makes a detector of libapriltag's. */
START_TEST(test_every_family_detects)
{
    for (size_t i = 0; dltcal_tag_family_name(i); i++) {
        dltcal_detect_options opt = {0};
        dltcal_detector *d = NULL;
        dltcal_error err = {0};
        opt.family = dltcal_tag_family_name(i);
        ck_assert_msg(dltcal_detector_create(&opt, &d, &err) == DLTCAL_OK, "%s: %s",
                      opt.family, err.message);
        ck_assert_ptr_nonnull(d);
        dltcal_detector_free(d);
    }
}
END_TEST

/* An unknown family is refused, and the message lists every known one. */
START_TEST(test_unknown_family_lists_all)
{
    dltcal_detect_options opt = {0};
    dltcal_detector *d = NULL;
    dltcal_error err = {0};
    opt.family = "tag99h99";
    ck_assert_int_eq(dltcal_detector_create(&opt, &d, &err), DLTCAL_EUNSUPPORTED);
    ck_assert_ptr_null(d);
    ck_assert_ptr_nonnull(strstr(err.message, "'tag99h99'"));
    for (size_t i = 0; i < NLISTED; i++) {
        char quoted[64];
        snprintf(quoted, sizeof quoted, "%s%s", listed[i], i + 1 < NLISTED ? "," : ")");
        ck_assert_msg(strstr(err.message, quoted) != NULL, "%s not in: %s", listed[i],
                      err.message);
    }
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("detect");
    TCase *tc = tcase_create("families");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_names);
    tcase_add_test(tc, test_every_family_detects);
    tcase_add_test(tc, test_unknown_family_lists_all);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
