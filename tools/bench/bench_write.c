/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* bench_write.c: the cost of writing many models whole or not at all: one
 * dltcal_model_write each (a temporary file, its sync, its rename: what
 * dltcal calibrate --outdir did before) against one dltcal_file_batch
 * (every temporary, then one batch of syncs, the renames, one sync of the
 * folder), and both against the floor: the same bytes into the same
 * temporary files, renamed, with no sync at all (what the guarantee costs
 * is each one's time above the floor).
 *
 *   bench-write DIR [N]   N models (1000 by default) into DIR (made, and
 *                         emptied between runs), best of 3 each way,
 *                         alternating. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <fcntl.h>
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
        int st = batched ? dltcal_model_write_batch(&b, path, m, NULL, "bench", &err)
                         : dltcal_model_write(path, m, "bench", &err);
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

/* Seconds to write n copies of the bytes t (size) into dir as models,
 * each through a temporary file and a rename, with no sync; -1 on error. */
static double floor_run(const char *dir, long n, const char *t, size_t size)
{
    char path[4096], tmp[4096];
    empty(dir, n);
    const double t0 = now();
    for (long i = 0; i < n; i++) {
        snprintf(path, sizeof path, "%s/m%05ld.cameramodel", dir, i);
        snprintf(tmp, sizeof tmp, "%s/.m%05ld.cameramodel.tmp", dir, i);
        const int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL, 0666);
        if (fd < 0 || write(fd, t, size) != (ssize_t)size || close(fd) != 0 ||
            rename(tmp, path) != 0) {
            perror("bench-write");
            return -1;
        }
    }
    return now() - t0;
}

/* The bytes of model m as dltcal_model_write writes them, into *t (malloc);
 * their size, or 0 on error. */
static size_t model_bytes(const char *dir, const dltcal_model *m, char **t)
{
    char path[4096];
    dltcal_error err = {0};
    snprintf(path, sizeof path, "%s/one.cameramodel", dir);
    if (dltcal_model_write(path, m, "bench", &err) != DLTCAL_OK) {
        fprintf(stderr, "bench-write: %s\n", err.message);
        return 0;
    }
    FILE *f = fopen(path, "rb");
    *t = malloc(1 << 16);
    size_t size = f && *t ? fread(*t, 1, 1 << 16, f) : 0;
    if (f)
        fclose(f);
    unlink(path);
    return size;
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
    char *text = NULL;
    const size_t size = model_bytes(argv[1], &m, &text);
    if (size == 0)
        return 1;
    double best[3] = {1e300, 1e300, 1e300};
    for (int r = 0; r < REPS; r++)
        for (int way = 0; way < 3; way++) {
            const double t = way == 2 ? floor_run(argv[1], n, text, size)
                                      : run(argv[1], n, way, &m);
            if (t < 0)
                return 1;
            best[way] = t < best[way] ? t : best[way];
        }
    free(text);
    empty(argv[1], n);
    rmdir(argv[1]);
    const double each = 1e6 * (best[0] - best[2]) / n, batch = 1e6 * (best[1] - best[2]) / n;
    printf("writing %ld models (best of %d): one sync each %.3f s (%.0f us a model), "
           "one batch %.3f s (%.0f us a model), no sync at all %.3f s (%.0f us a model)\n",
           n, REPS, best[0], 1e6 * best[0] / n, best[1], 1e6 * best[1] / n, best[2],
           1e6 * best[2] / n);
    printf("what the whole-or-nothing guarantee costs above that: %.0f us a model with a "
           "sync each, %.0f us in one batch: %.1f times cheaper (%.1f times in all)\n",
           each, batch, each / batch, best[0] / best[1]);
    printf("target: the batch's guarantee at least 3 times cheaper than a sync per model: %s\n",
           each >= 3 * batch ? "met" : "NOT met");
    return 0;
}
