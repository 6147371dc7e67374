/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* cli_outputs.c: the files a subcommand reads and writes, checked before
 * anything is computed, so that no output destroys an input or another
 * output. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

struct cli_file {
    const char *path, *what;
    int output;
};

void cli_files_add(cli_files *fs, const char *path, const char *what, int output)
{
    if (!path || fs->failed)
        return;
    if (fs->n == fs->cap) {
        const size_t cap = fs->cap ? 2 * fs->cap : 16;
        struct cli_file *f = realloc(fs->f, cap * sizeof *f);
        if (!f) {
            fs->failed = 1;
            return;
        }
        fs->f = f;
        fs->cap = cap;
    }
    fs->f[fs->n++] = (struct cli_file){path, what, output};
}

void cli_files_free(cli_files *fs)
{
    free(fs->f);
    memset(fs, 0, sizeof *fs);
}

/* What makes two paths one file: kind 0, the device and inode of a file
 * that exists (symlinks followed); kind 1, the folder's device and inode
 * and the last name (a file not there yet); kind 2, the spelling, when
 * the folder is not there either. */
typedef struct {
    int kind;
    dev_t dev;
    ino_t ino;
    const char *name;
    size_t len, idx;
} file_key;

static int key_cmp(const void *pa, const void *pb)
{
    const file_key *a = pa, *b = pb;
    if (a->kind != b->kind)
        return a->kind - b->kind;
    if (a->dev != b->dev)
        return a->dev < b->dev ? -1 : 1;
    if (a->ino != b->ino)
        return a->ino < b->ino ? -1 : 1;
    if (a->len != b->len)
        return a->len < b->len ? -1 : 1;
    const int c = a->kind ? memcmp(a->name, b->name, a->len) : 0;
    return c ? c : (a->idx > b->idx) - (a->idx < b->idx);
}

/* The keys of path (1 or 2) into k. */
static size_t keys_of(const char *path, size_t idx, file_key *k)
{
    struct stat sb;
    size_t n = 0;
    if (stat(path, &sb) == 0)
        k[n++] = (file_key){0, sb.st_dev, sb.st_ino, NULL, 0, idx};
    size_t len = strlen(path), base;
    while (len > 1 && path[len - 1] == '/')
        len--;
    for (base = len; base > 0 && path[base - 1] != '/'; base--)
        ;
    char *dir = malloc(base + 2);
    if (dir && base) {
        memcpy(dir, path, base);
        dir[base] = 0;
    } else if (dir) {
        strcpy(dir, ".");
    }
    if (dir && stat(dir, &sb) == 0)
        k[n++] = (file_key){1, sb.st_dev, sb.st_ino, path + base, len - base, idx};
    else
        k[n++] = (file_key){2, 0, 0, path, strlen(path), idx};
    free(dir);
    return n;
}

/* "-" as an input or as an output more than once. */
static int dashes(const char *sub, const cli_files *fs)
{
    size_t seen[2] = {(size_t)-1, (size_t)-1};
    for (size_t i = 0; i < fs->n; i++) {
        if (strcmp(fs->f[i].path, "-") != 0)
            continue;
        const int o = fs->f[i].output;
        if (seen[o] != (size_t)-1) {
            cli_error(sub, "%s and %s are both '-': there is one standard %s", fs->f[seen[o]].what,
                      fs->f[i].what, o ? "output" : "input");
            return CLI_USAGE;
        }
        seen[o] = i;
    }
    return CLI_OK;
}

/* The first two of keys k[a..b) (one name) of which one is an output. */
static int clash(const char *sub, const cli_files *fs, const file_key *k, size_t a, size_t b)
{
    size_t out = b;
    for (size_t i = a; i < b && out == b; i++)
        if (fs->f[k[i].idx].output)
            out = i;
    if (out == b)
        return CLI_OK; /* inputs read twice: harmless */
    const struct cli_file *o = &fs->f[k[out].idx], *x = &fs->f[k[out == a ? a + 1 : a].idx];
    cli_error(sub, "%s %s and %s %s are the same file: writing %s would destroy %s; "
              "nothing was done", x->what, x->path, o->what, o->path,
              o->path, x->output ? "the other output" : "the input");
    return CLI_USAGE;
}

int cli_files_check(const char *sub, cli_files *fs)
{
    if (fs->failed) {
        cli_error(sub, "out of memory");
        return CLI_USAGE;
    }
    int st = dashes(sub, fs);
    file_key *k = malloc((2 * fs->n + 1) * sizeof *k);
    size_t n = 0;
    if (!k) {
        cli_error(sub, "out of memory");
        return CLI_USAGE;
    }
    for (size_t i = 0; st == CLI_OK && i < fs->n; i++)
        if (strcmp(fs->f[i].path, "-") != 0)
            n += keys_of(fs->f[i].path, i, k + n);
    qsort(k, n, sizeof *k, key_cmp);
    for (size_t a = 0, b; st == CLI_OK && a < n; a = b) {
        for (b = a + 1; b < n && k[b].kind == k[a].kind && k[b].dev == k[a].dev &&
                        k[b].ino == k[a].ino && k[b].len == k[a].len &&
                        (!k[a].kind || memcmp(k[b].name, k[a].name, k[a].len) == 0);
             b++)
            ;
        if (b - a > 1)
            st = clash(sub, fs, k, a, b);
    }
    free(k);
    return st;
}

int cli_outdir(const char *sub, const char *dir)
{
    struct stat sb;
    if (!dir[0]) {
        cli_error(sub, "--outdir '': give a folder ('.' for this one)");
        return CLI_USAGE;
    }
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        cli_error(sub, "--outdir %s: cannot make the folder: %s", dir, strerror(errno));
        return CLI_USAGE;
    }
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        cli_error(sub, "--outdir %s: not a folder", dir);
        return CLI_USAGE;
    }
    return CLI_OK;
}

int cli_output_file(const char *sub, const char *path)
{
    dltcal_error err = {0};
    if (dltcal_file_check(path, &err) == DLTCAL_OK)
        return CLI_OK;
    cli_error(sub, "%s", err.message);
    return CLI_USAGE;
}
