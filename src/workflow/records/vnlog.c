/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* vnlog.c: a vnlog reader (Debian's libvnlog has a writer only). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "records/records.h"

#define MAX_COLUMNS 256
#define CHUNK (1 << 20) /* a file is read this much at a time */

struct dltcal_vnlog {
    char *name;
    FILE *f;           /* the file being read; NULL once all is in text */
    char *text;        /* a window on the input: owned, or the borrowed string */
    int owned;
    size_t len, pos;   /* text[0..len) read; the next line starts at pos */
    size_t cap;        /* of an owned text (which holds a NUL at len) */
    size_t taken;      /* bytes read from f so far (at most the limit) */
    long line;         /* number of the current line */
    int ncols;
    char *legend[MAX_COLUMNS];
    char *field[MAX_COLUMNS]; /* into text (owned) or rowbuf (borrowed) */
    char *rowbuf;
    size_t rowcap;
};

/* Keep the unread rest of the window, read up to CHUNK more bytes after
 * it, and refuse a NUL in them (naming its line, as dltcal__no_nul). */
static int refill(dltcal_vnlog *v, dltcal_error *err)
{
    size_t rest = v->len - v->pos;
    memmove(v->text, v->text + v->pos, rest);
    v->len = rest;
    v->pos = 0;
    if (dltcal__reserve((void **)&v->text, &v->cap, rest + CHUNK + 1, 1) != 0)
        return dltcal__fail(err, DLTCAL_ENOMEM, v->name, 0, "out of memory");
    size_t want = v->cap - rest - 1, got = fread(v->text + rest, 1, want, v->f);
    if ((v->taken += got) > dltcal__input_limit(DLTCAL__INPUT_RECORDS))
        return dltcal__input_too_big(DLTCAL__INPUT_RECORDS, v->name, err);
    v->len += got;
    v->text[v->len] = 0;
    if (got < want) {
        if (ferror(v->f))
            return dltcal__fail(err, DLTCAL_EIO, v->name, 0, "cannot read: %s",
                                strerror(errno));
        if (v->f != stdin)
            fclose(v->f);
        v->f = NULL;
    }
    const char *nul = memchr(v->text + rest, 0, got);
    if (!nul)
        return DLTCAL_OK;
    long line = v->line + 1;
    for (const char *p = v->text; p < nul; p++)
        line += *p == '\n';
    return dltcal__fail(err, DLTCAL_EPARSE, v->name, line, "a NUL byte in the text");
}

/* The next line (without its newline) into *start, *n: 1; 0 at the end;
 * or the status of refill(). */
static int next_line(dltcal_vnlog *v, char **start, size_t *n, dltcal_error *err)
{
    const char *e;
    while (!(e = memchr(v->text + v->pos, '\n', v->len - v->pos)) && v->f) {
        int st = refill(v, err);
        if (st != DLTCAL_OK)
            return st;
    }
    if (v->pos >= v->len)
        return 0;
    char *s = v->text + v->pos;
    size_t k = e ? (size_t)(e - s) : v->len - v->pos;
    v->pos += k + (e ? 1 : 0);
    v->line++;
    if (k > 0 && s[k - 1] == '\r')
        k--;
    *start = s;
    *n = k;
    return 1;
}

/* The next line with something on it: its text and length, and the index
 * of its first non-blank character in *first. 0 at the end, or a status. */
static int next_content(dltcal_vnlog *v, char **s, size_t *n, size_t *first,
                        dltcal_error *err)
{
    int got;
    while ((got = next_line(v, s, n, err)) == 1) {
        size_t i = 0;
        while (i < *n && isspace((unsigned char)(*s)[i]))
            i++;
        if (i < *n) {
            *first = i;
            return 1;
        }
    }
    return got;
}

/* Split s[0..n) at white space into out[] (in place when the text is
 * owned, which ends each field with a NUL; else in a copy, v->rowbuf);
 * *count: the number of fields (only the first max are stored). */
static int split(dltcal_vnlog *v, char *s, size_t n, char **out, int max,
                 int *count)
{
    char *p = s;
    if (!v->owned) {
        if (dltcal__reserve((void **)&v->rowbuf, &v->rowcap, n + 1, 1) != 0)
            return -1;
        memcpy(p = v->rowbuf, s, n);
    }
    char *end = p + n;
    *end = 0;
    int c = 0;
    for (;;) {
        while (p < end && isspace((unsigned char)*p))
            p++;
        if (p == end)
            break;
        if (c < max)
            out[c] = p;
        c++;
        while (p < end && !isspace((unsigned char)*p))
            p++;
        if (p < end)
            *p++ = 0;
    }
    *count = c;
    return 0;
}

static int read_legend(dltcal_vnlog *v, dltcal_error *err)
{
    char *s;
    size_t n, i;
    int got;
    while ((got = next_content(v, &s, &n, &i, err)) == 1) {
        if (s[i] != '#')
            return dltcal__fail(err, DLTCAL_EPARSE, v->name, v->line,
                           "data before the legend (a vnlog starts with a '# col1 col2 ...' line)");
        if (i + 1 < n && s[i + 1] == '#')
            continue; /* a ## comment */
        int count;
        if (split(v, s + i + 1, n - i - 1, v->field, MAX_COLUMNS, &count) != 0)
            return dltcal__fail(err, DLTCAL_ENOMEM, v->name, 0, "out of memory");
        if (count == 0)
            return dltcal__fail(err, DLTCAL_EPARSE, v->name, v->line, "an empty legend");
        if (count > MAX_COLUMNS)
            return dltcal__fail(err, DLTCAL_EPARSE, v->name, v->line,
                           "a legend of %d columns (at most %d)", count, MAX_COLUMNS);
        for (int k = 0; k < count; k++) {
            v->legend[k] = dltcal__strdup(v->field[k]);
            if (!v->legend[k])
                return dltcal__fail(err, DLTCAL_ENOMEM, v->name, 0, "out of memory");
            v->ncols = k + 1;
            for (int j = 0; j < k; j++)
                if (strcmp(v->legend[j], v->legend[k]) == 0)
                    return dltcal__fail(err, DLTCAL_EPARSE, v->name, v->line,
                                   "the legend names column '%s' twice", v->legend[k]);
        }
        return DLTCAL_OK;
    }
    if (got < 0)
        return got;
    return dltcal__fail(err, DLTCAL_EPARSE, v->name, 0, "no legend: not a vnlog");
}

static int open_common(dltcal_vnlog **out, dltcal_vnlog *v, const char *name,
                       dltcal_error *err)
{
    v->name = dltcal__strdup(name);
    if (!v->name) {
        dltcal_vnlog_close(v);
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    }
    int st = v->f ? DLTCAL_OK : dltcal__no_nul(v->text, v->len, v->name, err);
    if (st == DLTCAL_OK)
        st = read_legend(v, err);
    if (st != DLTCAL_OK) {
        dltcal_vnlog_close(v);
        return st;
    }
    *out = v;
    return DLTCAL_OK;
}

int dltcal_vnlog_open(const char *path, dltcal_vnlog **out, dltcal_error *err)
{
    *out = NULL;
    dltcal_vnlog *v = calloc(1, sizeof *v);
    if (!v)
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    int is_stdin = strcmp(path, "-") == 0;
    v->owned = 1;
    if (dltcal__reserve((void **)&v->text, &v->cap, CHUNK + 1, 1) != 0) {
        free(v);
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    }
    v->text[0] = 0;
    v->f = is_stdin ? stdin : fopen(path, "rb");
    if (!v->f) {
        int st = dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot open: %s", strerror(errno));
        dltcal_vnlog_close(v);
        return st;
    }
    return open_common(out, v, is_stdin ? "stdin" : path, err);
}

int dltcal__vnlog_open_columns(dltcal_vnlog **v, const char *path, size_t n,
                               const char *const *need, int *col,
                               const char *why, dltcal_error *err)
{
    int st = dltcal_vnlog_open(path, v, err);
    for (size_t k = 0; k < n && st == DLTCAL_OK; k++)
        if ((col[k] = dltcal_vnlog_column(*v, need[k])) < 0) {
            st = dltcal__fail(err, DLTCAL_EPARSE, dltcal_vnlog_name(*v), 0,
                              "no column '%s'%s", need[k], why);
            dltcal_vnlog_close(*v);
            *v = NULL;
        }
    return st;
}

int dltcal_vnlog_open_text(const char *text, size_t len, const char *name,
                           dltcal_vnlog **out, dltcal_error *err)
{
    *out = NULL;
    dltcal_vnlog *v = calloc(1, sizeof *v);
    if (!v)
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    v->text = (char *)text;
    v->len = len;
    return open_common(out, v, name, err);
}

void dltcal_vnlog_close(dltcal_vnlog *v)
{
    if (!v)
        return;
    for (int k = 0; k < v->ncols; k++)
        free(v->legend[k]);
    if (v->f && v->f != stdin)
        fclose(v->f);
    if (v->owned)
        free(v->text);
    free(v->rowbuf);
    free(v->name);
    free(v);
}

int dltcal_vnlog_column(const dltcal_vnlog *v, const char *name)
{
    for (int k = 0; k < v->ncols; k++)
        if (strcmp(v->legend[k], name) == 0)
            return k;
    return -1;
}

int dltcal_vnlog_columns(const dltcal_vnlog *v) { return v->ncols; }

int dltcal_vnlog_next(dltcal_vnlog *v, dltcal_error *err)
{
    char *s;
    size_t n, i;
    int got;
    while ((got = next_content(v, &s, &n, &i, err)) == 1) {
        if (s[i] == '#')
            continue; /* comments, and repeated legends of concatenated logs */
        int count;
        if (split(v, s, n, v->field, MAX_COLUMNS, &count) != 0)
            return dltcal__fail(err, DLTCAL_ENOMEM, v->name, 0, "out of memory");
        if (count != v->ncols)
            return dltcal__fail(err, DLTCAL_EPARSE, v->name, v->line,
                           "%d fields, but the legend has %d columns", count, v->ncols);
        return 1;
    }
    return got;
}

const char *dltcal_vnlog_field(const dltcal_vnlog *v, int col)
{
    if (col < 0 || col >= v->ncols)
        return NULL;
    const char *f = v->field[col];
    return strcmp(f, "-") == 0 ? NULL : f;
}

int dltcal_vnlog_number(const dltcal_vnlog *v, int col, double *x,
                        dltcal_error *err)
{
    const char *f = dltcal_vnlog_field(v, col);
    const char *cname = col >= 0 && col < v->ncols ? v->legend[col] : "?";
    if (!f)
        return dltcal__fail(err, DLTCAL_EPARSE, v->name, v->line, "column '%s' is empty",
                       cname);
    char *end;
    double d = dltcal__number(f, &end, NULL);
    if (end == f || *end)
        return dltcal__fail(err, DLTCAL_EPARSE, v->name, v->line,
                       "column '%s': '%s' is not a number", cname, f);
    if (!isfinite(d))
        return dltcal__fail(err, DLTCAL_EPARSE, v->name, v->line,
                       "column '%s': '%s' is not finite", cname, f);
    *x = d;
    return DLTCAL_OK;
}

long dltcal_vnlog_line(const dltcal_vnlog *v) { return v->line; }
const char *dltcal_vnlog_name(const dltcal_vnlog *v) { return v->name; }
