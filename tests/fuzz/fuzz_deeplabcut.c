/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fuzz_deeplabcut.c: DeepLabCut's CSV reader on any input: the first byte
 * the likelihood cut (0 to 1 in 256ths), the rest one file per camera,
 * split at each byte 0x1e (at most 4); what it accepts names every point
 * and holds only finite pixels of its cameras. */
#include "fuzz.h"
#include <stdlib.h>
#include <string.h>
#include "dltcal_workflow.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    if (size < 1)
        return 0;
    const char *texts[4], *names[4] = {"c1", "c2", "c3", "c4"};
    size_t lens[4], n = 0;
    const char *p = (const char *)data + 1, *end = (const char *)data + size;
    while (n < 4) {
        const char *sep = memchr(p, 0x1e, (size_t)(end - p));
        texts[n] = p;
        lens[n] = (size_t)((sep && n + 1 < 4 ? sep : end) - p);
        n++;
        if (!sep || n == 4)
            break;
        p = sep + 1;
    }
    dltcal_tracks t;
    dltcal_error err = {0};
    if (dltcal_deeplabcut_parse(n, texts, lens, names, data[0] / 255.0, &t, &err) ==
        DLTCAL_OK) {
        int bad = !t.point_name || t.format != DLTCAL_TRACKS_DEEPLABCUT;
        for (size_t i = 0; !bad && i < t.npoints; i++)
            bad |= !t.point_name[i] || t.point[i] != (long)i + 1;
        for (size_t o = 0; o < t.nobs; o++)
            bad |= t.obs[o].camera >= n || !(t.obs[o].q.u - t.obs[o].q.u == 0);
        if (bad) {
            fprintf(stderr, "fuzz_deeplabcut: the tracks break their own rules\n");
            abort();
        }
        dltcal_tracks_free(&t);
    }
    return 0;
}
