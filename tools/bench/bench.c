/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* bench.c: dltcal's benchmark (make bench). Measures, in one run and side
 * by side:
 *   - dltcal_estimate, dltcal_calibrate and a straightforward full-matrix
 *     DLT (the 2n x 12 system built in memory and solved by dgesvd), for
 *     n from 6 to 10^6: time per call, points per second, their ratios and
 *     the agreement of the answers;
 *   - the memory each needs beyond its input (peak RSS growth in a fresh
 *     process) and the stack the library's calls use (a painted stack);
 *   - the built-in 12x12 solver (firmware builds) against dgesvd: time per
 *     solve and the largest difference of the null vectors over 10^4
 *     random systems, well and ill conditioned;
 *   - dltcal_estimate at 10^6 and 10^7 points, and what each of its passes
 *     costs (the moments, the depth pass; the residual pass a report
 *     adds), and the fixed cost of the solve: the 4x4 reduction against
 *     the 12x12 path.
 * Every time is CPU time; the peers are timed at their defaults and
 * matched (see speedup_target). Nothing here is a pass/fail test: the
 * machines are shared and noisy; make bench writes what this prints into
 * FIGURES.md. */
#define _GNU_SOURCE
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dltcal.h"
#include "dlt.h" /* the internal solvers, dltcal__svd12_builtin (src/) */

#include "lapack.h" /* the dgesvd_ prototype (src/) */

/* Seconds of CPU this thread has used: every time here is CPU time (the
 * machine is shared; waiting for a core is not work, and a call of tens
 * of milliseconds is often descheduled under load). Calls shorter than
 * its resolution are timed in batches. */
static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* A scene: a camera seen from random points in front of it (seeded). */
static uint64_t rng_state = 0x2545f4914f6cdd1dull;
static double uniform(double lo, double hi)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return lo + (hi - lo) * ((double)(rng_state >> 11) * 0x1.0p-53);
}

static void make_scene_noise(size_t n, dltcal_point3 *world, dltcal_point2 *image,
                             dltcal_camera *cam, double noise);

static void make_scene(size_t n, dltcal_point3 *world, dltcal_point2 *image,
                       dltcal_camera *cam)
{
    make_scene_noise(n, world, image, cam, 1);
}

/* A scene with noise times 0.5 px of noise (0: none). */
static void make_scene_noise(size_t n, dltcal_point3 *world, dltcal_point2 *image,
                             dltcal_camera *cam, double noise)
{
    memset(cam, 0, sizeof *cam);
    cam->fx = 1400;
    cam->fy = 1390;
    cam->cx = 960;
    cam->cy = 540;
    const double a = 0.3, b = -0.5; /* a tilted, turned camera */
    double ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b);
    double R[3][3] = {{cb, 0, sb}, {sa * sb, ca, -sa * cb}, {-ca * sb, sa, ca * cb}};
    memcpy(cam->R, R, sizeof R);
    cam->t[0] = 0.4;
    cam->t[1] = -0.2;
    cam->t[2] = 3;
    for (size_t i = 0; i < n; i++) {
        double z = uniform(2, 6);
        double x = (uniform(0, 1919) - cam->cx) / cam->fx * z;
        double y = (uniform(0, 1079) - cam->cy) / cam->fy * z;
        double p[3] = {x - cam->t[0], y - cam->t[1], z - cam->t[2]};
        world[i].x = R[0][0] * p[0] + R[1][0] * p[1] + R[2][0] * p[2];
        world[i].y = R[0][1] * p[0] + R[1][1] * p[1] + R[2][1] * p[2];
        world[i].z = R[0][2] * p[0] + R[1][2] * p[1] + R[2][2] * p[2];
    }
    dltcal_project_world(cam, n, world, image);
    for (size_t i = 0; i < n; i++) { /* 0.5 px of noise */
        const double du = uniform(-0.866, 0.866), dv = uniform(-0.866, 0.866);
        image[i].u += noise * du;
        image[i].v += noise * dv;
    }
}

/* The straightforward DLT's buffers, when the caller keeps them (the
 * "matched" peer: what a program calling dgesvd in a loop would do, the
 * workspace asked for once): A (2n x 12), work, lwork. NULL: allocated and
 * the workspace queried on every call (dgesvd's own way, the "defaults"). */
typedef struct {
    double *A, *work;
    int lwork;
} full_ws;

/* The straightforward DLT: normalize, build the 2n x 12 matrix, dgesvd,
 * denormalize. Returns 0 or -1. */
static int full_dlt_ws(size_t n, const dltcal_point3 *world,
                       const dltcal_point2 *image, dltcal_projection *P,
                       const full_ws *ws_kept)
{
    double c[5] = {0}, sw = 0, si = 0;
    for (size_t i = 0; i < n; i++) {
        c[0] += world[i].x;
        c[1] += world[i].y;
        c[2] += world[i].z;
        c[3] += image[i].u;
        c[4] += image[i].v;
    }
    for (int k = 0; k < 5; k++)
        c[k] /= (double)n;
    for (size_t i = 0; i < n; i++) {
        double dx = world[i].x - c[0], dy = world[i].y - c[1], dz = world[i].z - c[2];
        double du = image[i].u - c[3], dv = image[i].v - c[4];
        sw += dx * dx + dy * dy + dz * dz;
        si += du * du + dv * dv;
    }
    double ws = sqrt(3.0) / sqrt(sw / (double)n), is = sqrt(2.0) / sqrt(si / (double)n);
    int m = (int)(2 * n), cols = 12, info = 0, one = 1;
    double *A = ws_kept ? ws_kept->A : malloc(sizeof(double) * (size_t)m * 12);
    if (!A)
        return -1;
    for (size_t i = 0; i < n; i++) { /* column-major */
        double h[4] = {ws * (world[i].x - c[0]), ws * (world[i].y - c[1]),
                       ws * (world[i].z - c[2]), 1};
        double u = is * (image[i].u - c[3]), v = is * (image[i].v - c[4]);
        for (int k = 0; k < 4; k++) {
            A[(size_t)k * m + 2 * i] = h[k];
            A[(size_t)(4 + k) * m + 2 * i] = 0;
            A[(size_t)(8 + k) * m + 2 * i] = -u * h[k];
            A[(size_t)k * m + 2 * i + 1] = 0;
            A[(size_t)(4 + k) * m + 2 * i + 1] = h[k];
            A[(size_t)(8 + k) * m + 2 * i + 1] = -v * h[k];
        }
    }
    double s[12], vt[144], u_unused[1], wq;
    int lwork = -1;
    double *work;
    if (ws_kept) {
        lwork = ws_kept->lwork;
        work = ws_kept->work;
    } else {
        dgesvd_("N", "A", &m, &cols, A, &m, s, u_unused, &one, vt, &cols, &wq, &lwork,
                &info, 1, 1);
        lwork = (int)wq;
        work = malloc(sizeof(double) * (size_t)lwork);
        if (!work) {
            free(A);
            return -1;
        }
    }
    dgesvd_("N", "A", &m, &cols, A, &m, s, u_unused, &one, vt, &cols, work, &lwork,
            &info, 1, 1);
    if (!ws_kept) {
        free(work);
        free(A);
    }
    if (info != 0)
        return -1;
    double pn[12];
    for (int k = 0; k < 12; k++)
        pn[k] = vt[11 + 12 * k]; /* the last row of V^T */
    /* P = U^-1 pn T */
    for (int r = 0; r < 3; r++) {
        double q[4];
        for (int k = 0; k < 3; k++)
            q[k] = pn[4 * r + k] * ws;
        q[3] = pn[4 * r + 3] - ws * (pn[4 * r] * c[0] + pn[4 * r + 1] * c[1] +
                                     pn[4 * r + 2] * c[2]);
        for (int k = 0; k < 4; k++)
            P->m[r][k] = q[k];
    }
    for (int k = 0; k < 4; k++) {
        P->m[0][k] = P->m[0][k] / is + c[3] * P->m[2][k];
        P->m[1][k] = P->m[1][k] / is + c[4] * P->m[2][k];
    }
    return 0;
}

static int full_dlt(size_t n, const dltcal_point3 *world, const dltcal_point2 *image,
                    dltcal_projection *P)
{
    return full_dlt_ws(n, world, image, P, NULL);
}

/* The buffers of full_dlt_ws for n points, the workspace queried once. */
static int full_ws_make(size_t n, full_ws *ws)
{
    int m = (int)(2 * n), cols = 12, info = 0, one = 1, lwork = -1;
    double s[12], vt[144], u_unused[1], wq;
    ws->A = malloc(sizeof(double) * (size_t)m * 12);
    if (!ws->A)
        return -1;
    dgesvd_("N", "A", &m, &cols, ws->A, &m, s, u_unused, &one, vt, &cols, &wq, &lwork,
            &info, 1, 1);
    ws->lwork = (int)wq;
    ws->work = malloc(sizeof(double) * (size_t)ws->lwork);
    return ws->work ? 0 : -1;
}

static void full_ws_free(full_ws *ws)
{
    free(ws->A);
    free(ws->work);
}

/* The largest difference of two projections, after scaling both to a unit
 * third row with a positive determinant; relative to the largest entry. */
static double proj_diff(const dltcal_projection *a, const dltcal_projection *b)
{
    dltcal_camera ca, cb;
    if (dltcal_decompose(a, &ca, NULL) != DLTCAL_OK ||
        dltcal_decompose(b, &cb, NULL) != DLTCAL_OK)
        return NAN;
    dltcal_projection A, B;
    dltcal_compose(&ca, &A);
    dltcal_compose(&cb, &B);
    double d = 0, m = 0;
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 4; k++) {
            d = fmax(d, fabs(A.m[r][k] - B.m[r][k]));
            m = fmax(m, fabs(A.m[r][k]));
        }
    return d / m;
}

enum { JOB_ESTIMATE, JOB_CALIBRATE, JOB_FULL, JOB_FULL_KEPT };

/* JOB_FULL_KEPT's buffers (full_ws_make for the n at hand). */
static full_ws kept_ws;

static int run_job(int job, size_t n, const dltcal_point3 *w,
                   const dltcal_point2 *q, dltcal_projection *P)
{
    dltcal_camera cam;
    switch (job) {
    case JOB_ESTIMATE:
        return dltcal_estimate(n, w, q, P, NULL);
    case JOB_CALIBRATE: {
        int st = dltcal_calibrate(n, w, q, NULL, &cam, NULL);
        dltcal_compose(&cam, P);
        return st;
    }
    case JOB_FULL_KEPT:
        return full_dlt_ws(n, w, q, P, &kept_ws);
    default:
        return full_dlt(n, w, q, P);
    }
}

/* Median seconds per call over repeats filling about `budget` seconds. */
static double time_job(int job, size_t n, const dltcal_point3 *w,
                       const dltcal_point2 *q, double budget)
{
    dltcal_projection P;
    double t0 = now();
    run_job(job, n, w, q, &P);
    double once = now() - t0;
    int reps = once > 0 ? (int)(budget / once) : 1000;
    if (reps < 3)
        reps = 3;
    if (reps > 2001)
        reps = 2001;
    int batch = 1;
    if (once < 1e-4) { /* time batches of tiny calls */
        batch = (int)(1e-4 / (once + 1e-9)) + 1;
        reps = reps / batch + 3;
        if (reps > 501)
            reps = 501;
    }
    double *t = malloc(sizeof(double) * (size_t)reps);
    for (int r = 0; r < reps; r++) {
        double a = now();
        for (int b = 0; b < batch; b++)
            run_job(job, n, w, q, &P);
        t[r] = (now() - a) / batch;
    }
    for (int i = 1; i < reps; i++) /* insertion sort: reps is small */
        for (int j = i; j > 0 && t[j] < t[j - 1]; j--) {
            double x = t[j];
            t[j] = t[j - 1];
            t[j - 1] = x;
        }
    double med = t[reps / 2];
    free(t);
    return med;
}

/* Peak RSS growth (bytes) of one call, in a fresh child process. */
static long rss_growth(int job, size_t n)
{
    int fd[2];
    if (pipe(fd) != 0)
        return -1;
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        dltcal_point3 *w = malloc(sizeof *w * n);
        dltcal_point2 *q = malloc(sizeof *q * n);
        dltcal_camera cam;
        make_scene(n, w, q, &cam);
        /* Warm the library and libc so that their first-call costs do not
         * count as growth, then measure. */
        dltcal_projection P;
        run_job(job, n < 100 ? n : 100, w, q, &P);
        struct rusage ru;
        getrusage(RUSAGE_SELF, &ru);
        long before = ru.ru_maxrss;
        run_job(job, n, w, q, &P);
        getrusage(RUSAGE_SELF, &ru);
        long growth = (ru.ru_maxrss - before) * 1024L;
        if (write(fd[1], &growth, sizeof growth) != sizeof growth)
            _exit(1);
        _exit(0);
    }
    close(fd[1]);
    long growth = -1;
    if (read(fd[0], &growth, sizeof growth) != sizeof growth)
        growth = -1;
    close(fd[0]);
    waitpid(pid, NULL, 0);
    return growth;
}

/* Stack used by one call: run it on a painted stack in a thread. */
typedef struct {
    int job;
    size_t n;
    const dltcal_point3 *w;
    const dltcal_point2 *q;
} stack_arg;

static void *stack_thread(void *p)
{
    stack_arg *a = p;
    dltcal_projection P;
    run_job(a->job, a->n, a->w, a->q, &P);
    return NULL;
}

static long stack_used(int job, size_t n, const dltcal_point3 *w,
                       const dltcal_point2 *q)
{
    const size_t size = 1 << 20;
    unsigned char *stack = aligned_alloc(4096, size);
    if (!stack)
        return -1;
    memset(stack, 0xA5, size);
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstack(&attr, stack, size);
    stack_arg a = {job, n, w, q};
    pthread_t th;
    long used = -1;
    if (pthread_create(&th, &attr, stack_thread, &a) == 0) {
        pthread_join(th, NULL);
        size_t i = 0;
        while (i < size && stack[i] == 0xA5)
            i++;
        used = (long)(size - i);
    }
    pthread_attr_destroy(&attr);
    free(stack);
    return used;
}

/* A 12x12 system U diag(s) V^T with s from 1 down to 10^-decades,
 * log-spaced, and U, V orthogonal (Gram-Schmidt on Gaussian columns). */
static double gaussian(void)
{
    double u1 = uniform(1e-300, 1), u2 = uniform(0, 1);
    return sqrt(-2 * log(u1)) * cos(6.283185307179586 * u2);
}

static void orthogonal(double Q[144])
{
    for (int j = 0; j < 12; j++) {
        for (int i = 0; i < 12; i++)
            Q[i * 12 + j] = gaussian();
        for (int k = 0; k < j; k++) {
            double d = 0;
            for (int i = 0; i < 12; i++)
                d += Q[i * 12 + j] * Q[i * 12 + k];
            for (int i = 0; i < 12; i++)
                Q[i * 12 + j] -= d * Q[i * 12 + k];
        }
        double nn = 0;
        for (int i = 0; i < 12; i++)
            nn += Q[i * 12 + j] * Q[i * 12 + j];
        for (int i = 0; i < 12; i++)
            Q[i * 12 + j] /= sqrt(nn);
    }
}

static void random_system(double decades, double a[144])
{
    double U[144], V[144], s[12];
    orthogonal(U);
    orthogonal(V);
    for (int k = 0; k < 12; k++)
        s[k] = pow(10, -decades * k / 11.0);
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) {
            double x = 0;
            for (int k = 0; k < 12; k++)
                x += U[i * 12 + k] * s[k] * V[j * 12 + k];
            a[i * 12 + j] = x;
        }
}

/* dgesvd on a row-major 12x12 (copied), the null vector out. */
static void dgesvd_null(const double a[144], double v[12])
{
    double at[144], vt[144], s[12], work[256], u[1];
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++)
            at[j * 12 + i] = a[i * 12 + j];
    int m = 12, one = 1, lwork = 256, info = 0;
    dgesvd_("N", "A", &m, &m, at, &m, s, u, &one, vt, &m, work, &lwork, &info, 1, 1);
    for (int k = 0; k < 12; k++)
        v[k] = vt[11 + 12 * k];
}

static void builtin_null(const double a[144], double v[12])
{
    double w[144], sv[12], vv[144];
    memcpy(w, a, sizeof w);
    dltcal__svd12_builtin(w, sv, vv);
    for (int k = 0; k < 12; k++)
        v[k] = vv[k * 12 + 11];
}

static void solver_bench(void)
{
    static const double decades[] = {0, 4, 8, 12};
    enum { SYSTEMS = 10000 };
    static double sys[SYSTEMS][144];
    printf("\nthe built-in 12x12 solver (one-sided Jacobi, firmware) against dgesvd,\n"
           "%d random systems per row (singular values from 1 to 10^-k):\n", SYSTEMS);
    printf("%6s | %12s %12s %7s | %14s\n", "k", "builtin", "dgesvd", "ratio",
           "largest |dv|");
    for (size_t d = 0; d < sizeof decades / sizeof decades[0]; d++) {
        for (int i = 0; i < SYSTEMS; i++) {
            if (decades[d] == 0)
                for (int k = 0; k < 144; k++)
                    sys[i][k] = gaussian(); /* plain Gaussian */
            else
                random_system(decades[d], sys[i]);
        }
        double worst = 0, vb[12], vr[12];
        for (int i = 0; i < SYSTEMS; i++) {
            builtin_null(sys[i], vb);
            dgesvd_null(sys[i], vr);
            double p = 0, m = 0;
            for (int k = 0; k < 12; k++) {
                p += (vb[k] - vr[k]) * (vb[k] - vr[k]);
                m += (vb[k] + vr[k]) * (vb[k] + vr[k]);
            }
            worst = fmax(worst, sqrt(fmin(p, m)));
        }
        double t0 = now();
        for (int i = 0; i < SYSTEMS; i++)
            builtin_null(sys[i], vb);
        double t1 = now();
        for (int i = 0; i < SYSTEMS; i++)
            dgesvd_null(sys[i], vr);
        double t2 = now();
        double tb = (t1 - t0) / SYSTEMS, tr = (t2 - t1) / SYSTEMS;
        if (decades[d] == 0)
            printf("%6s | %9.2f us %9.2f us %7.2f | %14.2e\n", "gauss", tb * 1e6,
                   tr * 1e6, tb / tr, worst);
        else
            printf("%6.0f | %9.2f us %9.2f us %7.2f | %14.2e\n", decades[d], tb * 1e6,
                   tr * 1e6, tb / tr, worst);
    }
}

static void human(double bytes, char *out, size_t len)
{
    if (bytes < 0)
        snprintf(out, len, "?");
    else if (bytes < 1024 * 1024)
        snprintf(out, len, "%.0f KiB", bytes / 1024);
    else
        snprintf(out, len, "%.1f MiB", bytes / (1024 * 1024));
}

/* best = min(best, the CPU seconds of stmt). */
#define BEST_OF(best, stmt)                                                  \
    do {                                                                     \
        double a_ = now();                                                   \
        stmt;                                                                \
        double t_ = now() - a_;                                              \
        (best) = t_ < (best) ? t_ : (best);                                  \
    } while (0)

/* The memory floor of a pass over the input: every double of world and
 * image read once and summed (eight independent sums: no arithmetic limit
 * near the memory's). */
static double read_sum(const double *a, size_t m)
{
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0;
    size_t i = 0;
    for (; i + 8 <= m; i += 8) {
        s0 += a[i];
        s1 += a[i + 1];
        s2 += a[i + 2];
        s3 += a[i + 3];
        s4 += a[i + 4];
        s5 += a[i + 5];
        s6 += a[i + 6];
        s7 += a[i + 7];
    }
    for (; i < m; i++)
        s0 += a[i];
    return s0 + s1 + s2 + s3 + s4 + s5 + s6 + s7;
}

static double read_floor(size_t n, const dltcal_point3 *w, const dltcal_point2 *q)
{
    return read_sum((const double *)w, 3 * n) + read_sum((const double *)q, 2 * n);
}

/* dltcal_estimate at 10^5, 10^6 and 10^7 points, and its passes one by
 * one: the least CPU time of 7 rounds, each round timing the call, every
 * pass once and the memory floor (read_floor: alternating, so that a
 * burst of load on the machine hits them all alike). Returns the worst
 * rate (points per second) at 10^6 and 10^7; *ratio10 (out) the call's
 * time over the floor's at 10^7. */
static double huge_bench(double *ratio10)
{
    static const size_t sizes[] = {100000, 1000000, 10000000};
    double worst = 1e300;
    *ratio10 = NAN;
    printf("\ndltcal_estimate at huge n (least CPU time of 7 rounds), its passes, and the "
           "memory floor\n(every byte of the input read once: 40 bytes a point):\n");
    printf("%9s | %9s %7s | %9s %9s %9s | %9s | %9s %6s\n", "n", "estimate", "Gpt/s",
           "moments", "depth", "rest", "residuals", "floor", "ratio");
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        size_t n = sizes[s];
        dltcal_point3 *w = malloc(sizeof *w * n);
        dltcal_point2 *q = malloc(sizeof *q * n);
        if (!w || !q) {
            printf("%9zu | (no memory)\n", n);
            free(w);
            free(q);
            continue;
        }
        dltcal_camera cam;
        make_scene(n, w, q, &cam);
        dltcal_projection P;
        dltcal__norm nm;
        dltcal__moments m;
        dltcal__residuals res;
        dltcal__dlt dlt;
        double te = 1e300, tm = 1e300, td = 1e300, tr = 1e300, tf = 1e300;
        int st = dltcal__dlt_run(n, w, q, &dlt, NULL, 0);
        nm = dlt.nm;
        volatile size_t behind = 0;
        volatile double sink = 0;
        for (int round = 0; round < 7; round++) {
            BEST_OF(te, dltcal_estimate(n, w, q, &P, NULL));
            BEST_OF(tm, dltcal__moments_sum(n, w, q, &nm, &m));
            BEST_OF(td, behind += dltcal__count_behind(n, w, &nm, dlt.pn));
            BEST_OF(tr, dltcal__residuals_sum(n, w, q, &nm, dlt.pn, &res, NULL));
            BEST_OF(tf, sink += read_floor(n, w, q));
        }
        printf("%9zu | %6.2f ms %7.3f | %6.2f ms %6.2f ms %6.2f ms | %6.2f ms | %6.2f ms %6.2f%s\n",
               n, te * 1e3, n / te / 1e9, tm * 1e3, td * 1e3, (te - tm) * 1e3, tr * 1e3,
               tf * 1e3, te / tf, st == DLTCAL_OK ? "" : "  (failed)");
        if (n >= 1000000)
            worst = n / te < worst ? n / te : worst;
        if (n == 10000000)
            *ratio10 = te / tf;
        free(w);
        free(q);
    }
    printf("(rest: the call less its moments pass; the depth pass runs only where the box "
           "of the points does not prove them in front)\n");
    return worst;
}

/* The fixed cost of the solve, from the moments: the 4x4 reduction with
 * its verdict against the 12x12 spectrum (Cholesky root and dgesvd). */
static void solve_bench(void)
{
    dltcal_point3 w[1000];
    dltcal_point2 q[1000];
    dltcal_camera cam;
    make_scene(1000, w, q, &cam);
    dltcal__norm nm;
    dltcal__normalize_exact(1000, w, q, &nm);
    dltcal__moments m;
    dltcal__moments_sum(1000, w, q, &nm, &m);
    enum { REPS = 20000 };
    double pn[12], lambda, sv[12], v[144];
    volatile int sink = 0;
    double t0 = now();
    for (int r = 0; r < REPS; r++) {
        sink += dltcal__reduced_null(&m, pn, &lambda);
        sink += dltcal__reduced_one_below(&m, 16 * lambda, pn);
    }
    double t1 = now();
    for (int r = 0; r < REPS; r++)
        sink += dltcal__dlt_spectrum(&m, sv, v);
    double t2 = now();
    printf("\nthe solve from the moments (n = 1000): 4x4 reduction and its verdict %.2f us, "
           "12x12 root and dgesvd %.2f us (%.1fx)\n", (t1 - t0) / REPS * 1e6,
           (t2 - t1) / REPS * 1e6, (t2 - t1) / (t1 - t0));
}

#define cpu_now now

/* The median CPU time of reps calls of job. */
static double cpu_time_job(int job, size_t n, const dltcal_point3 *w,
                           const dltcal_point2 *q, int reps)
{
    double t[31];
    dltcal_projection P;
    for (int r = 0; r < reps; r++) {
        const double a = cpu_now();
        run_job(job, n, w, q, &P);
        t[r] = cpu_now() - a;
    }
    for (int i = 1; i < reps; i++)
        for (int j = i; j > 0 && t[j] < t[j - 1]; j--) {
            const double x = t[j];
            t[j] = t[j - 1];
            t[j - 1] = x;
        }
    return t[reps / 2];
}

/* The pinhole refinement's target: dltcal_calibrate at n = 10^5 (no report,
 * so no sigmas) within 20 times dltcal_estimate's time, both timed here in
 * turn in CPU time (medians of 15 calls; the spread: the lowest and highest
 * ratio of 5 rounds). */
static void refine_target(void)
{
    const size_t n = 100000;
    dltcal_point3 *w = malloc(sizeof *w * n);
    dltcal_point2 *q = malloc(sizeof *q * n);
    dltcal_camera cam;
    dltcal_report rep;
    make_scene(n, w, q, &cam);
    double lo = 1e300, hi = 0, te = 0, tc = 0;
    for (int round = 0; round < 5; round++) {
        const double e = cpu_time_job(JOB_ESTIMATE, n, w, q, 15);
        const double c = cpu_time_job(JOB_CALIBRATE, n, w, q, 15);
        lo = fmin(lo, c / e);
        hi = fmax(hi, c / e);
        te += e / 5;
        tc += c / 5;
    }
    dltcal_calibrate(n, w, q, NULL, &cam, &rep);
    printf("  dltcal_calibrate at n = 10^5: %.1f ms of CPU, %.1fx dltcal_estimate's %.2f ms "
           "(%.1f-%.1fx over 5 rounds; %d iterations; target <= 20x): %s\n",
           tc * 1e3, tc / te, te * 1e3, lo, hi, rep.iterations,
           tc / te <= 20 ? "met" : "NOT met");
    free(w);
    free(q);
}

/* CPU seconds per call of job over a batch of calls (the thread's clock
 * is a system call: too coarse for one call of a few microseconds). */
static double cpu_per_call(int job, size_t n, const dltcal_point3 *w,
                           const dltcal_point2 *q, int batch)
{
    dltcal_projection P;
    const double a = cpu_now();
    for (int b = 0; b < batch; b++)
        run_job(job, n, w, q, &P);
    return (cpu_now() - a) / batch;
}

static void sort_up(double *r, int k)
{
    for (int i = 1; i < k; i++)
        for (int j = i; j > 0 && r[j] < r[j - 1]; j--) {
            const double x = r[j];
            r[j] = r[j - 1];
            r[j - 1] = x;
        }
}

/* A speed-up target of dltcal_estimate over the full 2n x 12 dgesvd at n
 * points, measured side by side in CPU time on `scenes` scenes of their
 * own (seeded; the stream of the other scenes is kept), noise times 0.5 px
 * of noise (0: none): on each, 3 rounds alternating a batch of about 1 ms
 * of each method, the least per call of each. The peer at its defaults
 * (dgesvd's workspace queried and the buffers allocated per call, as a
 * caller of LAPACK does) and matched (both once, outside the timed
 * region: only the build of the matrix and the solve timed). Prints the
 * worst, median and best ratio over the scenes for both, how many scenes
 * are below the target, and the rounds' spread (the largest ratio of a
 * method's slowest round to its fastest, over the scenes); the target is
 * on every scene (worst) or the median (all 0), against the matched peer. */
static void speedup_target(size_t n, int scenes, double noise, double target, int all)
{
    const uint64_t kept = rng_state;
    dltcal_point3 *w = malloc(sizeof *w * n);
    dltcal_point2 *q = malloc(sizeof *q * n);
    double *rd = malloc(sizeof *rd * (size_t)scenes), *rk = malloc(sizeof *rk * (size_t)scenes);
    double spread = 1;
    if (!w || !q || !rd || !rk || full_ws_make(n, &kept_ws) != 0) {
        printf("  (no memory)\n");
        return;
    }
    for (int k = 0; k < scenes; k++) {
        dltcal_camera cam;
        rng_state = (0x9e3779b97f4a7c15ull ^ n) + (uint64_t)k + (noise == 0 ? 7777 : 0);
        make_scene_noise(n, w, q, &cam, noise);
        const int be = (int)(1e-3 / cpu_per_call(JOB_ESTIMATE, n, w, q, 10)) + 1;
        const int bf = (int)(1e-3 / cpu_per_call(JOB_FULL, n, w, q, 3)) + 1;
        const int bk = (int)(1e-3 / cpu_per_call(JOB_FULL_KEPT, n, w, q, 3)) + 1;
        double t[3][2] = {{1e300, 0}, {1e300, 0}, {1e300, 0}};
        for (int round = 0; round < 3; round++) {
            const double e = cpu_per_call(JOB_ESTIMATE, n, w, q, be);
            const double f = cpu_per_call(JOB_FULL, n, w, q, bf);
            const double g = cpu_per_call(JOB_FULL_KEPT, n, w, q, bk);
            const double x[3] = {e, f, g};
            for (int j = 0; j < 3; j++) {
                t[j][0] = fmin(t[j][0], x[j]);
                t[j][1] = fmax(t[j][1], x[j]);
            }
        }
        for (int j = 0; j < 3; j++)
            spread = fmax(spread, t[j][1] / t[j][0]);
        rd[k] = t[1][0] / t[0][0];
        rk[k] = t[2][0] / t[0][0];
    }
    full_ws_free(&kept_ws);
    rng_state = kept;
    int below = 0;
    for (int k = 0; k < scenes; k++)
        below += rk[k] < target;
    sort_up(rd, scenes);
    sort_up(rk, scenes);
    const double got = all ? rk[0] : rk[scenes / 2];
    printf("  dltcal_estimate vs full dgesvd at n = %zu, %s, %d scenes: %.1fx worst, %.1fx "
           "median, %.1fx best (defaults: %.1fx, %.1fx, %.1fx); %d below %gx; rounds within "
           "%.2f; target >= %gx on %s scene (matched): %s\n",
           n, noise == 0 ? "noise-free" : "0.5 px", scenes, rk[0], rk[scenes / 2],
           rk[scenes - 1], rd[0], rd[scenes / 2], rd[scenes - 1], below, target, spread,
           target, all ? "every" : "the median", got >= target ? "met" : "NOT met");
    free(w);
    free(q);
    free(rd);
    free(rk);
}

static void huge_target(double rate, double ratio10)
{
    printf("  dltcal_estimate at n = 10^6 and 10^7: %.2f billion points/s at worst "
           "(target >= 0.4): %s\n", rate / 1e9, rate >= 0.4e9 ? "met" : "NOT met");
    printf("  dltcal_estimate at n = 10^7 from memory: %.2f times the memory floor "
           "(target <= 2): %s\n", ratio10, ratio10 <= 2 ? "met" : "NOT met");
}

int main(void)
{
    static const size_t sizes[] = {6, 100, 1000, 10000, 100000, 1000000};
    double ratio10;
    if (getenv("DLTCAL_BENCH_HUGE")) { /* only the huge-n table and its target */
        double rate = huge_bench(&ratio10);
        huge_target(rate, ratio10);
        return 0;
    }
    const int quick = getenv("DLTCAL_BENCH_QUICK") && !strcmp(getenv("DLTCAL_BENCH_QUICK"), "1");
    const size_t nsizes = sizeof sizes / sizeof sizes[0];
    double worst_rate = 1e300;

    printf("dltcal %s benchmark: one core, median CPU time per call, 0.5 px noise\n\n",
           dltcal_version());
    printf("%8s | %11s %9s | %11s | %11s %9s | %7s | %9s\n", "n", "estimate",
           "Mpt/s", "calibrate", "full dgesvd", "Mpt/s", "full/est", "|dP|/|P|");
    for (size_t s = 0; s < nsizes; s++) {
        size_t n = sizes[s];
        dltcal_point3 *w = malloc(sizeof *w * n);
        dltcal_point2 *q = malloc(sizeof *q * n);
        dltcal_camera cam;
        make_scene(n, w, q, &cam);
        double budget = n >= 1000000 ? 1.5 : 0.4;
        double te = time_job(JOB_ESTIMATE, n, w, q, budget);
        double tc = time_job(JOB_CALIBRATE, n, w, q, budget);
        double tf = time_job(JOB_FULL, n, w, q, budget);
        dltcal_projection Pe, Pf;
        int st = run_job(JOB_ESTIMATE, n, w, q, &Pe);
        int sf = run_job(JOB_FULL, n, w, q, &Pf);
        double diff = (st == DLTCAL_OK && sf == 0) ? proj_diff(&Pe, &Pf) : NAN;
        printf("%8zu | %8.1f us %9.1f | %8.1f us | %8.1f us %9.1f | %7.1f | %9.1e%s\n", n,
               te * 1e6, n / te / 1e6, tc * 1e6, tf * 1e6, n / tf / 1e6, tf / te, diff,
               st == DLTCAL_OK ? "" : "  (estimate failed)");
        if (n >= 100000 && n / te < worst_rate)
            worst_rate = n / te;
        free(w);
        free(q);
    }

    printf("\nmemory beyond the input (peak RSS growth of one call, fresh process),\n"
           "and stack used by the library's calls:\n");
    printf("%8s | %10s %10s %10s | %12s %12s\n", "n", "estimate", "calibrate",
           "full", "stack est", "stack calib");
    for (size_t s = 0; s < nsizes; s++) {
        size_t n = sizes[s];
        char a[32], b[32], c[32];
        human((double)rss_growth(JOB_ESTIMATE, n), a, sizeof a);
        human((double)rss_growth(JOB_CALIBRATE, n), b, sizeof b);
        human((double)rss_growth(JOB_FULL, n), c, sizeof c);
        dltcal_point3 *w = malloc(sizeof *w * n);
        dltcal_point2 *q = malloc(sizeof *q * n);
        dltcal_camera cam;
        make_scene(n, w, q, &cam);
        long se = stack_used(JOB_ESTIMATE, n, w, q);
        long sc = stack_used(JOB_CALIBRATE, n, w, q);
        printf("%8zu | %10s %10s %10s | %9ld B %9ld B\n", n, a, b, c, se, sc);
        free(w);
        free(q);
    }

    solver_bench();
    solve_bench();
    double huge_rate = huge_bench(&ratio10);

    printf("\ntargets:\n");
    const int scenes = quick ? 16 : 64;
    for (int noise = 0; noise < 2; noise++) {
        speedup_target(6, scenes, noise, 2, 1);
        speedup_target(8, scenes, noise, 2, 1);
        speedup_target(20, scenes, noise, 2, 1);
    }
    speedup_target(1000, 9, 1, 30, 0);
    printf("  dltcal_estimate at n >= 10^5: %.2f billion points/s at worst "
           "(target >= 0.2): %s\n",
           worst_rate / 1e9, worst_rate >= 0.2e9 ? "met" : "NOT met");
    huge_target(huge_rate, ratio10);
    refine_target();
    return 0;
}
