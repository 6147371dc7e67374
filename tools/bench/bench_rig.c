/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* bench_rig.c: dltcal_rig_start and dltcal_rig_refine on a rig written by
 * bench_rig.py (which times mrcal and scipy on the same data).
 *
 *   bench-rig FILE [START.cameramodel [STATE]]: FILE is text: "ncams nbodies nobs
 *   nboard wand_length", a camera per line ("lensmodel fix_pose free W H
 *   p0 .. p12": its image size and the start's 13 parameters), a body per
 *   line ("kind n"),
 *   an observation per line ("camera mark u v"), a board point per line
 *   ("x y z"), then "grid W H SPACING" for a board on mrcal's grid.
 * Prints "start SECONDS", "refine SECONDS" (the best of 3, CPU time of
 * the process: the machine is shared, and waiting is not work), "rms PX",
 * "iterations N", and a line per camera "camera K rt r0 r1 r2 t0 t1 t2
 * intrinsics p0 ..." of the result. With START (or "-": none), writes the
 * start (a board rig) with mrcal's optimization_inputs there, for
 * mrcal.optimize; with STATE, the start's state as text: a line per camera
 * (its rt), then a line per body (its x[6]), for scipy. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dltcal_workflow.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void die(const char *what)
{
    fprintf(stderr, "bench-rig: %s\n", what);
    exit(1);
}

typedef struct {
    dltcal_rig rig;
    dltcal_rig_camera_state *cams, *given;
    dltcal_rig_body *bodies, *bodies0;
    dltcal_rig_obs *obs;
    dltcal_point3 *board;
    unsigned char *outlier;
    unsigned *sizes;
    int grid[2];
    double spacing;
} rig_file;

static void read_rig(const char *path, rig_file *r)
{
    FILE *f = fopen(path, "r");
    size_t nc, nb, no, np;
    double L;
    if (!f || fscanf(f, "%zu %zu %zu %zu %lf", &nc, &nb, &no, &np, &L) != 5)
        die("cannot read the rig");
    r->cams = calloc(nc, sizeof *r->cams);
    r->given = calloc(nc, sizeof *r->given);
    r->bodies = calloc(nb, sizeof *r->bodies);
    r->bodies0 = calloc(nb, sizeof *r->bodies0);
    r->obs = calloc(no, sizeof *r->obs);
    r->board = calloc(np ? np : 1, sizeof *r->board);
    r->outlier = calloc(no, 1);
    r->sizes = calloc(2 * nc, sizeof *r->sizes);
    if (!r->sizes || !r->cams || !r->bodies || !r->obs || !r->board || !r->outlier || !r->given ||
        !r->bodies0)
        die("out of memory");
    for (size_t k = 0; k < nc; k++) {
        int model, fix;
        unsigned free;
        if (fscanf(f, "%d %d %u %u %u", &model, &fix, &free, &r->sizes[2 * k],
                   &r->sizes[2 * k + 1]) != 5)
            die("a camera");
        r->cams[k].lens.lensmodel = (dltcal_lensmodel)model;
        r->cams[k].fix_pose = fix;
        r->cams[k].free = free;
        for (int j = 0; j < DLTCAL_NPARAMS; j++)
            if (fscanf(f, "%lf", &r->cams[k].lens.p[j]) != 1)
                die("a camera's parameters");
        for (int i = 0; i < 3; i++)
            r->cams[k].pose.R[i][i] = 1;
    }
    for (size_t b = 0, first = 0; b < nb; b++) {
        int kind;
        if (fscanf(f, "%d %zu", &kind, &r->bodies[b].n) != 2)
            die("a body");
        r->bodies[b].kind = (dltcal_rig_body_kind)kind;
        r->bodies[b].first = first;
        first += r->bodies[b].n;
    }
    for (size_t i = 0; i < no; i++)
        if (fscanf(f, "%u %u %lf %lf", &r->obs[i].camera, &r->obs[i].mark, &r->obs[i].q.u,
                   &r->obs[i].q.v) != 4)
            die("an observation");
    for (size_t i = 0; i < np; i++)
        if (fscanf(f, "%lf %lf %lf", &r->board[i].x, &r->board[i].y, &r->board[i].z) != 3)
            die("a board point");
    if (fscanf(f, " grid %d %d %lf", &r->grid[0], &r->grid[1], &r->spacing) != 3)
        r->grid[0] = 0;
    fclose(f);
    memcpy(r->given, r->cams, nc * sizeof *r->cams);
    memcpy(r->bodies0, r->bodies, nb * sizeof *r->bodies);
    const dltcal_rig rig = {nc, r->cams, nb, r->bodies, no, r->obs, NULL, r->outlier, L, np,
                            r->board};
    r->rig = rig;
}

/* The start as a model with mrcal's optimization_inputs (board rigs). */
static void write_start(const rig_file *r, const char *path)
{
    const unsigned *sizes = r->sizes;
    const dltcal_rig_board_solve s = {&r->rig, sizes, r->grid[0], r->grid[1], r->spacing, 1};
    char *inputs = NULL;
    dltcal_error err = {0};
    dltcal_model m;
    dltcal_file_batch b = {0};
    if (dltcal_optimization_inputs_rig(&s, &inputs, NULL, &err) != DLTCAL_OK ||
        dltcal_model_from_lens(&r->cams[0].lens, &r->cams[0].pose, sizes[0], sizes[1], &m,
                               NULL) != DLTCAL_OK ||
        dltcal_model_write_rig_batch(&b, path, &m, 0, inputs, NULL, &err) != DLTCAL_OK ||
        dltcal_file_batch_commit(&b, &err) != DLTCAL_OK)
        die(err.message[0] ? err.message : "cannot write the start");
    dltcal_model_free(&m);
    dltcal_free(inputs);
}

/* The start's state as text (see above). */
static void write_state(const rig_file *r, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        die("cannot write the state");
    for (size_t k = 0; k < r->rig.ncams; k++) {
        double R[3][3], rt[3];
        memcpy(R, r->cams[k].pose.R, sizeof R);
        dltcal_matrix_to_rodrigues(R, rt);
        fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g\n", rt[0], rt[1], rt[2],
                r->cams[k].pose.t[0], r->cams[k].pose.t[1], r->cams[k].pose.t[2]);
    }
    for (size_t b = 0; b < r->rig.nbodies; b++) {
        const double *x = r->bodies[b].x;
        fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g\n", x[0], x[1], x[2], x[3], x[4],
                x[5]);
    }
    fclose(f);
}

int main(int argc, char **argv)
{
    if (argc < 2)
        die("usage: bench-rig FILE [START.cameramodel]");
    rig_file r;
    read_rig(argv[1], &r);
    const size_t nc = r.rig.ncams;
    const size_t size = dltcal_rig_work_size(nc, nc * (6 + DLTCAL_NPARAMS), r.rig.nobs);
    void *work = malloc(size);
    if (!work)
        die("out of memory");
    double tstart = 1e300, trefine = 1e300;
    dltcal_rig_report rep;
    for (int rep_i = 0; rep_i < 3; rep_i++) {
        memcpy(r.cams, r.given, nc * sizeof *r.cams);
        memcpy(r.bodies, r.bodies0, r.rig.nbodies * sizeof *r.bodies);
        double t0 = now();
        if (dltcal_rig_start(&r.rig, work, size, &rep) != DLTCAL_OK)
            die("the start failed");
        const double t1 = now();
        if (rep_i == 0 && argc > 2 && strcmp(argv[2], "-") != 0)
            write_start(&r, argv[2]);
        if (rep_i == 0 && argc > 3)
            write_state(&r, argv[3]);
        t0 += now() - t1; /* the start written is not timed */
        const double t2 = now();
        dltcal_rig_options opt = {0};
        opt.max_iterations = 500;
        const int st = dltcal_rig_refine(&r.rig, &opt, work, size, &rep);
        const double t3 = now();
        if (st != DLTCAL_OK)
            die(dltcal_strerror(st));
        tstart = t1 - t0 < tstart ? t1 - t0 : tstart;
        trefine = t3 - t2 < trefine ? t3 - t2 : trefine;
    }
    printf("start %.9g\nrefine %.9g\nrms %.17g\niterations %d\n", tstart, trefine, rep.rms_px,
           rep.iterations);
    for (size_t k = 0; k < nc; k++) {
        double R[3][3], rt[3];
        memcpy(R, r.cams[k].pose.R, sizeof R);
        dltcal_matrix_to_rodrigues(R, rt);
        printf("camera %zu rt %.17g %.17g %.17g %.17g %.17g %.17g intrinsics", k, rt[0], rt[1],
               rt[2], r.cams[k].pose.t[0], r.cams[k].pose.t[1], r.cams[k].pose.t[2]);
        for (int j = 0; j < dltcal_lensmodel_nparams(r.cams[k].lens.lensmodel); j++)
            printf(" %.17g", r.cams[k].lens.p[j]);
        printf("\n");
    }
    free(work);
    return 0;
}
