/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_cameras.c: dltcal calibrate-rig's starting cameras: their intrinsics
 * (--models, --profile or --focal-px), image sizes and lens model, and
 * which intrinsics are free (--free). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_rig.h"

long rig_cameras_count(const rig_options *o)
{
    if (o->nfocal > 1)
        return (long)o->nfocal;
    if (o->models) {
        long n = 1;
        for (const char *p = o->models; *p; p++)
            n += *p == ',';
        return n;
    }
    if (!o->profile)
        return 0;
    size_t n = 0;
    dltcal_profile *p = NULL;
    dltcal_error err = {0};
    if (dltcal_profile_read(o->profile, &n, &p, &err) != DLTCAL_OK) {
        cli_fail(RIG_SUB, &err);
        return -1;
    }
    dltcal_free(p);
    return (long)n;
}

static int alloc_cameras(rig_data *d, size_t n)
{
    d->ncams = n;
    d->cams = calloc(n, sizeof *d->cams);
    d->sizes = calloc(2 * n, sizeof *d->sizes);
    d->names = calloc(n, sizeof *d->names);
    d->what = calloc(n, sizeof *d->what);
    if (!d->cams || !d->sizes || !d->names || !d->what) {
        cli_error(RIG_SUB, "out of memory");
        return CLI_USAGE;
    }
    for (size_t k = 0; k < n; k++)
        snprintf(d->names[k], sizeof d->names[k], "camera-%zu", k);
    return CLI_OK;
}

/* The models of --models, one per camera. */
static int read_models(const rig_options *o, rig_data *d)
{
    const char *p = o->models;
    for (size_t k = 0; k < d->ncams; k++) {
        const size_t len = strcspn(p, ",");
        char *path = strndup(p, len);
        dltcal_model m;
        dltcal_error err = {0};
        dltcal_pose pose;
        int st = !path ? (cli_error(RIG_SUB, "out of memory"), CLI_USAGE)
                 : !*path ? (cli_error(RIG_SUB, "--models: model %zu has no name", k), CLI_USAGE)
                 : dltcal_model_read(path, &m, &err) != DLTCAL_OK ? cli_fail(RIG_SUB, &err)
                                                                  : CLI_OK;
        if (st == CLI_OK) {
            if (dltcal_model_to_lens(&m, &d->cams[k].lens, &pose) != DLTCAL_OK) {
                cli_error(RIG_SUB, "%s: %s is not a lens model dltcal calibrates "
                          "(" CLI_LENSMODELS " )", path, m.lensmodel);
                st = CLI_USAGE;
            }
            d->sizes[2 * k] = m.imagersize[0];
            d->sizes[2 * k + 1] = m.imagersize[1];
            dltcal_model_free(&m);
        }
        snprintf(d->what[k], sizeof d->what[k], "%s", path ? path : "");
        free(path);
        if (st != CLI_OK)
            return st;
        p += len + (p[len] == ',');
    }
    return CLI_OK;
}

/* The rows of --profile, their principal points in --pixels. */
static int read_profile(const rig_options *o, rig_data *d)
{
    size_t n = 0;
    dltcal_profile *p = NULL;
    dltcal_error err = {0};
    if (dltcal_profile_read(o->profile, &n, &p, &err) != DLTCAL_OK)
        return cli_fail(RIG_SUB, &err);
    int st = CLI_OK;
    for (size_t k = 0; k < n && st == CLI_OK; k++) {
        if (o->have_size) { /* the image's size wins over Argus's 2 cx, 2 cy */
            p[k].width = o->size[0];
            p[k].height = o->size[1];
        }
        snprintf(d->what[k], sizeof d->what[k], "%s row %zu", o->profile, k + 1);
        const int s = dltcal_lens_from_profile(&p[k], o->pixels, &d->cams[k].lens);
        d->sizes[2 * k] = (unsigned)floor(p[k].width + 0.5);
        d->sizes[2 * k + 1] = (unsigned)floor(p[k].height + 0.5);
        if (s != DLTCAL_OK) {
            cli_error(RIG_SUB, "%s: camera %zu: %s", o->profile, k + 1, dltcal_strerror(s));
            st = CLI_USAGE;
        }
    }
    dltcal_free(p);
    return st;
}

int rig_cameras_read(const rig_options *o, size_t n, rig_data *d)
{
    memset(d, 0, sizeof *d);
    if (n < 2 || n > DLTCAL_RIG_MAX_CAMERAS) {
        cli_error(RIG_SUB, "%zu cameras: a rig has 2 to %d", n, DLTCAL_RIG_MAX_CAMERAS);
        return CLI_USAGE;
    }
    const long given = rig_cameras_count(o);
    if (given < 0)
        return CLI_USAGE;
    if (given && (size_t)given != n) {
        cli_error(RIG_SUB, "%s names %ld cameras, the %s %zu",
                  o->models ? "--models" : o->profile ? o->profile : "--focal-px", given,
                  o->wand ? "tracks" : "globs", n);
        return CLI_USAGE;
    }
    if (alloc_cameras(d, n) != CLI_OK)
        return CLI_USAGE;
    if (o->models)
        return read_models(o, d);
    if (o->profile)
        return read_profile(o, d);
    for (size_t k = 0; k < n; k++) { /* --focal-px: the centre once the size is known */
        dltcal_lens *l = &d->cams[k].lens;
        l->lensmodel = DLTCAL_LENS_PINHOLE;
        l->p[DLTCAL_PARAM_FX] = l->p[DLTCAL_PARAM_FY] = o->focal_px[o->nfocal > 1 ? k : 0];
        l->p[DLTCAL_PARAM_CX] = l->p[DLTCAL_PARAM_CY] = NAN;
        d->sizes[2 * k] = o->have_size ? o->size[0] : 0;
        d->sizes[2 * k + 1] = o->have_size ? o->size[1] : 0;
    }
    return CLI_OK;
}

/* The bits of LIST (names of model's parameters, all, core, none). */
static int free_bits(const char *list, dltcal_lensmodel model, const char *what,
                     unsigned *bits)
{
    const int np = dltcal_lensmodel_nparams(model);
    *bits = 0;
    for (const char *p = list; *p;) {
        const size_t n = strcspn(p, ",");
        char name[32];
        snprintf(name, sizeof name, "%.*s", (int)(n < 31 ? n : 31), p);
        const int k = dltcal_param_from_name(name);
        if (strcmp(name, "all") == 0)
            *bits |= (1u << np) - 1;
        else if (strcmp(name, "core") == 0)
            *bits |= 0xfu;
        else if (strcmp(name, "none") == 0)
            ;
        else if (k >= 0 && (k < np || k == DLTCAL_PARAM_SKEW))
            *bits |= 1u << k;
        else {
            char params[256];
            cli_param_names(model, params, sizeof params);
            cli_error(RIG_SUB, "--free %s: '%s' is not a parameter of %s's %s (%s, skew; "
                      "or all, core, none)", list, name, what, dltcal_lensmodel_name(model),
                      params);
            return CLI_USAGE;
        }
        p += n + (p[n] == ',');
    }
    return CLI_OK;
}

/* --lensmodel: every camera's start moved into the lens model asked for
 * (the models are nested: coefficients added as 0, or dropped, said). */
static void set_lensmodel(const rig_options *o, rig_data *d)
{
    for (size_t k = 0; o->have_lensmodel && k < d->ncams; k++) {
        dltcal_lens *l = &d->cams[k].lens;
        const int np = dltcal_lensmodel_nparams(o->lensmodel);
        int dropped = 0;
        for (int j = np; j < DLTCAL_PARAM_SKEW; j++) {
            dropped |= l->p[j] != 0;
            l->p[j] = 0;
        }
        if (dropped)
            cli_error(RIG_SUB, "%s: its start's distortion beyond %s is dropped",
                      rig_camera_name(d, k), dltcal_lensmodel_name(o->lensmodel));
        l->lensmodel = o->lensmodel;
    }
}

/* --focal-px: the principal point at the centre of the image. */
static int centre_points(rig_data *d)
{
    for (size_t k = 0; k < d->ncams; k++) {
        dltcal_lens *l = &d->cams[k].lens;
        if (!isnan(l->p[DLTCAL_PARAM_CX]))
            continue;
        if (!d->sizes[2 * k] || !d->sizes[2 * k + 1]) {
            cli_error(RIG_SUB, "%s: no image size for --focal-px (its images are not "
                      "there): give --imagersize W H", rig_camera_name(d, k));
            return CLI_USAGE;
        }
        l->p[DLTCAL_PARAM_CX] = (d->sizes[2 * k] - 1) / 2.0;
        l->p[DLTCAL_PARAM_CY] = (d->sizes[2 * k + 1] - 1) / 2.0;
    }
    return CLI_OK;
}

int rig_cameras_free(const rig_options *o, int points_alone, rig_data *d)
{
    set_lensmodel(o, d);
    if (centre_points(d) != CLI_OK)
        return CLI_USAGE;
    for (size_t k = 0; k < d->ncams; k++) {
        const dltcal_lensmodel model = d->cams[k].lens.lensmodel;
        if (free_bits(o->free_all ? o->free_all : "all", model, d->names[k],
                      &d->cams[k].free) != CLI_OK)
            return CLI_USAGE;
    }
    for (size_t i = 0; i < o->nfree_cam; i++) {
        char *end;
        const unsigned long k = strtoul(o->free_cam[i], &end, 10);
        if (end == o->free_cam[i] || *end != ':' || k >= d->ncams) {
            cli_error(RIG_SUB, "--free %s: give I:LIST with I a camera from 0 to %zu",
                      o->free_cam[i], d->ncams - 1);
            return CLI_USAGE;
        }
        if (free_bits(end + 1, d->cams[k].lens.lensmodel, d->names[k], &d->cams[k].free))
            return CLI_USAGE;
    }
    /* points alone, fewer than 8 cameras, every intrinsic free: a projective
     * map away from the truth (the core's refinement diverges) */
    const unsigned pp = 1u << DLTCAL_PARAM_CX | 1u << DLTCAL_PARAM_CY;
    int held = 0;
    for (size_t k = 0; points_alone && d->ncams < 8 && !o->free_all && !o->nfree_cam &&
                       k < d->ncams; k++)
        if ((d->cams[k].free & pp) == pp) {
            d->cams[k].free &= ~pp;
            held = 1;
        }
    if (held)
        cli_error(RIG_SUB, "the principal points are held at their start: with points "
                  "alone (--wand-free) and fewer than 8 cameras, every intrinsic free "
                  "determines the rig only up to a projective map (--free to choose)");
    /* camera 0 holds the world's frame: at the origin, its axes the world's */
    static const dltcal_pose identity = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0}};
    d->cams[0].pose = identity;
    d->cams[0].fix_pose = 1;
    return CLI_OK;
}
