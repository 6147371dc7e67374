/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cli_profile.c: --dlt FILE with a distorting lens model (dltcal
 * calibrate, dltcal calibrate-rig): the camera profile beside FILE
 * (Argus's, easyWand's and DLTdv 8's cam# f w h cx cy AR k1 k2 t1 t2 k3),
 * written only when it holds every camera within PROFILE_MAX_MOVE_PX. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define PROFILE_MAX_MOVE_PX 0.05 /* as decompose's --max-skew-px */

char *cli_profile_path(const char *dlt)
{
    const char *slash = strrchr(dlt, '/'), *dot = strrchr(dlt, '.');
    size_t n = dot && dot > (slash ? slash + 1 : dlt) ? (size_t)(dot - dlt) : strlen(dlt);
    char *p = malloc(n + sizeof "-profile.txt");
    if (p) {
        memcpy(p, dlt, n);
        strcpy(p + n, "-profile.txt");
    }
    return p;
}

int cli_write_profile(const char *sub, dltcal_file_batch *b, const char *dlt,
                      dltcal_pixels pixels, size_t n, const dltcal_lens *lenses, const unsigned *sizes,
                      const char *const *names)
{
    dltcal_profile *pr = malloc((n ? n : 1) * sizeof *pr);
    char *path = cli_profile_path(dlt);
    int st = pr && path ? CLI_OK : CLI_USAGE;
    double worst = 0;
    for (size_t i = 0; st == CLI_OK && i < n; i++) {
        double move;
        int s = dltcal_profile_from_lens(&lenses[i], sizes[2 * i], sizes[2 * i + 1],
                                         pixels, &pr[i], &move);
        if (s != DLTCAL_OK || !(move <= PROFILE_MAX_MOVE_PX)) {
            cli_error(sub, "--dlt %s: %s: no camera profile: %s", dlt, names[i],
                      s != DLTCAL_OK ? dltcal_strerror(s)
                                     : "its one focal length and no skew move a pixel by "
                                       "more than 0.05 px (fx and fy differ, or --skew)");
            st = CLI_USAGE;
        }
        worst = move > worst ? move : worst;
    }
    dltcal_error err = {0};
    if (st == CLI_OK && (b ? dltcal_profile_write_batch(b, path, n, pr, &err)
                           : dltcal_profile_write(path, n, pr, &err)) != DLTCAL_OK)
        st = cli_fail(sub, &err);
    else if (st == CLI_OK)
        cli_error(sub, "--dlt %s: the distortion is in the camera profile %s "
                  "(largest pixel move from its one focal length %.2g px)", dlt, path,
                  worst);
    if (!pr || !path)
        cli_error(sub, "out of memory");
    free(pr);
    free(path);
    return st;
}
