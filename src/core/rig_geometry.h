/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_geometry.h: the geometry of a rig's start: rays from pixels, two
 * views' relative pose from the essential matrix, a camera's pose from
 * rays to known points (calibrated resection). Internal header; never
 * installed. The functions are defined in src/core/essential.c and
 * src/core/resect.c. */
#ifndef DLTCAL_RIG_GEOMETRY_H
#define DLTCAL_RIG_GEOMETRY_H

#include "dltcal.h"

/* The undistorted normalized ray (x, y, 1) (x = X/Z, y = Y/Z in the
 * camera frame) whose pixel through lens (skew included) is q. Returns
 * DLTCAL_OK, or DLTCAL_ENONFINITE when the inversion of the distortion
 * does not converge or q is not finite. */
int dltcal__undistort(const dltcal_lens *lens, const dltcal_point2 *q,
                      dltcal_point2 *x /* out */);

/* What a two-view solve measured. */
typedef struct {
    size_t n;            /* correspondences used */
    double singular[9];  /* of the normalized n x 9 system, descending */
    double planarity;    /* how far the rays' points are from one plane (or
                          * the correspondences from one homography): near
                          * 0 for a planar scene, whatever the noise */
    size_t n_front;      /* correspondences in front of both cameras for
                          * the pose returned */
    double median_angle_deg; /* median angle between the two rays */
} dltcal__two_view;

/* The essential matrix of n >= 8 correspondences of normalized rays
 * x1[i] <-> x2[i] (x2^T E x1 = 0), by the normalized linear method, with
 * its two non-zero singular values made equal. Returns DLTCAL_OK, or
 * DLTCAL_ETOOFEW (n < 8), DLTCAL_ENONFINITE, DLTCAL_ECOPLANAR (the
 * correspondences fit a homography: a planar scene, or a pure rotation;
 * info->planarity says how near), DLTCAL_EDEGENERATE (another rank loss). */
int dltcal__essential(size_t n, const dltcal_point2 *x1, const dltcal_point2 *x2,
                      double E[3][3] /* out */, dltcal__two_view *info /* out, NULL ok */);

/* The pose of camera 2 relative to camera 1 (x_2 = R x_1 + t, |t| = 1)
 * from n >= 8 correspondences: dltcal__essential(), then the one of its
 * four decompositions that puts the most correspondences in front of both
 * cameras. Returns what dltcal__essential() returns, or DLTCAL_EMIRRORED
 * when no decomposition puts most of them in front. */
int dltcal__relative_pose(size_t n, const dltcal_point2 *x1, const dltcal_point2 *x2,
                          dltcal_pose *pose /* out */,
                          dltcal__two_view *info /* out, NULL ok */);

/* A camera's pose (x_cam = R X + t) from n >= 6 world points X[i] and
 * their normalized rays x[i] (a calibrated camera): the normalized DLT on
 * the rays, its left 3x3 block made the nearest rotation; n >= 4 when the
 * points are coplanar (through the plane's homography). Returns DLTCAL_OK,
 * DLTCAL_ETOOFEW, DLTCAL_ENONFINITE, DLTCAL_ECOPLANAR (collinear points),
 * DLTCAL_EMIRRORED (the points behind the camera). */
int dltcal__resect(size_t n, const dltcal_point3 *X, const dltcal_point2 *x,
                   dltcal_pose *pose /* out */);

#endif
