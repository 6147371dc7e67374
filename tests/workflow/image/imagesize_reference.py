#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""imagesize_reference.py DIR [SCAN...]: reference images for
check_imagesize's comparison of dltcal_image_size with what cv2.imread
reads back: images written by OpenCV (cv2, through its own BMP writer and
libtiff), JPEGs with fill bytes (0xFF) and stray bytes before their
markers (which libjpeg, and so cv2 and FreeImage, read), and every image
under the SCAN folders (the test data, the fuzz corpus).

Writes DIR/NAME for every image made and DIR/manifest.txt, one line per
image: "WIDTH HEIGHT PATH" (PATH in DIR, or as found), the size of
cv2.imread's array; "- - PATH" for an image made here that cv2 refuses;
an image found that cv2 cannot read is left out."""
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
                lines.append("%d %d %s\n" % (back.shape[1], back.shape[0], name))
    lines += padded_jpegs(out, os.path.join(out, "img1_3.jpg"))
    # the corpus holds truncated images, of which cv2 prints on fd 2
    saved = os.dup(2)
    os.dup2(os.open(os.devnull, os.O_WRONLY), 2)
    for top in sys.argv[2:]:
        lines += found(top)
    os.dup2(saved, 2)
    with open(os.path.join(out, "manifest.txt"), "w") as f:
        f.writelines(lines)


def padded_jpegs(out, path):
    """The JPEG at path with fill bytes before every marker after SOI, and
    with stray bytes between its segments: what cv2 reads of each."""
    data = open(path, "rb").read()
    lines = []
    for name, pad in (("fill1.jpg", b"\xff"), ("fill7.jpg", b"\xff" * 7),
                      ("stray.jpg", b"\x00\x17junk")):
        body, i = bytearray(data[:2]), 2
        while i + 4 <= len(data) and data[i] == 0xFF and data[i + 1] != 0xDA:
            n = 2 + (data[i + 2] << 8 | data[i + 3])
            body += pad + data[i:i + n]
            i += n
        body += pad + data[i:]
        with open(os.path.join(out, name), "wb") as f:
            f.write(body)
        back = cv2.imread(os.path.join(out, name), cv2.IMREAD_UNCHANGED)
        if back is None:
            lines.append("- - %s\n" % name)
        else:
            lines.append("%d %d %s\n" % (back.shape[1], back.shape[0], name))
    return lines


def found(top):
    """Every image under top that cv2 reads, with its size."""
    lines = []
    exts = (".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".pnm", ".bmp", ".tif", ".tiff")
    for root, _, names in sorted(os.walk(top)):
        for name in sorted(names):
            path = os.path.abspath(os.path.join(root, name))
            if not name.lower().endswith(exts):
                continue
            back = cv2.imread(path, cv2.IMREAD_UNCHANGED)
            if back is not None and "\n" not in path:
                lines.append("%d %d %s\n" % (back.shape[1], back.shape[0], path))
    return lines


if __name__ == "__main__":
    main()
