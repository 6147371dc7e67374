/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/* compat.c: the workflow library's functions of 0.2.0 that 0.3.0 changed,
 * kept in the shared library only (libdltcal_workflow.so.0) so that
 * programs linked against 0.2.0 run unchanged: each calls the new function
 * with its arguments in their new order (compat.h says how the kept names
 * are bound to their 0.2.0 version). Not declared in dltcal_workflow.h: a
 * program built against 0.3 uses the new forms (NEWS has the table).
 * Removed at 1.0. tests/tree/check_abi.sh compares them with
 * abi/libdltcal_workflow.abi and calls each as a 0.2.0 program does
 * (tests/tree/compat_0_2.c). */
#include "compat/compat.h"

DLTCAL__V0_LIST(DLTCAL__V0_BIND)

int dltcal__v0_vnlog_open(dltcal_vnlog **out, const char *path,
                          dltcal_error *err)
{
    return dltcal_vnlog_open(path, out, err);
}

int dltcal_vnlog_open_string(dltcal_vnlog **out, const char *text, size_t len,
                             const char *name, dltcal_error *err)
{
    return dltcal_vnlog_open_text(text, len, name, out, err);
}

int dltcal__v0_model_read(dltcal_model *m, const char *path, dltcal_error *err)
{
    return dltcal_model_read(path, m, err);
}

int dltcal_model_read_string(dltcal_model *m, const char *text, size_t len,
                             const char *name, dltcal_error *err)
{
    return dltcal_model_parse(text, len, name, m, err);
}

int dltcal__v0_model_write(const dltcal_model *m, const char *path,
                           const char *comment, dltcal_error *err)
{
    return dltcal_model_write(path, m, comment, err);
}

int dltcal__v0_model_from_camera(dltcal_model *m, const dltcal_camera *cam,
                                 unsigned width, unsigned height,
                                 double *skew_lost)
{
    return dltcal_model_from_camera(cam, width, height, m, skew_lost);
}

int dltcal__v0_model_from_lens(dltcal_model *m, const dltcal_lens *lens,
                               const dltcal_pose *pose, unsigned width,
                               unsigned height, double *skew_lost)
{
    return dltcal_model_from_lens(lens, pose, width, height, m, skew_lost);
}

int dltcal__v0_model_write_board(const dltcal_model *m,
                                 const dltcal_board_solve *solve,
                                 const char *path, const char *comment,
                                 dltcal_error *err)
{
    return dltcal_model_write_board(path, m, solve, comment, err);
}

int dltcal__v0_projection_read(dltcal_projection *P, const char *path,
                               dltcal_error *err)
{
    return dltcal_projection_read(path, P, err);
}

int dltcal_projection_read_string(dltcal_projection *P, const char *text,
                                  size_t len, const char *name,
                                  dltcal_error *err)
{
    return dltcal_projection_parse(text, len, name, P, err);
}

int dltcal__v0_corners_read(dltcal_views *out, const char *path, double spacing,
                            int width_n, int height_n, dltcal_error *err)
{
    return dltcal_corners_read(path, spacing, width_n, height_n, out, err);
}

int dltcal__v0_points_read(dltcal_views *out, const char *path,
                           dltcal_error *err)
{
    return dltcal_points_read(path, out, err);
}

int dltcal__v0_layout_read(dltcal_layout *out, const char *path,
                           dltcal_error *err)
{
    return dltcal_layout_read(path, out, err);
}

int dltcal__v0_layout_write(const dltcal_layout *l, const char *path,
                            const char *comment, dltcal_error *err)
{
    return dltcal_layout_write(path, l, comment, err);
}

int dltcal__v0_detections_read(dltcal_detections *out, const char *path,
                               int mrcal_pixels, dltcal_error *err)
{
    return dltcal_detections_read(path, mrcal_pixels, out, err);
}

int dltcal__v0_detector_create(dltcal_detector **out,
                               const dltcal_detect_options *opt,
                               dltcal_error *err)
{
    return dltcal_detector_create(opt, out, err);
}

int dltcal__v0_views_from_detections(dltcal_views *out,
                                     const dltcal_detections *d,
                                     const dltcal_layout *l, char **notes)
{
    return dltcal_views_from_detections(d, l, out, notes);
}

int dltcal__v0_model_write_batch(dltcal_file_batch *b, const dltcal_model *m,
                                 const dltcal_board_solve *solve,
                                 const char *path, const char *comment,
                                 dltcal_error *err)
{
    return dltcal_model_write_batch(b, path, m, solve, comment, err);
}

int dltcal__v0_tracks_read(dltcal_tracks *t, const char *path, size_t ncams,
                           dltcal_error *err)
{
    return dltcal_tracks_read(path, ncams, t, err);
}

int dltcal__v0_tracks_parse(dltcal_tracks *t, const char *text, size_t len,
                            const char *name, size_t ncams, dltcal_error *err)
{
    return dltcal_tracks_parse(text, len, name, ncams, t, err);
}

int dltcal__v0_xcamera_from_model(dltcal_xcamera *c, const dltcal_model *m,
                                  const char *name, dltcal_error *err)
{
    return dltcal_xcamera_from_model(m, name, c, err);
}

int dltcal__v0_xcamera_to_model(dltcal_model *m, const dltcal_xcamera *c,
                                dltcal_error *err)
{
    return dltcal_xcamera_to_model(c, m, err);
}

int dltcal_export_opencv(const char *path, const dltcal_xcamera *c, double rms,
                         int xml, dltcal_error *err)
{
    return dltcal_opencv_write(path, c, rms, xml, err);
}

int dltcal_export_ros(const char *path, const dltcal_xcamera *c,
                      dltcal_error *err)
{
    return dltcal_ros_write(path, c, err);
}

int dltcal_export_colmap(const char *cameras_path, const char *images_path,
                         const dltcal_xcamera *c, size_t n, dltcal_error *err)
{
    return dltcal_colmap_write(cameras_path, images_path, n, c, err);
}

int dltcal_export_kalibr(const char *path, const dltcal_xcamera *c, size_t n,
                         dltcal_error *err)
{
    return dltcal_kalibr_write(path, n, c, err);
}

int dltcal_export_anipose(const char *path, const dltcal_xcamera *c, size_t n,
                          dltcal_error *err)
{
    return dltcal_anipose_write(path, n, c, err);
}

int dltcal_import_opencv(const char *path, dltcal_xcamera **c, size_t *n,
                         dltcal_error *err)
{
    return dltcal_opencv_read(path, n, c, err);
}

int dltcal_import_ros(const char *path, dltcal_xcamera **c, size_t *n,
                      dltcal_error *err)
{
    return dltcal_ros_read(path, n, c, err);
}

int dltcal_import_colmap(const char *cameras_path, const char *images_path,
                         dltcal_xcamera **c, size_t *n, dltcal_error *err)
{
    return dltcal_colmap_read(cameras_path, images_path, n, c, err);
}

int dltcal_import_kalibr(const char *path, dltcal_xcamera **c, size_t *n,
                         dltcal_error *err)
{
    return dltcal_kalibr_read(path, n, c, err);
}

int dltcal_import_anipose(const char *path, dltcal_xcamera **c, size_t *n,
                          dltcal_error *err)
{
    return dltcal_anipose_read(path, n, c, err);
}
