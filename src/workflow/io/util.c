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

int dltcal__slurp(const char *path, char **text, size_t *len, dltcal_error *err)
{
    int is_stdin = strcmp(path, "-") == 0;
    FILE *f = is_stdin ? stdin : fopen(path, "rb");
    if (!f)
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot open: %s", strerror(errno));
    size_t cap = 0, n = 0;
    char *buf = NULL;
    for (;;) {
        if (dltcal__reserve((void **)&buf, &cap, n + 65536 + 1, 1) != 0) {
            free(buf);
            if (!is_stdin)
                fclose(f);
            return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
        }
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0)
            break;
    }
    int bad = ferror(f);
    int saved = errno;
    if (!is_stdin)
        fclose(f);
    if (bad) {
        free(buf);
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot read: %s", strerror(saved));
    }
    buf[n] = 0;
    *text = buf;
    *len = n;
    return DLTCAL_OK;
}

int dltcal__read_parse(const char *path, dltcal__parser parse, void *out,
                       dltcal_error *err)
{
    char *text;
    size_t len;
    int st = dltcal__slurp(path, &text, &len, err);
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
