/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_imagesize.c: the image-size reader (PNG, JPEG, PGM, BMP, TIFF
 * headers) on any file: a size it accepts is never 0 and never more than
 * DLTCAL_MAX_IMAGE_PIXELS. */
#include "fuzz.h" /* first: it defines _GNU_SOURCE */
#include <stdlib.h>
#include "dltcal_workflow.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[64];
    int fd = -1;
    if (fuzz_file(data, size, &fd, path, sizeof path)) {
        dltcal_error err = {0};
        unsigned w, h;
        if (dltcal_image_size(path, &w, &h, &err) == DLTCAL_OK &&
            (w == 0 || h == 0 || w > DLTCAL_MAX_IMAGE_PIXELS / h))
            abort();
    }
    if (fd >= 0)
        close(fd);
    return 0;
}
