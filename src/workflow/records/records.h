/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* records.h: what the readers of dltcal's own records share
 * (src/workflow/records/: vnlog, layouts, correspondences, corners,
 * detections, tracks, P, DLT coefficient files, camera profiles): a
 * vnlog opened with its columns found, a dltcal_views built point by
 * point, CSV fields, and tracks built from what their readers found.
 * Uses io/. Internal header; never installed. */
#ifndef DLTCAL_WF_RECORDS_H
#define DLTCAL_WF_RECORDS_H

#include "io/io.h"

/* Open the vnlog at path and find its columns need[n] (col[n], out). When
 * one is missing: DLTCAL_EPARSE, "FILE: no column 'NAME'" followed by
 * why (e.g. " (a layout is '# tag_id corner X Y Z')"), and nothing is left
 * open. Otherwise the status of dltcal_vnlog_open(). */
int dltcal__vnlog_open_columns(dltcal_vnlog **v, const char *path, size_t n,
                               const char *const *need, int *col,
                               const char *why, dltcal_error *err);

/* Building a dltcal_views: begin() returns the bookkeeping of its
 * capacities (NULL when out of memory); view() finds the view of image,
 * making it when new, and leaves its index in *last (which also speeds up
 * grouped input); add() appends a correspondence to the view of image;
 * end() frees the bookkeeping. view() and add() return DLTCAL_OK or
 * DLTCAL_ENOMEM. */
void *dltcal__views_begin(void);
int dltcal__views_view(dltcal_views *v, void *capacity, const char *image,
                  size_t *last);
int dltcal__views_add(dltcal_views *v, void *capacity, const char *image,
                 const dltcal_point3 *X, const dltcal_point2 *q,
                 const dltcal_origin *o, size_t *last);
void dltcal__views_end(void *capacity);

/* The numbers of one line, p up to eol, separated by commas or blanks (a
 * DLT coefficient file's or a camera profile's row), into row[] (at most
 * cap); *n how many (0: a blank line). Returns DLTCAL_OK, or
 * DLTCAL_EPARSE "name:line: field K is not a number" (not finite, more
 * than cap). */
int dltcal__parse_numbers(const char *p, const char *eol, double *row, size_t cap,
                          size_t *n, const char *name, long line, dltcal_error *err);

/* The next field of a CSV line at s, up to eol (the line's end, its
 * newline excluded): [*f, *fe) its text without the quotes around it (a
 * doubled quote inside is left doubled) and without blanks at either end.
 * Returns where the field after it starts: past eol after the last. */
const char *dltcal__csv_field(const char *s, const char *eol, const char **f,
                              const char **fe);

/* 1 if [s, eol) holds an odd number of double quotes: a quoted field
 * that runs past the line's end (a line break inside a field, which the
 * readers do not take: a row is a line). */
int dltcal__csv_open_quote(const char *s, const char *eol);

/* Tracks (tracks.c): an observation as a reader finds it, before the
 * tracks are built. seen 0: it only names its frame and point (a vnlog's
 * '-', an xypts.csv's NaN), which the tracks list then. */
typedef struct {
    long frame, point;
    unsigned cam;
    int seen;
    long line;          /* for messages */
    dltcal_point2 q;
} dltcal__track_entry;

/* Build t from e[n] (sorted first, unless it is, by frame, point, camera
 * and line): the frames and points every entry names, the sightings and
 * observations of the seen ones. Returns DLTCAL_OK, DLTCAL_ENOMEM, or
 * DLTCAL_EPARSE (named: an observation given twice, none at all); t is
 * then the caller's to free. */
int dltcal__tracks_build(dltcal__track_entry *e, size_t n, size_t ncams,
                         const char *name, dltcal_tracks *t, dltcal_error *err);

/* malloc(n * elem) (1 byte for n 0), with the hint of huge pages; NULL
 * when out of memory or n * elem would overflow. */
void *dltcal__tracks_alloc(size_t n, size_t elem);

#endif
