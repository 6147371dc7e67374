/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt_kalibr.c: Kalibr's camchain YAML (the fields of kalibr_common's
 * ConfigReader.py: pinhole-radtan cameras, T_cn_cnm1 between them). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "interop/fmt.h"

typedef struct {
    const dltcal_xcamera *c;
    size_t n;
} kalibr_out;

/* x_b = R x_a + t for the transform from camera a to camera b (both
 * world to camera). */
static void relative(const double rta[6], const double rtb[6], double R[3][3],
                     double t[3])
{
    double Ra[3][3], Rb[3][3];
    dltcal_rodrigues_to_matrix(rta, Ra);
    dltcal_rodrigues_to_matrix(rtb, Rb);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            R[i][j] = Rb[i][0] * Ra[j][0] + Rb[i][1] * Ra[j][1] + Rb[i][2] * Ra[j][2];
        t[i] = rtb[3 + i];
    }
    for (int i = 0; i < 3; i++)
        t[i] -= R[i][0] * rta[3] + R[i][1] * rta[4] + R[i][2] * rta[5];
}

/* [a, b, ...] of floats, then a newline. */
static void list(FILE *f, const double *x, int n)
{
    fputc('[', f);
    for (int k = 0; k < n; k++) {
        fputs(k ? ", " : "", f);
        dltcal__fmt_float(f, x[k]);
    }
    fputs("]\n", f);
}

static void write_kalibr(FILE *f, const void *ctx)
{
    const kalibr_out *o = ctx;
    for (size_t i = 0; i < o->n; i++) {
        const dltcal_xcamera *c = &o->c[i];
        double d[8], R[3][3], t[3];
        dltcal__fmt_dist(&c->lens, d);
        fprintf(f, "cam%zu:\n", i);
        if (i > 0) {
            relative(o->c[i - 1].rt, c->rt, R, t);
            fputs("  T_cn_cnm1:\n", f);
            for (int r = 0; r < 3; r++) {
                const double row[4] = {R[r][0], R[r][1], R[r][2], t[r]};
                fputs("  - ", f);
                list(f, row, 4);
            }
            fputs("  - [0.0, 0.0, 0.0, 1.0]\n", f);
        }
        fputs("  camera_model: pinhole\n  intrinsics: ", f);
        list(f, c->lens.p, 4);
        fputs("  distortion_model: radtan\n  distortion_coeffs: ", f);
        list(f, d, 4);
        fprintf(f, "  resolution: [%u, %u]\n  rostopic: /cam%zu/image_raw\n",
                c->imagersize[0], c->imagersize[1], i);
    }
}

int dltcal_kalibr_write(const char *path, size_t n, const dltcal_xcamera *c,
                        dltcal_error *err)
{
    const unsigned lenses = DLTCAL__LENSBIT(DLTCAL_LENS_PINHOLE) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV4);
    int st = dltcal__fmt_check(c, n, (size_t)-1, lenses, "kalibr (pinhole-radtan)",
                               DLTCAL__NAMES_NONE, err);
    const kalibr_out o = {c, n};
    return st != DLTCAL_OK ? st : dltcal__fmt_write(path, write_kalibr, &o, err);
}

/* Camera b's pose from camera a's and T_cn_cnm1 (x_b = R x_a + t). */
static int chain(dltcal__yaml *y, yaml_node_t *node, const double rta[6], double rtb[6],
                 dltcal_error *err)
{
    double T[16], R[3][3];
    size_t n;
    int st = dltcal__yaml_numbers(y, node, "T_cn_cnm1", T, 16, &n, err);
    if (st != DLTCAL_OK)
        return st;
    double worst = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double dot = T[4 * i] * T[4 * j] + T[4 * i + 1] * T[4 * j + 1] +
                         T[4 * i + 2] * T[4 * j + 2];
            worst = fmax(worst, fabs(dot - (i == j)));
        }
    const double det = T[0] * (T[5] * T[10] - T[6] * T[9]) - T[1] * (T[4] * T[10] - T[6] * T[8]) +
                       T[2] * (T[4] * T[9] - T[5] * T[8]);
    if (n != 16 || T[12] != 0 || T[13] != 0 || T[14] != 0 || T[15] != 1 || !(worst <= 1e-9))
        return dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(node),
                            "T_cn_cnm1: not a 4x4 rigid transform");
    if (!(det > 0))
        return dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(node),
                            "T_cn_cnm1: a reflection (det %.3g), not a rotation", det);
    double Ra[3][3], Rb[3][3];
    dltcal_rodrigues_to_matrix(rta, Ra);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            R[i][j] = T[4 * i + j];
            Rb[i][j] = T[4 * i] * Ra[0][j] + T[4 * i + 1] * Ra[1][j] + T[4 * i + 2] * Ra[2][j];
        }
        rtb[3 + i] = R[i][0] * rta[3] + R[i][1] * rta[4] + R[i][2] * rta[5] + T[4 * i + 3];
    }
    dltcal_matrix_to_rodrigues(Rb, rtb);
    return DLTCAL_OK;
}

/* A scalar field that must be text. */
static int expect(dltcal__yaml *y, yaml_node_t *cam, const char *key, const char *want,
                  dltcal_error *err)
{
    yaml_node_t *v;
    int st = dltcal__yaml_get(y, cam, key, 1, &v, err);
    const char *t = dltcal__yaml_text(v);
    if (st == DLTCAL_OK && (!t || strcmp(t, want) != 0))
        st = dltcal__fail(err, DLTCAL_EUNSUPPORTED, y->name, dltcal__yaml_line(v),
                          "%s '%s': dltcal reads %s only", key, t ? t : "?", want);
    return st;
}

/* One camI mapping into c (prev: the camera before, NULL for cam0). */
static int read_cam(dltcal__yaml *y, yaml_node_t *cam, const dltcal_xcamera *prev,
                    dltcal_xcamera *c, dltcal_error *err)
{
    yaml_node_t *in, *di, *re, *T = NULL;
    double k[4], d[4], wh[2];
    size_t nk = 0, nd = 0, nr = 0;
    int st = expect(y, cam, "camera_model", "pinhole", err);
    if (st == DLTCAL_OK)
        st = expect(y, cam, "distortion_model", "radtan", err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_get(y, cam, "intrinsics", 1, &in, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_get(y, cam, "distortion_coeffs", 1, &di, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_get(y, cam, "resolution", 1, &re, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_get(y, cam, "T_cn_cnm1", prev != NULL, &T, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_numbers(y, in, "intrinsics", k, 4, &nk, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_numbers(y, di, "distortion_coeffs", d, 4, &nd, err);
    if (st == DLTCAL_OK)
        st = dltcal__yaml_numbers(y, re, "resolution", wh, 2, &nr, err);
    if (st == DLTCAL_OK && (nk != 4 || nd != 4 || nr != 2 || !(wh[0] >= 1 && wh[1] >= 1) ||
                            wh[0] > 1e9 || wh[1] > 1e9 || wh[0] != floor(wh[0]) ||
                            wh[1] != floor(wh[1])))
        st = dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(cam),
                          "expected 4 intrinsics, 4 distortion_coeffs, a resolution");
    if (st == DLTCAL_OK && prev)
        st = chain(y, T, prev->rt, c->rt, err);
    if (st != DLTCAL_OK)
        return st;
    dltcal__fmt_lens(&c->lens, k, d, 4, 0);
    c->imagersize[0] = (unsigned)wh[0];
    c->imagersize[1] = (unsigned)wh[1];
    return DLTCAL_OK;
}

/* A camN beyond the chain's n cameras (issue 22, item 18: cam0 and cam2
 * imported cam0 alone): named. */
static int gap(dltcal__yaml *y, size_t n, dltcal_error *err)
{
    const yaml_node_t *root = dltcal__yaml_root(y);
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start;
         p < root->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(&y->doc, p->key);
        const char *t = dltcal__yaml_text(k);
        if (!t || strncmp(t, "cam", 3) != 0 || !t[3] ||
            strspn(t + 3, "0123456789") != strlen(t + 3) || strlen(t + 3) > 9 ||
            strtoul(t + 3, NULL, 10) < n)
            continue;
        return dltcal__fail(err, DLTCAL_EPARSE, y->name, dltcal__yaml_line(k),
                            "%s, but no cam%zu: Kalibr's chain relates each camera to the "
                            "one before (T_cn_cnm1), so none can be missing", t, n);
    }
    return DLTCAL_OK;
}

/* cam0, cam1, ... of the document, until one is missing; a camN after
 * that is an error. */
static int read_chain(dltcal__yaml *y, dltcal_xcamera **c, size_t *n, dltcal_error *err)
{
    size_t cap = 0;
    for (;;) {
        char key[32];
        yaml_node_t *cam;
        snprintf(key, sizeof key, "cam%zu", *n);
        int st = dltcal__yaml_get(y, dltcal__yaml_root(y), key, *n == 0, &cam, err);
        if (st == DLTCAL_OK && !cam)
            return gap(y, *n, err);
        if (st != DLTCAL_OK)
            return st;
        dltcal_xcamera *x = dltcal__fmt_push(c, n, &cap);
        if (!x)
            return dltcal__fail(err, DLTCAL_ENOMEM, y->name, 0, "out of memory");
        snprintf(x->name, sizeof x->name, "%s", key);
        st = read_cam(y, cam, *n > 1 ? &(*c)[*n - 2] : NULL, x, err);
        if (st != DLTCAL_OK)
            return st;
    }
}

int dltcal_kalibr_read(const char *path, size_t *n, dltcal_xcamera **c,
                       dltcal_error *err)
{
    dltcal__yaml y;
    *c = NULL;
    *n = 0;
    int st = dltcal__yaml_read(path, &y, err);
    if (st != DLTCAL_OK)
        return st;
    st = read_chain(&y, c, n, err);
    dltcal__yaml_free(&y);
    return dltcal__fmt_read_done(path, st, c, n, err);
}
