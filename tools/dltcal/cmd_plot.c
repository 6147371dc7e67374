/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_plot.c: dltcal plot residuals and dltcal plot rig: the residuals
 * and the rig drawn by gnuplot, or summed up as text. */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "plot_residuals.h"
#include "plot_rig.h"

static const char help[] =
    "usage: dltcal plot residuals RESIDUALS [-o FILE.png|FILE.svg] [--scale S]\n"
    "                             [--imagersize W H] [--script]\n"
    "       dltcal plot rig MODEL... [-o FILE.png|FILE.svg] [--points XYZ]\n"
    "                       [--depth L] [--script]\n"
    "\n"
    "Draw the residuals that 'dltcal calibrate --residuals FILE' writes (a vnlog\n"
    "'# image point u v du dv error_px weight outlier'). With -o, gnuplot\n"
    "(Debian's gnuplot-nox) draws a picture, FILE.png or FILE.svg, written whole\n"
    "or not at all: for each image a panel framed to its imager (u right, v\n"
    "down, equal scales; the size read from the image file, else --imagersize\n"
    "W H, else the points' extent, and the title then says 'size?'), titled\n"
    "with its RMS sqrt(sum(du^2 + dv^2) / n) over the inliers, the summary's\n"
    "rms_px; the residual vectors S times their length (by default a residual\n"
    "of 3 RMS is a twentieth of the image long; a blue arrow shows the length\n"
    "of a round number of pixels); a vector longer than a tenth of the image\n"
    "cut there, its length written; the outliers in red, circled. And the\n"
    "histogram of the inliers' du and dv against the Gaussian of their noise\n"
    "per axis, sigma, which is the RMS over sqrt(2).\n"
    "\n"
    "--script prints the gnuplot script instead (for -o's terminal, else SVG),\n"
    "to change and run: dltcal plot residuals R --script | gnuplot > r.svg.\n"
    "\n"
    "Without -o it prints the same as text for a terminal: a line per image\n"
    "(points, outliers, RMS, largest inlier) and the histogram.\n"
    "\n"
    "plot rig draws the cameras of .cameramodel files (what calibrate-rig\n"
    "writes) in their reference frame: each a frustum through its pinhole part\n"
    "(fx fy cx cy and the imager) L deep (--depth; by default a fifth of the\n"
    "largest distance between two of the centres and the origin) with its axes\n"
    "(x red, y green, z blue) and its name, the world's axes at the origin, and\n"
    "with --points a vnlog's X Y Z (what triangulate writes) in grey. Without\n"
    "-o: a vnlog, a row per camera: its centre, its distance from the first\n"
    "camera, its optical axis and the angle between that and the first\n"
    "camera's.\n";

static const struct option longopts[] = {
    {"help", no_argument, NULL, 'h'},
    {"output", required_argument, NULL, 'o'},
    {"scale", required_argument, NULL, 's'},
    {"imagersize", required_argument, NULL, 'I'},
    {"script", no_argument, NULL, 'S'},
    {"points", required_argument, NULL, 'P'},
    {"depth", required_argument, NULL, 'D'},
    {NULL, 0, NULL, 0},
};

typedef struct {
    const char *what, *input, *output, *points;
    char **models; /* plot rig's operands, [nmodels] */
    size_t nmodels;
    double scale, depth;
    int have_size, script;
    unsigned size[2];
} plot_args;

/* What the two kinds share: a script writer for gnuplot. */
typedef void plot_script_fn(FILE *f, const void *d, const char *terminal, const char *output);

static void residuals_script(FILE *f, const void *d, const char *terminal, const char *output)
{
    plot_script(f, d, terminal, output);
}

/* The options that only one kind takes, given to the other (checked
 * after the parse: the options may come before the kind). */
static int kind_options(const plot_args *a, int rig)
{
    const char *wrong = rig && a->scale > 0 ? "--scale"
                        : rig && a->have_size ? "--imagersize"
                        : !rig && a->points   ? "--points"
                        : !rig && a->depth > 0 ? "--depth"
                                               : NULL;
    if (!wrong)
        return CLI_OK;
    cli_error("plot", "%s is an option of plot %s", wrong, rig ? "residuals" : "rig");
    return CLI_USAGE;
}

/* Returns CLI_OK, CLI_USAGE (printed) or -1 (the help printed). */
static int parse_args(int argc, char **argv, plot_args *a)
{
    memset(a, 0, sizeof *a);
    a->models = calloc((size_t)argc, sizeof *a->models);
    if (!a->models) {
        cli_error("plot", "out of memory");
        return CLI_USAGE;
    }
    optind = 0;
    int c, st = CLI_OK;
    while (st == CLI_OK && (c = cli_getopt("plot", argc, argv, "-:ho:", longopts)) != -1) {
        if (c == 'h')
            return fputs(help, stdout), -1;
        else if (c == 'o')
            a->output = optarg;
        else if (c == 's')
            st = cli_positive("plot", "--scale", optarg, &a->scale);
        else if (c == 'I')
            a->have_size = 1, st = cli_imagersize("plot", argc, argv, a->size);
        else if (c == 'S')
            a->script = 1;
        else if (c == 'P')
            a->points = optarg;
        else if (c == 'D')
            st = cli_positive("plot", "--depth", optarg, &a->depth);
        else if (c == 1 && !a->what)
            a->what = optarg;
        else if (c == 1 && strcmp(a->what, "rig") == 0)
            a->models[a->nmodels++] = optarg;
        else if (c == 1)
            st = cli_operand("plot", "RESIDUALS file", &a->input, optarg);
        else if (st == CLI_OK)
            st = CLI_USAGE;
    }
    const int rig = st == CLI_OK && a->what && strcmp(a->what, "rig") == 0;
    if (st == CLI_OK && !rig && (!a->what || strcmp(a->what, "residuals") != 0 || !a->input)) {
        cli_error("plot", "give what to plot and its files: dltcal plot residuals FILE, "
                  "or dltcal plot rig MODEL...");
        st = CLI_USAGE;
    } else if (rig && a->nmodels == 0) {
        cli_error("plot", "plot rig: give the cameras' .cameramodel files");
        st = CLI_USAGE;
    } else if (st == CLI_OK) {
        st = kind_options(a, rig);
    }
    return st;
}

/* gnuplot's terminal for the output's name; NULL if none fits. */
static const char *terminal(const char *output)
{
    const char *dot = strrchr(output, '.');
    if (dot && strcmp(dot, ".png") == 0)
        return "pngcairo";
    if (dot && strcmp(dot, ".svg") == 0)
        return "svg";
    return NULL;
}

/* Run gnuplot on d, drawing into tmp. Returns CLI_OK or CLI_USAGE
 * (printed). */
static int run_gnuplot(plot_script_fn *script, const void *d, const char *term,
                       const char *tmp)
{
    if (system("command -v gnuplot > /dev/null 2>&1") != 0) {
        cli_error("plot", "gnuplot is not installed (Debian: apt-get install gnuplot-nox)");
        return CLI_USAGE;
    }
    fflush(stdout);
    FILE *g = popen("gnuplot", "w");
    if (!g) {
        cli_error("plot", "cannot run gnuplot");
        return CLI_USAGE;
    }
    /* A gnuplot that stops reading (at an error in the script) must not
     * kill dltcal with SIGPIPE: the write fails instead, and is said. */
    struct sigaction ignore, old;
    memset(&ignore, 0, sizeof ignore);
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &old);
    script(g, d, term, tmp);
    const int wrote = fflush(g) == 0 && !ferror(g);
    const int status = pclose(g);
    sigaction(SIGPIPE, &old, NULL);
    if (status != 0 || !wrote) {
        cli_error("plot", "gnuplot failed%s (its messages are above)",
                  wrote ? "" : ", it stopped reading the script");
        return CLI_USAGE;
    }
    return CLI_OK;
}

/* The drawing into output, whole or not at all: gnuplot draws into a
 * temporary file, which dltcal_file_write then puts in place. */
static int draw_to_file(plot_script_fn *script, const void *d, const char *term,
                        const char *output)
{
    char tmp[] = "/tmp/dltcal-plot-XXXXXX";
    int fd = mkstemp(tmp), st = fd >= 0 ? CLI_OK : CLI_USAGE;
    if (fd >= 0)
        close(fd);
    else
        cli_error("plot", "cannot make a temporary file");
    if (st == CLI_OK)
        st = run_gnuplot(script, d, term, tmp);
    char *text = NULL;
    size_t len = 0;
    FILE *f = st == CLI_OK ? fopen(tmp, "rb") : NULL;
    if (f) {
        fseek(f, 0, SEEK_END);
        len = (size_t)ftell(f);
        rewind(f);
        text = malloc(len ? len : 1);
        if (!text || fread(text, 1, len, f) != len)
            st = CLI_USAGE, cli_error("plot", "cannot read gnuplot's output");
        fclose(f);
    }
    if (st == CLI_OK && len == 0)
        st = CLI_USAGE, cli_error("plot", "gnuplot drew nothing (its messages are above); "
                                  "%s not written", output);
    dltcal_error err = {0};
    if (st == CLI_OK && dltcal_file_write(output, text, len, &err) != DLTCAL_OK)
        st = cli_fail("plot", &err);
    free(text);
    if (fd >= 0)
        unlink(tmp);
    return st;
}

/* The picture, the script or the text of d. */
static int draw(const plot_args *a, plot_script_fn *script, const void *d, const char *term)
{
    if (a->script)
        script(stdout, d, term ? term : "svg", a->output);
    else if (a->output)
        return draw_to_file(script, d, term, a->output);
    return CLI_OK;
}

/* plot residuals, its inputs read and its outputs checked. */
static int plot_residuals(const plot_args *a, const char *term)
{
    plot_data d;
    if (plot_read(a->input, a->scale, a->have_size ? a->size : NULL, &d) != CLI_OK)
        return CLI_USAGE;
    int st = CLI_OK;
    if (a->script || a->output)
        st = draw(a, residuals_script, &d, term);
    else
        plot_text(stdout, &d, a->input);
    plot_free(&d);
    return st;
}

static int plot_rig(const plot_args *a, const char *term)
{
    plot_rig_data d;
    if (plot_rig_read(a->models, a->nmodels, a->points, a->depth, &d) != CLI_OK)
        return CLI_USAGE;
    int st = CLI_OK;
    if (a->script || a->output)
        st = draw(a, plot_rig_script, &d, term);
    else
        plot_rig_text(stdout, &d);
    plot_rig_free(&d);
    return st;
}

/* -o against every input (issue 22, item 7: -o naming its input). */
static int check_files(const plot_args *a)
{
    cli_files fs = {0};
    cli_files_add(&fs, a->input, "RESIDUALS", 0);
    for (size_t k = 0; k < a->nmodels; k++)
        cli_files_add(&fs, a->models[k], "MODEL", 0);
    cli_files_add(&fs, a->points, "--points", 0);
    cli_files_add(&fs, a->output, "-o", 1);
    const int st = cli_files_check("plot", &fs);
    cli_files_free(&fs);
    return st;
}

int cmd_plot(int argc, char **argv)
{
    plot_args a;
    int st = parse_args(argc, argv, &a);
    const char *term = st == CLI_OK && a.output ? terminal(a.output) : NULL;
    if (st == CLI_OK && a.output && !term) {
        cli_error("plot", "-o %s: give a .png or .svg file", a.output);
        st = CLI_USAGE;
    }
    if (st == CLI_OK)
        st = check_files(&a);
    if (st == CLI_OK)
        st = strcmp(a.what, "rig") == 0 ? plot_rig(&a, term) : plot_residuals(&a, term);
    free(a.models);
    return st < 0 ? CLI_OK : st;
}
