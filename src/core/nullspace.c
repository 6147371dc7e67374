/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* nullspace.c: the 12x12 SVD behind the homogeneous solve.
 *
 * With DLTCAL_WITH_LAPACK the solve calls LAPACK's dgesvd_ directly with a
 * fixed workspace; the built-in one-sided Jacobi SVD is always compiled so
 * that tests and the benchmark can hold the two side by side. */
#include "dlt.h"
#include "linalg.h"

int dltcal__lapack_status(int info)
{
    return info == 0 ? DLTCAL_OK : DLTCAL_ESOLVER;
}

#if DLTCAL_WITH_LAPACK
#include "lapack.h"

int dltcal__svd_small(int n, double *a, double *sv, double *v)
{
    /* dgesvd is column-major: hand it a^T (a transposed in place), so that
     * it decomposes a itself. */
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            double t = a[i * n + j];
            a[i * n + j] = a[j * n + i];
            a[j * n + i] = t;
        }
    const int m = n, ld = n, ldu = 1;
    const int lwork = 64; /* >= max(3 min(m,n) + max(m,n), 5 min(m,n)) <= 60 */
    double work[64], u_unused[1];
    int info = 0;
    /* VT comes back column-major: read row-major, v holds V itself, the
     * right singular vectors in its columns. */
    dgesvd_("N", "S", &m, &m, a, &ld, sv, u_unused, &ldu, v, &ld, work,
            &lwork, &info, 1, 1);
    return dltcal__lapack_status(info);
}
#else
int dltcal__svd_small(int n, double *a, double *sv, double *v)
{
    return dltcal__svd_jacobi((size_t)n, a, sv, v) < 0 ? DLTCAL_ESOLVER
                                                       : DLTCAL_OK;
}
#endif

int dltcal__svd12(double a[144], double sv[12], double v[144])
{
    return dltcal__svd_small(12, a, sv, v);
}

int dltcal__svd12_builtin(double a[144], double sv[12], double v[144])
{
    return dltcal__svd_jacobi(12, a, sv, v) < 0 ? DLTCAL_ESOLVER : DLTCAL_OK;
}

void dltcal__dlt_root(const dltcal__moments *m, double r[144])
{
    dltcal__moments_matrix(m, r);
    dltcal__cholesky(12, r, 1);
    for (int i = 0; i < 12; i++)
        for (int j = i + 1; j < 12; j++) {
            r[i * 12 + j] = r[j * 12 + i];
            r[j * 12 + i] = 0;
        }
}

/* Not inlined (also under link-time optimization): its 12x12 r must not
 * share a frame with the caller's 12x12 v. */
DLTCAL__NOINLINE int dltcal__dlt_spectrum(const dltcal__moments *m,
                                          double sv[12], double v[144])
{
    double r[144];
    dltcal__dlt_root(m, r);
    return dltcal__svd12(r, sv, v);
}
