/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* records.h: what the readers of dltcal's own records share
 * (src/workflow/records/: vnlog, layouts, correspondences, corners,
 * detections, tracks, P, DLT coefficients, camera profiles): a vnlog
 * opened with its columns found, and a dltcal_views built point by
 * point. Uses io/. Internal header; never installed. */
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

#endif
