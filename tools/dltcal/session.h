/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* session.h: the short session that opens `dltcal --help`, dltcal(1) and the
 * README (tests/tree/run_examples.sh runs the README's and checks that the
 * three agree). */
#ifndef DLTCAL_SESSION_H
#define DLTCAL_SESSION_H
#define DLTCAL_SESSION                                                         \
    "A session, in the source tree after `make demo`:\n"                        \
    "  $ build/dltcal detect build/demo/cam*.pgm > build/detections.vnl\n"      \
    "  $ build/dltcal calibrate --target build/demo/rig.vnl build/detections.vnl --outdir build/models | vnl-filter -p image,fx,fy,cx,cy,status\n" \
    "  $ build/dltcal project build/models/cam0.cameramodel build/demo/rig.vnl | head -3\n"
#endif
