/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* compat.c: the names of 0.2.0 that 0.3.0 changed, kept in the shared
 * library only (libdltcal.so.0), so that programs linked against 0.2.0 run
 * unchanged: each is the new function under its old name, with the same
 * arguments. Not declared in dltcal.h: a program built against 0.3 uses
 * the new names (NEWS has the table). Removed at 1.0.
 * tests/tree/check_abi.sh checks them against abi/libdltcal.abi and calls
 * each as a 0.2.0 program does (tests/tree/compat_0_2.c). */
#include "dltcal.h"
#include "compat.h"

int dltcal_pixels_export(dltcal_pixels conv, double height, size_t n,
                         const dltcal_point2 *in, dltcal_point2 *out)
{
    return dltcal_point2_to_convention(conv, height, n, in, out);
}

int dltcal_pixels_import(dltcal_pixels conv, double height, size_t n,
                         const dltcal_point2 *in, dltcal_point2 *out)
{
    return dltcal_point2_from_convention(conv, height, n, in, out);
}

int dltcal_projection_export(dltcal_pixels conv, double height,
                             const dltcal_projection *in, dltcal_projection *out)
{
    return dltcal_projection_to_convention(conv, height, in, out);
}

int dltcal_projection_import(dltcal_pixels conv, double height,
                             const dltcal_projection *in, dltcal_projection *out)
{
    return dltcal_projection_from_convention(conv, height, in, out);
}

int dltcal_homography_export(dltcal_pixels conv, double height,
                             const dltcal_homography *in, dltcal_homography *out)
{
    return dltcal_homography_to_convention(conv, height, in, out);
}

int dltcal_homography_import(dltcal_pixels conv, double height,
                             const dltcal_homography *in, dltcal_homography *out)
{
    return dltcal_homography_from_convention(conv, height, in, out);
}
