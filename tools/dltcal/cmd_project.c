/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cmd_project.c: dltcal project MODEL [POINTS]: world points to pixels. */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mrcal/mrcal.h>

#include "cli.h"

static const char help[] =
    "usage: dltcal project MODEL [POINTS]\n"
    "\n"
    "Project world points (vnlog with columns X Y Z; POINTS or '-' for\n"
    "standard input) into the image of the camera in MODEL (an mrcal\n"
    ".cameramodel, any lens model mrcal knows). Prints '# X Y Z u v', pixels in\n"
    "mrcal's convention ((0,0) is the centre of the top-left pixel). Points on\n"
    "or behind the camera's plane z = 0 get '-' pixels and are counted on\n"
    "stderr.\n";

static const struct option longopts[] = {
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};

/* The command line: MODEL [POINTS]. Returns 0, CLI_USAGE (printed) or -1
 * (the help printed). */
static int parse_args(int argc, char **argv, const char **model, const char **points)
{
    int npos = 0, c;
    optind = 0;
    while ((c = cli_getopt("project", argc, argv, "-:h", longopts)) != -1) {
        if (c == 'h') {
            fputs(help, stdout);
            return -1;
        } else if (c != 1) {
            return CLI_USAGE;
        }
        if (npos == 0)
            *model = optarg;
        else if (npos == 1)
            *points = optarg;
        npos++;
    }
    if (npos < 1 || npos > 2) {
        cli_error("project", "give MODEL and at most one POINTS file (see --help)");
        return CLI_USAGE;
    }
    return 0;
}

/* The model's camera: its lens and its rotation, world to camera. */
typedef struct {
    const dltcal_model *m;
    mrcal_lensmodel_t lens;
    double R[3][3];
} camera;

/* One row of points: X Y Z u v into buf. Returns CLI_OK or CLI_USAGE
 * (printed); *behind counts the points on or behind the camera. */
static int project_row(const camera *cam, dltcal_vnlog *v, const int col[3], FILE *buf,
                       size_t *behind)
{
    dltcal_error err = {0};
    double X[3];
    for (int k = 0; k < 3; k++)
        if (dltcal_vnlog_number(v, col[k], &X[k], &err) != DLTCAL_OK)
            return cli_fail("project", &err);
    const double *t = cam->m->extrinsics + 3;
    mrcal_point3_t p;
    p.x = cam->R[0][0] * X[0] + cam->R[0][1] * X[1] + cam->R[0][2] * X[2] + t[0];
    p.y = cam->R[1][0] * X[0] + cam->R[1][1] * X[1] + cam->R[1][2] * X[2] + t[1];
    p.z = cam->R[2][0] * X[0] + cam->R[2][1] * X[1] + cam->R[2][2] * X[2] + t[2];
    for (int k = 0; k < 3; k++) {
        cli_number(buf, X[k]);
        fputc(' ', buf);
    }
    mrcal_point2_t q;
    if (p.z > 0 && mrcal_project(&q, NULL, NULL, &p, 1, &cam->lens, cam->m->intrinsics)) {
        cli_number(buf, q.x);
        fputc(' ', buf);
        cli_number(buf, q.y);
        fputc('\n', buf);
    } else {
        fputs("- -\n", buf);
        ++*behind;
    }
    return CLI_OK;
}

/* Every row of v through the camera, on stdout; the whole output is built
 * first: a bad row later on leaves nothing half-written on stdout. */
static int project_all(const camera *cam, dltcal_vnlog *v)
{
    int col[3] = {dltcal_vnlog_column(v, "X"), dltcal_vnlog_column(v, "Y"),
                  dltcal_vnlog_column(v, "Z")};
    if (col[0] < 0 || col[1] < 0 || col[2] < 0) {
        cli_error("project", "%s: the points need columns X Y Z", dltcal_vnlog_name(v));
        return CLI_USAGE;
    }
    char *out = NULL;
    size_t outlen = 0, behind = 0;
    FILE *buf = open_memstream(&out, &outlen);
    if (!buf) {
        cli_error("project", "out of memory");
        return CLI_USAGE;
    }
    dltcal_error err = {0};
    int status = CLI_OK, r;
    fprintf(buf, "# X Y Z u v\n");
    while (status == CLI_OK && (r = dltcal_vnlog_next(v, &err)) == 1)
        status = project_row(cam, v, col, buf, &behind);
    if (status == CLI_OK && r < 0)
        status = cli_fail("project", &err);
    fclose(buf);
    if (status == CLI_OK) {
        fwrite(out, 1, outlen, stdout);
        if (behind)
            cli_error("project", "%zu point%s on or behind the camera: '-' pixels", behind,
                      behind == 1 ? "" : "s");
    }
    free(out);
    return status;
}

int cmd_project(int argc, char **argv)
{
    const char *model_path = NULL, *points = "-";
    int status = parse_args(argc, argv, &model_path, &points);
    if (status)
        return status < 0 ? CLI_OK : status;
    cli_files fs = {0}; /* one standard input */
    cli_files_add(&fs, model_path, "MODEL", 0);
    cli_files_add(&fs, points, "POINTS", 0);
    status = cli_files_check("project", &fs);
    cli_files_free(&fs);
    if (status != CLI_OK)
        return status;
    dltcal_error err = {0};
    dltcal_model m;
    if (dltcal_model_read(model_path, &m, &err) != DLTCAL_OK)
        return cli_fail("project", &err);
    camera cam;
    cam.m = &m;
    mrcal_lensmodel_from_name(&cam.lens, m.lensmodel); /* checked by the reader */
    dltcal_rodrigues_to_matrix(m.extrinsics, cam.R);
    dltcal_vnlog *v;
    if (dltcal_vnlog_open(points, &v, &err) != DLTCAL_OK) {
        dltcal_model_free(&m);
        return cli_fail("project", &err);
    }
    status = project_all(&cam, v);
    dltcal_vnlog_close(v);
    dltcal_model_free(&m);
    return status;
}
