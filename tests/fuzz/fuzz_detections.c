/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_detections.c: the detections reader on any input, and the join of
 * what it accepts with a fixed layout. */
#include "fuzz.h"
#include <stdlib.h>
#include "dltcal_workflow.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[64];
    int fd;
    const char *p = fuzz_file(data, size, &fd, path, sizeof path);
    if (p) {
        dltcal_detections d;
        dltcal_error err = {0};
        if (dltcal_detections_read(p, (int)(size & 1), &d, &err) == DLTCAL_OK) {
            dltcal_layout_point pts[8];
            for (int k = 0; k < 8; k++) {
                pts[k].tag_id = k / 4;
                pts[k].corner = k % 4;
                pts[k].X.x = k;
                pts[k].X.y = k * k;
                pts[k].X.z = 1;
                pts[k].line = 0;
            }
            dltcal_layout l = {8, pts};
            dltcal_views v;
            char *notes;
            if (dltcal_views_from_detections(&d, &l, &v, &notes) == DLTCAL_OK) {
                dltcal_free(notes);
                dltcal_views_free(&v);
            }
            dltcal_detections_free(&d);
        }
    }
    if (fd >= 0)
        close(fd);
    return 0;
}
