/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt_colmap_read.c: COLMAP's cameras.txt and images.txt read back (the
 * text layout of colmap's scripts/python/read_write_model.py: '#' lines
 * are comments; an image takes two lines, the second its 2D points). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "interop/fmt.h"

#define MAXTOK 16

/* A text read line by line. */
typedef struct {
    const char *p, *end, *name;
    long line;
    const char *tok[MAXTOK], *tokend[MAXTOK];
    size_t ntok; /* may exceed MAXTOK: the tokens after it are not kept */
} lines;

/* The next line split into tokens. Returns 0 at the end of the text. */
static int next_line(lines *t)
{
    if (t->p >= t->end)
        return 0;
    const char *eol = memchr(t->p, '\n', (size_t)(t->end - t->p));
    if (!eol)
        eol = t->end;
    t->line++;
    t->ntok = 0;
    for (const char *s = t->p; s < eol;) {
        while (s < eol && strchr(" \t\r\v\f", *s))
            s++;
        if (s == eol)
            break;
        if (t->ntok < MAXTOK)
            t->tok[t->ntok] = s;
        while (s < eol && !strchr(" \t\r\v\f", *s))
            s++;
        if (t->ntok < MAXTOK)
            t->tokend[t->ntok] = s;
        t->ntok++;
    }
    t->p = eol + 1;
    return 1;
}

/* The next line that is neither empty nor a comment. */
static int next_data(lines *t)
{
    while (next_line(t))
        if (t->ntok > 0 && *t->tok[0] != '#')
            return 1;
    return 0;
}

/* Token k as a finite number in long double. */
static int number(lines *t, size_t k, long double *x, dltcal_error *err)
{
    char buf[64];
    size_t n = (size_t)(t->tokend[k] - t->tok[k]);
    char *e;
    if (n < sizeof buf) {
        memcpy(buf, t->tok[k], n);
        buf[n] = '\0';
        *x = strtold(buf, &e);
        if (e != buf && *e == '\0' && isfinite(*x))
            return DLTCAL_OK;
    }
    return dltcal__fail(err, DLTCAL_EPARSE, t->name, t->line, "field %zu: not a finite number",
                        k + 1);
}

/* A COLMAP camera model: its name, its parameters, and where they go
 * (f: one focal length for both axes). */
static const struct {
    const char *name;
    int nparams, f, nd;
} models[] = {
    {"SIMPLE_PINHOLE", 3, 1, 0}, {"PINHOLE", 4, 0, 0},      {"SIMPLE_RADIAL", 4, 1, 1},
    {"RADIAL", 5, 1, 2},         {"OPENCV", 8, 0, 4},       {"FULL_OPENCV", 12, 0, 8},
};

/* The parameters of a camera line into c (tokens 4...). */
static int camera_params(lines *t, int m, dltcal_xcamera *c, dltcal_error *err)
{
    long double x[12];
    double k[4], d[8] = {0};
    for (int i = 0; i < models[m].nparams; i++)
        if (number(t, (size_t)(4 + i), &x[i], err) != DLTCAL_OK)
            return DLTCAL_EPARSE;
    const int f = models[m].f, nd = models[m].nd;
    k[0] = (double)x[0];
    k[1] = (double)x[1 - f];
    k[2] = (double)(x[2 - f] - 0.5L);
    k[3] = (double)(x[3 - f] - 0.5L);
    for (int i = 0; i < nd; i++)
        d[i] = (double)x[4 - f + i];
    dltcal__fmt_lens(&c->lens, k, d, nd == 0 ? 0 : nd < 4 ? 4 : (size_t)nd, 0);
    return DLTCAL_OK;
}

/* One camera line: CAMERA_ID MODEL WIDTH HEIGHT PARAMS... */
static int camera_line(lines *t, dltcal_xcamera *c, long *id, dltcal_error *err)
{
    long double x[3];
    int m = -1;
    for (size_t i = 0; t->ntok >= 2 && i < sizeof models / sizeof *models; i++)
        if ((size_t)(t->tokend[1] - t->tok[1]) == strlen(models[i].name) &&
            memcmp(t->tok[1], models[i].name, strlen(models[i].name)) == 0)
            m = (int)i;
    if (t->ntok < 2 || m < 0)
        return dltcal__fail(err, t->ntok < 2 ? DLTCAL_EPARSE : DLTCAL_EUNSUPPORTED, t->name,
                            t->line, "a camera model dltcal does not read (it reads "
                            "SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV, "
                            "FULL_OPENCV)");
    if (t->ntok != (size_t)(4 + models[m].nparams))
        return dltcal__fail(err, DLTCAL_EPARSE, t->name, t->line,
                            "%s takes %d parameters; %zu given", models[m].name,
                            models[m].nparams, t->ntok < 4 ? 0 : t->ntok - 4);
    for (size_t k = 0; k < 3; k++)
        if (number(t, k ? k + 1 : 0, &x[k], err) != DLTCAL_OK)
            return DLTCAL_EPARSE;
    for (int k = 0; k < 3; k++)
        if (!(x[k] >= 1 && x[k] <= 1e9 && x[k] == floorl(x[k])))
            return dltcal__fail(err, DLTCAL_EPARSE, t->name, t->line,
                                "CAMERA_ID, WIDTH and HEIGHT must be positive integers");
    *id = (long)x[0];
    c->imagersize[0] = (unsigned)x[1];
    c->imagersize[1] = (unsigned)x[2];
    snprintf(c->name, sizeof c->name, "camera%ld", *id);
    return camera_params(t, m, c, err);
}

/* Every camera of cameras.txt; ids[*n] their CAMERA_IDs (malloc'ed). */
static int read_cameras(lines *t, dltcal_xcamera **c, long **ids, size_t *n,
                        dltcal_error *err)
{
    size_t cap = 0, idcap = 0;
    while (next_data(t)) {
        dltcal_xcamera *x = dltcal__fmt_push(c, n, &cap);
        if (!x || dltcal__reserve((void **)ids, &idcap, *n, sizeof **ids) != 0)
            return dltcal__fail(err, DLTCAL_ENOMEM, t->name, 0, "out of memory");
        int st = camera_line(t, x, &(*ids)[*n - 1], err);
        if (st != DLTCAL_OK)
            return st;
        for (size_t i = 0; i + 1 < *n; i++)
            if ((*ids)[i] == (*ids)[*n - 1])
                return dltcal__fail(err, DLTCAL_EPARSE, t->name, t->line,
                                    "CAMERA_ID %ld twice", (*ids)[i]);
    }
    if (*n == 0)
        return dltcal__fail(err, DLTCAL_EPARSE, t->name, 0, "no camera");
    return DLTCAL_OK;
}

/* One image line into out: the camera CAMERA_ID of cams, its pose QW QX
 * QY QZ TX TY TZ and NAME. */
static int image_line(lines *t, const dltcal_xcamera *cams, const long *ids, size_t ncams,
                      dltcal_xcamera *out, dltcal_error *err)
{
    long double x[9];
    if (t->ntok != 10)
        return dltcal__fail(err, DLTCAL_EPARSE, t->name, t->line,
                            "an image line has 10 fields (IMAGE_ID QW QX QY QZ TX TY TZ "
                            "CAMERA_ID NAME); %zu given", t->ntok);
    for (size_t k = 0; k < 9; k++)
        if (number(t, k, &x[k], err) != DLTCAL_OK)
            return DLTCAL_EPARSE;
    size_t i = 0;
    while (i < ncams && (long double)ids[i] != x[8])
        i++;
    if (i == ncams)
        return dltcal__fail(err, DLTCAL_EPARSE, t->name, t->line, "no camera %.0Lf", x[8]);
    const double q[4] = {(double)x[1], (double)x[2], (double)x[3], (double)x[4]};
    const double s = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const double norm = sqrt(q[0] * q[0] + s * s);
    if (!(fabs(norm - 1) <= 1e-9))
        return dltcal__fail(err, DLTCAL_EPARSE, t->name, t->line, "not a unit quaternion");
    *out = cams[i];
    const double th = 2 * atan2(s, q[0]);
    for (int k = 0; k < 3; k++) {
        out->rt[k] = s > 0 ? th * q[1 + k] / s : 0;
        out->rt[3 + k] = (double)x[5 + k];
    }
    size_t len = (size_t)(t->tokend[9] - t->tok[9]);
    snprintf(out->name, sizeof out->name, "%.*s", (int)(len < 63 ? len : 63), t->tok[9]);
    return DLTCAL_OK;
}

/* The images of images.txt as cameras into *c[*n]. */
static int read_images(lines *t, const dltcal_xcamera *cams, const long *ids, size_t ncams,
                       dltcal_xcamera **c, size_t *n, dltcal_error *err)
{
    size_t cap = 0;
    while (next_data(t)) {
        dltcal_xcamera *x = dltcal__fmt_push(c, n, &cap);
        if (!x)
            return dltcal__fail(err, DLTCAL_ENOMEM, t->name, 0, "out of memory");
        int st = image_line(t, cams, ids, ncams, x, err);
        if (st != DLTCAL_OK)
            return st;
        /* the 2D points (not needed), X Y POINT3D_ID each: a line that is
         * not (another image's, when the points lines are missing) would
         * be swallowed */
        if (next_line(t) && t->ntok % 3 != 0)
            return dltcal__fail(err, DLTCAL_EPARSE, t->name, t->line,
                                "the line after an image holds its 2D points, X Y "
                                "POINT3D_ID each; %zu fields (an image takes two lines, "
                                "the second empty when it has no points)", t->ntok);
    }
    if (*n == 0)
        return dltcal__fail(err, DLTCAL_EPARSE, t->name, 0, "no image");
    return DLTCAL_OK;
}

/* Read path into the line reader (text owned by the caller). */
static int open_lines(lines *t, const char *path, char **text, dltcal_error *err)
{
    size_t len;
    memset(t, 0, sizeof *t);
    int st = dltcal__fmt_slurp(path, text, &len, &t->name, err);
    if (st == DLTCAL_OK) {
        t->p = *text;
        t->end = *text + len;
    }
    return st;
}

/* The import in the C locale (strtold). */
static int import_c(const char *cameras_path, const char *images_path, dltcal_xcamera **c,
                    size_t *n, dltcal_error *err)
{
    lines t;
    char *text = NULL, *itext = NULL;
    dltcal_xcamera *cams = NULL;
    long *ids = NULL;
    size_t ncams = 0;
    int st = open_lines(&t, cameras_path, &text, err);
    if (st == DLTCAL_OK)
        st = read_cameras(&t, &cams, &ids, &ncams, err);
    if (st == DLTCAL_OK && images_path) {
        st = open_lines(&t, images_path, &itext, err);
        if (st == DLTCAL_OK)
            st = read_images(&t, cams, ids, ncams, c, n, err);
    } else if (st == DLTCAL_OK) {
        *c = cams;
        *n = ncams;
        cams = NULL;
    }
    free(text);
    free(itext);
    free(cams);
    free(ids);
    return st;
}

int dltcal_colmap_read(const char *cameras_path, const char *images_path,
                       size_t *n, dltcal_xcamera **c, dltcal_error *err)
{
    *c = NULL;
    *n = 0;
    void *saved = dltcal__locale_c();
    int st = import_c(cameras_path, images_path, c, n, err);
    dltcal__locale_restore(saved);
    return dltcal__fmt_read_done(cameras_path, st, c, n, err);
}
