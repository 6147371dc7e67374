/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* calibrate_args.c: the command line of dltcal calibrate. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "cmd_calibrate.h"

/* A printf format: %s is the parameter names (cli_param_names). */
static const char help[] =
    "usage: dltcal calibrate (--target LAYOUT DETECTIONS | --points POINTS |\n"
    "                         --corners-cache CORNERS --object-spacing S\n"
    "                         --object-width-n W [--object-height-n H])\n"
    "                        [--imagersize W H] [-o MODEL | --outdir DIR]\n"
    "                        [--lensmodel NAME] [--fix LIST] [--skew]\n"
    "                        [--shared-intrinsics] [--keep-outliers]\n"
    "                        [--ransac-px PX] [--k-sigma K] [--seed N]\n"
    "                        [--outliers FILE] [--no-refine] [--mrcal-pixels]\n"
    "                        [--dlt FILE [--pixels CONV]] [--residuals FILE [--loo]]\n"
    "                        [--no-optimization-inputs] [--jobs N]\n"
    "\n"
    "Calibrate cameras from 3D-2D correspondences of a 3D target, or of a flat\n"
    "board seen in several images:\n"
    "--points POINTS, a vnlog '# image X Y Z u v' (the image column may be\n"
    "absent: one image), or --target LAYOUT DETECTIONS, a tag layout\n"
    "'# tag_id corner X Y Z' and the detections that 'dltcal detect' or\n"
    "'apriltag --vnlog' print, or --corners-cache CORNERS, mrcal's chessboard\n"
    "corners ('# filename x y level', what mrgingham writes) of a W x H board\n"
    "of spacing S (the flags of mrcal-calibrate-cameras; H defaults to W).\n"
    "\n"
    "By default each image is its own camera (the classic DLT use: every\n"
    "camera of a rig sees the target once). --shared-intrinsics pools the\n"
    "images as views of one camera: one set of intrinsics, a pose per image.\n"
    "A flat board (every point on z = 0) seen in 2 or more images is\n"
    "calibrated by the planar method (Zhang's), the images pooled; the\n"
    "summary's method column says which ran (dlt or planar).\n"
    "Each image's normalized DLT gives the start; Levenberg-Marquardt then\n"
    "refines the poses and the intrinsics of --lensmodel NAME, one of mrcal's\n"
    " " CLI_LENSMODELS "\n"
    "(the first is the default). The skew is held at 0 unless --skew;\n"
    "--fix LIST holds the named parameters, comma-separated from\n"
    "  %s\n"
    "(those of the lens model), at their start: 0 for the distortion; for\n"
    "fx fy cx cy the pinhole refined on RANSAC's inliers, or the DLT with\n"
    "--keep-outliers. --no-refine keeps each image's DLT as it is (pinhole,\n"
    "skew included). mrcal's models have no skew: -o and --outdir are\n"
    "refused with --skew or --no-refine (--dlt FILE holds the skew).\n"
    "\n";

/* The rest of the help. */
static const char help_more[] =
    "Outliers are rejected unless --keep-outliers: RANSAC over 6-point DLTs\n"
    "(inliers within --ransac-px PX of the pinhole, default 8, from 0.001 to\n"
    "100000; seeded by --seed N, default 0), then the points beyond\n"
    "--k-sigma K (default 5, from 1 to 1000) times the pixel noise of the\n"
    "lens model are cut, repeatedly. An image whose DLT puts most points\n"
    "behind the camera is mirrored, and one where fewer than half the points\n"
    "agree is too-many-outliers, before and whatever RANSAC finds. Rejected\n"
    "points are listed in the summary and, with --outliers FILE, as a vnlog\n"
    "'# image tag_id corner line u v error_px'.\n"
    "\n"
    "Models are mrcal .cameramodel files with the chosen lens model: -o MODEL\n"
    "when there is one image, or --outdir DIR for one model per image, named\n"
    "after the image. The image size comes from the image file when it\n"
    "exists, else --imagersize W H. With --corners-cache (mrcal's setting: the\n"
    "camera is the reference frame) -o MODEL writes the camera's model with\n"
    "identity extrinsics, and --outdir DIR writes it as DIR/camera.cameramodel\n"
    "beside a model per image posed in the board's frame: a start for mrcal\n"
    "(see dltcal-calibrate(1) for the recipes). The camera's model also holds\n"
    "mrcal's optimization_inputs (the observations, poses and settings), so\n"
    "that mrcal-show-residuals and mrcal-show-projection-uncertainty run on\n"
    "it, unless --no-optimization-inputs.\n"
    "\n"
    "Standard output gets a vnlog summary, one row per image:\n"
    "  image n outliers fx fy skew cx cy [k1 k2 p1 p2 k3 k4 k5 k6] rms_px\n"
    "  max_px sigma_fx sigma_fy sigma_skew sigma_cx sigma_cy [sigma_k1 ...]\n"
    "  sigma_rx sigma_ry sigma_rz sigma_tx sigma_ty sigma_tz rejected method\n"
    "  status\n"
    "with the distortion columns of the lens model only. The sigmas are the\n"
    "1-sigma of each parameter (0: held); r is the rotation about the camera\n"
    "axes (rad), t the translation (world unit). rejected lists the outliers\n"
    "(tagID.CORNER, e.g. tag17.2, for detections; lineN for a points file)\n"
    "or '-'. status\n"
    "is 'ok' or why the image failed (too-few-points, coplanar, degenerate,\n"
    "mirrored, ...); the reasons in full go to stderr, and the other images\n"
    "still get their models.\n"
    "\n"
    "--residuals FILE writes every point's residual, a vnlog '# image point u v\n"
    "du dv error_px weight outlier' (point: tagID.CORNER or lineN; du, dv the\n"
    "model's pixel minus the observed one; outlier 1 for a rejected point),\n"
    "which 'dltcal plot residuals FILE' draws. --loo adds loo_dlt_px, each\n"
    "point's distance from the DLT of the image's other points (DLTcal's error\n"
    "analysis: a mis-clicked point stands out).\n"
    "\n"
    "--dlt FILE writes the 11 DLT coefficients of every calibrated image (the\n"
    "skew included), one column per image in the summary's order, as DLTdv,\n"
    "DLTcal, easyWand and Argus read them, in the pixel convention --pixels\n"
    "CONV (opencv, matlab, bottom-left or bottom-left-0; see\n"
    "dltcal-triangulate(1)); LENSMODEL_PINHOLE only (the coefficients cannot\n"
    "hold a distortion).\n"
    "\n"
    "--jobs N calibrates N images at once (default: the number of processors,\n"
    "here %d) when each image is its own camera; the output is the same for\n"
    "every N. --shared-intrinsics and the planar method are one joint\n"
    "calibration and run on one thread.\n"
    "\n"
    "Detections are in AprilTag's pixel convention unless --mrcal-pixels says\n"
    "they already are in mrcal's; they are converted once, when read.\n"
    "\n"    "The DETECTIONS file of --target ('-': standard input) is an operand:\n"
    "options and operands may come in any order. --opt=value and --opt value\n"
    "both work, and so do unambiguous abbreviations of options;\n"
    "--imagersize=WxH is --imagersize W H.\n"
    "\n"
    "Exit status: 0 all images calibrated, 1 some failed, 2 bad arguments or\n"
    "unreadable input (nothing written).\n";

static void print_help(void)
{
    char params[256];
    cli_param_names(DLTCAL_LENS_OPENCV8, params, sizeof params);
    printf(help, params);
    printf(help_more, cli_jobs_default());
}

/* --fix LIST: comma-separated parameter names of the lens model. */
static int parse_fix(const char *list, dltcal_lensmodel model, unsigned *fixed)
{
    const int np = dltcal_lensmodel_nparams(model);
    char name[32];
    const char *p = list;
    while (*p) {
        size_t n = strcspn(p, ",");
        if (n == 0 || n >= sizeof name) {
            cli_error("calibrate", "--fix: bad list '%s'", list);
            return CLI_USAGE;
        }
        memcpy(name, p, n);
        name[n] = 0;
        int k = dltcal_param_from_name(name);
        if (k < 0 || (k >= np && k != DLTCAL_PARAM_SKEW)) {
            char params[256];
            cli_param_names(model, params, sizeof params);
            cli_error("calibrate", "--fix: '%s' is not a parameter of %s (%s)", name,
                      dltcal_lensmodel_name(model), params);
            return CLI_USAGE;
        }
        *fixed |= 1u << k;
        p += n;
        if (*p == ',')
            p++;
    }
    return 0;
}

/* The long options: X(value, name, has_arg), once for the enum and the
 * table. */
#define CALIBRATE_OPTIONS(X) \
    X(OPT_POINTS, "points", required_argument)          \
    X(OPT_TARGET, "target", required_argument)          \
    X(OPT_OUTDIR, "outdir", required_argument)          \
    X(OPT_CORNERS, "corners-cache", required_argument)  \
    X(OPT_SPACING, "object-spacing", required_argument) \
    X(OPT_WIDTH, "object-width-n", required_argument)   \
    X(OPT_HEIGHT, "object-height-n", required_argument) \
    X(OPT_OUTLIERS, "outliers", required_argument)      \
    X(OPT_IMAGERSIZE, "imagersize", required_argument)  \
    X(OPT_LENSMODEL, "lensmodel", required_argument)    \
    X(OPT_FIX, "fix", required_argument)                \
    X(OPT_RANSAC_PX, "ransac-px", required_argument)    \
    X(OPT_K_SIGMA, "k-sigma", required_argument)        \
    X(OPT_SEED, "seed", required_argument)              \
    X(OPT_SKEW, "skew", no_argument)                    \
    X(OPT_SHARED, "shared-intrinsics", no_argument)     \
    X(OPT_KEEP_OUTLIERS, "keep-outliers", no_argument)  \
    X(OPT_NO_REFINE, "no-refine", no_argument)          \
    X(OPT_MRCAL_PIXELS, "mrcal-pixels", no_argument)    \
    X(OPT_DLT, "dlt", required_argument)                \
    X(OPT_RESIDUALS, "residuals", required_argument)    \
    X(OPT_LOO, "loo", no_argument)                      \
    X(OPT_NO_INPUTS, "no-optimization-inputs", no_argument) \
    X(OPT_PIXELS, "pixels", required_argument)          \
    X(OPT_JOBS, "jobs", required_argument)

#define OPT_ENUM_(value, name, has_arg) value,
#define OPT_ENTRY_(value, name, has_arg) {name, has_arg, NULL, value},
enum { OPT_FIRST_ = 255, CALIBRATE_OPTIONS(OPT_ENUM_) };
static const struct option longopts[] = {
    CALIBRATE_OPTIONS(OPT_ENTRY_)
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};
#undef OPT_ENUM_
#undef OPT_ENTRY_

/* An option with a value (the value in optarg). Returns 0 or CLI_USAGE. */
/* The sane ranges of the thresholds: below them no real pixel noise
 * passes the cut and every point is "rejected"; above them nothing is. */
#define RANSAC_PX_MIN 1e-3
#define RANSAC_PX_MAX 1e5
#define K_SIGMA_MIN 1.0
#define K_SIGMA_MAX 1e3

static int in_range(const char *option, const char *text, double lo, double hi,
                    double *x)
{
    if (cli_positive("calibrate", option, text, x))
        return CLI_USAGE;
    if (!(*x >= lo && *x <= hi)) {
        cli_error("calibrate", "%s %s is outside the sane range %g to %g", option, text,
                  lo, hi);
        return CLI_USAGE;
    }
    return 0;
}

static int take_value(int c, options *o, const char **fix)
{
    long k;
    switch (c) {
    case OPT_POINTS: o->points = optarg; return 0;
    case OPT_TARGET: o->target = optarg; return 0;
    case 'o': o->model = optarg; return 0;
    case OPT_OUTDIR: o->outdir = optarg; return 0;
    case OPT_CORNERS: o->corners = optarg; return 0;
    case OPT_OUTLIERS: o->outliers = optarg; return 0;
    case OPT_DLT: o->dlt = optarg; return 0;
    case OPT_RESIDUALS: o->residuals = optarg; return 0;
    case OPT_PIXELS:
        if (dltcal_pixels_from_name(optarg, &o->pixels) == DLTCAL_OK)
            return 0;
        cli_error("calibrate", "--pixels %s: not one of opencv, matlab, bottom-left, "
                  "bottom-left-0", optarg);
        return CLI_USAGE;
    case OPT_FIX: *fix = optarg; return 0;
    case OPT_SPACING: return cli_positive("calibrate", "--object-spacing", optarg, &o->spacing);
    case OPT_RANSAC_PX:
        return in_range("--ransac-px", optarg, RANSAC_PX_MIN, RANSAC_PX_MAX, &o->ransac_px);
    case OPT_K_SIGMA:
        return in_range("--k-sigma", optarg, K_SIGMA_MIN, K_SIGMA_MAX, &o->k_sigma);
    case OPT_SEED: return cli_count("calibrate", "--seed", optarg, &o->seed);
    case OPT_JOBS: return cli_jobs_option("calibrate", optarg, &o->jobs);
    case OPT_WIDTH:
    case OPT_HEIGHT:
        if (cli_integer("calibrate", c == OPT_WIDTH ? "--object-width-n" : "--object-height-n",
                        optarg, 2, 1000, &k))
            return CLI_USAGE;
        *(c == OPT_WIDTH ? &o->width_n : &o->height_n) = (int)k;
        return 0;
    case OPT_LENSMODEL:
        if (dltcal_lensmodel_from_name(optarg, &o->lensmodel) != DLTCAL_OK) {
            cli_error("calibrate", "--lensmodel %s: not one of" CLI_LENSMODELS, optarg);
            return CLI_USAGE;
        }
        return 0;
    }
    return CLI_USAGE;
}

/* A flag. Returns 0, or CLI_USAGE for a value that is not a flag. */
static int take_flag(int c, options *o)
{
    int *flag = c == OPT_SKEW            ? &o->skew
                : c == OPT_SHARED        ? &o->shared
                : c == OPT_KEEP_OUTLIERS ? &o->keep_outliers
                : c == OPT_NO_REFINE     ? &o->no_refine
                : c == OPT_MRCAL_PIXELS  ? &o->mrcal_pixels
                : c == OPT_LOO           ? &o->loo
                : c == OPT_NO_INPUTS     ? &o->no_inputs
                                         : NULL;
    if (!flag)
        return CLI_USAGE;
    *flag = 1;
    return 0;
}

/* The options that go together, and those that do not. */
static int check_args(options *o, const char *fix)
{
    if (!!o->points + !!o->target + !!o->corners != 1) {
        cli_error("calibrate", "give one of --points POINTS, --target LAYOUT DETECTIONS, "
                  "--corners-cache CORNERS");
        return CLI_USAGE;
    }
    if (o->target && !o->detections) {
        cli_error("calibrate", "--target LAYOUT needs a DETECTIONS file ('-': standard input)");
        return CLI_USAGE;
    }
    if (!o->target && o->detections) {
        cli_error("calibrate", "'%s': only --target LAYOUT takes a DETECTIONS file",
                  o->detections);
        return CLI_USAGE;
    }
    if (o->corners && (!(o->spacing > 0) || !o->width_n)) {
        cli_error("calibrate", "--corners-cache needs --object-spacing and --object-width-n "
                  "(and --object-height-n if the board is not square), as "
                  "mrcal-calibrate-cameras does");
        return CLI_USAGE;
    }
    if (o->corners && !o->height_n)
        o->height_n = o->width_n;
    if (o->model && o->outdir) {
        cli_error("calibrate", "give -o MODEL or --outdir DIR, not both");
        return CLI_USAGE;
    }
    if (o->loo && !o->residuals) {
        cli_error("calibrate", "--loo adds a column to --residuals FILE: give it too");
        return CLI_USAGE;
    }
    if (o->mrcal_pixels && !o->target) {
        cli_error("calibrate", "--mrcal-pixels says which convention AprilTag detections "
                  "are in; it goes with --target (points and corners files are in "
                  "mrcal's pixels already)");
        return CLI_USAGE;
    }
    if (o->no_refine && (o->lensmodel != DLTCAL_LENS_PINHOLE || o->shared || fix)) {
        cli_error("calibrate", "--no-refine keeps each image's pinhole DLT: it takes no "
                  "--lensmodel, --fix or --shared-intrinsics");
        return CLI_USAGE;
    }
    if ((o->model || o->outdir) && (o->no_refine || o->skew)) {
        cli_error("calibrate", "%s with %s: the camera has a skew, which mrcal's "
                  ".cameramodel files cannot hold (the model would not be the camera of "
                  "the summary); a 3x4 P holds it (dltcal decompose), and so do the 11 "
                  "DLT coefficients of --dlt FILE; or drop %s",
                  o->model ? "-o" : "--outdir", o->no_refine ? "--no-refine" : "--skew",
                  o->no_refine ? "--no-refine" : "--skew");
        return CLI_USAGE;
    }
    if (fix && parse_fix(fix, o->lensmodel, &o->fixed))
        return CLI_USAGE;
    return 0;
}

int calibrate_parse_args(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    const char *fix = NULL;
    o->ransac_px = 8;
    o->k_sigma = 5;
    o->jobs = cli_jobs_default();
    optind = 0;
    int c;
    while ((c = cli_getopt("calibrate", argc, argv, "-:ho:", longopts)) != -1) {
        int st = 0;
        if (c == 'h') {
            print_help();
            return -1;
        } else if (c == '?') {
            return CLI_USAGE;
        } else if (c == 1) {
            st = cli_operand("calibrate", "DETECTIONS file", &o->detections, optarg);
        } else if (c == OPT_IMAGERSIZE) {
            st = cli_imagersize("calibrate", argc, argv, o->size);
            o->have_size = st == 0;
        } else if (take_flag(c, o) != 0) {
            st = take_value(c, o, &fix);
        }
        if (st)
            return CLI_USAGE;
    }
    return check_args(o, fix);
}
