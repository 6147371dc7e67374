/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* caliscope.c: caliscope's xy.csv, the board corners each camera saw at
 * each synchronized instant, as one view per camera and instant. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "records/records.h"

/* The columns read, by name; obj_loc_z may be absent (z = 0). */
enum { C_SYNC, C_CAM, C_U, C_V, C_X, C_Y, C_Z, NCOLS };
static const char *const col_names[NCOLS] = {"sync_index", "cam_id",    "img_loc_x",
                                             "img_loc_y",  "obj_loc_x", "obj_loc_y",
                                             "obj_loc_z"};

#define CSV_FIELDS_MAX 64

/* The fields of one line, p up to eol (dltcal__csv_field()): field i is
 * f[i] .. e[i]. Returns how many (more than CSV_FIELDS_MAX:
 * CSV_FIELDS_MAX + 1). */
static size_t split(const char *p, const char *eol, const char **f, const char **e)
{
    size_t n = 0;
    for (const char *s = p; s <= eol; n++) {
        if (n == CSV_FIELDS_MAX)
            return n + 1;
        s = dltcal__csv_field(s, eol, &f[n], &e[n]);
    }
    return n;
}

/* The header: where each column is (col[C_Z] -1 when absent). */
static int header(const char *p, const char *eol, const char *name, int col[NCOLS],
                  size_t *ncols, dltcal_error *err)
{
    const char *f[CSV_FIELDS_MAX + 1], *e[CSV_FIELDS_MAX + 1];
    *ncols = split(p, eol, f, e);
    for (int c = 0; c < NCOLS; c++) {
        col[c] = -1;
        for (size_t i = 0; i < *ncols && i < CSV_FIELDS_MAX; i++)
            if ((size_t)(e[i] - f[i]) == strlen(col_names[c]) &&
                memcmp(f[i], col_names[c], (size_t)(e[i] - f[i])) == 0)
                col[c] = (int)i;
        if (col[c] < 0 && c != C_Z)
            return dltcal__fail(err, DLTCAL_EPARSE, name, 1,
                                "no column '%s' (caliscope's xy.csv: sync_index, cam_id, "
                                "..., img_loc_x, img_loc_y, obj_loc_x, obj_loc_y)",
                                col_names[c]);
    }
    return DLTCAL_OK;
}

/* Field text f..e as a finite number, or a whole number >= 0 (whole). */
static int field(const char *f, const char *e, int whole, double *x)
{
    char buf[64];
    const size_t n = (size_t)(e - f);
    if (n == 0 || n >= sizeof buf)
        return -1;
    memcpy(buf, f, n);
    buf[n] = 0;
    char *end;
    *x = dltcal__number(buf, &end, NULL);
    if (*end || !(*x - *x == 0))
        return -1;
    return whole && !(*x >= 0 && *x <= 1e15 && *x == (double)(long long)*x) ? -1 : 0;
}

/* One data row into its view. */
static int row(const char *p, const char *eol, const int col[NCOLS], size_t ncols,
               const char *name, long line, dltcal_views *out, void *cap, size_t *last,
               dltcal_error *err)
{
    const char *f[CSV_FIELDS_MAX + 1], *e[CSV_FIELDS_MAX + 1];
    if (split(p, eol, f, e) != ncols)
        return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                            "not %zu fields, as the header has", ncols);
    double x[NCOLS] = {0};
    for (int c = 0; c < NCOLS; c++)
        if (col[c] >= 0 && field(f[col[c]], e[col[c]], c <= C_CAM, &x[c]) != 0)
            return dltcal__fail(err, DLTCAL_EPARSE, name, line, "%s: %s", col_names[c],
                                c <= C_CAM ? "not a whole number >= 0"
                                           : "not a finite number");
    char view[64];
    snprintf(view, sizeof view, "sync%lld-cam%lld", (long long)x[C_SYNC],
             (long long)x[C_CAM]);
    const dltcal_point3 X = {x[C_X], x[C_Y], x[C_Z]};
    const dltcal_point2 q = {x[C_U], x[C_V]};
    const dltcal_origin o = {line, -1, -1};
    if (dltcal__views_add(out, cap, view, &X, &q, &o, last) != DLTCAL_OK)
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    return DLTCAL_OK;
}

static int parse_xy(void *out, const char *text, size_t len, const char *name,
                    dltcal_error *err)
{
    dltcal_views *v = out;
    if (dltcal__no_nul(text, len, name, err) != DLTCAL_OK)
        return DLTCAL_EPARSE;
    void *cap = dltcal__views_begin();
    if (!cap)
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    int col[NCOLS], st = DLTCAL_OK, have_header = 0;
    size_t ncols = 0, last = 0;
    long line = 0;
    for (const char *p = text, *end = text + len; p < end && st == DLTCAL_OK;) {
        const char *eol = memchr(p, '\n', (size_t)(end - p));
        eol = eol ? eol : end;
        line++;
        const char *q = p;
        while (q < eol && (*q == ' ' || *q == '\t' || *q == '\r'))
            q++;
        if (q < eol && !have_header)
            st = header(p, eol, name, col, &ncols, err), have_header = 1;
        else if (q < eol)
            st = row(p, eol, col, ncols, name, line, v, cap, &last, err);
        p = eol + 1;
    }
    dltcal__views_end(cap);
    if (st == DLTCAL_OK && v->nviews == 0)
        st = dltcal__fail(err, DLTCAL_EPARSE, name, line, "no observations");
    if (st != DLTCAL_OK)
        dltcal_views_free(v);
    return st;
}

int dltcal_caliscope_read(const char *path, dltcal_views *out, dltcal_error *err)
{
    if (out)
        memset(out, 0, sizeof *out);
    if (!path || !out)
        return dltcal__fail(err, DLTCAL_EINVAL, path ? path : "xy.csv", 0,
                            "invalid argument");
    return dltcal__read_parse(path, DLTCAL__INPUT_RECORDS, parse_xy, out, err);
}
