/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_calibrate.c: dltcal calibrate: each image's camera, its model, and a
 * vnlog summary. The parts are in calibrate_*.c (see cmd_calibrate.h). */
#include "cmd_calibrate.h"

/* The correspondences of --points, --corners-cache or --target. Returns
 * CLI_OK or CLI_USAGE (printed). */
static int read_inputs(const options *o, dltcal_views *views)
{
    dltcal_error err = {0};
    if (o->points)
        return dltcal_points_read(o->points, views, &err) == DLTCAL_OK
                   ? CLI_OK : cli_fail("calibrate", &err);
    if (o->corners)
        return dltcal_corners_read(o->corners, o->spacing, o->width_n,
                                   o->height_n, views, &err) == DLTCAL_OK
                   ? CLI_OK : cli_fail("calibrate", &err);
    return cli_read_target("calibrate", o->target, o->detections, o->mrcal_pixels, views);
}

/* The inputs, and an error if they hold no correspondence at all. */
static int read_some(const options *o, dltcal_views *views)
{
    if (read_inputs(o, views) != CLI_OK)
        return CLI_USAGE;
    if (views->nviews > 0)
        return CLI_OK;
    cli_error("calibrate", "%s: no correspondences (only a legend?)",
              o->points ? o->points : o->corners ? o->corners : o->detections);
    dltcal_views_free(views);
    return CLI_USAGE;
}

int cmd_calibrate(int argc, char **argv)
{
    options o;
    int status = calibrate_parse_args(argc, argv, &o);
    if (status)
        return status < 0 ? CLI_OK : status;
    dltcal_views views;
    if (read_some(&o, &views) != CLI_OK)
        return CLI_USAGE;
    calibration cal;
    status = calibration_make(&cal, &views);
    if (status == CLI_OK)
        status = calibrate_outputs_ready(&o, &views);
    if (status == CLI_OK)
        calibrate_models_make(&o, &cal);
    if (status == CLI_OK) {
        calibration_run(&cal, &o, &views);
        status = calibrate_write(&o, &views, &cal);
    }
    calibration_free(&cal);
    dltcal_views_free(&views);
    return status;
}
