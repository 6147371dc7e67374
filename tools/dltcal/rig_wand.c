/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_wand.c: wand mode of dltcal calibrate-rig: the wand's two ends and
 * the background points read from tracks (any format dltcal triangulate
 * reads), their pixels moved from --pixels into dltcal's convention, a
 * body per frame: the wand (or its ends as two points, --wand-free), a
 * point per background sighting. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_rig.h"

/* The files of a comma list cut in place, into paths[*n] (the caller
 * counted them: at most DLTCAL_RIG_MAX_CAMERAS). */
static void cut_list(char *list, const char **paths, size_t *n)
{
    *n = 0;
    for (char *p = list; p && *n < DLTCAL_RIG_MAX_CAMERAS; *n += 1) {
        paths[*n] = p;
        p = strchr(p, ',');
        if (p)
            *p++ = '\0';
    }
}

/* DeepLabCut's CSV of each camera, path "A.csv,B.csv,...". */
static int deeplabcut(const rig_options *o, size_t ncams, const char *path, const char *what,
                      dltcal_tracks *t)
{
    char *list = strdup(path);
    const char *paths[DLTCAL_RIG_MAX_CAMERAS];
    size_t n = 0;
    dltcal_error err = {0};
    int st = list ? CLI_OK : (cli_error(RIG_SUB, "out of memory"), CLI_USAGE);
    if (st == CLI_OK && rig_tracks_files(path) != ncams) {
        cli_error(RIG_SUB, "%s %s: %zu files for %zu cameras: DeepLabCut's CSV is a file "
                  "per camera, in the cameras' order", what, path, rig_tracks_files(path),
                  ncams);
        st = CLI_USAGE;
    }
    if (st == CLI_OK)
        cut_list(list, paths, &n);
    if (st == CLI_OK &&
        dltcal_deeplabcut_read(n, paths, o->min_likelihood, t, &err) != DLTCAL_OK)
        st = cli_fail(RIG_SUB, &err);
    free(list);
    return st;
}

size_t rig_tracks_files(const char *path)
{
    size_t n = 1;
    for (const char *p = path; (p = strchr(p, ',')) != NULL; p++)
        n++;
    return n;
}

int rig_tracks_read(const rig_options *o, const rig_data *d, const char *path,
                    const char *what, dltcal_tracks *t)
{
    dltcal_error err = {0};
    if (strchr(path, ',')) {
        if (deeplabcut(o, d->ncams, path, what, t) != CLI_OK)
            return CLI_USAGE;
    } else if (dltcal_tracks_read(path, d->ncams, t, &err) != DLTCAL_OK) {
        return cli_fail(RIG_SUB, &err);
    }
    for (size_t i = 0; i < t->nobs; i++) {
        dltcal_track_obs *ob = &t->obs[i];
        const double h = d->sizes[2 * ob->camera + 1];
        if (dltcal_point2_from_convention(o->pixels, h, 1, &ob->q, &ob->q) != DLTCAL_OK) {
            cli_error(RIG_SUB, "%s %s: --pixels %s flips y: %s needs its image height "
                      "(--imagersize W H)", what, path, dltcal_pixels_name(o->pixels),
                      rig_camera_name(d, ob->camera));
            return CLI_USAGE;
        }
    }
    return CLI_OK;
}

/* The cameras: as many as the start names, or (--focal-px F) as the
 * vnlog tracks use. */
static int cameras(const rig_options *o, rig_data *d, dltcal_tracks *t)
{
    long n = rig_cameras_count(o);
    if (n < 0)
        return CLI_USAGE;
    dltcal_error err = {0};
    if (n == 0 && strchr(o->wand, ','))
        n = (long)rig_tracks_files(o->wand); /* DeepLabCut's: a file per camera */
    if (n == 0) { /* one --focal-px for all: the tracks say how many */
        if (dltcal_tracks_read(o->wand, DLTCAL_RIG_MAX_CAMERAS, t, &err) != DLTCAL_OK) {
            cli_fail(RIG_SUB, &err);
            cli_error(RIG_SUB, "(with one --focal-px F the vnlog tracks' cameras are "
                      "counted; for an xypts.csv give F,F,... one per camera)");
            return CLI_USAGE;
        }
        for (size_t i = 0; i < t->nobs; i++)
            n = (long)t->obs[i].camera + 1 > n ? (long)t->obs[i].camera + 1 : n;
        dltcal_tracks_free(t);
    }
    if (rig_cameras_read(o, (size_t)n, d) != CLI_OK)
        return CLI_USAGE;
    return rig_tracks_read(o, d, o->wand, "WANDTRACKS", t);
}

/* Sighting s's observations as mark `mark` of the current body. */
static int sighting(rig_data *d, const dltcal_tracks *t, size_t s, unsigned mark,
                    unsigned char src)
{
    if (s >= t->nsightings)
        return CLI_OK;
    const dltcal_sighting *g = &t->sighting[s];
    for (size_t i = g->first; i < g->first + g->n; i++)
        if (rig_obs_add(d, t->obs[i].camera, mark, t->obs[i].q, 1, 0, src) != CLI_OK)
            return CLI_USAGE;
    return CLI_OK;
}

/* A body per frame: the wand, or its two ends as points; and the frame's
 * wand in the wand's view (rig_wand_add()). */
static int wand_bodies(const rig_options *o, rig_data *d, const dltcal_tracks *t)
{
    for (size_t f = 0; f < t->nframes; f++) {
        char name[64];
        const size_t s[2] = {dltcal_tracks_find(t, f, 0), dltcal_tracks_find(t, f, 1)};
        const size_t first = d->nwand_obs;
        for (unsigned e = 0; e < 2; e++) {
            if (o->wand_free || e == 0) {
                snprintf(name, sizeof name, o->wand_free ? "%ld.%ld" : "%ld", t->frame[f],
                         t->point[e]);
                if (rig_body_begin(d, o->wand_free ? DLTCAL_RIG_POINT : DLTCAL_RIG_WAND,
                                   name) != CLI_OK)
                    return CLI_USAGE;
            }
            const size_t base = d->nobs;
            if (sighting(d, t, s[e], o->wand_free ? 0 : e, RIG_SRC_MAIN) != CLI_OK)
                return CLI_USAGE;
            for (size_t i = base; i < d->nobs; i++)
                if (rig_wand_add(d, i, e) != CLI_OK)
                    return CLI_USAGE;
            if (o->wand_free || e == 1)
                rig_body_end(d);
        }
        if (d->nwand_obs > first && rig_wand_body(d, first) != CLI_OK)
            return CLI_USAGE;
    }
    return CLI_OK;
}

/* --background TRACKS: a point body per sighting. */
static int background(const rig_options *o, rig_data *d)
{
    dltcal_tracks t = {0};
    int st = o->background ? rig_tracks_read(o, d, o->background, "--background", &t)
                           : CLI_OK;
    for (size_t s = 0; o->background && st == CLI_OK && s < t.nsightings; s++) {
        char name[64];
        snprintf(name, sizeof name, "%ld.%ld", t.frame[t.sighting[s].frame],
                 t.point[t.sighting[s].point]);
        st = rig_body_begin(d, DLTCAL_RIG_POINT, name);
        if (st == CLI_OK)
            st = sighting(d, &t, s, 0, RIG_SRC_BACKGROUND);
        if (st == CLI_OK)
            rig_body_end(d);
    }
    dltcal_tracks_free(&t);
    return st;
}

int rig_wand_read(const rig_options *o, rig_data *d)
{
    dltcal_tracks t = {0};
    int st = cameras(o, d, &t);
    if (st == CLI_OK && t.npoints != 2) {
        cli_error(RIG_SUB, "WANDTRACKS %s has %zu points: it holds the wand's two ends "
                  "(other points go in --background TRACKS)", o->wand, t.npoints);
        st = CLI_USAGE;
    }
    d->rig.wand_length = o->wand_length;
    d->src_name[RIG_SRC_MAIN] = o->wand;
    d->src_name[RIG_SRC_BACKGROUND] = o->background;
    if (st == CLI_OK)
        st = wand_bodies(o, d, &t);
    dltcal_tracks_free(&t);
    if (st == CLI_OK)
        st = background(o, d);
    if (st == CLI_OK && d->nbodies == 0) {
        cli_error(RIG_SUB, "%s: no frame sees the wand", o->wand);
        st = CLI_USAGE;
    }
    return st;
}
