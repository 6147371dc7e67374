/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* io.h: the workflow library's lowest layer (src/workflow/io/): error
 * messages that name the place, reading a whole file, writing files
 * whole, numbers in the C locale, growable arrays and byte buffers,
 * quoting. Every other layer of the library may use it; it uses none.
 * Internal header; never installed. */
#ifndef DLTCAL_WF_IO_H
#define DLTCAL_WF_IO_H

#include <stddef.h>
#include <stdio.h>
#include <stdint.h>
#include "dltcal_workflow.h"

#if defined(__GNUC__)
#define DLTCAL__PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define DLTCAL__PRINTF(f, a)
#endif

/* Set err (may be NULL) to "where:line: message" (line 0: "where: ...")
 * and return status, so that callers can write `return dltcal__fail(...)`. */
int dltcal__fail(dltcal_error *err, int status, const char *where, long line,
            const char *fmt, ...) DLTCAL__PRINTF(5, 6);

/* The kinds of input a reader takes whole, and the most of each
 * (dltcal_workflow.h's capacities): X(ID, limit, macro, what). */
#define DLTCAL__INPUT_KINDS(X)                                                 \
    X(TRACKS, DLTCAL_MAX_TRACKS_BYTES, "DLTCAL_MAX_TRACKS_BYTES", "tracks")     \
    X(RECORDS, DLTCAL_MAX_RECORDS_BYTES, "DLTCAL_MAX_RECORDS_BYTES", "a vnlog")  \
    X(MODEL, DLTCAL_MAX_MODEL_BYTES, "DLTCAL_MAX_MODEL_BYTES", "a .cameramodel") \
    X(CAMERAS, DLTCAL_MAX_CAMERAS_BYTES, "DLTCAL_MAX_CAMERAS_BYTES",            \
      "a file of cameras")

#define DLTCAL__INPUT_ENUM_(id, limit, macro, what) DLTCAL__INPUT_##id,
typedef enum { DLTCAL__INPUT_KINDS(DLTCAL__INPUT_ENUM_) } dltcal__input_kind;
#undef DLTCAL__INPUT_ENUM_

/* The most dltcal reads of kind (bytes). */
size_t dltcal__input_limit(dltcal__input_kind kind);

/* DLTCAL_EPARSE "name: more than N bytes, the most dltcal reads of KIND
 * (MACRO)". */
int dltcal__input_too_big(dltcal__input_kind kind, const char *name, dltcal_error *err);

/* Read all of path ("-": standard input) into a NUL-terminated buffer,
 * at most dltcal__input_limit(kind) bytes. *text (out): malloc'ed, owned
 * by the caller; *len its length. Returns DLTCAL_OK, DLTCAL_EIO (with the
 * system's reason), DLTCAL_EPARSE (too big: dltcal__input_too_big()) or
 * DLTCAL_ENOMEM. */
int dltcal__slurp(const char *path, dltcal__input_kind kind, char **text, size_t *len,
                  dltcal_error *err);

/* Writing files whole (filewrite.c). dltcal__file_stage: check path as
 * dltcal_file_write() does (symlinks followed into target[PATH_MAX], out;
 * anything but a regular file refused) and write the bytes to a new
 * temporary file beside target, fsync'ed when sync, closed; *tmp (out):
 * its name, malloc'ed, the caller's (NULL on failure, when nothing is
 * left). dltcal__file_stdout: the bytes to standard output, flushed. Both
 * return DLTCAL_OK, DLTCAL_ENOMEM or DLTCAL_EIO (named). */
int dltcal__file_stage(const char *path, const void *bytes, size_t size, int sync,
                       char **tmp /* out */, char *target /* out: [PATH_MAX] */,
                       dltcal_error *err);
int dltcal__file_stdout(const void *data, size_t size, dltcal_error *err);

/* size bytes for path: into the batch b (dltcal_file_batch_add()), or,
 * b NULL, written at once (dltcal_file_write()). */
int dltcal__file_put(dltcal_file_batch *b, const char *path, const void *data, size_t size,
                     dltcal_error *err);

/* The parser of a reader: reads text[len] (NUL-terminated) into out;
 * name is the file's name for messages. */
typedef int (*dltcal__parser)(void *out, const char *text, size_t len,
                              const char *name, dltcal_error *err);

/* Read all of path ("-": standard input), at most the limit of kind, and
 * parse it: parse(out, text, len, path or "stdin", err). Returns the
 * status of dltcal__slurp() or of parse. */
int dltcal__read_parse(const char *path, dltcal__input_kind kind, dltcal__parser parse,
                       void *out, dltcal_error *err);

/* Numbers as C reads and writes them, whatever locale the caller set
 * (setlocale(LC_ALL, "") under de_DE would read "1.5" as 1 and write
 * "1000,5"): dltcal__strtod is strtod in the C locale; a writer runs
 * between dltcal__locale_c() (the calling thread switched to the C locale;
 * returns what to restore) and dltcal__locale_restore(). */
double dltcal__strtod(const char *s, char **end);
void *dltcal__locale_c(void);
void dltcal__locale_restore(void *saved);

/* dltcal__strtod, faster: an ordinary decimal ([+-]digits[.digits][(e|E)
 * [+-]digits], at most 19 significant digits, w * 10^e with |e| <= 27) is
 * converted exactly (the same double and end as strtod, whatever the
 * locale) without calling strtod; everything else is dltcal__strtod(s,
 * end). *fast_path (out, may be NULL): 1 when the fast path was taken. */
double dltcal__number(const char *s, char **end, int *fast_path);

/* DLTCAL_OK, or DLTCAL_EPARSE "name:LINE: a NUL byte in the text" when
 * text[0..len) holds one (a NUL would end a number early, silently). */
int dltcal__no_nul(const char *text, size_t len, const char *name, dltcal_error *err);

/* The C string s quoted for lang (dltcal_quote()) onto f; nothing written
 * when lang cannot hold it. Returns DLTCAL_OK or DLTCAL_EUNSUPPORTED. */
int dltcal__quote_put(FILE *f, dltcal_quote_lang lang, const char *s);

/* Grow *p (of *cap elements of size elem) to hold at least need elements.
 * Returns 0, or -1 when out of memory (then *p is unchanged). */
int dltcal__reserve(void **p, size_t *cap, size_t need, size_t elem);

/* A copy of s (malloc'ed), or NULL. */
char *dltcal__strdup(const char *s);

/* bytes.c: a growing byte buffer. A zeroed one is empty; every put
 * appends, or sets failed (out of memory, or a size too large for its
 * container) and does nothing more. Free p with free(). */
typedef struct {
    unsigned char *p;
    size_t n, cap;
    int failed;
} dltcal__bytes;

void dltcal__put(dltcal__bytes *b, const void *data, size_t n);
void dltcal__put_le16(dltcal__bytes *b, unsigned v);
void dltcal__put_le32(dltcal__bytes *b, uint32_t v);

#endif
