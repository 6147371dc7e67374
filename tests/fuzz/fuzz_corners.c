/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_corners.c: mrcal's corners reader on any input (a 3 x 2 board), and
 * the planar calibration of what it accepts. */
#include "fuzz.h"
#include <stdlib.h>
#include "dltcal_workflow.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[64];
    int fd;
    const char *p = fuzz_file(data, size, &fd, path, sizeof path);
    if (p) {
        dltcal_views v;
        dltcal_error err = {0};
        if (dltcal_corners_read(p, 0.1, 3, 2, &v, &err) == DLTCAL_OK) {
            dltcal_lens_view lv[8] = {{0}};
            unsigned char out[8][6];
            size_t n = v.nviews < 8 ? v.nviews : 8;
            for (size_t j = 0; j < n; j++) {
                lv[j].n = v.views[j].n;
                lv[j].world = v.views[j].world;
                lv[j].image = v.views[j].image;
                lv[j].weight = v.views[j].weight;
                lv[j].outlier = out[j];
            }
            dltcal_lens_options o = {0};
            o.reject_outliers = (int)(size & 1);
            o.skip_bad_views = 1;
            o.lensmodel = DLTCAL_LENS_OPENCV4;
            dltcal_lens lens;
            if (n)
                dltcal_calibrate_planar(n, lv, &o, &lens, NULL);
            dltcal_views_free(&v);
        }
    }
    if (fd >= 0)
        close(fd);
    return 0;
}
