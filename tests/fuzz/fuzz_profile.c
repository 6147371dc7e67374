/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_profile.c: the camera profile reader (dltcal's, easyWand's, Argus's
 * rows), then each row's lens in every pixel convention and the writer and
 * reader again: a profile it accepts reads back to the bit. */
#include "fuzz.h" /* first: it defines _GNU_SOURCE */
#include <stdlib.h>
#include <string.h>
#include "dltcal_workflow.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[64], out[] = "/tmp/fuzz_profile.XXXXXX";
    int fd = -1;
    size_t n = 0, m = 0;
    dltcal_profile *p = NULL, *q = NULL;
    dltcal_error err = {0};
    if (fuzz_file(data, size, &fd, path, sizeof path) &&
        dltcal_profile_read(path, &n, &p, &err) == DLTCAL_OK) {
        for (size_t i = 0; i < n; i++)
            for (int conv = 0; conv < 4; conv++) {
                dltcal_lens l;
                dltcal_lens_from_profile(&p[i], (dltcal_pixels)conv, &l);
            }
        const int tmp = mkstemp(out);
        if (tmp >= 0 && dltcal_profile_write(out, n, p, &err) == DLTCAL_OK &&
            (dltcal_profile_read(out, &m, &q, &err) != DLTCAL_OK || m != n ||
             memcmp(p, q, n * sizeof *p) != 0))
            abort();
        if (tmp >= 0) {
            close(tmp);
            remove(out);
        }
    }
    dltcal_free(p);
    dltcal_free(q);
    if (fd >= 0)
        close(fd);
    return 0;
}
