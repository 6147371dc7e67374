/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* filewrite.c: writing a file whole or not at all, through symlinks,
 * never over anything but a regular file. */
#define _GNU_SOURCE /* sync_file_range */
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "io/io.h"

/* What a path's file type is called in a message. */
static const char *kind(mode_t m)
{
    return S_ISDIR(m)    ? "a directory"
           : S_ISFIFO(m) ? "a FIFO"
           : S_ISCHR(m)  ? "a character device"
           : S_ISBLK(m)  ? "a block device"
           : S_ISSOCK(m) ? "a socket"
                         : "not a regular file";
}

/* The file that path names, following symlinks (at most 40), into
 * target[PATH_MAX]: a regular file or nothing yet. Returns DLTCAL_OK or
 * DLTCAL_EIO (named). */
static int resolve(const char *path, char target[PATH_MAX], dltcal_error *err)
{
    if (strlen(path) >= PATH_MAX)
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "the path is too long");
    strcpy(target, path);
    for (int hops = 0; hops < 40; hops++) {
        struct stat sb;
        if (lstat(target, &sb) != 0)
            return errno == ENOENT ? DLTCAL_OK
                                   : dltcal__fail(err, DLTCAL_EIO, path, 0, "%s",
                                                  strerror(errno));
        if (S_ISREG(sb.st_mode))
            return DLTCAL_OK;
        if (!S_ISLNK(sb.st_mode))
            return dltcal__fail(err, DLTCAL_EIO, path, 0,
                                "%s: dltcal writes a new file and renames it over the "
                                "path, which would replace it; give a regular file",
                                kind(sb.st_mode));
        char link[PATH_MAX];
        ssize_t n = readlink(target, link, sizeof link - 1);
        if (n < 0)
            return dltcal__fail(err, DLTCAL_EIO, path, 0, "%s", strerror(errno));
        link[n] = 0;
        const char *slash = strrchr(target, '/');
        if (link[0] != '/' && slash) { /* relative to the link's folder */
            const size_t dir = (size_t)(slash - target) + 1;
            if (dir + (size_t)n >= PATH_MAX)
                return dltcal__fail(err, DLTCAL_EIO, path, 0, "the path is too long");
            memmove(target + dir, link, (size_t)n + 1);
        } else {
            memcpy(target, link, (size_t)n + 1);
        }
    }
    return dltcal__fail(err, DLTCAL_EIO, path, 0, "too many levels of symbolic links");
}

/* "DIR/.BASE.dltcal-tmp-XXXXXX" beside target: recognisably ours. */
static char *temp_name(const char *target)
{
    const char *slash = strrchr(target, '/');
    const size_t dir = slash ? (size_t)(slash - target) + 1 : 0;
    const size_t n = strlen(target) + 32;
    char *tmp = malloc(n);
    if (tmp)
        snprintf(tmp, n, "%.*s.%s.dltcal-tmp-XXXXXX", (int)dir, target, target + dir);
    return tmp;
}

/* Create tmp (ending in XXXXXX, which is replaced) exclusively, with the
 * mode 0666 less the umask as any new file: not mkstemp's 0600, and no
 * umask() call to undo it, since the umask is the whole process's and
 * another thread may be creating files. Returns the descriptor or -1. */
static int create_temp(char *tmp)
{
    static const char digits[] = "abcdefghijklmnopqrstuvwxyz0123456789";
    char *x = tmp + strlen(tmp) - 6;
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    unsigned long long h = (unsigned long long)ts.tv_nsec ^
                           ((unsigned long long)getpid() << 32) ^ (uintptr_t)tmp;
    for (int attempt = 0; attempt < 1000; attempt++) {
        h = h * 6364136223846793005ULL + 1442695040888963407ULL + (unsigned)attempt;
        unsigned long long r = h >> 16;
        for (int k = 0; k < 6; k++, r /= 36)
            x[k] = digits[r % 36];
        const int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL, 0666);
        if (fd >= 0 || errno != EEXIST)
            return fd;
    }
    errno = EEXIST;
    return -1;
}

static int write_all(int fd, const char *data, size_t size)
{
    size_t done = 0;
    while (done < size) {
        ssize_t w = write(fd, data + done, size - done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w < 0)
            return -1;
        done += (size_t)w;
    }
    return 0;
}

int dltcal__file_stdout(const void *data, size_t size, dltcal_error *err)
{
    if (fwrite(data, 1, size, stdout) != size || fflush(stdout) != 0)
        return dltcal__fail(err, DLTCAL_EIO, "stdout", 0, "cannot write: %s",
                            strerror(errno));
    return DLTCAL_OK;
}

int dltcal__file_stage(const char *path, const void *bytes, size_t size, int sync,
                       char **tmp, char *target, dltcal_error *err)
{
    *tmp = NULL;
    int st = resolve(path, target, err);
    if (st != DLTCAL_OK)
        return st;
    char *name = temp_name(target);
    if (!name)
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    const int fd = create_temp(name);
    if (fd < 0) {
        const int e = errno;
        free(name);
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot create a file beside it: %s",
                            strerror(e));
    }
    /* a file replaced keeps its permissions (a private 0600 stays so) */
    struct stat old;
    int bad = stat(target, &old) == 0 && fchmod(fd, old.st_mode & 07777) != 0;
    bad = bad || write_all(fd, bytes, size) != 0 || (sync && fsync(fd) != 0);
#if defined(__linux__) && defined(SYNC_FILE_RANGE_WRITE)
    /* not synced now (a batch syncs them all later): start the writing of
     * the bytes, so that the sync has less to wait for (only a hint) */
    if (!bad && !sync)
        (void)sync_file_range(fd, 0, 0, SYNC_FILE_RANGE_WRITE);
#endif
    int e = errno;
    if (close(fd) != 0 && !bad) /* closed in every case: no descriptor leaks */
        bad = 1, e = errno;
    if (bad) {
        unlink(name);
        free(name);
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot write: %s", strerror(e));
    }
    *tmp = name;
    return DLTCAL_OK;
}

int dltcal_file_check(const char *path, dltcal_error *err)
{
    if (!path)
        return dltcal__fail(err, DLTCAL_EINVAL, "file", 0, "invalid argument");
    if (!path[0])
        return dltcal__fail(err, DLTCAL_EINVAL, "''", 0, "no file name");
    if (strcmp(path, "-") == 0)
        return DLTCAL_OK;
    char target[PATH_MAX];
    int st = resolve(path, target, err);
    if (st != DLTCAL_OK)
        return st;
    /* the folder the temporary file goes in (beside the target) */
    char *slash = strrchr(target, '/');
    const char *folder = !slash ? "." : slash == target ? "/" : (*slash = 0, target);
    struct stat sb;
    if (stat(folder, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return dltcal__fail(err, DLTCAL_EIO, path, 0, "there is no folder %s to write it in",
                            folder);
    return DLTCAL_OK;
}

int dltcal__file_put(dltcal_file_batch *b, const char *path, const void *data, size_t size,
                     dltcal_error *err)
{
    return b ? dltcal_file_batch_add(b, path, data, size, err)
             : dltcal_file_write(path, data, size, err);
}

int dltcal_file_write(const char *path, const void *bytes, size_t size,
                      dltcal_error *err)
{
    if (!path || (!bytes && size))
        return dltcal__fail(err, DLTCAL_EINVAL, "file", 0, "invalid argument");
    if (strcmp(path, "-") == 0)
        return dltcal__file_stdout(bytes, size, err);
    char target[PATH_MAX], *tmp;
    int st = dltcal__file_stage(path, bytes, size, 1, &tmp, target, err);
    if (st != DLTCAL_OK)
        return st;
    if (rename(tmp, target) != 0) {
        const int e = errno;
        unlink(tmp);
        st = dltcal__fail(err, DLTCAL_EIO, path, 0, "cannot write: %s", strerror(e));
    }
    free(tmp);
    return st;
}
