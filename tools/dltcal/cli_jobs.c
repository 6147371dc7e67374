/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cli_jobs.c: --jobs N, and independent items run on N threads. Each item
 * writes only its own results, so the output the caller prints afterwards
 * is the same for every N. */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <unistd.h>

#include "cli.h"

int cli_jobs_default(void)
{
    const long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > CLI_JOBS_MAX ? CLI_JOBS_MAX : (int)n;
}

int cli_jobs_option(const char *sub, const char *text, int *jobs)
{
    long k;
    if (cli_integer(sub, "--jobs", text, 1, CLI_JOBS_MAX, &k))
        return CLI_USAGE;
    *jobs = (int)k;
    return CLI_OK;
}

/* What the threads share: the next item, behind the lock. */
typedef struct {
    pthread_mutex_t lock;
    size_t next, n, grain;
    cli_job fn;
    void *ctx;
    const char *sub, *what;
} pool;

/* Take items [*begin, *end) (none left: 0); the progress shown by the
 * calling thread only (show), so that everything printed is the main
 * thread's. */
static int claim(pool *p, size_t *begin, size_t *end, int show)
{
    pthread_mutex_lock(&p->lock);
    *begin = p->next;
    *end = p->n - *begin < p->grain ? p->n : *begin + p->grain;
    p->next = *end;
    pthread_mutex_unlock(&p->lock);
    if (show && p->what && *begin < p->n)
        cli_progress(p->sub, *begin, p->n, p->what);
    return *begin < *end;
}

static void run_items(pool *p, int show)
{
    size_t begin, end;
    while (claim(p, &begin, &end, show))
        for (size_t i = begin; i < end; i++)
            p->fn(p->ctx, i);
}

static void *worker(void *arg)
{
    run_items(arg, 0);
    return NULL;
}

void cli_jobs_run(int jobs, size_t n, size_t grain, cli_job fn, void *ctx, const char *sub,
                  const char *what)
{
    pool p = {.next = 0, .n = n, .grain = grain ? grain : 1, .fn = fn, .ctx = ctx,
              .sub = sub, .what = what};
    pthread_t th[CLI_JOBS_MAX];
    int started = 0;
    const size_t chunks = (n + p.grain - 1) / p.grain;
    /* POSIX promises PTHREAD_MUTEX_INITIALIZER for static mutexes only:
     * this one is on the stack. A lock that cannot be made means no other
     * thread: the calling thread does every item alone. */
    const int locked = pthread_mutex_init(&p.lock, NULL) == 0;
    if (!locked) {
        for (size_t i = 0; i < n; i++) {
            if (what && i % p.grain == 0)
                cli_progress(sub, i, n, what);
            fn(ctx, i);
        }
        if (what)
            cli_progress_end();
        return;
    }
    /* the calling thread is one of the jobs; a thread that cannot be made
     * only means fewer */
    while (started + 1 < jobs && (size_t)started + 1 < chunks &&
           pthread_create(&th[started], NULL, worker, &p) == 0)
        started++;
    run_items(&p, 1);
    for (int i = 0; i < started; i++)
        pthread_join(th[i], NULL);
    pthread_mutex_destroy(&p.lock);
    if (what)
        cli_progress_end();
}
