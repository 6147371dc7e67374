/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* linalg.h: small fixed-size linear algebra for the core.
 *
 * Vectors of 3, 3x3 row-major matrices, and a few dense routines on n x n
 * row-major matrices (the callers' n is at most 12; the routines need no
 * scratch space, so they set no limit). No heap, no libm beyond portable.h. Internal header; never installed. */
#ifndef DLTCAL_LINALG_H
#define DLTCAL_LINALG_H

#include <stddef.h>
#include "dltcal.h"
#include "portable.h"

static inline double dltcal__dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void dltcal__cross3(const double a[3], const double b[3],
                                  double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static inline double dltcal__norm3(const double a[3])
{
    return dltcal__sqrt(dltcal__dot3(a, a));
}

/* out = M x, M 3x3 row-major; out may alias x. */
static inline void dltcal__mat3_vec(const double M[3][3], const double x[3],
                                    double out[3])
{
    double y0 = dltcal__dot3(M[0], x);
    double y1 = dltcal__dot3(M[1], x);
    double y2 = dltcal__dot3(M[2], x);
    out[0] = y0;
    out[1] = y1;
    out[2] = y2;
}

/* det [a; b; c] = a . (b x c), for the rows a, b, c. */
static inline double dltcal__det3(const double a[3], const double b[3],
                                  const double c[3])
{
    double bc[3];
    dltcal__cross3(b, c, bc);
    return dltcal__dot3(a, bc);
}

/* out = A B for 3x3 matrices; out must not alias A or B. */
void dltcal__mat3_mul(double A[3][3], double B[3][3], double out[3][3]);

/* Rotation matrix of the unit quaternion (w, x, y, z) / |q|. */
void dltcal__quat_to_rot(double w, double x, double y, double z,
                         double R[3][3]);

/* 1 if R is a rotation to 1e-9 (R R^T = I, det R = +1): what the API
 * checks of a pose a caller gives (rotation.c). */
int dltcal__is_rotation(const double (*R)[3]);

/* A pose a caller gives: DLTCAL_ENONFINITE (a coordinate not finite),
 * DLTCAL_EINVAL (R not a rotation, as dltcal__is_rotation) or DLTCAL_OK
 * (rotation.c). */
int dltcal__pose_check(const dltcal_pose *p);

/* R <- Rot(d) R, where Rot(d) is the rotation by the small vector d
 * (radians, axis-angle); first order in d it is I + [d]x. Uses no trig:
 * Rot(d) is the unit quaternion (1, d/2) normalized, exact for any d as a
 * rotation, with angle 2 atan(|d|/2). */
void dltcal__rot_update(double R[3][3], const double d[3]);

/* The rotation matrix of the rotation vector r (axis times angle, radians;
 * Rodrigues'), without libm: sine and cosine by their series. A vector
 * with a NaN or an infinity, or of 2^52 turns or more (nothing of the
 * angle is left in a double), gives a matrix of NaN. */
void dltcal__rotvec_to_matrix(const double r[3], double R[3][3]);

/* The unit quaternion q = (w, x, y, z), w >= 0, of the rotation matrix R
 * (Shepperd's: from the largest of the four). */
void dltcal__matrix_to_quat(const double R[3][3], double q[4]);

/* The rotation vector (angle in [0, pi]) of the rotation matrix R, through
 * its unit quaternion. */
void dltcal__matrix_to_rotvec(const double R[3][3], double r[3]);

/* atan2(y, x) in radians, [0, pi], for y >= 0 and any x, without libm:
 * the argument brought below 0.1 by halving the angle, then the series.
 * Accurate at every angle (unlike acos of a cosine); 0 or pi for y = 0. */
double dltcal__atan2(double y, double x);

/* The scatter of n points: their centroid c, the eigenvalues ev of
 * sum (X - c)(X - c)^T (decreasing) and its eigenvectors as the rows of
 * axes, a right-handed frame (axes[2] = axes[0] x axes[1]). Returns
 * DLTCAL_OK or DLTCAL_ENONFINITE (a coordinate, or the sums). */
int dltcal__scatter(size_t n, const dltcal_point3 *p, double c[3], double axes[3][3],
                    double ev[3]);

/* Singular value decomposition of a square n x n matrix by one-sided
 * (Hestenes) Jacobi rotations: A = U diag(sv) V^T.
 * a[n*n] (in, destroyed): row-major; on return its columns are U diag(sv).
 * sv[n] (out): singular values, descending.
 * v[n*n] (out): the right singular vectors in the columns, row-major, in
 *   the order of sv.
 * Rotations go on until every pair of columns is orthogonal to working
 * precision, which gives the small singular vectors to the accuracy of
 * LAPACK's dgesvd. Returns the number of sweeps, or -1 if 64 sweeps did not
 * converge (never seen for finite input). */
int dltcal__svd_jacobi(size_t n, double *a, double *sv, double *v);

/* Cholesky factorization in place of a symmetric positive definite n x n
 * matrix (row-major; the lower triangle is read and overwritten by L, with
 * L L^T = A). Returns 0, or -1 if a pivot is not positive. With
 * semidefinite set, a pivot that is not positive (rank deficiency, or
 * rounding of a zero eigenvalue) gives a zero column instead, and the call
 * returns 0. */
int dltcal__cholesky(size_t n, double *a, int semidefinite);

/* Solve L L^T x = b with the factor from dltcal__cholesky(); x may alias b. */
void dltcal__cholesky_solve(size_t n, const double *l, const double *b,
                            double *x);

#endif
