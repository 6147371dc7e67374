/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* tracks.c: points tracked over frames by several cameras (vnlog
 * `# frame point camera u v`, or DLTdv's and Argus's xypts.csv), kept as
 * a sparse list of observations grouped by frame and point. */
#define _DEFAULT_SOURCE /* madvise */
#include <ctype.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "records/records.h"

#define MAX_CAMS 65535u

/* Ask for huge pages under the bytes at p (malloc'ed): a big array is then
 * touched at the cost of a page fault per 2 MiB, not per 4 KiB, which on
 * some virtual machines is most of a parse's time. Only a hint. */
static void huge_pages(void *p, size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t huge = (uintptr_t)2 << 20;
    const uintptr_t a = ((uintptr_t)p + huge - 1) & ~(huge - 1);
    const uintptr_t b = ((uintptr_t)p + bytes) & ~(huge - 1);
    if (p && b > a)
        (void)madvise((void *)a, b - a, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

void *dltcal__tracks_alloc(size_t n, size_t elem)
{
    if (n > (size_t)-1 / elem / 2)
        return NULL;
    void *p = malloc((n ? n : 1) * elem);
    huge_pages(p, n * elem);
    return p;
}

/* ---------------------------------------------------------------------------
 * The entries, sorted and grouped into the tracks.
 */

static int entry_cmp(const dltcal__track_entry *a, const dltcal__track_entry *b)
{
    if (a->frame != b->frame)
        return a->frame < b->frame ? -1 : 1;
    if (a->point != b->point)
        return a->point < b->point ? -1 : 1;
    if (a->cam != b->cam)
        return a->cam < b->cam ? -1 : 1;
    return (a->line > b->line) - (a->line < b->line);
}

static int entry_qsort(const void *a, const void *b) { return entry_cmp(a, b); }

static int cmp_long(const void *a, const void *b)
{
    const long x = *(const long *)a, y = *(const long *)b;
    return (x > y) - (x < y);
}

/* The first index of v[0..n) (sorted) whose value is >= x. */
static size_t lower_bound(const long *v, size_t n, long x)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (v[mid] < x)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* The sorted distinct points of e[n] into v, as they come: a point seen
 * before or greater than all is cheap (a few points over and over); an
 * insertion elsewhere moves the values after it. Returns their number,
 * or 0 when the moves exceed n (then sort instead). */
static size_t points_in_order(const dltcal__track_entry *e, size_t n, long *v)
{
    size_t k = 0, moved = 0;
    for (size_t i = 0; i < n; i++) {
        const long x = e[i].point;
        if (k && v[k - 1] == x)
            continue;
        if (k == 0 || x > v[k - 1]) {
            v[k++] = x;
            continue;
        }
        const size_t at = lower_bound(v, k, x);
        if (v[at] == x)
            continue;
        if ((moved += k - at) > n)
            return 0;
        memmove(v + at + 1, v + at, (k - at) * sizeof *v);
        v[at] = x;
        k++;
    }
    return k;
}

/* The sorted distinct points of e[n] into t->point. */
static int distinct_points(const dltcal__track_entry *e, size_t n, dltcal_tracks *t)
{
    long *v = malloc((n ? n : 1) * sizeof *v);
    if (!v)
        return DLTCAL_ENOMEM;
    size_t k = points_in_order(e, n, v);
    if (k == 0 && n) {
        for (size_t i = 0; i < n; i++)
            v[i] = e[i].point;
        qsort(v, n, sizeof *v, cmp_long);
        for (size_t i = 0; i < n; i++)
            if (k == 0 || v[k - 1] != v[i])
                v[k++] = v[i];
    }
    t->point = v;
    t->npoints = k;
    return DLTCAL_OK;
}

/* The index of x in v[0..n) (sorted, x among them); hint: the last
 * answer, tried first, and the one after it. */
static size_t index_of(const long *v, size_t n, long x, size_t hint)
{
    if (hint < n && v[hint] == x)
        return hint;
    if (hint + 1 < n && v[hint + 1] == x)
        return hint + 1;
    return lower_bound(v, n, x);
}

/* How many distinct frames, sightings and seen entries e[n] (sorted)
 * holds; DLTCAL_EPARSE at an observation given twice. */
static int count(const dltcal__track_entry *e, size_t n, size_t *frames,
                 size_t *sightings, size_t *seen, const char *name, dltcal_error *err)
{
    *frames = *sightings = *seen = 0;
    for (size_t i = 0, last = (size_t)-1; i < n; i++) {
        const int new_frame = i == 0 || e[i].frame != e[i - 1].frame;
        *frames += new_frame;
        if (!e[i].seen)
            continue;
        if (last != (size_t)-1 && e[last].frame == e[i].frame &&
            e[last].point == e[i].point && e[last].cam == e[i].cam)
            return dltcal__fail(err, DLTCAL_EPARSE, name, e[i].line,
                                "frame %ld point %ld camera %u seen twice (line %ld too)",
                                e[i].frame, e[i].point, e[i].cam + 1, e[last].line);
        *sightings += last == (size_t)-1 || e[last].frame != e[i].frame ||
                      e[last].point != e[i].point;
        (*seen)++;
        last = i;
    }
    return DLTCAL_OK;
}

/* The arrays of t for f frames, s sightings and o observations. */
static int allocate(dltcal_tracks *t, size_t f, size_t s, size_t o)
{
    t->frame = dltcal__tracks_alloc(f, sizeof *t->frame);
    t->frame_first = dltcal__tracks_alloc(f + 1, sizeof *t->frame_first);
    t->sighting = dltcal__tracks_alloc(s, sizeof *t->sighting);
    t->obs = dltcal__tracks_alloc(o, sizeof *t->obs);
    return t->frame && t->frame_first && t->sighting && t->obs ? DLTCAL_OK : DLTCAL_ENOMEM;
}

/* Fill t's frames, sightings and observations from e[n] (sorted). */
static void fill(const dltcal__track_entry *e, size_t n, dltcal_tracks *t)
{
    size_t f = 0, p = 0;
    for (size_t i = 0; i < n; i++) {
        if (i == 0 || e[i].frame != e[i - 1].frame) {
            t->frame[t->nframes] = e[i].frame;
            t->frame_first[t->nframes++] = t->nsightings;
            f = t->nframes - 1;
        }
        if (!e[i].seen)
            continue;
        dltcal_sighting *s = t->nsightings ? &t->sighting[t->nsightings - 1] : NULL;
        if (!s || s->frame != f || t->point[s->point] != e[i].point) {
            p = index_of(t->point, t->npoints, e[i].point, p);
            s = &t->sighting[t->nsightings++];
            *s = (dltcal_sighting){f, p, t->nobs, 0};
        }
        t->obs[t->nobs++] = (dltcal_track_obs){e[i].cam, e[i].q};
        s->n++;
    }
    t->frame_first[t->nframes] = t->nsightings;
}

int dltcal__tracks_build(dltcal__track_entry *e, size_t n, size_t ncams,
                         const char *name, dltcal_tracks *t, dltcal_error *err)
{
    size_t i = 1;
    while (i < n && entry_cmp(&e[i - 1], &e[i]) <= 0)
        i++;
    if (i < n)
        qsort(e, n, sizeof *e, entry_qsort);
    size_t frames, sightings, seen;
    int st = count(e, n, &frames, &sightings, &seen, name, err);
    if (st == DLTCAL_OK && seen == 0)
        st = dltcal__fail(err, DLTCAL_EPARSE, name, 0, "no observations");
    if (st != DLTCAL_OK)
        return st;
    t->ncams = ncams;
    if (distinct_points(e, n, t) != DLTCAL_OK || allocate(t, frames, sightings, seen) != DLTCAL_OK)
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    fill(e, n, t);
    return DLTCAL_OK;
}

/* ---------------------------------------------------------------------------
 * vnlog: # frame point camera u v
 */

/* A whole number in a vnlog field (NULL: '-'). */
static int integer(const char *s, long *x)
{
    char *end;
    if (!s)
        return 0;
    errno = 0;
    *x = strtol(s, &end, 10);
    return end != s && *end == 0 && errno == 0;
}

/* One vnlog row into *e (seen 0 when u or v is '-'). Returns DLTCAL_OK
 * or DLTCAL_EPARSE. */
static int vnlog_row(dltcal_vnlog *v, const int col[5], size_t ncams,
                     dltcal__track_entry *e, const char *name, dltcal_error *err)
{
    static const char *const what[3] = {"frame", "point", "camera"};
    long k[3];
    const long line = dltcal_vnlog_line(v);
    for (int c = 0; c < 3; c++)
        if (!integer(dltcal_vnlog_field(v, col[c]), &k[c]))
            return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                                dltcal_vnlog_field(v, col[c])
                                    ? "%s must be a whole number"
                                    : "%s is '-': only u and v may be unseen",
                                what[c]);
    if (k[2] < 1 || (unsigned long)k[2] > ncams)
        return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                            "camera %ld: the cameras are 1 to %zu", k[2], ncams);
    *e = (dltcal__track_entry){k[0], k[1], (unsigned)(k[2] - 1), 0, line, {0, 0}};
    if (!dltcal_vnlog_field(v, col[3]) || !dltcal_vnlog_field(v, col[4]))
        return DLTCAL_OK;
    int st = dltcal_vnlog_number(v, col[3], &e->q.u, err);
    if (st == DLTCAL_OK)
        st = dltcal_vnlog_number(v, col[4], &e->q.v, err);
    e->seen = st == DLTCAL_OK;
    return st;
}

/* The number of lines of text[len]: room for every row at once. */
static size_t lines_of(const char *text, size_t len)
{
    size_t lines = 1;
    for (const char *c = text; (c = memchr(c, '\n', (size_t)(text + len - c))); c++)
        lines++;
    return lines;
}

static int read_vnlog(const char *text, size_t len, const char *name, size_t ncams,
                      dltcal_tracks *t, dltcal_error *err)
{
    static const char *const names[5] = {"frame", "point", "camera", "u", "v"};
    dltcal_vnlog *v = NULL;
    int st = dltcal_vnlog_open_text(text, len, name, &v, err), col[5];
    for (int k = 0; st == DLTCAL_OK && k < 5; k++)
        if ((col[k] = dltcal_vnlog_column(v, names[k])) < 0)
            st = dltcal__fail(err, DLTCAL_EPARSE, name, dltcal_vnlog_line(v),
                              "no column '%s' (tracks: # frame point camera u v)",
                              names[k]);
    const size_t cap = lines_of(text, len);
    dltcal__track_entry *e = st == DLTCAL_OK ? dltcal__tracks_alloc(cap, sizeof *e) : NULL;
    if (st == DLTCAL_OK && !e)
        st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    size_t n = 0;
    while (st == DLTCAL_OK && (st = dltcal_vnlog_next(v, err)) == 1)
        st = n < cap ? vnlog_row(v, col, ncams, &e[n++], name, err) : DLTCAL_EPARSE;
    if (st == DLTCAL_OK)
        st = dltcal__tracks_build(e, n, ncams, name, t, err);
    free(e);
    dltcal_vnlog_close(v);
    return st;
}

/* ---------------------------------------------------------------------------
 * xypts.csv: a header pt1_cam1_X,pt1_cam1_Y,..., a row per frame
 */

/* A column of the header: its point's number, camera (0-based),
 * coordinate (0: x, 1: y) and place. */
typedef struct {
    long point;
    size_t cam, col;
    int coord;
} xycol;

static int xycol_cmp(const void *pa, const void *pb)
{
    const xycol *a = pa, *b = pb;
    if (a->point != b->point)
        return a->point < b->point ? -1 : 1;
    if (a->cam != b->cam)
        return a->cam < b->cam ? -1 : 1;
    if (a->coord != b->coord)
        return a->coord - b->coord;
    return (a->col > b->col) - (a->col < b->col);
}

/* The number at the end of s[0..len) into *x; 1 if there is one. */
static int trailing_number(const char *s, size_t len, long *x)
{
    size_t d = len;
    while (d > 0 && isdigit((unsigned char)s[d - 1]))
        d--;
    if (d == len || len - d > 9)
        return 0;
    *x = 0;
    for (size_t i = d; i < len; i++)
        *x = *x * 10 + (s[i] - '0');
    return 1;
}

/* A column name of xypts.csv: "pt3_cam2_X" (DLTdv) or "Track 3_cam_2_x"
 * (Argus), the field f[0..len) without its quotes. Returns NULL and fills
 * *c, or what is wrong with it. */
static const char *column_name(const char *s, size_t len, xycol *c)
{
    if (len < 8 || s[len - 2] != '_' || !strchr("xXyY", s[len - 1]))
        return "is not ptN_camC_X or ptN_camC_Y";
    c->coord = s[len - 1] == 'y' || s[len - 1] == 'Y';
    long cam;
    size_t e = len - 2, d = e;
    while (d > 0 && isdigit((unsigned char)s[d - 1]))
        d--;
    if (!trailing_number(s, e, &cam))
        return "is not ptN_camC_X or ptN_camC_Y";
    if (d >= 1 && s[d - 1] == '_')
        d--; /* Argus: _cam_2 */
    if (d < 4 || strncmp(s + d - 4, "_cam", 4) != 0 || cam < 1)
        return "is not ptN_camC_X or ptN_camC_Y";
    if (!trailing_number(s, d - 4, &c->point))
        return "names no point number (ptN_camC_X: N, 1, 2, ...)";
    c->cam = (size_t)cam - 1;
    return NULL;
}

static int xypts_missing(const char *name, long point, size_t at, dltcal_error *err)
{
    return dltcal__fail(err, DLTCAL_EPARSE, name, 1,
                        "point %ld has no %c column for camera %zu (each point needs "
                        "ptN_camC_X and ptN_camC_Y for every camera)",
                        point, "XY"[at % 2], at / 2 + 1);
}

/* cols[n] (sorted) holds, for each point, the X and Y of every camera
 * exactly once: cam 1 X, cam 1 Y, ..., cam ncams Y. */
static int xypts_complete(const xycol *cols, size_t n, size_t ncams, const char *name,
                          dltcal_error *err)
{
    size_t first = 0;
    for (size_t i = 0; i < n; i++) {
        const xycol *c = &cols[i];
        if (c->point != cols[first].point) {
            if (i - first != 2 * ncams)
                return xypts_missing(name, cols[first].point, i - first, err);
            first = i;
        }
        const size_t at = i - first;
        if (at && c[-1].cam == c->cam && c[-1].coord == c->coord)
            return dltcal__fail(err, DLTCAL_EPARSE, name, 1,
                                "columns %zu and %zu are both point %ld camera %zu's %c",
                                c[-1].col + 1, c->col + 1, c->point, c->cam + 1,
                                "XY"[c->coord]);
        if (c->cam * 2 + (size_t)c->coord != at)
            return xypts_missing(name, c->point, at, err);
    }
    return n - first == 2 * ncams ? DLTCAL_OK
                                  : xypts_missing(name, cols[first].point, n - first, err);
}

/* Each column of the header row [p, eol) into *cols (malloc'ed, by
 * point, camera and coordinate), checked: every point has X and Y of
 * every camera, once each. */
static int xypts_header(const char *p, const char *eol, size_t ncams, xycol **cols,
                        size_t *ncols, const char *name, dltcal_error *err)
{
    size_t cap = 0, n = 0;
    *cols = NULL;
    int st = DLTCAL_OK;
    if (dltcal__csv_open_quote(p, eol))
        return dltcal__fail(err, DLTCAL_EPARSE, name, 1,
                            "a quoted field does not close on its line");
    for (const char *s = p; s <= eol && st == DLTCAL_OK; n++) {
        const char *f, *fe;
        s = dltcal__csv_field(s, eol, &f, &fe);
        const char *why = NULL;
        if (dltcal__reserve((void **)cols, &cap, n + 1, sizeof **cols))
            st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
        else if ((why = column_name(f, (size_t)(fe - f), &(*cols)[n])) != NULL)
            st = dltcal__fail(err, DLTCAL_EPARSE, name, 1, "column %zu '%.*s' %s", n + 1,
                              (int)(fe - f < 40 ? fe - f : 40), f, why);
        else if ((*cols)[n].cam >= ncams)
            st = dltcal__fail(err, DLTCAL_EPARSE, name, 1,
                              "column %zu names camera %zu, but there are %zu cameras",
                              n + 1, (*cols)[n].cam + 1, ncams);
        else
            (*cols)[n].col = n;
    }
    *ncols = n;
    if (st != DLTCAL_OK)
        return st;
    qsort(*cols, n, sizeof **cols, xycol_cmp);
    return xypts_complete(*cols, n, ncams, name, err);
}

/* One field of a data row: a number, or empty / NaN for unseen (*x NaN).
 * Returns 1, or 0 when it is neither. */
static int xy_field(const char *f, const char *end, double *x)
{
    while (f < end && *f == ' ')
        f++;
    while (end > f && (end[-1] == ' ' || end[-1] == '\r'))
        end--;
    if (f == end) {
        *x = dltcal__strtod("nan", NULL);
        return 1;
    }
    char buf[64], *stop;
    if ((size_t)(end - f) >= sizeof buf)
        return 0;
    memcpy(buf, f, (size_t)(end - f));
    buf[end - f] = 0;
    *x = dltcal__number(buf, &stop, NULL);
    return *stop == 0 && (*x - *x == 0 || *x != *x);
}

/* The state of the reading of the data rows. */
typedef struct {
    const xycol *cols; /* the header's, by point, camera, coordinate */
    size_t ncols, npoints, ncams;
    size_t *slot;      /* [ncols]: a column's place in row, by position */
    double *row;       /* [ncols]: the row's values, by point, camera, X/Y */
    dltcal__track_entry *e;
    size_t n, cap;
} xyrows;

/* Row `frame` (line line, [p, eol)) into the entries. */
static int xy_row(xyrows *r, const char *p, const char *eol, long frame, long line,
                  const char *name, dltcal_error *err)
{
    size_t k = 0;
    for (const char *s = p; s <= eol; k++) {
        const char *f, *fe;
        s = dltcal__csv_field(s, eol, &f, &fe);
        if (k < r->ncols && !xy_field(f, fe, &r->row[r->slot[k]]))
            return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                                "field %zu is not a number, NaN or empty", k + 1);
    }
    if (k != r->ncols)
        return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                            "%zu fields, but the header has %zu", k, r->ncols);
    if (dltcal__reserve((void **)&r->e, &r->cap, r->n + r->ncols / 2 + r->npoints + 1,
                        sizeof *r->e))
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    /* the frame and, in the first row, every point named: seen or not */
    r->e[r->n++] = (dltcal__track_entry){frame, r->cols[0].point, 0, 0, line, {0, 0}};
    for (size_t i = 0; i < r->ncols; i += 2) {
        const xycol *c = &r->cols[i];
        const double u = r->row[i], v = r->row[i + 1];
        const int seen = u == u && v == v; /* NaN in either marks it unseen */
        if (seen || (frame == 1 && c->cam == 0))
            r->e[r->n++] = (dltcal__track_entry){frame, c->point, (unsigned)c->cam, seen,
                                                 line, {u, v}};
    }
    return DLTCAL_OK;
}

/* The data rows: frame 1, 2, ... (the row's place). A blank line ends
 * them; only blank lines may follow. */
static int xypts_rows(xyrows *r, const char *p, const char *end, const char *name,
                      dltcal_error *err)
{
    long line = 2, frame = 0, blank = 0;
    int st = DLTCAL_OK;
    for (; p < end && st == DLTCAL_OK; line++) {
        const char *eol = memchr(p, '\n', (size_t)(end - p));
        eol = eol ? eol : end;
        const char *q = p;
        while (q < eol && (*q == ' ' || *q == '\r' || *q == '\t'))
            q++;
        if (q == eol)
            blank = blank ? blank : line;
        else if (blank)
            st = dltcal__fail(err, DLTCAL_EPARSE, name, line,
                              "a row after the blank line %ld: each row is a frame "
                              "(write NaN for an unseen frame, not a blank line)",
                              blank);
        else
            st = xy_row(r, p, eol, ++frame, line, name, err);
        p = eol + 1;
    }
    if (st == DLTCAL_OK && frame == 0)
        st = dltcal__fail(err, DLTCAL_EPARSE, name, 1, "a header and no frames");
    return st;
}

static int read_xypts(const char *text, size_t len, const char *name, size_t ncams,
                      dltcal_tracks *t, dltcal_error *err)
{
    const char *end = text + len, *eol = memchr(text, '\n', len);
    eol = eol ? eol : end;
    xyrows r = {0};
    xycol *cols;
    int st = xypts_header(text, eol, ncams, &cols, &r.ncols, name, err);
    r.cols = cols;
    r.ncams = ncams;
    r.npoints = st == DLTCAL_OK ? r.ncols / 2 / ncams : 0;
    if (st == DLTCAL_OK && (!(r.slot = malloc(r.ncols * sizeof *r.slot)) ||
                            !(r.row = malloc(r.ncols * sizeof *r.row))))
        st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    for (size_t i = 0; st == DLTCAL_OK && i < r.ncols; i++)
        r.slot[cols[i].col] = i;
    if (st == DLTCAL_OK)
        st = xypts_rows(&r, eol < end ? eol + 1 : end, end, name, err);
    if (st == DLTCAL_OK)
        st = dltcal__tracks_build(r.e, r.n, ncams, name, t, err);
    free(r.e);
    free(r.slot);
    free(r.row);
    free(cols);
    return st;
}

/* ---------------------------------------------------------------------------
 * The API
 */

void dltcal_tracks_free(dltcal_tracks *t)
{
    if (!t)
        return;
    free(t->frame);
    free(t->frame_first);
    free(t->point);
    for (size_t i = 0; t->point_name && i < t->npoints; i++)
        free(t->point_name[i]);
    free(t->point_name);
    free(t->sighting);
    free(t->obs);
    memset(t, 0, sizeof *t);
}

int dltcal_tracks_parse(const char *text, size_t len, const char *name, size_t ncams,
                        dltcal_tracks *t, dltcal_error *err)
{
    if (t)
        memset(t, 0, sizeof *t);
    if (!t || !text || !name || ncams == 0 || ncams > MAX_CAMS)
        return dltcal__fail(err, DLTCAL_EINVAL, name ? name : "tracks", 0,
                            ncams > MAX_CAMS ? "more than %u cameras" : "invalid argument",
                            MAX_CAMS);
    if (dltcal__no_nul(text, len, name, err) != DLTCAL_OK)
        return DLTCAL_EPARSE;
    size_t i = 0;
    while (i < len && isspace((unsigned char)text[i]))
        i++;
    const int xy = !(i < len && text[i] == '#');
    if (len - i >= 7 && memcmp(text + i, "scorer,", 7) == 0)
        return dltcal__fail(err, DLTCAL_EPARSE, name, 1,
                            "DeepLabCut's CSV holds one camera's tracks: give every "
                            "camera's file (dltcal_deeplabcut_read())");
    int st = xy ? read_xypts(text, len, name, ncams, t, err)
                : read_vnlog(text, len, name, ncams, t, err);
    if (st != DLTCAL_OK)
        dltcal_tracks_free(t);
    else
        t->format = xy ? DLTCAL_TRACKS_XYPTS : DLTCAL_TRACKS_VNLOG;
    return st;
}

/* What dltcal_tracks_read() reads into, for dltcal__read_parse(). */
typedef struct {
    dltcal_tracks *t;
    size_t ncams;
} tracks_out;

static int parse_tracks(void *out, const char *text, size_t len, const char *name,
                        dltcal_error *err)
{
    const tracks_out *o = out;
    return dltcal_tracks_parse(text, len, name, o->ncams, o->t, err);
}

int dltcal_tracks_read(const char *path, size_t ncams, dltcal_tracks *t,
                       dltcal_error *err)
{
    tracks_out o = {t, ncams};
    if (t)
        memset(t, 0, sizeof *t);
    if (!path || !t)
        return dltcal__fail(err, DLTCAL_EINVAL, "tracks", 0, "invalid argument");
    return dltcal__read_parse(path, DLTCAL__INPUT_TRACKS, parse_tracks, &o, err);
}

size_t dltcal_tracks_find(const dltcal_tracks *t, size_t frame, size_t point)
{
    if (!t || frame >= t->nframes)
        return t ? t->nsightings : 0;
    size_t lo = t->frame_first[frame], hi = t->frame_first[frame + 1];
    const size_t end = hi;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (t->sighting[mid].point < point)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < end && t->sighting[lo].point == point ? lo : t->nsightings;
}
