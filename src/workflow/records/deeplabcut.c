/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* deeplabcut.c: DeepLabCut's CSV of tracked points, one file per camera
 * (header rows scorer, [individuals,] bodyparts, coords; then a row per
 * frame: its number, x, y, likelihood of each point), read into tracks. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "records/records.h"

#define MAX_CAMS 65535u

/* A line of text: [s, eol) and its number. */
typedef struct {
    const char *s, *eol, *next;
    long line;
} dlc_line;

/* The line at p (up to end) into *l; 0 at the end. */
static int line_at(const char *p, const char *end, long number, dlc_line *l)
{
    if (p >= end)
        return 0;
    const char *e = memchr(p, '\n', (size_t)(end - p));
    *l = (dlc_line){p, e ? e : end, e ? e + 1 : end, number};
    return 1;
}

/* A column of the header: its point and coordinate (0 x, 1 y, 2
 * likelihood). */
typedef struct {
    size_t point;
    int coord;
} dlc_col;

/* The fields of a header row after its first, which must be want. */
typedef struct {
    const char **f, **fe;
    size_t n, cap;
} dlc_fields;

static int split(const dlc_line *l, dlc_fields *out)
{
    out->n = 0;
    for (const char *s = l->s; s <= l->eol; out->n++) {
        const size_t cap = out->cap;
        if (dltcal__reserve((void **)&out->f, &out->cap, out->n + 1, sizeof *out->f))
            return -1;
        const char **fe = cap == out->cap ? out->fe : realloc(out->fe, out->cap * sizeof *fe);
        if (!fe)
            return -1;
        out->fe = fe;
        s = dltcal__csv_field(s, l->eol, &out->f[out->n], &out->fe[out->n]);
    }
    return 0;
}

static int is(const dlc_fields *f, size_t i, const char *word)
{
    return (size_t)(f->fe[i] - f->f[i]) == strlen(word) &&
           memcmp(f->f[i], word, strlen(word)) == 0;
}

/* The header rows' fields: rows[0] scorer, rows[1] individuals (or
 * none), rows[2] bodyparts, rows[3] coords. */
typedef struct {
    dlc_fields row[4];
    int animals;     /* an individuals row */
    long data_line;  /* the first data row's line */
} dlc_header;

static void header_free(dlc_header *h)
{
    for (int k = 0; k < 4; k++) {
        free(h->row[k].f);
        free(h->row[k].fe);
    }
}

/* The header rows of text into h. */
static int header(const char *text, const char *end, const char *name, dlc_header *h,
                  const char **data, dltcal_error *err)
{
    static const char *const first[4] = {"scorer", "individuals", "bodyparts", "coords"};
    const char *p = text;
    dlc_line l;
    for (int k = 0; k < 4; k++) {
        if (!line_at(p, end, h->data_line + 1, &l))
            return dltcal__fail(err, DLTCAL_EPARSE, name, 0,
                                "%ld header rows: DeepLabCut's CSV has scorer, (individuals,) "
                                "bodyparts and coords", h->data_line);
        if (dltcal__csv_open_quote(l.s, l.eol))
            return dltcal__fail(err, DLTCAL_EPARSE, name, l.line,
                                "a quoted field does not close on its line (a line break "
                                "inside a name is not read)");
        if (split(&l, &h->row[k]) != 0)
            return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
        if (k == 1 && !is(&h->row[1], 0, "individuals")) {
            h->row[2] = h->row[1];
            h->row[1] = (dlc_fields){0};
            k = 2; /* single animal: that was bodyparts */
        } else {
            h->animals |= k == 1;
        }
        h->data_line = l.line;
        if (!is(&h->row[k], 0, first[k]))
            return dltcal__fail(err, DLTCAL_EPARSE, name, l.line,
                                "the first field is '%.*s', not '%s': not DeepLabCut's CSV "
                                "(scorer, individuals, bodyparts, coords, then the frames)",
                                (int)(h->row[k].fe[0] - h->row[k].f[0] < 40
                                          ? h->row[k].fe[0] - h->row[k].f[0]
                                          : 40),
                                h->row[k].f[0], first[k]);
        if (h->row[k].n != h->row[0].n)
            return dltcal__fail(err, DLTCAL_EPARSE, name, l.line,
                                "%zu fields, but the scorer row has %zu", h->row[k].n,
                                h->row[0].n);
        p = l.next;
    }
    *data = p;
    return DLTCAL_OK;
}

/* A point's name and index, for the search by name. */
typedef struct {
    const char *name;
    size_t id;
} dlc_key;

/* The points every file names: their names in the order first named
 * (point p is number p + 1), and the same sorted by name. */
typedef struct {
    char **name;
    dlc_key *sorted;
    size_t n;
} dlc_points;

/* A column while the header is read: its point's name and coordinate. */
typedef struct {
    char *name;
    int coord;
    size_t col;
} dlc_named;

static int named_cmp(const void *pa, const void *pb)
{
    const dlc_named *a = pa, *b = pb;
    const int c = strcmp(a->name, b->name);
    if (c)
        return c;
    return a->coord != b->coord ? a->coord - b->coord : (a->col > b->col) - (a->col < b->col);
}

static int by_col(const void *pa, const void *pb)
{
    const dlc_named *a = *(dlc_named *const *)pa, *b = *(dlc_named *const *)pb;
    return (a->col > b->col) - (a->col < b->col);
}

/* The index of name among the first n points (sorted), or (size_t)-1. */
static size_t find_point(const dlc_points *pts, size_t n, const char *name)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        const int c = strcmp(pts->sorted[mid].name, name);
        if (c == 0)
            return pts->sorted[mid].id;
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return (size_t)-1;
}

static int key_cmp(const void *a, const void *b)
{
    return strcmp(((const dlc_key *)a)->name, ((const dlc_key *)b)->name);
}

/* Column i's point's name: "bodypart" or "individual/bodypart". */
static char *column_name(const dlc_header *h, size_t i)
{
    const dlc_fields *bp = &h->row[2], *ind = &h->row[1];
    const size_t nb = (size_t)(bp->fe[i] - bp->f[i]);
    const size_t ni = h->animals ? (size_t)(ind->fe[i] - ind->f[i]) + 1 : 0;
    char *s = malloc(ni + nb + 1);
    if (!s)
        return NULL;
    if (h->animals) {
        memcpy(s, ind->f[i], ni - 1);
        s[ni - 1] = '/';
    }
    memcpy(s + ni, bp->f[i], nb);
    s[ni + nb] = 0;
    return s;
}

/* The named columns c[n] (sorted): every point's x, y and likelihood
 * once each. */
static int each_once(const dlc_named *c, size_t n, const char *name, long line,
                     dltcal_error *err)
{
    static const char *const coord[3] = {"x", "y", "likelihood"};
    for (size_t i = 0, first = 0; i < n; i++) {
        if (i > 0 && strcmp(c[i].name, c[first].name) != 0)
            first = i;
        if (i > first && c[i - 1].coord == c[i].coord)
            return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                                "columns %zu and %zu are both %s's %s", c[i - 1].col + 1,
                                c[i].col + 1, c[i].name, coord[c[i].coord]);
        const int at = (int)(i - first);
        if (c[i].coord != at || (i + 1 < n && strcmp(c[i + 1].name, c[i].name) == 0
                                     ? 0
                                     : at != 2))
            return dltcal__fail(err, DLTCAL_EPARSE, name, line, "%s has no %s column",
                                c[i].name, coord[c[i].coord != at ? at : at + 1]);
    }
    return DLTCAL_OK;
}

/* The points of the named columns c[n] (sorted) into pts (new ones
 * numbered in the order of their first column) and cols[col].point. */
static int assign(dlc_named *c, size_t n, dlc_points *pts, dlc_col *cols)
{
    dlc_named **firsts = malloc((n / 3 + 1) * sizeof *firsts);
    char **names = realloc(pts->name, (pts->n + n / 3 + 1) * sizeof *names);
    dlc_key *sorted = names ? realloc(pts->sorted, (pts->n + n / 3 + 1) * sizeof *sorted) : NULL;
    if (names)
        pts->name = names;
    if (sorted)
        pts->sorted = sorted;
    if (!firsts || !names || !sorted) {
        free(firsts);
        return DLTCAL_ENOMEM;
    }
    size_t nf = 0;
    for (size_t i = 0; i < n; i += 3)
        firsts[nf++] = &c[i]; /* x, then y, then likelihood */
    qsort(firsts, nf, sizeof *firsts, by_col);
    const size_t old = pts->n; /* the points of earlier files, sorted */
    for (size_t k = 0; k < nf; k++) {
        const size_t i = (size_t)(firsts[k] - c);
        size_t p = find_point(pts, old, c[i].name);
        if (p == (size_t)-1) { /* new: a file names each point once */
            p = pts->n++;
            pts->name[p] = c[i].name;
            pts->sorted[p] = (dlc_key){c[i].name, p};
            c[i].name = NULL; /* the points' now */
        }
        for (int k3 = 0; k3 < 3; k3++)
            cols[c[i + (size_t)k3].col] = (dlc_col){p, c[i + (size_t)k3].coord};
    }
    free(firsts);
    qsort(pts->sorted, pts->n, sizeof *pts->sorted, key_cmp);
    return DLTCAL_OK;
}

/* Each column after the first: its point (by name, in pts) and
 * coordinate; every point's x, y and likelihood once each. */
static int columns(const dlc_header *h, dlc_points *pts, dlc_col *cols, const char *name,
                   dltcal_error *err)
{
    static const char *const coord[3] = {"x", "y", "likelihood"};
    const dlc_fields *co = &h->row[3];
    const size_t n = co->n - 1;
    const long line = h->data_line;
    if (n == 0)
        return dltcal__fail(err, DLTCAL_EPARSE, name, line, "no points in the header");
    dlc_named *c = calloc(n, sizeof *c);
    int st = c ? DLTCAL_OK : dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    for (size_t i = 0; st == DLTCAL_OK && i < n; i++) {
        int k = 0;
        while (k < 3 && !is(co, i + 1, coord[k]))
            k++;
        c[i] = (dlc_named){column_name(h, i + 1), k, i + 1};
        if (k == 3)
            st = dltcal__fail(err, DLTCAL_EPARSE, name, line,
                              "column %zu: coords '%.*s', not x, y or likelihood", i + 2,
                              (int)(co->fe[i + 1] - co->f[i + 1] < 40
                                        ? co->fe[i + 1] - co->f[i + 1]
                                        : 40),
                              co->f[i + 1]);
        else if (!c[i].name)
            st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    }
    if (st == DLTCAL_OK) {
        qsort(c, n, sizeof *c, named_cmp);
        st = each_once(c, n, name, line, err);
    }
    if (st == DLTCAL_OK && assign(c, n, pts, cols) != DLTCAL_OK)
        st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    for (size_t i = 0; c && i < n; i++)
        free(c[i].name);
    free(c);
    return st;
}

/* A number field; empty or NaN is NaN. 1, or 0 when it is not a number. */
static int number(const char *f, const char *fe, double *x)
{
    if (f == fe) {
        *x = NAN;
        return 1;
    }
    char buf[64], *stop;
    if ((size_t)(fe - f) >= sizeof buf)
        return 0;
    memcpy(buf, f, (size_t)(fe - f));
    buf[fe - f] = 0;
    *x = dltcal__number(buf, &stop, NULL);
    return *stop == 0 && (isfinite(*x) || *x != *x);
}

/* The frame's number in a row's first field. */
static int frame_number(const char *f, const char *fe, long *frame)
{
    if (f == fe || (size_t)(fe - f) > 18)
        return 0;
    *frame = 0;
    for (const char *c = f; c < fe; c++) {
        if (!isdigit((unsigned char)*c))
            return 0;
        *frame = *frame * 10 + (*c - '0');
    }
    return 1;
}

/* What the rows of one file add to the entries. */
typedef struct {
    dltcal__track_entry *e;
    size_t n, cap;
    double *row;     /* [npoints][3] of this file */
    long (*frames)[2]; /* this file's frames and their lines, to refuse
                        * one given twice */
    size_t nframes, fcap;
} dlc_rows;

/* By frame, then line. */
static int cmp_frame(const void *a, const void *b)
{
    const long *x = a, *y = b;
    return x[0] != y[0] ? (x[0] > y[0]) - (x[0] < y[0]) : (x[1] > y[1]) - (x[1] < y[1]);
}

/* One data row: frame, then each point's x, y, likelihood. */
static int data_row(dlc_rows *r, const dlc_line *l, const dlc_col *cols, size_t ncols,
                    unsigned cam, double min, const char *name, dltcal_error *err)
{
    long frame = 0;
    size_t k = 0;
    for (const char *s = l->s; s <= l->eol; k++) {
        const char *f, *fe;
        s = dltcal__csv_field(s, l->eol, &f, &fe);
        if (k == 0 && !frame_number(f, fe, &frame))
            return dltcal__fail(err, DLTCAL_EPARSE, name, l->line,
                                "the frame '%.*s' is not a whole number (DeepLabCut's "
                                "labelled data, by image, are not tracks)",
                                (int)(fe - f < 60 ? fe - f : 60), f);
        if (k > 0 && k < ncols &&
            !number(f, fe, &r->row[cols[k].point * 3 + (size_t)cols[k].coord]))
            return dltcal__fail(err, DLTCAL_EPARSE, name, l->line,
                                "field %zu is not a number, NaN or empty", k + 1);
    }
    if (k != ncols)
        return dltcal__fail(err, DLTCAL_EPARSE, name, l->line,
                            "%zu fields, but the header has %zu", k, ncols);
    if (dltcal__reserve((void **)&r->e, &r->cap, r->n + ncols / 3 + 1, sizeof *r->e) ||
        dltcal__reserve((void **)&r->frames, &r->fcap, r->nframes + 1, sizeof *r->frames))
        return dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    r->frames[r->nframes][0] = frame;
    r->frames[r->nframes++][1] = l->line;
    r->e[r->n++] = (dltcal__track_entry){frame, 1, cam, 0, l->line, {0, 0}};
    for (size_t k = 1; k < ncols; k++) {
        if (cols[k].coord != 0)
            continue; /* each point once: at its x */
        double *v = &r->row[3 * cols[k].point];
        const int seen = v[0] == v[0] && v[1] == v[1] && v[2] == v[2] && v[2] >= min;
        if (seen)
            r->e[r->n++] = (dltcal__track_entry){frame, (long)cols[k].point + 1, cam, 1,
                                                 l->line, {v[0], v[1]}};
        v[0] = v[1] = v[2] = NAN;
    }
    return DLTCAL_OK;
}

/* This file's frames, each once. */
static int frames_once(dlc_rows *r, const char *name, dltcal_error *err)
{
    if (r->nframes > 1) /* (none: frames NULL) */
        qsort(r->frames, r->nframes, sizeof *r->frames, cmp_frame);
    for (size_t i = 1; i < r->nframes; i++)
        if (r->frames[i][0] == r->frames[i - 1][0])
            return dltcal__fail(err, DLTCAL_EPARSE, name, r->frames[i][1],
                                "frame %ld given twice (line %ld too)", r->frames[i][0],
                                r->frames[i - 1][1]);
    r->nframes = 0;
    return DLTCAL_OK;
}

/* One camera's file into r's entries. */
static int one_file(const char *text, size_t len, const char *name, unsigned cam,
                    double min, dlc_points *pts, dlc_rows *r, dltcal_error *err)
{
    if (dltcal__no_nul(text, len, name, err) != DLTCAL_OK)
        return DLTCAL_EPARSE;
    const char *end = text + len, *p = text;
    dlc_header h = {0};
    int st = header(text, end, name, &h, &p, err);
    const size_t ncols = st == DLTCAL_OK ? h.row[3].n : 0;
    dlc_col *cols = st == DLTCAL_OK ? calloc(ncols, sizeof *cols) : NULL;
    if (st == DLTCAL_OK && !cols)
        st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    if (st == DLTCAL_OK)
        st = columns(&h, pts, cols, name, err);
    double *row = st == DLTCAL_OK ? realloc(r->row, 3 * (pts->n + 1) * sizeof *row) : NULL;
    if (st == DLTCAL_OK && !row)
        st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    if (row) {
        r->row = row;
        for (size_t i = 0; i < 3 * pts->n; i++)
            row[i] = NAN;
    }
    dlc_line l;
    for (long line = h.data_line + 1; st == DLTCAL_OK && line_at(p, end, line, &l); line++) {
        const char *q = l.s;
        while (q < l.eol && isspace((unsigned char)*q))
            q++;
        if (q < l.eol)
            st = data_row(r, &l, cols, ncols, cam, min, name, err);
        p = l.next;
    }
    if (st == DLTCAL_OK)
        st = frames_once(r, name, err);
    free(cols);
    header_free(&h);
    return st;
}

int dltcal_deeplabcut_parse(size_t ncams, const char *const *texts, const size_t *lens,
                            const char *const *names, double min_likelihood,
                            dltcal_tracks *t, dltcal_error *err)
{
    if (t)
        memset(t, 0, sizeof *t);
    if (!t || !texts || !lens || !names || ncams == 0 || ncams > MAX_CAMS ||
        !(min_likelihood >= 0) || !isfinite(min_likelihood))
        return dltcal__fail(err, DLTCAL_EINVAL, "deeplabcut", 0, "invalid argument");
    for (size_t k = 0; k < ncams; k++)
        if (!texts[k] || !names[k])
            return dltcal__fail(err, DLTCAL_EINVAL, "deeplabcut", 0, "invalid argument");
    dlc_points pts = {0};
    dlc_rows r = {0};
    int st = DLTCAL_OK;
    for (size_t k = 0; k < ncams && st == DLTCAL_OK; k++)
        st = one_file(texts[k], lens[k], names[k], (unsigned)k, min_likelihood, &pts, &r, err);
    /* every point named, in the first frame, so that the tracks list it */
    const long first = r.n ? r.e[0].frame : 0;
    for (size_t p = 0; st == DLTCAL_OK && p < pts.n; p++)
        if (dltcal__reserve((void **)&r.e, &r.cap, r.n + 1, sizeof *r.e))
            st = dltcal__fail(err, DLTCAL_ENOMEM, names[0], 0, "out of memory");
        else
            r.e[r.n++] = (dltcal__track_entry){first, (long)p + 1, 0, 0, 0, {0, 0}};
    if (st == DLTCAL_OK)
        st = dltcal__tracks_build(r.e, r.n, ncams, names[0], t, err);
    if (st == DLTCAL_OK && (t->point_name = calloc(pts.n ? pts.n : 1, sizeof *t->point_name))) {
        for (size_t i = 0; i < t->npoints; i++) /* the points are 1 .. pts.n */
            t->point_name[i] = pts.name[t->point[i] - 1], pts.name[t->point[i] - 1] = NULL;
        t->format = DLTCAL_TRACKS_DEEPLABCUT;
    } else if (st == DLTCAL_OK) {
        st = dltcal__fail(err, DLTCAL_ENOMEM, names[0], 0, "out of memory");
    }
    if (st != DLTCAL_OK)
        dltcal_tracks_free(t);
    for (size_t i = 0; i < pts.n; i++)
        free(pts.name[i]);
    free(pts.name);
    free(pts.sorted);
    free(r.e);
    free(r.row);
    free(r.frames);
    return st;
}

int dltcal_deeplabcut_read(size_t ncams, const char *const *paths, double min_likelihood,
                           dltcal_tracks *t, dltcal_error *err)
{
    if (t)
        memset(t, 0, sizeof *t);
    if (!paths || ncams == 0 || ncams > MAX_CAMS)
        return dltcal__fail(err, DLTCAL_EINVAL, "deeplabcut", 0, "invalid argument");
    char **texts = calloc(ncams, sizeof *texts);
    size_t *lens = calloc(ncams, sizeof *lens), dashes = 0;
    const char **names = calloc(ncams, sizeof *names);
    int st = texts && lens && names ? DLTCAL_OK
                                    : dltcal__fail(err, DLTCAL_ENOMEM, "deeplabcut", 0,
                                                   "out of memory");
    for (size_t k = 0; st == DLTCAL_OK && k < ncams; k++) {
        if (!paths[k] || (strcmp(paths[k], "-") == 0 && dashes++))
            st = dltcal__fail(err, DLTCAL_EINVAL, "deeplabcut", 0,
                              paths[k] ? "standard input ('-') given twice" : "invalid argument");
        else
            st = dltcal__slurp(paths[k], DLTCAL__INPUT_TRACKS, &texts[k], &lens[k], err);
        names[k] = paths[k] && strcmp(paths[k], "-") ? paths[k] : "stdin";
    }
    if (st == DLTCAL_OK)
        st = dltcal_deeplabcut_parse(ncams, (const char *const *)texts, lens, names,
                                     min_likelihood, t, err);
    for (size_t k = 0; texts && k < ncams; k++)
        free(texts[k]);
    free(texts);
    free(lens);
    free(names);
    return st;
}
