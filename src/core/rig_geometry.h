/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_geometry.h: the geometry of a rig's start: rays from pixels, two
 * views' relative pose from the essential matrix, a camera's pose from
 * rays to known points (calibrated resection). Internal header; never
 * installed. The functions are defined in src/core/undistort.c,
 * src/core/essential.c, src/core/resect.c and src/core/select.c. */
#ifndef DLTCAL_RIG_GEOMETRY_H
#define DLTCAL_RIG_GEOMETRY_H

#include "dltcal.h"

/* The undistorted normalized ray (x, y, 1) (x = X/Z, y = Y/Z in the
 * camera frame) whose pixel through lens (skew included) is q, by Newton's
 * method on the lens model from the pinhole's answer (lens->lensmodel a
 * valid model, fx and fy non-zero: the caller checks). x is written in
 * every case: on failure with the last iterate (a start the triangulation
 * still refines through the lens model). Returns DLTCAL_OK, or
 * DLTCAL_ENONFINITE when the inversion of the distortion does not
 * converge (20 steps, or the last one above 1e-9 of the point's size),
 * ends past the fold of the radial profile (where the model has no
 * inverse: the Jacobian's determinant not positive), or q is not
 * finite. */
int dltcal__undistort(const dltcal_lens *lens, const dltcal_point2 *q,
                      dltcal_point2 *x /* out */);

/* What a two-view solve measured; zeroed, then filled as far as the call
 * got (singular and planarity once the system is solved, n_front and
 * median_angle_deg by dltcal__relative_pose once a pose is chosen). */
typedef struct {
    size_t n;            /* correspondences used */
    double singular[9];  /* of the normalized n x 9 system, descending */
    double planarity;    /* how far the rays' points are from one plane (or
                          * the correspondences from one homography):
                          * sqrt(s7^2 - s9^2) / s1, the 7th singular value's
                          * part above the noise level s9, relative to s1:
                          * 0 for an exact plane, of the order of the rays'
                          * noise for a noisy one (0.002 with 0.5 px at
                          * f = 1000 px, any n), 0.03 to 0.1 for scenes
                          * 3 to 6 baselines deep */
    size_t n_front;      /* correspondences in front of both cameras for
                          * the pose returned */
    double median_angle_deg; /* median angle between the two rays of a
                          * correspondence (the parallax: small means
                          * depths poorly determined) */
} dltcal__two_view;

/* The essential matrix of n >= 8 correspondences of normalized rays
 * x1[i] <-> x2[i] (x2^T E x1 = 0 with x = (u, v, 1)), by the normalized
 * linear method: each ray set moved to its Hartley frame, the n x 9
 * system's rows rotated one at a time into a 9x9 triangle (no memory per
 * correspondence), its smallest right singular vector, back to the rays'
 * frames, then its two non-zero singular values made 1 and the third 0.
 * The verdict is the normalized system's spectrum s1 >= ... >= s9: a
 * homography fitting every correspondence leaves three null directions,
 * so s7 must stand above the noise level s9 by 4 1000^(1/(n - 8)) (the
 * tail of s7 / s9 on a noisy plane falls as x^-(n - 8): 4000 at n = 9,
 * 23 at 12, 7.1 at 20, 4.3 at 100; see essential.c) and above 1e-9 s1,
 * and s8 above the same floor. Few noisy correspondences are thus named
 * ECOPLANAR rather than risked; with n = 8 there is no noise level
 * (s9 = 0): only an exact plane is seen. Returns DLTCAL_OK, or
 * DLTCAL_EINVAL (a NULL pointer), DLTCAL_ETOOFEW (n < 8),
 * DLTCAL_ENONFINITE, DLTCAL_ECOPLANAR (the correspondences fit a
 * homography: a planar scene, or a pure rotation; info->planarity says how
 * near), DLTCAL_EDEGENERATE (every ray alike, or another rank loss),
 * DLTCAL_ESOLVER. */
int dltcal__essential(size_t n, const dltcal_point2 *x1, const dltcal_point2 *x2,
                      double E[3][3] /* out */, dltcal__two_view *info /* out, NULL ok */);

/* The pose of camera 2 relative to camera 1 (x_2 = R x_1 + t, |t| = 1)
 * from n >= 8 correspondences: dltcal__essential(), then the one of its
 * four decompositions (U W V^T or U W^T V^T, t = +-u3) that puts the most
 * correspondences in front of both cameras (both depths of the two rays'
 * least-squares meeting point positive; parallel rays count for none).
 * pose is written when a decomposition is chosen. Returns what
 * dltcal__essential() returns, or DLTCAL_EMIRRORED when no decomposition
 * puts more than half of them in front (pose then holds the best). */
int dltcal__relative_pose(size_t n, const dltcal_point2 *x1, const dltcal_point2 *x2,
                          dltcal_pose *pose /* out */,
                          dltcal__two_view *info /* out, NULL ok */);

/* The same from correspondences some of which are wrong (a tracker's
 * mistakes): the essential matrix of the 8-correspondence sample, of 300
 * drawn (a fixed seed: the same data, the same answer), whose median
 * Sampson distance (over at most 512 of them, evenly spaced) is least
 * (least median of squares: up to half may be wrong), the correspondences
 * within 4 of its robust sigmas kept (moved to the front of x1 and x2, in
 * their order; their count in *inliers), and dltcal__relative_pose() of
 * those: on data without wrong points, every one, so the same pose. Returns its status, DLTCAL_ETOOFEW
 * (n < 16), or DLTCAL_EDEGENERATE (no sample solved). */
/* How many of the n correspondences lie further than 10 robust sigmas
 * (1.4826 times the root of the median squared Sampson distance) from the
 * pose's essential matrix [t]x R: wrong points that dltcal__relative_pose()
 * took in (no Gaussian noise reaches that far). */
size_t dltcal__relative_pose_gross(size_t n, const dltcal_point2 *x1, const dltcal_point2 *x2,
                                   const dltcal_pose *pose);

int dltcal__relative_pose_robust(size_t n, dltcal_point2 *x1 /* in/out */,
                                 dltcal_point2 *x2 /* in/out */, dltcal_pose *pose /* out */,
                                 dltcal__two_view *info /* out, NULL ok */,
                                 size_t *inliers /* out */);

/* A camera's pose (x_cam = R X + t) from n >= 6 world points X[i] and
 * their normalized rays x[i] (a calibrated camera): the normalized DLT on
 * the rays (dltcal_estimate's, rays for pixels), its left 3x3 block M
 * made the nearest scaled rotation (R = U V^T of M = U S V^T, the scale
 * tr S / 3, t the fourth column over it). When the DLT finds the points
 * coplanar (exactly or within the noise), or n is 4 or 5 and the points'
 * scatter is thinner than 1e-2, through the plane's homography instead:
 * the points in the least-squares plane's frame, the homography by the
 * normalized linear method (rows rotated into a 9x9 triangle), the pose
 * from it (Zhang's, the nearest rotation). Then Levenberg-Marquardt on
 * the rays' reprojection error over the six pose parameters (at most 20
 * steps of O(n), each kept only when it lowers the error and puts no
 * point behind the camera): the linear answer has 11 degrees of freedom
 * and was measured at 3 to 10 times EPnP's error with 6 points; polished
 * it is OpenCV's iterative solvePnP to 1e-9 (check_essential). pose is
 * written on success.
 * Returns DLTCAL_OK, or DLTCAL_EINVAL (a NULL pointer), DLTCAL_ETOOFEW
 * (n < 4, or n < 6 and the points not coplanar, or fewer than 6 distinct
 * points off a plane), DLTCAL_ENONFINITE, DLTCAL_ECOPLANAR (the points
 * collinear or all alike), DLTCAL_EDEGENERATE (the DLT's other rank loss,
 * or the plane through the camera centre: the rays on a line),
 * DLTCAL_ESINGULAR, DLTCAL_ESOLVER, DLTCAL_EMIRRORED (more than half of
 * the points behind the camera: a mirrored world or rays; a few behind
 * are left to the caller's outlier handling). */
int dltcal__resect(size_t n, const dltcal_point3 *X, const dltcal_point2 *x,
                   dltcal_pose *pose /* out */);

/* --- the pieces they share ----------------------------------------------- */

/* A ray set's Hartley frame: x' = s (x - c), RMS distance sqrt(2). */
typedef struct {
    double c[2], s;
} dltcal__frame2;

/* The frame of n rays. Returns DLTCAL_OK, DLTCAL_ENONFINITE (a coordinate,
 * or the sums), DLTCAL_EDEGENERATE (every ray the same). */
int dltcal__ray_frame(size_t n, const dltcal_point2 *x, dltcal__frame2 *f /* out */);

/* Row a[9] (destroyed) rotated into the upper triangle R (row-major 9x9,
 * start from zeros) by Givens rotations: R^T R grows by a a^T, and R's
 * singular values are the stacked rows' to working precision. */
void dltcal__givens9(double R[81], double a[9]);

/* The singular values (descending) and right singular vectors (columns of
 * V, row-major) of the 9x9 R, which is kept (dltcal__svd_small). Returns
 * DLTCAL_OK or DLTCAL_ESOLVER. */
int dltcal__svd9(const double R[81], double sv[9] /* out */, double V[81] /* out */);

/* The k-th smallest (k = 0: the smallest) of the finite values among
 * value(ctx, 0..n-1), which are computed again on each pass (at most a
 * few: each keeps 1/32 of the range's values) instead of being stored;
 * value must give the same number each time. Returns DLTCAL_OK, or
 * DLTCAL_ETOOFEW (k + 1 finite values are not there). */
int dltcal__kth(size_t n, double (*value)(const void *ctx, size_t i), const void *ctx,
                size_t k, double *out /* out */);

/* The median of those finite values (of an even count, the mean of the two
 * middle ones); count (out, may be NULL): how many there are. Returns
 * DLTCAL_OK, or DLTCAL_ETOOFEW (none). */
int dltcal__median(size_t n, double (*value)(const void *ctx, size_t i), const void *ctx,
                   double *out /* out */, size_t *count /* out, may be NULL */);

#endif
