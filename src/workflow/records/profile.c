/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* profile.c: the camera profile of Argus, easyWand and DLTdv 8 (one row
 * per camera, cam# f w h cx cy AR k1 k2 t1 t2 k3): OpenCV's 5-parameter
 * distortion about (cx, cy) with one focal length and no skew, in a pixel
 * convention; and the largest pixel it misses a lens camera by. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dltcal_workflow.h"
#include "records/records.h"

#define PROFILE_GRID 9 /* undistorted pixels per side where the move is measured */

/* The profile's lens in dltcal's pixels: lens with one focal length f,
 * no skew, under OPENCV5 (which holds PINHOLE's and OPENCV4's). */
static void profile_lens(const dltcal_lens *lens, double f, dltcal_lens *out)
{
    *out = *lens;
    out->lensmodel = DLTCAL_LENS_OPENCV5;
    out->p[DLTCAL_PARAM_FX] = out->p[DLTCAL_PARAM_FY] = f;
    out->p[DLTCAL_PARAM_SKEW] = 0;
}

/* The largest distance (px) between the distorted pixel of lens and that
 * of prof for the same undistorted pixel (the DLT's: K of lens with its
 * skew), over a grid of the image. */
static double largest_move(const dltcal_lens *lens, const dltcal_lens *prof, unsigned w,
                           unsigned h)
{
    const double *p = lens->p;
    const dltcal_pose id = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0}};
    double worst = 0;
    for (int i = 0; i < PROFILE_GRID * PROFILE_GRID; i++) {
        const double u = (w - 1.0) * (i % PROFILE_GRID) / (PROFILE_GRID - 1);
        const double v = (h - 1.0) * (i / PROFILE_GRID) / (PROFILE_GRID - 1);
        const double yd = (v - p[DLTCAL_PARAM_CY]) / p[DLTCAL_PARAM_FY];
        const dltcal_point3 ray = {
            (u - p[DLTCAL_PARAM_CX] - p[DLTCAL_PARAM_SKEW] * yd) / p[DLTCAL_PARAM_FX], yd, 1};
        const double f = prof->p[DLTCAL_PARAM_FX];
        const dltcal_point3 pray = {(u - p[DLTCAL_PARAM_CX]) / f,
                                    (v - p[DLTCAL_PARAM_CY]) / f, 1};
        dltcal_point2 a, b;
        const int ok = dltcal_project_world_lens(lens, &id, 1, &ray, &a) == DLTCAL_OK &&
                       dltcal_project_world_lens(prof, &id, 1, &pray, &b) == DLTCAL_OK;
        const double d = ok ? hypot(a.u - b.u, a.v - b.v) : NAN; /* NaN: refused */
        worst = d > worst || d != d ? d : worst;
    }
    return worst;
}

int dltcal_profile_from_lens(const dltcal_lens *lens, unsigned width, unsigned height,
                             dltcal_pixels conv, dltcal_profile *profile,
                             double *max_move_px)
{
    double T[3][3];
    if (!lens || !profile || width == 0 || height == 0 ||
        dltcal_lensmodel_nparams(lens->lensmodel) < 0 ||
        dltcal_pixels_transform(conv, height, T) != DLTCAL_OK)
        return DLTCAL_EINVAL;
    if (lens->lensmodel != DLTCAL_LENS_PINHOLE && lens->lensmodel != DLTCAL_LENS_OPENCV4 &&
        lens->lensmodel != DLTCAL_LENS_OPENCV5)
        return DLTCAL_EUNSUPPORTED;
    const double *p = lens->p;
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        if (!isfinite(p[k]))
            return DLTCAL_ENONFINITE;
    if (!(p[DLTCAL_PARAM_FX] > 0) || !(p[DLTCAL_PARAM_FY] > 0))
        return DLTCAL_EINVAL;
    const double f = 0.5 * (p[DLTCAL_PARAM_FX] + p[DLTCAL_PARAM_FY]);
    const double cx = p[DLTCAL_PARAM_CX], cy = p[DLTCAL_PARAM_CY];
    /* A y flip negates the normalized y: OpenCV's p1 changes sign, p2 not. */
    const int flips = T[1][1] < 0;
    const dltcal_profile out = {f,
                                width,
                                height,
                                T[0][0] * cx + T[0][1] * cy + T[0][2],
                                T[1][0] * cx + T[1][1] * cy + T[1][2],
                                1,
                                p[DLTCAL_PARAM_K1],
                                p[DLTCAL_PARAM_K2],
                                flips ? 0 - p[DLTCAL_PARAM_P1] : p[DLTCAL_PARAM_P1],
                                p[DLTCAL_PARAM_P2],
                                p[DLTCAL_PARAM_K3]};
    *profile = out;
    if (max_move_px) {
        dltcal_lens pl;
        profile_lens(lens, f, &pl);
        *max_move_px = largest_move(lens, &pl, width, height);
    }
    return DLTCAL_OK;
}

/* A profile's numbers in the order of its row (after cam#). */
static void row_of(const dltcal_profile *p, double row[11])
{
    const double r[11] = {p->f,  p->width, p->height, p->cx, p->cy, p->aspect,
                          p->k1, p->k2,    p->t1,     p->t2, p->k3};
    for (int k = 0; k < 11; k++)
        row[k] = r[k];
}

static int profile_write_c(dltcal_file_batch *b, const char *path, size_t n,
                           const dltcal_profile *p, dltcal_error *err)
{
    size_t cap = 64 + n * 12 * 26, len = 0;
    char *buf = malloc(cap);
    if (!buf)
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    for (size_t i = 0; i < n; i++) {
        double row[11];
        row_of(&p[i], row);
        len += (size_t)snprintf(buf + len, cap - len, "%zu", i + 1);
        for (int k = 0; k < 11; k++)
            len += (size_t)snprintf(buf + len, cap - len, " %.17g", row[k]);
        len += (size_t)snprintf(buf + len, cap - len, "\n");
    }
    const int st = dltcal__file_put(b, path, buf, len, err);
    free(buf);
    return st;
}

static int profile_write(dltcal_file_batch *b, const char *path, size_t n,
                         const dltcal_profile *profiles, dltcal_error *err)
{
    if (!path || !profiles || n == 0)
        return dltcal__fail(err, DLTCAL_EINVAL, path ? path : "profile", 0,
                            "invalid argument");
    for (size_t i = 0; i < n; i++) {
        double v[11];
        row_of(&profiles[i], v);
        for (int k = 0; k < 11; k++)
            if (!isfinite(v[k]))
                return dltcal__fail(err, DLTCAL_ENONFINITE, path, 0,
                                    "camera %zu: a number that is not finite", i + 1);
    }
    void *saved = dltcal__locale_c();
    const int st = profile_write_c(b, path, n, profiles, err);
    dltcal__locale_restore(saved);
    return st;
}

int dltcal_profile_write(const char *path, size_t n, const dltcal_profile *profiles,
                         dltcal_error *err)
{
    return profile_write(NULL, path, n, profiles, err);
}

int dltcal_profile_write_batch(dltcal_file_batch *b, const char *path, size_t n,
                               const dltcal_profile *profiles, dltcal_error *err)
{
    const int st = b ? profile_write(b, path, n, profiles, err)
                     : dltcal__fail(err, DLTCAL_EINVAL, path ? path : "profile", 0,
                                    "invalid argument");
    if (st != DLTCAL_OK && b)
        dltcal_file_batch_abort(b);
    return st;
}
/* ---------------------------------------------------------------------------
 * Reading: easyWand's and DLTdv 8's rows (12 numbers, cam# first) and
 * Argus's sba profile (17: f cx cy AR s r2 r4 t1 t2 r6, then the pose's
 * quaternion and translation, which a profile of intrinsics leaves out).
 */

#define PROFILE_COLS_MAX 17

/* One row of 12 or 17 numbers into p; row (1-based) the row's place. */
/* The largest image side a profile may give (as --imagersize). */
#define PROFILE_SIZE_MAX 1000000

static int profile_row(const double *x, size_t n, size_t row, dltcal_profile *p,
                       const char *name, long line, dltcal_error *err)
{
    if (n == 12) {
        if (x[0] != (double)row)
            return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                                "cam# %.17g on row %zu: the rows are the cameras in "
                                "order, from 1", x[0], row);
        const dltcal_profile r = {x[1], x[2], x[3], x[4], x[5], x[6],
                                  x[7], x[8], x[9], x[10], x[11]};
        *p = r;
    } else if (n == 17) {
        if (x[4] != 0)
            return dltcal__fail(err, DLTCAL_EUNSUPPORTED, name, line,
                                "a skew of %.17g: a profile holds none", x[4]);
        /* Argus's own profiles have the principal point at the centre:
         * the image is 2 cx by 2 cy */
        const dltcal_profile r = {x[0], 2 * x[1], 2 * x[2], x[1], x[2], x[3],
                                  x[5], x[6], x[7], x[8], x[9]};
        *p = r;
    } else {
        return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                            "%zu numbers: a camera profile row has 12 (easyWand's, "
                            "DLTdv 8's: cam# f w h cx cy AR k1 k2 t1 t2 k3) or 17 "
                            "(Argus's sba profile: f cx cy AR s r2 r4 t1 t2 r6 and the "
                            "pose)", n);
    }
    if (!(p->f > 0) || !(p->width > 0) || !(p->height > 0))
        return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                            "the focal length and the image size must be positive");
    /* --imagersize's range: a size is a whole number of pixels to its users
     * (a model's imagersize), and beyond it a cast would wrap */
    if (!(p->width < PROFILE_SIZE_MAX + 0.5) || !(p->height < PROFILE_SIZE_MAX + 0.5))
        return dltcal__fail(err, DLTCAL_EPARSE, name, line,
                            "an image of %.17g x %.17g pixels: at most %d a side", p->width,
                            p->height, PROFILE_SIZE_MAX);
    return DLTCAL_OK;
}

/* Every row of text into *out (malloc'ed), all of one width. */
static int profile_rows(const char *text, size_t len, const char *name, size_t *n,
                        dltcal_profile **out, dltcal_error *err)
{
    size_t cap = 0, width = 0;
    long line = 0;
    int st = DLTCAL_OK;
    for (const char *p = text, *end = text + len; p < end && st == DLTCAL_OK;) {
        const char *eol = memchr(p, '\n', (size_t)(end - p));
        eol = eol ? eol : end;
        line++;
        double x[PROFILE_COLS_MAX];
        size_t k = 0;
        if (*p != '#') /* a comment line */
            st = dltcal__parse_numbers(p, eol, x, PROFILE_COLS_MAX, &k, name, line, err);
        p = eol + 1;
        if (st != DLTCAL_OK || k == 0)
            continue;
        if (width && k != width)
            st = dltcal__fail(err, DLTCAL_EPARSE, name, line,
                              "%zu numbers, but the first row has %zu", k, width);
        else if (dltcal__reserve((void **)out, &cap, *n + 1, sizeof **out) != 0)
            st = dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
        else
            st = profile_row(x, k, *n + 1, &(*out)[*n], name, line, err);
        width = k;
        *n += st == DLTCAL_OK;
    }
    if (st == DLTCAL_OK && *n == 0)
        st = dltcal__fail(err, DLTCAL_EPARSE, name, line, "no camera profile row");
    return st;
}

/* What dltcal_profile_read() reads into, for dltcal__read_parse(). */
typedef struct {
    size_t *n;
    dltcal_profile **profiles;
} profile_out;

static int parse_profile(void *out, const char *text, size_t len, const char *name,
                         dltcal_error *err)
{
    profile_out *o = out;
    if (dltcal__no_nul(text, len, name, err) != DLTCAL_OK)
        return DLTCAL_EPARSE;
    const int st = profile_rows(text, len, name, o->n, o->profiles, err);
    if (st != DLTCAL_OK) {
        free(*o->profiles);
        *o->profiles = NULL;
        *o->n = 0;
    }
    return st;
}

int dltcal_profile_read(const char *path, size_t *n, dltcal_profile **profiles,
                        dltcal_error *err)
{
    if (n)
        *n = 0;
    if (profiles)
        *profiles = NULL;
    if (!path || !n || !profiles)
        return dltcal__fail(err, DLTCAL_EINVAL, path ? path : "profile", 0,
                            "invalid argument");
    profile_out o = {n, profiles};
    return dltcal__read_parse(path, DLTCAL__INPUT_CAMERAS, parse_profile, &o, err);
}

int dltcal_lens_from_profile(const dltcal_profile *p, dltcal_pixels conv,
                             dltcal_lens *lens)
{
    double T[3][3];
    if (!p || !lens || dltcal_pixels_transform(conv, p->height, T) != DLTCAL_OK)
        return DLTCAL_EINVAL;
    const double v[11] = {p->f,  p->width, p->height, p->cx, p->cy, p->aspect,
                          p->k1, p->k2,    p->t1,     p->t2, p->k3};
    for (int k = 0; k < 11; k++)
        if (!isfinite(v[k]))
            return DLTCAL_ENONFINITE;
    if (!(p->f > 0) || !(p->aspect >= 0))
        return DLTCAL_EINVAL;
    const dltcal_point2 c = {p->cx, p->cy};
    dltcal_point2 q;
    dltcal_point2_from_convention(conv, p->height, 1, &c, &q);
    const int flips = T[1][1] < 0;
    memset(lens, 0, sizeof *lens);
    lens->lensmodel = p->k3 != 0                                       ? DLTCAL_LENS_OPENCV5
                      : p->k1 != 0 || p->k2 != 0 || p->t1 != 0 || p->t2 != 0 ? DLTCAL_LENS_OPENCV4
                                                                       : DLTCAL_LENS_PINHOLE;
    lens->p[DLTCAL_PARAM_FX] = p->f;
    /* 0 or 1: easyWand's flag of the primary camera, or no aspect */
    lens->p[DLTCAL_PARAM_FY] = p->aspect == 0 || p->aspect == 1 ? p->f : p->f * p->aspect;
    lens->p[DLTCAL_PARAM_CX] = q.u;
    lens->p[DLTCAL_PARAM_CY] = q.v;
    lens->p[DLTCAL_PARAM_K1] = p->k1;
    lens->p[DLTCAL_PARAM_K2] = p->k2;
    lens->p[DLTCAL_PARAM_P1] = flips ? 0 - p->t1 : p->t1;
    lens->p[DLTCAL_PARAM_P2] = p->t2;
    lens->p[DLTCAL_PARAM_K3] = p->k3;
    return DLTCAL_OK;
}
