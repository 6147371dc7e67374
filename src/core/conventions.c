/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* conventions.c: the pixel conventions of other tools as exact transforms
 * of dltcal's pixels, and the 11- and 8-coefficient DLT forms. */
#include "dltcal.h"
#include "portable.h"

#define PIX_ROW_(name, value, word, flips) [value] = {word, flips},
static const struct { const char *name; int flips; } conventions[] = {
    DLTCAL_PIXELS_LIST(PIX_ROW_)
};
#undef PIX_ROW_
#define NCONV ((unsigned)(sizeof conventions / sizeof conventions[0]))

const char *dltcal_pixels_name(dltcal_pixels conv)
{
    return (unsigned)conv < NCONV ? conventions[conv].name : NULL;
}

int dltcal_pixels_needs_height(dltcal_pixels conv)
{
    return (unsigned)conv < NCONV ? conventions[conv].flips : -1;
}

int dltcal_pixels_from_name(const char *name, dltcal_pixels *conv)
{
    if (!name || !conv)
        return DLTCAL_EINVAL;
    for (unsigned i = 0; i < NCONV; i++)
        if (dltcal__same(name, conventions[i].name)) {
            *conv = (dltcal_pixels)i;
            return DLTCAL_OK;
        }
    return DLTCAL_EUNSUPPORTED;
}

/* u' = su u + ou, v' = sv v + ov: the convention as a shift and a flip. */
static int affine(dltcal_pixels conv, double height, double *su, double *ou,
                  double *sv, double *ov)
{
    if ((unsigned)conv >= NCONV)
        return DLTCAL_EINVAL;
    if (conventions[conv].flips && !(height > 0 && dltcal__isfinite(height)))
        return DLTCAL_EINVAL;
    *su = *sv = 1;
    *ou = *ov = 0;
    switch (conv) {
    case DLTCAL_PIXELS_OPENCV: break;
    case DLTCAL_PIXELS_MATLAB: *ou = *ov = 1; break;
    case DLTCAL_PIXELS_BOTTOM_LEFT: *ou = 1, *sv = -1, *ov = height; break;
    case DLTCAL_PIXELS_BOTTOM_LEFT_0: *sv = -1, *ov = height - 1; break;
    }
    return DLTCAL_OK;
}

int dltcal_pixels_transform(dltcal_pixels conv, double height, double T[3][3])
{
    double su, ou, sv, ov;
    if (!T)
        return DLTCAL_EINVAL;
    int st = affine(conv, height, &su, &ou, &sv, &ov);
    if (st != DLTCAL_OK)
        return st;
    const double M[3][3] = {{su, 0, ou}, {0, sv, ov}, {0, 0, 1}};
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++)
            T[r][k] = M[r][k];
    return DLTCAL_OK;
}

/* The pixels moved between dltcal's convention and conv; to_conv says
 * which way. The inverse of a shift and a flip by +-1 is exact. */
static int convert_pixels(dltcal_pixels conv, double height, int to_conv, size_t n,
                          const dltcal_point2 *in, dltcal_point2 *out)
{
    double su, ou, sv, ov;
    if (!in || !out)
        return DLTCAL_EINVAL;
    int st = affine(conv, height, &su, &ou, &sv, &ov);
    if (st != DLTCAL_OK)
        return st;
    for (size_t i = 0; i < n; i++) {
        const double u = in[i].u, v = in[i].v;
        out[i].u = to_conv ? su * u + ou : su * (u - ou);
        out[i].v = to_conv ? sv * v + ov : sv * (v - ov);
    }
    return DLTCAL_OK;
}

int dltcal_point2_to_convention(dltcal_pixels conv, double height, size_t n,
                                const dltcal_point2 *in, dltcal_point2 *out)
{
    return convert_pixels(conv, height, 1, n, in, out);
}

int dltcal_point2_from_convention(dltcal_pixels conv, double height, size_t n,
                                  const dltcal_point2 *in, dltcal_point2 *out)
{
    return convert_pixels(conv, height, 0, n, in, out);
}

/* M' = T M (to_conv) or M = T^-1 M' for a 3 x ncols matrix (a P, or a
 * homography). Only the first two rows change:
 * row0' = su row0 + ou row2, row1' = sv row1 + ov row2. */
static int convert_rows(dltcal_pixels conv, double height, int to_conv, int ncols,
                        const double *in, double *out)
{
    double su, ou, sv, ov;
    if (!in || !out)
        return DLTCAL_EINVAL;
    int st = affine(conv, height, &su, &ou, &sv, &ov);
    if (st != DLTCAL_OK)
        return st;
    for (int k = 0; k < ncols; k++) {
        const double a = in[k], b = in[ncols + k], c = in[2 * ncols + k];
        out[k] = to_conv ? su * a + ou * c : su * (a - ou * c);
        out[ncols + k] = to_conv ? sv * b + ov * c : sv * (b - ov * c);
        out[2 * ncols + k] = c;
    }
    return DLTCAL_OK;
}

int dltcal_projection_to_convention(dltcal_pixels conv, double height,
                                    const dltcal_projection *in,
                                    dltcal_projection *out)
{
    return convert_rows(conv, height, 1, 4, in ? &in->m[0][0] : NULL,
                        out ? &out->m[0][0] : NULL);
}

int dltcal_projection_from_convention(dltcal_pixels conv, double height,
                                      const dltcal_projection *in,
                                      dltcal_projection *out)
{
    return convert_rows(conv, height, 0, 4, in ? &in->m[0][0] : NULL,
                        out ? &out->m[0][0] : NULL);
}

int dltcal_homography_to_convention(dltcal_pixels conv, double height,
                                    const dltcal_homography *in,
                                    dltcal_homography *out)
{
    return convert_rows(conv, height, 1, 3, in ? &in->m[0][0] : NULL,
                        out ? &out->m[0][0] : NULL);
}

int dltcal_homography_from_convention(dltcal_pixels conv, double height,
                                      const dltcal_homography *in,
                                      dltcal_homography *out)
{
    return convert_rows(conv, height, 0, 3, in ? &in->m[0][0] : NULL,
                        out ? &out->m[0][0] : NULL);
}

/* The largest magnitude of n numbers, or -1 if one is not finite. */
static double largest(const double *a, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++) {
        if (!dltcal__isfinite(a[i]))
            return -1;
        m = dltcal__fabs(a[i]) > m ? dltcal__fabs(a[i]) : m;
    }
    return m;
}

/* The normalised coefficients: every element of m but the last, divided
 * by the last, which must stand above the rounding of the others. */
static int divide_by_last(const double *m, int n, double *L)
{
    const double big = largest(m, n);
    if (big < 0)
        return DLTCAL_ENONFINITE;
    const double last = m[n - 1];
    if (!(dltcal__fabs(last) > 1e-14 * big))
        return DLTCAL_EORIGIN;
    for (int i = 0; i < n - 1; i++)
        L[i] = m[i] / last;
    return DLTCAL_OK;
}

int dltcal_dlt11_from_projection(const dltcal_projection *P, double L[11])
{
    return P && L ? divide_by_last(&P->m[0][0], 12, L) : DLTCAL_EINVAL;
}

/* The n coefficients into m[n + 1] (row-major), the last element 1. */
static int multiply_out(const double *L, int n, double *m)
{
    if (largest(L, n) < 0)
        return DLTCAL_ENONFINITE;
    for (int i = 0; i < n; i++)
        m[i] = L[i];
    m[n] = 1;
    return DLTCAL_OK;
}

int dltcal_projection_from_dlt11(const double L[11], dltcal_projection *P)
{
    return L && P ? multiply_out(L, 11, &P->m[0][0]) : DLTCAL_EINVAL;
}

int dltcal_dlt8_from_homography(const dltcal_homography *H, double L[8])
{
    return H && L ? divide_by_last(&H->m[0][0], 9, L) : DLTCAL_EINVAL;
}

int dltcal_homography_from_dlt8(const double L[8], dltcal_homography *H)
{
    return L && H ? multiply_out(L, 8, &H->m[0][0]) : DLTCAL_EINVAL;
}
