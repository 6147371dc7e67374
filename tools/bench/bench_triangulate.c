/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* bench_triangulate.c: dltcal_triangulate_batch on a rig written by
 * bench_triangulate.py (which times OpenCV and numpy on the same data).
 *
 *   bench-triangulate FILE: FILE holds ncams, npoints (as doubles), the
 *   ncams 3x4 P row-major, then npoints x ncams pixels (u v), point-major.
 * Prints "linear SECONDS" and "refined SECONDS" (best of 5, CPU time of
 * the process: the machine is shared, and waiting is not work) and writes
 * the refined points to FILE.out (raw doubles) for the answer check. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "dltcal.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double best_of(int linear, size_t nc, const dltcal_rig_camera *cams, size_t np,
                      const dltcal_point2 *q, dltcal_point3 *X)
{
    dltcal_triangulate_options opt = {0};
    opt.linear = linear;
    double best = 1e300;
    for (int rep = 0; rep < 5; rep++) {
        const double t0 = now();
        size_t failed;
        if (dltcal_triangulate_batch(nc, cams, np, q, &opt, X, NULL, &failed) != DLTCAL_OK ||
            failed) {
            fprintf(stderr, "bench-triangulate: %zu points failed\n", failed);
            exit(1);
        }
        const double dt = now() - t0;
        best = dt < best ? dt : best;
    }
    return best;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: bench-triangulate FILE\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "rb");
    double head[2];
    if (!f || fread(head, sizeof head, 1, f) != 1)
        return 2;
    const size_t nc = (size_t)head[0], np = (size_t)head[1];
    dltcal_rig_camera *cams = calloc(nc, sizeof *cams);
    dltcal_point2 *q = malloc(nc * np * sizeof *q);
    dltcal_point3 *X = malloc(np * sizeof *X);
    if (!cams || !q || !X)
        return 2;
    for (size_t i = 0; i < nc; i++)
        if (fread(&cams[i].P, sizeof cams[i].P, 1, f) != 1)
            return 2;
    if (fread(q, sizeof *q, nc * np, f) != nc * np)
        return 2;
    fclose(f);
    printf("linear %.9g\n", best_of(1, nc, cams, np, q, X));
    printf("refined %.9g\n", best_of(0, nc, cams, np, q, X));
    dltcal_triangulation *res = malloc(np * sizeof *res);
    double iterations = 0;
    if (res && dltcal_triangulate_batch(nc, cams, np, q, NULL, X, res, NULL) == DLTCAL_OK)
        for (size_t i = 0; i < np; i++)
            iterations += res[i].iterations;
    printf("iterations %.4g\n", iterations / (double)np);
    free(res);
    char out[4096];
    snprintf(out, sizeof out, "%s.out", argv[1]);
    f = fopen(out, "wb");
    if (!f || fwrite(X, sizeof *X, np, f) != np || fclose(f) != 0)
        return 2;
    free(cams);
    free(q);
    free(X);
    return 0;
}
