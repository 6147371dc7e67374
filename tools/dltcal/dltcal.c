/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* dltcal.c: the dltcal command: a dispatcher for its subcommands. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "session.h"

static const struct {
    const char *name;
    cli_command run;
    const char *summary;
} commands[] = {
    {"detect", cmd_detect, "find AprilTags in images; print apriltag --vnlog detections"},
    {"points", cmd_points, "join detections and a target layout into correspondences"},
    {"corners", cmd_corners, "a flat AprilTag grid's detections as mrcal's corners.vnl"},
    {"calibrate", cmd_calibrate, "calibrate cameras (lens models, shared intrinsics, outliers); write .cameramodel files"},
    {"calibrate-rig", cmd_calibrate_rig, "calibrate several cameras together from a wand or a board; a model per camera in one frame"},
    {"decompose", cmd_decompose, "split a 3x4 P into K, R, t, the centre, and the twin"},
    {"project", cmd_project, "project world points with a .cameramodel"},
    {"triangulate", cmd_triangulate, "3D points from the pixels of several calibrated cameras"},
    {"plot", cmd_plot, "draw residuals (gnuplot): vectors over each image, their histogram"},
    {"export", cmd_export, "camera models into OpenCV, ROS, COLMAP, Kalibr or Anipose files"},
    {"import", cmd_import, "OpenCV, ROS, COLMAP, Kalibr or Anipose files into camera models"},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: dltcal COMMAND [ARGS...]     (dltcal COMMAND --help for more)\n\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-13s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\n%s", DLTCAL_SESSION);
    fprintf(f, "\nSee dltcal(1); the library is dltcal(3). Version %s.\n", dltcal_version());
}

/* Standard output flushed and closed, and checked: a full disk or a
 * closed pipe must not look like success. Returns the exit status. */
static int finish(const char *sub, int status)
{
    const int failed = fflush(stdout) != 0 || ferror(stdout);
    const int e = errno;
    if (fclose(stdout) != 0 || failed) {
        cli_error(sub, "cannot write the standard output: %s",
                  strerror(failed ? e : errno));
        return status == CLI_OK ? CLI_USAGE : status;
    }
    return status;
}

int main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    int c;
    while ((c = cli_getopt(NULL, argc, argv, "+:h", longopts)) != -1) {
        if (c == 'h') {
            usage(stdout);
            return CLI_OK;
        } else if (c == 'V') {
            printf("dltcal %s\n", dltcal_version());
            return CLI_OK;
        }
        return CLI_USAGE;
    }
    if (optind >= argc) {
        usage(stderr);
        return CLI_USAGE;
    }
    const char *name = argv[optind];
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(name, commands[i].name))
            return finish(name, commands[i].run(argc - optind, argv + optind));
    cli_error(NULL, "unknown command '%s'", name); /* quoted: it is argv's */
    fputc('\n', stderr);
    usage(stderr);
    return CLI_USAGE;
}
