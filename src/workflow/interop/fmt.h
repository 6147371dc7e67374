/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* fmt.h: what the readers and writers of other programs' camera files
 * (src/workflow/interop/: OpenCV, ROS, COLMAP, Kalibr, Anipose) share.
 * Uses io/ and mrcal/. Internal header; never installed. */
#ifndef DLTCAL_WF_FMT_H
#define DLTCAL_WF_FMT_H

#include <stdio.h>
#include <yaml.h>
#include "io/io.h"

/* The lens models a format holds, as bits 1u << dltcal_lensmodel. */
#define DLTCAL__LENSBIT(m) (1u << (m))

/* A format that writes no names (the others quote them for their
 * language, a dltcal_quote_lang). */
#define DLTCAL__NAMES_NONE (-1)

/* DLTCAL_OK, or the first reason why c[n] cannot go into format fmt
 * exactly: n outside 1..maxn, a non-finite number, a skew other than 0, a
 * lens model outside lenses, fx or fy not positive, an image size of 0, a
 * name with a control character or one the format cannot hold (names: a
 * dltcal_quote_lang, or DLTCAL__NAMES_NONE); where names the format. */
int dltcal__fmt_check(const dltcal_xcamera *c, size_t n, size_t maxn,
                      unsigned lenses, const char *fmt, int names, dltcal_error *err);

/* 1 if s holds a control character (C0, DEL, or C1 in UTF-8). */
int dltcal__fmt_control(const char *s);

/* What a user gives in a file is checked for what a camera is, after
 * each reader (path's cameras c[n]; their numbers are finite when read):
 * fx and fy positive, no control character in a name. DLTCAL_OK or
 * DLTCAL_EPARSE naming the camera. */
int dltcal__fmt_read_check(const char *path, dltcal_xcamera *c, size_t n,
                           dltcal_error *err);

/* A reader's end: dltcal__fmt_read_check() when st is DLTCAL_OK; on
 * failure *c freed, *c NULL and *n 0. Returns the status. */
int dltcal__fmt_read_done(const char *path, int st, dltcal_xcamera **c, size_t *n,
                          dltcal_error *err);

/* x with 17 significant digits, always as a float ("1000.0", not
 * "1000": Kalibr's reader refuses an integer focal length). */
void dltcal__fmt_float(FILE *f, double x);

/* A writer: prints its whole file on f. */
typedef void (*dltcal__fmt_writer)(FILE *f, const void *ctx);

/* Run write(f, ctx) into memory in the C locale, then dltcal_file_write()
 * the text to path. Returns DLTCAL_OK, DLTCAL_ENOMEM or DLTCAL_EIO. */
int dltcal__fmt_write(const char *path, dltcal__fmt_writer write, const void *ctx,
                      dltcal_error *err);

/* The same into the batch b (b NULL: dltcal__fmt_write()); on failure b
 * is given up. */
int dltcal__fmt_write_batch(dltcal_file_batch *b, const char *path,
                            dltcal__fmt_writer write, const void *ctx, dltcal_error *err);

/* The distortion coefficients of a lens as k1 k2 p1 p2 k3 k4 k5 k6 (zeros
 * where the model has none) into d[8]. */
void dltcal__fmt_dist(const dltcal_lens *l, double d[8]);

/* The lens of fx fy cx cy and nd coefficients d (OpenCV's order; nd 0, 4,
 * 5 or 8): with by_count, the model nd says (all zeros PINHOLE: OpenCV's
 * files, whose length says which the writer meant); else the smallest
 * model that projects the same: all zeros PINHOLE, k3 = 0 (and k4..k6 =
 * 0) OPENCV4, k4..k6 = 0 OPENCV5 (the formats of fixed length). Returns
 * DLTCAL_OK, or DLTCAL_EUNSUPPORTED for another nd. */
int dltcal__fmt_lens(dltcal_lens *l, const double k[4], const double *d, size_t nd,
                     int by_count);

/* l's lens model lowered to the smallest that projects the same (as
 * dltcal__fmt_lens without by_count). */
void dltcal__fmt_smallest(dltcal_lens *l);

/* The skew s of a file's camera matrix into l: -0 as 0, the camera
 * without skew (the writers write its skew as 0: fuzz_ros found -0
 * coming back as 0). */
void dltcal__fmt_skew(dltcal_lens *l, double s);

/* Append a zeroed camera to *c (*n of *cap). NULL when out of memory. */
dltcal_xcamera *dltcal__fmt_push(dltcal_xcamera **c, size_t *n, size_t *cap);

/* Parse a number filling a whole token: s up to end (or the NUL when end
 * is NULL). Returns 0 and *x, or -1 (not a number, trailing characters,
 * not finite). */
int dltcal__fmt_number(const char *s, const char *end, double *x);

/* ---- YAML through libyaml (fmt_yaml.c) -------------------------------- */

/* A loaded YAML document and the file's name. */
typedef struct {
    yaml_document_t doc;
    const char *name;
} dltcal__yaml;

/* Parse text[len] (one document; it must hold no NUL). Returns DLTCAL_OK
 * (free with dltcal__yaml_free), DLTCAL_EPARSE ("name:LINE: libyaml's
 * reason") or DLTCAL_ENOMEM. */
int dltcal__yaml_load(dltcal__yaml *y, const char *text, size_t len, const char *name,
                      dltcal_error *err);
void dltcal__yaml_free(dltcal__yaml *y);

/* Read the file path ("-": standard input) and load it as YAML into y
 * (OpenCV's own "%YAML:1.0", which libyaml refuses, read as 1.1). Returns
 * what dltcal__fmt_slurp() and dltcal__yaml_load() return. */
int dltcal__yaml_read(const char *path, dltcal__yaml *y, dltcal_error *err);

/* dltcal__yaml_load() of text[len] (writable: a "%YAML:1.0" header is
 * rewritten as "%YAML 1.1"), as dltcal__yaml_read() does after reading. */
int dltcal__yaml_load_cv(dltcal__yaml *y, char *text, size_t len, const char *name,
                         dltcal_error *err);

/* An importer of one camera: read it from the loaded y. */
typedef int (*dltcal__yaml_camera)(dltcal__yaml *y, dltcal_xcamera *cam,
                                   dltcal_error *err);

/* dltcal__yaml_read(), then read(): *c (malloc'ed, one camera) and *n = 1,
 * or NULL and 0 with the status of what failed. */
int dltcal__yaml_import_one(const char *path, dltcal__yaml_camera read,
                            dltcal_xcamera **c, size_t *n, dltcal_error *err);

/* The root node, or NULL for an empty document. */
yaml_node_t *dltcal__yaml_root(dltcal__yaml *y);

/* The value of key in mapping map (*out; NULL when absent and optional).
 * Returns DLTCAL_OK, or DLTCAL_EPARSE naming the place: map is not a
 * mapping, key missing (required), key twice. */
int dltcal__yaml_get(dltcal__yaml *y, yaml_node_t *map, const char *key, int required,
                     yaml_node_t **out, dltcal_error *err);

/* A scalar node as a finite number (what names it in messages). */
int dltcal__yaml_number(dltcal__yaml *y, yaml_node_t *node, const char *what, double *x,
                        dltcal_error *err);

/* The numbers of a sequence (nested sequences flattened, row by row) into
 * x[max]; *n gets how many. More than max, or a non-number, is
 * DLTCAL_EPARSE naming what. */
int dltcal__yaml_numbers(dltcal__yaml *y, yaml_node_t *seq, const char *what, double *x,
                         size_t max, size_t *n, dltcal_error *err);

/* A scalar node's text, or NULL if it is not a scalar. */
const char *dltcal__yaml_text(yaml_node_t *node);

/* The 1-based line of a node. */
long dltcal__yaml_line(const yaml_node_t *node);

/* Read path into a NUL-terminated, NUL-free text (dltcal__slurp() and
 * dltcal__no_nul()); *name is path or "stdin". */
int dltcal__fmt_slurp(const char *path, char **text, size_t *len, const char **name,
                      dltcal_error *err);

/* ---- shared by the OpenCV and ROS files (fmt_opencv.c) --------------- */

/* The most distortion coefficients OpenCV writes (k1 k2 p1 p2 k3 k4 k5 k6
 * s1 s2 s3 s4 tx ty); the readers read that many, to refuse 12 and 14 by
 * name rather than as a parse error. */
#define DLTCAL__CV_MAXDIST 14

/* The camera of OpenCV's K (nk numbers, read at line lk) and distortion
 * coefficients d[nd] (line ld) into c's lens (dltcal__fmt_lens; the skew
 * K[1] kept). Returns DLTCAL_OK; DLTCAL_EPARSE when K is not 3x3 [fx s cx;
 * 0 fy cy; 0 0 1]; DLTCAL_EUNSUPPORTED for a number of coefficients no
 * dltcal lens model holds. */
int dltcal__cv_camera(const char *name, long lk, const double K[9], size_t nk, long ld,
                      const double *d, size_t nd, dltcal_xcamera *c, dltcal_error *err);

/* Nonzero when text (an OpenCV file) is XML: its first non-blank is '<'. */
int dltcal__cvxml_is(const char *text);

/* OpenCV's FileStorage XML text (NUL-terminated; fmt_opencv_xml.c):
 * image_width, image_height, camera_matrix and distortion_coefficients
 * into c as dltcal__cv_camera(). Returns DLTCAL_OK, DLTCAL_EPARSE ("name:
 * LINE: ..."), DLTCAL_EUNSUPPORTED or DLTCAL_ENOMEM. */
int dltcal__cvxml_read(const char *text, const char *name, dltcal_xcamera *c,
                       dltcal_error *err);

/* image_width, image_height, camera_matrix and distortion_coefficients
 * (each matrix a mapping with rows, cols and data) of the root mapping
 * into c (its lens from dltcal__fmt_lens). Returns DLTCAL_OK,
 * DLTCAL_EPARSE or DLTCAL_EUNSUPPORTED, naming the field. */
int dltcal__cv_read(dltcal__yaml *y, yaml_node_t *root, dltcal_xcamera *c,
                    dltcal_error *err);

/* The image size of a "width"/"height" pair of fields of map. */
int dltcal__yaml_size(dltcal__yaml *y, yaml_node_t *node, const char *what,
                      unsigned *size, dltcal_error *err);

#endif
