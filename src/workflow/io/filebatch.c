/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* filebatch.c: many files written together, whole or not at all: every
 * temporary file written, then all synced at once, renamed, and each
 * folder synced once. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/io.h"

/* fsyncs at once: the file system then commits them together (measured
 * here on ext4, 1000 files: 8 threads 10 to 20 times faster than one). */
#ifndef DLTCAL__SYNC_THREADS
#define DLTCAL__SYNC_THREADS 8
#endif

void dltcal_file_batch_abort(dltcal_file_batch *b)
{
    for (size_t i = 0; i < b->n; i++) {
        if (b->temp[i])
            unlink(b->temp[i]);
        free(b->temp[i]);
        free(b->target[i]);
    }
    free(b->temp);
    free(b->target);
    memset(b, 0, sizeof *b);
}

int dltcal_file_batch_add(dltcal_file_batch *b, const char *path, const void *data,
                          size_t size, dltcal_error *err)
{
    if (!b || !path || (!data && size)) {
        if (b)
            dltcal_file_batch_abort(b);
        return dltcal__fail(err, DLTCAL_EINVAL, "file", 0, "invalid argument");
    }
    if (strcmp(path, "-") == 0)
        return dltcal__file_stdout(data, size, err);
    size_t cap = b->cap, cap2 = b->cap;
    char target[PATH_MAX], *tmp = NULL, *copy = NULL;
    int st = dltcal__reserve((void **)&b->temp, &cap, b->n + 1, sizeof *b->temp) == 0 &&
                     dltcal__reserve((void **)&b->target, &cap2, b->n + 1,
                                     sizeof *b->target) == 0
                 ? DLTCAL_OK
                 : dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    b->cap = cap < cap2 ? cap : cap2;
    if (st == DLTCAL_OK)
        st = dltcal__file_stage(path, data, size, 0, &tmp, target, err);
    if (st == DLTCAL_OK && !(copy = dltcal__strdup(target))) {
        unlink(tmp);
        st = dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    }
    if (st != DLTCAL_OK) {
        free(tmp);
        dltcal_file_batch_abort(b);
        return st;
    }
    b->temp[b->n] = tmp;
    b->target[b->n++] = copy;
    return DLTCAL_OK;
}

int dltcal_file_batch_merge(dltcal_file_batch *b, dltcal_file_batch *from,
                            dltcal_error *err)
{
    if (!b || !from || b == from) {
        if (b)
            dltcal_file_batch_abort(b);
        if (from && from != b)
            dltcal_file_batch_abort(from);
        return dltcal__fail(err, DLTCAL_EINVAL, "file", 0, "invalid argument");
    }
    size_t cap = b->cap, cap2 = b->cap;
    if (dltcal__reserve((void **)&b->temp, &cap, b->n + from->n, sizeof *b->temp) != 0 ||
        dltcal__reserve((void **)&b->target, &cap2, b->n + from->n, sizeof *b->target) != 0) {
        const int st = dltcal__fail(err, DLTCAL_ENOMEM, from->n ? from->target[0] : "file", 0,
                                    "out of memory");
        b->cap = cap < cap2 ? cap : cap2;
        dltcal_file_batch_abort(from);
        dltcal_file_batch_abort(b);
        return st;
    }
    b->cap = cap < cap2 ? cap : cap2;
    for (size_t i = 0; i < from->n; i++) {
        b->temp[b->n] = from->temp[i];
        b->target[b->n++] = from->target[i];
    }
    free(from->temp);
    free(from->target);
    memset(from, 0, sizeof *from);
    return DLTCAL_OK;
}

/* The syncs, shared by the threads: the next file, each one's errno. */
typedef struct {
    pthread_mutex_t lock;
    const dltcal_file_batch *b;
    size_t next;
    int *errs; /* [n]: 0 or why file i could not be synced */
} syncs;

/* Sync file i of s's batch into s->errs[i]. */
static void sync_one(syncs *s, size_t i)
{
    const int fd = open(s->b->temp[i], O_RDONLY);
    int e = fd < 0 || fsync(fd) != 0 ? errno : 0;
    if (fd >= 0 && close(fd) != 0 && !e)
        e = errno;
    s->errs[i] = e;
}

static void *sync_worker(void *arg)
{
    syncs *s = arg;
    for (;;) {
        pthread_mutex_lock(&s->lock);
        const size_t i = s->next++;
        pthread_mutex_unlock(&s->lock);
        if (i >= s->b->n)
            return NULL;
        sync_one(s, i);
    }
}

/* Every file on the calling thread (no lock could be made). */
static void sync_alone(syncs *s)
{
    for (size_t i = 0; i < s->b->n; i++)
        sync_one(s, i);
}

/* Sync every temporary file of b. Returns DLTCAL_OK, or the first failure
 * in b's order. */
static int sync_all(const dltcal_file_batch *b, dltcal_error *err)
{
    syncs s = {.b = b, .next = 0, .errs = calloc(b->n ? b->n : 1, sizeof(int))};
    if (!s.errs)
        return dltcal__fail(err, DLTCAL_ENOMEM, b->target[0], 0, "out of memory");
    /* not PTHREAD_MUTEX_INITIALIZER (for static mutexes only); without a
     * lock, the calling thread syncs every file alone */
    const int locked = pthread_mutex_init(&s.lock, NULL) == 0;
    pthread_t th[DLTCAL__SYNC_THREADS];
    int started = 0;
    while (locked && started + 1 < DLTCAL__SYNC_THREADS && (size_t)started + 1 < b->n &&
           pthread_create(&th[started], NULL, sync_worker, &s) == 0)
        started++;
    if (locked) {
        sync_worker(&s);
        for (int i = 0; i < started; i++)
            pthread_join(th[i], NULL);
        pthread_mutex_destroy(&s.lock);
    } else {
        sync_alone(&s);
    }
    int st = DLTCAL_OK;
    for (size_t i = 0; st == DLTCAL_OK && i < b->n; i++)
        if (s.errs[i])
            st = dltcal__fail(err, DLTCAL_EIO, b->target[i], 0, "cannot write: %s",
                              strerror(s.errs[i]));
    free(s.errs);
    return st;
}

/* The length of path's folder part ("a/b/c": 3; "c": 0). */
static size_t folder_len(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? (size_t)(slash - path) : 0;
}

/* 1 if targets i and j are in one folder. */
static int same_folder(const dltcal_file_batch *b, size_t i, size_t j)
{
    const size_t n = folder_len(b->target[i]);
    return folder_len(b->target[j]) == n && memcmp(b->target[i], b->target[j], n) == 0;
}

/* Sync the folder of target i. Returns 0 or an errno. */
static int sync_folder(const dltcal_file_batch *b, size_t i)
{
    const char *t = b->target[i];
    const size_t n = folder_len(t);
    char dir[PATH_MAX];
    if (n == 0)
        strcpy(dir, t[0] == '/' ? "/" : ".");
    else
        memcpy(dir, t, n), dir[n] = 0;
    const int fd = open(dir, O_RDONLY);
    /* some file systems cannot sync a folder (EINVAL): the renames are
     * then as durable as they can make them */
    int e = fd < 0 || (fsync(fd) != 0 && errno != EINVAL) ? errno : 0;
    if (fd >= 0)
        close(fd);
    return e;
}

/* Sync each folder of b's targets once (first[k]: the first target of
 * each folder met so far). Returns DLTCAL_OK or DLTCAL_EIO. */
static int sync_folders(const dltcal_file_batch *b, size_t *first, dltcal_error *err)
{
    size_t nfolders = 0;
    for (size_t i = 0; i < b->n; i++) {
        size_t k = 0;
        while (k < nfolders && !same_folder(b, first[k], i))
            k++;
        if (k < nfolders)
            continue;
        first[nfolders++] = i;
        const int e = sync_folder(b, i);
        if (e)
            return dltcal__fail(err, DLTCAL_EIO, b->target[i], 0,
                                "cannot sync its folder: %s", strerror(e));
    }
    return DLTCAL_OK;
}

/* Rename every file in place, in order; on a failure undo what can be
 * undone (see the header). Returns DLTCAL_OK or DLTCAL_EIO. */
static int rename_all(dltcal_file_batch *b, dltcal_error *err)
{
    unsigned char *existed = calloc(b->n ? b->n : 1, 1);
    size_t *first = calloc(b->n ? b->n : 1, sizeof *first);
    if (!existed || !first) {
        free(existed);
        free(first);
        return dltcal__fail(err, DLTCAL_ENOMEM, b->target[0], 0, "out of memory");
    }
    struct stat sb;
    for (size_t i = 0; i < b->n; i++)
        existed[i] = lstat(b->target[i], &sb) == 0;
    int st = DLTCAL_OK;
    size_t i = 0;
    for (; i < b->n; i++) {
        if (rename(b->temp[i], b->target[i]) != 0) {
            st = dltcal__fail(err, DLTCAL_EIO, b->target[i], 0, "cannot write: %s",
                              strerror(errno));
            break;
        }
        free(b->temp[i]);
        b->temp[i] = NULL; /* in place: not a temporary any more */
    }
    for (size_t j = 0; st != DLTCAL_OK && j < i; j++)
        if (!existed[j])
            unlink(b->target[j]);
    if (st == DLTCAL_OK)
        st = sync_folders(b, first, err);
    free(existed);
    free(first);
    return st;
}

int dltcal_file_batch_commit(dltcal_file_batch *b, dltcal_error *err)
{
    int st = DLTCAL_OK;
    if (b->n)
        st = sync_all(b, err);
    if (st == DLTCAL_OK && b->n)
        st = rename_all(b, err);
    dltcal_file_batch_abort(b); /* removes the temporaries still there */
    return st;
}
