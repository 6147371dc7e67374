/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* bench_write.c: the cost of writing many models whole or not at all: one
 * dltcal_model_write each (a temporary file, its sync, its rename: what
 * dltcal calibrate --outdir did before) against one dltcal_file_batch
 * (every temporary, then one batch of syncs, the renames, one sync of the
 * folder).
 *
 *   bench-write DIR [N]   N models (1000 by default) into DIR (made, and
 *                         emptied between runs), best of 3 each way,
 *                         alternating. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "dltcal_workflow.h"

#define REPS 3

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void empty(const char *dir, long n)
{
    char path[4096];
    for (long i = 0; i < n; i++) {
        snprintf(path, sizeof path, "%s/m%05ld.cameramodel", dir, i);
        unlink(path);
    }
}

/* Seconds to write n models into dir, batched or one by one; -1 on error. */
static double run(const char *dir, long n, int batched, const dltcal_model *m)
{
    char path[4096];
    dltcal_error err = {0};
    dltcal_file_batch b = {0};
    empty(dir, n);
    const double t0 = now();
    for (long i = 0; i < n; i++) {
        snprintf(path, sizeof path, "%s/m%05ld.cameramodel", dir, i);
        int st = batched ? dltcal_model_write_batch(&b, m, NULL, path, "bench", &err)
                         : dltcal_model_write(m, path, "bench", &err);
        if (st != DLTCAL_OK) {
            fprintf(stderr, "bench-write: %s\n", err.message);
            return -1;
        }
    }
    if (batched && dltcal_file_batch_commit(&b, &err) != DLTCAL_OK) {
        fprintf(stderr, "bench-write: %s\n", err.message);
        return -1;
    }
    return now() - t0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench-write DIR [N]\n");
        return 2;
    }
    const long n = argc > 2 ? atol(argv[2]) : 1000;
    mkdir(argv[1], 0777);
    double intr[8] = {1000, 1001, 640, 480, -0.1, 0.01, 1e-4, 2e-4};
    dltcal_model m = {0};
    strcpy(m.lensmodel, "LENSMODEL_OPENCV4");
    m.nintrinsics = 8;
    m.intrinsics = intr;
    m.extrinsics[0] = 0.1;
    m.extrinsics[5] = 3;
    m.imagersize[0] = 1280;
    m.imagersize[1] = 960;
    double best[2] = {1e300, 1e300};
    for (int r = 0; r < REPS; r++)
        for (int batched = 0; batched < 2; batched++) {
            const double t = run(argv[1], n, batched, &m);
            if (t < 0)
                return 1;
            best[batched] = t < best[batched] ? t : best[batched];
        }
    empty(argv[1], n);
    rmdir(argv[1]);
    printf("writing %ld models (best of %d): one sync each %.3f s (%.0f us a model), "
           "one batch %.3f s (%.0f us a model): %.1f times cheaper\n",
           n, REPS, best[0], 1e6 * best[0] / n, best[1], 1e6 * best[1] / n,
           best[0] / best[1]);
    printf("target: the batch at least 3 times cheaper than a sync per model: %s\n",
           best[0] >= 3 * best[1] ? "met" : "NOT met");
    return 0;
}
