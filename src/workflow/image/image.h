/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* image.h: what the image layer (src/workflow/image/: image sizes,
 * AprilTag detection) shares. Uses io/ and records/. Internal header;
 * never installed. */
#ifndef DLTCAL_WF_IMAGE_H
#define DLTCAL_WF_IMAGE_H

#include "records/records.h"

/* The width and height an image's header claims (imagesize.c), whatever
 * their product: dltcal_image_size() without its DLTCAL_MAX_IMAGE_PIXELS
 * limit, for the detector, which has its own (max_pixels). */
int dltcal__image_header(const char *path, unsigned long *width,
                         unsigned long *height, dltcal_error *err);

#endif
