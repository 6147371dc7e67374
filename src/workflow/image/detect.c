/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* detect.c: AprilTag detection with libapriltag; images read by mrcal's
 * loader (FreeImage: PNG, JPEG, PGM, ...) or AprilTag's own JPEG decoder.
 * Compiled as C11: mrcal-image.h uses anonymous unions. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/common/pjpeg.h>
#include <apriltag/common/zarray.h>
/* mrcal-image.h defines its crop helpers as global functions in every file
 * that includes it: give them the internal prefix, so that nothing outside
 * dltcal_* and dltcal__* is global in the library. */
#define mrcal_image_uint8_crop dltcal__mrcal_image_uint8_crop
#define mrcal_image_uint16_crop dltcal__mrcal_image_uint16_crop
#define mrcal_image_bgr_crop dltcal__mrcal_image_bgr_crop
#include <mrcal/mrcal-image.h>

#include "image/image.h"

/* The families, from the one list: libapriltag's constructor and
 * destructor of each (declared here as its tag*.h headers declare them, so
 * that the list is not written again as #includes), then the table. */
#define DECLARE_(f)                                                            \
    apriltag_family_t *f##_create(void);                                       \
    void f##_destroy(apriltag_family_t *tf);
DLTCAL_TAG_FAMILY_LIST(DECLARE_)
#undef DECLARE_
#define ROW_(f) {#f, f##_create, f##_destroy},
static const struct {
    const char *name;
    apriltag_family_t *(*create)(void);
    void (*destroy)(apriltag_family_t *);
} families[] = {DLTCAL_TAG_FAMILY_LIST(ROW_)};
#undef ROW_
#define NFAMILIES (sizeof families / sizeof families[0])

const char *dltcal_tag_family_name(size_t i)
{
    return i < NFAMILIES ? families[i].name : NULL;
}

/* The known families, "tag36h11, tag36h10, ...", for a message. */
static void family_list(char *out, size_t size)
{
    size_t at = 0;
    out[0] = 0;
    for (size_t i = 0; i < NFAMILIES && at < size; i++)
        at += (size_t)snprintf(out + at, size - at, "%s%s", i ? ", " : "",
                               families[i].name);
}

struct dltcal_detector {
    apriltag_detector_t *td;
    apriltag_family_t *tf;
    int family;
    int apriltag_jpeg;
    unsigned long max_pixels;
    double decimate;
};

void dltcal_detector_free(dltcal_detector *d)
{
    if (!d)
        return;
    if (d->td)
        apriltag_detector_destroy(d->td);
    if (d->tf)
        families[d->family].destroy(d->tf);
    free(d);
}

int dltcal_detector_create(const dltcal_detect_options *opt,
                           dltcal_detector **out, dltcal_error *err)
{
    static const dltcal_detect_options defaults;
    if (!opt)
        opt = &defaults;
    *out = NULL;
    const char *name = opt->family ? opt->family : families[0].name;
    int family = -1;
    for (size_t i = 0; i < NFAMILIES; i++)
        if (strcmp(families[i].name, name) == 0)
            family = (int)i;
    if (family < 0) {
        char known[256];
        family_list(known, sizeof known);
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, "detect", 0,
                            "unknown tag family '%s' (%s)", name, known);
    }
    if (opt->decimate != 0 && !(opt->decimate >= 1))
        return dltcal__fail(err, DLTCAL_EINVAL, "detect", 0, "decimate must be 1 or more");
    if (opt->threads < 0 || opt->threads > DLTCAL_MAX_THREADS || opt->max_hamming < 0 ||
        opt->max_hamming > 3)
        return dltcal__fail(err, DLTCAL_EINVAL, "detect", 0,
                            "threads must be 0 to %d and max_hamming 0 to 3",
                            DLTCAL_MAX_THREADS);
    dltcal_detector *d = calloc(1, sizeof *d);
    if (!d)
        return dltcal__fail(err, DLTCAL_ENOMEM, "detect", 0, "out of memory");
    d->family = family;
    d->apriltag_jpeg = opt->apriltag_jpeg;
    d->max_pixels = opt->max_pixels ? opt->max_pixels : DLTCAL_MAX_IMAGE_PIXELS;
    d->decimate = opt->decimate ? opt->decimate : 1.0;
    d->td = apriltag_detector_create();
    d->tf = families[family].create();
    if (!d->td || !d->tf) {
        dltcal_detector_free(d);
        return dltcal__fail(err, DLTCAL_ENOMEM, "detect", 0, "out of memory");
    }
    apriltag_detector_add_family_bits(d->td, d->tf, opt->max_hamming ? opt->max_hamming : 1);
    d->td->quad_decimate = (float)(opt->decimate ? opt->decimate : 1.0);
    d->td->quad_sigma = (float)opt->blur;
    d->td->nthreads = opt->threads ? opt->threads : 1;
    d->td->refine_edges = !opt->no_refine_edges;
    *out = d;
    return DLTCAL_OK;
}

static int is_jpeg(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot && (!strcasecmp(dot, ".jpg") || !strcasecmp(dot, ".jpeg"));
}

/* Whether a w x h image is one the detector takes. */
static int size_ok(const dltcal_detector *d, unsigned long w, unsigned long h,
                   const char *path, dltcal_error *err)
{
    if (h != 0 && w > d->max_pixels / h)
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, path, 0,
                            "%lu x %lu pixels: more than the %lu this detector reads "
                            "(dltcal_detect_options.max_pixels)", w, h, d->max_pixels);
    if ((double)w / d->decimate < DLTCAL_MIN_IMAGE_SIDE ||
        (double)h / d->decimate < DLTCAL_MIN_IMAGE_SIDE)
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, path, 0,
                            "%lu x %lu pixels%s: too small for the detector (it needs "
                            "%d on each side)", w, h,
                            d->decimate > 1 ? " after the decimation" : "",
                            DLTCAL_MIN_IMAGE_SIDE);
    return DLTCAL_OK;
}

/* The image as AprilTag's 8-bit grey in *out, if it is a regular file of
 * a size the detector takes (checked from its header first, so that a
 * huge claimed size is refused before anything is allocated). Returns
 * DLTCAL_OK, DLTCAL_EIO, DLTCAL_EUNSUPPORTED or DLTCAL_ENOMEM. */
static int load(const dltcal_detector *d, const char *path, image_u8_t **out,
                dltcal_error *err)
{
    struct stat st;
    unsigned long w, h;
    dltcal_error ignored = {0};
    if (stat(path, &st) != 0)
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot open: %s", strerror(errno));
    if (!S_ISREG(st.st_mode))
        return dltcal__fail(err, DLTCAL_EIO, path, 0,
                            "not a regular file: images are read from files only");
    if (dltcal__image_header(path, &w, &h, &ignored) == DLTCAL_OK &&
        size_ok(d, w, h, path, err) != DLTCAL_OK)
        return DLTCAL_EUNSUPPORTED;
    if (d->apriltag_jpeg && is_jpeg(path)) {
        int e = 0;
        pjpeg_t *pj = pjpeg_create_from_file(path, 0, &e);
        if (!pj)
            return dltcal__fail(err, DLTCAL_EIO, path, 0,
                           "AprilTag's JPEG decoder failed (error %d)", e);
        *out = pjpeg_to_u8_baseline(pj);
        pjpeg_destroy(pj);
        if (!*out)
            return dltcal__fail(err, DLTCAL_EIO, path, 0, "AprilTag's JPEG decoder failed");
        if (size_ok(d, (*out)->width, (*out)->height, path, err) != DLTCAL_OK) {
            image_u8_destroy(*out);
            *out = NULL;
            return DLTCAL_EUNSUPPORTED;
        }
        return DLTCAL_OK;
    }
    mrcal_image_uint8_t img;
    if (!mrcal_image_uint8_load(&img, path))
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot decode the image (PNG, JPEG or PGM)");
    if (size_ok(d, (unsigned long)img.width, (unsigned long)img.height, path, err)) {
        free(img.data);
        return DLTCAL_EUNSUPPORTED;
    }
    image_u8_t *im = image_u8_create((unsigned)img.width, (unsigned)img.height);
    if (im)
        for (int y = 0; y < img.height; y++)
            memcpy(im->buf + (size_t)y * (size_t)im->stride,
                   (const unsigned char *)img.data + (size_t)y * (size_t)img.stride,
                   (size_t)img.width);
    free(img.data);
    if (!im)
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    *out = im;
    return DLTCAL_OK;
}

int dltcal_detector_detect(dltcal_detector *d, const char *path, dltcal_tag_image *out,
                           dltcal_error *err)
{
    memset(out, 0, sizeof *out);
    image_u8_t *im = NULL;
    int st = load(d, path, &im, err);
    if (st != DLTCAL_OK)
        return st;
    zarray_t *found = apriltag_detector_detect(d->td, im);
    image_u8_destroy(im);
    int n = found ? zarray_size(found) : 0;
    out->path = dltcal__strdup(path);
    out->tags = n ? calloc((size_t)n, sizeof *out->tags) : NULL;
    if (!out->path || (n && !out->tags)) {
        if (found)
            apriltag_detections_destroy(found);
        dltcal_tag_image_free(out);
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    }
    const double s = DLTCAL_APRILTAG_OFFSET;
    for (int i = 0; i < n; i++) {
        apriltag_detection_t *det;
        zarray_get(found, i, &det);
        dltcal_tag *t = &out->tags[i];
        t->id = det->id;
        t->hamming = det->hamming;
        t->margin = det->decision_margin;
        t->centre.u = det->c[0] - s;
        t->centre.v = det->c[1] - s;
        for (int c = 0; c < 4; c++) {
            t->p[c].u = det->p[c][0] - s;
            t->p[c].v = det->p[c][1] - s;
        }
    }
    out->ntags = (size_t)n;
    if (found)
        apriltag_detections_destroy(found);
    return DLTCAL_OK;
}
