/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_projection.c: the 3x4 P reader, and the decomposition of what it
 * accepts. */
#include <stddef.h>
#include "dltcal_workflow.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    dltcal_projection P;
    dltcal_error err = {0};
    if (dltcal_projection_parse((const char *)data, size, "fuzz", &P, &err) != DLTCAL_OK)
        return 0;
    dltcal_camera cam, twin;
    dltcal_decompose(&P, &cam, &twin);
    return 0;
}
