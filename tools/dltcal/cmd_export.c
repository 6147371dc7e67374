/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_export.c: dltcal export --format FORMAT MODEL... [-o FILE]: camera
 * models into other programs' files. */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "cmd_formats.h"

static const char help[] =
    "usage: dltcal export --format FORMAT MODEL... [-o FILE] [--rms RMS]\n"
    "\n"
    "Write the cameras of the .cameramodel files MODEL... into another program's\n"
    "file (FILE, or standard output without -o), whole or not at all, every\n"
    "number with 17 significant digits (a double's exact round trip), but\n"
    "COLMAP's cx and cy: its pixel origin is the corner of the top-left pixel,\n"
    "so they are ours + 0.5, added in long double and written with 21 digits,\n"
    "so that import subtracts 0.5 back to the same double. FORMAT is one of:\n"
    CLI_FORMAT_HELP
    "colmap needs -o (cameras.txt; images.txt is written beside it). What a\n"
    "format cannot hold exactly (a lens model it lacks) is refused by name.\n"
    "--rms RMS: OpenCV's avg_reprojection_error. Camera names are the models'\n"
    "file names without .cameramodel. See dltcal-formats(5).\n";

static const struct option longopts[] = {
    {"format", required_argument, NULL, 'f'},
    {"output", required_argument, NULL, 'o'},
    {"rms", required_argument, NULL, 'r'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};

#define CLI_FORMAT_NAME_(value, name, what) name,
static const char *const format_names[] = {CLI_FORMAT_LIST(CLI_FORMAT_NAME_)};
#undef CLI_FORMAT_NAME_

const char *cli_format_name(cli_format f)
{
    return format_names[f];
}

int cli_format_parse(const char *sub, const char *text, cli_format *f)
{
    for (int i = 0; i < CLI_NFORMATS; i++)
        if (strcmp(text, format_names[i]) == 0) {
            *f = (cli_format)i;
            return CLI_OK;
        }
    cli_error(sub, "--format '%s': not one of opencv, opencv-xml, ros, colmap, kalibr, "
                   "anipose", text);
    return CLI_USAGE;
}

typedef struct {
    int format_given;
    cli_format format;
    const char *out;
    double rms;
    char **models;
    int nmodels;
} export_args;

/* The command line. Returns 0, CLI_USAGE (printed) or -1 (help printed). */
static int parse_args(int argc, char **argv, export_args *a)
{
    int c;
    a->rms = NAN;
    a->out = "-";
    a->models = calloc((size_t)argc, sizeof *a->models);
    if (!a->models)
        return CLI_USAGE;
    optind = 0;
    while ((c = cli_getopt("export", argc, argv, "-:f:o:h", longopts)) != -1) {
        int st = CLI_OK;
        if (c == 'h') {
            fputs(help, stdout);
            return -1;
        } else if (c == 'f') {
            st = cli_format_parse("export", optarg, &a->format);
            a->format_given = 1;
        } else if (c == 'o') {
            a->out = optarg;
        } else if (c == 'r') {
            st = cli_at_least("export", "--rms", optarg, 0, &a->rms);
        } else if (c == 1) {
            a->models[a->nmodels++] = optarg;
        } else {
            st = CLI_USAGE;
        }
        if (st != CLI_OK)
            return st;
    }
    if (!a->format_given || a->nmodels == 0) {
        cli_error("export", "give --format FORMAT and at least one MODEL (see --help)");
        return CLI_USAGE;
    }
    return 0;
}

/* The camera of the model file path, named by its file name. */
static int read_camera(const char *path, dltcal_xcamera *c)
{
    dltcal_model m;
    dltcal_error err = {0};
    char name[64];
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    size_t len = strlen(base);
    if (len > 12 && strcmp(base + len - 12, ".cameramodel") == 0)
        len -= 12;
    snprintf(name, sizeof name, "%.*s", (int)(len < 63 ? len : 63), base);
    if (dltcal_model_read(path, &m, &err) != DLTCAL_OK)
        return cli_fail("export", &err);
    int st = dltcal_xcamera_from_model(&m, name, c, &err);
    dltcal_model_free(&m);
    return st == DLTCAL_OK ? CLI_OK : cli_fail("export", &err);
}

/* images.txt beside cameras (malloc'ed), or NULL (the error printed). */
static char *images_beside(const char *cameras)
{
    if (strcmp(cameras, "-") == 0) {
        cli_error("export", "colmap writes two files: give -o .../cameras.txt");
        return NULL;
    }
    const char *slash = strrchr(cameras, '/');
    size_t dir = slash ? (size_t)(slash - cameras) + 1 : 0;
    if (strcmp(cameras + dir, "images.txt") == 0) {
        cli_error("export", "colmap: -o %s would be overwritten by images.txt", cameras);
        return NULL;
    }
    char *p = malloc(dir + sizeof "images.txt");
    if (p) {
        memcpy(p, cameras, dir);
        strcpy(p + dir, "images.txt");
    }
    return p;
}

/* Whether the folder of path exists (it is not made: a folder that is not
 * there is more often a mistyped path than one to make). */
static int folder_exists(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash || slash == path || strcmp(path, "-") == 0)
        return 1;
    char dir[4096];
    struct stat s;
    snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    if (stat(dir, &s) == 0 && S_ISDIR(s.st_mode))
        return 1;
    cli_error("export", "-o %s: there is no folder %s (make it first: mkdir -p %s)", path, dir,
              dir);
    return 0;
}

/* The cameras c[n] into a's file. */
static int write_format(const export_args *a, const dltcal_xcamera *c, size_t n)
{
    dltcal_error err = {0};
    int st = DLTCAL_OK;
    char *images = NULL;
    if (!folder_exists(a->out))
        return CLI_USAGE;
    if (n != 1 && (a->format == CLI_FMT_OPENCV || a->format == CLI_FMT_OPENCV_XML ||
                   a->format == CLI_FMT_ROS)) {
        cli_error("export", "%s holds one camera; %zu given", cli_format_name(a->format), n);
        return CLI_USAGE;
    }
    switch (a->format) {
    case CLI_FMT_OPENCV:
    case CLI_FMT_OPENCV_XML:
        st = dltcal_opencv_write(a->out, c, a->rms, a->format == CLI_FMT_OPENCV_XML, &err);
        break;
    case CLI_FMT_ROS: st = dltcal_ros_write(a->out, c, &err); break;
    case CLI_FMT_COLMAP:
        if (!(images = images_beside(a->out)))
            return CLI_USAGE;
        st = dltcal_colmap_write(a->out, images, n, c, &err);
        free(images);
        break;
    case CLI_FMT_KALIBR: st = dltcal_kalibr_write(a->out, n, c, &err); break;
    case CLI_FMT_ANIPOSE: st = dltcal_anipose_write(a->out, n, c, &err); break;
    default: st = DLTCAL_EINVAL;
    }
    return st == DLTCAL_OK ? CLI_OK : cli_fail("export", &err);
}

int cmd_export(int argc, char **argv)
{
    export_args a = {0};
    int st = parse_args(argc, argv, &a);
    if (st != 0) {
        free(a.models);
        return st < 0 ? CLI_OK : st;
    }
    if (!isnan(a.rms) && a.format != CLI_FMT_OPENCV && a.format != CLI_FMT_OPENCV_XML) {
        cli_error("export", "--rms: only the opencv formats hold an RMS");
        free(a.models);
        return CLI_USAGE;
    }
    /* issue 22, item 7: -o naming a MODEL destroyed it */
    cli_files fs = {0};
    char *images = a.format == CLI_FMT_COLMAP && strcmp(a.out, "-") ? images_beside(a.out) : NULL;
    if (a.format == CLI_FMT_COLMAP && strcmp(a.out, "-") && !images) {
        free(a.models); /* (said by images_beside) */
        return CLI_USAGE;
    }
    for (int i = 0; i < a.nmodels; i++)
        cli_files_add(&fs, a.models[i], "MODEL", 0);
    cli_files_add(&fs, a.out, "-o", 1);
    cli_files_add(&fs, images, "-o's images.txt", 1);
    st = cli_files_check("export", &fs);
    cli_files_free(&fs);
    free(images);
    if (st != CLI_OK) {
        free(a.models);
        return st;
    }
    dltcal_xcamera *c = calloc((size_t)a.nmodels, sizeof *c);
    st = c ? CLI_OK : CLI_USAGE;
    for (int i = 0; st == CLI_OK && i < a.nmodels; i++)
        st = read_camera(a.models[i], &c[i]);
    if (st == CLI_OK)
        st = write_format(&a, c, (size_t)a.nmodels);
    free(c);
    free(a.models);
    return st;
}
