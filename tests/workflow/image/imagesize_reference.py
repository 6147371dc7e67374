#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""imagesize_reference.py DIR: reference images written by OpenCV (cv2,
through its own BMP writer and libtiff), for check_imagesize's comparison
of dltcal_image_size with what cv2.imread reads back.

Writes DIR/NAME for every image and DIR/manifest.txt, one line per image:
"NAME WIDTH HEIGHT", the size of cv2.imread's array."""
import os
import sys

import cv2
import numpy as np


def main():
    out = sys.argv[1]
    rng = np.random.default_rng(11)
    lines = []
    sizes = [(1, 1), (37, 21), (640, 480), (3, 70000), (70000, 2)]
    for k, (w, h) in enumerate(sizes):
        for channels in (1, 3):
            a = rng.integers(0, 256, (h, w, channels), dtype=np.uint8)
            if channels == 1:
                a = a[:, :, 0]
            for ext, params in ((".bmp", []), (".tif", []),
                                (".tiff", [cv2.IMWRITE_TIFF_COMPRESSION, 1]),
                                (".png", []), (".jpg", []), (".pgm", [])):
                if ext == ".pgm" and channels == 3:
                    continue
                if ext == ".jpg" and max(w, h) > 65500:
                    continue  # beyond JPEG's 16-bit sizes
                name = "img%d_%d%s" % (k, channels, ext)
                path = os.path.join(out, name)
                if not cv2.imwrite(path, a, params):
                    sys.exit("cv2.imwrite failed on " + name)
                back = cv2.imread(path, cv2.IMREAD_UNCHANGED)
                lines.append("%s %d %d\n" % (name, back.shape[1], back.shape[0]))
    with open(os.path.join(out, "manifest.txt"), "w") as f:
        f.writelines(lines)


if __name__ == "__main__":
    main()
