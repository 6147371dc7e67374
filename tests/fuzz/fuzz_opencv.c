/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_opencv.c: the OpenCV FileStorage reader (XML and YAML) on any
 * input, and on what it accepts the writers: the camera written as XML and
 * as YAML must read back to the same lens, every number to the bit. */
#include "fuzz.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "dltcal_workflow.h"

static void fail(const char *what, const dltcal_error *err)
{
    fprintf(stderr, "fuzz_opencv: round trip: %s (%s)\n", what, err->message);
    abort();
}

/* c written as XML (xml 1) or YAML, read back: the same lens and size. */
static void round_trip(const dltcal_xcamera *c, int xml)
{
    char path[64];
    dltcal_error err = {0};
    dltcal_xcamera *back;
    size_t n;
    snprintf(path, sizeof path, "/tmp/dltcal-fuzz-%d.%s", (int)getpid(), xml ? "xml" : "yml");
    int st = dltcal_opencv_write(path, c, NAN, xml, &err);
    if (st == DLTCAL_EIO || st == DLTCAL_EUNSUPPORTED) /* the disk; a skew */
        return;
    if (st != DLTCAL_OK)
        fail("the writer refused a camera the reader accepted", &err);
    if (dltcal_opencv_read(path, &n, &back, &err) != DLTCAL_OK)
        fail("the written file does not read back", &err);
    unlink(path);
    if (n != 1 || back->lens.lensmodel != c->lens.lensmodel ||
        memcmp(back->lens.p, c->lens.p, sizeof c->lens.p) != 0 ||
        back->imagersize[0] != c->imagersize[0] || back->imagersize[1] != c->imagersize[1])
        fail("the camera changed", &err);
    dltcal_free(back);
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[64];
    int fd;
    const char *p = fuzz_file(data, size, &fd, path, sizeof path);
    dltcal_xcamera *c;
    size_t n;
    dltcal_error err = {0};
    if (p && dltcal_opencv_read(p, &n, &c, &err) == DLTCAL_OK) {
        round_trip(c, 1);
        round_trip(c, 0);
        dltcal_free(c);
    }
    if (fd >= 0)
        close(fd);
    return 0;
}
