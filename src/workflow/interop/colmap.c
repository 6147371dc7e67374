/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt_colmap.c: COLMAP's cameras.txt and images.txt, written and read
 * (the layouts of colmap's scripts/python/read_write_model.py and the
 * camera models of src/colmap/sensor/models.h). COLMAP's pixel origin is
 * the corner of the top-left pixel: its cx, cy are dltcal's + 0.5, added
 * in long double and printed with 21 digits, so that reading subtracts the
 * 0.5 back exactly. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "interop/fmt.h"

typedef struct {
    const dltcal_xcamera *c;
    size_t n;
} colmap_out;

/* COLMAP's name of a lens model. */
static const char *model_name(dltcal_lensmodel m)
{
    return m == DLTCAL_LENS_PINHOLE ? "PINHOLE" : m == DLTCAL_LENS_OPENCV4 ? "OPENCV"
                                                                           : "FULL_OPENCV";
}

static void write_cameras(FILE *f, const void *ctx)
{
    const colmap_out *o = ctx;
    fprintf(f, "# Camera list with one line of data per camera:\n"
               "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
               "# Number of cameras: %zu\n", o->n);
    for (size_t i = 0; i < o->n; i++) {
        const dltcal_lens *l = &o->c[i].lens;
        double d[8];
        const int nd = l->lensmodel == DLTCAL_LENS_PINHOLE  ? 0
                       : l->lensmodel == DLTCAL_LENS_OPENCV4 ? 4 : 8;
        dltcal__fmt_dist(l, d);
        fprintf(f, "%zu %s %u %u %.17g %.17g %.21Lg %.21Lg", i + 1, model_name(l->lensmodel),
                o->c[i].imagersize[0], o->c[i].imagersize[1], l->p[0], l->p[1],
                (long double)l->p[2] + 0.5L, (long double)l->p[3] + 0.5L);
        for (int k = 0; k < nd; k++)
            fprintf(f, " %.17g", d[k]);
        fputc('\n', f);
    }
}

/* The unit quaternion (w >= 0) of a Rodrigues vector. */
static void quaternion(const double r[3], double q[4])
{
    const double th = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double s = th > 0 ? sin(th / 2) / th : 0.5;
    q[0] = cos(th / 2);
    for (int k = 0; k < 3; k++)
        q[1 + k] = s * r[k];
    if (q[0] < 0)
        for (int k = 0; k < 4; k++)
            q[k] = -q[k];
}

static void write_images(FILE *f, const void *ctx)
{
    const colmap_out *o = ctx;
    fprintf(f, "# Image list with two lines of data per image:\n"
               "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
               "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
               "# Number of images: %zu, mean observations per image: 0\n", o->n);
    for (size_t i = 0; i < o->n; i++) {
        const double *rt = o->c[i].rt;
        double q[4];
        quaternion(rt, q);
        fprintf(f, "%zu %.17g %.17g %.17g %.17g %.17g %.17g %.17g %zu %s\n\n", i + 1, q[0],
                q[1], q[2], q[3], rt[3], rt[4], rt[5], i + 1, o->c[i].name);
    }
}

/* The names COLMAP's readers split on white space. */
static int check_names(const dltcal_xcamera *c, size_t n, dltcal_error *err)
{
    for (size_t i = 0; i < n; i++)
        if (!c[i].name[0] || strpbrk(c[i].name, " \t\r\n\v\f"))
            return dltcal__fail(err, DLTCAL_EINVAL, "colmap", 0,
                                "camera %zu: an image NAME must be one word, not '%s'",
                                i + 1, c[i].name);
    return DLTCAL_OK;
}

int dltcal_colmap_write(const char *cameras_path, const char *images_path,
                        size_t n, const dltcal_xcamera *c, dltcal_error *err)
{
    const unsigned lenses = DLTCAL__LENSBIT(DLTCAL_LENS_PINHOLE) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV4) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV5) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV8);
    int st = dltcal__fmt_check(c, n, (size_t)-1, lenses, "colmap", DLTCAL__NAMES_NONE, err);
    if (st == DLTCAL_OK)
        st = check_names(c, n, err);
    if (st != DLTCAL_OK)
        return st;
    const colmap_out o = {c, n};
    dltcal_file_batch b = {0}; /* both files or neither */
    st = dltcal__fmt_write_batch(&b, cameras_path, write_cameras, &o, err);
    if (st == DLTCAL_OK)
        st = dltcal__fmt_write_batch(&b, images_path, write_images, &o, err);
    if (st == DLTCAL_OK)
        st = dltcal_file_batch_commit(&b, err);
    dltcal_file_batch_abort(&b);
    return st;
}
