/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt_toml.c: Anipose's calibration.toml read back: a small TOML reader
 * for what aniposelib writes (tables of keys whose values are strings,
 * numbers, booleans and nested arrays of numbers; comments; arrays over
 * several lines, trailing commas). Anything else is named and refused. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "interop/fmt.h"

typedef struct {
    const char *p, *end, *name;
    long line;
} toml;

/* A value: its numbers (arrays flattened) or its text. */
typedef struct {
    double x[16];
    size_t n;
    char text[64];
    int is_text;
} toml_value;

static int fail(toml *t, const char *what, dltcal_error *err)
{
    return dltcal__fail(err, DLTCAL_EPARSE, t->name, t->line, "%s", what);
}

/* Skip blanks and comments; newlines too when nl. */
static void blanks(toml *t, int nl)
{
    while (t->p < t->end) {
        if (*t->p == '#')
            while (t->p < t->end && *t->p != '\n')
                t->p++;
        else if (*t->p == ' ' || *t->p == '\t' || *t->p == '\r')
            t->p++;
        else if (*t->p == '\n' && nl)
            t->p++, t->line++;
        else
            break;
    }
}

/* The code point of \uXXXX (digits 4) or \UXXXXXXXX (8) at t->p, after
 * the u; -1 when it is not one (or a surrogate, or past U+10FFFF). */
static long hex_escape(toml *t, int digits)
{
    long cp = 0;
    for (int k = 0; k < digits; k++, t->p++) {
        const char c = t->p < t->end ? *t->p : 0;
        const int d = c >= '0' && c <= '9'   ? c - '0'
                      : c >= 'a' && c <= 'f' ? c - 'a' + 10
                      : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                             : -1;
        if (d < 0)
            return -1;
        cp = cp * 16 + d;
    }
    return cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF) ? -1 : cp;
}

/* cp as UTF-8 into buf[*n..64). Returns 0, or -1 when it does not fit. */
static int utf8(long cp, char *buf, size_t *n)
{
    unsigned char u[4];
    const size_t k = cp < 0x80 ? 1 : cp < 0x800 ? 2 : cp < 0x10000 ? 3 : 4;
    static const unsigned char lead[5] = {0, 0, 0xC0, 0xE0, 0xF0};
    for (size_t i = k; i-- > 1; cp >>= 6)
        u[i] = (unsigned char)(0x80 | (cp & 0x3F));
    u[0] = (unsigned char)(lead[k] | cp);
    if (*n + k >= 64)
        return -1;
    memcpy(buf + *n, u, k);
    *n += k;
    return 0;
}

/* One escape of a basic string at t->p (after the backslash), TOML's
 * all: \b \t \n \f \r \" \\ \uXXXX \UXXXXXXXX (python3-toml writes \t),
 * into buf[*n..64). */
static int escape(toml *t, char *buf, size_t *n, dltcal_error *err)
{
    static const char from[] = "btnfr\"\\", to[] = "\b\t\n\f\r\"\\";
    const char c = t->p < t->end ? *t->p++ : 0;
    const char *k = c ? strchr(from, c) : NULL;
    const long cp = k ? to[k - from] : c == 'u' ? hex_escape(t, 4) : c == 'U' ? hex_escape(t, 8) : -1;
    if (cp == 0)
        return fail(t, "a NUL in a string (\\u0000)", err);
    if (cp < 0)
        return fail(t, "not one of TOML's string escapes (\\b \\t \\n \\f \\r \\\" "
                       "\\\\ \\uXXXX \\UXXXXXXXX)", err);
    return utf8(cp, buf, n) == 0 ? DLTCAL_OK : fail(t, "a string longer than 63 bytes", err);
}

/* A quoted string ("..." with TOML's escapes, or '...' as it is) into
 * buf[64]. */
static int string(toml *t, char *buf, dltcal_error *err)
{
    const char q = *t->p++;
    size_t n = 0;
    while (t->p < t->end && *t->p != q && *t->p != '\n') {
        if (q == '"' && *t->p == '\\') {
            t->p++;
            const int st = escape(t, buf, &n, err);
            if (st != DLTCAL_OK)
                return st;
            continue;
        }
        if (n + 1 >= 64)
            return fail(t, "a string longer than 63 bytes", err);
        buf[n++] = *t->p++;
    }
    if (t->p >= t->end || *t->p != q)
        return fail(t, "an unterminated string", err);
    t->p++;
    buf[n] = '\0';
    return DLTCAL_OK;
}

/* A bare number (or true/false, ignored) appended to v. */
static int scalar(toml *t, toml_value *v, dltcal_error *err)
{
    char buf[64];
    size_t n = 0;
    while (t->p < t->end && !strchr(" \t\r\n,]#", *t->p)) {
        if (n + 1 >= sizeof buf)
            return fail(t, "a value too long", err);
        if (*t->p != '_')
            buf[n++] = *t->p;
        t->p++;
    }
    buf[n] = '\0';
    if (strcmp(buf, "true") == 0 || strcmp(buf, "false") == 0)
        return DLTCAL_OK;
    if (v->n >= sizeof v->x / sizeof *v->x)
        return fail(t, "too many numbers", err);
    if (dltcal__fmt_number(buf, NULL, &v->x[v->n]) != 0)
        return fail(t, "not a finite number", err);
    v->n++;
    return DLTCAL_OK;
}

/* A value: a string, a scalar, or an array (depth levels at most). */
static int value(toml *t, toml_value *v, int depth, dltcal_error *err)
{
    if (t->p >= t->end)
        return fail(t, "a value is missing", err);
    if (*t->p == '"' || *t->p == '\'') {
        v->is_text = 1;
        return depth ? fail(t, "a string in an array", err) : string(t, v->text, err);
    }
    if (*t->p != '[')
        return scalar(t, v, err);
    if (depth >= 2)
        return fail(t, "arrays nested too deep", err);
    t->p++;
    for (;;) {
        blanks(t, 1);
        if (t->p < t->end && *t->p == ']')
            break;
        int st = value(t, v, depth + 1, err);
        if (st != DLTCAL_OK)
            return st;
        blanks(t, 1);
        if (t->p < t->end && *t->p == ',')
            t->p++;
        else if (t->p >= t->end || *t->p != ']')
            return fail(t, "expected ',' or ']' in an array", err);
    }
    t->p++;
    return DLTCAL_OK;
}

/* The keys of a camera's table, in aniposelib's names. */
enum { K_NAME, K_SIZE, K_MATRIX, K_DIST, K_ROT, K_TRANS, K_COUNT };
static const char *const keys[K_COUNT] = {"name",        "size",     "matrix",
                                          "distortions", "rotation", "translation"};

/* A table being read. */
typedef struct {
    char name[64];
    long line;
    int open;
    unsigned seen;
    toml_value v[K_COUNT];
} table;

/* The camera of a finished table (any table but [metadata]). */
static int camera(toml *t, const table *b, dltcal_xcamera *c, dltcal_error *err)
{
    const toml_value *v = b->v;
    for (int k = K_SIZE; k < K_COUNT; k++)
        if (!(b->seen & (1u << k)))
            return dltcal__fail(err, DLTCAL_EPARSE, t->name, b->line, "[%s]: no '%s'",
                                b->name, keys[k]);
    const double *K = v[K_MATRIX].x, *s = v[K_SIZE].x;
    if (v[K_SIZE].n != 2 || !(s[0] >= 1 && s[1] >= 1 && s[0] <= 1e9 && s[1] <= 1e9) ||
        s[0] != floor(s[0]) || s[1] != floor(s[1]))
        return dltcal__fail(err, DLTCAL_EPARSE, t->name, b->line,
                            "[%s]: size is not [width, height]", b->name);
    if (v[K_MATRIX].n != 9 || K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1)
        return dltcal__fail(err, DLTCAL_EPARSE, t->name, b->line,
                            "[%s]: matrix is not [[fx, s, cx], [0, fy, cy], [0, 0, 1]]",
                            b->name);
    if (v[K_ROT].n != 3 || v[K_TRANS].n != 3)
        return dltcal__fail(err, DLTCAL_EPARSE, t->name, b->line,
                            "[%s]: rotation and translation need 3 numbers each", b->name);
    const double k[4] = {K[0], K[4], K[2], K[5]};
    if (dltcal__fmt_lens(&c->lens, k, v[K_DIST].x, v[K_DIST].n, 0) != DLTCAL_OK)
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, t->name, b->line,
                            "[%s]: %zu distortions (dltcal reads 0, 4, 5 or 8)", b->name,
                            v[K_DIST].n);
    dltcal__fmt_skew(&c->lens, K[1]);
    memcpy(c->rt, v[K_ROT].x, 3 * sizeof *c->rt);
    memcpy(c->rt + 3, v[K_TRANS].x, 3 * sizeof *c->rt);
    c->imagersize[0] = (unsigned)s[0];
    c->imagersize[1] = (unsigned)s[1];
    snprintf(c->name, sizeof c->name, "%s",
             (b->seen & 1u << K_NAME) && v[K_NAME].is_text ? v[K_NAME].text : b->name);
    return DLTCAL_OK;
}

/* Close the open table: a camera appended to *c[*n] unless it is metadata. */
static int close_table(toml *t, table *b, dltcal_xcamera **c, size_t *n, size_t *cap,
                       dltcal_error *err)
{
    if (!b->open || strcmp(b->name, "metadata") == 0)
        return DLTCAL_OK;
    dltcal_xcamera *x = dltcal__fmt_push(c, n, cap);
    return x ? camera(t, b, x, err) : dltcal__fail(err, DLTCAL_ENOMEM, t->name, 0, "out of memory");
}

/* "[NAME]" (NAME bare or quoted) opens a new table. */
static int header(toml *t, table *b, dltcal_error *err)
{
    memset(b, 0, sizeof *b);
    b->line = t->line;
    b->open = 1;
    t->p++;
    blanks(t, 0);
    if (t->p < t->end && *t->p == '[')
        return fail(t, "arrays of tables ([[...]]) are not Anipose's", err);
    if (t->p < t->end && (*t->p == '"' || *t->p == '\'')) {
        if (string(t, b->name, err) != DLTCAL_OK)
            return DLTCAL_EPARSE;
    } else {
        size_t n = strspn(t->p, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-");
        if (n == 0 || n >= sizeof b->name)
            return fail(t, "a table name", err);
        memcpy(b->name, t->p, n);
        t->p += n;
    }
    blanks(t, 0);
    if (t->p >= t->end || *t->p != ']')
        return fail(t, "expected ']' after the table name (dotted names are not Anipose's)", err);
    t->p++;
    return DLTCAL_OK;
}

/* "KEY = VALUE" to the end of its line, kept in b when it is a camera's. */
static int keyvalue(toml *t, table *b, dltcal_error *err)
{
    char key[64];
    toml_value v;
    memset(&v, 0, sizeof v);
    if (*t->p == '"' || *t->p == '\'') {
        if (string(t, key, err) != DLTCAL_OK)
            return DLTCAL_EPARSE;
    } else {
        size_t n = strspn(t->p, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-");
        if (n == 0 || n >= sizeof key)
            return fail(t, "expected a key or a [table]", err);
        memcpy(key, t->p, n);
        key[n] = '\0';
        t->p += n;
    }
    blanks(t, 0);
    if (t->p >= t->end || *t->p != '=')
        return fail(t, "expected '=' after the key (dotted keys are not Anipose's)", err);
    t->p++;
    blanks(t, 0);
    int st = value(t, &v, 0, err);
    if (st != DLTCAL_OK)
        return st;
    blanks(t, 0);
    if (t->p < t->end && *t->p != '\n')
        return fail(t, "more after the value", err);
    for (int k = 0; b->open && k < K_COUNT; k++)
        if (strcmp(key, keys[k]) == 0) {
            if (b->seen & (1u << k))
                return dltcal__fail(err, DLTCAL_EPARSE, t->name, t->line, "'%s' twice", key);
            b->seen |= 1u << k;
            b->v[k] = v;
        }
    return DLTCAL_OK;
}

/* Every camera table of the text. */
static int parse(toml *t, dltcal_xcamera **c, size_t *n, dltcal_error *err)
{
    table b;
    size_t cap = 0;
    int st = DLTCAL_OK;
    memset(&b, 0, sizeof b);
    for (;;) {
        blanks(t, 1);
        if (t->p >= t->end)
            break;
        if (*t->p == '[') {
            st = close_table(t, &b, c, n, &cap, err);
            if (st == DLTCAL_OK)
                st = header(t, &b, err);
        } else {
            st = keyvalue(t, &b, err);
        }
        if (st != DLTCAL_OK)
            return st;
    }
    st = close_table(t, &b, c, n, &cap, err);
    if (st == DLTCAL_OK && *n == 0)
        st = dltcal__fail(err, DLTCAL_EPARSE, t->name, 0, "no camera table");
    return st;
}

int dltcal_anipose_read(const char *path, size_t *n, dltcal_xcamera **c,
                        dltcal_error *err)
{
    char *text;
    size_t len;
    toml t;
    *c = NULL;
    *n = 0;
    int st = dltcal__fmt_slurp(path, &text, &len, &t.name, err);
    if (st != DLTCAL_OK)
        return st;
    t.p = text;
    t.end = text + len;
    t.line = 1;
    st = parse(&t, c, n, err);
    free(text);
    return dltcal__fmt_read_done(path, st, c, n, err);
}
