/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_caliscope.c: the reader of caliscope's xy.csv: what it accepts has
 * a view per camera and instant, each with at least one finite point. */
#include "fuzz.h" /* first: it defines _GNU_SOURCE */
#include <math.h>
#include <stdlib.h>
#include "dltcal_workflow.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[64];
    int fd = -1;
    dltcal_views v;
    dltcal_error err = {0};
    if (fuzz_file(data, size, &fd, path, sizeof path) &&
        dltcal_caliscope_read(path, &v, &err) == DLTCAL_OK) {
        for (size_t i = 0; i < v.nviews; i++) {
            if (v.views[i].n == 0)
                abort();
            for (size_t j = 0; j < v.views[i].n; j++)
                if (!isfinite(v.views[i].image[j].u + v.views[i].world[j].z))
                    abort();
        }
        dltcal_views_free(&v);
    }
    if (fd >= 0)
        close(fd);
    return 0;
}
