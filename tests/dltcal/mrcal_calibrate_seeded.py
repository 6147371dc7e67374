#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""mrcal_calibrate_seeded.py SEED ARGS...: Debian's mrcal-calibrate-cameras
(2.2) with ARGS, numpy's global generator seeded with SEED first, so that
its result does not change from run to run.

Why: when the lens model has more distortion parameters than its first
stages, mrcal-calibrate-cameras starts the extra ones at
(np.random.random(...) - 0.5) * 2e-6, unseeded; with LENSMODEL_OPENCV8 on
tests/data/mrcal-board that start decides between two minima (1 of 100
seeds measured reaches the worse one, k1 = -0.563 instead of -0.050). The
tool has no option for its seed, so it is run here with the seed set."""
import runpy
import sys

import numpy as np

TOOL = "/usr/bin/mrcal-calibrate-cameras"

if len(sys.argv) < 2 or not sys.argv[1].isdigit():
    sys.exit("usage: mrcal_calibrate_seeded.py SEED ARGS...")
np.random.seed(int(sys.argv[1]))
sys.argv = [TOOL] + sys.argv[2:]
runpy.run_path(TOOL, run_name="__main__")
