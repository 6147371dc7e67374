/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_detect.c: dltcal detect: AprilTags in images, printed as apriltag
 * --vnlog prints them. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char help_head[] =
    "usage: dltcal detect [--family F] [--decimate X] [--threads N] [--blur S]\n"
    "                     [--max-hamming M] [--no-refine-edges] [--apriltag-jpeg]\n"
    "                     IMAGE...\n"
    "\n"
    "Find AprilTags in PNG, JPEG or PGM images with libapriltag and print them\n"
    "exactly as 'apriltag --vnlog' does, so that the two are interchangeable:\n"
    "  # path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt ylt\n"
    "one summary row per image, then one row per tag; the corners are the\n"
    "tag's own bottom-left, bottom-right, top-right and top-left, in AprilTag's\n"
    "pixel convention (what 'dltcal points' and 'dltcal calibrate' expect).\n"
    "\n"
    "  --family F          ";
/* Here the families, from the library's list (print_help). */
static const char help_tail[] =
    "  --decimate X        detect quads on an image decimated by X (default 1)\n"
    "  --threads N         worker threads (default 1)\n"
    "  --blur S            Gaussian blur sigma before quads (negative sharpens)\n"
    "  --max-hamming M     bits corrected at most (default 1)\n"
    "  --no-refine-edges   skip AprilTag's edge refinement\n"
    "  --apriltag-jpeg     decode JPEG with AprilTag's own baseline decoder\n"
    "                      instead of mrcal's image loader (the upstream tests')\n"
    "\n"
    "Options and images may come in any order ('--' ends the options);\n"
    "--opt=value and unambiguous abbreviations of options work.\n"
    "\n"
    "Progress goes to stderr when it is a terminal. Exit status: 0, or 1 if an\n"
    "image could not be read (named on stderr; the others are still done), 2\n"
    "for bad arguments.\n";

/* The help, with the tag families of the library's list, wrapped so that
 * each line (with its comma) fits in 78 columns. */
static void print_help(void)
{
    const int indent = 22;
    int col = indent;
    fputs(help_head, stdout);
    for (size_t i = 0; dltcal_tag_family_name(i); i++) {
        const char *name = dltcal_tag_family_name(i);
        const char *note = i == 0 ? " (default)" : "";
        const int len = (int)(strlen(name) + strlen(note));
        if (i > 0 && col + 2 + len + 1 > 78) {
            printf(",\n%*s", indent, "");
            col = indent;
        } else if (i > 0) {
            fputs(", ", stdout);
            col += 2;
        }
        col += printf("%s%s", name, note);
    }
    fputs("\n", stdout);
    fputs(help_tail, stdout);
}

/* The long options: X(value, name, has_arg), once for the enum and the
 * table. */
#define DETECT_OPTIONS(X) \
    X(OPT_FAMILY, "family", required_argument)             \
    X(OPT_DECIMATE, "decimate", required_argument)         \
    X(OPT_THREADS, "threads", required_argument)           \
    X(OPT_BLUR, "blur", required_argument)                 \
    X(OPT_MAX_HAMMING, "max-hamming", required_argument)   \
    X(OPT_NO_REFINE_EDGES, "no-refine-edges", no_argument) \
    X(OPT_APRILTAG_JPEG, "apriltag-jpeg", no_argument)

#define OPT_ENUM_(value, name, has_arg) value,
#define OPT_ENTRY_(value, name, has_arg) {name, has_arg, NULL, value},
enum { OPT_FIRST_ = 255, DETECT_OPTIONS(OPT_ENUM_) };
static const struct option longopts[] = {
    DETECT_OPTIONS(OPT_ENTRY_)
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};
#undef OPT_ENUM_
#undef OPT_ENTRY_

/* One option c (its value in optarg). Returns 0 or CLI_USAGE. */
static int take_option(int c, dltcal_detect_options *opt)
{
    long k;
    switch (c) {
    case OPT_FAMILY: opt->family = optarg; return 0;
    case OPT_NO_REFINE_EDGES: opt->no_refine_edges = 1; return 0;
    case OPT_APRILTAG_JPEG: opt->apriltag_jpeg = 1; return 0;
    case OPT_DECIMATE: return cli_at_least("detect", "--decimate", optarg, 1, &opt->decimate);
    case OPT_BLUR: return cli_at_least("detect", "--blur", optarg, -1e9, &opt->blur);
    case OPT_THREADS:
    case OPT_MAX_HAMMING:
        if (cli_integer("detect", c == OPT_THREADS ? "--threads" : "--max-hamming", optarg,
                        c == OPT_THREADS, 1000000, &k))
            return CLI_USAGE;
        *(c == OPT_THREADS ? &opt->threads : &opt->max_hamming) = (int)k;
        return 0;
    }
    return CLI_USAGE;
}

/* The options into opt, the images into images[*n] (argv's, in order).
 * Returns 0, CLI_USAGE (printed) or -1 (the help printed). */
static int parse_args(int argc, char **argv, dltcal_detect_options *opt, char **images,
                      int *n)
{
    memset(opt, 0, sizeof *opt);
    *n = 0;
    optind = 0;
    int c;
    while ((c = cli_getopt("detect", argc, argv, "-:h", longopts)) != -1) {
        if (c == 'h') {
            print_help();
            return -1;
        } else if (c == 1) {
            images[(*n)++] = optarg;
        } else if (c == '?' || take_option(c, opt)) {
            return CLI_USAGE;
        }
    }
    if (*n == 0) {
        cli_error("detect", "no images (see --help)");
        return CLI_USAGE;
    }
    return 0;
}

/* Detect the tags of images[n] and print them. Returns the exit status. */
static int detect(dltcal_detector *det, char **images, int n)
{
    dltcal_error err = {0};
    const double s = DLTCAL_APRILTAG_OFFSET; /* printed in AprilTag's convention */
    int status = CLI_OK;
    printf("# path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt ylt\n");
    for (int i = 0; i < n; i++) {
        cli_progress("detect", (size_t)i, (size_t)n, "images");
        if (!cli_field_ok(images[i])) { /* the path column must open it again */
            cli_error("detect", "%s: a vnlog field cannot hold this path (a blank, a "
                      "control, a leading '#', or a lone '-'); rename the file", images[i]);
            status = CLI_PARTIAL;
            continue;
        }
        dltcal_tag_image img;
        int st = dltcal_detector_detect(det, images[i], &img, &err);
        if (st != DLTCAL_OK) {
            cli_fail("detect", &err);
            status = CLI_PARTIAL;
            if (st == DLTCAL_ENOMEM)
                break;
            continue;
        }
        printf("%s %zu - - - - - - - - - - - - -\n", img.path, img.ntags);
        for (size_t k = 0; k < img.ntags; k++) {
            const dltcal_tag *t = &img.tags[k];
            printf("%s - %d %f %d %f %f", img.path, t->hamming, t->margin, t->id,
                   t->centre.u + s, t->centre.v + s);
            for (int c = 0; c < 4; c++)
                printf(" %f %f", t->p[c].u + s, t->p[c].v + s);
            putchar('\n');
        }
        dltcal_tag_image_free(&img);
    }
    cli_progress_end();
    return status;
}

int cmd_detect(int argc, char **argv)
{
    dltcal_detect_options opt;
    char **images = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *images);
    int n = 0;
    if (!images) {
        cli_error("detect", "out of memory");
        return CLI_USAGE;
    }
    int status = parse_args(argc, argv, &opt, images, &n);
    cli_files fs = {0}; /* images are only read: the check is for the rule's sake */
    for (int i = 0; status == 0 && i < n; i++)
        cli_files_add(&fs, images[i], "IMAGE", 0);
    if (status == 0)
        status = cli_files_check("detect", &fs);
    cli_files_free(&fs);
    dltcal_error err = {0};
    dltcal_detector *det = NULL;
    if (status == 0 && dltcal_detector_create(&opt, &det, &err) != DLTCAL_OK)
        status = cli_fail("detect", &err);
    if (status == 0) {
        status = detect(det, images, n);
        dltcal_detector_free(det);
        if (fflush(stdout) != 0) {
            cli_error("detect", "cannot write the output");
            status = CLI_USAGE;
        }
    }
    free(images);
    return status < 0 ? CLI_OK : status;
}
