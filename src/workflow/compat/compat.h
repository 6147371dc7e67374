/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* compat.h: the workflow library's functions of 0.2.0 that 0.3.0 changed,
 * as 0.2.0 declared them. compat.c defines them; tests/tree/compat_0_2.c
 * calls them as a program linked against 0.2.0 does. Internal header;
 * never installed.
 *
 * Functions whose name 0.3.0 kept but whose arguments it put in order
 * (inputs, outputs, err) are exported twice: the new one as
 * NAME@@DLTCAL_0.3 (src/core/libdltcal.map), the 0.2.0 one, defined here
 * as dltcal__v0_NAME, as NAME@DLTCAL_0, the version programs linked
 * against 0.2.0 ask for. DLTCAL__V0_LIST lists them;
 * DLTCAL__V0_BIND(NAME) gives dltcal__v0_NAME that symbol (a definition
 * in compat.c, a reference in a program). The functions 0.3.0 renamed
 * keep their 0.2.0 names, version DLTCAL_0. */
#ifndef DLTCAL_WF_COMPAT_H
#define DLTCAL_WF_COMPAT_H

#include "dltcal_workflow.h"

#define DLTCAL__V0_LIST(X)                                                    \
    X(vnlog_open) X(model_read) X(model_write) X(model_from_camera)           \
    X(model_from_lens) X(model_write_board) X(projection_read)                \
    X(corners_read) X(points_read) X(layout_read) X(layout_write)             \
    X(detections_read) X(detector_create) X(views_from_detections)            \
    X(model_write_batch) X(tracks_read) X(tracks_parse) X(tracks_free)        \
    X(xyzpts_write) X(wand_measure) X(xcamera_from_model) X(xcamera_to_model)

#define DLTCAL__V0_BIND(name)                                                  \
    __asm__(".symver dltcal__v0_" #name ", dltcal_" #name "@DLTCAL_0");

/* 0.2.0's tracks: a dense frames x points x cameras table (0.3.0's are
 * sparse), as dltcal_tracks_read@DLTCAL_0 fills it. */
typedef struct {
    size_t nframes, npoints, ncams;
    long *frame;        /* [nframes]: their numbers, ascending */
    long *point;        /* [npoints]: their numbers, ascending */
    dltcal_point2 *q;   /* [nframes][npoints][ncams]; NaN: unseen */
    int xypts;          /* 1: read from an xypts.csv, 0: from vnlog */
} dltcal__v0_tracks;

/* Kept names, 0.2.0's arguments. */
DLTCAL_API int dltcal__v0_vnlog_open(dltcal_vnlog **out, const char *path,
                                     dltcal_error *err);
DLTCAL_API int dltcal__v0_model_read(dltcal_model *m, const char *path,
                                     dltcal_error *err);
DLTCAL_API int dltcal__v0_model_write(const dltcal_model *m, const char *path,
                                      const char *comment, dltcal_error *err);
DLTCAL_API int dltcal__v0_model_from_camera(dltcal_model *m,
                                            const dltcal_camera *cam,
                                            unsigned width, unsigned height,
                                            double *skew_lost);
DLTCAL_API int dltcal__v0_model_from_lens(dltcal_model *m,
                                          const dltcal_lens *lens,
                                          const dltcal_pose *pose,
                                          unsigned width, unsigned height,
                                          double *skew_lost);
DLTCAL_API int dltcal__v0_model_write_board(const dltcal_model *m,
                                            const dltcal_board_solve *solve,
                                            const char *path,
                                            const char *comment,
                                            dltcal_error *err);
DLTCAL_API int dltcal__v0_projection_read(dltcal_projection *P,
                                          const char *path, dltcal_error *err);
DLTCAL_API int dltcal__v0_corners_read(dltcal_views *out, const char *path,
                                       double spacing, int width_n,
                                       int height_n, dltcal_error *err);
DLTCAL_API int dltcal__v0_points_read(dltcal_views *out, const char *path,
                                      dltcal_error *err);
DLTCAL_API int dltcal__v0_layout_read(dltcal_layout *out, const char *path,
                                      dltcal_error *err);
DLTCAL_API int dltcal__v0_layout_write(const dltcal_layout *l, const char *path,
                                       const char *comment, dltcal_error *err);
DLTCAL_API int dltcal__v0_detections_read(dltcal_detections *out,
                                          const char *path, int mrcal_pixels,
                                          dltcal_error *err);
DLTCAL_API int dltcal__v0_detector_create(dltcal_detector **out,
                                          const dltcal_detect_options *opt,
                                          dltcal_error *err);
DLTCAL_API int dltcal__v0_views_from_detections(dltcal_views *out,
                                                const dltcal_detections *d,
                                                const dltcal_layout *l,
                                                char **notes);
DLTCAL_API int dltcal__v0_model_write_batch(dltcal_file_batch *b,
                                            const dltcal_model *m,
                                            const dltcal_board_solve *solve,
                                            const char *path,
                                            const char *comment,
                                            dltcal_error *err);
DLTCAL_API int dltcal__v0_tracks_read(dltcal__v0_tracks *t, const char *path,
                                      size_t ncams, dltcal_error *err);
DLTCAL_API int dltcal__v0_tracks_parse(dltcal__v0_tracks *t, const char *text,
                                       size_t len, const char *name,
                                       size_t ncams, dltcal_error *err);
DLTCAL_API void dltcal__v0_tracks_free(dltcal__v0_tracks *t);
DLTCAL_API int dltcal__v0_xyzpts_write(const char *xyzpts, const char *xyzres,
                                       const dltcal__v0_tracks *t,
                                       const dltcal_point3 *X,
                                       const dltcal_triangulation *res,
                                       dltcal_error *err);
DLTCAL_API int dltcal__v0_wand_measure(const dltcal__v0_tracks *t,
                                       const dltcal_point3 *X,
                                       const dltcal_triangulation *res,
                                       size_t a, size_t b, double length,
                                       dltcal_wand *w);
DLTCAL_API int dltcal__v0_xcamera_from_model(dltcal_xcamera *c,
                                             const dltcal_model *m,
                                             const char *name,
                                             dltcal_error *err);
DLTCAL_API int dltcal__v0_xcamera_to_model(dltcal_model *m,
                                           const dltcal_xcamera *c,
                                           dltcal_error *err);

/* Renamed, as 0.2.0 named them. */
DLTCAL_API int dltcal_vnlog_open_string(dltcal_vnlog **out, const char *text,
                                        size_t len, const char *name,
                                        dltcal_error *err);
DLTCAL_API int dltcal_model_read_string(dltcal_model *m, const char *text,
                                        size_t len, const char *name,
                                        dltcal_error *err);
DLTCAL_API int dltcal_projection_read_string(dltcal_projection *P,
                                             const char *text, size_t len,
                                             const char *name,
                                             dltcal_error *err);
DLTCAL_API int dltcal_export_opencv(const char *path, const dltcal_xcamera *c,
                                    double rms, int xml, dltcal_error *err);
DLTCAL_API int dltcal_export_ros(const char *path, const dltcal_xcamera *c,
                                 dltcal_error *err);
DLTCAL_API int dltcal_export_colmap(const char *cameras_path,
                                    const char *images_path,
                                    const dltcal_xcamera *c, size_t n,
                                    dltcal_error *err);
DLTCAL_API int dltcal_export_kalibr(const char *path, const dltcal_xcamera *c,
                                    size_t n, dltcal_error *err);
DLTCAL_API int dltcal_export_anipose(const char *path, const dltcal_xcamera *c,
                                     size_t n, dltcal_error *err);
DLTCAL_API int dltcal_import_opencv(const char *path, dltcal_xcamera **c,
                                    size_t *n, dltcal_error *err);
DLTCAL_API int dltcal_import_ros(const char *path, dltcal_xcamera **c,
                                 size_t *n, dltcal_error *err);
DLTCAL_API int dltcal_import_colmap(const char *cameras_path,
                                    const char *images_path, dltcal_xcamera **c,
                                    size_t *n, dltcal_error *err);
DLTCAL_API int dltcal_import_kalibr(const char *path, dltcal_xcamera **c,
                                    size_t *n, dltcal_error *err);
DLTCAL_API int dltcal_import_anipose(const char *path, dltcal_xcamera **c,
                                     size_t *n, dltcal_error *err);

#endif
