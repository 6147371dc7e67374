/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* triangulate.h: what the tests see of triangulate.c.
 * Internal header; never installed. */
#ifndef DLTCAL_TRIANGULATE_H
#define DLTCAL_TRIANGULATE_H

#include "dltcal.h"

/* For the tests: the points pixels[npoints * ncams] (at most the lanes of
 * one pass, 8 on x86-64; every camera sees each) solved by every clone of
 * the lanes' pass that this CPU runs (baseline, AVX2, AVX-512), refined
 * or linear, and the results compared byte for byte with the baseline's.
 * Returns how many clones ran (0 on builds without clones or lanes), -1 if
 * one differs, -2 if the cameras do not take the lanes (lens cameras, more
 * than 8, or no frame). */
int dltcal__triangulate_clones_agree(size_t ncams, const dltcal_rig_camera *cams,
                                     size_t npoints, const dltcal_point2 *pixels,
                                     int linear);

#endif
