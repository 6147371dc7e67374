/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_dlt.c: the DLT coefficient reader (11 rows, and a plane's 8) on
 * any input, and on what it accepts the writer: the coefficients written
 * must read back to the same doubles. */
#include "fuzz.h"
#include <stdlib.h>
#include <string.h>
#include "dltcal_workflow.h"

static void round_trip(int rows, size_t n, const double *L)
{
    char path[64];
    dltcal_error err = {0};
    size_t m;
    double *back;
    snprintf(path, sizeof path, "/tmp/dltcal-fuzz-%d.csv", (int)getpid());
    if (dltcal_dlt_write(path, rows, n, L, &err) == DLTCAL_EIO)
        return; /* the disk */
    if (dltcal_dlt_read(path, rows, &m, &back, &err) != DLTCAL_OK || m != n ||
        memcmp(back, L, n * (size_t)rows * sizeof *L) != 0) {
        fprintf(stderr, "fuzz_dlt: round trip: %s\n", err.message);
        abort();
    }
    unlink(path);
    dltcal_free(back);
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    for (int rows = 8; rows <= 11; rows += 3) {
        size_t n;
        double *L;
        dltcal_error err = {0};
        if (dltcal_dlt_parse((const char *)data, size, "fuzz", rows, &n, &L, &err) ==
            DLTCAL_OK) {
            round_trip(rows, n, L);
            dltcal_free(L);
        }
    }
    return 0;
}
