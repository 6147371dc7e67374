/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_wand.c: wand mode of dltcal calibrate-rig. */
#include "cmd_rig.h"

int rig_wand_read(const rig_options *o, rig_data *d)
{
    (void)o;
    (void)d;
    cli_error(RIG_SUB, "wand mode: not yet");
    return CLI_USAGE;
}
