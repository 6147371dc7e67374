/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_ros.c: ROS's camera_info reader on any input, then its writer and
 * the reader again (fuzz_cameras.h). */
#include "fuzz_cameras.h"

static int ros_write(const char *path, size_t n, const dltcal_xcamera *c, dltcal_error *err)
{
    return n == 1 ? dltcal_ros_write(path, c, err) : DLTCAL_EUNSUPPORTED;
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    return fuzz_cameras("ros", dltcal_ros_read, ros_write, 0, data, size);
}
