/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_cameramodel.c: the .cameramodel reader on any input, and the
 * writer on what it accepts: the written file must read back to the same
 * model, every number to the bit (the writer's %.17g). */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "dltcal_workflow.h"

static void fail(const char *what, const dltcal_error *err)
{
    fprintf(stderr, "fuzz_cameramodel: round trip: %s (%s)\n", what, err ? err->message : "");
    abort();
}

/* back must be m exactly. */
static void compare(const dltcal_model *m, const dltcal_model *back)
{
    if (strcmp(m->lensmodel, back->lensmodel) != 0)
        fail("the lens model changed", NULL);
    if (m->nintrinsics != back->nintrinsics)
        fail("the number of intrinsics changed", NULL);
    for (int k = 0; k < m->nintrinsics; k++)
        if (m->intrinsics[k] != back->intrinsics[k])
            fail("an intrinsic changed", NULL);
    for (int k = 0; k < 6; k++)
        if (m->extrinsics[k] != back->extrinsics[k])
            fail("an extrinsic changed", NULL);
    if (m->imagersize[0] != back->imagersize[0] || m->imagersize[1] != back->imagersize[1])
        fail("the image size changed", NULL);
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    dltcal_model m;
    dltcal_error err = {0};
    if (dltcal_model_parse((const char *)data, size, "fuzz", &m, &err) != DLTCAL_OK)
        return 0;
    char path[64];
    snprintf(path, sizeof path, "/tmp/dltcal-fuzz-%d.cameramodel", (int)getpid());
    /* A comment of two lines: both must come out as comments. */
    int st = dltcal_model_write(path, &m, "fuzz\nround trip", &err);
    if (st == DLTCAL_EIO) { /* the disk, not the model */
        dltcal_model_free(&m);
        return 0;
    }
    if (st != DLTCAL_OK)
        fail("the writer refused a model the reader accepted", &err);
    dltcal_model back;
    if (dltcal_model_read(path, &back, &err) != DLTCAL_OK)
        fail("the written file does not read back", &err);
    compare(&m, &back);
    dltcal_model_free(&back);
    unlink(path);
    dltcal_model_free(&m);
    return 0;
}
