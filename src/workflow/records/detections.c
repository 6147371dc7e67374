/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* detections.c: AprilTag detections as `apriltag --vnlog` prints them,
 * and their join with a layout. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "records/records.h"

void dltcal_tag_image_free(dltcal_tag_image *t)
{
    if (!t)
        return;
    free(t->path);
    free(t->tags);
    t->path = NULL;
    t->tags = NULL;
    t->ntags = 0;
}

void dltcal_detections_free(dltcal_detections *d)
{
    if (!d)
        return;
    for (size_t i = 0; i < d->nimages; i++)
        dltcal_tag_image_free(&d->images[i]);
    free(d->images);
    d->images = NULL;
    d->nimages = 0;
}

/* The image called path, added at the end when new. */
static dltcal_tag_image *image_of(dltcal_detections *d, size_t *cap,
                                  const char *path)
{
    if (d->nimages && strcmp(d->images[d->nimages - 1].path, path) == 0)
        return &d->images[d->nimages - 1];
    for (size_t i = 0; i < d->nimages; i++)
        if (strcmp(d->images[i].path, path) == 0)
            return &d->images[i];
    if (dltcal__reserve((void **)&d->images, cap, d->nimages + 1, sizeof *d->images) != 0)
        return NULL;
    dltcal_tag_image *t = &d->images[d->nimages];
    memset(t, 0, sizeof *t);
    if (!(t->path = dltcal__strdup(path)))
        return NULL;
    d->nimages++;
    return t;
}

/* The columns of `apriltag --vnlog`, in its order. */
static const char *const columns[15] = {"path", "Ndetections", "hamming", "margin",
                                        "id",   "xc",          "yc",      "xlb",
                                        "ylb",  "xrb",         "yrb",     "xrt",
                                        "yrt",  "xlt",         "ylt"};

/* A summary row, 'path N - - ...': N a number and nothing else given. */
static int summary_row(dltcal_vnlog *v, const int col[15], dltcal_error *err)
{
    double n;
    int st = dltcal_vnlog_number(v, col[1], &n, err);
    for (int k = 2; k < 15 && st == DLTCAL_OK; k++)
        if (dltcal_vnlog_field(v, col[k]))
            st = dltcal__fail(err, DLTCAL_EPARSE, dltcal_vnlog_name(v), dltcal_vnlog_line(v),
                              "a summary row (Ndetections given) with a '%s' value",
                              columns[k]);
    return st;
}

/* A tag row into *t, its coordinates less shift. */
static int tag_row(dltcal_vnlog *v, const int col[15], double shift, dltcal_tag *t,
                   dltcal_error *err)
{
    double x[14];
    int st = DLTCAL_OK;
    for (int k = 2; k < 15 && st == DLTCAL_OK; k++)
        st = dltcal_vnlog_number(v, col[k], &x[k - 1], err);
    if (st != DLTCAL_OK)
        return st;
    if (x[3] != floor(x[3]) || x[3] < 0 || x[3] > 1e9 || x[1] != floor(x[1]) ||
        x[1] < 0 || x[1] > 1e9)
        return dltcal__fail(err, DLTCAL_EPARSE, dltcal_vnlog_name(v), dltcal_vnlog_line(v),
                            "id and hamming must be whole numbers from 0 to 1e9");
    t->hamming = (int)x[1];
    t->margin = x[2];
    t->id = (int)x[3];
    t->centre.u = x[4] - shift;
    t->centre.v = x[5] - shift;
    for (int c = 0; c < 4; c++) {
        t->p[c].u = x[6 + 2 * c] - shift;
        t->p[c].v = x[7 + 2 * c] - shift;
    }
    t->line = dltcal_vnlog_line(v);
    return DLTCAL_OK;
}

/* The capacities of the images being read and of each one's tags. */
typedef struct {
    size_t images;
    size_t *tags, ntags;
} capacities;

/* One row of the detections into out. */
static int read_row(dltcal_vnlog *v, const int col[15], double shift, capacities *cap,
                    dltcal_detections *out, const char *path, dltcal_error *err)
{
    const char *file = dltcal_vnlog_field(v, col[0]);
    if (!file)
        return dltcal__fail(err, DLTCAL_EPARSE, dltcal_vnlog_name(v), dltcal_vnlog_line(v),
                            "no path");
    size_t before = out->nimages;
    dltcal_tag_image *img = image_of(out, &cap->images, file);
    if (!img || dltcal__reserve((void **)&cap->tags, &cap->ntags, out->nimages,
                                sizeof *cap->tags))
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    size_t which = (size_t)(img - out->images);
    if (out->nimages > before)
        cap->tags[which] = 0; /* a new image */
    if (dltcal_vnlog_field(v, col[1])) /* a summary row: 'path N - - ...' */
        return summary_row(v, col, err);
    dltcal_tag t;
    int st = tag_row(v, col, shift, &t, err);
    if (st != DLTCAL_OK)
        return st;
    if (dltcal__reserve((void **)&img->tags, &cap->tags[which], img->ntags + 1,
                        sizeof *img->tags) != 0)
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    img->tags[img->ntags++] = t;
    return DLTCAL_OK;
}

int dltcal_detections_read(const char *path, int mrcal_pixels,
                           dltcal_detections *out, dltcal_error *err)
{
    memset(out, 0, sizeof *out);
    int col[15];
    dltcal_vnlog *v;
    int st = dltcal__vnlog_open_columns(&v, path, 15, columns, col,
                                        ": not what apriltag --vnlog prints", err);
    if (st != DLTCAL_OK)
        return st;
    const double shift = mrcal_pixels ? 0 : DLTCAL_APRILTAG_OFFSET;
    capacities cap = {0, NULL, 0};
    while ((st = dltcal_vnlog_next(v, err)) == 1)
        if ((st = read_row(v, col, shift, &cap, out, path, err)) != DLTCAL_OK)
            break;
    if (st == 0)
        st = DLTCAL_OK;
    free(cap.tags);
    dltcal_vnlog_close(v);
    if (st != DLTCAL_OK)
        dltcal_detections_free(out);
    return st;
}

/* Append a line to the notes. Returns 0 or -1. */
static int note(char **notes, size_t *len, const char *fmt, const char *image,
                int id, long a, long b)
{
    char line[512];
    int k = snprintf(line, sizeof line, fmt, image, id, a, b);
    if (k < 0)
        return -1;
    size_t n = (size_t)k < sizeof line ? (size_t)k : sizeof line - 1;
    char *p = realloc(*notes, *len + n + 2);
    if (!p)
        return -1;
    memcpy(p + *len, line, n);
    p[*len + n] = '\n';
    p[*len + n + 1] = 0;
    *notes = p;
    *len += n + 1;
    return 0;
}

int dltcal_views_from_detections(const dltcal_detections *d,
                                 const dltcal_layout *l, dltcal_views *out,
                                 char **notes)
{
    memset(out, 0, sizeof *out);
    *notes = NULL;
    size_t nlen = 0;
    void *cap = dltcal__views_begin();
    if (!cap)
        return DLTCAL_ENOMEM;
    int st = DLTCAL_OK;
    size_t last = 0;
    for (size_t i = 0; i < d->nimages && st == DLTCAL_OK; i++) {
        const dltcal_tag_image *img = &d->images[i];
        /* Every image gets a view, even one with no usable tags, so that it
         * is reported. */
        if ((st = dltcal__views_view(out, cap, img->path, &last)) != DLTCAL_OK)
            break;
        for (size_t k = 0; k < img->ntags && st == DLTCAL_OK; k++) {
            const dltcal_tag *t = &img->tags[k];
            int twice = 0;
            for (size_t j = 0; j < img->ntags; j++)
                if (j != k && img->tags[j].id == t->id) {
                    twice = 1;
                    if (j > k &&
                        note(notes, &nlen, "%s: tag %d is detected twice (lines %ld and %ld): "
                             "both are left out", img->path, t->id, t->line,
                             img->tags[j].line) != 0)
                        st = DLTCAL_ENOMEM;
                }
            if (twice)
                continue;
            int known = 0;
            for (int c = 0; c < 4 && st == DLTCAL_OK; c++) {
                const dltcal_layout_point *p = dltcal_layout_find(l, t->id, c);
                if (!p)
                    continue;
                known = 1;
                dltcal_origin o = {t->line, t->id, c};
                st = dltcal__views_add(out, cap, img->path, &p->X, &t->p[c], &o, &last);
            }
            if (!known && st == DLTCAL_OK &&
                note(notes, &nlen, "%s: tag %d (line %ld) is not in the layout: left out",
                     img->path, t->id, t->line, 0) != 0)
                st = DLTCAL_ENOMEM;
        }
    }
    dltcal__views_end(cap);
    if (st != DLTCAL_OK) {
        dltcal_views_free(out);
        free(*notes);
        *notes = NULL;
    }
    return st;
}
