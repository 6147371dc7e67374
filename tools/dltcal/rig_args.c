/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_args.c: the command line of dltcal calibrate-rig. */
#include <getopt.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_rig.h"

static const char help[] =
    "usage: dltcal calibrate-rig START (WAND | BOARD) [FRAME] [OUTPUTS]\n"
    "  START   --models M,M,... | --profile FILE | --focal-px F[,F...]\n"
    "          [--imagersize W H] [--lensmodel NAME] [--free [I:]LIST]...\n"
    "          [--pixels CONV]\n"
    "  WAND    --wand-length L WANDTRACKS [--background TRACKS] [--wand-free]\n"
    "          [--min-likelihood P]\n"
    "  BOARD   GLOB... (one per camera) and one of\n"
    "          --corners-cache FILE --object-spacing S --object-width-n W\n"
    "          [--object-height-n H] | --target LAYOUT [--detections FILE]\n"
    "          [--mrcal-pixels] | --points FILE | --caliscope XY.CSV;\n"
    "          [--world camera0|board]\n"
    "  FRAME   --axes TRACKS | --plane TRACKS | --gravity TRACKS --fps F |\n"
    "          --reference XYZ --reference-tracks TRACKS\n"
    "  OUTPUTS [--outdir DIR] [--dlt FILE] [--residuals FILE]\n"
    "          [--export FORMAT]... [--no-optimization-inputs]\n"
    "  [--keep-outliers] [--k-sigma K] [--max-iterations N]\n"
    "\n"
    "Calibrate several cameras together: every camera's pose in one world\n"
    "frame and, as --free says, its intrinsics, by one bundle adjustment,\n"
    "from a wand (a bar of known length whose two ends the cameras track) or\n"
    "a board (a target of known points) that the cameras see at the same\n"
    "instants. No guess of the poses is needed.\n"
    "\n"
    "START, the intrinsics the rig starts from, one per camera in order:\n"
    "--models (mrcal .cameramodel files; their poses are not used), --profile\n"
    "(easyWand's, DLTdv 8's or dltcal's 12-column camera profile, or Argus's\n"
    "17-column sba profile; its principal point in the convention --pixels),\n"
    "or --focal-px F, a guess of every camera's focal length in pixels (or\n"
    "F,F,... one per camera; the principal point at the image centre). The\n"
    "image sizes are the models', the profile's, or --imagersize W H (else,\n"
    "in board mode, each camera's first image's). --lensmodel NAME calibrates\n"
    "that lens model (one of\n"
    " " CLI_LENSMODELS ";\n"
    "default: the start's own, extended with zeros). --free LIST names the\n"
    "intrinsics estimated for every camera, --free I:LIST for camera I (from\n"
    "0; it wins): names of the lens model (fx,fy,cx,cy,k1,...), 'all' (the\n"
    "default), 'core' (fx,fy,cx,cy) or 'none' (known intrinsics: the poses\n"
    "only). With --wand-free (points alone) and fewer than 8 cameras, every\n"
    "intrinsic free leaves the rig determined only up to a projective map:\n"
    "unless --free is given, cx and cy are then held, and stderr says so.\n"
    "\n"
    "WAND: WANDTRACKS holds the two ends of the wand, frame by frame, in a\n"
    "format 'dltcal triangulate' reads (vnlog '# frame point camera u v',\n"
    "camera from 1; DLTdv's or Argus's xypts.csv; DeepLabCut's CSV, a file\n"
    "per camera, as A.csv,B.csv,... in the cameras' order, --min-likelihood\n"
    "P leaving out a point below P), exactly two points, in the\n"
    "pixel convention --pixels CONV (opencv, the default, matlab, bottom-left,\n"
    "bottom-left-0). The wand is a rigid body of length L in the bundle\n"
    "adjustment (the unit of L is the rig's); with --wand-free its ends are\n"
    "free points, as easyWand and Argus have them, and the rig is scaled\n"
    "afterwards by L over the median of the wand lengths re-triangulated from\n"
    "its pixels. --background TRACKS adds points any cameras see.\n"
    "\n"
    "BOARD: one glob per camera, as mrcal-calibrate-cameras takes them\n"
    "('frame*-cam0.png' 'frame*-cam1.png'): what its * and ? match names the\n"
    "instant ([...] may tell the cameras apart), and images of one instant\n"
    "share one board pose. The corners are\n"
    "mrcal's corners.vnl (--corners-cache, a W x H grid of spacing S),\n"
    "AprilTag detections of a flat tag board on a grid (--target LAYOUT: its\n"
    "tags' corners 0, as 'dltcal corners' makes them; --detections FILE, or\n"
    "the images detected here), any board's points (--points FILE, the vnlog\n"
    "'# image X Y Z u v' of 'dltcal calibrate --points', X Y Z in the board's\n"
    "frame), or caliscope's xy.csv (--caliscope; its views are named\n"
    "syncS-camC: without globs, one camera per cam_id). The images need not\n"
    "exist (their names are matched against the globs). --world board puts\n"
    "the world in the board's frame at its first instant; camera0 (the\n"
    "default, mrcal's) in camera 0's.\n"
    "\n";

static const char help_more[] =
    "FRAME (wand mode; the rig is in camera 0's frame otherwise), each from\n"
    "tracks of the same cameras, triangulated with the final rig: --axes,\n"
    "points 1 to 4 the origin, a point on +x, one on the +y side in the x-y\n"
    "plane, one on the +z side (easyWand's and Argus's axis points);\n"
    "--plane, points on the floor (z up, towards the cameras); --gravity, a\n"
    "falling object's track filmed at --fps F (z up, its |g| reported);\n"
    "--reference XYZ, a vnlog '# point X Y Z' of surveyed points whose pixels\n"
    "are in --reference-tracks (a similarity fit, its residual reported). A\n"
    "frame that needs a reflection is refused: the +z axis point below the\n"
    "x-y plane, or a survey fitted better mirrored, is a y-up pixel file read\n"
    "as y-down (--pixels).\n"
    "\n"
    "The start is found without a guess, then refined: core intrinsics\n"
    "first, then all those free; outliers beyond --k-sigma K (default 5)\n"
    "times the noise are cut and the rig refined again, unless\n"
    "--keep-outliers; --max-iterations N per refinement (default 500).\n"
    "\n"
    "OUTPUTS, written only when the rig is found, each whole or not at all\n"
    "(the models together): DIR/camera-I.cameramodel for each camera I (DIR\n"
    "is --outdir, default .), posed in the world frame, with mrcal's\n"
    "optimization_inputs in board mode (mrcal-show-residuals,\n"
    "mrcal-show-projection-uncertainty and mrcal.optimize run on them) unless\n"
    "--no-optimization-inputs; --dlt FILE, the 11 DLT coefficients of each\n"
    "camera's undistorted pixels in the convention --pixels, with the camera\n"
    "profile FILE-profile.txt beside it for a distorting lens; --export\n"
    "FORMAT into DIR, any of:\n" CLI_FORMAT_HELP
    "(one file per camera for the one-camera formats: camera-I.yaml,\n"
    "camera-I.xml, camera-I-camera_info.yaml; calibration.toml, camchain.yaml,\n"
    "cameras.txt and images.txt for the others); --residuals FILE, every\n"
    "observation's residual as 'dltcal calibrate --residuals' writes it (the\n"
    "image column is the camera), which 'dltcal plot residuals' draws per\n"
    "camera.\n"
    "\n"
    "Standard output gets a vnlog summary, one row per camera:\n"
    "  camera lensmodel n outliers rms_px fx fy cx cy [k1 ...] rx ry rz\n"
    "  Cx Cy Cz sigma_fx ... sigma_rx sigma_ry sigma_rz sigma_Cx sigma_Cy\n"
    "  sigma_Cz status\n"
    "r is the rotation world to camera (Rodrigues, rad), C the camera's\n"
    "centre in the world frame; the sigmas are 1-sigma (0: held; the\n"
    "rotation's about the world's axes). Then '##' lines: the pooled RMS, the\n"
    "noise, the wand's mean, SD and score (100 SD / mean) from its pixels\n"
    "re-triangulated with the final cameras, and each alignment's error;\n"
    "each says which definition its number is.\n"
    "\n"
    "A rig that cannot be found is said by name (the groups of a camera graph\n"
    "in pieces and what would join them, a camera that sees too few points, a\n"
    "pair whose shared points are in a plane, a wand that never moves in\n"
    "depth, a mirrored convention, a refinement that diverged), and nothing\n"
    "is written. Progress goes to stderr when it is a terminal.\n"
    "\n"
    "Exit status: 0 the rig written, 1 the rig not found (nothing written),\n"
    "2 bad arguments or unreadable input (nothing written).\n";

static void print_help(void)
{
    fputs(help, stdout);
    fputs(help_more, stdout);
}

#define RIG_OPTIONS(X)                                    \
    X(OPT_MODELS, "models", required_argument)            \
    X(OPT_PROFILE, "profile", required_argument)          \
    X(OPT_FOCAL, "focal-px", required_argument)           \
    X(OPT_IMAGERSIZE, "imagersize", required_argument)    \
    X(OPT_LENSMODEL, "lensmodel", required_argument)      \
    X(OPT_PIXELS, "pixels", required_argument)            \
    X(OPT_FREE, "free", required_argument)                \
    X(OPT_WAND_LENGTH, "wand-length", required_argument)  \
    X(OPT_BACKGROUND, "background", required_argument)    \
    X(OPT_WAND_FREE, "wand-free", no_argument)            \
    X(OPT_MIN_LIKELIHOOD, "min-likelihood", required_argument) \
    X(OPT_CORNERS, "corners-cache", required_argument)    \
    X(OPT_SPACING, "object-spacing", required_argument)   \
    X(OPT_WIDTH, "object-width-n", required_argument)     \
    X(OPT_HEIGHT, "object-height-n", required_argument)   \
    X(OPT_TARGET, "target", required_argument)            \
    X(OPT_DETECTIONS, "detections", required_argument)    \
    X(OPT_MRCAL_PIXELS, "mrcal-pixels", no_argument)      \
    X(OPT_POINTS, "points", required_argument)            \
    X(OPT_CALISCOPE, "caliscope", required_argument)      \
    X(OPT_WORLD, "world", required_argument)              \
    X(OPT_AXES, "axes", required_argument)                \
    X(OPT_PLANE, "plane", required_argument)              \
    X(OPT_GRAVITY, "gravity", required_argument)          \
    X(OPT_FPS, "fps", required_argument)                  \
    X(OPT_REFERENCE, "reference", required_argument)      \
    X(OPT_REFTRACKS, "reference-tracks", required_argument) \
    X(OPT_KEEP, "keep-outliers", no_argument)             \
    X(OPT_K_SIGMA, "k-sigma", required_argument)          \
    X(OPT_MAX_ITER, "max-iterations", required_argument)  \
    X(OPT_OUTDIR, "outdir", required_argument)            \
    X(OPT_DLT, "dlt", required_argument)                  \
    X(OPT_RESIDUALS, "residuals", required_argument)      \
    X(OPT_EXPORT, "export", required_argument)            \
    X(OPT_NO_INPUTS, "no-optimization-inputs", no_argument)

#define OPT_ENUM_(value, name, has_arg) value,
#define OPT_ENTRY_(value, name, has_arg) {name, has_arg, NULL, value},
enum { OPT_FIRST_ = 255, RIG_OPTIONS(OPT_ENUM_) };
static const struct option longopts[] = {
    RIG_OPTIONS(OPT_ENTRY_)
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};
#undef OPT_ENUM_
#undef OPT_ENTRY_

/* A path option given once. */
static int path_once(const char *option, const char **slot, const char *text)
{
    if (*slot) {
        cli_error(RIG_SUB, "%s is given twice ('%s', '%s')", option, *slot, text);
        return CLI_USAGE;
    }
    *slot = text;
    return CLI_OK;
}

/* The options whose value is a file. */
static const char **path_slot(int c, rig_options *o, const char **name)
{
    static const struct {
        int c;
        const char *name;
        size_t off;
    } slots[] = {
        {OPT_MODELS, "--models", offsetof(rig_options, models)},
        {OPT_PROFILE, "--profile", offsetof(rig_options, profile)},
        {OPT_BACKGROUND, "--background", offsetof(rig_options, background)},
        {OPT_CORNERS, "--corners-cache", offsetof(rig_options, corners)},
        {OPT_TARGET, "--target", offsetof(rig_options, target)},
        {OPT_DETECTIONS, "--detections", offsetof(rig_options, detections)},
        {OPT_POINTS, "--points", offsetof(rig_options, points)},
        {OPT_CALISCOPE, "--caliscope", offsetof(rig_options, caliscope)},
        {OPT_AXES, "--axes", offsetof(rig_options, axes)},
        {OPT_PLANE, "--plane", offsetof(rig_options, plane)},
        {OPT_GRAVITY, "--gravity", offsetof(rig_options, gravity)},
        {OPT_REFERENCE, "--reference", offsetof(rig_options, reference)},
        {OPT_REFTRACKS, "--reference-tracks", offsetof(rig_options, reference_tracks)},
        {OPT_OUTDIR, "--outdir", offsetof(rig_options, outdir)},
        {OPT_DLT, "--dlt", offsetof(rig_options, dlt)},
        {OPT_RESIDUALS, "--residuals", offsetof(rig_options, residuals)},
    };
    for (size_t i = 0; i < sizeof slots / sizeof slots[0]; i++)
        if (slots[i].c == c) {
            *name = slots[i].name;
            return (const char **)((char *)o + slots[i].off);
        }
    return NULL;
}

/* --focal-px F or F,F,... (one per camera). */
static int focal_list(const char *text, rig_options *o)
{
    o->nfocal = 0;
    for (const char *p = text;;) {
        char one[64];
        const size_t n = strcspn(p, ",");
        snprintf(one, sizeof one, "%.*s", (int)(n < 63 ? n : 63), p);
        if (o->nfocal == DLTCAL_RIG_MAX_CAMERAS) {
            cli_error(RIG_SUB, "--focal-px: more than %d focal lengths", DLTCAL_RIG_MAX_CAMERAS);
            return CLI_USAGE;
        }
        if (cli_positive(RIG_SUB, "--focal-px", one, &o->focal_px[o->nfocal++]))
            return CLI_USAGE;
        if (!p[n])
            return CLI_OK;
        p += n + 1;
    }
}

/* An option with a number or a name. */
static int take_value(int c, rig_options *o)
{
    long k;
    cli_format f;
    switch (c) {
    case OPT_FOCAL: return focal_list(optarg, o);
    case OPT_WAND_LENGTH: return cli_positive(RIG_SUB, "--wand-length", optarg, &o->wand_length);
    case OPT_SPACING: return cli_positive(RIG_SUB, "--object-spacing", optarg, &o->spacing);
    case OPT_FPS: return cli_positive(RIG_SUB, "--fps", optarg, &o->fps);
    case OPT_MIN_LIKELIHOOD:
        o->have_min = 1;
        if (cli_at_least(RIG_SUB, "--min-likelihood", optarg, 0, &o->min_likelihood))
            return CLI_USAGE;
        if (o->min_likelihood <= 1)
            return CLI_OK;
        cli_error(RIG_SUB, "--min-likelihood %s: a likelihood is 0 to 1", optarg);
        return CLI_USAGE;
    case OPT_K_SIGMA:
        if (cli_positive(RIG_SUB, "--k-sigma", optarg, &o->k_sigma))
            return CLI_USAGE;
        if (o->k_sigma >= 1 && o->k_sigma <= 1000)
            return CLI_OK;
        cli_error(RIG_SUB, "--k-sigma %s is outside the sane range 1 to 1000", optarg);
        return CLI_USAGE;
    case OPT_MAX_ITER:
        if (cli_integer(RIG_SUB, "--max-iterations", optarg, 1, 100000, &k))
            return CLI_USAGE;
        o->max_iterations = (int)k;
        return CLI_OK;
    case OPT_WIDTH:
    case OPT_HEIGHT:
        if (cli_integer(RIG_SUB, c == OPT_WIDTH ? "--object-width-n" : "--object-height-n",
                        optarg, 2, 1000, &k))
            return CLI_USAGE;
        *(c == OPT_WIDTH ? &o->width_n : &o->height_n) = (int)k;
        return CLI_OK;
    case OPT_EXPORT:
        if (cli_format_parse(RIG_SUB, optarg, &f) != CLI_OK)
            return CLI_USAGE;
        o->exports[f] = 1;
        return CLI_OK;
    case OPT_FREE:
        if (strchr(optarg, ':') == NULL)
            return path_once("--free LIST", &o->free_all, optarg);
        if (o->nfree_cam == RIG_MAX_FREE) {
            cli_error(RIG_SUB, "more than %d --free I:LIST options", RIG_MAX_FREE);
            return CLI_USAGE;
        }
        o->free_cam[o->nfree_cam++] = optarg;
        return CLI_OK;
    case OPT_WORLD:
        if (strcmp(optarg, "camera0") == 0 || strcmp(optarg, "board") == 0) {
            o->world = optarg[0] == 'b' ? RIG_WORLD_BOARD : RIG_WORLD_CAMERA0;
            return CLI_OK;
        }
        cli_error(RIG_SUB, "--world %s: not camera0 or board", optarg);
        return CLI_USAGE;
    case OPT_PIXELS:
        if (dltcal_pixels_from_name(optarg, &o->pixels) == DLTCAL_OK)
            return CLI_OK;
        cli_error(RIG_SUB, "--pixels %s: not one of opencv, matlab, bottom-left, "
                  "bottom-left-0", optarg);
        return CLI_USAGE;
    case OPT_LENSMODEL:
        if (dltcal_lensmodel_from_name(optarg, &o->lensmodel) == DLTCAL_OK) {
            o->have_lensmodel = 1;
            return CLI_OK;
        }
        cli_error(RIG_SUB, "--lensmodel %s: not one of" CLI_LENSMODELS, optarg);
        return CLI_USAGE;
    }
    return CLI_USAGE;
}

static int take_option(int c, int argc, char **argv, rig_options *o)
{
    const char *name;
    const char **slot = path_slot(c, o, &name);
    if (slot)
        return path_once(name, slot, optarg);
    switch (c) {
    case OPT_WAND_FREE: o->wand_free = 1; return CLI_OK;
    case OPT_MRCAL_PIXELS: o->mrcal_pixels = 1; return CLI_OK;
    case OPT_KEEP: o->keep_outliers = 1; return CLI_OK;
    case OPT_NO_INPUTS: o->no_inputs = 1; return CLI_OK;
    case OPT_IMAGERSIZE:
        o->have_size = 1;
        return cli_imagersize(RIG_SUB, argc, argv, o->size);
    }
    return take_value(c, o);
}

/* Exactly one of the sources of the starting intrinsics. */
static int check_start(const rig_options *o)
{
    if (!!o->models + !!o->profile + (o->nfocal > 0) != 1) {
        cli_error(RIG_SUB, "give the starting intrinsics: one of --models M,M,..., "
                  "--profile FILE, --focal-px F");
        return CLI_USAGE;
    }
    if (o->models && o->have_size) {
        cli_error(RIG_SUB, "--imagersize with --models: the models hold each camera's "
                  "image size");
        return CLI_USAGE;
    }
    return CLI_OK;
}

/* One mode, and the options that go with it. */
static int check_mode(rig_options *o)
{
    const int boards = !!o->corners + !!o->target + !!o->points + !!o->caliscope;
    const int wand = o->wand_length > 0;
    if (wand == (boards > 0) || boards > 1) {
        cli_error(RIG_SUB, "give one mode: --wand-length L WANDTRACKS, or board globs "
                  "with one of --corners-cache, --target, --points, --caliscope");
        return CLI_USAGE;
    }
    if (wand && o->nglobs != 1) {
        if (o->nglobs)
            cli_error(RIG_SUB, "wand mode takes one operand, the WANDTRACKS file (%zu "
                      "given)", o->nglobs);
        else
            cli_error(RIG_SUB, "--wand-length needs the WANDTRACKS file (the wand's two "
                      "ends, frame by frame)");
        return CLI_USAGE;
    }
    if (wand) {
        o->wand = o->globs[0];
        o->nglobs = 0;
    }
    if (boards && !o->caliscope && o->nglobs < 1) {
        cli_error(RIG_SUB, "board mode needs one image glob per camera ('frame*-cam0.png' "
                  "'frame*-cam1.png' ...)");
        return CLI_USAGE;
    }
    if (o->corners && (!(o->spacing > 0) || !o->width_n)) {
        cli_error(RIG_SUB, "--corners-cache needs --object-spacing and --object-width-n "
                  "(and --object-height-n if the board is not square), as "
                  "mrcal-calibrate-cameras does");
        return CLI_USAGE;
    }
    if (o->corners && !o->height_n)
        o->height_n = o->width_n;
    if ((o->detections || o->mrcal_pixels) && !o->target) {
        cli_error(RIG_SUB, "--detections and --mrcal-pixels go with --target LAYOUT");
        return CLI_USAGE;
    }
    const char *tracks[] = {o->wand,    o->background, o->axes,
                            o->plane,   o->gravity,    o->reference_tracks};
    int dlc = 0;
    for (size_t i = 0; i < sizeof tracks / sizeof tracks[0]; i++)
        dlc |= tracks[i] && strchr(tracks[i], ',') != NULL;
    if (o->have_min && !dlc) {
        cli_error(RIG_SUB, "--min-likelihood is for DeepLabCut's CSV, a file per camera "
                  "(TRACKS as A.csv,B.csv,...)");
        return CLI_USAGE;
    }
    if (!wand && (o->background || o->wand_free)) {
        cli_error(RIG_SUB, "--background and --wand-free go with --wand-length (wand mode)");
        return CLI_USAGE;
    }
    if (wand && o->world != RIG_WORLD_CAMERA0) {
        cli_error(RIG_SUB, "--world board: a wand rig's frame is camera 0's, or --axes, "
                  "--plane, --gravity, --reference");
        return CLI_USAGE;
    }
    return CLI_OK;
}

/* The frame's options. */
static int check_frame(const rig_options *o)
{
    const int n = !!o->axes + !!o->plane + !!o->gravity + !!o->reference;
    if (n && o->wand_length <= 0) {
        cli_error(RIG_SUB, "--axes, --plane, --gravity and --reference set a wand rig's "
                  "frame; a board rig's is --world camera0|board");
        return CLI_USAGE;
    }
    if (n > 1) {
        cli_error(RIG_SUB, "give one of --axes, --plane, --gravity, --reference");
        return CLI_USAGE;
    }
    if (!!o->gravity != (o->fps > 0)) {
        cli_error(RIG_SUB, "--gravity TRACKS and --fps F go together (the track's frames "
                  "are times at F frames per second)");
        return CLI_USAGE;
    }
    if (!!o->reference != !!o->reference_tracks) {
        cli_error(RIG_SUB, "--reference XYZ (the surveyed points, '# point X Y Z') and "
                  "--reference-tracks TRACKS (their pixels) go together");
        return CLI_USAGE;
    }
    return CLI_OK;
}

int rig_parse_args(int argc, char **argv, rig_options *o)
{
    memset(o, 0, sizeof *o);
    o->k_sigma = 5;
    o->max_iterations = RIG_MAX_ITERATIONS;
    o->globs = calloc((size_t)argc, sizeof *o->globs);
    if (!o->globs) {
        cli_error(RIG_SUB, "out of memory");
        return CLI_USAGE;
    }
    optind = 0;
    int c;
    while ((c = cli_getopt(RIG_SUB, argc, argv, "-:h", longopts)) != -1) {
        if (c == 'h') {
            print_help();
            return -1;
        }
        if (c == 1)
            o->globs[o->nglobs++] = optarg;
        else if (c == '?' || take_option(c, argc, argv, o) != CLI_OK)
            return CLI_USAGE;
    }
    if (check_start(o) || check_mode(o) || check_frame(o))
        return CLI_USAGE;
    if (!o->outdir)
        o->outdir = ".";
    return CLI_OK;
}
