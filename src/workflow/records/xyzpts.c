/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* xyzpts.c: what triangulation makes of tracks: DLTdv's xyzpts.csv and
 * xyzres.csv (a row per frame, as DLTdv reads them), and the wand's
 * measured length. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "records/records.h"

/* x at 17 digits (NaN as DLTdv writes it), after a comma unless first. */
static void put_number(dltcal__bytes *b, double x, int first)
{
    char buf[40];
    const int n = x == x ? snprintf(buf, sizeof buf, "%s%.17g", first ? "" : ",", x)
                         : snprintf(buf, sizeof buf, "%sNaN", first ? "" : ",");
    dltcal__put(b, buf, (size_t)n);
}

/* The first row DLTdv reads as frame 1: frame min(1, the first). */
static long first_row(const dltcal_tracks *t) { return t->frame[0] < 1 ? t->frame[0] : 1; }

/* The rows x points of the table, or 0 when it would overflow. */
static size_t cells(const dltcal_tracks *t)
{
    const unsigned long long rows = (unsigned long long)t->frame[t->nframes - 1] -
                                    (unsigned long long)first_row(t) + 1;
    if (rows == 0 || rows > (size_t)-1 / (t->npoints ? t->npoints : 1))
        return 0;
    return (size_t)rows * t->npoints;
}

/* One row: frame f's sightings (from *s on, updated) into the points'
 * places; NaN elsewhere. per: 3 (X Y Z) or 1 (the residual). */
static void put_row(dltcal__bytes *b, const dltcal_tracks *t, long frame, size_t *fi,
                    const dltcal_point3 *X, const dltcal_triangulation *res, int per)
{
    size_t s = t->nsightings, end = s;
    if (*fi < t->nframes && t->frame[*fi] == frame) {
        s = t->frame_first[*fi];
        end = t->frame_first[*fi + 1];
        ++*fi;
    }
    for (size_t p = 0; p < t->npoints; p++) {
        const int here = s < end && t->sighting[s].point == p;
        const int ok = here && res[s].status == DLTCAL_OK;
        const double v[3] = {ok ? X[s].x : NAN, ok ? X[s].y : NAN, ok ? X[s].z : NAN};
        for (int k = 0; k < per; k++)
            put_number(b, per == 1 ? (ok ? res[s].dltdv_res_px : NAN) : v[k],
                       p == 0 && k == 0);
        s += here;
    }
    dltcal__put(b, "\n", 1);
}

/* xyzpts.csv (per 3) or xyzres.csv (per 1) as DLTdv writes them: a
 * header row, one row per frame from first_row(), NaN for what could not
 * be triangulated. */
static int table(dltcal__bytes *b, const dltcal_tracks *t, const dltcal_point3 *X,
                 const dltcal_triangulation *res, int per)
{
    static const char *const axis[3] = {"X", "Y", "Z"};
    for (size_t p = 0; p < t->npoints; p++)
        for (int k = 0; k < per; k++) {
            char name[64];
            const int n = snprintf(name, sizeof name, "%spt%ld_%s", p + (size_t)k ? "," : "",
                                   t->point[p], per == 1 ? "dltres" : axis[k]);
            dltcal__put(b, name, (size_t)n);
        }
    dltcal__put(b, "\n", 1);
    size_t fi = 0;
    for (long f = first_row(t); !b->failed; f++) {
        put_row(b, t, f, &fi, X, res, per);
        if (f == t->frame[t->nframes - 1])
            break;
    }
    return b->failed ? DLTCAL_ENOMEM : DLTCAL_OK;
}

static int check(const dltcal_tracks *t, const dltcal_point3 *X,
                 const dltcal_triangulation *res, dltcal_error *err)
{
    if (!t || !X || !res || !t->nframes || !t->frame || !t->frame_first ||
        (t->nsightings && !t->sighting))
        return dltcal__fail(err, DLTCAL_EINVAL, "xyzpts", 0, "invalid argument");
    for (size_t s = 0; s < t->nsightings; s++)
        if (t->sighting[s].point >= t->npoints || t->sighting[s].frame >= t->nframes)
            return dltcal__fail(err, DLTCAL_EINVAL, "xyzpts", 0,
                                "sighting %zu: a frame or point out of range", s);
    const size_t n = cells(t), most = 64 * t->nsightings;
    if (n == 0 || n > (most > DLTCAL_MAX_XYZPTS_CELLS ? most : DLTCAL_MAX_XYZPTS_CELLS))
        return dltcal__fail(err, DLTCAL_EINVAL, "xyzpts", 0,
                            "frames %ld to %ld x %zu points is a table of %s cells for %zu "
                            "sightings: DLTdv's xyzpts.csv holds a row per frame and a "
                            "column per point, and this one would be mostly empty "
                            "(the vnlog on standard output holds the same points)",
                            first_row(t), t->frame[t->nframes - 1], t->npoints,
                            n ? "too many" : "more than size_t", t->nsightings);
    return DLTCAL_OK;
}

/* Both tables into b (on failure b is given up). */
static int stage(dltcal_file_batch *b, const char *xyzpts, const char *xyzres,
                 const dltcal_tracks *t, const dltcal_point3 *X,
                 const dltcal_triangulation *res, dltcal_error *err)
{
    if (!b || (!xyzpts && !xyzres))
        return dltcal__fail(err, DLTCAL_EINVAL, "xyzpts", 0, "invalid argument");
    int st = check(t, X, res, err);
    const char *path[2] = {xyzpts, xyzres};
    for (int k = 0; k < 2 && st == DLTCAL_OK; k++) {
        dltcal__bytes bytes = {0};
        if (!path[k])
            continue;
        st = table(&bytes, t, X, res, k ? 1 : 3);
        st = st != DLTCAL_OK ? dltcal__fail(err, st, path[k], 0, "out of memory")
                             : dltcal_file_batch_add(b, path[k], bytes.p, bytes.n, err);
        free(bytes.p);
    }
    if (st != DLTCAL_OK)
        dltcal_file_batch_abort(b);
    return st;
}

/* The writers in the C locale, whatever the caller's (see io.h). */
int dltcal_xyzpts_write_batch(dltcal_file_batch *b, const char *xyzpts, const char *xyzres,
                              const dltcal_tracks *t, const dltcal_point3 *X,
                              const dltcal_triangulation *res, dltcal_error *err)
{
    void *saved = dltcal__locale_c();
    const int st = stage(b, xyzpts, xyzres, t, X, res, err);
    dltcal__locale_restore(saved);
    return st;
}

int dltcal_xyzpts_write(const char *xyzpts, const char *xyzres, const dltcal_tracks *t,
                        const dltcal_point3 *X, const dltcal_triangulation *res,
                        dltcal_error *err)
{
    dltcal_file_batch b = {0};
    const int st = dltcal_xyzpts_write_batch(&b, xyzpts, xyzres, t, X, res, err);
    return st == DLTCAL_OK ? dltcal_file_batch_commit(&b, err) : st;
}

int dltcal_wand_measure(const dltcal_tracks *t, const dltcal_point3 *X,
                        const dltcal_triangulation *res, size_t a, size_t b,
                        double length, dltcal_wand *w)
{
    if (!t || !X || !res || !w || a >= t->npoints || b >= t->npoints || a == b ||
        !(length > 0) || !isfinite(length))
        return DLTCAL_EINVAL;
    double sum = 0, sum2 = 0;
    size_t n = 0;
    for (size_t f = 0; f < t->nframes; f++) {
        const size_t i = dltcal_tracks_find(t, f, a), j = dltcal_tracks_find(t, f, b);
        if (i == t->nsightings || j == t->nsightings || res[i].status != DLTCAL_OK ||
            res[j].status != DLTCAL_OK)
            continue;
        const double dx = X[i].x - X[j].x, dy = X[i].y - X[j].y, dz = X[i].z - X[j].z;
        const double d = sqrt(dx * dx + dy * dy + dz * dz);
        sum += d;
        sum2 += d * d;
        n++;
    }
    memset(w, 0, sizeof *w);
    w->frames = n;
    w->length = length;
    if (n == 0)
        return DLTCAL_ETOOFEW;
    w->mean = sum / (double)n;
    w->sd = n > 1 ? sqrt(fmax(0, (sum2 - sum * sum / (double)n) / (double)(n - 1))) : 0;
    w->score_pct = 100 * w->sd / w->mean;
    w->scale = length / w->mean;
    return DLTCAL_OK;
}
