/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_csv.c: the fields of a CSV line (src/workflow/records/csv.c) are
 * RFC 4180's: quotes around a field taken off, a comma inside them kept,
 * blanks and a carriage return at either end dropped, an empty field
 * after a trailing comma. */
#include <check.h>
#include <string.h>

#include "records/records.h"
#include "testutil.h"

/* The fields of line, joined by '|'. */
static const char *fields(const char *line)
{
    static char out[256];
    const char *s = line, *eol = line + strlen(line);
    out[0] = 0;
    for (int k = 0; s <= eol; k++) {
        const char *f, *fe;
        s = dltcal__csv_field(s, eol, &f, &fe);
        strcat(out, k ? "|" : "");
        strncat(out, f, (size_t)(fe - f));
    }
    return out;
}

START_TEST(test_fields)
{
    ck_assert_str_eq(fields("a,b,c"), "a|b|c");
    ck_assert_str_eq(fields(" a , b\t,c\r"), "a|b|c");
    ck_assert_str_eq(fields("\"x,y\",z"), "x,y|z");
    ck_assert_str_eq(fields("\"say \"\"hi\"\"\",2"), "say \"\"hi\"\"|2");
    ck_assert_str_eq(fields("a,"), "a|");
    ck_assert_str_eq(fields(""), "");
    ck_assert_str_eq(fields(",,"), "||");
    ck_assert_str_eq(fields("\"unclosed,x"), "unclosed,x");
    ck_assert_str_eq(fields("\"q\" tail,next"), "q|next");
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("csv");
    TCase *tc = tcase_create("csv");
    tcase_add_test(tc, test_fields);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
