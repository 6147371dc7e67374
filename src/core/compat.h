/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* compat.h: the core's functions of 0.2.0 that 0.3.0 renamed, as 0.2.0
 * declared them (compat.c defines them; tests/tree/compat_0_2.c calls
 * them as a 0.2.0 program does). Internal header; never installed. */
#ifndef DLTCAL_CORE_COMPAT_H
#define DLTCAL_CORE_COMPAT_H

#include "dltcal.h"

/* 0.2.0's pixel-convention converters, named export and import. */
DLTCAL_API int dltcal_pixels_export(dltcal_pixels conv, double height, size_t n,
                                    const dltcal_point2 *in, dltcal_point2 *out);
DLTCAL_API int dltcal_pixels_import(dltcal_pixels conv, double height, size_t n,
                                    const dltcal_point2 *in, dltcal_point2 *out);
DLTCAL_API int dltcal_projection_export(dltcal_pixels conv, double height,
                                        const dltcal_projection *in,
                                        dltcal_projection *out);
DLTCAL_API int dltcal_projection_import(dltcal_pixels conv, double height,
                                        const dltcal_projection *in,
                                        dltcal_projection *out);
DLTCAL_API int dltcal_homography_export(dltcal_pixels conv, double height,
                                        const dltcal_homography *in,
                                        dltcal_homography *out);
DLTCAL_API int dltcal_homography_import(dltcal_pixels conv, double height,
                                        const dltcal_homography *in,
                                        dltcal_homography *out);

#endif
