/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* render.c: dltcal-render: draw a tag layout seen by a camera model. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render.h"

static const char help[] =
    "usage: dltcal-render --layout LAYOUT --model MODEL -o IMAGE.pgm\n"
    "                     [--family F] [--supersample N] [--noise S] [--seed N]\n"
    "\n"
    "Draw the AprilTags of LAYOUT ('# tag_id corner X Y Z', the four outer\n"
    "corners of each tag's black border) as the camera of MODEL (an mrcal\n"
    ".cameramodel; its imagersize is the image's) sees them, on white: each\n"
    "pixel averages N x N samples (default 4) of the tags' bitmaps from\n"
    "libapriltag's family data (tag36h11 by default, tag25h9, tag16h5), then\n"
    "Gaussian noise of S grey levels (default 0), seeded by --seed. Pixel\n"
    "(0,0) is centred on (0,0), mrcal's convention. Writes a binary PGM.\n";

int main(int argc, char **argv)
{
    const char *layout = NULL, *model = NULL, *out = NULL;
    render_options opt = {0};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(help, stdout);
            return 0;
        } else if (!strcmp(a, "--layout") && more) {
            layout = argv[++i];
        } else if (!strcmp(a, "--model") && more) {
            model = argv[++i];
        } else if (!strcmp(a, "-o") && more) {
            out = argv[++i];
        } else if (!strcmp(a, "--family") && more) {
            opt.family = argv[++i];
        } else if (!strcmp(a, "--supersample") && more) {
            opt.supersample = atoi(argv[++i]);
        } else if (!strcmp(a, "--noise") && more) {
            opt.noise = atof(argv[++i]);
        } else if (!strcmp(a, "--seed") && more) {
            opt.seed = strtoull(argv[++i], NULL, 10);
        } else {
            fprintf(stderr, "dltcal-render: unknown or incomplete argument '%s'\n", a);
            return 2;
        }
    }
    if (!layout || !model || !out || opt.supersample < 0 || opt.supersample > 64) {
        fprintf(stderr, "dltcal-render: give --layout, --model and -o (see --help)\n");
        return 2;
    }
    dltcal_error err = {0};
    dltcal_layout l;
    dltcal_model m;
    render_image im;
    if (dltcal_layout_read(layout, &l, &err) != DLTCAL_OK) {
        fprintf(stderr, "dltcal-render: %s\n", err.message);
        return 2;
    }
    if (dltcal_model_read(model, &m, &err) != DLTCAL_OK) {
        fprintf(stderr, "dltcal-render: %s\n", err.message);
        dltcal_layout_free(&l);
        return 2;
    }
    int st = render_tags(&m, &l, &opt, &im, &err);
    if (st == DLTCAL_OK) {
        st = render_write_pgm(&im, out, &err);
        free(im.pixels);
    }
    if (st != DLTCAL_OK)
        fprintf(stderr, "dltcal-render: %s\n", err.message);
    dltcal_model_free(&m);
    dltcal_layout_free(&l);
    return st == DLTCAL_OK ? 0 : 2;
}
