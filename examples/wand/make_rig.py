#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""make_rig.py: the wand rig of dltcal-calibrate-rig(1)'s, dltcal-rigs(7)'s
and the README's examples, made with numpy and mrcal.project
(tests/dltcal/rigtest.py), seeded; run by hand, once (Debian's
/usr/bin/python3, which has mrcal): ./make_rig.py

  cam0.cameramodel ... cam2.cameramodel   the cameras' intrinsics as a
                                          lab has them (their poses are
                                          the truth, which calibrate-rig
                                          does not read)
  wand.vnl      a 0.5 m wand at 120 instants, 0.3 px of noise, as a
                tracker gives it: '# frame point camera u v'
  axes.vnl      the 4 axis points (origin, +x, +y side, +z side), frame 1
  markers.vnl   two markers over 20 frames, to triangulate afterwards
  corners.vnl   a 6 x 5 board (0.1 m) at 8 instants seen by cameras 0
                and 1, as mrcal's corners.vnl (frameNNN-camK.png)
"""
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "dltcal"))
import rigtest as rt  # noqa: E402

rng = np.random.default_rng(2026)
cams = rt.cameras(rng, 3, "LENSMODEL_OPENCV5")
rt.write_models(cams, [os.path.join(HERE, "cam%d.cameramodel" % k) for k in range(3)])
ends = rt.wand_frames(rng, 120, 0.5)
open(os.path.join(HERE, "wand.vnl"), "w").write(rt.tracks_text(cams, ends, 0.3, rng))
axes = [[(0, 0, 0), (0.4, 0, 0), (0, 0.3, 0), (0, 0, 0.3)]]
open(os.path.join(HERE, "axes.vnl"), "w").write(rt.tracks_text(cams, axes, 0.3, rng))
t = np.linspace(0, 1, 20)[:, None]
markers = np.stack([np.c_[0.3 * np.cos(3 * t), 0.2 * t, 0.3 * np.sin(3 * t)],
                    np.c_[-0.2 + 0.1 * t, 0.1 * np.sin(5 * t), 0.1 * t]], axis=1)
open(os.path.join(HERE, "markers.vnl"), "w").write(rt.tracks_text(cams, markers, 0.3, rng))
poses = rt.board_poses(rng, 8, 6, 5, 0.1)
text, _ = rt.board_corners(cams[:2], poses, 6, 5, 0.1, 0.3, rng)
open(os.path.join(HERE, "corners.vnl"), "w").write(text)
