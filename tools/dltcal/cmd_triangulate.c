/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_triangulate.c: dltcal triangulate: 3D points from the pixels of
 * several calibrated cameras, frame by frame. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_triangulate.h"

static const char help[] =
    "usage: dltcal triangulate (--dlt FILE [--pixels CONV] [--imagersize W H] |\n"
    "                           --models MODEL,MODEL,...)\n"
    "                          [--wand A,B,LENGTH] [--xyzpts FILE] [--linear]\n"
    "                          [--sigma-px S] [--jobs N] [--min-likelihood P]\n"
    "                          TRACKS | DLC_CSV...\n"
    "\n"
    "Triangulate the points of TRACKS, frame by frame, from the cameras of\n"
    "--dlt FILE (the 11 DLT coefficients of DLTdv, DLTcal, easyWand or Argus:\n"
    "11 rows, a column per camera) or of --models (mrcal .cameramodel files,\n"
    "any supported lens model, posed in one world frame). TRACKS is a vnlog\n"
    "'# frame point camera u v' (camera: 1-based position in the camera list)\n"
    "or DLTdv's and Argus's xypts.csv (a header pt1_cam1_X,pt1_cam1_Y,...,\n"
    "one row per frame, NaN or empty for unseen), told apart by content; or\n"
    "DeepLabCut's CSV, one file per camera in the cameras' order (its body\n"
    "parts, matched by name, are points 1, 2, ... named in '## point' lines;\n"
    "--min-likelihood P: a point below P is unseen; default 0).\n"
    "\n"
    "The pixels of TRACKS, and the DLT coefficients, are in the convention\n"
    "--pixels CONV: opencv (the default: 0-based pixel centres, y down),\n"
    "matlab (1-based, y down: DLTdv 8, DLTcal 8), bottom-left (1-based, y up:\n"
    "DLTdv 5-7, DLTcal 5), bottom-left-0 (0-based, y up: Argus). The y-up\n"
    "ones need the image height: --imagersize W H with --dlt, each model's\n"
    "own with --models.\n"
    "\n"
    "Each point is triangulated from every camera that sees it (the linear\n"
    "solution, then refined to the least reprojection error unless --linear).\n"
    "Standard output is a vnlog, one row per frame and point a camera saw:\n"
    "  frame point X Y Z ncams rms_px dltdv_res_px sigma_X sigma_Y sigma_Z\n"
    "  max_ray_angle_deg status\n"
    "rms_px is sqrt(sum(du^2 + dv^2) / n) over the n cameras; dltdv_res_px is\n"
    "the residual DLTdv and Argus print, sqrt(sum(du^2 + dv^2) / (2n - 3));\n"
    "the sigmas are for --sigma-px S (default 1) of pixel noise; status is ok,\n"
    "unseen (fewer than 2 cameras), behind-camera or parallel-rays.\n"
    "--xyzpts FILE also writes DLTdv's xyzpts.csv, and its xyzres.csv beside\n"
    "it. --wand A,B,LENGTH (points A and B are the ends of a wand LENGTH long)\n"
    "reports the wand's measured length: frames, mean, SD and the wand score\n"
    "100 SD / mean (%), on stderr and as a trailing '##' comment.\n"
    "\n"
    "--jobs N triangulates N frames at once (default: the number of\n"
    "processors); the output is the same for every N.\n"
    "\n"
    "Options and operands may come in any order. Exit status: 0 (each point's\n"
    "status says whether it was triangulated); 1 if no point could be, or\n"
    "the wand's ends never were; 2 for bad arguments or input.\n";

/* The long options: X(value, name, has_arg), once for the enum and the
 * table. */
#define TRIANGULATE_OPTIONS(X)                        \
    X(OPT_DLT, "dlt", required_argument)              \
    X(OPT_MODELS, "models", required_argument)        \
    X(OPT_PIXELS, "pixels", required_argument)        \
    X(OPT_IMAGERSIZE, "imagersize", required_argument) \
    X(OPT_WAND, "wand", required_argument)            \
    X(OPT_XYZPTS, "xyzpts", required_argument)        \
    X(OPT_LINEAR, "linear", no_argument)              \
    X(OPT_SIGMA, "sigma-px", required_argument)       \
    X(OPT_JOBS, "jobs", required_argument)            \
    X(OPT_MIN_LIKELIHOOD, "min-likelihood", required_argument)

#define OPT_ENUM_(value, name, has_arg) value,
#define OPT_ENTRY_(value, name, has_arg) {name, has_arg, NULL, value},
enum { OPT_FIRST_ = 255, TRIANGULATE_OPTIONS(OPT_ENUM_) };
static const struct option longopts[] = {
    TRIANGULATE_OPTIONS(OPT_ENTRY_)
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};
#undef OPT_ENUM_
#undef OPT_ENTRY_

/* --wand A,B,LENGTH. */
static int wand_arg(const char *text, tri_args *a)
{
    char *end;
    a->wand_a = strtol(text, &end, 10);
    if (*end == ',')
        a->wand_b = strtol(end + 1, &end, 10);
    if (*end == ',')
        a->wand_length = strtod(end + 1, &end);
    if (*end || !(a->wand_length > 0) || !isfinite(a->wand_length) ||
        a->wand_a == a->wand_b) {
        cli_error("triangulate", "--wand %s: give A,B,LENGTH (two different points and "
                  "a length > 0)", text);
        return CLI_USAGE;
    }
    a->wand = 1;
    return CLI_OK;
}

static int take_option(int c, int argc, char **argv, tri_args *a)
{
    switch (c) {
    case OPT_DLT: a->dlt = optarg; return CLI_OK;
    case OPT_MODELS: a->models = optarg; return CLI_OK;
    case OPT_XYZPTS:
        if (strcmp(optarg, "-") == 0) {
            cli_error("triangulate", "--xyzpts -: standard output holds the vnlog; give "
                      "xyzpts.csv a file's name");
            return CLI_USAGE;
        }
        a->xyzpts = optarg;
        return CLI_OK;
    case OPT_LINEAR: a->opt.linear = 1; return CLI_OK;
    case OPT_WAND: return wand_arg(optarg, a);
    case OPT_JOBS: return cli_jobs_option("triangulate", optarg, &a->jobs);
    case OPT_SIGMA: return cli_positive("triangulate", "--sigma-px", optarg, &a->opt.sigma_px);
    case OPT_MIN_LIKELIHOOD:
        a->have_min = 1;
        if (cli_at_least("triangulate", "--min-likelihood", optarg, 0, &a->min_likelihood))
            return CLI_USAGE;
        if (a->min_likelihood <= 1)
            return CLI_OK;
        cli_error("triangulate", "--min-likelihood %s: a likelihood is 0 to 1", optarg);
        return CLI_USAGE;
    case OPT_IMAGERSIZE:
        a->have_size = 1;
        return cli_imagersize("triangulate", argc, argv, a->size);
    case OPT_PIXELS:
        if (dltcal_pixels_from_name(optarg, &a->pixels) == DLTCAL_OK)
            return CLI_OK;
        cli_error("triangulate", "--pixels %s: not one of opencv, matlab, bottom-left, "
                  "bottom-left-0", optarg);
        return CLI_USAGE;
    }
    return CLI_USAGE;
}

/* Returns CLI_OK, CLI_USAGE (printed) or -1 (the help printed).
 * a->tracks is malloc'ed (the caller frees it). */
static int parse_args(int argc, char **argv, tri_args *a)
{
    memset(a, 0, sizeof *a);
    a->jobs = cli_jobs_default();
    a->tracks = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *a->tracks);
    if (!a->tracks) {
        cli_error("triangulate", "out of memory");
        return CLI_USAGE;
    }
    optind = 0;
    int c;
    while ((c = cli_getopt("triangulate", argc, argv, "-:h", longopts)) != -1) {
        if (c == 'h') {
            fputs(help, stdout);
            return -1;
        }
        if (c == 1)
            a->tracks[a->ntracks++] = optarg;
        else if (c == '?' || take_option(c, argc, argv, a))
            return CLI_USAGE;
    }
    if (a->have_min && a->ntracks == 1) {
        cli_error("triangulate", "--min-likelihood is for DeepLabCut's CSV, a file per "
                  "camera");
        return CLI_USAGE;
    }
    if (!a->dlt == !a->models) {
        cli_error("triangulate", "give the cameras: --dlt FILE or --models MODEL,...");
        return CLI_USAGE;
    }
    if (!a->ntracks) {
        cli_error("triangulate", "no TRACKS file (a vnlog '# frame point camera u v', "
                  "an xypts.csv, or DeepLabCut's CSV of each camera; '-' for standard "
                  "input)");
        return CLI_USAGE;
    }
    if (a->dlt && dltcal_pixels_needs_height(a->pixels) && !a->have_size) {
        cli_error("triangulate", "--pixels %s flips y: give the image height with "
                  "--imagersize W H", dltcal_pixels_name(a->pixels));
        return CLI_USAGE;
    }
    return CLI_OK;
}

int cmd_triangulate(int argc, char **argv)
{
    tri_args a;
    int st = parse_args(argc, argv, &a);
    if (st) {
        free(a.tracks);
        return st < 0 ? CLI_OK : st;
    }
    tri_rig rig = {0};
    dltcal_tracks t = {0};
    cli_files fs = {0};
    st = tri_camera_files(&a, &rig, &fs);
    for (size_t k = 0; k < a.ntracks; k++)
        cli_files_add(&fs, a.tracks[k], "TRACKS", 0);
    if (st == CLI_OK)
        st = tri_output_files(&a, &rig, &fs);
    if (st == CLI_OK)
        st = cli_files_check("triangulate", &fs);
    if (st == CLI_OK)
        st = tri_read_cameras(&a, &rig);
    if (st == CLI_OK)
        st = tri_read_tracks(&a, &rig, &t);
    if (st == CLI_OK)
        st = tri_run(&a, &rig, &t);
    cli_files_free(&fs);
    dltcal_tracks_free(&t);
    tri_rig_free(&rig);
    free(a.tracks);
    return st;
}
