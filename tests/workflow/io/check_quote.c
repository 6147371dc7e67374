/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_quote.c: the rule that text from outside stays text in every
 * language a writer produces (dltcal_quote): for each of gnuplot, the
 * terminal, YAML, XML, TOML, CSV and a vnlog field, quotes, backquotes, line breaks, NUL,
 * escape sequences and bytes that are not UTF-8 come out inert, and what
 * a language cannot hold is refused, never written half. The YAML, TOML
 * and XML results are read back by their own readers in
 * tests/python/test_quote.py; gnuplot runs its result in check_plot.sh. */
#include <check.h>
#include <stdio.h>
#include <string.h>

#include "dltcal_workflow.h"
#include "testutil.h"

/* s[0..len) quoted for lang, as a static string ("<refused>" when the
 * status is not DLTCAL_OK). */
static const char *q(dltcal_quote_lang lang, const char *s, size_t len)
{
    static char out[512];
    size_t need = 0;
    int st = dltcal_quote(lang, s, len, out, sizeof out, &need);
    ck_assert(st == DLTCAL_OK || st == DLTCAL_EUNSUPPORTED);
    if (st != DLTCAL_OK)
        return "<refused>";
    ck_assert_uint_eq(strlen(out), need);
    return out;
}
#define Q(lang, lit) q(DLTCAL_QUOTE_##lang, lit, sizeof lit - 1)

START_TEST(test_gnuplot)
{
    /* In '...' gnuplot expands nothing; the quote is doubled. */
    ck_assert_str_eq(Q(GNUPLOT, "cam0.png"), "'cam0.png'");
    ck_assert_str_eq(Q(GNUPLOT, "a`id`b"), "'a`id`b'");
    ck_assert_str_eq(Q(GNUPLOT, "x\";system(\"id\");\""), "'x\";system(\"id\");\"'");
    ck_assert_str_eq(Q(GNUPLOT, "it's'.system('id').'"), "'it''s''.system(''id'').'''");
    ck_assert_str_eq(Q(GNUPLOT, "@GPVAL_TERM"), "'@GPVAL_TERM'");
    /* A line break would end the command: shown, not kept. */
    ck_assert_str_eq(Q(GNUPLOT, "a\nsystem('id')"), "'a\\x0asystem(''id'')'");
    ck_assert_str_eq(Q(GNUPLOT, "a\0b"), "'a\\x00b'");
    ck_assert_str_eq(Q(GNUPLOT, "\xff\xfe"), "'\\xff\\xfe'");
    ck_assert_str_eq(Q(GNUPLOT, "caf\xc3\xa9"), "'caf\xc3\xa9'");
}
END_TEST

START_TEST(test_terminal)
{
    ck_assert_str_eq(Q(TERMINAL, "\x1b[2Jgone"), "\\x1b[2Jgone");
    ck_assert_str_eq(Q(TERMINAL, "one\ntwo\r"), "one\\x0atwo\\x0d");
    ck_assert_str_eq(Q(TERMINAL, "a\\x0ab"), "a\\\\x0ab"); /* not ambiguous */
    ck_assert_str_eq(Q(TERMINAL, "\xc2\x9b" "31m"), "\\xc2\\x9b31m"); /* C1 CSI */
    ck_assert_str_eq(Q(TERMINAL, "\xe2\x80\xa8"), "\\xe2\\x80\\xa8");
    ck_assert_str_eq(Q(TERMINAL, "\xc0\xaf"), "\\xc0\\xaf"); /* overlong '/' */
    ck_assert_str_eq(Q(TERMINAL, "\xed\xa0\x80"), "\\xed\\xa0\\x80"); /* surrogate */
    ck_assert_str_eq(Q(TERMINAL, "\xe2\x82"), "\\xe2\\x82"); /* cut short */
    ck_assert_str_eq(Q(TERMINAL, "x\x7f"), "x\\x7f");
    ck_assert_str_eq(Q(TERMINAL, "ok \xf0\x9f\x93\xb7"), "ok \xf0\x9f\x93\xb7");
}
END_TEST

START_TEST(test_yaml_toml)
{
    ck_assert_str_eq(Q(YAML, "cam \"0\" \\ x"), "\"cam \\\"0\\\" \\\\ x\"");
    ck_assert_str_eq(Q(YAML, "a\nb\tc\x1b"), "\"a\\nb\\tc\\u001b\"");
    ck_assert_str_eq(Q(YAML, "a\0b"), "\"a\\u0000b\"");
    ck_assert_str_eq(Q(YAML, "\xc2\x85"), "\"\\u0085\""); /* YAML's NEL */
    ck_assert_str_eq(Q(YAML, "'single' # not a comment: {x}"),
                     "\"'single' # not a comment: {x}\"");
    ck_assert_str_eq(Q(YAML, "\xff"), "<refused>");
    ck_assert_str_eq(Q(TOML, "a\"b\\c\nd\x7f"), "\"a\\\"b\\\\c\\nd\\u007f\"");
    ck_assert_str_eq(Q(TOML, "\xc3\x28"), "<refused>");
}
END_TEST

START_TEST(test_xml_csv)
{
    ck_assert_str_eq(Q(XML, "<a href=\"x\">&'</a>"),
                     "&#60;a href=&#34;x&#34;&#62;&#38;&#39;&#60;/a&#62;");
    ck_assert_str_eq(Q(XML, "a\tb\nc"), "a&#9;b&#10;c");
    ck_assert_str_eq(Q(XML, "a\x01"), "<refused>");
    ck_assert_str_eq(Q(XML, "a\0"), "<refused>");
    ck_assert_str_eq(Q(XML, "\xfe"), "<refused>");
    ck_assert_str_eq(Q(CSV, "pt1_cam1_X"), "pt1_cam1_X");
    ck_assert_str_eq(Q(CSV, "a,b"), "\"a,b\"");
    ck_assert_str_eq(Q(CSV, "say \"hi\""), "\"say \"\"hi\"\"\"");
    ck_assert_str_eq(Q(CSV, "line\nbreak"), "\"line\nbreak\"");
    ck_assert_str_eq(Q(CSV, " pad"), "\" pad\"");
    ck_assert_str_eq(Q(CSV, "\x80"), "<refused>");
}
END_TEST

/* The sizing protocol: need is the whole length also when out is too
 * small; nothing is written past cap; a refusal leaves "" behind. */
START_TEST(test_sizes)
{
    char out[8] = "XXXXXXX";
    size_t need = 0;
    ck_assert_int_eq(dltcal_quote(DLTCAL_QUOTE_GNUPLOT, "abc", 3, NULL, 0, &need),
                     DLTCAL_EINVAL);
    ck_assert_uint_eq(need, 5);
    ck_assert_int_eq(dltcal_quote(DLTCAL_QUOTE_GNUPLOT, "abcdefgh", 8, out, 4, &need),
                     DLTCAL_EINVAL);
    ck_assert_uint_eq(need, 10);
    ck_assert_str_eq(out, "");
    ck_assert_int_eq(out[4], 'X');
    ck_assert_int_eq(dltcal_quote(DLTCAL_QUOTE_GNUPLOT, "abcde", 5, out, 8, &need),
                     DLTCAL_OK);
    ck_assert_str_eq(out, "'abcde'");
    ck_assert_int_eq(dltcal_quote(DLTCAL_QUOTE_GNUPLOT, "abcdef", 6, out, 8, &need),
                     DLTCAL_EINVAL); /* 8 bytes and its NUL do not fit in 8 */
    ck_assert_int_eq(dltcal_quote(DLTCAL_QUOTE_YAML, "\xff", 1, out, 8, NULL),
                     DLTCAL_EUNSUPPORTED);
    ck_assert_str_eq(out, "");
    ck_assert_int_eq(dltcal_quote(DLTCAL_QUOTE_YAML, NULL, 0, out, 8, NULL), DLTCAL_EINVAL);
    ck_assert_int_eq(dltcal_quote((dltcal_quote_lang)99, "a", 1, out, 8, NULL),
                     DLTCAL_EINVAL);
    ck_assert_str_eq(dltcal_quote_lang_name(DLTCAL_QUOTE_GNUPLOT), "gnuplot");
    ck_assert_str_eq(dltcal_quote_lang_name(DLTCAL_QUOTE_CSV), "csv");
    ck_assert_ptr_null(dltcal_quote_lang_name((dltcal_quote_lang)99));
}
END_TEST

/* vnlog has no quoting: what would split a field, end a line or make it
 * a comment becomes '?', so that the columns after a name stay put. */
START_TEST(test_vnlog)
{
    ck_assert_str_eq(Q(VNLOG, "cam0.png"), "cam0.png");
    ck_assert_str_eq(Q(VNLOG, "IMG 0001.png"), "IMG?0001.png");
    ck_assert_str_eq(Q(VNLOG, "a\tb\nc\rd"), "a?b?c?d");
    ck_assert_str_eq(Q(VNLOG, "a\0b"), "a?b");
    ck_assert_str_eq(Q(VNLOG, "x\xc2\xa0y"), "x?y");  /* no-break space */
    ck_assert_str_eq(Q(VNLOG, "\x1b[2J"), "?[2J");
    ck_assert_str_eq(Q(VNLOG, "\xff\xfe"), "??"); /* not UTF-8 */
    ck_assert_str_eq(Q(VNLOG, "caf\xc3\xa9"), "caf\xc3\xa9");
    ck_assert_str_eq(Q(VNLOG, "#c"), "?c");         /* not a comment */
    ck_assert_str_eq(Q(VNLOG, "a#c"), "a#c");
    ck_assert_str_eq(Q(VNLOG, "-"), "?");           /* not the empty field */
    ck_assert_str_eq(Q(VNLOG, "-x"), "-x");
    ck_assert_str_eq(Q(VNLOG, ""), "-");
    ck_assert_str_eq(dltcal_quote_lang_name(DLTCAL_QUOTE_VNLOG), "vnlog");
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("quote");
    TCase *tc = tcase_create("languages");
    tcase_add_test(tc, test_gnuplot);
    tcase_add_test(tc, test_terminal);
    tcase_add_test(tc, test_vnlog);
    tcase_add_test(tc, test_yaml_toml);
    tcase_add_test(tc, test_xml_csv);
    tcase_add_test(tc, test_sizes);
    suite_add_tcase(s, tc);
    return s;
}

int main(void) { return tu_run(suite()); }
