/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* tracks.c: points tracked over frames by several cameras (vnlog
 * `# frame point camera u v`, or DLTdv's and Argus's xypts.csv), and what
 * triangulation makes of them (xyzpts.csv, xyzres.csv, the wand score). */
#define _DEFAULT_SOURCE /* madvise */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "records/records.h"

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

/* One observation before the frames and points are indexed. */
typedef struct {
    long frame, point;
    size_t cam;
    dltcal_point2 q;
    long line;
} obs;

static double nan_value(void) { return dltcal__strtod("nan", NULL); }

static int cmp_long(const void *a, const void *b)
{
    const long x = *(const long *)a, y = *(const long *)b;
    return (x > y) - (x < y);
}

static long value_of(const obs *o, int which) { return which ? o->point : o->frame; }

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

/* The sorted distinct values into v, as they come: a value seen before or
 * greater than all is cheap (frames in order, a few points over and
 * over); an insertion elsewhere moves the values after it. Returns their
 * number, or 0 when the moves exceed n (then sort instead). */
static size_t distinct_in_order(const obs *o, size_t n, int which, long *v)
{
    size_t k = 0, moved = 0;
    for (size_t i = 0; i < n; i++) {
        const long x = value_of(&o[i], which);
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

/* The sorted distinct values of o[n]'s frames (which 0) or points (1)
 * into *out (malloc'ed), *m of them. */
static int distinct(const obs *o, size_t n, int which, long **out, size_t *m)
{
    long *v = malloc((n ? n : 1) * sizeof *v);
    if (!v)
        return DLTCAL_ENOMEM;
    size_t k = distinct_in_order(o, n, which, v);
    if (k == 0 && n) {
        for (size_t i = 0; i < n; i++)
            v[i] = value_of(&o[i], which);
        qsort(v, n, sizeof *v, cmp_long);
        for (size_t i = 0; i < n; i++)
            if (k == 0 || v[k - 1] != v[i])
                v[k++] = v[i];
    }
    *out = v;
    *m = k;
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

/* The frames x points x cameras table of the observations. */
static int tabulate(obs *o, size_t n, size_t ncams, dltcal_tracks *t, const char *name,
                    dltcal_error *err)
{
    if (distinct(o, n, 0, &t->frame, &t->nframes) != DLTCAL_OK ||
        distinct(o, n, 1, &t->point, &t->npoints) != DLTCAL_OK)
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    t->ncams = ncams;
    const size_t cells = t->nframes * t->npoints * ncams;
    if (t->npoints && cells / t->npoints / ncams != t->nframes)
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "too many frames x points");
    t->q = malloc((cells ? cells : 1) * sizeof *t->q);
    if (!t->q)
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    huge_pages(t->q, cells * sizeof *t->q);
    const double nan = nan_value();
    for (size_t i = 0; i < cells; i++)
        t->q[i].u = t->q[i].v = nan;
    size_t f = 0, p = 0;
    for (size_t i = 0; i < n; i++) {
        f = index_of(t->frame, t->nframes, o[i].frame, f);
        p = index_of(t->point, t->npoints, o[i].point, p);
        dltcal_point2 *cell = &t->q[(f * t->npoints + p) * ncams + o[i].cam];
        if (cell->u == cell->u)
            return dltcal__fail(err, DLTCAL_EPARSE, name, o[i].line,
                                "frame %ld point %ld camera %zu seen twice", o[i].frame,
                                o[i].point, o[i].cam + 1);
        *cell = o[i].q;
    }
    return DLTCAL_OK;
}

/* A whole number in a vnlog field. */
static int integer(const char *s, long *x)
{
    char *end;
    errno = 0;
    *x = strtol(s, &end, 10);
    return end != s && *end == 0 && errno == 0;
}

/* One vnlog row into *o. Returns 1 to keep it, 0 to skip it (u or v
 * empty), or a negative status. */
static int vnlog_row(dltcal_vnlog *v, const int col[5], size_t ncams, obs *o,
                     const char *name, dltcal_error *err)
{
    long cam;
    const long line = dltcal_vnlog_line(v);
    if (!integer(dltcal_vnlog_field(v, col[0]), &o->frame) ||
        !integer(dltcal_vnlog_field(v, col[1]), &o->point) ||
        !integer(dltcal_vnlog_field(v, col[2]), &cam))
        return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                            "frame, point and camera must be whole numbers");
    if (cam < 1 || (size_t)cam > ncams)
        return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                            "camera %ld: the cameras are 1 to %zu", cam, ncams);
    o->cam = (size_t)cam - 1;
    o->line = line;
    if (strcmp(dltcal_vnlog_field(v, col[3]), "-") == 0 ||
        strcmp(dltcal_vnlog_field(v, col[4]), "-") == 0)
        return 0;
    int st = dltcal_vnlog_number(v, col[3], &o->q.u, err);
    if (st == DLTCAL_OK)
        st = dltcal_vnlog_number(v, col[4], &o->q.v, err);
    if (st == DLTCAL_OK && !(o->q.u - o->q.u == 0 && o->q.v - o->q.v == 0))
        st = dltcal__fail(err, DLTCAL_EPARSE, name, line, "u and v must be finite");
    return st == DLTCAL_OK ? 1 : st;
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
    obs *o = NULL;
    size_t n = 0, cap = 0;
    /* room for every line at once, so that the hint of huge pages holds
     * for all of it (if that much cannot be had, it grows as it goes) */
    size_t lines = 1;
    for (const char *c = text; (c = memchr(c, '\n', (size_t)(text + len - c))); c++)
        lines++;
    if (st == DLTCAL_OK && (o = malloc(lines * sizeof *o)) != NULL) {
        cap = lines;
        huge_pages(o, cap * sizeof *o);
    }
    while (st == DLTCAL_OK && (st = dltcal_vnlog_next(v, err)) == 1) {
        if (dltcal__reserve((void **)&o, &cap, n + 1, sizeof *o) != 0) {
            st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
            break;
        }
        st = vnlog_row(v, col, ncams, &o[n], name, err);
        n += st == 1;
        st = st >= 0 ? DLTCAL_OK : st;
    }
    if (st == 0 && n == 0)
        st = dltcal__fail(err, DLTCAL_EPARSE, name, 0, "no observations");
    if (st == 0)
        st = tabulate(o, n, ncams, t, name, err);
    free(o);
    dltcal_vnlog_close(v);
    return st;
}

/* A column name of xypts.csv: "pt3_cam2_X" (DLTdv) or "Track 3_cam_2_x"
 * (Argus). *name, *namelen: the point's part; *cam 0-based; *coord 0 for
 * x, 1 for y. Returns 1 if it is one. */
static int column_name(const char *s, size_t len, const char **name, size_t *namelen,
                       size_t *cam, int *coord)
{
    while (len && (s[len - 1] == '"' || s[len - 1] == ' ' || s[len - 1] == '\r'))
        len--;
    while (len && (*s == '"' || *s == ' '))
        s++, len--;
    if (len < 8 || s[len - 2] != '_' || !strchr("xXyY", s[len - 1]))
        return 0;
    *coord = s[len - 1] == 'y' || s[len - 1] == 'Y';
    size_t e = len - 2, d = e;
    while (d > 0 && isdigit((unsigned char)s[d - 1]))
        d--;
    if (d == e || e - d > 6)
        return 0;
    *cam = (size_t)strtoul(s + d, NULL, 10);
    size_t c = d;
    if (c >= 1 && s[c - 1] == '_')
        c--; /* Argus: _cam_2 */
    if (c < 4 || strncmp(s + c - 4, "_cam", 4) != 0 || *cam < 1)
        return 0;
    *cam -= 1;
    *name = s;
    *namelen = c - 4;
    return *namelen > 0;
}

/* The header of xypts.csv: for each column, its point (in order of first
 * appearance), camera and coordinate. */
typedef struct {
    size_t point, cam;
    int coord;
} xycol;

static int xypts_header(const char *p, const char *eol, size_t ncams, xycol **cols,
                        size_t *ncols, size_t *npoints, const char *name,
                        dltcal_error *err)
{
    size_t cap = 0, n = 0, np = 0, ncap = 0;
    const char **names = NULL;
    size_t *lens = NULL, lcap = 0;
    *cols = NULL;
    int st = DLTCAL_OK;
    for (const char *f = p; f <= eol && st == DLTCAL_OK; n++) {
        const char *end = memchr(f, ',', (size_t)(eol - f));
        end = end ? end : eol;
        const char *pn = NULL;
        size_t pl = 0, cam = 0, k = 0;
        int coord = 0;
        if (!column_name(f, (size_t)(end - f), &pn, &pl, &cam, &coord))
            st = dltcal__fail(err, DLTCAL_EPARSE, name, 1,
                              "column %zu '%.*s' is not ptN_camC_X or ptN_camC_Y", n + 1,
                              (int)(end - f < 40 ? end - f : 40), f);
        else if (cam >= ncams)
            st = dltcal__fail(err, DLTCAL_EPARSE, name, 1,
                              "column %zu names camera %zu, but there are %zu cameras",
                              n + 1, cam + 1, ncams);
        for (k = 0; st == DLTCAL_OK && k < np; k++)
            if (lens[k] == pl && memcmp(names[k], pn, pl) == 0)
                break;
        if (st == DLTCAL_OK && k == np &&
            (dltcal__reserve((void **)&names, &ncap, np + 1, sizeof *names) ||
             dltcal__reserve((void **)&lens, &lcap, np + 1, sizeof *lens)))
            st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
        if (st == DLTCAL_OK && k == np)
            names[np] = pn, lens[np++] = pl;
        if (st == DLTCAL_OK && dltcal__reserve((void **)cols, &cap, n + 1, sizeof **cols))
            st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
        if (st == DLTCAL_OK)
            (*cols)[n] = (xycol){k, cam, coord};
        f = end + 1;
    }
    free(names);
    free(lens);
    *ncols = n;
    *npoints = np;
    return st;
}

/* One field of a data row: a number, or empty / NaN for unseen. */
static int xy_field(const char *f, const char *end, double *x)
{
    while (f < end && (*f == ' ' || *f == '"'))
        f++;
    while (end > f && (end[-1] == ' ' || end[-1] == '\r' || end[-1] == '"'))
        end--;
    if (f == end) {
        *x = nan_value();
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

/* The data rows: one frame each, numbered from 1. */
static int xypts_rows(const char *p, const char *end, const xycol *cols, size_t ncols,
                      dltcal_tracks *t, const char *name, dltcal_error *err)
{
    size_t cap = 0, fcap = 0, per = t->npoints * t->ncams;
    long line = 1;
    for (; p < end; line++) {
        const char *eol = memchr(p, '\n', (size_t)(end - p));
        eol = eol ? eol : end;
        if (eol == p || (eol == p + 1 && *p == '\r')) {
            p = eol + 1;
            continue;
        }
        size_t f = t->nframes;
        if (dltcal__reserve((void **)&t->q, &cap, (f + 1) * per, sizeof *t->q) ||
            dltcal__reserve((void **)&t->frame, &fcap, f + 1, sizeof *t->frame))
            return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
        t->frame[f] = (long)f + 1;
        dltcal_point2 *q = t->q + f * per;
        size_t k = 0;
        for (const char *s = p; s <= eol && k <= ncols; k++) {
            const char *e = memchr(s, ',', (size_t)(eol - s));
            e = e ? e : eol;
            double x;
            if (k < ncols && !xy_field(s, e, &x))
                return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                                    "field %zu is not a number, NaN or empty", k + 1);
            if (k < ncols)
                (cols[k].coord ? &q[cols[k].point * t->ncams + cols[k].cam].v
                               : &q[cols[k].point * t->ncams + cols[k].cam].u)[0] = x;
            s = e + 1;
        }
        if (k != ncols)
            return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                                "%zu fields, but the header has %zu", k, ncols);
        for (size_t i = 0; i < per; i++) /* NaN in either marks it unseen */
            if (q[i].u != q[i].u || q[i].v != q[i].v)
                q[i].u = q[i].v = nan_value();
        t->nframes++;
        p = eol + 1;
    }
    return DLTCAL_OK;
}

static int read_xypts(const char *text, size_t len, const char *name, size_t ncams,
                      dltcal_tracks *t, dltcal_error *err)
{
    const char *end = text + len, *eol = memchr(text, '\n', len);
    eol = eol ? eol : end;
    xycol *cols;
    size_t ncols;
    int st = xypts_header(text, eol, ncams, &cols, &ncols, &t->npoints, name, err);
    t->ncams = ncams;
    if (st == DLTCAL_OK && ncols != 2 * t->npoints * ncams)
        st = dltcal__fail(err, DLTCAL_EPARSE, name, 1,
                          "%zu columns: %zu points x %zu cameras need %zu (X and Y each)",
                          ncols, t->npoints, ncams, 2 * t->npoints * ncams);
    if (st == DLTCAL_OK && !(t->point = malloc(t->npoints * sizeof *t->point)))
        st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    for (size_t i = 0; st == DLTCAL_OK && i < t->npoints; i++)
        t->point[i] = (long)i + 1;
    if (st == DLTCAL_OK)
        st = xypts_rows(eol < end ? eol + 1 : end, end, cols, ncols, t, name, err);
    if (st == DLTCAL_OK && t->nframes == 0)
        st = dltcal__fail(err, DLTCAL_EPARSE, name, 1, "a header and no frames");
    free(cols);
    return st;
}

void dltcal_tracks_free(dltcal_tracks *t)
{
    if (!t)
        return;
    free(t->frame);
    free(t->point);
    free(t->q);
    memset(t, 0, sizeof *t);
}

int dltcal_tracks_parse(const char *text, size_t len, const char *name,
                        size_t ncams, dltcal_tracks *t, dltcal_error *err)
{
    if (!t || !text || !name || ncams == 0)
        return dltcal__fail(err, DLTCAL_EINVAL, name ? name : "tracks", 0,
                            "invalid argument");
    memset(t, 0, sizeof *t);
    if (dltcal__no_nul(text, len, name, err) != DLTCAL_OK)
        return DLTCAL_EPARSE;
    size_t i = 0;
    while (i < len && isspace((unsigned char)text[i]))
        i++;
    t->xypts = !(i < len && text[i] == '#');
    int st = t->xypts ? read_xypts(text, len, name, ncams, t, err)
                      : read_vnlog(text, len, name, ncams, t, err);
    if (st != DLTCAL_OK) {
        int xy = t->xypts;
        dltcal_tracks_free(t);
        t->xypts = xy;
    }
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
    if (!path)
        return dltcal__fail(err, DLTCAL_EINVAL, "tracks", 0, "invalid argument");
    return dltcal__read_parse(path, parse_tracks, &o, err);
}

/* Text that grows; a failed allocation is remembered and checked once. */
typedef struct {
    char *s;
    size_t n, cap;
    int failed;
} text_buf;

static void append(text_buf *b, const char *text)
{
    const size_t len = strlen(text);
    if (b->failed || dltcal__reserve((void **)&b->s, &b->cap, b->n + len + 1, 1)) {
        b->failed = 1;
        return;
    }
    memcpy(b->s + b->n, text, len + 1);
    b->n += len;
}

/* x at 17 digits (NaN as DLTdv writes it), after a comma unless first. */
static void append_number(text_buf *b, double x, int first)
{
    char buf[40];
    if (x == x)
        snprintf(buf, sizeof buf, "%s%.17g", first ? "" : ",", x);
    else
        snprintf(buf, sizeof buf, "%sNaN", first ? "" : ",");
    append(b, buf);
}

/* xyzpts.csv (residuals 0) or xyzres.csv (1) as DLTdv writes them: a
 * header row, one row per frame, NaN for what could not be triangulated. */
static int write_csv(const char *path, const dltcal_tracks *t, const dltcal_point3 *X,
                     const dltcal_triangulation *res, int residuals, dltcal_error *err)
{
    static const char *const axis[3] = {"X", "Y", "Z"};
    const int per = residuals ? 1 : 3;
    text_buf b = {0};
    for (size_t p = 0; p < t->npoints; p++)
        for (int k = 0; k < per; k++) {
            char name[64];
            snprintf(name, sizeof name, "%spt%ld_%s", p + (size_t)k ? "," : "", t->point[p],
                     residuals ? "dltres" : axis[k]);
            append(&b, name);
        }
    append(&b, "\n");
    for (size_t f = 0; f < t->nframes; f++) {
        for (size_t p = 0; p < t->npoints; p++) {
            const size_t i = f * t->npoints + p;
            const int ok = res[i].status == DLTCAL_OK;
            const double v[3] = {X[i].x, X[i].y, X[i].z};
            for (int k = 0; k < per; k++)
                append_number(&b, !ok ? nan_value() : residuals ? res[i].dltdv_res_px : v[k],
                              p == 0 && k == 0);
        }
        append(&b, "\n");
    }
    int st = b.failed ? dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory")
                      : dltcal_file_write(path, b.s, b.n, err);
    free(b.s);
    return st;
}

static int xyzpts_write_c(const char *xyzpts, const char *xyzres, const dltcal_tracks *t,
                        const dltcal_point3 *X, const dltcal_triangulation *res,
                        dltcal_error *err) {
    if (!t || !X || !res || (!xyzpts && !xyzres))
        return dltcal__fail(err, DLTCAL_EINVAL, "xyzpts", 0, "invalid argument");
    int st = xyzpts ? write_csv(xyzpts, t, X, res, 0, err) : DLTCAL_OK;
    return st == DLTCAL_OK && xyzres ? write_csv(xyzres, t, X, res, 1, err) : st;
}

/* The writer in the C locale, whatever the caller's (see internal.h). */
int dltcal_xyzpts_write(const char *xyzpts, const char *xyzres, const dltcal_tracks *t,
                        const dltcal_point3 *X, const dltcal_triangulation *res,
                        dltcal_error *err)
{
    void *saved = dltcal__locale_c();
    const int st = xyzpts_write_c(xyzpts, xyzres, t, X, res, err);
    dltcal__locale_restore(saved);
    return st;
}

int dltcal_wand_measure(const dltcal_tracks *t, const dltcal_point3 *X,
                        const dltcal_triangulation *res, size_t a, size_t b,
                        double length, dltcal_wand *w)
{
    if (!t || !X || !res || !w || a >= t->npoints || b >= t->npoints || a == b ||
        !(length > 0))
        return DLTCAL_EINVAL;
    double sum = 0, sum2 = 0;
    size_t n = 0;
    for (size_t f = 0; f < t->nframes; f++) {
        const size_t i = f * t->npoints + a, j = f * t->npoints + b;
        if (res[i].status != DLTCAL_OK || res[j].status != DLTCAL_OK)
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
