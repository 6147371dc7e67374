/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_decompose.c: dltcal decompose [FILE]: a 3x4 P into K, R, t, C and the
 * seed's twin. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

static const char help[] =
    "usage: dltcal decompose [FILE]\n"
    "       dltcal decompose --dlt FILE [--pixels CONV] --imagersize W H\n"
    "                        --outdir DIR [--max-skew-px PX]\n"
    "\n"
    "Read a 3x4 projection matrix P (12 numbers, row-major, or the 11 DLT\n"
    "coefficients L1..L11 with P34 = 1; white space between them; '#' starts\n"
    "a comment; FILE or '-' for standard input) and\n"
    "split it in closed form into K (fx fy skew cx cy), R, t and the\n"
    "camera centre C = -R^T t. Both solutions of the closed form are printed as\n"
    "vnlog rows: 'chosen', whose sign of rho is the sign of det P33 and which\n"
    "reproduces P, and 'twin', the solution for -rho (K, [r1; -r2; -r3],\n"
    "-t), which does not reproduce P and puts the scene behind the camera.\n"
    "A '##' line says why the chosen one was chosen.\n"
    "\n"
    "With --dlt FILE (a coefficient file: 11 rows, a column per camera, in the\n"
    "pixel convention --pixels CONV, default opencv; see dltcal-triangulate(1))\n"
    "each camera is decomposed and written as DIR/cameraN.cameramodel for an\n"
    "image of W x H, with a vnlog row '# camera fx fy skew cx cy skew_move_px\n"
    "model status'. A .cameramodel has no skew: a camera is written only when\n"
    "dropping its skew moves no pixel of the image by more than --max-skew-px\n"
    "(default 0.05); skew_move_px is the largest move. The models are written\n"
    "together or not at all. Exit status 1 when a camera was not written (its\n"
    "skew, or its decomposition failed), 2 when the models could not be.\n";

static void row(const char *label, const dltcal_camera *c)
{
    double C[3];
    for (int k = 0; k < 3; k++)
        C[k] = -(c->R[0][k] * c->t[0] + c->R[1][k] * c->t[1] + c->R[2][k] * c->t[2]);
    fputs(label, stdout);
    const double v[5] = {c->fx, c->fy, c->skew, c->cx, c->cy};
    for (int k = 0; k < 5; k++) {
        putchar(' ');
        cli_number(stdout, v[k]);
    }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            putchar(' ');
            cli_number(stdout, c->R[i][j]);
        }
    for (int k = 0; k < 3; k++) {
        putchar(' ');
        cli_number(stdout, c->t[k]);
    }
    for (int k = 0; k < 3; k++) {
        putchar(' ');
        cli_number(stdout, C[k]);
    }
    putchar('\n');
}

/* --dlt FILE: every camera of a coefficient file, and its model. */
typedef struct {
    const char *path, *dlt, *outdir;
    dltcal_pixels pixels;
    unsigned size[2];
    int have_size;
    double max_skew_px;
} decompose_args;

/* The largest move of a pixel of the image when the skew is dropped:
 * |skew (v - cy) / fy| over v in [0, H - 1]. */
static double skew_move(const dltcal_camera *c, unsigned height)
{
    const double far = fmax(fabs(c->cy), fabs((double)height - 1 - c->cy));
    return fabs(c->skew) * far / c->fy;
}

/* One camera of --dlt as its row says it: its numbers, its model's path
 * (NULL: none) and status. */
typedef struct {
    double v[6]; /* fx fy skew cx cy skew_move_px */
    char *path;
    int st;
    const char *word;
} dlt_row;

/* DIR/cameraN.cameramodel (malloc'ed). */
static char *camera_path(const char *dir, size_t i)
{
    const size_t len = strlen(dir) + 64;
    char *p = malloc(len);
    if (p)
        snprintf(p, len, "%s/camera%zu.cameramodel", dir, i + 1);
    return p;
}

/* One camera of --dlt: decomposed, and its model added to b when the skew
 * it drops moves no pixel more than --max-skew-px. */
static void dlt_camera(const decompose_args *a, size_t i, const dltcal_projection *P,
                       dltcal_file_batch *b, dlt_row *r)
{
    dltcal_camera cam = {0};
    int st = dltcal_decompose(P, &cam, NULL);
    const double move = st == DLTCAL_OK ? skew_move(&cam, a->size[1]) : NAN;
    const double v[6] = {cam.fx, cam.fy, cam.skew, cam.cx, cam.cy, move};
    for (int k = 0; k < 6; k++)
        r->v[k] = st == DLTCAL_OK ? v[k] : NAN;
    r->st = st;
    r->word = cli_status_word(st);
    if (st != DLTCAL_OK) {
        cli_error("decompose", "camera %zu: %s", i + 1, dltcal_strerror(st));
        return;
    }
    if (!(move <= a->max_skew_px)) {
        r->st = DLTCAL_EUNSUPPORTED;
        r->word = "skew-too-large";
        cli_error("decompose", "camera %zu: its skew %.4g px would move pixels by up to "
                  "%.3g px in a .cameramodel (which has no skew), more than --max-skew-px "
                  "%g: not written (keep the DLT coefficients, which hold it)", i + 1,
                  cam.skew, move, a->max_skew_px);
        return;
    }
    dltcal_model m;
    dltcal_error err = {0};
    r->path = camera_path(a->outdir, i);
    st = r->path ? dltcal_model_from_camera(&cam, a->size[0], a->size[1], &m, NULL)
                 : DLTCAL_ENOMEM;
    if (st == DLTCAL_OK) {
        if (dltcal_model_write_batch(b, r->path, &m, NULL, "generated by dltcal decompose --dlt",
                                     &err) != DLTCAL_OK) {
            cli_fail("decompose", &err);
            st = DLTCAL_EIO;
        }
        dltcal_model_free(&m);
    }
    r->st = st;
    r->word = cli_status_word(st);
}

/* The models are not the coefficient file (issue 22, item 7). */
static int files_apart(const decompose_args *a, size_t n)
{
    cli_files fs = {0};
    char **paths = calloc(n ? n : 1, sizeof *paths);
    cli_files_add(&fs, a->dlt, "--dlt", 0);
    for (size_t i = 0; paths && i < n; i++)
        cli_files_add(&fs, paths[i] = camera_path(a->outdir, i), "--outdir's model", 1);
    fs.failed |= !paths;
    const int st = cli_files_check("decompose", &fs);
    cli_files_free(&fs);
    for (size_t i = 0; paths && i < n; i++)
        free(paths[i]);
    free(paths);
    return st;
}

/* Every camera decomposed, their models written together or not at all
 * (issue 22, item 15), then a row each. */
static int decompose_dlt(const decompose_args *a)
{
    dltcal_error err = {0};
    dltcal_projection *P;
    size_t n;
    const double h = a->size[1];
    if (dltcal_dlt_read_cameras(a->dlt, a->pixels, 1, &h, &n, &P, &err) != DLTCAL_OK)
        return cli_fail("decompose", &err);
    dlt_row *rows = calloc(n ? n : 1, sizeof *rows);
    int st = rows ? files_apart(a, n) : CLI_USAGE;
    if (st == CLI_OK)
        st = cli_outdir("decompose", a->outdir);
    dltcal_file_batch b = {0};
    for (size_t i = 0; st == CLI_OK && i < n; i++)
        dlt_camera(a, i, &P[i], &b, &rows[i]);
    int lost = 0;
    for (size_t i = 0; st == CLI_OK && i < n; i++)
        lost |= rows[i].st == DLTCAL_EIO || rows[i].st == DLTCAL_ENOMEM;
    if (st == CLI_OK && !lost && dltcal_file_batch_commit(&b, &err) != DLTCAL_OK)
        lost = cli_fail("decompose", &err) != CLI_OK;
    dltcal_file_batch_abort(&b);
    if (lost)
        cli_error("decompose", "no model written: the models are written together or not "
                  "at all");
    size_t written = 0;
    if (st == CLI_OK)
        printf("# camera fx fy skew cx cy skew_move_px model status\n");
    for (size_t i = 0; st == CLI_OK && i < n; i++) {
        dlt_row *r = &rows[i];
        if (lost && r->st == DLTCAL_OK)
            r->st = DLTCAL_EIO, r->word = cli_status_word(DLTCAL_EIO);
        printf("%zu", i + 1);
        for (int k = 0; k < 6; k++) {
            putchar(' ');
            cli_short(stdout, r->v[k]);
        }
        printf(" %s %s\n", r->st == DLTCAL_OK ? r->path : "-", r->word);
        written += r->st == DLTCAL_OK;
    }
    for (size_t i = 0; rows && i < n; i++)
        free(rows[i].path);
    free(rows);
    dltcal_free(P);
    if (!rows)
        cli_error("decompose", "out of memory");
    return st != CLI_OK || lost ? CLI_USAGE : written == n ? CLI_OK : CLI_PARTIAL;
}

static int decompose_one(const char *path)
{
    dltcal_projection P;
    dltcal_error err = {0};
    if (dltcal_projection_read(path, &P, &err) != DLTCAL_OK)
        return cli_fail("decompose", &err);
    dltcal_camera cam, twin;
    int st = dltcal_decompose(&P, &cam, &twin);
    if (st != DLTCAL_OK) {
        cli_error("decompose", "%s: %s", strcmp(path, "-") ? path : "stdin",
                  dltcal_strerror(st));
        return CLI_USAGE;
    }
    double det = P.m[0][0] * (P.m[1][1] * P.m[2][2] - P.m[1][2] * P.m[2][1]) -
                 P.m[0][1] * (P.m[1][0] * P.m[2][2] - P.m[1][2] * P.m[2][0]) +
                 P.m[0][2] * (P.m[1][0] * P.m[2][1] - P.m[1][1] * P.m[2][0]);
    printf("## det P33 %s 0, so rho = %s1/|a3|: 'chosen' reproduces P (K R = rho P33);\n"
           "## 'twin' is the solution for -rho: it does not reproduce P and has the\n"
           "## scene behind the camera. Which side the scene is on needs the points.\n",
           det > 0 ? ">" : "<", det > 0 ? "+" : "-");
    printf("# solution fx fy skew cx cy r00 r01 r02 r10 r11 r12 r20 r21 r22 "
           "t0 t1 t2 C0 C1 C2\n");
    row("chosen", &cam);
    row("twin", &twin);
    return CLI_OK;
}

static int take_option(int c, int argc, char **argv, decompose_args *a)
{
    switch (c) {
    case 'D': a->dlt = optarg; return CLI_OK;
    case 'O': a->outdir = optarg; return CLI_OK;
    case 'S': return cli_at_least("decompose", "--max-skew-px", optarg, 0, &a->max_skew_px);
    case 'I': a->have_size = 1; return cli_imagersize("decompose", argc, argv, a->size);
    case 'P':
        if (dltcal_pixels_from_name(optarg, &a->pixels) == DLTCAL_OK)
            return CLI_OK;
        cli_error("decompose", "--pixels %s: not one of opencv, matlab, bottom-left, "
                  "bottom-left-0", optarg);
        return CLI_USAGE;
    case 1: return cli_operand("decompose", "FILE", &a->path, optarg);
    }
    return CLI_USAGE;
}

int cmd_decompose(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"help", no_argument, NULL, 'h'},
        {"dlt", required_argument, NULL, 'D'},
        {"outdir", required_argument, NULL, 'O'},
        {"pixels", required_argument, NULL, 'P'},
        {"imagersize", required_argument, NULL, 'I'},
        {"max-skew-px", required_argument, NULL, 'S'},
        {NULL, 0, NULL, 0},
    };
    decompose_args a = {NULL, NULL, NULL, DLTCAL_PIXELS_OPENCV, {0, 0}, 0, 0.05};
    int c;
    optind = 0;
    while ((c = cli_getopt("decompose", argc, argv, "-:h", longopts)) != -1) {
        if (c == 'h') {
            fputs(help, stdout);
            return CLI_OK;
        }
        if (c == '?' || take_option(c, argc, argv, &a))
            return CLI_USAGE;
    }
    if (!a.dlt && (a.outdir || a.have_size))
        cli_error("decompose", "--outdir and --imagersize go with --dlt FILE");
    else if (a.dlt && (!a.outdir || !a.have_size || a.path))
        cli_error("decompose", "--dlt FILE needs --outdir DIR and --imagersize W H, and "
                  "no FILE operand");
    else
        return a.dlt ? decompose_dlt(&a) : decompose_one(a.path ? a.path : "-");
    return CLI_USAGE;
}
