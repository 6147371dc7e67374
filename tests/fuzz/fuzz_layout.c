/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_layout.c: the layout reader on any input, and the writer on what it
 * accepts: the written file must read back to the same points, every
 * coordinate to the bit (the writer's %.17g). */
#include "fuzz.h"
#include <stdlib.h>
#include "dltcal_workflow.h"

static void fail(const char *what, const dltcal_error *err)
{
    fprintf(stderr, "fuzz_layout: round trip: %s (%s)\n", what, err ? err->message : "");
    abort();
}

static void round_trip(const dltcal_layout *l)
{
    char path[64];
    dltcal_error err = {0};
    snprintf(path, sizeof path, "/tmp/dltcal-fuzz-%d.vnl", (int)getpid());
    /* One line: the layout writer puts "## " before the first line only
     * (a newline in its comment would start a data line). */
    int st = dltcal_layout_write(path, l, "fuzz round trip", &err);
    if (st == DLTCAL_EIO)
        return; /* the disk, not the layout */
    if (st != DLTCAL_OK)
        fail("the writer refused a layout the reader accepted", &err);
    dltcal_layout back;
    if (dltcal_layout_read(path, &back, &err) != DLTCAL_OK)
        fail("the written file does not read back", &err);
    unlink(path);
    if (back.n != l->n)
        fail("the number of points changed", NULL);
    for (size_t i = 0; i < l->n; i++) {
        const dltcal_layout_point *a = &l->points[i], *b = &back.points[i];
        if (a->tag_id != b->tag_id || a->corner != b->corner)
            fail("a point's tag or corner changed", NULL);
        if (a->X.x != b->X.x || a->X.y != b->X.y || a->X.z != b->X.z)
            fail("a coordinate changed", NULL);
    }
    dltcal_layout_free(&back);
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[64];
    int fd;
    const char *p = fuzz_file(data, size, &fd, path, sizeof path);
    if (p) {
        dltcal_layout l;
        dltcal_error err = {0};
        if (dltcal_layout_read(p, &l, &err) == DLTCAL_OK) {
            for (size_t i = 0; i < l.n; i++)
                if (dltcal_layout_find(&l, l.points[i].tag_id, l.points[i].corner) !=
                    &l.points[i])
                    fail("dltcal_layout_find does not find a point", NULL);
            round_trip(&l);
            dltcal_layout_free(&l);
        }
    }
    if (fd >= 0)
        close(fd);
    return 0;
}
