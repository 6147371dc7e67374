/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_board.h: board mode's board (rig_board.c) and its instants
 * (rig_instants.c), for dltcal calibrate-rig. */
#ifndef DLTCAL_RIG_BOARD_H
#define DLTCAL_RIG_BOARD_H

#include "cmd_rig.h"

/* The board: its points in its own frame, as mrcal's grid when they are
 * one (mark = row * grid_w + col, the point at (x0 + col spacing, y0 +
 * row spacing, 0)), else sorted (x, then y, then z) and found by search. */
typedef struct {
    size_t n;
    dltcal_point3 *X;   /* [n] */
    int grid_w, grid_h; /* 0: not a grid */
    double spacing, x0, y0;
} rig_board;

/* The mark of board point X, or -1 if X is not one. */
long rig_board_mark(const rig_board *b, const dltcal_point3 *X);

/* Match name against the glob pattern (*, ?, [...], \ escapes): 1 on a
 * match, with what each run of * and ? matched in key[cap] ('/' between
 * runs; [...] names no instant: it may tell the cameras apart); cap
 * rig_glob_cap(name) holds any key of name. */
int rig_glob_key(const char *pattern, const char *name, char *key, size_t cap);
size_t rig_glob_cap(const char *name);

/* A board body per instant of the views v (their cameras by o's globs)
 * into d. Returns CLI_OK or CLI_USAGE (printed). */
int rig_board_bodies(const rig_options *o, const dltcal_views *v, const rig_board *b,
                     rig_data *d);

#endif
