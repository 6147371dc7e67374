/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cli_target.c: a target layout and its detections: the arguments of
 * `dltcal points` and `dltcal corners`, and the reading and joining that
 * `points` and `calibrate --target` share. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cli_target_args(const char *sub, const char *option, const char *help, int argc,
                    char **argv, cli_target *t)
{
    enum { OPT_LAYOUT = 256, OPT_MRCAL_PIXELS };
    const struct option longopts[] = {
        {option, required_argument, NULL, OPT_LAYOUT},
        {"mrcal-pixels", no_argument, NULL, OPT_MRCAL_PIXELS},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    memset(t, 0, sizeof *t);
    optind = 0;
    int c;
    while ((c = cli_getopt(sub, argc, argv, "-:h", longopts)) != -1) {
        if (c == 'h') {
            fputs(help, stdout);
            return -1;
        } else if (c == OPT_LAYOUT) {
            t->layout = optarg;
        } else if (c == OPT_MRCAL_PIXELS) {
            t->mrcal_pixels = 1;
        } else if (c != 1 || cli_operand(sub, "DETECTIONS file", &t->detections, optarg)) {
            return CLI_USAGE;
        }
    }
    if (!t->layout || !t->detections) {
        cli_error(sub, "give --%s LAYOUT and a DETECTIONS file ('-': standard input) "
                  "(see --help)", option);
        return CLI_USAGE;
    }
    return CLI_OK;
}

int cli_read_target(const char *sub, const char *layout, const char *detections,
                    int mrcal_pixels, dltcal_views *views)
{
    dltcal_error err = {0};
    dltcal_layout l;
    dltcal_detections d;
    cli_files fs = {0}; /* one standard input */
    cli_files_add(&fs, layout, "LAYOUT", 0);
    cli_files_add(&fs, detections, "DETECTIONS", 0);
    const int apart = cli_files_check(sub, &fs);
    cli_files_free(&fs);
    if (apart != CLI_OK)
        return apart;
    if (dltcal_layout_read(layout, &l, &err) != DLTCAL_OK)
        return cli_fail(sub, &err);
    if (dltcal_detections_read(detections, mrcal_pixels, &d, &err) != DLTCAL_OK) {
        dltcal_layout_free(&l);
        return cli_fail(sub, &err);
    }
    char *notes = NULL;
    int st = dltcal_views_from_detections(&d, &l, views, &notes);
    dltcal_detections_free(&d);
    dltcal_layout_free(&l);
    if (st != DLTCAL_OK) {
        cli_error(sub, "%s", dltcal_strerror(st));
        return CLI_USAGE;
    }
    if (notes) {
        for (char *line = strtok(notes, "\n"); line; line = strtok(NULL, "\n"))
            cli_error(sub, "%s", line);
        dltcal_free(notes);
    }
    return CLI_OK;
}
