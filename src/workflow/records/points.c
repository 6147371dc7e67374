/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* points.c: correspondences grouped by image. */
#include <stdlib.h>
#include <string.h>

#include "records/records.h"

void dltcal_views_free(dltcal_views *v)
{
    if (!v)
        return;
    for (size_t i = 0; i < v->nviews; i++) {
        free(v->views[i].name);
        free(v->views[i].world);
        free(v->views[i].image);
        free(v->views[i].origin);
        free(v->views[i].weight);
    }
    free(v->views);
    v->views = NULL;
    v->nviews = 0;
}

/* Bookkeeping beside the views while they are built: capacities (not part
 * of the API), and a hash table from image names to views, so that inputs
 * with many images stay linear. */
typedef struct {
    size_t cap_views;
    size_t *cap;     /* per view */
    size_t *slots;   /* view index + 1; 0 empty */
    size_t nslots;   /* a power of two, at least twice the views */
} views_cap;

static size_t hash(const char *s)
{
    size_t h = 1469598103934665603u;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 1099511628211u;
    return h;
}

/* The slot of image: its view's, or the empty one where it would go. */
static size_t *slot_of(const dltcal_views *v, views_cap *vc, const char *image)
{
    size_t mask = vc->nslots - 1;
    for (size_t i = hash(image) & mask;; i = (i + 1) & mask)
        if (!vc->slots[i] || strcmp(v->views[vc->slots[i] - 1].name, image) == 0)
            return &vc->slots[i];
}

static int rehash(const dltcal_views *v, views_cap *vc, size_t need)
{
    size_t n = 64;
    while (n < 2 * need)
        n *= 2;
    if (n <= vc->nslots)
        return 0;
    size_t *slots = calloc(n, sizeof *slots);
    if (!slots)
        return -1;
    free(vc->slots);
    vc->slots = slots;
    vc->nslots = n;
    for (size_t k = 0; k < v->nviews; k++)
        *slot_of(v, vc, v->views[k].name) = k + 1;
    return 0;
}

int dltcal__views_view(dltcal_views *v, void *capacity, const char *image,
                  size_t *last)
{
    views_cap *vc = capacity;
    size_t k = *last;
    /* Rows come grouped by image as a rule: try the last view first. */
    if (k < v->nviews && strcmp(v->views[k].name, image) == 0)
        return DLTCAL_OK;
    if (rehash(v, vc, v->nviews + 1) != 0)
        return DLTCAL_ENOMEM;
    size_t *slot = slot_of(v, vc, image);
    if (*slot) {
        *last = *slot - 1;
        return DLTCAL_OK;
    }
    k = v->nviews;
    size_t old = vc->cap_views;
    if (dltcal__reserve((void **)&v->views, &vc->cap_views, k + 1, sizeof *v->views) != 0)
        return DLTCAL_ENOMEM;
    if (vc->cap_views != old) {
        size_t *c = realloc(vc->cap, vc->cap_views * sizeof *c);
        if (!c)
            return DLTCAL_ENOMEM;
        vc->cap = c;
    }
    memset(&v->views[k], 0, sizeof v->views[k]);
    vc->cap[k] = 0;
    v->views[k].name = dltcal__strdup(image);
    if (!v->views[k].name)
        return DLTCAL_ENOMEM;
    v->nviews++;
    *slot = k + 1;
    *last = k;
    return DLTCAL_OK;
}

int dltcal__views_add(dltcal_views *v, void *capacity, const char *image,
                 const dltcal_point3 *X, const dltcal_point2 *q,
                 const dltcal_origin *o, size_t *last)
{
    views_cap *vc = capacity;
    int st = dltcal__views_view(v, capacity, image, last);
    if (st != DLTCAL_OK)
        return st;
    size_t k = *last;
    dltcal_view *w = &v->views[k];
    if (w->n == vc->cap[k]) { /* the three arrays grow together */
        size_t nc = vc->cap[k] ? 2 * vc->cap[k] : 8;
        void *a = realloc(w->world, nc * sizeof *w->world);
        if (a)
            w->world = a;
        void *b = a ? realloc(w->image, nc * sizeof *w->image) : NULL;
        if (b)
            w->image = b;
        void *c = b ? realloc(w->origin, nc * sizeof *w->origin) : NULL;
        if (!c)
            return DLTCAL_ENOMEM;
        w->origin = c;
        vc->cap[k] = nc;
    }
    w->world[w->n] = *X;
    w->image[w->n] = *q;
    w->origin[w->n] = *o;
    w->n++;
    return DLTCAL_OK;
}

void *dltcal__views_begin(void) { return calloc(1, sizeof(views_cap)); }

void dltcal__views_end(void *capacity)
{
    views_cap *vc = capacity;
    if (vc) {
        free(vc->cap);
        free(vc->slots);
    }
    free(vc);
}

int dltcal_points_read(const char *path, dltcal_views *out, dltcal_error *err)
{
    memset(out, 0, sizeof *out);
    static const char *const need[5] = {"X", "Y", "Z", "u", "v"};
    int col[5];
    dltcal_vnlog *v;
    int st = dltcal__vnlog_open_columns(&v, path, 5, need, col,
                                        " (correspondences: # image X Y Z u v)", err);
    if (st != DLTCAL_OK)
        return st;
    int cimage = dltcal_vnlog_column(v, "image");
    void *cap = dltcal__views_begin();
    size_t last = 0;
    if (!cap)
        st = DLTCAL_ENOMEM;
    while (st == DLTCAL_OK && (st = dltcal_vnlog_next(v, err)) == 1) {
        double x[5];
        st = DLTCAL_OK;
        for (int k = 0; k < 5 && st == DLTCAL_OK; k++)
            st = dltcal_vnlog_number(v, col[k], &x[k], err);
        if (st != DLTCAL_OK)
            break;
        const char *name = cimage >= 0 ? dltcal_vnlog_field(v, cimage) : "";
        if (!name) {
            st = dltcal__fail(err, DLTCAL_EPARSE, dltcal_vnlog_name(v), dltcal_vnlog_line(v),
                         "the image column is empty");
            break;
        }
        dltcal_point3 X = {x[0], x[1], x[2]};
        dltcal_point2 q = {x[3], x[4]};
        dltcal_origin o = {dltcal_vnlog_line(v), -1, -1};
        st = dltcal__views_add(out, cap, name, &X, &q, &o, &last);
        if (st == DLTCAL_ENOMEM)
            dltcal__fail(err, st, dltcal_vnlog_name(v), 0, "out of memory");
    }
    if (st == 0)
        st = DLTCAL_OK;
    if (st == DLTCAL_ENOMEM && !cap)
        dltcal__fail(err, st, path, 0, "out of memory");
    dltcal__views_end(cap);
    dltcal_vnlog_close(v);
    if (st != DLTCAL_OK)
        dltcal_views_free(out);
    return st;
}
