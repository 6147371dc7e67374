/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* rig_instants.c: board mode's views as a rig: each view's camera from the
 * glob its image matches, its instant from what the wildcards matched, a
 * board body per instant with every camera's observations of it. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_rig.h"
#include "rig_board.h"

/* The end of a bracket expression starting at p ('['), or NULL. */
static const char *bracket_end(const char *p)
{
    const char *q = p + 1;
    if (*q == '!' || *q == '^')
        q++;
    if (*q == ']')
        q++;
    while (*q && *q != ']')
        q++;
    return *q ? q : NULL;
}

/* 1 if c is in the bracket expression p .. end. */
static int in_bracket(const char *p, const char *end, char c)
{
    const char *q = p + 1;
    const int negate = *q == '!' || *q == '^';
    int in = 0;
    q += negate;
    for (; q < end; q++) {
        if (q[1] == '-' && q + 2 < end) {
            in |= c >= q[0] && c <= q[2];
            q += 2;
        } else {
            in |= c == *q;
        }
    }
    return in != negate;
}

/* Match name against the glob pattern; the text each run of * and ?
 * matched is appended to key (runs separated by '/', shortest first for
 * '*'); [...] matches without naming the instant. join: the previous
 * element of the pattern was * or ?, whose run this one continues.
 * Returns 1 on a match. key[cap] holds any key of name when cap is
 * rig_glob_cap(name). */
static int match(const char *pat, const char *name, char *key, size_t cap, size_t len,
                 int join)
{
    for (;; pat++, name++) {
        const char *sep = len && !join ? "/" : "";
        if (*pat == '*') { /* its run grows by a character a try */
            size_t k = strlen(sep);
            if (len + k + strlen(name) >= cap)
                return 0; /* the callers' cap holds any name: not reached */
            memcpy(key + len, sep, k);
            for (size_t n = 0;; n++) {
                key[len + k] = 0;
                if (match(pat + 1, name + n, key, cap, len + k, 1))
                    return 1;
                if (!name[n])
                    break;
                key[len + k++] = name[n];
            }
            key[len] = 0;
            return 0;
        }
        if (!*name)
            return !*pat;
        const char *end = *pat == '[' ? bracket_end(pat) : NULL;
        if (*pat == '?') {
            const int k = snprintf(key + len, cap - len, "%s%c", sep, *name);
            if (k < 0 || (size_t)k >= cap - len)
                return 0;
            len += (size_t)k;
            join = 1;
            continue;
        }
        join = 0;
        if (end && in_bracket(pat, end, *name)) {
            pat = end;
            continue;
        }
        if (*pat == '\\' && pat[1])
            pat++;
        if (end || *pat != *name)
            return 0;
    }
}

size_t rig_glob_cap(const char *name)
{
    return 2 * strlen(name) + 2; /* each character, a '/' before each */
}

int rig_glob_key(const char *pattern, const char *name, char *key, size_t cap)
{
    key[0] = 0;
    return match(pattern, name, key, cap, 0, 0);
}

/* The camera whose glob image matches (its instant in key), -1 for none,
 * -2 for several (printed). */
static long camera_of(const rig_options *o, const char *image, char *key, size_t cap)
{
    long cam = -1;
    char *k2 = malloc(cap);
    if (!k2)
        return cli_error(RIG_SUB, "out of memory"), -2;
    for (size_t c = 0; c < o->nglobs; c++) {
        if (!rig_glob_key(o->globs[c], image, cam < 0 ? key : k2, cap))
            continue;
        if (cam >= 0) {
            cli_error(RIG_SUB, "%s matches the globs of camera %ld ('%s') and camera %zu "
                      "('%s'): make them tell the cameras apart", image, cam,
                      o->globs[cam], c, o->globs[c]);
            cam = -2;
            break;
        }
        cam = (long)c;
    }
    free(k2);
    return cam;
}

/* An instant: its name, and the view of each camera (or -1). */
typedef struct {
    char *key;
    long view[DLTCAL_RIG_MAX_CAMERAS];
} instant;

static int cmp_instant(const void *a, const void *b)
{
    return strcmp(((const instant *)a)->key, ((const instant *)b)->key);
}

/* Each view whose image matches a camera's glob, as an instant of its
 * own, into in[*m]. Returns CLI_OK or CLI_USAGE (printed). */
static int view_instants(const rig_options *o, const dltcal_views *v, instant *in, size_t *m)
{
    size_t unmatched = 0;
    *m = 0;
    for (size_t i = 0; i < v->nviews; i++) {
        const size_t cap = rig_glob_cap(v->views[i].name);
        char *key = malloc(cap);
        if (!key)
            return cli_error(RIG_SUB, "out of memory"), CLI_USAGE;
        const long c = camera_of(o, v->views[i].name, key, cap);
        if (c < 0)
            free(key);
        if (c == -2)
            return CLI_USAGE;
        if (c < 0) {
            unmatched++;
            continue;
        }
        in[*m].key = key;
        for (size_t k = 0; k < DLTCAL_RIG_MAX_CAMERAS; k++)
            in[*m].view[k] = -1;
        in[(*m)++].view[c] = (long)i;
    }
    if (unmatched)
        cli_error(RIG_SUB, "%zu of %zu images match no camera's glob: left out", unmatched,
                  v->nviews);
    return CLI_OK;
}

/* The sorted in[m] with the views of one instant joined into one; *n
 * left. Returns CLI_OK or CLI_USAGE (one camera twice at one instant). */
static int join_instants(const rig_options *o, const dltcal_views *v, instant *in, size_t m,
                         size_t *n)
{
    size_t k = 0;
    int st = CLI_OK;
    for (size_t i = 0; i < m; i++) {
        if (!k || strcmp(in[k - 1].key, in[i].key) != 0) {
            in[k++] = in[i];
            continue;
        }
        for (size_t c = 0; c < o->nglobs && st == CLI_OK; c++) {
            if (in[i].view[c] < 0)
                continue;
            if (in[k - 1].view[c] >= 0) {
                cli_error(RIG_SUB, "%s and %s are both camera %zu at instant '%s'",
                          v->views[in[k - 1].view[c]].name, v->views[in[i].view[c]].name, c,
                          in[i].key);
                st = CLI_USAGE;
            }
            in[k - 1].view[c] = in[i].view[c];
        }
        free(in[i].key);
    }
    *n = k;
    return st;
}

/* The instants of the views, sorted by name (the globs' order, as the
 * images' names sort): *out malloc'ed [*n], each key malloc'ed. Returns
 * CLI_OK or CLI_USAGE (printed). */
static int instants(const rig_options *o, const dltcal_views *v, instant **out, size_t *n)
{
    instant *in = calloc(v->nviews ? v->nviews : 1, sizeof *in);
    size_t m = 0;
    *n = 0;
    if (!in)
        return cli_error(RIG_SUB, "out of memory"), CLI_USAGE;
    if (view_instants(o, v, in, &m) != CLI_OK) {
        for (size_t i = 0; i < m; i++)
            free(in[i].key);
        free(in);
        return CLI_USAGE;
    }
    qsort(in, m, sizeof *in, cmp_instant);
    *out = in;
    return join_instants(o, v, in, m, n);
}

/* View v's points as camera c's observations of the current body. */
static int observe(rig_data *d, const rig_board *b, const dltcal_view *v, unsigned c)
{
    for (size_t j = 0; j < v->n; j++) {
        const long m = rig_board_mark(b, &v->world[j]);
        if (m < 0) {
            cli_error(RIG_SUB, "%s: line %ld: the board point (%g %g %g) is not one of the "
                      "board's", v->name, v->origin[j].line, v->world[j].x, v->world[j].y,
                      v->world[j].z);
            return CLI_USAGE;
        }
        if (rig_obs_add(d, c, (unsigned)m, v->image[j], v->weight ? v->weight[j] : 1,
                        v->origin[j].line, RIG_SRC_MAIN) != CLI_OK)
            return CLI_USAGE;
    }
    return CLI_OK;
}

/* Two observations of one board point by one camera at one instant:
 * seen[nboard] marks them (and is cleared again). */
static int repeated(const rig_data *d, const dltcal_view *v, size_t first,
                    unsigned char *seen)
{
    int twice = 0;
    for (size_t i = first; i < d->nobs && !twice; i++) {
        twice = seen[d->obs[i].mark];
        seen[d->obs[i].mark] = 1;
        if (twice)
            cli_error(RIG_SUB, "%s:%ld: a board point seen before in this image (%s)",
                      d->src_name[RIG_SRC_MAIN] ? d->src_name[RIG_SRC_MAIN] : "the input",
                      d->line[i], v->name);
    }
    for (size_t i = first; i < d->nobs; i++)
        seen[d->obs[i].mark] = 0;
    return twice;
}

int rig_board_bodies(const rig_options *o, const dltcal_views *v, const rig_board *b,
                     rig_data *d)
{
    instant *in = NULL;
    size_t n = 0;
    unsigned char *seen = calloc(b->n ? b->n : 1, 1);
    int st = seen ? instants(o, v, &in, &n) : (cli_error(RIG_SUB, "out of memory"), CLI_USAGE);
    for (size_t i = 0; st == CLI_OK && i < n; i++) {
        st = rig_body_begin(d, DLTCAL_RIG_BOARD, in[i].key);
        for (unsigned c = 0; st == CLI_OK && c < d->ncams; c++) {
            if (in[i].view[c] < 0)
                continue;
            const size_t first = d->nobs;
            const dltcal_view *w = &v->views[in[i].view[c]];
            st = observe(d, b, w, c);
            if (st == CLI_OK && repeated(d, w, first, seen))
                st = CLI_USAGE;
        }
        if (st == CLI_OK)
            rig_body_end(d);
    }
    for (size_t i = 0; i < n; i++)
        free(in[i].key);
    free(in);
    free(seen);
    if (st == CLI_OK && d->nbodies == 0) {
        cli_error(RIG_SUB, "no image of the input matches a camera's glob");
        st = CLI_USAGE;
    }
    return st;
}
