/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_vnlog.c: the vnlog reader takes any input without a crash, a leak
 * or an undefined operation (ASan, UBSan). */
#include <stddef.h>
#include "dltcal_workflow.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    dltcal_vnlog *v;
    dltcal_error err = {0};
    if (dltcal_vnlog_open_text((const char *)data, size, "fuzz", &v, &err) != DLTCAL_OK)
        return 0;
    int ncols = dltcal_vnlog_columns(v);
    while (dltcal_vnlog_next(v, &err) == 1)
        for (int c = 0; c < ncols; c++) {
            double x;
            dltcal_vnlog_field(v, c);
            dltcal_vnlog_number(v, c, &x, &err);
        }
    dltcal_vnlog_close(v);
    return 0;
}
