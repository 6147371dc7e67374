/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_data.c: dltcal calibrate-rig's rig as it is read: bodies and their
 * observations appended in order, where each came from. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_rig.h"

/* Grow *p (cap elements of size) to hold need. Returns 0 or -1. */
static int grow(void **p, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap)
        return 0;
    size_t n = *cap ? *cap : 64;
    while (n < need)
        n *= 2;
    void *q = realloc(*p, n * size);
    if (!q)
        return -1;
    *p = q;
    *cap = n;
    return 0;
}

static int nomem(void)
{
    cli_error(RIG_SUB, "out of memory");
    return CLI_USAGE;
}

int rig_body_begin(rig_data *d, dltcal_rig_body_kind kind, const char *name)
{
    size_t cap = d->cap_bodies;
    if (grow((void **)&d->bodies, &d->cap_bodies, d->nbodies + 1, sizeof *d->bodies) ||
        grow((void **)&d->body_name, &cap, d->nbodies + 1, sizeof *d->body_name))
        return nomem();
    dltcal_rig_body *b = &d->bodies[d->nbodies];
    memset(b, 0, sizeof *b);
    b->kind = kind;
    b->first = d->nobs;
    if (!(d->body_name[d->nbodies] = strdup(name ? name : "")))
        return nomem();
    d->nbodies++;
    return CLI_OK;
}

int rig_obs_add(rig_data *d, unsigned camera, unsigned mark, dltcal_point2 q, double w,
                long line, unsigned char src)
{
    const size_t n = d->nobs + 1;
    size_t c1 = d->cap_obs, c2 = d->cap_obs, c3 = d->cap_obs, c4 = d->cap_obs;
    if (grow((void **)&d->weight, &c1, n, sizeof *d->weight) ||
        grow((void **)&d->line, &c2, n, sizeof *d->line) ||
        grow((void **)&d->src, &c3, n, sizeof *d->src) ||
        grow((void **)&d->outlier, &c4, n, sizeof *d->outlier) ||
        grow((void **)&d->obs, &d->cap_obs, n, sizeof *d->obs))
        return nomem();
    const dltcal_rig_obs o = {camera, mark, q};
    d->obs[d->nobs] = o;
    d->weight[d->nobs] = w;
    d->line[d->nobs] = line;
    d->src[d->nobs] = src;
    d->outlier[d->nobs] = 0;
    d->nobs++;
    return CLI_OK;
}

int rig_wand_add(rig_data *d, size_t i, unsigned mark)
{
    size_t cap = d->cap_wand_obs;
    if (grow((void **)&d->wand_of, &cap, d->nwand_obs + 1, sizeof *d->wand_of) ||
        grow((void **)&d->wand_obs, &d->cap_wand_obs, d->nwand_obs + 1, sizeof *d->wand_obs))
        return nomem();
    d->wand_obs[d->nwand_obs] = d->obs[i];
    d->wand_obs[d->nwand_obs].mark = mark;
    d->wand_of[d->nwand_obs++] = i;
    return CLI_OK;
}

int rig_wand_body(rig_data *d, size_t first)
{
    if (grow((void **)&d->wand_bodies, &d->cap_wand, d->nwand + 1, sizeof *d->wand_bodies))
        return nomem();
    dltcal_rig_body *w = &d->wand_bodies[d->nwand++];
    memset(w, 0, sizeof *w);
    w->kind = DLTCAL_RIG_WAND;
    w->first = first;
    w->n = d->nwand_obs - first;
    return CLI_OK;
}

void rig_body_end(rig_data *d)
{
    dltcal_rig_body *b = &d->bodies[d->nbodies - 1];
    b->n = d->nobs - b->first;
    if (b->n == 0) { /* nothing seen: no body */
        free(d->body_name[d->nbodies - 1]);
        d->nbodies--;
    }
}

int rig_data_finish(rig_data *d)
{
    int any_weight = 0;
    for (size_t i = 0; i < d->nobs; i++)
        any_weight |= d->weight[i] != 1;
    dltcal_rig r = {d->ncams, d->cams, d->nbodies, d->bodies, d->nobs, d->obs,
                    any_weight ? d->weight : NULL, d->outlier, 0, d->nboard, d->board};
    r.wand_length = d->rig.wand_length;
    if (!d->outlier && !(d->outlier = calloc(1, 1)))
        return nomem();
    r.outlier = d->outlier;
    d->rig = r;
    return CLI_OK;
}

void rig_data_free(rig_data *d)
{
    for (size_t i = 0; i < d->nbodies; i++)
        free(d->body_name[i]);
    free(d->body_name);
    free(d->bodies);
    free(d->obs);
    free(d->weight);
    free(d->outlier);
    free(d->line);
    free(d->src);
    free(d->board);
    free(d->cams);
    free(d->sizes);
    free(d->names);
    free(d->what);
    free(d->wand_bodies);
    free(d->wand_obs);
    free(d->wand_of);
    free(d->wand_out);
    dltcal_tracks_free(&d->frame_tracks);
    free(d->ref);
    free(d->ref_id);
    memset(d, 0, sizeof *d);
}

const char *rig_camera_name(const rig_data *d, size_t k)
{
    static char buf[4][512];
    static int next;
    char *s = buf[next++ % 4];
    if (k >= d->ncams)
        snprintf(s, sizeof buf[0], "camera %zu", k);
    else if (d->what && d->what[k][0])
        snprintf(s, sizeof buf[0], "%s (%s)", d->names[k], d->what[k]);
    else
        snprintf(s, sizeof buf[0], "%s", d->names[k]);
    return s;
}
