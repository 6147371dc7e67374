/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* encode.h: the containers of mrcal's optimization_inputs (numpy's .npy,
 * a stored zip archive with its CRC-32, base85) and the archive of a
 * flat-board calibration (src/workflow/mrcal/). Uses io/. Internal
 * header; never installed. */
#ifndef DLTCAL_WF_ENCODE_H
#define DLTCAL_WF_ENCODE_H

#include <stddef.h>
#include <stdint.h>
#include "dltcal_workflow.h"
#include "io/io.h"

/* npy.c: one numpy .npy file (format 1.0) appended to out: the magic, the
 * header dict for descr (numpy's type string, e.g. "<f8") and the shape
 * [ndim] (ndim 0: a scalar), padded with spaces and a newline to a
 * multiple of 64 bytes as numpy pads it, then data[nbytes] as it is (C
 * order; the caller's descr names its byte order). */
void dltcal__npy(dltcal__bytes *out, const char *descr, int ndim, const size_t *shape,
                 const void *data, size_t nbytes);

/* The byte-order character of this machine's numbers in numpy's type
 * strings: '<' little-endian, '>' big-endian. */
char dltcal__npy_order(void);

/* zipstore.c: the CRC-32 of zip and PNG (reflected polynomial
 * 0xEDB88320), continued from crc (0 to start). */
uint32_t dltcal__crc32(uint32_t crc, const void *data, size_t n);

/* A zip archive of stored (uncompressed) entries being written to *out:
 * add() appends a local header and the data, end() the central directory
 * and its end record. Archives or entries of 4 GiB or more (zip64), or more
 * than 65535 entries, set out->failed. */
typedef struct {
    dltcal__bytes *out;
    dltcal__bytes dir; /* the central directory so far */
    unsigned entries;
} dltcal__zip;

void dltcal__zip_add(dltcal__zip *z, const char *name, const void *data, size_t n);
void dltcal__zip_end(dltcal__zip *z); /* frees z->dir */

/* base85.c: data[n] in base85 (the alphabet of RFC 1924 and of Python's
 * base64.b85encode): each 4 bytes, big-endian, as 5 characters; a last
 * group of k < 4 bytes padded with zeros and cut to k + 1 characters (what
 * b85encode does without pad=True). Appended to out, no NUL. */
void dltcal__base85(dltcal__bytes *out, const unsigned char *data, size_t n);

/* optinputs.c: the arguments of mrcal.optimize() as .npy entries of z:
 * an array name.npy of numpy type descr ('=' first: this machine's byte
 * order) and shape[ndim] (0: a scalar), data[nbytes] in C order; a bool,
 * a double, a str ("" is mrcal's None). */
void dltcal__arg(dltcal__zip *z, const char *name, const char *descr, int ndim,
                 const size_t *shape, const void *data, size_t nbytes);
void dltcal__arg_bool(dltcal__zip *z, const char *name, int v);
void dltcal__arg_double(dltcal__zip *z, const char *name, double v);
void dltcal__arg_string(dltcal__zip *z, const char *name, const char *s);

/* The arguments every board calibration ends with, in mrcal's order:
 * frames optimized, no board warp, the spacing, no outlier rejection (the
 * outliers are marked), observed_pixel_uncertainty sigma_px, no
 * regularization, not verbose. */
void dltcal__args_settings(dltcal__zip *z, double spacing, double sigma_px);

/* End z and return its archive as base85 text (*text malloc'ed, NUL-ended,
 * *len (may be NULL) its length without the NUL). Returns DLTCAL_OK or
 * DLTCAL_ENOMEM (named). z->out stays the caller's to free. */
int dltcal__args_text(dltcal__zip *z, char **text, size_t *len, dltcal_error *err);

/* The row-major index of corner (i, j), at (i spacing, j spacing, 0), of a
 * width_n x height_n grid at X (to 1e-9 of the spacing times the grid's
 * size), or -1 if X is not one. */
long dltcal__grid_cell(double spacing, int width_n, int height_n, const dltcal_point3 *X);

#endif
