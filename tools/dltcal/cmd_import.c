/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_import.c: dltcal import --format FORMAT FILE [--outdir DIR]: other
 * programs' camera files back into .cameramodel files. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cmd_formats.h"

static const char help[] =
    "usage: dltcal import --format FORMAT FILE [--outdir DIR]\n"
    "\n"
    "Read the cameras of another program's FILE ('-': standard input) and write\n"
    "each as DIR/NAME.cameramodel (DIR '.' by default, made when missing), NAME\n"
    "the file's name for the camera (OpenCV's files have none: FILE's name up to\n"
    "its first dot). A model that would be FILE itself is refused. Prints the\n"
    "paths written. FORMAT is one of:\n" CLI_FORMAT_HELP
    "For colmap, FILE is cameras.txt; images.txt beside it, when there is one,\n"
    "gives one camera per image with its pose. Every camera is read and checked\n"
    "before the first file is written, and the files are written all or none.\n"
    "See dltcal-formats(5).\n";

static const struct option longopts[] = {
    {"format", required_argument, NULL, 'f'},
    {"outdir", required_argument, NULL, 'd'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};

typedef struct {
    int format_given;
    cli_format format;
    const char *file, *outdir;
} import_args;

/* The command line. Returns 0, CLI_USAGE (printed) or -1 (help printed). */
static int parse_args(int argc, char **argv, import_args *a)
{
    int c;
    a->outdir = ".";
    optind = 0;
    while ((c = cli_getopt("import", argc, argv, "-:f:d:h", longopts)) != -1) {
        int st = CLI_OK;
        if (c == 'h') {
            fputs(help, stdout);
            return -1;
        } else if (c == 'f') {
            st = cli_format_parse("import", optarg, &a->format);
            a->format_given = 1;
        } else if (c == 'd') {
            a->outdir = optarg;
        } else if (c == 1) {
            st = cli_operand("import", "FILE", &a->file, optarg);
        } else {
            st = CLI_USAGE;
        }
        if (st != CLI_OK)
            return st;
    }
    if (!a->format_given || !a->file) {
        cli_error("import", "give --format FORMAT and FILE (see --help)");
        return CLI_USAGE;
    }
    return 0;
}

/* images.txt beside cameras.txt when there is one (malloc'ed), or NULL. */
static char *images_beside(const char *cameras)
{
    const char *slash = strrchr(cameras, '/');
    size_t dir = slash ? (size_t)(slash - cameras) + 1 : 0;
    char *p = strcmp(cameras, "-") ? malloc(dir + sizeof "images.txt") : NULL;
    if (p) {
        memcpy(p, cameras, dir);
        strcpy(p + dir, "images.txt");
        if (access(p, F_OK) != 0) {
            free(p);
            p = NULL;
        }
    }
    return p;
}

/* The cameras of a's file. */
static int read_format(const import_args *a, dltcal_xcamera **c, size_t *n)
{
    dltcal_error err = {0};
    int st;
    char *images;
    switch (a->format) {
    case CLI_FMT_OPENCV: /* YAML or XML: the content decides */
    case CLI_FMT_OPENCV_XML: st = dltcal_opencv_read(a->file, n, c, &err); break;
    case CLI_FMT_ROS: st = dltcal_ros_read(a->file, n, c, &err); break;
    case CLI_FMT_COLMAP:
        images = images_beside(a->file);
        st = dltcal_colmap_read(a->file, images, n, c, &err);
        free(images);
        break;
    case CLI_FMT_KALIBR: st = dltcal_kalibr_read(a->file, n, c, &err); break;
    case CLI_FMT_ANIPOSE: st = dltcal_anipose_read(a->file, n, c, &err); break;
    default:
        snprintf(err.message, sizeof err.message, "no reader for this format");
        st = DLTCAL_EINVAL;
    }
    return st == DLTCAL_OK ? CLI_OK : cli_fail("import", &err);
}

/* Name unnamed cameras after FILE, and refuse names that are not one file
 * name or that repeat. Returns CLI_OK or CLI_USAGE (printed). */
static int check_names(const char *file, dltcal_xcamera *c, size_t n)
{
    const char *base = strrchr(file, '/') ? strrchr(file, '/') + 1 : file;
    size_t len = strcspn(base, ".");
    if (strcmp(file, "-") == 0 || len == 0) { /* no name to take */
        base = "camera";
        len = strlen(base);
    }
    for (size_t i = 0; i < n; i++) {
        if (!c[i].name[0])
            snprintf(c[i].name, sizeof c[i].name, "%.*s", (int)(len < 63 ? len : 63), base);
        if (strchr(c[i].name, '/') || c[i].name[0] == '.') {
            cli_error("import", "camera %zu: '%s' cannot be a file name", i + 1, c[i].name);
            return CLI_USAGE;
        }
        for (size_t j = 0; j < i; j++)
            if (strcmp(c[i].name, c[j].name) == 0) {
                cli_error("import", "two cameras called '%s'", c[i].name);
                return CLI_USAGE;
            }
    }
    return CLI_OK;
}

/* The models of c[n] (m[n], out), all converted before any is written. */
static int to_models(const dltcal_xcamera *c, size_t n, dltcal_model *m)
{
    dltcal_error err = {0};
    for (size_t i = 0; i < n; i++)
        if (dltcal_xcamera_to_model(&c[i], &m[i], &err) != DLTCAL_OK)
            return cli_fail("import", &err);
    return CLI_OK;
}

/* DIR/NAME.cameramodel of each camera into paths[n] (malloc'ed; the
 * caller frees them). */
static int plan_paths(const char *dir, const dltcal_xcamera *c, size_t n, char **paths)
{
    for (size_t i = 0; i < n; i++) {
        const size_t len = strlen(dir) + strlen(c[i].name) + sizeof "/.cameramodel";
        if (!(paths[i] = malloc(len))) {
            cli_error("import", "out of memory");
            return CLI_USAGE;
        }
        snprintf(paths[i], len, "%s/%s.cameramodel", dir, c[i].name);
    }
    return CLI_OK;
}

/* The models, each with its path, are none of the inputs (FILE, and
 * COLMAP's images.txt beside it) nor each other: checked before DIR is
 * made and anything written. */
static int check_files(const import_args *a, char *const *paths, size_t n)
{
    cli_files fs = {0};
    char *images = a->format == CLI_FMT_COLMAP ? images_beside(a->file) : NULL;
    cli_files_add(&fs, a->file, "FILE", 0);
    cli_files_add(&fs, images, "images.txt", 0);
    for (size_t i = 0; i < n; i++)
        cli_files_add(&fs, paths[i], "the model", 1);
    int st = cli_files_check("import", &fs);
    cli_files_free(&fs);
    free(images);
    return st == CLI_OK ? cli_outdir("import", a->outdir) : st;
}

/* Every model at its path, all or none (one batch); the paths on stdout
 * once they are in place. */
static int write_models(char *const *paths, const dltcal_model *m, size_t n,
                        const char *from)
{
    dltcal_error err = {0};
    dltcal_file_batch b = {0};
    char comment[600];
    int st = DLTCAL_OK;
    snprintf(comment, sizeof comment, "imported by dltcal import from %s", from);
    for (size_t i = 0; st == DLTCAL_OK && i < n; i++)
        st = dltcal_model_write_batch(&b, paths[i], &m[i], NULL, comment, &err);
    if (st == DLTCAL_OK)
        st = dltcal_file_batch_commit(&b, &err);
    dltcal_file_batch_abort(&b);
    for (size_t i = 0; st == DLTCAL_OK && i < n; i++)
        printf("%s\n", paths[i]);
    return st == DLTCAL_OK ? CLI_OK : cli_fail("import", &err);
}

int cmd_import(int argc, char **argv)
{
    import_args a = {0};
    dltcal_xcamera *c = NULL;
    dltcal_model *m = NULL;
    size_t n = 0;
    int st = parse_args(argc, argv, &a);
    if (st != 0)
        return st < 0 ? CLI_OK : st;
    st = read_format(&a, &c, &n);
    if (st == CLI_OK)
        st = check_names(a.file, c, n);
    if (st == CLI_OK && !(m = calloc(n, sizeof *m))) {
        cli_error("import", "out of memory");
        st = CLI_USAGE;
    }
    if (st == CLI_OK)
        st = to_models(c, n, m);
    char **paths = st == CLI_OK ? calloc(n ? n : 1, sizeof *paths) : NULL;
    if (st == CLI_OK && !paths) {
        cli_error("import", "out of memory");
        st = CLI_USAGE;
    }
    if (st == CLI_OK)
        st = plan_paths(a.outdir, c, n, paths);
    if (st == CLI_OK)
        st = check_files(&a, paths, n);
    if (st == CLI_OK)
        st = write_models(paths, m, n, strcmp(a.file, "-") ? a.file : "stdin");
    for (size_t i = 0; paths && i < n; i++)
        free(paths[i]);
    free(paths);
    for (size_t i = 0; m && i < n; i++)
        dltcal_model_free(&m[i]);
    free(m);
    dltcal_free(c);
    return st;
}
