/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* model.c: mrcal .cameramodel files: a strict reader of the Python dict
 * literal mrcal writes, and a writer at full precision. */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mrcal/mrcal.h>

#include "io/io.h"

/* Values nested deeper than this are refused (a fuzzer's list of lists). */
#define MAX_DEPTH 32
#define MAX_KEYS 4096 /* a model has a dozen: more is not one */

typedef struct {
    const char *s;
    size_t n, i;
    long line;
    const char *name;
    dltcal_error *err;
} parser;

static int fail(parser *p, int status, const char *what, const char *detail)
{
    return dltcal__fail(p->err, status, p->name, p->line, "%s%s%s", what,
                   detail ? ": " : "", detail ? detail : "");
}

/* White space, '#' comments and backslash line continuations. */
static void skip(parser *p)
{
    while (p->i < p->n) {
        char c = p->s[p->i];
        if (c == '\\' && p->i + 1 < p->n && p->s[p->i + 1] == '\n') {
            p->line++;
            p->i += 2;
        } else if (c == '\n') {
            p->line++;
            p->i++;
        } else if (isspace((unsigned char)c)) {
            p->i++;
        } else if (c == '#') {
            while (p->i < p->n && p->s[p->i] != '\n')
                p->i++;
        } else {
            break;
        }
    }
}

static int peek(parser *p)
{
    skip(p);
    return p->i < p->n ? (unsigned char)p->s[p->i] : -1;
}

static int expect(parser *p, char c, const char *context)
{
    if (peek(p) != c) {
        char what[96];
        snprintf(what, sizeof what, "expected '%c' %s", c, context);
        return fail(p, DLTCAL_EPARSE, what, NULL);
    }
    p->i++;
    return DLTCAL_OK;
}

/* The length of a string prefix at s[0..n) (Python's u, r, b, br, rb, in
 * any case) followed by a quote; 0 if there is none, -1 if s does not start
 * a string literal. */
static int prefix(const char *s, size_t n)
{
    size_t k = 0;
    while (k < n && k < 2 && strchr("uUrRbB", s[k]))
        k++;
    return k < n && (s[k] == '\'' || s[k] == '"') ? (int)k : -1;
}

/* One string literal's body (after its prefix) appended to out[*k]; a
 * triple-quoted one may span lines. */
static int literal(parser *p, char *out, size_t cap, size_t *k)
{
    const char q = p->s[p->i];
    const int triple = p->i + 2 < p->n && p->s[p->i + 1] == q && p->s[p->i + 2] == q;
    p->i += triple ? 3 : 1;
    for (;;) {
        if (p->i >= p->n)
            return fail(p, DLTCAL_EPARSE, "a string is not closed", NULL);
        char ch = p->s[p->i];
        if (ch == q && (!triple || (p->i + 2 < p->n && p->s[p->i + 1] == q &&
                                    p->s[p->i + 2] == q)))
            break;
        if (ch == '\n' && !triple)
            return fail(p, DLTCAL_EPARSE, "a string runs past the end of its line", NULL);
        if (ch == '\\' && p->i + 1 < p->n) { /* escapes are kept as written */
            if (out && *k + 1 < cap)
                out[(*k)++] = ch;
            ch = p->s[++p->i];
        }
        p->line += ch == '\n';
        if (out && *k + 1 >= cap)
            return fail(p, DLTCAL_EPARSE, "a string too long for this field", NULL);
        if (out)
            out[(*k)++] = ch;
        p->i++;
    }
    p->i += triple ? 3 : 1;
    return DLTCAL_OK;
}

/* A string into out (may be NULL to skip), as Python writes one: a
 * literal with an optional u, r or b prefix, single, double or triple
 * quotes, and adjacent literals joined ('a' 'b' is 'ab'). */
static int string(parser *p, char *out, size_t cap)
{
    size_t k = 0;
    int pre;
    if (peek(p) < 0 || (pre = prefix(p->s + p->i, p->n - p->i)) < 0)
        return fail(p, DLTCAL_EPARSE, "expected a quoted string", NULL);
    do {
        p->i += (size_t)pre;
        int st = literal(p, out, cap, &k);
        if (st != DLTCAL_OK)
            return st;
    } while (peek(p) >= 0 && (pre = prefix(p->s + p->i, p->n - p->i)) >= 0);
    if (out)
        out[k] = 0;
    return DLTCAL_OK;
}

/* A number; non-finite ones (nan, inf, or too large) are an error. */
static int number(parser *p, double *x)
{
    skip(p);
    size_t start = p->i;
    while (p->i < p->n && (isalnum((unsigned char)p->s[p->i]) ||
                           strchr("+-._", p->s[p->i])))
        p->i++;
    size_t len = p->i - start, k = 0;
    char tok[64];
    if (len == 0 || len >= sizeof tok)
        return fail(p, DLTCAL_EPARSE, "expected a number", NULL);
    /* Python's 1_000: an underscore between two digits is dropped. */
    for (size_t j = 0; j < len; j++) {
        const char *c = p->s + start + j;
        if (*c != '_')
            tok[k++] = *c;
        else if (j == 0 || j + 1 == len || !isdigit((unsigned char)c[-1]) ||
                 !isdigit((unsigned char)c[1]))
            return fail(p, DLTCAL_EPARSE, "an underscore not between two digits", NULL);
    }
    tok[k] = 0;
    char *end;
    double d = dltcal__number(tok, &end, NULL);
    if (end == tok || *end)
        return fail(p, DLTCAL_EPARSE, "not a number", tok);
    if (!isfinite(d))
        return fail(p, DLTCAL_EPARSE, "a non-finite number", tok);
    *x = d;
    return DLTCAL_OK;
}

/* [n, n, ...] or (n, ...), a trailing comma allowed; *out is malloc'ed. */
static int number_list(parser *p, double **out, int *count)
{
    size_t cap = 0, k = 0;
    double *v = NULL;
    int c = peek(p), st;
    if (c != '[' && c != '(') {
        return fail(p, DLTCAL_EPARSE, "expected a list of numbers", NULL);
    }
    char close = c == '[' ? ']' : ')';
    p->i++;
    while (peek(p) != close) {
        if (k >= 1000000) {
            free(v);
            return fail(p, DLTCAL_EPARSE, "a list of more than 10^6 numbers", NULL);
        }
        if (dltcal__reserve((void **)&v, &cap, k + 1, sizeof *v) != 0) {
            free(v);
            return fail(p, DLTCAL_ENOMEM, "out of memory", NULL);
        }
        if ((st = number(p, &v[k])) != DLTCAL_OK) {
            free(v);
            return st;
        }
        k++;
        c = peek(p);
        if (c == ',')
            p->i++;
        else if (c != close) {
            free(v);
            return fail(p, DLTCAL_EPARSE, "expected ',' or the end of the list", NULL);
        }
    }
    p->i++;
    *out = v;
    *count = (int)k;
    return DLTCAL_OK;
}

/* Any value, skipped: strings, bytes, numbers, names, lists, tuples, dicts. */
static int skip_value(parser *p, int depth)
{
    if (depth > MAX_DEPTH)
        return fail(p, DLTCAL_EPARSE, "values nested too deep", NULL);
    int c = peek(p), st;
    if (c < 0)
        return fail(p, DLTCAL_EPARSE, "the file ends inside a value", NULL);
    if (c == '\'' || c == '"' || ((c == 'b' || c == 'B') && p->i + 1 < p->n &&
                                  (p->s[p->i + 1] == '\'' || p->s[p->i + 1] == '"')))
        return string(p, NULL, 0);
    if (c == '[' || c == '(' || c == '{') {
        char close = c == '[' ? ']' : c == '(' ? ')' : '}';
        p->i++;
        while (peek(p) != close) {
            if ((st = skip_value(p, depth + 1)) != DLTCAL_OK)
                return st;
            if (c == '{') {
                if ((st = expect(p, ':', "in a dict")) != DLTCAL_OK)
                    return st;
                if ((st = skip_value(p, depth + 1)) != DLTCAL_OK)
                    return st;
            }
            int d = peek(p);
            if (d == ',')
                p->i++;
            else if (d != close)
                return fail(p, DLTCAL_EPARSE, "expected ',' or a closing bracket", NULL);
        }
        p->i++;
        return DLTCAL_OK;
    }
    if (isalpha((unsigned char)c)) { /* True, False, None */
        size_t start = p->i;
        while (p->i < p->n && isalnum((unsigned char)p->s[p->i]))
            p->i++;
        size_t len = p->i - start;
        if ((len == 4 && !memcmp(p->s + start, "True", 4)) ||
            (len == 5 && !memcmp(p->s + start, "False", 5)) ||
            (len == 4 && !memcmp(p->s + start, "None", 4)))
            return DLTCAL_OK;
        p->i = start;
    }
    double x;
    return number(p, &x);
}

/* The keys mrcal's reader needs, in the order of their values' kinds. */
enum { K_LENS, K_INTR, K_EXTR, K_SIZE, NREQUIRED };
static const char *const required[NREQUIRED] = {"lensmodel", "intrinsics", "extrinsics",
                                                "imagersize"};

/* extrinsics (6 numbers) or imagersize (2 positive integers) from list;
 * frees list. */
static int fixed_list(parser *p, dltcal_model *m, int which, long line, double *list,
                      int count)
{
    int ok;
    if (which == K_EXTR) {
        ok = count == 6;
        if (ok)
            memcpy(m->extrinsics, list, sizeof m->extrinsics);
    } else {
        ok = count == 2;
        for (int k = 0; ok && k < 2; k++) {
            ok = list[k] >= 1 && list[k] <= 1e9 && list[k] == floor(list[k]);
            if (ok)
                m->imagersize[k] = (unsigned)list[k];
        }
    }
    free(list);
    if (ok)
        return DLTCAL_OK;
    return which == K_EXTR ? dltcal__fail(p->err, DLTCAL_EPARSE, p->name, line,
                                          "extrinsics has %d numbers, not 6", count)
                           : dltcal__fail(p->err, DLTCAL_EPARSE, p->name, line,
                                          "imagersize must be two positive integers");
}

/* The value of a key: which is its index in required[], or -1 (skipped). */
static int value(parser *p, dltcal_model *m, int which, long line)
{
    double *list = NULL;
    int count = 0, st;
    if (which < 0)
        return skip_value(p, 0);
    if (which == K_LENS)
        return string(p, m->lensmodel, sizeof m->lensmodel);
    if ((st = number_list(p, &list, &count)) != DLTCAL_OK)
        return st;
    if (which != K_INTR)
        return fixed_list(p, m, which, line, list, count);
    free(m->intrinsics); /* (a key given twice is refused by key_value) */
    m->intrinsics = list;
    m->nintrinsics = count;
    return DLTCAL_OK;
}

/* After the closing '}': every required key given, a lens model mrcal knows
 * with its number of intrinsics. */
static int check_model(parser *p, const dltcal_model *m, const long seen_line[NREQUIRED])
{
    for (int k = 0; k < NREQUIRED; k++)
        if (!seen_line[k])
            return dltcal__fail(p->err, DLTCAL_EPARSE, p->name, 0, "no '%s' key", required[k]);
    mrcal_lensmodel_t model;
    if (!mrcal_lensmodel_from_name(&model, m->lensmodel))
        return dltcal__fail(p->err, DLTCAL_EUNSUPPORTED, p->name, seen_line[K_LENS],
                       "unknown lens model '%s'", m->lensmodel);
    if (model.type == MRCAL_LENSMODEL_SPLINED_STEREOGRAPHIC) {
        /* mrcal asserts on these, and overflows an int counting them. */
        const mrcal_LENSMODEL_SPLINED_STEREOGRAPHIC__config_t *c =
            &model.LENSMODEL_SPLINED_STEREOGRAPHIC__config;
        if ((c->order != 2 && c->order != 3) || c->Nx < 4 || c->Ny < 4 || c->fov_x_deg == 0)
            return dltcal__fail(p->err, DLTCAL_EUNSUPPORTED, p->name, seen_line[K_LENS],
                                "%s: a splined model needs order 2 or 3, Nx and Ny of 4 or "
                                "more and fov_x_deg above 0", m->lensmodel);
        const long long need = 4 + 2LL * c->Nx * c->Ny;
        if (need != m->nintrinsics)
            return dltcal__fail(p->err, DLTCAL_EPARSE, p->name, seen_line[K_INTR],
                                "%s needs %lld intrinsics; the file gives %d",
                                m->lensmodel, need, m->nintrinsics);
    }
    int want = mrcal_lensmodel_num_params(&model);
    if (want != m->nintrinsics)
        return dltcal__fail(p->err, DLTCAL_EPARSE, p->name, seen_line[K_INTR],
                       "%s needs %d intrinsics; the file gives %d", m->lensmodel,
                       want, m->nintrinsics);
    return DLTCAL_OK;
}

/* The keys seen so far. */
typedef struct {
    char (*key)[64];
    size_t n, cap;
} key_set;

/* One 'key': value pair; a key seen before is an error, however many
 * came between (issue 22, item 24: past 64 keys one was taken). */
static int key_value(parser *p, dltcal_model *m, key_set *keys, long seen_line[NREQUIRED])
{
    char key[64];
    int st;
    if (peek(p) < 0)
        return fail(p, DLTCAL_EPARSE, "the file ends before the closing '}'", NULL);
    if ((st = string(p, key, sizeof key)) != DLTCAL_OK)
        return st;
    for (size_t k = 0; k < keys->n; k++)
        if (strcmp(keys->key[k], key) == 0)
            return fail(p, DLTCAL_EPARSE, "a duplicate key", key);
    if (keys->n == MAX_KEYS)
        return fail(p, DLTCAL_EPARSE, "more than 4096 keys: not a camera model", NULL);
    if (dltcal__reserve((void **)&keys->key, &keys->cap, keys->n + 1, sizeof *keys->key))
        return fail(p, DLTCAL_ENOMEM, "out of memory", NULL);
    memcpy(keys->key[keys->n++], key, sizeof key);
    if ((st = expect(p, ':', "after a key")) != DLTCAL_OK)
        return st;
    int which = -1;
    for (int k = 0; k < NREQUIRED; k++)
        if (strcmp(key, required[k]) == 0)
            which = k;
    if (which >= 0)
        seen_line[which] = p->line;
    return value(p, m, which, p->line);
}

static int parse_pairs(parser *p, dltcal_model *m, long seen_line[NREQUIRED])
{
    key_set keys = {0};
    int st = expect(p, '{', "at the start of a camera model");
    while (st == DLTCAL_OK && peek(p) != '}') {
        if ((st = key_value(p, m, &keys, seen_line)) != DLTCAL_OK)
            break;
        int c = peek(p);
        if (c == ',')
            p->i++;
        else if (c != '}')
            st = fail(p, DLTCAL_EPARSE, "expected ',' or '}' after a value", NULL);
    }
    free(keys.key);
    return st;
}

static int parse(parser *p, dltcal_model *m)
{
    long seen_line[NREQUIRED] = {0, 0, 0, 0};
    int st = parse_pairs(p, m, seen_line);
    if (st != DLTCAL_OK)
        return st;
    p->i++;
    if (peek(p) >= 0)
        return fail(p, DLTCAL_EPARSE, "text after the closing '}'", NULL);
    return check_model(p, m, seen_line);
}

int dltcal_model_parse(const char *text, size_t len, const char *name,
                       dltcal_model *m, dltcal_error *err)
{
    memset(m, 0, sizeof *m);
    parser p = {text, len, 0, 1, name, err};
    int st = dltcal__no_nul(text, len, name, err);
    if (st == DLTCAL_OK)
        st = parse(&p, m);
    if (st != DLTCAL_OK)
        dltcal_model_free(m);
    return st;
}

static int parse_model(void *m, const char *text, size_t len, const char *name,
                       dltcal_error *err)
{
    return dltcal_model_parse(text, len, name, m, err);
}

int dltcal_model_read(const char *path, dltcal_model *m, dltcal_error *err)
{
    memset(m, 0, sizeof *m);
    return dltcal__read_parse(path, DLTCAL__INPUT_MODEL, parse_model, m, err);
}

void dltcal_model_free(dltcal_model *m)
{
    if (!m)
        return;
    free(m->intrinsics);
    m->intrinsics = NULL;
    m->nintrinsics = 0;
}

/* A growing text buffer for the writer. */
typedef struct {
    char *s;
    size_t n, cap;
    int failed;
} text;

static void put(text *t, const char *fmt, ...) DLTCAL__PRINTF(2, 3);
static void put(text *t, const char *fmt, ...)
{
    va_list ap;
    for (;;) {
        size_t room = t->cap - t->n;
        va_start(ap, fmt);
        int k = vsnprintf(t->s ? t->s + t->n : NULL, room, fmt, ap);
        va_end(ap);
        if (k < 0) {
            t->failed = 1;
            return;
        }
        if ((size_t)k < room) {
            t->n += (size_t)k;
            return;
        }
        if (dltcal__reserve((void **)&t->s, &t->cap, t->n + (size_t)k + 1, 1) != 0) {
            t->failed = 1;
            return;
        }
    }
}

static void put_list(text *t, const double *x, int n)
{
    put(t, "[");
    for (int i = 0; i < n; i++)
        put(t, " %.17g,", x[i]);
    put(t, " ]");
}

/* comment as '#' lines, one per line of it, each quoted for a terminal
 * (dltcal_quote()): a carriage return, which Python's reader takes for
 * a line break, or any other control cannot end the comment. */
static int put_comment(text *t, const char *comment)
{
    for (const char *c = comment; *c;) {
        const size_t k = strcspn(c, "\n");
        size_t need = 0;
        (void)dltcal_quote(DLTCAL_QUOTE_TERMINAL, c, k, NULL, 0, &need);
        char *q = malloc(need + 1);
        if (!q || dltcal_quote(DLTCAL_QUOTE_TERMINAL, c, k, q, need + 1, &need) != DLTCAL_OK) {
            free(q);
            return DLTCAL_ENOMEM;
        }
        put(t, "# %s\n", q);
        free(q);
        c += k + (c[k] == '\n');
    }
    return t->failed ? DLTCAL_ENOMEM : DLTCAL_OK;
}

/* The model as text, with inputs (NULL: none) as its optimization_inputs,
 * into the batch b, or alone when b is NULL. */
static int model_write_c(dltcal_file_batch *b, const dltcal_model *m, const char *inputs,
                         int icam, const char *path, const char *comment, dltcal_error *err)
{
    if (m->nintrinsics < 4 || !m->intrinsics)
        return dltcal__fail(err, DLTCAL_EINVAL, path, 0, "a model needs at least 4 intrinsics");
    /* written inside the Python dict as it is: a name mrcal knows only */
    mrcal_lensmodel_t model;
    if (!memchr(m->lensmodel, 0, sizeof m->lensmodel) ||
        !mrcal_lensmodel_from_name(&model, m->lensmodel) ||
        mrcal_lensmodel_num_params(&model) != m->nintrinsics)
        return dltcal__fail(err, DLTCAL_EINVAL, path, 0,
                            "not a lens model of mrcal's with %d intrinsics", m->nintrinsics);
    for (int i = 0; i < m->nintrinsics; i++)
        if (!isfinite(m->intrinsics[i]))
            return dltcal__fail(err, DLTCAL_EINVAL, path, 0, "intrinsic %d is not finite", i);
    for (int i = 0; i < 6; i++)
        if (!isfinite(m->extrinsics[i]))
            return dltcal__fail(err, DLTCAL_EINVAL, path, 0, "extrinsic %d is not finite", i);
    text t = {0};
    if (comment && put_comment(&t, comment) != DLTCAL_OK) {
        free(t.s);
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    }
    put(&t, "{\n    'lensmodel':  '%s',\n\n", m->lensmodel);
    put(&t, "    # intrinsics are fx,fy,cx,cy,distortion0,distortion1,....\n");
    put(&t, "    'intrinsics': ");
    put_list(&t, m->intrinsics, m->nintrinsics);
    put(&t, ",\n\n    # extrinsics are rt_fromref\n    'extrinsics': ");
    put_list(&t, m->extrinsics, 6);
    put(&t, ",\n\n    'imagersize': [ %u, %u, ],\n", m->imagersize[0], m->imagersize[1]);
    if (inputs)
        put(&t, "\n    'icam_intrinsics': %d,\n\n"
                "    # mrcal's optimization_inputs: the observations, poses and settings\n"
                "    # of the calibration (base85 of a numpy .npz archive of\n"
                "    # mrcal.optimize()'s arguments), for mrcal's tools\n"
                "    'optimization_inputs': b'%s',\n", icam, inputs);
    put(&t, "}\n");
    if (t.failed) {
        free(t.s);
        return dltcal__fail(err, DLTCAL_ENOMEM, path, 0, "out of memory");
    }
    int st = b ? dltcal_file_batch_add(b, path, t.s, t.n, err)
               : dltcal_file_write(path, t.s, t.n, err);
    free(t.s);
    return st;
}

/* The writer in the C locale, whatever the caller's (see internal.h). */
int dltcal_model_write(const char *path, const dltcal_model *m,
                       const char *comment, dltcal_error *err)
{
    void *saved = dltcal__locale_c();
    const int st = model_write_c(NULL, m, NULL, 0, path, comment, err);
    dltcal__locale_restore(saved);
    return st;
}

/* With solve's optimization_inputs (solve NULL: none), into the batch b or
 * alone (b NULL), in the C locale. */
static int write_board(dltcal_file_batch *b, const dltcal_model *m,
                       const dltcal_board_solve *solve, const char *path,
                       const char *comment, dltcal_error *err)
{
    char *inputs = NULL;
    if (solve) {
        const int st = dltcal_optimization_inputs(m, solve, &inputs, NULL, err);
        if (st != DLTCAL_OK)
            return st;
    }
    void *saved = dltcal__locale_c();
    const int st = model_write_c(b, m, inputs, 0, path, comment, err);
    dltcal__locale_restore(saved);
    free(inputs);
    return st;
}

int dltcal_model_write_board(const char *path, const dltcal_model *m,
                             const dltcal_board_solve *solve,
                             const char *comment, dltcal_error *err)
{
    return write_board(NULL, m, solve, path, comment, err);
}

int dltcal_model_write_batch(dltcal_file_batch *b, const char *path,
                             const dltcal_model *m,
                             const dltcal_board_solve *solve,
                             const char *comment, dltcal_error *err)
{
    const int st = write_board(b, m, solve, path, comment, err);
    if (st != DLTCAL_OK)
        dltcal_file_batch_abort(b);
    return st;
}

/* What a camera is, at the API's edge: the model's intrinsics finite with
 * fx and fy positive, and (pose not NULL) R a rotation to 1e-9 and t
 * finite. */
static int camera_ok(const double *p, int n, const dltcal_pose *pose)
{
    for (int k = 0; k < n; k++)
        if (!isfinite(p[k]))
            return 0;
    if (!(p[DLTCAL_PARAM_FX] > 0) || !(p[DLTCAL_PARAM_FY] > 0))
        return 0;
    if (!pose)
        return 1;
    const double(*R)[3] = pose->R;
    for (int i = 0; i < 3; i++) {
        if (!isfinite(pose->t[i]))
            return 0;
        for (int j = 0; j < 3; j++) {
            const double d = R[i][0] * R[j][0] + R[i][1] * R[j][1] + R[i][2] * R[j][2];
            if (!(fabs(d - (i == j)) <= 1e-9))
                return 0;
        }
    }
    const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                       R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                       R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
    return fabs(det - 1) <= 1e-9;
}

int dltcal_model_write_rig_batch(dltcal_file_batch *b, const char *path,
                                 const dltcal_model *m, int icam_intrinsics,
                                 const char *inputs, const char *comment, dltcal_error *err)
{
    int st;
    if (!b || !path || !m || icam_intrinsics < 0) {
        st = dltcal__fail(err, DLTCAL_EINVAL, path ? path : "model", 0, "invalid argument");
    } else {
        void *saved = dltcal__locale_c();
        st = model_write_c(b, m, inputs, icam_intrinsics, path, comment, err);
        dltcal__locale_restore(saved);
    }
    if (st != DLTCAL_OK && b)
        dltcal_file_batch_abort(b);
    return st;
}

int dltcal_model_from_lens(const dltcal_lens *lens, const dltcal_pose *pose,
                           unsigned width, unsigned height, dltcal_model *m,
                           double *skew_lost)
{
    memset(m, 0, sizeof *m);
    const char *name = dltcal_lensmodel_name(lens->lensmodel);
    if (!name || !camera_ok(lens->p, DLTCAL_NPARAMS, pose))
        return DLTCAL_EINVAL;
    const int np = dltcal_lensmodel_nparams(lens->lensmodel);
    m->intrinsics = malloc((size_t)np * sizeof *m->intrinsics);
    if (!m->intrinsics)
        return DLTCAL_ENOMEM;
    snprintf(m->lensmodel, sizeof m->lensmodel, "%s", name);
    m->nintrinsics = np;
    for (int k = 0; k < np; k++)
        m->intrinsics[k] = lens->p[k];
    double R[3][3];
    memcpy(R, pose->R, sizeof R);
    dltcal_matrix_to_rodrigues(R, m->extrinsics);
    for (int i = 0; i < 3; i++)
        m->extrinsics[3 + i] = pose->t[i];
    m->imagersize[0] = width;
    m->imagersize[1] = height;
    if (skew_lost)
        *skew_lost = lens->p[DLTCAL_PARAM_SKEW];
    return DLTCAL_OK;
}

int dltcal_model_to_lens(const dltcal_model *m, dltcal_lens *lens,
                         dltcal_pose *pose)
{
    dltcal_lensmodel model;
    if (dltcal_lensmodel_from_name(m->lensmodel, &model) != DLTCAL_OK ||
        m->nintrinsics != dltcal_lensmodel_nparams(model))
        return DLTCAL_EUNSUPPORTED;
    if (!camera_ok(m->intrinsics, m->nintrinsics, NULL))
        return DLTCAL_EINVAL;
    for (int i = 0; i < 6; i++)
        if (!isfinite(m->extrinsics[i]))
            return DLTCAL_EINVAL;
    memset(lens, 0, sizeof *lens);
    lens->lensmodel = model;
    for (int k = 0; k < m->nintrinsics; k++)
        lens->p[k] = m->intrinsics[k];
    dltcal_rodrigues_to_matrix(m->extrinsics, pose->R);
    for (int i = 0; i < 3; i++)
        pose->t[i] = m->extrinsics[3 + i];
    return DLTCAL_OK;
}

int dltcal_model_from_camera(const dltcal_camera *cam, unsigned width,
                             unsigned height, dltcal_model *m,
                             double *skew_lost)
{
    dltcal_lens lens;
    dltcal_pose pose;
    if (dltcal_lens_from_camera(cam, &lens, &pose) != DLTCAL_OK)
        return DLTCAL_EINVAL;
    return dltcal_model_from_lens(&lens, &pose, width, height, m, skew_lost);
}

int dltcal_model_to_camera(const dltcal_model *m, dltcal_camera *cam)
{
    dltcal_lens lens;
    dltcal_pose pose;
    if (dltcal_model_to_lens(m, &lens, &pose) != DLTCAL_OK)
        return DLTCAL_EUNSUPPORTED;
    return dltcal_camera_from_lens(&lens, &pose, cam);
}
