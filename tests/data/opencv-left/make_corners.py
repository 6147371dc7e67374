#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""make_corners.py: the chessboard corners of OpenCV's left01..left14 images
(tests/data/opencv-left), found once with Debian's python3-opencv, in
mrcal's corners format for `dltcal calibrate --corners-cache`. mrgingham finds only square grids; this board has 9 x 6
inner corners. Run by hand:

    tests/data/opencv-left/make_corners.py ../shared/data/opencv-left \
        > tests/data/opencv-left/corners.vnl

findChessboardCorners (9, 6), then cornerSubPix with an 11 x 11 window (as
OpenCV's calibration sample does). OpenCV's pixels have (0,0) at the centre
of the top-left pixel, as mrcal's and dltcal's. The corners are written
row-major in OpenCV's order, level 0 (full resolution).
"""
import glob
import os
import sys

import cv2

folder = sys.argv[1]
print("## OpenCV %s findChessboardCorners (9,6) + cornerSubPix 11x11 on %s, "
      "made by make_corners.py" % (cv2.__version__, "opencv-left/left*.jpg"))
print("# filename x y level")
crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_COUNT, 30, 0.001)
for path in sorted(glob.glob(os.path.join(folder, "left*.jpg"))):
    img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    found, corners = cv2.findChessboardCorners(img, (9, 6))
    name = os.path.basename(path)
    if not found:
        print("%s - - -" % name)
        continue
    corners = cv2.cornerSubPix(img, corners, (11, 11), (-1, -1), crit)
    for c in corners.reshape(-1, 2):
        print("%s %.4f %.4f 0" % (name, c[0], c[1]))
