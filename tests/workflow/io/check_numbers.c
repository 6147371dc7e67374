/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* check_numbers.c: dltcal__number (the workflow library's number reader,
 * with its fast path for ordinary decimals) gives exactly the double and
 * the end that strtod gives, on random decimal strings of every shape:
 * short, 17 digits, 19 and 20 digits, exponents, denormals, near halfway
 * between two doubles, leading zeros, signs; and rejects what strtod
 * rejects. And the vnlog reader, which reads a file a window at a time
 * and splits rows in place, reads what it read whole. DLTCAL_NUMBERS_N sets the count (10^6 in make check, 10^7 in
 * make bench). */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/io.h"
#include "testutil.h"

#define NSHAPES 10

static uint64_t bits(tu_rng *r, int n)
{
    uint64_t x = 0;
    for (int k = 0; k < n; k += 16)
        x = (x << 16) | (uint64_t)tu_index(r, 65536);
    return n >= 64 ? x : x & (((uint64_t)1 << n) - 1);
}

static const char *sign(tu_rng *r)
{
    static const char *const s[3] = {"", "-", "+"};
    return s[tu_index(r, 3)];
}

/* A string of nd random digits, the first nonzero unless zero_ok. */
static void random_digits(tu_rng *r, char *out, int nd, int zero_ok)
{
    for (int k = 0; k < nd; k++)
        out[k] = (char)('0' + tu_index(r, 10));
    if (!zero_ok && out[0] == '0')
        out[0] = (char)('1' + tu_index(r, 9));
    out[nd] = 0;
}

/* The number D * 10^E (D a string of digits) written with a sign, the
 * point somewhere (or nowhere), maybe zeros in front (before or after the
 * point) and an exponent (left out at random when it is 0). */
static void write_number(tu_rng *r, char *s, size_t cap, const char *D, int E)
{
    char body[128];
    int n = (int)strlen(D), k = 0;
    int point = (int)tu_index(r, (size_t)n + 3) - 1; /* -1: no point */
    int zeros = tu_index(r, 4) ? 0 : (int)tu_index(r, 4);
    if (point > n)
        point = -1;
    if (point == 0) {
        body[k++] = '0';
        body[k++] = '.';
        for (int z = 0; z < zeros; z++)
            body[k++] = '0';
        E += zeros;
        zeros = 0;
    }
    for (int z = 0; z < zeros; z++)
        body[k++] = '0';
    for (int i = 0; i < n; i++) {
        if (i == point && point > 0)
            body[k++] = '.';
        body[k++] = D[i];
    }
    if (point == n && n > 0 && tu_index(r, 2))
        body[k++] = '.';
    body[k] = 0;
    int exp = point >= 0 ? E + n - point : E;
    if (exp == 0 && tu_index(r, 2))
        snprintf(s, cap, "%s%s", sign(r), body);
    else
        snprintf(s, cap, "%s%s%s%s%d", sign(r), body, tu_index(r, 2) ? "e" : "E",
                 exp >= 0 && tu_index(r, 2) ? "+" : "", exp);
}

/* d (digits) times m (small), in place. */
static void times(char *d, unsigned m)
{
    size_t n = strlen(d);
    unsigned carry = 0;
    for (size_t i = n; i-- > 0;) {
        unsigned v = (unsigned)(d[i] - '0') * m + carry;
        d[i] = (char)('0' + v % 10);
        carry = v / 10;
    }
    char head[16];
    int h = 0;
    for (; carry; carry /= 10)
        head[h++] = (char)('0' + carry % 10);
    memmove(d + h, d, n + 1);
    for (int i = 0; i < h; i++)
        d[i] = head[h - 1 - i];
}

/* Halfway between two doubles: an odd 54-bit N times 2^k, exactly (as
 * N * 5^j * 10^-j when k = -j), maybe cut to 15 or more digits, maybe one
 * unit off in the last place. */
static void halfway(tu_rng *r, char *s, size_t cap)
{
    uint64_t N = ((uint64_t)1 << 53) | bits(r, 53) | 1;
    int k = (int)tu_index(r, 31) - 20, E = 0;
    char d[96];
    if (k >= 0) {
        snprintf(d, sizeof d, "%" PRIu64, N << k);
    } else {
        snprintf(d, sizeof d, "%" PRIu64, N);
        for (int j = 0; j < -k; j++)
            times(d, 5);
        E = k;
    }
    int n = (int)strlen(d);
    if (tu_index(r, 2) && n > 15) {
        int keep = 15 + (int)tu_index(r, (size_t)n - 15);
        E += n - keep;
        d[n = keep] = 0;
    }
    if (tu_index(r, 3) == 0)
        d[n - 1] = d[n - 1] == '9' ? '8' : (char)(d[n - 1] + 1);
    /* any power of ten keeps the digits near halfway only at E; also scale */
    write_number(r, s, cap, d, tu_index(r, 4) ? E : E + (int)tu_index(r, 61) - 30);
}

/* A double's bits at random, in [lo, hi] binary exponents, as %.*e. */
static void printed(tu_rng *r, char *s, size_t cap, int lo, int hi, int prec)
{
    int be = lo + (int)tu_index(r, (size_t)(hi - lo + 1));
    double x = ldexp(1.0 + (double)bits(r, 52) / 4503599627370496.0, be);
    snprintf(s, cap, "%s%.*e", tu_index(r, 2) ? "-" : "", prec, x);
}

/* One random string of shape k (0 <= k < NSHAPES). */
static void shape(tu_rng *r, int k, char *s, size_t cap)
{
    char d[64];
    switch (k) {
    case 0: /* short: what people type and most files hold */
        random_digits(r, d, 1 + (int)tu_index(r, 7), 1);
        write_number(r, s, cap, d, -(int)tu_index(r, 5));
        break;
    case 1: /* 17 digits: round trips of %.17g */
        printed(r, s, cap, -70, 70, 16);
        break;
    case 2: /* 19 and 20 digits, small exponents */
        random_digits(r, d, 19 + (int)tu_index(r, 2), 0);
        write_number(r, s, cap, d, (int)tu_index(r, 71) - 50);
        break;
    case 3: /* up to 19 digits, exponents around the fast path's limits */
        random_digits(r, d, 1 + (int)tu_index(r, 19), 0);
        write_number(r, s, cap, d, (int)tu_index(r, 81) - 60);
        break;
    case 4: /* any exponent, overflow and underflow included */
        random_digits(r, d, 1 + (int)tu_index(r, 25), 1);
        write_number(r, s, cap, d, (int)tu_index(r, 700) - 350);
        break;
    case 5: /* denormals */
        printed(r, s, cap, -1074, -1022, (int)tu_index(r, 20));
        break;
    case 6:
    case 7: /* near halfway */
        halfway(r, s, cap);
        break;
    case 8: /* doubles of every size at 6 to 20 digits */
        printed(r, s, cap, -1000, 1000, 5 + (int)tu_index(r, 15));
        break;
    default: /* integers, leading zeros */
        random_digits(r, d, 1 + (int)tu_index(r, 20), 1);
        write_number(r, s, cap, d, 0);
        break;
    }
}

static long count(void)
{
    const char *e = getenv("DLTCAL_NUMBERS_N");
    long n = e ? atol(e) : 0;
    return n > 0 ? n : 1000000;
}

/* s parses to strtod's bits and end; returns whether the fast path ran. */
static int same_as_strtod(const char *s)
{
    char *e1, *e2;
    int fast;
    double a = dltcal__number(s, &e1, &fast), b = strtod(s, &e2);
    if (memcmp(&a, &b, sizeof a) != 0 || e1 != e2)
        ck_abort_msg("'%s': dltcal__number %.17g (end +%d, fast %d), strtod %.17g (end +%d)",
                     s, a, (int)(e1 - s), fast, b, (int)(e2 - s));
    return fast;
}

START_TEST(test_random)
{
    tu_rng r;
    tu_seed(&r, 20261215);
    long n = count(), fast[NSHAPES] = {0}, tried[NSHAPES] = {0};
    char s[160];
    for (long i = 0; i < n; i++) {
        int k = (int)(i % NSHAPES);
        shape(&r, k, s, sizeof s);
        tried[k]++;
        fast[k] += same_as_strtod(s);
    }
    long all = 0;
    printf("check_numbers: %ld strings equal to strtod's; fast path per shape:", n);
    for (int k = 0; k < NSHAPES; k++) {
        printf(" %ld/%ld", fast[k], tried[k]);
        all += fast[k];
    }
    printf(" (%.1f %% in all)\n", 100.0 * (double)all / (double)n);
    ck_assert(fast[0] == tried[0]); /* short numbers never need strtod */
    ck_assert(fast[1] > tried[1] / 4);
}
END_TEST

/* What strtod does not read, or reads otherwise, is strtod's to decide:
 * the same value (bits) and end, and the readers refuse it as before. */
START_TEST(test_edges)
{
    static const char *const s[] = {
        "", "-", "+", ".", "-.", "e5", "1e", "1e+", "1.5e-", "1.5x", "1..5", "1.5.5",
        "0x1p3", "0X1.8P1", "0x", "nan", "NaN", "-nan", "inf", "-Infinity", " 1", "\t2",
        "1_0", "1,5", "12e9999", "1e-9999", "0e9999", "-0", "+0.0", "-0.0e-5", "00",
        "9007199254740993", "9007199254740992.5", "18446744073709551615",
        "18446744073709551616", "9999999999999999999", "0.0000000000000000000000001",
        "1e22", "1e23", "1e27", "1e28", "1e-22", "1e-23", "1e-27", "1e-28",
        "2.2250738585072011e-308", "4.9e-324", "2.4703282292062327e-324",
        "1.7976931348623157e308", "1.7976931348623159e308", "123456789012345678e-27",
        "5e-1", "1.", ".5", "1e5x", "1e5.", "7E+00", "1:2"};
    for (size_t i = 0; i < sizeof s / sizeof *s; i++)
        same_as_strtod(s[i]);
    dltcal_vnlog *v;
    dltcal_error err = {0};
    static const char t[] = "# a\n0x10\n";
    ck_assert_int_eq(dltcal_vnlog_open_text(t, sizeof t - 1, "t", &v, &err), DLTCAL_OK);
    ck_assert_int_eq(dltcal_vnlog_next(v, &err), 1);
    double x;
    ck_assert_int_eq(dltcal_vnlog_number(v, 0, &x, &err), DLTCAL_OK); /* as strtod */
    ck_assert(x == 16);
    dltcal_vnlog_close(v);
}
END_TEST

/* A file of about 10 MiB (the reader reads 1 MiB at a time): rows of
 * every length, CRLF ends, comments, a comment and a row longer than the
 * window, no newline at the end. */
static char *big_text(size_t *len)
{
    size_t cap = 12 << 20, n = 0;
    char *t = malloc(cap + 1);
    ck_assert_ptr_nonnull(t);
    tu_rng r;
    tu_seed(&r, 15);
    n += (size_t)sprintf(t, "# a b\n");
    for (long i = 0; n < cap - (5 << 19); i++) {
        int pad = (int)tu_index(&r, 40);
        n += (size_t)sprintf(t + n, "%ld%*s %ld.%03d%s", i, pad, "", -i, (int)(i % 1000),
                             i % 7 ? "\n" : "\r\n");
        if (i == 9000 || i == 90000) { /* longer than a window */
            n += (size_t)sprintf(t + n, "## ");
            memset(t + n, 'x', 3 << 19);
            n += 3 << 19;
            t[n++] = '\n';
        }
        if (i == 20000) {
            n += (size_t)sprintf(t + n, "7");
            memset(t + n, ' ', 1 << 20);
            n += 1 << 20;
            n += (size_t)sprintf(t + n, "8\n");
        }
    }
    n += (size_t)sprintf(t + n, "1 2");
    *len = n;
    return t;
}

static void write_file(const char *path, const char *t, size_t n)
{
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert(fwrite(t, 1, n, f) == n);
    ck_assert_int_eq(fclose(f), 0);
}

/* The file read through its windows gives the rows, fields and line
 * numbers of the same text read whole (dltcal_vnlog_open_text). */
START_TEST(test_reader)
{
    size_t n;
    char *t = big_text(&n), path[] = "/tmp/check_numbers.XXXXXX";
    int fd = mkstemp(path);
    ck_assert(fd >= 0);
    close(fd);
    write_file(path, t, n);
    dltcal_vnlog *a, *b;
    dltcal_error err = {0};
    ck_assert_int_eq(dltcal_vnlog_open(path, &a, &err), DLTCAL_OK);
    ck_assert_int_eq(dltcal_vnlog_open_text(t, n, path, &b, &err), DLTCAL_OK);
    long rows = 0;
    int got;
    while ((got = dltcal_vnlog_next(a, &err)) == 1) {
        ck_assert_int_eq(dltcal_vnlog_next(b, &err), 1);
        ck_assert_int_eq(dltcal_vnlog_line(a), dltcal_vnlog_line(b));
        for (int k = 0; k < 2; k++)
            ck_assert_str_eq(dltcal_vnlog_field(a, k), dltcal_vnlog_field(b, k));
        rows++;
    }
    ck_assert_int_eq(got, 0);
    ck_assert_int_eq(dltcal_vnlog_next(b, &err), 0);
    ck_assert(rows > 100000);
    dltcal_vnlog_close(a);
    dltcal_vnlog_close(b);
    /* a NUL past the first window: named at its line, as when read whole */
    t[n - 5] = 0;
    write_file(path, t, n);
    ck_assert_int_eq(dltcal_vnlog_open_text(t, n, path, &b, &err), DLTCAL_EPARSE);
    char whole[sizeof err.message];
    memcpy(whole, err.message, sizeof whole);
    ck_assert_int_eq(dltcal_vnlog_open(path, &a, &err), DLTCAL_OK);
    while ((got = dltcal_vnlog_next(a, &err)) == 1)
        ;
    ck_assert_int_eq(got, DLTCAL_EPARSE);
    ck_assert_str_eq(err.message, whole);
    dltcal_vnlog_close(a);
    unlink(path);
    free(t);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("numbers");
    TCase *tc = tcase_create("numbers");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, test_edges);
    tcase_add_test(tc, test_random);
    tcase_add_test(tc, test_reader);
    suite_add_tcase(s, tc);
    return tu_run(s);
}
