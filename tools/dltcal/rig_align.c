/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_align.c: the world frame of dltcal calibrate-rig's rig: a board
 * rig's (camera 0's, or the board's at its first instant). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cmd_rig.h"

/* --world board: the board's own frame at its first instant taking part
 * (its input's frame: the grid's first corner at board_origin). */
static int board_frame(rig_data *d)
{
    for (size_t b = 0; b < d->nbodies; b++) {
        const dltcal_rig_body *body = &d->bodies[b];
        if (body->kind != DLTCAL_RIG_BOARD || body->status != DLTCAL_OK)
            continue;
        double R[3][3], Rt[3][3], t[3];
        dltcal_rodrigues_to_matrix(body->x, R);
        const double o[3] = {d->board_origin[0], d->board_origin[1], 0};
        for (int i = 0; i < 3; i++) {
            t[i] = o[i];
            for (int j = 0; j < 3; j++) {
                Rt[i][j] = R[j][i];
                t[i] -= R[j][i] * body->x[3 + j];
            }
        }
        const int st = dltcal_rig_transform(&d->rig, (const double(*)[3])Rt, t, 1);
        if (st != DLTCAL_OK)
            cli_error(RIG_SUB, "--world board: %s", dltcal_strerror(st));
        return st == DLTCAL_OK ? CLI_OK : CLI_PARTIAL;
    }
    return CLI_OK;
}

int rig_align_ready(const rig_options *o)
{
    (void)o;
    return CLI_OK;
}

int rig_align(const rig_options *o, rig_data *d, rig_frame *f)
{
    memset(f, 0, sizeof *f);
    if (d->boards && o->world == RIG_WORLD_BOARD)
        return board_frame(d);
    return CLI_OK;
}
