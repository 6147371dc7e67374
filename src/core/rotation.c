/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rotation.c: rotation matrices and Rodrigues vectors (mrcal's and
 * OpenCV's r: the axis times the angle), both ways: the public names of
 * the core's own conversions (linalg.c), which need no libm, so that
 * firmware builds link them as they are. */
#include "dltcal.h"
#include "linalg.h"

void dltcal_rodrigues_to_matrix(const double r[3], double R[3][3])
{
    dltcal__rotvec_to_matrix(r, R);
}

void dltcal_matrix_to_rodrigues(double R[3][3], double r[3])
{
    dltcal__matrix_to_rotvec((const double(*)[3])R, r);
}
