/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_cameras.h: what the fuzz targets of other programs' camera files
 * share: the reader on any input, then, on what it accepts, the writer of
 * the same format and the reader again: the same lens, to the bit, and
 * the same image sizes (and names and poses, when the format keeps them
 * exactly); a camera the reader accepts, the writer must take, unless the
 * format cannot hold it (DLTCAL_EUNSUPPORTED) or the disk fails. */
#ifndef DLTCAL_FUZZ_CAMERAS_H
#define DLTCAL_FUZZ_CAMERAS_H
#include "fuzz.h"
#include <stdlib.h>
#include <string.h>
#include "dltcal_workflow.h"

typedef int (*fuzz_reader)(const char *path, size_t *n, dltcal_xcamera **c,
                           dltcal_error *err);
typedef int (*fuzz_writer)(const char *path, size_t n, const dltcal_xcamera *c,
                           dltcal_error *err);

static void fuzz_fail(const char *fmt, const char *what, const dltcal_error *err)
{
    fprintf(stderr, "fuzz %s: round trip: %s (%s)\n", fmt, what, err->message);
    abort();
}

/* c[n] written by write and read back by read: the same cameras. names:
 * the names and poses kept too. */
static void fuzz_round_trip(const char *fmt, fuzz_reader read, fuzz_writer write,
                            const dltcal_xcamera *c, size_t n, int names)
{
    char path[64];
    dltcal_error err = {0};
    dltcal_xcamera *back;
    size_t m;
    snprintf(path, sizeof path, "/tmp/dltcal-fuzz-%d.%s", (int)getpid(), fmt);
    const int st = write(path, n, c, &err);
    if (st == DLTCAL_EIO || st == DLTCAL_EUNSUPPORTED)
        return;
    if (st != DLTCAL_OK)
        fuzz_fail(fmt, "the writer refused cameras the reader accepted", &err);
    if (read(path, &m, &back, &err) != DLTCAL_OK)
        fuzz_fail(fmt, "the written file does not read back", &err);
    unlink(path);
    if (m != n)
        fuzz_fail(fmt, "another number of cameras", &err);
    for (size_t i = 0; i < n; i++)
        if (back[i].lens.lensmodel != c[i].lens.lensmodel ||
            memcmp(back[i].lens.p, c[i].lens.p, sizeof c[i].lens.p) != 0 ||
            back[i].imagersize[0] != c[i].imagersize[0] ||
            back[i].imagersize[1] != c[i].imagersize[1] ||
            (names && (strcmp(back[i].name, c[i].name) != 0 ||
                       memcmp(back[i].rt, c[i].rt, sizeof c[i].rt) != 0)))
            fuzz_fail(fmt, "a camera changed", &err);
    dltcal_free(back);
}

/* The reader on data, then the round trip. */
static int fuzz_cameras(const char *fmt, fuzz_reader read, fuzz_writer write, int names,
                        const unsigned char *data, size_t size)
{
    char path[64];
    int fd;
    const char *p = fuzz_file(data, size, &fd, path, sizeof path);
    dltcal_xcamera *c;
    size_t n;
    dltcal_error err = {0};
    if (p && read(p, &n, &c, &err) == DLTCAL_OK) {
        fuzz_round_trip(fmt, read, write, c, n, names);
        dltcal_free(c);
    }
    if (fd >= 0)
        close(fd);
    return 0;
}
#endif
