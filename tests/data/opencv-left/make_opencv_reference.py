#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""make_opencv_reference.py: OpenCV's calibrateCamera on exactly the corners
dltcal calibrates from, for check_cli.sh's real-board checks: OpenCV's left01..14 (tests/data/opencv-left/corners.vnl, 9 x 6,
25 mm) and Bouguet's 20 views (corners_opencv_sb.txt of
../shared/data/bouguet-calib-example, 12 x 13, 30 mm). Run once, by hand:

    tests/data/opencv-left/make_opencv_reference.py ../shared/data \
        > tests/data/opencv-left/opencv_calibrateCamera.txt

Each row is one calibration: fx fy cx cy k1 k2 p1 p2 k3 and the RMS, all
five distortion coefficients free (LENSMODEL_OPENCV5), zero skew:
  left-all        every corner, fx and fy free (as dltcal --keep-outliers)
  left-aspect     every corner, CALIB_FIX_ASPECT_RATIO (the flags of the
                  published left_intrinsics.yml: flags 2, fx = fy)
  left-cut        without the 14 corners dltcal's outlier cut rejects
                  (listed in CUT below, as dltcal's summary names them:
                  the line of corners.vnl), fx and fy free
  bouguet-all     every corner of Bouguet's 20 views, fx and fy free
  bouguet-cut     without the 28 corners dltcal's cut rejects (BOUGUET_CUT:
                  the lines of the points file check_cli.sh makes, one
                  header line, then the rows of corners_opencv_sb.txt)
"""
import sys

import cv2
import numpy as np

# The corners dltcal calibrate rejects by default (its summary's rejected
# column for corners.vnl): left02's first column, one of left07, three of
# left09, four of left13.
CUT = {57, 66, 75, 84, 93, 102, 371, 443, 461, 479, 614, 623, 632, 641}
BOUGUET_CUT = {621, 623, 626, 628, 630, 632, 634, 636, 639, 643, 790, 793, 1021,
               1153, 1400, 1402, 1403, 1559, 1570, 2793, 2798, 2800, 2811, 2813,
               2815, 2817, 2975, 3121}
CRIT = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 1000, 1e-15)


def left_views(drop):
    board = np.array([[0.025 * (k % 9), 0.025 * (k // 9), 0] for k in range(54)],
                     np.float32)
    views = {}
    with open("tests/data/opencv-left/corners.vnl") as f:
        for line_no, line in enumerate(f, 1):
            if line.startswith("#"):
                continue
            name, x, y, _ = line.split()
            w, q = views.setdefault(name, ([], []))
            if x != "-" and line_no not in drop:
                w.append(board[(line_no - 3) % 54])
                q.append((float(x), float(y)))
    return views


def bouguet_views(folder, drop):
    rows = np.loadtxt(folder + "/bouguet-calib-example/corners_opencv_sb.txt")
    views = {}
    for i, r in enumerate(rows):
        w, q = views.setdefault(int(r[0]), ([], []))
        if i + 2 in drop:
            continue
        w.append((r[4], r[5], 0))
        q.append((r[2], r[3]))
    return views


def calibrate(views, size, flags):
    world = [np.array(w, np.float32).reshape(-1, 1, 3) for w, q in views.values()]
    image = [np.array(q, np.float32).reshape(-1, 1, 2) for w, q in views.values()]
    rms, K, d, _, _ = cv2.calibrateCamera(world, image, size, None, None,
                                          flags=flags, criteria=CRIT)
    d = d.ravel()
    return [K[0, 0], K[1, 1], K[0, 2], K[1, 2], d[0], d[1], d[2], d[3], d[4], rms]


# The line numbers of corners.vnl count from the file's first line: two
# header lines, then 54 rows per image in file order.
runs = [("left-all", left_views(set()), (640, 480), 0),
        ("left-aspect", left_views(set()), (640, 480), cv2.CALIB_FIX_ASPECT_RATIO),
        ("left-cut", left_views(CUT), (640, 480), 0),
        ("bouguet-all", bouguet_views(sys.argv[1], set()), (640, 480), 0),
        ("bouguet-cut", bouguet_views(sys.argv[1], BOUGUET_CUT), (640, 480), 0)]
print("# OpenCV %s calibrateCamera, made by tests/data/opencv-left/"
      "make_opencv_reference.py" % cv2.__version__)
print("# set fx fy cx cy k1 k2 p1 p2 k3 rms_px")
for name, views, size, flags in runs:
    print(name + " " + " ".join("%.10g" % x for x in calibrate(views, size, flags)))
