/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_calibrate_rig.c: dltcal calibrate-rig: several cameras calibrated
 * together from a wand or a board, a model per camera in one world frame,
 * and a vnlog summary. The parts are in rig_*.c (see cmd_rig.h). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cmd_rig.h"

int cmd_calibrate_rig(int argc, char **argv)
{
    rig_options o;
    int st = rig_parse_args(argc, argv, &o);
    const char **globs = o.globs; /* rig_board_read may replace them */
    if (st) {
        free(globs);
        return st < 0 ? CLI_OK : st;
    }
    rig_data d = {0};
    rig_frame f;
    struct stat sb;
    const int made = stat(o.outdir, &sb) != 0; /* rig_outputs_ready makes it */
    st = o.wand ? rig_wand_read(&o, &d) : rig_board_read(&o, &d);
    if (st == CLI_OK)
        st = rig_cameras_free(&o, o.wand_free, &d);
    if (st == CLI_OK)
        st = rig_align_ready(&o, &d);
    if (st == CLI_OK)
        st = rig_outputs_ready(&o, &d);
    if (st == CLI_OK)
        st = rig_solve(&o, &d);
    if (st == CLI_OK)
        st = rig_align(&o, &d, &f);
    if (st == CLI_OK)
        st = rig_write(&o, &d, &f);
    if (st != CLI_OK && made)
        (void)rmdir(o.outdir); /* only when empty: nothing of it written */
    rig_data_free(&d);
    free(globs);
    return st;
}
