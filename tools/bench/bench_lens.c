/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* bench_lens.c: the lens calibration's side of the refinement benchmark
 * (tools/bench/bench_lens.py runs it beside mrcal's optimizer and OpenCV's
 * calibrateCamera on the same data).
 *
 *   bench-lens POINTS NVIEWS MODEL REPEATS [planar|pinhole]
 *
 * With "planar" the points are on boards (z = 0) and the calibration is
 * dltcal_calibrate_planar; the start lines are then not printed. With
 * "pinhole" (one view, MODEL LENSMODEL_PINHOLE) the job timed is
 * dltcal_calibrate without a report (the DLT and the pinhole refinement).
 * POINTS: binary doubles, per point: view X Y Z u v (view as a double).
 * Prints, one per line:
 *   start fx fy cx cy                the start dltcal derives (DLT means)
 *   pose j r00 .. r22 t0 t1 t2      each view's start pose (its DLT)
 *   time SECONDS                    the best of REPEATS full calibrations
 *                                   (CPU time)
 *   result p0 .. p(np-1)            the calibrated intrinsics, %.17g
 *   rms PX iterations N
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dltcal.h"

/* CPU seconds of the process (the machine is shared: waiting for a core
 * is not work; bench-lens runs on one thread). */
static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* dltcal_calibrate on one view, as the lens calibration reports it (the
 * iterations of a second call, with a report: the timed one has none). */
static int calibrate_pinhole(const dltcal_lens_view *v, dltcal_lens *lens,
                             dltcal_lens_report *rep)
{
    dltcal_camera cam;
    dltcal_pose pose;
    int st = dltcal_calibrate(v->n, v->world, v->image, NULL, &cam, NULL);
    if (st == DLTCAL_OK)
        st = dltcal_lens_from_camera(&cam, lens, &pose);
    memset(rep, 0, sizeof *rep);
    return st;
}

int main(int argc, char **argv)
{
    if (argc != 5 && !(argc == 6 && (strcmp(argv[5], "planar") == 0 ||
                                     strcmp(argv[5], "pinhole") == 0))) {
        fprintf(stderr, "usage: bench-lens POINTS NVIEWS MODEL REPEATS [planar|pinhole]\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "rb");
    if (!f) {
        perror(argv[1]);
        return 2;
    }
    fseek(f, 0, SEEK_END);
    const size_t n = (size_t)ftell(f) / (6 * sizeof(double));
    rewind(f);
    double *raw = malloc(n * 6 * sizeof *raw);
    if (!raw || fread(raw, 6 * sizeof *raw, n, f) != n) {
        fprintf(stderr, "bench-lens: cannot read %s\n", argv[1]);
        return 2;
    }
    fclose(f);
    const size_t nv = (size_t)atoi(argv[2]);
    dltcal_lensmodel model;
    if (nv < 1 || nv > 64 || dltcal_lensmodel_from_name(argv[3], &model) != DLTCAL_OK) {
        fprintf(stderr, "bench-lens: bad NVIEWS or MODEL\n");
        return 2;
    }
    const int repeats = atoi(argv[4]);
    dltcal_point3 *world = malloc(n * sizeof *world);
    dltcal_point2 *image = malloc(n * sizeof *image);
    dltcal_lens_view *views = calloc(nv, sizeof *views);
    if (!world || !image || !views)
        return 2;
    /* The points are grouped by view, in order. */
    size_t start[65] = {0};
    for (size_t i = 0; i < n; i++) {
        const size_t j = (size_t)raw[6 * i];
        world[i].x = raw[6 * i + 1];
        world[i].y = raw[6 * i + 2];
        world[i].z = raw[6 * i + 3];
        image[i].u = raw[6 * i + 4];
        image[i].v = raw[6 * i + 5];
        if (j < nv)
            start[j + 1] = i + 1;
    }
    for (size_t j = 0; j < nv; j++) {
        views[j].world = world + start[j];
        views[j].image = image + start[j];
        views[j].n = start[j + 1] - start[j];
    }

    /* The start, as dltcal makes it: each view's DLT, the mean K. */
    const int planar = argc == 6 && strcmp(argv[5], "planar") == 0;
    const int pinhole = argc == 6 && !planar;
    double k[4] = {0, 0, 0, 0};
    for (size_t j = 0; j < nv && !planar; j++) {
        dltcal_camera cam;
        dltcal_options o = {0};
        o.no_refine = 1;
        if (dltcal_calibrate(views[j].n, views[j].world, views[j].image, &o, &cam, NULL) !=
            DLTCAL_OK) {
            fprintf(stderr, "bench-lens: view %zu: no DLT\n", j);
            return 1;
        }
        const double w = (double)views[j].n / (double)n;
        k[0] += w * cam.fx;
        k[1] += w * cam.fy;
        k[2] += w * cam.cx;
        k[3] += w * cam.cy;
        printf("pose %zu", j);
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                printf(" %.17g", cam.R[a][b]);
        printf(" %.17g %.17g %.17g\n", cam.t[0], cam.t[1], cam.t[2]);
    }
    if (!planar)
        printf("start %.17g %.17g %.17g %.17g\n", k[0], k[1], k[2], k[3]);

    dltcal_lens_options opt = {0};
    opt.lensmodel = model;
    dltcal_lens lens;
    dltcal_lens_report rep;
    double best = 1e30;
    for (int r = 0; r < repeats; r++) {
        const double t0 = now();
        const int st = pinhole  ? calibrate_pinhole(&views[0], &lens, &rep)
                       : planar ? dltcal_calibrate_planar(nv, views, &opt, &lens, &rep)
                                : dltcal_calibrate_lens(nv, views, &opt, &lens, &rep);
        const double dt = now() - t0;
        if (st != DLTCAL_OK) {
            fprintf(stderr, "bench-lens: %s\n", dltcal_strerror(st));
            return 1;
        }
        if (dt < best)
            best = dt;
    }
    printf("time %.9g\n", best);
    printf("result");
    for (int j = 0; j < dltcal_lensmodel_nparams(model); j++)
        printf(" %.17g", lens.p[j]);
    if (pinhole) {
        dltcal_camera cam;
        dltcal_report r;
        dltcal_calibrate(views[0].n, views[0].world, views[0].image, NULL, &cam, &r);
        rep.rms_px = r.rms_px;
        rep.iterations = r.iterations;
    }
    printf("\nrms %.17g iterations %d\n", rep.rms_px, rep.iterations);
    free(raw);
    free(world);
    free(image);
    free(views);
    return 0;
}
