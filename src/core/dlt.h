/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* dlt.h: the pieces of the normalized DLT shared by estimate and calibrate.
 *
 * The 2n x 12 DLT system is never built. Each correspondence contributes
 * two rows, [h 0 -u h] and [0 h -v h] with h = (X, Y, Z, 1) and (u, v) in
 * normalized coordinates, so its 12x12 normal matrix is assembled from four
 * weighted moment matrices of h: sum w h h^T for w in {1, u, v, u^2+v^2}.
 * Those need 4 x 10 running sums, whatever n is.
 * Internal header; never installed. */
#ifndef DLTCAL_DLT_H
#define DLTCAL_DLT_H

#include "dltcal.h"

/* Hartley normalization: xn = ws (X - wc), qn = is (q - ic). */
typedef struct {
    double wc[3], ws; /* world centroid and scale (RMS distance -> sqrt 3) */
    double ic[2], is; /* image centroid and scale (RMS distance -> sqrt 2) */
} dltcal__norm;

/* Moments: s[w][m] = sum over points of weight_w * monomial_m, with the
 * weights {1, u, v, u^2+v^2} and the monomials {1, X, Y, Z, XX, XY, XZ, YY,
 * YZ, ZZ} of the normalized coordinates (optionally times a per-point
 * factor). */
typedef struct {
    double s[4][10];
} dltcal__moments;

/* The first look at the input: n >= 6, at least 6 distinct world points,
 * finite first points, and a provisional normalization prov from them.
 * Returns DLTCAL_OK, DLTCAL_ETOOFEW, or DLTCAL_ENONFINITE with *bad the
 * offending index. */
int dltcal__prepare(size_t n, const dltcal_point3 *world,
                    const dltcal_point2 *image, dltcal__norm *prov,
                    size_t *bad);

/* The index of the first point with a non-finite coordinate, or n. */
size_t dltcal__find_nonfinite(size_t n, const dltcal_point3 *world,
                              const dltcal_point2 *image);

/* 1 if the points not marked in out[n] (NULL: all points) hold at least
 * 6 distinct world points; stops at the sixth. */
int dltcal__six_distinct(size_t n, const dltcal_point3 *world,
                         const unsigned char *out);

/* The Hartley normalization by two exact passes over all points.
 * Returns DLTCAL_OK, DLTCAL_ETOOFEW (no spread), DLTCAL_EDEGENERATE (all
 * pixels alike) or DLTCAL_ENONFINITE (overflow). */
int dltcal__normalize_exact(size_t n, const dltcal_point3 *world,
                            const dltcal_point2 *image, dltcal__norm *nm);

/* The Hartley normalization from moments mp summed in the frame prov, and
 * the moments moved into it (m). Returns 1, or 0 when the provisional frame
 * was too far off for an accurate move (then normalize exactly and sum
 * again). */
int dltcal__normalize_from_moments(const dltcal__norm *prov,
                                   const dltcal__moments *mp,
                                   dltcal__norm *nm, dltcal__moments *m);

/* Pass over the points: the moments of the points normalized by nm. */
void dltcal__moments_sum(size_t n, const dltcal_point3 *world,
                         const dltcal_point2 *image, const dltcal__norm *nm,
                         dltcal__moments *m);

/* dltcal__moments_sum, and box (lo x y z, hi x y z: out) a box in nm's
 * frame holding every point (x86-64 builds only: the depth pass's proof,
 * dltcal__box_in_front). */
void dltcal__moments_sum_box(size_t n, const dltcal_point3 *world,
                             const dltcal_point2 *image, const dltcal__norm *nm,
                             dltcal__moments *m, double box[6]);

/* How many clones of dltcal__moments_sum (the baseline, AVX2, AVX-512:
 * those the CPU runs; on x86-64 with the pass taken 4 lanes at a time, as
 * on AVX2, too) give the baseline's bytes on these points; -1 if one
 * differs, 0 in a build without clones. For the tests. */
int dltcal__moments_clones_agree(size_t n, const dltcal_point3 *world,
                                 const dltcal_point2 *image,
                                 const dltcal__norm *nm);

/* 1 if every moment is finite. */
int dltcal__moments_finite(const dltcal__moments *m);

void dltcal__moments_zero(dltcal__moments *m);

/* Moments of the points moved to x' = a (x - c), q' = b (q - cq); out may
 * be in. */
void dltcal__moments_transform(const dltcal__moments *in, double a,
                               const double c[3], double b,
                               const double cq[2], dltcal__moments *out);

/* The 12x12 normal matrix N = A^T A of the system (row-major, full). */
void dltcal__moments_matrix(const dltcal__moments *m, double N[144]);

/* The four 4x4 moment matrices sum w h h^T, w in {1, u, v, u^2 + v^2}:
 * N = [M0 0 -M1; 0 M0 -M2; -M1 -M2 M3]. */
void dltcal__moments_blocks(const dltcal__moments *m, double M[4][4][4]);

/* An upper bound of the largest eigenvalue of N: its trace. */
double dltcal__normal_bound(const dltcal__moments *m);

/* The smallest eigenpair of N by the 4x4 reduction (reduced.c): pn the
 * unit eigenvector (either sign), *lambda its eigenvalue. Returns 1, or 0
 * when the reduction is not safe (S - lambda near singular, no
 * convergence): then take the 12x12 path. */
int dltcal__reduced_null(const dltcal__moments *m, double pn[12],
                         double *lambda);

/* pn (in/out, unit), the reduction's null vector, moved by two steps of
 * inverse iteration on N through its Cholesky root (dltcal__dlt_root): on
 * thin scatters (planarity 0.01 to 0.1) the elimination through S loses
 * digits (backward error up to 1.2e-15 |N|), the root does not (polish.c).
 * Returns 1, or 0 (pn then of no use) when the root is singular. */
int dltcal__null_polish(const dltcal__moments *m, double pn[12]);

/* 1 when N has at most one eigenvalue below t, proved by the same
 * reduction with pn (from dltcal__reduced_null) as the direction of that
 * eigenvalue; 0 when it cannot be proved (two or more below t, t too
 * close to S's spectrum, or rounding in the way). */
int dltcal__reduced_one_below(const dltcal__moments *m, double t,
                              const double pn[12]);

/* 1 when N has at most three eigenvalues below t (so that its fourth
 * smallest singular value is at least sqrt(t): the verdict's test of s9
 * on thin scatters), proved by the reduction's congruence: S - t positive
 * definite with the reduction's margin, and G(t) - t with a diagonal entry
 * clear of rounding; 0 when it cannot be proved. For planarity >= 1e-4. */
int dltcal__reduced_three_below(const dltcal__moments *m, double t);

/* The reduction's test that S - 2 lambda is positive definite (S the
 * moments of weight 1), given S - lambda is (else 0): as the reduction
 * makes it (on x86-64 a bound from the factor of S - lambda first), or
 * with factor_only set by the factorization of S - 2 lambda alone. For the
 * test that the bound never says yes where the factorization says no. */
int dltcal__reduced_margin(const dltcal__moments *m, double lambda,
                           int factor_only);

/* y = N x without forming N. */
void dltcal__moments_apply(const dltcal__moments *m, const double x[12],
                           double y[12]);

/* Singular values (descending) and right singular vectors (columns of v,
 * row-major) of the 12x12 row-major a, which is destroyed. By LAPACK's
 * dgesvd when built with DLTCAL_WITH_LAPACK, else by dltcal__svd_jacobi.
 * Returns DLTCAL_OK or DLTCAL_ESOLVER. */
int dltcal__svd12(double a[144], double sv[12], double v[144]);

/* The same for a square n x n a, n <= 12. */
int dltcal__svd_small(int n, double *a, double *sv, double *v);

/* LAPACK's INFO as a status: 0 is DLTCAL_OK; negative (an illegal
 * argument) and positive (no convergence) are DLTCAL_ESOLVER. */
int dltcal__lapack_status(int info);

/* A 12x12 R with R^T R = N, the normal matrix of the system summarized by
 * m: the transposed (semidefinite) Cholesky factor of N, row-major. Its
 * right singular vectors and singular values are the system's, and it is
 * as well conditioned as the system (N is the square of that). */
void dltcal__dlt_root(const dltcal__moments *m, double r[144]);

/* The spectrum of the DLT system summarized by m: sv[12] (out) its
 * singular values, descending; v[144] (out) its right singular vectors in
 * the columns (row-major). dltcal__svd12 on dltcal__dlt_root. Returns
 * DLTCAL_OK or DLTCAL_ESOLVER. */
int dltcal__dlt_spectrum(const dltcal__moments *m, double sv[12],
                         double v[144]);

/* The built-in solver, always compiled (the host tests and the benchmark
 * compare it with dgesvd). Same contract as dltcal__svd12. */
int dltcal__svd12_builtin(double a[144], double sv[12], double v[144]);

/* What a residual pass measured. */
typedef struct {
    double sum_sq;      /* sum of du^2 + dv^2 (px^2) */
    double max_sq;      /* largest du^2 + dv^2 */
    size_t max_index;
    size_t n_behind;    /* points with depth <= 0 */
} dltcal__residuals;

/* Pass 3: residuals of the normalized projection pn (row-major 3x4 acting
 * on normalized points, giving normalized pixels; its left 3x3 must have a
 * positive determinant so that depth = third row . h). If wm is not NULL
 * it also receives the moments weighted by depth^2 (the covariance of the
 * DLT's algebraic error). */
void dltcal__residuals_sum(size_t n, const dltcal_point3 *world,
                           const dltcal_point2 *image, const dltcal__norm *nm,
                           const double pn[12], dltcal__residuals *res,
                           dltcal__moments *wm /* may be NULL */);

/* The depth pass: how many points have depth <= 0 under pn (as
 * dltcal__residuals_sum counts them in n_behind). */
size_t dltcal__count_behind(size_t n, const dltcal_point3 *world,
                            const dltcal__norm *nm, const double pn[12]);

/* dltcal__moments_clones_agree for dltcal__count_behind. */
int dltcal__count_behind_clones_agree(size_t n, const dltcal_point3 *world,
                                      const dltcal__norm *nm,
                                      const double pn[12]);

/* P = U^-1 pn T: the projection in the original coordinates. */
void dltcal__denormalize(const dltcal__norm *nm, const double pn[12],
                         dltcal_projection *P);

/* The result of the linear stage, in normalized coordinates. */
typedef struct {
    dltcal__norm nm;
    double pn[12];      /* unit norm, det of its left 3x3 > 0 */
} dltcal__dlt;

/* The whole linear stage: passes 1-3, the spectrum judged, cheirality
 * checked. report (may be NULL) is filled as dltcal_estimate documents;
 * with sigmas != 0 the first-order sigmas of the DLT are computed too. */
int dltcal__dlt_run(size_t n, const dltcal_point3 *world,
                    const dltcal_point2 *image, dltcal__dlt *out,
                    dltcal_report *report, int sigmas);

/* dltcal_estimate without a report by the 12x12 path alone (no
 * reduction): the reference the tests hold the reduction against. */
int dltcal__estimate_reference(size_t n, const dltcal_point3 *world,
                               const dltcal_point2 *image,
                               dltcal_projection *P);

/* Pass 3 and what follows it: residuals, cheirality, and (with sigmas)
 * the first-order sigmas of the DLT from the spectrum sv, v of
 * dltcal__dlt_spectrum. Fills the residual fields of report (may be NULL).
 * Returns DLTCAL_OK or DLTCAL_EMIRRORED. */
int dltcal__dlt_finish(size_t n, const dltcal_point3 *world,
                       const dltcal_point2 *image, const dltcal__dlt *dlt,
                       const double sv[12], const double v[144],
                       dltcal_report *report, int sigmas);

/* The judgement of the spectrum of the DLT system summarized by m (in a
 * Hartley frame), as dltcal_estimate makes it (estimate.c). Returns
 * DLTCAL_OK, DLTCAL_ECOPLANAR, DLTCAL_EDEGENERATE, DLTCAL_ENONFINITE or
 * DLTCAL_ESOLVER. */
int dltcal__judge_moments(const dltcal__moments *m);

/* The planarity of the world points summarized by m (smallest over
 * largest eigenvalue of their scatter; estimate.c): with exact set the
 * report's value (the Jacobi SVD), else the value the verdict takes when no
 * report is asked (on x86-64 from the roots of the characteristic
 * polynomial, on the same side of every threshold as the exact one). */
double dltcal__planarity(const dltcal__moments *m, int exact);

/* The same judgement on the consensus set of a robust fit: the n points
 * with outlier[i] == 0, in their own Hartley frame (consensus.c); with
 * fewer than 6 distinct world points among them DLTCAL_ETOOFEW. */
int dltcal__consensus_judgement(size_t n, const dltcal_point3 *world,
                                const dltcal_point2 *image,
                                const unsigned char *outlier);

/* The camera of a normalized projection: denormalize, then decompose. */
int dltcal__camera_of(const dltcal__norm *nm, const double pn[12],
                      dltcal_camera *cam);


#endif
