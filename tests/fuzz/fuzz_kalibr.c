/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_kalibr.c: Kalibr's camchain reader on any input, then its writer
 * and the reader again (fuzz_cameras.h; the poses go through 4x4
 * matrices, so only the lenses must come back to the bit). */
#include "fuzz_cameras.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    return fuzz_cameras("kalibr", dltcal_kalibr_read, dltcal_kalibr_write, 0, data, size);
}
