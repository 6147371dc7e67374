/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* layout.c: target layouts, '# tag_id corner X Y Z'. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "records/records.h"

static int by_tag(const void *a, const void *b)
{
    const dltcal_layout_point *x = a, *y = b;
    if (x->tag_id != y->tag_id)
        return x->tag_id < y->tag_id ? -1 : 1;
    return (x->corner > y->corner) - (x->corner < y->corner);
}

void dltcal_layout_free(dltcal_layout *l)
{
    if (!l)
        return;
    free(l->points);
    l->points = NULL;
    l->n = 0;
}

/* A field that must hold a whole number in [lo, hi]. */
static int integer(dltcal_vnlog *v, int col, int lo, int hi, int *out,
                   dltcal_error *err)
{
    double x;
    int st = dltcal_vnlog_number(v, col, &x, err);
    if (st != DLTCAL_OK)
        return st;
    if (x != floor(x) || x < lo || x > hi)
        return dltcal__fail(err, DLTCAL_EPARSE, dltcal_vnlog_name(v), dltcal_vnlog_line(v),
                       "column %d: %s must be a whole number from %d to %d", col + 1,
                       dltcal_vnlog_field(v, col), lo, hi);
    *out = (int)x;
    return DLTCAL_OK;
}

int dltcal_layout_read(const char *path, dltcal_layout *out, dltcal_error *err)
{
    memset(out, 0, sizeof *out);
    static const char *const need[5] = {"tag_id", "corner", "X", "Y", "Z"};
    int col[5];
    dltcal_vnlog *v;
    int st = dltcal__vnlog_open_columns(&v, path, 5, need, col,
                                        " (a layout is '# tag_id corner X Y Z')", err);
    if (st != DLTCAL_OK)
        return st;
    size_t cap = 0;
    while ((st = dltcal_vnlog_next(v, err)) == 1) {
        dltcal_layout_point p;
        double X[3];
        st = integer(v, col[0], 0, 1 << 30, &p.tag_id, err);
        if (st == DLTCAL_OK)
            st = integer(v, col[1], 0, 3, &p.corner, err);
        for (int k = 0; k < 3 && st == DLTCAL_OK; k++)
            st = dltcal_vnlog_number(v, col[2 + k], &X[k], err);
        if (st != DLTCAL_OK)
            break;
        p.X.x = X[0];
        p.X.y = X[1];
        p.X.z = X[2];
        p.line = dltcal_vnlog_line(v);
        if (dltcal__reserve((void **)&out->points, &cap, out->n + 1, sizeof p) != 0) {
            st = dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
            break;
        }
        out->points[out->n++] = p;
    }
    if (st == 0) {
        st = DLTCAL_OK;
        if (out->n) /* qsort's base must not be NULL, even for 0 elements */
            qsort(out->points, out->n, sizeof *out->points, by_tag);
        for (size_t i = 1; i < out->n; i++)
            if (by_tag(&out->points[i - 1], &out->points[i]) == 0) {
                const dltcal_layout_point *a = &out->points[i - 1], *b = &out->points[i];
                st = dltcal__fail(err, DLTCAL_EPARSE, dltcal_vnlog_name(v),
                             a->line > b->line ? a->line : b->line,
                             "tag %d corner %d is given twice (also on line %ld)", a->tag_id,
                             a->corner, a->line < b->line ? a->line : b->line);
                break;
            }
    }
    dltcal_vnlog_close(v);
    if (st != DLTCAL_OK)
        dltcal_layout_free(out);
    return st;
}

const dltcal_layout_point *dltcal_layout_find(const dltcal_layout *l, int tag_id,
                                              int corner)
{
    dltcal_layout_point key;
    key.tag_id = tag_id;
    key.corner = corner;
    return l->n ? bsearch(&key, l->points, l->n, sizeof *l->points, by_tag) : NULL;
}

static int layout_write_c(const dltcal_layout *l, const char *path,
                        const char *comment, dltcal_error *err) {
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    if (comment)
        fprintf(f, "## %s\n", comment);
    fprintf(f, "# tag_id corner X Y Z\n");
    for (size_t i = 0; i < l->n; i++)
        fprintf(f, "%d %d %.17g %.17g %.17g\n", l->points[i].tag_id, l->points[i].corner,
                l->points[i].X.x, l->points[i].X.y, l->points[i].X.z);
    int bad = ferror(f);
    fclose(f);
    int st = bad ? dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory")
                 : dltcal_file_write(path, text, len, err);
    free(text);
    return st;
}

/* The writer in the C locale, whatever the caller's (see internal.h). */
int dltcal_layout_write(const char *path, const dltcal_layout *l,
                        const char *comment, dltcal_error *err)
{
    void *saved = dltcal__locale_c();
    const int st = layout_write_c(l, path, comment, err);
    dltcal__locale_restore(saved);
    return st;
}
