/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_anipose.c: Anipose's calibration.toml reader (dltcal's TOML) on any
 * input, then its writer and the reader again: lenses, sizes, names and
 * poses to the bit (fuzz_cameras.h). */
#include "fuzz_cameras.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    return fuzz_cameras("toml", dltcal_anipose_read, dltcal_anipose_write, 1, data, size);
}
