#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""make_opencv_reference.py: OpenCV's calibration of the Georgia Tech pixel
sets (pts3d.txt with pts2d-pic_a.txt and pts2d-pic_b.txt), the reference of
check_realdata's test_gatech_pixels.

Run once, by hand, with Debian's python3-opencv:
    tests/data/gatech/make_opencv_reference.py ../shared/data/gatech-ps3-dlt \
        > tests/data/gatech/opencv_calibrateCamera.txt

cv2.calibrateCamera on the 20 points of each photograph, one view each, the
model of dltcal_calibrate: a pinhole camera with fx, fy, cx, cy free, no skew
(OpenCV has none) and no distortion (k1..k6, p1, p2 held at 0). The rig is
not coplanar, so OpenCV needs CALIB_USE_INTRINSIC_GUESS; the guess is
nominal and owes nothing to dltcal: f = 1000 px, the principal point at the
centre of the 1072 x 712 photographs. The pixels are used as the file gives
them. The world points are moved to their centroid first (a translation of
the world frame, which leaves the intrinsics as they are): from the raw
coordinates (about 300 units from the origin) OpenCV's initial pose fails
and the optimizer stops at 264 px (pic_a) and 73 px (pic_b) RMS. OpenCV
takes float32; the files have 6 significant digits, which float32 holds.
Started from f = 800 px instead, the results agree to 1e-10.
"""
import sys

import cv2
import numpy as np

FLAGS = (cv2.CALIB_USE_INTRINSIC_GUESS | cv2.CALIB_ZERO_TANGENT_DIST |
         cv2.CALIB_FIX_K1 | cv2.CALIB_FIX_K2 | cv2.CALIB_FIX_K3 |
         cv2.CALIB_FIX_K4 | cv2.CALIB_FIX_K5 | cv2.CALIB_FIX_K6)


def calibrate(world, image):
    K = np.array([[1000.0, 0, 535.5], [0, 1000.0, 355.5], [0, 0, 1]])
    crit = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 10000, 1e-15)
    rms, K, dist, rvecs, tvecs = cv2.calibrateCamera(
        [world.reshape(-1, 1, 3).astype(np.float32)],
        [image.reshape(-1, 1, 2).astype(np.float32)], (1072, 712), K,
        np.zeros(5), flags=FLAGS, criteria=crit)
    # calibrateCamera's rms is sqrt(sum |e|^2 / n), as dltcal's rms_px.
    return [K[0, 0], K[1, 1], K[0, 2], K[1, 2], rms]


world = np.loadtxt(sys.argv[1] + "/pts3d.txt").astype(np.float64)
world -= world.mean(axis=0)
print("# OpenCV %s calibrateCamera on gatech-ps3-dlt/pts3d.txt (20 points)"
      % cv2.__version__)
print("# made by tests/data/gatech/make_opencv_reference.py; one row per picture")
print("# picture fx fy cx cy rms_px")
for k, pic in enumerate(["pic_a", "pic_b"]):
    image = np.loadtxt(sys.argv[1] + "/pts2d-%s.txt" % pic).astype(np.float64)
    print("%d " % k + " ".join("%.12g" % x for x in calibrate(world, image)))
