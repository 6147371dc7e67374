/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* dltcoefs.c: the DLT coefficient files of the motion-capture tools: 11
 * (or, for a plane, 8) rows, one comma-separated column per camera, no
 * header. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "records/records.h"

/* One number of the table: text up to the next separator (commas, blanks,
 * the end of the line). Returns the end of the number, or NULL. */
static const char *number(const char *p, const char *eol, double *x)
{
    char buf[64];
    size_t n = 0;
    while (p + n < eol && p[n] != ',' && p[n] != ' ' && p[n] != '\t' && p[n] != '\r')
        n++;
    if (n == 0 || n >= sizeof buf)
        return NULL;
    memcpy(buf, p, n);
    buf[n] = 0;
    char *end;
    *x = dltcal__number(buf, &end, NULL);
    return *end == 0 ? p + n : NULL;
}

static const char *skip_blanks(const char *p, const char *eol)
{
    while (p < eol && (*p == ' ' || *p == '\t' || *p == '\r'))
        p++;
    return p;
}

int dltcal__parse_numbers(const char *p, const char *eol, double *row, size_t cap,
                          size_t *n, const char *name, long line, dltcal_error *err)
{
    *n = 0;
    p = skip_blanks(p, eol);
    while (p < eol) {
        double x;
        const char *end = number(p, eol, &x);
        if (!end)
            return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                                "field %zu is not a number", *n + 1);
        if (!(x - x == 0))
            return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                                "field %zu is not finite", *n + 1);
        if (*n == cap)
            return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                                "more than %zu columns", cap);
        row[(*n)++] = x;
        p = skip_blanks(end, eol);
        if (p < eol && *p == ',')
            p = skip_blanks(p + 1, eol);
    }
    return DLTCAL_OK;
}

/* The rows of text into *out (camera-major, malloc'ed), *width columns. */
static int collect(const char *text, size_t len, const char *name, int rows,
                   double *row, size_t cap, size_t *width, double **out,
                   dltcal_error *err)
{
    int st = DLTCAL_OK, r = 0;
    long line = 0;
    for (const char *p = text, *end = text + len; p < end && st == DLTCAL_OK;) {
        const char *eol = memchr(p, '\n', (size_t)(end - p));
        eol = eol ? eol : end;
        line++;
        size_t n;
        st = dltcal__parse_numbers(p, eol, row, cap, &n, name, line, err);
        p = eol + 1;
        if (st != DLTCAL_OK || n == 0)
            continue;
        if (r == rows) {
            st = dltcal__fail(err, DLTCAL_EPARSE, name, line,
                              "more than %d rows: a DLT file has %d", rows, rows);
        } else if (r == 0) {
            *width = n;
            *out = malloc(n * (size_t)rows * sizeof **out);
            if (!*out)
                st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
        } else if (n != *width) {
            st = dltcal__fail(err, DLTCAL_EPARSE, name, line,
                              "%zu columns, but the first row has %zu (one per camera)",
                              n, *width);
        }
        for (size_t c = 0; st == DLTCAL_OK && c < n; c++)
            (*out)[c * (size_t)rows + (size_t)r] = row[c];
        r += st == DLTCAL_OK;
    }
    if (st == DLTCAL_OK && r != rows)
        st = dltcal__fail(err, DLTCAL_EPARSE, name, line,
                          "%d rows of numbers: a DLT file has %d (one column per camera)",
                          r, rows);
    return st;
}

int dltcal_dlt_parse(const char *text, size_t len, const char *name, int rows,
                     size_t *ncams, double **coefs, dltcal_error *err)
{
    if (ncams)
        *ncams = 0;
    if (coefs)
        *coefs = NULL;
    if (!text || !name || !ncams || !coefs || (rows != 11 && rows != 8))
        return dltcal__fail(err, DLTCAL_EINVAL, name ? name : "dlt", 0,
                            "invalid argument");
    if (dltcal__no_nul(text, len, name, err) != DLTCAL_OK)
        return DLTCAL_EPARSE;
    /* A column per camera: at most one per two bytes of a line. */
    size_t cap = len / 2 + 1, width = 0;
    double *row = malloc(cap * sizeof *row), *out = NULL;
    if (!row)
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    int st = collect(text, len, name, rows, row, cap, &width, &out, err);
    free(row);
    if (st != DLTCAL_OK) {
        free(out);
        return st;
    }
    *ncams = width;
    *coefs = out;
    return DLTCAL_OK;
}

/* What dltcal_dlt_read() reads into, for dltcal__read_parse(). */
typedef struct {
    int rows;
    size_t *ncams;
    double **coefs;
} dlt_out;

static int parse_dlt(void *out, const char *text, size_t len, const char *name,
                     dltcal_error *err)
{
    const dlt_out *o = out;
    return dltcal_dlt_parse(text, len, name, o->rows, o->ncams, o->coefs, err);
}

int dltcal_dlt_read(const char *path, int rows, size_t *ncams, double **coefs,
                    dltcal_error *err)
{
    dlt_out o = {rows, ncams, coefs};
    if (!path)
        return dltcal__fail(err, DLTCAL_EINVAL, "dlt", 0, "invalid argument: no path");
    return dltcal__read_parse(path, DLTCAL__INPUT_CAMERAS, parse_dlt, &o, err);
}

static int dlt_write_c(dltcal_file_batch *b, const char *path, int rows, size_t ncams,
                       const double *coefs, dltcal_error *err)
{
    if (!path || !coefs || ncams == 0 || (rows != 11 && rows != 8))
        return dltcal__fail(err, DLTCAL_EINVAL, path ? path : "dlt", 0,
                            "invalid argument");
    for (size_t i = 0; i < ncams * (size_t)rows; i++)
        if (!(coefs[i] - coefs[i] == 0))
            return dltcal__fail(err, DLTCAL_EINVAL, path, 0,
                                "camera %zu: coefficient %zu is not finite",
                                i / (size_t)rows + 1, i % (size_t)rows + 1);
    size_t cap = ncams * (size_t)rows * 26 + (size_t)rows + 1, n = 0;
    char *text = malloc(cap);
    if (!text)
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    for (int r = 0; r < rows; r++)
        for (size_t c = 0; c < ncams; c++)
            n += (size_t)snprintf(text + n, cap - n, "%.17g%c",
                                  coefs[c * (size_t)rows + (size_t)r],
                                  c + 1 < ncams ? ',' : '\n');
    int st = dltcal__file_put(b, path, text, n, err);
    free(text);
    return st;
}

/* The writer in the C locale, whatever the caller's (see io.h). */
static int dlt_write(dltcal_file_batch *b, const char *path, int rows, size_t ncams,
                     const double *coefs, dltcal_error *err)
{
    void *saved = dltcal__locale_c();
    const int st = dlt_write_c(b, path, rows, ncams, coefs, err);
    dltcal__locale_restore(saved);
    return st;
}

int dltcal_dlt_write(const char *path, int rows, size_t ncams, const double *coefs,
                     dltcal_error *err)
{
    return dlt_write(NULL, path, rows, ncams, coefs, err);
}

/* Camera i's image height from heights[nheights] (one for all, or one per
 * camera), or an error when conv needs one and none is given. */
static int height_of(dltcal_pixels conv, size_t nheights, const double *heights,
                     size_t ncams, size_t i, double *h, const char *name,
                     dltcal_error *err)
{
    *h = 0;
    if (dltcal_pixels_needs_height(conv) < 0)
        return dltcal__fail(err, DLTCAL_EINVAL, name, 0, "unknown pixel convention");
    if (!dltcal_pixels_needs_height(conv))
        return DLTCAL_OK;
    if (!heights || (nheights != 1 && nheights != ncams))
        return dltcal__fail(err, DLTCAL_EINVAL, name, 0,
                            "the pixel convention '%s' flips y: it needs the image "
                            "height of each of the %zu cameras (%zu given)",
                            dltcal_pixels_name(conv), ncams, heights ? nheights : 0);
    *h = heights[nheights == 1 ? 0 : i];
    if (!(*h > 0 && *h - *h == 0))
        return dltcal__fail(err, DLTCAL_EINVAL, name, 0,
                            "camera %zu: image height %g is not positive", i + 1, *h);
    return DLTCAL_OK;
}

int dltcal_dlt_read_cameras(const char *path, dltcal_pixels conv, size_t nheights,
                            const double *heights, size_t *ncams,
                            dltcal_projection **P, dltcal_error *err)
{
    double *L;
    if (!ncams || !P)
        return dltcal__fail(err, DLTCAL_EINVAL, path ? path : "dlt", 0,
                            "invalid argument");
    *P = NULL;
    int st = dltcal_dlt_read(path, 11, ncams, &L, err);
    if (st != DLTCAL_OK)
        return st;
    dltcal_projection *out = malloc(*ncams * sizeof *out);
    if (!out)
        st = dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    for (size_t i = 0; st == DLTCAL_OK && i < *ncams; i++) {
        double h;
        st = height_of(conv, nheights, heights, *ncams, i, &h, path, err);
        if (st == DLTCAL_OK)
            st = dltcal_projection_from_dlt11(L + 11 * i, &out[i]);
        if (st == DLTCAL_OK)
            st = dltcal_projection_from_convention(conv, h, &out[i], &out[i]);
    }
    free(L);
    if (st != DLTCAL_OK) {
        free(out);
        return st;
    }
    *P = out;
    return DLTCAL_OK;
}

static int write_cameras(dltcal_file_batch *b, const char *path, dltcal_pixels conv,
                         size_t nheights, const double *heights, size_t ncams,
                         const dltcal_projection *P, dltcal_error *err)
{
    if (!path || !P || ncams == 0)
        return dltcal__fail(err, DLTCAL_EINVAL, path ? path : "dlt", 0,
                            "invalid argument");
    double *L = malloc(ncams * 11 * sizeof *L);
    if (!L)
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    int st = DLTCAL_OK;
    for (size_t i = 0; st == DLTCAL_OK && i < ncams; i++) {
        double h;
        dltcal_projection Pc;
        st = height_of(conv, nheights, heights, ncams, i, &h, path, err);
        if (st == DLTCAL_OK)
            st = dltcal_projection_to_convention(conv, h, &P[i], &Pc);
        if (st == DLTCAL_OK && (st = dltcal_dlt11_from_projection(&Pc, L + 11 * i)) != 0)
            dltcal__fail(err, st, path, 0, "camera %zu: %s", i + 1, dltcal_strerror(st));
    }
    if (st == DLTCAL_OK)
        st = dlt_write(b, path, 11, ncams, L, err);
    free(L);
    return st;
}

int dltcal_dlt_write_cameras(const char *path, dltcal_pixels conv, size_t nheights,
                             const double *heights, size_t ncams,
                             const dltcal_projection *P, dltcal_error *err)
{
    return write_cameras(NULL, path, conv, nheights, heights, ncams, P, err);
}

int dltcal_dlt_write_cameras_batch(dltcal_file_batch *b, const char *path,
                                   dltcal_pixels conv, size_t nheights,
                                   const double *heights, size_t ncams,
                                   const dltcal_projection *P, dltcal_error *err)
{
    if (!b)
        return dltcal__fail(err, DLTCAL_EINVAL, path ? path : "dlt", 0, "invalid argument");
    const int st = write_cameras(b, path, conv, nheights, heights, ncams, P, err);
    if (st != DLTCAL_OK)
        dltcal_file_batch_abort(b);
    return st;
}
