/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt_opencv.c: OpenCV's FileStorage camera files (the fields its
 * samples/cpp/calibration.cpp writes), YAML and XML out, YAML in (the XML
 * reader is fmt_opencv_xml.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "interop/fmt.h"

typedef struct {
    const dltcal_xcamera *c;
    double rms;
    int xml;
} cv_out;

/* The number of distortion coefficients OpenCV gets for a lens model. */
static int ncoefs(dltcal_lensmodel m)
{
    return m == DLTCAL_LENS_OPENCV8 ? 8 : m == DLTCAL_LENS_OPENCV5 ? 5 : 4;
}

/* One matrix in YAML or XML. */
static void matrix(FILE *f, int xml, const char *name, int rows, int cols, const double *x)
{
    if (xml)
        fprintf(f, "<%s type_id=\"opencv-matrix\">\n  <rows>%d</rows>\n  <cols>%d</cols>\n"
                   "  <dt>d</dt>\n  <data>\n   ",
                name, rows, cols);
    else
        fprintf(f, "%s: !!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: d\n   data: [",
                name, rows, cols);
    for (int k = 0; k < rows * cols; k++)
        fprintf(f, "%s%.17g", xml ? " " : k == 0 ? "" : ", ", x[k]);
    fprintf(f, xml ? "</data></%s>\n" : "]\n", name);
}

static void write_cv(FILE *f, const void *ctx)
{
    const cv_out *o = ctx;
    const double *p = o->c->lens.p;
    const double K[9] = {p[0], 0, p[2], 0, p[1], p[3], 0, 0, 1};
    double d[8];
    dltcal__fmt_dist(&o->c->lens, d);
    if (o->xml)
        fprintf(f, "<?xml version=\"1.0\"?>\n<opencv_storage>\n"
                   "<image_width>%u</image_width>\n<image_height>%u</image_height>\n",
                o->c->imagersize[0], o->c->imagersize[1]);
    else
        fprintf(f, "%%YAML 1.1\n---\nimage_width: %u\nimage_height: %u\n",
                o->c->imagersize[0], o->c->imagersize[1]);
    matrix(f, o->xml, "camera_matrix", 3, 3, K);
    matrix(f, o->xml, "distortion_coefficients", ncoefs(o->c->lens.lensmodel), 1, d);
    if (isfinite(o->rms))
        fprintf(f, o->xml ? "<avg_reprojection_error>%.17g</avg_reprojection_error>\n"
                          : "avg_reprojection_error: %.17g\n",
                o->rms);
    if (o->xml)
        fputs("</opencv_storage>\n", f);
}

int dltcal_opencv_write(const char *path, const dltcal_xcamera *c, double rms,
                        int xml, dltcal_error *err)
{
    const unsigned lenses = DLTCAL__LENSBIT(DLTCAL_LENS_PINHOLE) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV4) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV5) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV8);
    int st = dltcal__fmt_check(c, 1, 1, lenses, xml ? "opencv-xml" : "opencv",
                               DLTCAL__NAMES_NONE, err);
    if (st != DLTCAL_OK)
        return st;
    if (!isnan(rms) && !(rms >= 0 && isfinite(rms)))
        return dltcal__fail(err, DLTCAL_EINVAL, "opencv", 0, "a bad RMS %g", rms);
    const cv_out o = {c, rms, xml != 0};
    return dltcal__fmt_write(path, write_cv, &o, err);
}

int dltcal__yaml_size(dltcal__yaml *y, yaml_node_t *node, const char *what,
                      unsigned *size, dltcal_error *err)
{
    double x;
    int st = dltcal__yaml_number(y, node, what, &x, err);
    if (st == DLTCAL_OK && !(x >= 1 && x <= 1e9 && x == (unsigned)x))
        st = dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(node),
                          "%s: not a positive whole number", what);
    if (st == DLTCAL_OK)
        *size = (unsigned)x;
    return st;
}

/* A matrix field: rows, cols and data (rows * cols numbers) into x[max]. */
static int read_matrix(dltcal__yaml *y, yaml_node_t *root, const char *key, double *x,
                       size_t max, size_t *n, dltcal_error *err)
{
    yaml_node_t *m, *r, *cl, *d;
    unsigned rows, cols;
    int st = dltcal__yaml_get(y, root, key, 1, &m, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_get(y, m, "rows", 1, &r, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_get(y, m, "cols", 1, &cl, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_get(y, m, "data", 1, &d, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_size(y, r, "rows", &rows, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_size(y, cl, "cols", &cols, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_numbers(y, d, key, x, max, n, err);
    if (st == DLTCAL_OK && (size_t)rows * cols != *n)
        st = dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(d),
                          "%s: %u x %u, but %zu numbers", key, rows, cols, *n);
    return st;
}

int dltcal__cv_camera(const char *name, long lk, const double K[9], size_t nk, long ld,
                      const double *d, size_t nd, dltcal_xcamera *c, dltcal_error *err)
{
    if (nk != 9 || K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1)
        return dltcal__fail(err, DLTCAL_EPARSE, name, lk,
                            "camera_matrix: not [fx s cx; 0 fy cy; 0 0 1]");
    const double k[4] = {K[0], K[4], K[2], K[5]};
    if (dltcal__fmt_lens(&c->lens, k, d, nd, 1) != DLTCAL_OK)
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, name, ld,
                            "distortion_coefficients: %zu of them (dltcal reads 0, 4, 5 "
                            "or 8%s)", nd, nd == 12 || nd == 14 ? "; no dltcal lens model "
                            "has OpenCV's thin-prism or tilt terms" : "");
    dltcal__fmt_skew(&c->lens, K[1]);
    return DLTCAL_OK;
}

int dltcal__cv_read(dltcal__yaml *y, yaml_node_t *root, dltcal_xcamera *c,
                    dltcal_error *err)
{
    yaml_node_t *w, *h;
    double K[9], d[DLTCAL__CV_MAXDIST];
    size_t nk, nd;
    int st = dltcal__yaml_get(y, root, "image_width", 1, &w, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_get(y, root, "image_height", 1, &h, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_size(y, w, "image_width", &c->imagersize[0], err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_size(y, h, "image_height", &c->imagersize[1], err);
    if (st == DLTCAL_OK)
        st = read_matrix(y, root, "camera_matrix", K, 9, &nk, err);
    if (st == DLTCAL_OK)
        st = read_matrix(y, root, "distortion_coefficients", d, DLTCAL__CV_MAXDIST, &nd,
                         err);
    if (st != DLTCAL_OK)
        return st;
    const long line = dltcal__yaml_line(root);
    return dltcal__cv_camera(y->name, line, K, nk, line, d, nd, c, err);
}

static int read_cv(dltcal__yaml *y, dltcal_xcamera *cam, dltcal_error *err)
{
    return dltcal__cv_read(y, dltcal__yaml_root(y), cam, err);
}

/* The camera of an OpenCV file's text, XML or YAML by its content. */
static int read_text(char *text, size_t len, const char *name, dltcal_xcamera *cam,
                     dltcal_error *err)
{
    if (dltcal__cvxml_is(text))
        return dltcal__cvxml_read(text, name, cam, err);
    dltcal__yaml y;
    int st = dltcal__yaml_load_cv(&y, text, len, name, err);
    if (st != DLTCAL_OK)
        return st;
    st = read_cv(&y, cam, err);
    dltcal__yaml_free(&y);
    return st;
}

int dltcal_opencv_read(const char *path, size_t *n, dltcal_xcamera **c,
                       dltcal_error *err)
{
    char *text;
    size_t len;
    const char *name;
    *c = NULL;
    *n = 0;
    int st = dltcal__fmt_slurp(path, &text, &len, &name, err);
    if (st != DLTCAL_OK)
        return st;
    dltcal_xcamera *cam = calloc(1, sizeof *cam);
    st = cam ? read_text(text, len, name, cam, err)
             : dltcal__fail(err, DLTCAL_ENOMEM, name, 0, "out of memory");
    free(text);
    *c = cam;
    *n = cam ? 1 : 0;
    return dltcal__fmt_read_done(path, st, c, n, err);
}
