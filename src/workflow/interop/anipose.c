/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt_anipose.c: Anipose's calibration.toml written (the fields of
 * aniposelib's cameras.py, Camera.get_dict: name, size, matrix,
 * distortions, rotation, translation; one table per camera). The reader
 * is in fmt_toml.c. */
#include <stdio.h>

#include "interop/fmt.h"

typedef struct {
    const dltcal_xcamera *c;
    size_t n;
} anipose_out;

/* A list of n numbers. */
static void list(FILE *f, const double *x, int n)
{
    fputc('[', f);
    for (int k = 0; k < n; k++) {
        fputs(k ? ", " : "", f);
        dltcal__fmt_float(f, x[k]);
    }
    fputc(']', f);
}

static void write_anipose(FILE *f, const void *ctx)
{
    const anipose_out *o = ctx;
    for (size_t i = 0; i < o->n; i++) {
        const dltcal_xcamera *c = &o->c[i];
        const double *p = c->lens.p;
        const double K[3][3] = {{p[0], 0, p[2]}, {0, p[1], p[3]}, {0, 0, 1}};
        double d[8];
        dltcal__fmt_dist(&c->lens, d);
        fprintf(f, "%s[cam_%zu]\nname = ", i ? "\n" : "", i);
        (void)dltcal__quote_put(f, DLTCAL_QUOTE_TOML, c->name); /* checked */
        fprintf(f, "\nsize = [%u, %u]\nmatrix = [", c->imagersize[0], c->imagersize[1]);
        for (int r = 0; r < 3; r++) {
            fputs(r ? ", " : "", f);
            list(f, K[r], 3);
        }
        fputs("]\ndistortions = ", f);
        list(f, d, 5);
        fputs("\nrotation = ", f);
        list(f, c->rt, 3);
        fputs("\ntranslation = ", f);
        list(f, c->rt + 3, 3);
        fputc('\n', f);
    }
}

int dltcal_anipose_write(const char *path, size_t n, const dltcal_xcamera *c,
                         dltcal_error *err)
{
    const unsigned lenses = DLTCAL__LENSBIT(DLTCAL_LENS_PINHOLE) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV4) |
                            DLTCAL__LENSBIT(DLTCAL_LENS_OPENCV5);
    int st = dltcal__fmt_check(c, n, (size_t)-1, lenses, "anipose", DLTCAL_QUOTE_TOML, err);
    const anipose_out o = {c, n};
    return st != DLTCAL_OK ? st : dltcal__fmt_write(path, write_anipose, &o, err);
}
