/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* profile.c: the camera profile of Argus, easyWand and DLTdv 8 (one row
 * per camera, cam# f w h cx cy AR k1 k2 t1 t2 k3): OpenCV's 5-parameter
 * distortion about (cx, cy) with one focal length and no skew, in a pixel
 * convention; and the largest pixel it misses a lens camera by. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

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
