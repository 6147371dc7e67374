/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_plot.c: dltcal plot residuals: the residuals drawn by gnuplot. */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "plot_residuals.h"

static const char help[] =
    "usage: dltcal plot residuals RESIDUALS [-o FILE.png|FILE.svg] [--scale S]\n"
    "                             [--imagersize W H] [--script]\n"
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
    "(points, outliers, RMS, largest inlier) and the histogram.\n";

static const struct option longopts[] = {
    {"help", no_argument, NULL, 'h'},
    {"output", required_argument, NULL, 'o'},
    {"scale", required_argument, NULL, 's'},
    {"imagersize", required_argument, NULL, 'I'},
    {"script", no_argument, NULL, 'S'},
    {NULL, 0, NULL, 0},
};

typedef struct {
    const char *what, *input, *output;
    double scale;
    int have_size, script;
    unsigned size[2];
} plot_args;

/* Returns CLI_OK, CLI_USAGE (printed) or -1 (the help printed). */
static int parse_args(int argc, char **argv, plot_args *a)
{
    memset(a, 0, sizeof *a);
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
        else if (c == 1 && !a->what)
            a->what = optarg;
        else if (c == 1)
            st = cli_operand("plot", "RESIDUALS file", &a->input, optarg);
        else
            st = CLI_USAGE;
    }
    if (st == CLI_OK && (!a->what || strcmp(a->what, "residuals") != 0 || !a->input)) {
        cli_error("plot", "give what to plot and its file: dltcal plot residuals FILE");
        st = CLI_USAGE;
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
static int run_gnuplot(const plot_data *d, const char *term, const char *tmp)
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
    plot_script(g, d, term, tmp);
    if (pclose(g) != 0) {
        cli_error("plot", "gnuplot failed (its messages are above)");
        return CLI_USAGE;
    }
    return CLI_OK;
}

/* The drawing into output, whole or not at all: gnuplot draws into a
 * temporary file, which dltcal_file_write then puts in place. */
static int draw_to_file(const plot_data *d, const char *term, const char *output)
{
    char tmp[] = "/tmp/dltcal-plot-XXXXXX";
    int fd = mkstemp(tmp), st = fd >= 0 ? CLI_OK : CLI_USAGE;
    if (fd >= 0)
        close(fd);
    else
        cli_error("plot", "cannot make a temporary file");
    if (st == CLI_OK)
        st = run_gnuplot(d, term, tmp);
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

int cmd_plot(int argc, char **argv)
{
    plot_args a;
    int st = parse_args(argc, argv, &a);
    if (st)
        return st < 0 ? CLI_OK : st;
    const char *term = a.output ? terminal(a.output) : NULL;
    if (a.output && !term) {
        cli_error("plot", "-o %s: give a .png or .svg file", a.output);
        return CLI_USAGE;
    }
    cli_files fs = {0}; /* issue 22, item 7: -o naming its input */
    cli_files_add(&fs, a.input, "RESIDUALS", 0);
    cli_files_add(&fs, a.output, "-o", 1);
    st = cli_files_check("plot", &fs);
    cli_files_free(&fs);
    if (st != CLI_OK)
        return st;
    plot_data d;
    if (plot_read(a.input, a.scale, a.have_size ? a.size : NULL, &d) != CLI_OK)
        return CLI_USAGE;
    if (a.script)
        plot_script(stdout, &d, term ? term : "svg", a.output);
    else if (a.output)
        st = draw_to_file(&d, term, a.output);
    else
        plot_text(stdout, &d, a.input);
    plot_free(&d);
    return st;
}
