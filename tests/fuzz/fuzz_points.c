/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_points.c: the correspondences reader (# image X Y Z u v) on any
 * input, and what it accepts calibrated, view by view (the core on
 * whatever finite points a file holds). */
#include "fuzz.h"
#include "dltcal_workflow.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[64];
    int fd;
    const char *p = fuzz_file(data, size, &fd, path, sizeof path);
    dltcal_views v;
    dltcal_error err = {0};
    if (p && dltcal_points_read(p, &v, &err) == DLTCAL_OK) {
        for (size_t i = 0; i < v.nviews && i < 4; i++) {
            dltcal_camera cam;
            dltcal_report rep;
            (void)dltcal_calibrate(v.views[i].n, v.views[i].world, v.views[i].image, NULL,
                                   &cam, &rep);
        }
        dltcal_views_free(&v);
    }
    if (fd >= 0)
        close(fd);
    return 0;
}
