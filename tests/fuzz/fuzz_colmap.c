/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_colmap.c: COLMAP's cameras.txt and images.txt readers on any
 * input (the part before the first byte 0x1e is cameras.txt, the rest,
 * when there is a 0x1e, images.txt), then its writer and the reader
 * again: the lenses and sizes to the bit (the poses go through
 * quaternions). */
#include "fuzz_cameras.h"

static char images[64];

static int colmap_read(const char *path, size_t *n, dltcal_xcamera **c, dltcal_error *err)
{
    return dltcal_colmap_read(path, images[0] ? images : NULL, n, c, err);
}

static int colmap_write(const char *path, size_t n, const dltcal_xcamera *c, dltcal_error *err)
{
    snprintf(images, sizeof images, "/tmp/dltcal-fuzz-%d-images.txt", (int)getpid());
    const int st = dltcal_colmap_write(path, images, n, c, err);
    return st;
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    const unsigned char *sep = memchr(data, 0x1e, size);
    char ipath[64];
    int ifd = -1;
    images[0] = 0;
    if (sep && fuzz_file(sep + 1, size - (size_t)(sep + 1 - data), &ifd, ipath, sizeof ipath))
        snprintf(images, sizeof images, "%s", ipath);
    fuzz_cameras("colmap", colmap_read, colmap_write, 0, data, sep ? (size_t)(sep - data) : size);
    if (ifd >= 0)
        close(ifd);
    if (images[0] == '/' && strncmp(images, "/tmp/", 5) == 0)
        unlink(images);
    return 0;
}
