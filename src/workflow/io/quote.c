/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* quote.c: text that came from outside (a file's name, a camera's name)
 * written into another language: gnuplot, YAML, XML, TOML, CSV, a vnlog
 * field or a terminal. One function per language, used by every writer, so that a
 * name can never become code (gnuplot's backquotes run a shell) or
 * markup. */
#include <stdio.h>
#include <string.h>

#include "io/io.h"

/* Where quoted bytes go: a caller's buffer (counted even past its end) or
 * a stream. */
typedef struct {
    char *buf;
    size_t cap, n;
    FILE *f;
} sink;

static void put(sink *k, const char *s, size_t n)
{
    if (k->f)
        fwrite(s, 1, n, k->f);
    for (size_t i = 0; !k->f && i < n; i++)
        if (k->n + i + 1 < k->cap)
            k->buf[k->n + i] = s[i];
    k->n += n;
}

static void putc_(sink *k, char c) { put(k, &c, 1); }

static void put_hex(sink *k, const char *fmt, unsigned long v)
{
    char b[16];
    const int n = snprintf(b, sizeof b, fmt, v);
    put(k, b, (size_t)n);
}

/* The length of the UTF-8 sequence at s[0..len) (1 to 4) and its code
 * point, or 0 when it is not one (a stray byte, an overlong form, a
 * surrogate, beyond U+10FFFF, or cut short). */
static size_t utf8(const unsigned char *s, size_t len, unsigned long *cp)
{
    static const unsigned long least[5] = {0, 0, 0x80, 0x800, 0x10000};
    size_t n = s[0] < 0x80 ? 1 : (s[0] & 0xe0) == 0xc0 ? 2 : (s[0] & 0xf0) == 0xe0 ? 3
                             : (s[0] & 0xf8) == 0xf0 ? 4 : 0;
    if (n == 0 || n > len)
        return 0;
    unsigned long c = n == 1 ? s[0] : s[0] & (0x7f >> n);
    for (size_t i = 1; i < n; i++) {
        if ((s[i] & 0xc0) != 0x80)
            return 0;
        c = c << 6 | (s[i] & 0x3f);
    }
    if (c < least[n] || c > 0x10ffff || (c >= 0xd800 && c <= 0xdfff))
        return 0;
    *cp = c;
    return n;
}

/* A code point a terminal or a YAML reader takes as a control: C0, DEL,
 * C1, and the line and paragraph separators. */
static int is_control(unsigned long c)
{
    return c < 0x20 || (c >= 0x7f && c <= 0x9f) || c == 0x2028 || c == 0x2029 ||
           c == 0xfeff;
}

/* One character of s (code point c, bytes s[0..n)) in lang. Returns 0, or
 * -1 when lang cannot hold it. */
static int one(dltcal_quote_lang lang, sink *k, const char *s, size_t n, unsigned long c)
{
    switch (lang) {
    case DLTCAL_QUOTE_GNUPLOT: /* '...': nothing is special but the quote */
    case DLTCAL_QUOTE_TERMINAL:
        if (c == '\'' && lang == DLTCAL_QUOTE_GNUPLOT)
            return put(k, "''", 2), 0;
        if (c == '\\' && lang == DLTCAL_QUOTE_TERMINAL)
            return put(k, "\\\\", 2), 0;
        if (is_control(c))
            for (size_t i = 0; i < n; i++)
                put_hex(k, "\\x%02lx", (unsigned char)s[i]);
        else
            put(k, s, n);
        return 0;
    case DLTCAL_QUOTE_YAML: /* "...": both read \" \\ \n \t \uXXXX */
    case DLTCAL_QUOTE_TOML:
        if (c == '"' || c == '\\')
            return putc_(k, '\\'), putc_(k, (char)c), 0;
        if (c == '\n' || c == '\t')
            return putc_(k, '\\'), putc_(k, c == '\n' ? 'n' : 't'), 0;
        if (is_control(c))
            return put_hex(k, "\\u%04lx", c), 0;
        return put(k, s, n), 0;
    case DLTCAL_QUOTE_XML: /* XML 1.0 has no way to write most C0 controls */
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r')
            return -1;
        if (c == '&' || c == '<' || c == '>' || c == '"' || c == '\'' || c < 0x20)
            return put_hex(k, "&#%lu;", c), 0;
        return put(k, s, n), 0;
    case DLTCAL_QUOTE_CSV:
        return c == '"' ? put(k, "\"\"", 2) : put(k, s, n), 0;
    case DLTCAL_QUOTE_VNLOG: /* no quoting: what would split or end a field */
        return c <= ' ' || is_control(c) || c == 0xa0 ? putc_(k, '?') : put(k, s, n), 0;
    }
    return -1;
}

/* Whether CSV needs quotes around s: a separator, a quote, a line break
 * or a blank at either end. */
static int csv_needs_quotes(const char *s, size_t len)
{
    for (size_t i = 0; i < len; i++)
        if (s[i] == ',' || s[i] == '"' || s[i] == '\n' || s[i] == '\r')
            return 1;
    return len && (s[0] == ' ' || s[0] == '\t' || s[len - 1] == ' ' || s[len - 1] == '\t');
}

/* s[0..len) in lang into k. Returns DLTCAL_OK or DLTCAL_EUNSUPPORTED. */
static int quote(dltcal_quote_lang lang, const char *s, size_t len, sink *k)
{
    const int utf8_only = lang == DLTCAL_QUOTE_YAML || lang == DLTCAL_QUOTE_XML ||
                          lang == DLTCAL_QUOTE_TOML || lang == DLTCAL_QUOTE_CSV;
    const char *q = lang == DLTCAL_QUOTE_GNUPLOT ? "'"
                    : lang == DLTCAL_QUOTE_YAML || lang == DLTCAL_QUOTE_TOML ? "\""
                    : lang == DLTCAL_QUOTE_CSV && csv_needs_quotes(s, len) ? "\""
                                                                            : "";
    put(k, q, strlen(q));
    size_t i = 0;
    if (lang == DLTCAL_QUOTE_VNLOG && (len == 0 || (len == 1 && s[0] == '-') || s[0] == '#')) {
        putc_(k, len ? '?' : '-'); /* vnlog's empty field, or in its place */
        i = 1;
    }
    for (; i < len;) {
        unsigned long c = 0;
        size_t n = utf8((const unsigned char *)s + i, len - i, &c);
        if (n == 0 && utf8_only)
            return DLTCAL_EUNSUPPORTED;
        if (n == 0) /* shown as the byte it is: \xNN */
            c = 0, n = 1;
        if (one(lang, k, s + i, n, c) != 0)
            return DLTCAL_EUNSUPPORTED;
        i += n;
    }
    put(k, q, strlen(q));
    return DLTCAL_OK;
}

int dltcal_quote(dltcal_quote_lang lang, const char *s, size_t len, char *out, size_t cap,
                 size_t *need)
{
    if (!s || (!out && cap) || (unsigned)lang > DLTCAL_QUOTE_VNLOG)
        return DLTCAL_EINVAL;
    sink k = {out, cap, 0, NULL};
    const int st = quote(lang, s, len, &k);
    if (need)
        *need = k.n;
    if (cap)
        out[st == DLTCAL_OK && k.n < cap ? k.n : 0] = '\0';
    if (st != DLTCAL_OK)
        return st;
    return k.n < cap ? DLTCAL_OK : DLTCAL_EINVAL;
}

int dltcal__quote_put(FILE *f, dltcal_quote_lang lang, const char *s)
{
    sink count = {NULL, 0, 0, NULL}, k = {NULL, 0, 0, f};
    const size_t len = strlen(s);
    const int st = quote(lang, s, len, &count); /* nothing written if refused */
    return st == DLTCAL_OK ? quote(lang, s, len, &k) : st;
}

const char *dltcal_quote_lang_name(dltcal_quote_lang lang)
{
#define DLTCAL_QUOTE_NAME_(id, name, what) \
    if (lang == DLTCAL_QUOTE_##id)         \
        return name;
    DLTCAL_QUOTE_LANGS(DLTCAL_QUOTE_NAME_)
#undef DLTCAL_QUOTE_NAME_
    return NULL;
}
