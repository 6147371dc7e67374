#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""make_opencv_reference.py: OpenCV's calibration of Heikkila's 3D rig, the
reference of check_realdata's test_heikkila_distortion.

Run once, by hand, with Debian's python3-opencv:
    tests/data/heikkila/make_opencv_reference.py ../shared/data/heikkila-oulu \
        > tests/data/heikkila/opencv_calibrateCamera.txt

cv2.calibrateCamera on the 491 points of data3d.txt, one view, OpenCV's
default five coefficients (k1 k2 p1 p2 k3 = mrcal's LENSMODEL_OPENCV5) and
zero skew. A non-coplanar target needs CALIB_USE_INTRINSIC_GUESS: the guess
is the nominal camera of Heikkila's 'sony' configuration (8.5 mm on a
6.2031 x 4.6515 mm chip of 768 x 576 pixels) with the principal point at the
image centre. The pixels are used as the file gives them.
"""
import sys

import cv2
import numpy as np

data = np.loadtxt(sys.argv[1] + "/data3d.txt", comments="#")
world = data[:, 0:3].astype(np.float64).reshape(-1, 1, 3)
image = data[:, 3:5].astype(np.float64).reshape(-1, 1, 2)
f = 8.5 / 6.2031 * 768
K = np.array([[f, 0, 383.5], [0, 8.5 / 4.6515 * 576, 287.5], [0, 0, 1]])
crit = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 1000, 1e-15)
rms, K, dist, rvecs, tvecs = cv2.calibrateCamera(
    [world.astype(np.float32)], [image.astype(np.float32)], (768, 576), K,
    np.zeros(5), flags=cv2.CALIB_USE_INTRINSIC_GUESS, criteria=crit)
d = dist.ravel()
print("# OpenCV %s calibrateCamera on heikkila-oulu/data3d.txt (491 points)" % cv2.__version__)
print("# made by tests/data/heikkila/make_opencv_reference.py")
print("# fx fy cx cy k1 k2 p1 p2 k3 rms_px")
print(" ".join("%.10g" % x for x in
               [K[0, 0], K[1, 1], K[0, 2], K[1, 2], d[0], d[1], d[2], d[3], d[4], rms]))
