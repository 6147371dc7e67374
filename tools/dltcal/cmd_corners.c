/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_corners.c: dltcal corners: detections of a flat AprilTag grid as
 * mrcal's chessboard corners (corners.vnl). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: dltcal corners --board LAYOUT [--mrcal-pixels] DETECTIONS\n"
    "\n"
    "Turn AprilTag detections of a flat tag grid into the corners file that\n"
    "mrcal-calibrate-cameras --corners-cache reads ('# filename x y level').\n"
    "LAYOUT ('# tag_id corner X Y Z') must be a flat board, z = 0, whose tags\n"
    "sit on a regular grid. Each tag stands for one grid point: its corner 0\n"
    "(AprilTag's bottom-left), a point the detector measures, where the\n"
    "centre is derived from the four corners through a homography that lens\n"
    "distortion bends; the corners 0 of all tags form a regular grid with the\n"
    "tags' pitch. Every image gets one row per grid point, row-major, level\n"
    "0, and '- - -' for a tag not seen; pixels in mrcal's convention.\n"
    "\n"
    "stderr gets the board's size and spacing, which mrcal-calibrate-cameras\n"
    "needs as --object-width-n, --object-height-n and --object-spacing.\n"
    "\n"
    "Options and DETECTIONS ('-': standard input) may come in any order;\n"
    "--opt=value and unambiguous abbreviations of options work.\n";

/* One image's rows: a row per grid point, row-major; q[cells] and
 * seen[cells] are work space. */
static void print_image(const dltcal_tag_image *im, const dltcal_layout *l,
                        const dltcal_layout_grid *g,
                        dltcal_point2 *q, unsigned char *seen)
{
    const size_t cells = (size_t)g->w * (size_t)g->h;
    memset(seen, 0, cells);
    for (size_t t = 0; t < im->ntags; t++) {
        const dltcal_layout_point *p = dltcal_layout_find(l, im->tags[t].id, 0);
        if (!p)
            continue; /* not a tag of this board */
        const long cell = dltcal_layout_grid_cell(g, &p->X);
        if (cell < 0)
            continue; /* a corner 0 is always on the grid it was found from */
        const size_t c = (size_t)cell;
        if (seen[c]) {
            cli_error("corners", "%s: tag %d is detected twice: both left out", im->path,
                      im->tags[t].id);
            seen[c] = 2;
            continue;
        }
        seen[c] = 1;
        q[c] = im->tags[t].p[0];
    }
    for (size_t c = 0; c < cells; c++) {
        printf("%s ", im->path);
        if (seen[c] == 1) {
            cli_number(stdout, q[c].u);
            putchar(' ');
            cli_number(stdout, q[c].v);
            printf(" 0\n");
        } else {
            printf("- - -\n");
        }
    }
}

/* The corners file of every image of d on stdout. */
static int print_corners(const dltcal_detections *d, const dltcal_layout *l,
                         const dltcal_layout_grid *g)
{
    const size_t cells = (size_t)g->w * (size_t)g->h;
    dltcal_point2 *q = malloc(cells * sizeof *q);
    unsigned char *seen = malloc(cells);
    int status = CLI_OK;
    if (!q || !seen) {
        cli_error("corners", "out of memory");
        status = CLI_USAGE;
    } else {
        printf("# filename x y level\n");
        for (size_t k = 0; k < d->nimages; k++)
            print_image(&d->images[k], l, g, q, seen);
        cli_error("corners", "the board: --object-width-n %d --object-height-n %d "
                  "--object-spacing %.12g", g->w, g->h, g->spacing);
    }
    free(q);
    free(seen);
    return status;
}

int cmd_corners(int argc, char **argv)
{
    cli_target t;
    int status = cli_target_args("corners", "board", help, argc, argv, &t);
    if (status)
        return status < 0 ? CLI_OK : status;
    dltcal_error err = {0};
    dltcal_layout l;
    dltcal_detections d;
    if (dltcal_layout_read(t.layout, &l, &err) != DLTCAL_OK)
        return cli_fail("corners", &err);
    dltcal_layout_grid g;
    if (dltcal_layout_grid_find(&l, &g, &err) != DLTCAL_OK) {
        dltcal_layout_free(&l);
        return cli_fail("corners", &err);
    }
    if (dltcal_detections_read(t.detections, t.mrcal_pixels, &d, &err) != DLTCAL_OK) {
        dltcal_layout_free(&l);
        return cli_fail("corners", &err);
    }
    status = print_corners(&d, &l, &g);
    dltcal_detections_free(&d);
    dltcal_layout_free(&l);
    if (status == CLI_OK && fflush(stdout) != 0) {
        cli_error("corners", "cannot write the output");
        status = CLI_USAGE;
    }
    return status;
}
