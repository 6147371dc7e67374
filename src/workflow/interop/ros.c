/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt_ros.c: ROS camera_info YAML (the fields of
 * camera_calibration_parsers' parse_yml.cpp). */
#include <stdlib.h>
#include <string.h>

#include "interop/fmt.h"

/* One matrix as camera_calibration_parsers writes it. */
static void matrix(FILE *f, const char *name, int rows, int cols, const double *x)
{
    fprintf(f, "%s:\n  rows: %d\n  cols: %d\n  data: [", name, rows, cols);
    for (int k = 0; k < rows * cols; k++) {
        fputs(k ? ", " : "", f);
        dltcal__fmt_float(f, x[k]);
    }
    fputs("]\n", f);
}

static void write_ros(FILE *f, const void *ctx)
{
    const dltcal_xcamera *c = ctx;
    const double *p = c->lens.p;
    const double K[9] = {p[0], 0, p[2], 0, p[1], p[3], 0, 0, 1};
    const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double P[12] = {p[0], 0, p[2], 0, 0, p[1], p[3], 0, 0, 0, 1, 0};
    const int rational = c->lens.lensmodel == DLTCAL_LENS_OPENCV8;
    double d[8];
    dltcal__fmt_dist(&c->lens, d);
    fprintf(f, "image_width: %u\nimage_height: %u\ncamera_name: ", c->imagersize[0],
            c->imagersize[1]);
    (void)dltcal__quote_put(f, DLTCAL_QUOTE_YAML, c->name[0] ? c->name : "camera");
    fputc('\n', f);
    matrix(f, "camera_matrix", 3, 3, K);
    fprintf(f, "distortion_model: %s\n", rational ? "rational_polynomial" : "plumb_bob");
    matrix(f, "distortion_coefficients", 1, rational ? 8 : 5, d);
    matrix(f, "rectification_matrix", 3, 3, R);
    matrix(f, "projection_matrix", 3, 4, P);
}

int dltcal_ros_write(const char *path, const dltcal_xcamera *c, dltcal_error *err)
{
    const unsigned lenses = DLTCAL__LENSBIT(DLTCAL_LENS_PINHOLE) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV4) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV5) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV8);
    int st = dltcal__fmt_check(c, 1, 1, lenses, "ros", DLTCAL_QUOTE_YAML, err);
    return st != DLTCAL_OK ? st : dltcal__fmt_write(path, write_ros, c, err);
}

/* The camera of a camera_info document. */
static int read_ros(dltcal__yaml *y, dltcal_xcamera *c, dltcal_error *err)
{
    yaml_node_t *root = dltcal__yaml_root(y), *model, *name;
    int st = dltcal__yaml_get(y, root, "distortion_model", 1, &model, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_get(y, root, "camera_name", 0, &name, err);
    if (st == DLTCAL_OK)
        st = dltcal__cv_read(y, root, c, err);
    if (st != DLTCAL_OK)
        return st;
    dltcal__fmt_smallest(&c->lens); /* plumb_bob has 5, whatever the lens */
    const char *m = dltcal__yaml_text(model);
    const int nd = dltcal_lensmodel_nparams(c->lens.lensmodel) - 4;
    const int ok = m && (strcmp(m, "plumb_bob") == 0 ? nd <= 5
                         : strcmp(m, "rational_polynomial") == 0);
    if (!ok)
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, y->name, dltcal__yaml_line(model),
                            "distortion_model '%s': dltcal reads plumb_bob and "
                            "rational_polynomial", m ? m : "?");
    if (dltcal__yaml_text(name))
        snprintf(c->name, sizeof c->name, "%s", dltcal__yaml_text(name));
    return DLTCAL_OK;
}

int dltcal_ros_read(const char *path, size_t *n, dltcal_xcamera **c, dltcal_error *err)
{
    return dltcal__fmt_read_done(path, dltcal__yaml_import_one(path, read_ros, c, n, err), c,
                                 n, err);
}
