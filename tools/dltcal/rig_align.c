/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_align.c: the world frame of dltcal calibrate-rig's rig: a board
 * rig's (camera 0's, or the board's at its first instant); a wand rig's
 * scale (--wand-free: the median of the re-triangulated wand lengths) and
 * frame (--axes, --plane, --gravity, --reference, each file triangulated
 * with the final cameras), and the wand measured again for its score. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_rig.h"

/* --- a board rig --------------------------------------------------------- */

/* --world board: the board's own frame at its first instant taking part
 * (its input's frame: the grid's first corner at board_origin). */
static int board_frame(rig_data *d)
{
    for (size_t b = 0; b < d->nbodies; b++) {
        const dltcal_rig_body *body = &d->bodies[b];
        if (body->kind != DLTCAL_RIG_BOARD || body->status != DLTCAL_OK)
            continue;
        double R[3][3], Rt[3][3], t[3];
        dltcal_rodrigues_to_matrix(body->x, R);
        const double o[3] = {d->board_origin[0], d->board_origin[1], 0};
        for (int i = 0; i < 3; i++) {
            t[i] = o[i];
            for (int j = 0; j < 3; j++) {
                Rt[i][j] = R[j][i];
                t[i] -= R[j][i] * body->x[3 + j];
            }
        }
        const int st = dltcal_rig_transform(&d->rig, (const double(*)[3])Rt, t, 1);
        if (st != DLTCAL_OK)
            cli_error(RIG_SUB, "--world board: %s", dltcal_strerror(st));
        return st == DLTCAL_OK ? CLI_OK : CLI_PARTIAL;
    }
    return CLI_OK;
}

/* --- the wand ------------------------------------------------------------ */

/* The wand's lengths with the rig's cameras as they are. */
static int wand_stats(rig_data *d, dltcal_rig_wand_stats *s)
{
    if (!d->wand_out && !(d->wand_out = calloc(d->nwand_obs ? d->nwand_obs : 1, 1)))
        return cli_error(RIG_SUB, "out of memory"), CLI_USAGE;
    for (size_t i = 0; i < d->nwand_obs; i++)
        d->wand_out[i] = d->outlier[d->wand_of[i]];
    for (size_t b = 0; b < d->nwand; b++)
        d->wand_bodies[b].status = DLTCAL_OK;
    const dltcal_rig v = {d->ncams, d->cams, d->nwand, d->wand_bodies, d->nwand_obs,
                          d->wand_obs, NULL, d->wand_out, d->rig.wand_length, 0, NULL};
    double *lengths = malloc((d->nwand ? d->nwand : 1) * sizeof *lengths);
    dltcal_rig_camera *cams = malloc(d->ncams * sizeof *cams);
    const int st = lengths && cams ? dltcal_rig_wand_lengths(&v, cams, NULL, lengths, s)
                                   : DLTCAL_ENOMEM;
    free(lengths);
    free(cams);
    if (st != DLTCAL_OK)
        cli_error(RIG_SUB, "the wand measured again with the final cameras: %s",
                  dltcal_strerror(st));
    return st == DLTCAL_OK ? CLI_OK : CLI_PARTIAL;
}

/* --wand-free: the rig given the wand's length, by the median of its
 * lengths (one runaway instant does not move it). */
static int wand_scale(rig_data *d)
{
    dltcal_rig_wand_stats s;
    if (wand_stats(d, &s) != CLI_OK)
        return CLI_PARTIAL;
    static const double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const double t[3] = {0, 0, 0};
    const double length = d->rig.wand_length;
    d->scale = s.scale;
    const int st = dltcal_rig_transform(&d->rig, I, t, s.scale);
    d->rig.wand_length = length; /* the points carry no length: it stays the wand's */
    if (st != DLTCAL_OK)
        cli_error(RIG_SUB, "the wand's scale %g: %s", s.scale, dltcal_strerror(st));
    return st == DLTCAL_OK ? CLI_OK : CLI_PARTIAL;
}

/* --- the frame's files ---------------------------------------------------- */

/* Every sighting of t triangulated with the rig's cameras: X[s], ok[s]. */
static int triangulate(const rig_data *d, const dltcal_tracks *t, dltcal_point3 *X,
                       unsigned char *ok)
{
    dltcal_rig_camera cams[DLTCAL_RIG_MAX_CAMERAS];
    dltcal_point2 q[DLTCAL_RIG_MAX_CAMERAS];
    for (size_t k = 0; k < d->ncams; k++) {
        memset(&cams[k], 0, sizeof cams[k]);
        cams[k].has_lens = 1;
        cams[k].lens = d->cams[k].lens;
        cams[k].pose = d->cams[k].pose;
    }
    size_t good = 0;
    for (size_t s = 0; s < t->nsightings; s++) {
        const dltcal_sighting *g = &t->sighting[s];
        for (size_t k = 0; k < d->ncams; k++)
            q[k].u = q[k].v = NAN;
        for (size_t i = g->first; i < g->first + g->n; i++)
            q[t->obs[i].camera] = t->obs[i].q;
        ok[s] = dltcal_triangulate(d->ncams, cams, q, NULL, &X[s], NULL, NULL) == DLTCAL_OK;
        good += ok[s];
    }
    return good ? CLI_OK : CLI_PARTIAL;
}

/* The mean position of point number id over the frames it was
 * triangulated in; 0 if never. */
static int point_mean(const dltcal_tracks *t, const dltcal_point3 *X, const unsigned char *ok,
                      long id, dltcal_point3 *m)
{
    double sum[3] = {0, 0, 0};
    size_t n = 0;
    for (size_t s = 0; s < t->nsightings; s++)
        if (ok[s] && t->point[t->sighting[s].point] == id) {
            sum[0] += X[s].x, sum[1] += X[s].y, sum[2] += X[s].z;
            n++;
        }
    if (n)
        m->x = sum[0] / (double)n, m->y = sum[1] / (double)n, m->z = sum[2] / (double)n;
    return n > 0;
}

/* --axes: points 1..4 the origin, +x, +y side, +z side. */
static int axes(const rig_options *o, const dltcal_tracks *t, const dltcal_point3 *X,
                const unsigned char *ok, rig_frame *f)
{
    dltcal_point3 axis[4];
    size_t n = 0;
    for (size_t p = 0; p < t->npoints; p++) /* ascending */
        if (t->point[p] < 1 || t->point[p] > 4) {
            cli_error(RIG_SUB, "--axes %s: point %ld is none of the axis points: 1 (the "
                      "origin), 2 (+x), 3 (+y side), 4 (+z side)", o->axes, t->point[p]);
            return CLI_PARTIAL;
        }
    while (n < 4 && point_mean(t, X, ok, (long)n + 1, &axis[n]))
        n++;
    /* the points there are 1 .. npoints: each must be triangulated */
    const int there = n < t->npoints && t->point[n] == (long)n + 1;
    if (n == 0 || n < t->npoints) {
        cli_error(RIG_SUB, "--axes %s: point %zu is %s: the axis points are 1 (the origin), "
                  "2 (+x), 3 (+y side), 4 (+z side), each seen by 2 cameras", o->axes, n + 1,
                  there ? "not triangulated" : "not there");
        return CLI_PARTIAL;
    }
    f->status = dltcal_align_axes(n, axis, &f->a);
    if (f->status == DLTCAL_EMIRRORED)
        cli_error(RIG_SUB, "--axes %s: the +z point (4) is on the -z side of the plane of "
                  "points 1 to 3: the rig is mirrored, as a y-up pixel file read as y-down "
                  "makes it (--pixels bottom-left or bottom-left-0), or the axis points are "
                  "in another order: no model written", o->axes);
    else if (f->status != DLTCAL_OK)
        cli_error(RIG_SUB, "--axes %s: %s (point 2 at the origin, 3 on the x axis or 4 in "
                  "the x-y plane): no model written", o->axes, dltcal_strerror(f->status));
    return f->status == DLTCAL_OK ? CLI_OK : CLI_PARTIAL;
}

/* --plane: every point seen, on the floor. */
static int plane(const rig_options *o, rig_data *d, const dltcal_tracks *t,
                 dltcal_point3 *X, const unsigned char *ok, rig_frame *f)
{
    size_t n = 0;
    dltcal_point3 C[DLTCAL_RIG_MAX_CAMERAS];
    for (size_t s = 0; s < t->nsightings; s++)
        if (ok[s])
            X[n++] = X[s];
    for (size_t k = 0; k < d->ncams; k++) {
        const dltcal_pose *p = &d->cams[k].pose;
        double c[3];
        for (int i = 0; i < 3; i++)
            c[i] = -(p->R[0][i] * p->t[0] + p->R[1][i] * p->t[1] + p->R[2][i] * p->t[2]);
        C[k].x = c[0], C[k].y = c[1], C[k].z = c[2];
    }
    f->status = dltcal_align_plane(n, X, d->ncams, C, &f->a);
    if (f->status != DLTCAL_OK)
        cli_error(RIG_SUB, "--plane %s: %zu points triangulated: %s (a plane needs 3 not on "
                  "a line, and the cameras off it): no model written", o->plane, n,
                  dltcal_strerror(f->status));
    return f->status == DLTCAL_OK ? CLI_OK : CLI_PARTIAL;
}

/* --gravity: one point's track at --fps. */
static int gravity(const rig_options *o, const dltcal_tracks *t, dltcal_point3 *X,
                   const unsigned char *ok, rig_frame *f)
{
    double *time = malloc((t->nsightings ? t->nsightings : 1) * sizeof *time);
    if (!time || t->npoints != 1) {
        cli_error(RIG_SUB, !time ? "out of memory"
                                 : "--gravity %s: the track of one falling point (%zu given)",
                  o->gravity, t->npoints);
        free(time);
        return CLI_USAGE;
    }
    for (size_t s = 0; s < t->nsightings; s++) {
        time[s] = (double)t->frame[t->sighting[s].frame] / o->fps;
        if (!ok[s])
            X[s].x = X[s].y = X[s].z = NAN;
    }
    f->status = dltcal_align_gravity(t->nsightings, time, X, &f->a, &f->g, &f->sigma_g);
    free(time);
    if (f->status != DLTCAL_OK)
        cli_error(RIG_SUB, "--gravity %s: %s (4 positions at least, accelerating: |g| "
                  "above 5 times its sigma): no model written", o->gravity,
                  dltcal_strerror(f->status));
    return f->status == DLTCAL_OK ? CLI_OK : CLI_PARTIAL;
}

/* --reference: the surveyed points of d->ref and their triangulations. */
static int reference(const rig_options *o, rig_data *d, const dltcal_tracks *t,
                     const dltcal_point3 *X, const unsigned char *ok, rig_frame *f)
{
    dltcal_point3 *from = malloc((d->nref ? d->nref : 1) * sizeof *from);
    double *w = malloc((d->nref ? d->nref : 1) * sizeof *w);
    if (!from || !w) {
        free(from);
        free(w);
        return cli_error(RIG_SUB, "out of memory"), CLI_USAGE;
    }
    size_t seen = 0;
    for (size_t i = 0; i < d->nref; i++) {
        w[i] = point_mean(t, X, ok, d->ref_id[i], &from[i]);
        if (!w[i])
            from[i].x = from[i].y = from[i].z = 0;
        seen += w[i] > 0;
    }
    if (seen < 3) { /* what the similarity would call too few, named */
        cli_error(RIG_SUB, "--reference %s: %zu of its %zu points are in the tracks and "
                  "triangulated; 3 not on a line are needed: no model written", o->reference,
                  seen, d->nref);
        free(from);
        free(w);
        f->status = DLTCAL_ETOOFEW;
        return CLI_PARTIAL;
    }
    f->status = dltcal_align_similarity(d->nref, from, d->ref, w, &f->a);
    free(from);
    free(w);
    if (f->status == DLTCAL_EMIRRORED)
        cli_error(RIG_SUB, "--reference %s: the survey fits the rig better mirrored: the "
                  "rig is mirrored, as a y-up pixel file read as y-down makes it (--pixels "
                  "bottom-left or bottom-left-0), or the survey is left-handed: no model "
                  "written", o->reference);
    else if (f->status != DLTCAL_OK)
        cli_error(RIG_SUB, "--reference %s: %zu of %zu points triangulated: %s (3 not on a "
                  "line are needed): no model written", o->reference, seen, d->nref,
                  dltcal_strerror(f->status));
    return f->status == DLTCAL_OK ? CLI_OK : CLI_PARTIAL;
}

/* The frame of the file given (d->frame_tracks), applied to the rig. */
static int frame_of(const rig_options *o, rig_data *d, rig_frame *f)
{
    const dltcal_tracks *t = &d->frame_tracks;
    const size_t n = t->nsightings ? t->nsightings : 1;
    dltcal_point3 *X = malloc(n * sizeof *X);
    unsigned char *ok = malloc(n);
    int st = X && ok ? triangulate(d, t, X, ok) : (cli_error(RIG_SUB, "out of memory"), CLI_USAGE);
    f->what = o->axes ? "axes" : o->plane ? "plane" : o->gravity ? "gravity" : "reference";
    if (st == CLI_PARTIAL)
        cli_error(RIG_SUB, "--%s: no point of its tracks could be triangulated (2 cameras "
                  "must see each)", f->what);
    else if (st == CLI_OK)
        st = o->axes      ? axes(o, t, X, ok, f)
             : o->plane   ? plane(o, d, t, X, ok, f)
             : o->gravity ? gravity(o, t, X, ok, f)
                          : reference(o, d, t, X, ok, f);
    free(X);
    free(ok);
    if (st == CLI_OK && dltcal_rig_transform(&d->rig, (const double(*)[3])f->a.R, f->a.t,
                                             f->a.s) != DLTCAL_OK) {
        cli_error(RIG_SUB, "--%s: the frame found cannot be applied", f->what);
        st = CLI_PARTIAL;
    }
    return st;
}

static int by_id(const void *a, const void *b)
{
    const long x = *(const long *)a, y = *(const long *)b;
    return (x > y) - (x < y);
}

/* The surveyed points are there, each once (a point surveyed twice would
 * weigh twice, or hold two places). */
static int reference_once(const rig_options *o, const rig_data *d)
{
    if (d->nref == 0)
        return cli_error(RIG_SUB, "--reference %s: no surveyed points (# point X Y Z)",
                         o->reference), CLI_USAGE;
    long *id = malloc(d->nref * sizeof *id);
    if (!id)
        return cli_error(RIG_SUB, "out of memory"), CLI_USAGE;
    memcpy(id, d->ref_id, d->nref * sizeof *id);
    qsort(id, d->nref, sizeof *id, by_id);
    long twice = 0;
    int dup = 0;
    for (size_t i = 1; i < d->nref && !dup; i++)
        if (id[i] == id[i - 1])
            dup = 1, twice = id[i];
    free(id);
    if (dup)
        return cli_error(RIG_SUB, "--reference %s: point %ld is surveyed twice", o->reference,
                         twice), CLI_USAGE;
    return CLI_OK;
}

/* --reference XYZ: '# point X Y Z'. */
static int read_reference(const rig_options *o, rig_data *d)
{
    static const char *const need[4] = {"point", "X", "Y", "Z"};
    dltcal_error err = {0};
    dltcal_vnlog *v;
    int col[4], st = DLTCAL_OK;
    for (int k = 0; k < 4 && st == DLTCAL_OK; k++)
        col[k] = -1;
    if (dltcal_vnlog_open(o->reference, &v, &err) != DLTCAL_OK)
        return cli_fail(RIG_SUB, &err);
    for (int k = 0; k < 4; k++)
        if ((col[k] = dltcal_vnlog_column(v, need[k])) < 0) {
            cli_error(RIG_SUB, "%s: no column '%s' (surveyed points: # point X Y Z)",
                      o->reference, need[k]);
            dltcal_vnlog_close(v);
            return CLI_USAGE;
        }
    size_t cap = 0;
    while (st == DLTCAL_OK && (st = dltcal_vnlog_next(v, &err)) == 1) {
        double x[4];
        st = DLTCAL_OK;
        for (int k = 0; k < 4 && st == DLTCAL_OK; k++)
            st = dltcal_vnlog_number(v, col[k], &x[k], &err);
        if (st == DLTCAL_OK && d->nref == cap) {
            cap = cap ? 2 * cap : 16;
            dltcal_point3 *r = realloc(d->ref, cap * sizeof *r);
            long *id = r ? realloc(d->ref_id, cap * sizeof *id) : NULL;
            d->ref = r ? r : d->ref;
            d->ref_id = id ? id : d->ref_id;
            st = r && id ? DLTCAL_OK : DLTCAL_ENOMEM;
        }
        if (st == DLTCAL_OK && !(x[0] == floor(x[0]) && fabs(x[0]) <= 2147483647.0)) {
            cli_error(RIG_SUB, "%s:%ld: point %.17g: a point's number is a whole number "
                      "(of at most 10 digits)", o->reference, dltcal_vnlog_line(v), x[0]);
            st = 1;
        } else if (st == DLTCAL_OK) {
            d->ref_id[d->nref] = (long)x[0];
            d->ref[d->nref].x = x[1], d->ref[d->nref].y = x[2], d->ref[d->nref].z = x[3];
            d->nref++;
        }
    }
    dltcal_vnlog_close(v);
    if (st == DLTCAL_ENOMEM)
        return cli_error(RIG_SUB, "out of memory"), CLI_USAGE;
    if (st == 1)
        return CLI_USAGE;
    if (st != 0)
        return cli_fail(RIG_SUB, &err);
    return reference_once(o, d);
}

int rig_align_ready(const rig_options *o, rig_data *d)
{
    const char *path = o->axes ? o->axes : o->plane ? o->plane
                       : o->gravity ? o->gravity : o->reference_tracks;
    const char *what = o->axes ? "--axes" : o->plane ? "--plane"
                       : o->gravity ? "--gravity" : "--reference-tracks";
    if (!path)
        return CLI_OK;
    if (o->reference && read_reference(o, d) != CLI_OK)
        return CLI_USAGE;
    return rig_tracks_read(o, d, path, what, &d->frame_tracks);
}

int rig_align(const rig_options *o, rig_data *d, rig_frame *f)
{
    memset(f, 0, sizeof *f);
    if (d->boards)
        return o->world == RIG_WORLD_BOARD ? board_frame(d) : CLI_OK;
    int st = o->wand_free ? wand_scale(d) : CLI_OK;
    if (st == CLI_OK && (o->axes || o->plane || o->gravity || o->reference))
        st = frame_of(o, d, f);
    if (st == CLI_OK)
        st = wand_stats(d, &f->wand);
    f->have_wand = st == CLI_OK;
    return st;
}
