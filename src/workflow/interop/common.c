/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt_common.c: what the other programs' camera files share: the camera
 * of an mrcal model and back, the checks before writing, writing in the C
 * locale, the lens of a list of coefficients. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "interop/fmt.h"

int dltcal_xcamera_from_model(const dltcal_model *m, const char *name,
                              dltcal_xcamera *c, dltcal_error *err)
{
    dltcal_pose pose;
    memset(c, 0, sizeof *c);
    if (dltcal_model_to_lens(m, &c->lens, &pose) != DLTCAL_OK)
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, name ? name : "model", 0,
                            "%s is not one of the lens models dltcal supports",
                            m->lensmodel);
    memcpy(c->rt, m->extrinsics, sizeof c->rt);
    c->imagersize[0] = m->imagersize[0];
    c->imagersize[1] = m->imagersize[1];
    snprintf(c->name, sizeof c->name, "%s", name ? name : "");
    return DLTCAL_OK;
}

int dltcal_xcamera_to_model(const dltcal_xcamera *c, dltcal_model *m, dltcal_error *err)
{
    const char *lname = dltcal_lensmodel_name(c->lens.lensmodel);
    memset(m, 0, sizeof *m);
    if (!lname)
        return dltcal__fail(err, DLTCAL_EINVAL, c->name, 0, "an unknown lens model");
    if (c->lens.p[DLTCAL_PARAM_SKEW] != 0)
        return dltcal__fail(err, DLTCAL_EUNSUPPORTED, c->name, 0,
                            "a skew of %.17g has no place in mrcal's models",
                            c->lens.p[DLTCAL_PARAM_SKEW]);
    const int n = dltcal_lensmodel_nparams(c->lens.lensmodel);
    m->intrinsics = malloc((size_t)n * sizeof *m->intrinsics);
    if (!m->intrinsics)
        return dltcal__fail(err, DLTCAL_ENOMEM, c->name, 0, "out of memory");
    memcpy(m->intrinsics, c->lens.p, (size_t)n * sizeof *m->intrinsics);
    m->nintrinsics = n;
    snprintf(m->lensmodel, sizeof m->lensmodel, "%s", lname);
    memcpy(m->extrinsics, c->rt, sizeof c->rt);
    m->imagersize[0] = c->imagersize[0];
    m->imagersize[1] = c->imagersize[1];
    return DLTCAL_OK;
}

/* The first non-finite number of c, or -1. */
static int nonfinite(const dltcal_xcamera *c)
{
    for (int k = 0; k < DLTCAL_NPARAMS; k++)
        if (!isfinite(c->lens.p[k]))
            return k;
    for (int k = 0; k < 6; k++)
        if (!isfinite(c->rt[k]))
            return DLTCAL_NPARAMS + k;
    return -1;
}

/* 1 if c's name can be written as names says. */
static int name_fits(const char *name, int names)
{
    size_t need;
    if (names == DLTCAL__NAMES_NONE)
        return 1;
    return dltcal_quote((dltcal_quote_lang)names, name, strlen(name), NULL, 0, &need) !=
           DLTCAL_EUNSUPPORTED;
}

int dltcal__fmt_check(const dltcal_xcamera *c, size_t n, size_t maxn, unsigned lenses,
                      const char *fmt, int names, dltcal_error *err)
{
    if (n < 1 || n > maxn)
        return dltcal__fail(err, DLTCAL_EINVAL, fmt, 0,
                            "holds %s camera%s; %zu given", maxn == 1 ? "one" : "1 or more",
                            maxn == 1 ? "" : "s", n);
    for (size_t i = 0; i < n; i++) {
        const char *lname = dltcal_lensmodel_name(c[i].lens.lensmodel);
        int k = nonfinite(&c[i]);
        if (k >= 0)
            return dltcal__fail(err, DLTCAL_EINVAL, fmt, 0, "%s: a non-finite %s", c[i].name,
                                k < DLTCAL_NPARAMS ? dltcal_param_name(k) : "pose");
        if (c[i].lens.p[DLTCAL_PARAM_SKEW] != 0)
            return dltcal__fail(err, DLTCAL_EUNSUPPORTED, fmt, 0,
                                "%s: a skew of %.17g cannot be written exactly "
                                "(the format's camera matrix has no skew)",
                                c[i].name, c[i].lens.p[DLTCAL_PARAM_SKEW]);
        if (!lname || !(lenses & DLTCAL__LENSBIT(c[i].lens.lensmodel)))
            return dltcal__fail(err, DLTCAL_EUNSUPPORTED, fmt, 0,
                                "%s: the format has no lens model like %s", c[i].name,
                                lname ? lname : "this one");
        if (dltcal__fmt_control(c[i].name))
            return dltcal__fail(err, DLTCAL_EINVAL, fmt, 0,
                                "camera %zu: a control character in its name", i + 1);
        if (!name_fits(c[i].name, names))
            return dltcal__fail(err, DLTCAL_EUNSUPPORTED, fmt, 0,
                                "camera %zu: the format cannot hold its name '%s' (it "
                                "holds UTF-8 text)", i + 1, c[i].name);
        if (!(c[i].lens.p[DLTCAL_PARAM_FX] > 0) || !(c[i].lens.p[DLTCAL_PARAM_FY] > 0))
            return dltcal__fail(err, DLTCAL_EINVAL, fmt, 0,
                                "%s: fx %.17g, fy %.17g: a focal length must be positive",
                                c[i].name, c[i].lens.p[DLTCAL_PARAM_FX],
                                c[i].lens.p[DLTCAL_PARAM_FY]);
        if (c[i].imagersize[0] == 0 || c[i].imagersize[1] == 0)
            return dltcal__fail(err, DLTCAL_EINVAL, fmt, 0, "%s: no image size", c[i].name);
    }
    return DLTCAL_OK;
}

int dltcal__fmt_control(const char *s)
{
    for (const unsigned char *u = (const unsigned char *)s; *u; u++)
        if (*u < 0x20 || *u == 0x7f || (u[0] == 0xC2 && u[1] >= 0x80 && u[1] <= 0x9F))
            return 1;
    return 0;
}

int dltcal__fmt_read_done(const char *path, int st, dltcal_xcamera **c, size_t *n,
                          dltcal_error *err)
{
    if (st == DLTCAL_OK)
        st = dltcal__fmt_read_check(path, *c, *n, err);
    if (st != DLTCAL_OK) {
        free(*c);
        *c = NULL;
        *n = 0;
    }
    return st;
}

int dltcal__fmt_read_check(const char *path, dltcal_xcamera *c, size_t n, dltcal_error *err)
{
    const char *name = strcmp(path, "-") ? path : "stdin";
    for (size_t i = 0; i < n; i++) {
        if (dltcal__fmt_control(c[i].name))
            return dltcal__fail(err, DLTCAL_EPARSE, name, 0,
                                "camera %zu: a control character in its name (a line break "
                                "or an escape sequence would reach the terminal)", i + 1);
        const double fx = c[i].lens.p[DLTCAL_PARAM_FX], fy = c[i].lens.p[DLTCAL_PARAM_FY];
        if (!(fx > 0) || !(fy > 0))
            return dltcal__fail(err, DLTCAL_EPARSE, name, 0,
                                "camera %zu (%s): fx %.17g, fy %.17g: a focal length must "
                                "be positive", i + 1, c[i].name, fx, fy);
    }
    return DLTCAL_OK;
}

void dltcal__fmt_float(FILE *f, double x)
{
    char buf[40];
    snprintf(buf, sizeof buf, "%.17g", x);
    fprintf(f, strpbrk(buf, ".eEn") ? "%s" : "%s.0", buf);
}


/* write(f, ctx) into memory, then to path (or into the batch b); in the
 * caller's locale. */
static int write_c(dltcal_file_batch *b, const char *path, dltcal__fmt_writer write,
                   const void *ctx, dltcal_error *err)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    write(f, ctx);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        free(text);
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    }
    int st = dltcal__file_put(b, path, text, len, err);
    free(text);
    return st;
}

int dltcal__fmt_write_batch(dltcal_file_batch *b, const char *path,
                            dltcal__fmt_writer write, const void *ctx, dltcal_error *err)
{
    void *saved = dltcal__locale_c();
    int st = write_c(b, path, write, ctx, err);
    dltcal__locale_restore(saved);
    return st;
}

int dltcal__fmt_write(const char *path, dltcal__fmt_writer write, const void *ctx,
                      dltcal_error *err)
{
    return dltcal__fmt_write_batch(NULL, path, write, ctx, err);
}

void dltcal__fmt_dist(const dltcal_lens *l, double d[8])
{
    const int n = dltcal_lensmodel_nparams(l->lensmodel);
    for (int k = 0; k < 8; k++)
        d[k] = 4 + k < n ? l->p[4 + k] : 0;
}

void dltcal__fmt_smallest(dltcal_lens *l)
{
    const int n = dltcal_lensmodel_nparams(l->lensmodel);
    int used = 0;
    for (int i = 4; i < n && i < 12; i++)
        if (l->p[i] != 0)
            used = i - 3;
    l->lensmodel = used == 0   ? DLTCAL_LENS_PINHOLE
                   : used <= 4 ? DLTCAL_LENS_OPENCV4
                   : used == 5 ? DLTCAL_LENS_OPENCV5
                               : DLTCAL_LENS_OPENCV8;
}

void dltcal__fmt_skew(dltcal_lens *l, double s)
{
    l->p[DLTCAL_PARAM_SKEW] = s == 0 ? 0.0 : s;
}

int dltcal__fmt_lens(dltcal_lens *l, const double k[4], const double *d, size_t nd,
                     int by_count)
{
    if (nd != 0 && nd != 4 && nd != 5 && nd != 8)
        return DLTCAL_EUNSUPPORTED;
    memset(l, 0, sizeof *l);
    memcpy(l->p, k, 4 * sizeof *k);
    memcpy(l->p + 4, d, nd * sizeof *d);
    l->lensmodel = nd == 8 ? DLTCAL_LENS_OPENCV8 : nd == 5 ? DLTCAL_LENS_OPENCV5
                                                           : DLTCAL_LENS_OPENCV4;
    int zeros = 1; /* the file says which: 4, 5 or 8; all zeros PINHOLE */
    for (size_t i = 0; i < nd; i++)
        zeros &= d[i] == 0;
    if (!by_count || zeros)
        dltcal__fmt_smallest(l);
    return DLTCAL_OK;
}

dltcal_xcamera *dltcal__fmt_push(dltcal_xcamera **c, size_t *n, size_t *cap)
{
    if (dltcal__reserve((void **)c, cap, *n + 1, sizeof **c) != 0)
        return NULL;
    memset(&(*c)[*n], 0, sizeof **c);
    return &(*c)[(*n)++];
}

int dltcal__fmt_number(const char *s, const char *end, double *x)
{
    char *e;
    if (!s || !*s || s == end)
        return -1;
    *x = dltcal__strtod(s, &e);
    if (e == s || (end ? e != end : *e != '\0') || !isfinite(*x))
        return -1;
    return 0;
}

int dltcal__fmt_slurp(const char *path, char **text, size_t *len, const char **name,
                      dltcal_error *err)
{
    *name = strcmp(path, "-") ? path : "stdin";
    int st = dltcal__slurp(path, DLTCAL__INPUT_CAMERAS, text, len, err);
    if (st != DLTCAL_OK)
        return st;
    st = dltcal__no_nul(*text, *len, *name, err);
    if (st != DLTCAL_OK) {
        free(*text);
        *text = NULL;
    }
    return st;
}
