/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* util.c: errors, files and arrays for the workflow library. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <locale.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/io.h"

void dltcal_free(void *p)
{
    free(p);
}

int dltcal__fail(dltcal_error *err, int status, const char *where, long line,
            const char *fmt, ...)
{
    if (!err)
        return status;
    char what[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (line > 0)
        snprintf(err->message, sizeof err->message, "%s:%ld: %s", where, line, what);
    else
        snprintf(err->message, sizeof err->message, "%s: %s", where, what);
    err->line = line;
    return status;
}

#define DLTCAL__INPUT_ROW_(id, limit, macro, what) {limit, macro, what},
static const struct {
    size_t limit;
    const char *macro, *what;
} inputs[] = {DLTCAL__INPUT_KINDS(DLTCAL__INPUT_ROW_)};
#undef DLTCAL__INPUT_ROW_

size_t dltcal__input_limit(dltcal__input_kind kind) { return inputs[kind].limit; }

/* n bytes for people: "256 MiB", or the bytes. */
static void human(size_t n, char *buf, size_t size)
{
    if (n >= 1024 * 1024 && n % (1024 * 1024) == 0)
        snprintf(buf, size, "%zu %s", n >> (n % (1024u * 1024 * 1024) ? 20 : 30),
                 n % (1024u * 1024 * 1024) ? "MiB" : "GiB");
    else
        snprintf(buf, size, "%zu bytes", n);
}

int dltcal__input_too_big(dltcal__input_kind kind, const char *name, dltcal_error *err)
{
    char size[40];
    human(inputs[kind].limit, size, sizeof size);
    return dltcal__fail(err, DLTCAL_EPARSE, name, 0,
                        "larger than %s, the limit for %s (%s, set when dltcal is built)",
                        size, inputs[kind].what, inputs[kind].macro);
}

/* What fread gives of f, at most max bytes: 1 when there was more. */
static int read_all(FILE *f, size_t max, char **buf, size_t *n)
{
    size_t cap = 0;
    for (;;) {
        const size_t room = cap - *n ? cap - *n - 1 : 0;
        if (room == 0 && dltcal__reserve((void **)buf, &cap, *n + 65536 + 1, 1) != 0)
            return -1;
        const size_t want = cap - *n - 1 < max + 1 - *n ? cap - *n - 1 : max + 1 - *n;
        const size_t got = fread(*buf + *n, 1, want, f);
        *n += got;
        if (*n > max)
            return 1;
        if (got == 0)
            return 0;
    }
}

int dltcal__slurp(const char *path, dltcal__input_kind kind, char **text, size_t *len,
                  dltcal_error *err)
{
    const char *name = strcmp(path, "-") ? path : "stdin";
    int is_stdin = strcmp(path, "-") == 0;
    FILE *f = is_stdin ? stdin : fopen(path, "rb");
    if (!f)
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot open: %s", strerror(errno));
    struct stat sb;
    size_t n = 0;
    char *buf = NULL;
    int more = fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode) &&
                       (unsigned long long)sb.st_size > dltcal__input_limit(kind)
                   ? 1
                   : read_all(f, dltcal__input_limit(kind), &buf, &n);
    int bad = more == 0 && ferror(f);
    int saved = errno;
    if (!is_stdin)
        fclose(f);
    if (more != 0 || bad) {
        free(buf);
        return more < 0  ? dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory")
               : more > 0 ? dltcal__input_too_big(kind, name, err)
                          : dltcal__fail(err, DLTCAL_EIO, name, 0, "cannot read: %s",
                                         strerror(saved));
    }
    buf[n] = 0;
    *text = buf;
    *len = n;
    return DLTCAL_OK;
}

int dltcal__read_parse(const char *path, dltcal__input_kind kind, dltcal__parser parse,
                       void *out, dltcal_error *err)
{
    char *text;
    size_t len;
    int st = dltcal__slurp(path, kind, &text, &len, err);
    if (st != DLTCAL_OK)
        return st;
    st = parse(out, text, len, strcmp(path, "-") ? path : "stdin", err);
    free(text);
    return st;
}

int dltcal__reserve(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap)
        return 0;
    size_t c = *cap ? *cap : 16;
    while (c < need) {
        if (c > ((size_t)-1) / 2 / elem)
            return -1;
        c *= 2;
    }
    void *q = realloc(*p, c * elem);
    if (!q)
        return -1;
    *p = q;
    *cap = c;
    return 0;
}

char *dltcal__strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}


int dltcal__no_nul(const char *text, size_t len, const char *name, dltcal_error *err)
{
    const char *nul = memchr(text, 0, len);
    if (!nul)
        return DLTCAL_OK;
    long line = 1;
    for (const char *p = text; p < nul; p++)
        line += *p == '\n';
    return dltcal__fail(err, DLTCAL_EPARSE, name, line, "a NUL byte in the text");
}

void *dltcal__locale_c(void)
{
    locale_t c = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    return c ? (void *)uselocale(c) : NULL;
}

void dltcal__locale_restore(void *saved)
{
    if (saved)
        freelocale(uselocale((locale_t)saved));
}

double dltcal__strtod(const char *s, char **end)
{
    void *saved = dltcal__locale_c();
    const double x = strtod(s, end);
    dltcal__locale_restore(saved);
    return x;
}
