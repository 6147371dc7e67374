/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/*
 * records.h: the C structs the module hands to Python, one list each.
 *
 * Each record is one X-macro list of its fields, from which the module
 * makes a numpy structured dtype whose layout is the struct's own
 * (offsetof, sizeof: numpy arrays of it are arrays of the struct, passed
 * to the library as they are), and a compile-time check that every field
 * has the size the list says. Python reads the field names, kinds and
 * shapes from those dtypes (dltcal._records.DTYPES), and so do the tests,
 * which call the library through ctypes on arrays of the same dtypes:
 * one table for the C, the Python and the tests.
 *
 * X(T, name, member, kind, elem, d0, d1): the field `name` is T's
 * `member` (a member designator: pose.R), of elements `elem` read as
 * numpy kind `kind` ('f' float, 'i' signed, 'u' unsigned; pointers are
 * 'u' of sizeof(void *); size_t is read as 'i', the same bits below 2^63,
 * since numpy turns uint64 arithmetic with Python ints into floats),
 * d0 x d1 of them (0: that dimension absent).
 * Fields a struct has but Python never reads (a solver's work space) are
 * left out; the dtype's itemsize is still sizeof(T). Pointers are named
 * with a leading underscore: the module sets them, the tests' ctypes
 * calls set them, a Report does not show them.
 */
#ifndef DLTCAL_PY_RECORDS_H
#define DLTCAL_PY_RECORDS_H

#include <stddef.h>

#include "dltcal.h"

typedef void *dltcal__py_ptr;

/* dltcal_camera: K's five numbers, then the pose */
#define DLTCAL_PY_CAMERA(X, T)                                                 \
    X(T, fx, fx, 'f', double, 0, 0) X(T, fy, fy, 'f', double, 0, 0)            \
    X(T, skew, skew, 'f', double, 0, 0) X(T, cx, cx, 'f', double, 0, 0)        \
    X(T, cy, cy, 'f', double, 0, 0) X(T, R, R, 'f', double, 3, 3)              \
    X(T, t, t, 'f', double, 3, 0)

/* dltcal_report */
#define DLTCAL_PY_REPORT(X, T)                                                 \
    X(T, n, n, 'i', size_t, 0, 0) X(T, singular, singular, 'f', double, 12, 0) \
    X(T, cond, cond, 'f', double, 0, 0) X(T, gap, gap, 'f', double, 0, 0)      \
    X(T, planarity, planarity, 'f', double, 0, 0)                              \
    X(T, rms_px, rms_px, 'f', double, 0, 0)                                    \
    X(T, max_px, max_px, 'f', double, 0, 0)                                    \
    X(T, max_index, max_index, 'i', size_t, 0, 0)                              \
    X(T, n_behind, n_behind, 'i', size_t, 0, 0)                                \
    X(T, bad_index, bad_index, 'i', size_t, 0, 0)                              \
    X(T, sigma_fx, sigma_fx, 'f', double, 0, 0)                                \
    X(T, sigma_fy, sigma_fy, 'f', double, 0, 0)                                \
    X(T, sigma_skew, sigma_skew, 'f', double, 0, 0)                            \
    X(T, sigma_cx, sigma_cx, 'f', double, 0, 0)                                \
    X(T, sigma_cy, sigma_cy, 'f', double, 0, 0)                                \
    X(T, rms_dlt_px, rms_dlt_px, 'f', double, 0, 0)                            \
    X(T, iterations, iterations, 'i', int, 0, 0)                               \
    X(T, refined, refined, 'i', int, 0, 0)

/* dltcal_lens, and a lens with its pose (dltcal_rig_camera) */
#define DLTCAL_PY_LENS(X, T)                                                   \
    X(T, lensmodel, lensmodel, 'i', dltcal_lensmodel, 0, 0)                    \
    X(T, p, p, 'f', double, DLTCAL_NPARAMS, 0)

#define DLTCAL_PY_RIG_CAMERA(X, T)                                             \
    X(T, has_lens, has_lens, 'i', int, 0, 0) X(T, P, P.m, 'f', double, 3, 4)   \
    X(T, lensmodel, lens.lensmodel, 'i', dltcal_lensmodel, 0, 0)               \
    X(T, p, lens.p, 'f', double, DLTCAL_NPARAMS, 0)                            \
    X(T, R, pose.R, 'f', double, 3, 3) X(T, t, pose.t, 'f', double, 3, 0)

/* dltcal_lens_view (its work space left out), dltcal_lens_options,
 * dltcal_lens_report */
#define DLTCAL_PY_LENS_VIEW(X, T)                                              \
    X(T, n, n, 'i', size_t, 0, 0) X(T, _world, world, 'u', dltcal__py_ptr, 0, 0) \
    X(T, _image, image, 'u', dltcal__py_ptr, 0, 0)                              \
    X(T, _outlier, outlier, 'u', dltcal__py_ptr, 0, 0)                          \
    X(T, _weight, weight, 'u', dltcal__py_ptr, 0, 0)                            \
    X(T, fix_pose, fix_pose, 'i', int, 0, 0)                                   \
    X(T, R, pose.R, 'f', double, 3, 3) X(T, t, pose.t, 'f', double, 3, 0)      \
    X(T, status, status, 'i', int, 0, 0) X(T, n_used, n_used, 'i', size_t, 0, 0) \
    X(T, rms_px, rms_px, 'f', double, 0, 0) X(T, max_px, max_px, 'f', double, 0, 0) \
    X(T, max_index, max_index, 'i', size_t, 0, 0)                              \
    X(T, sigma_r, sigma_r, 'f', double, 3, 0)                                  \
    X(T, sigma_t, sigma_t, 'f', double, 3, 0)

#define DLTCAL_PY_LENS_OPTIONS(X, T)                                           \
    X(T, lensmodel, lensmodel, 'i', dltcal_lensmodel, 0, 0)                    \
    X(T, free_skew, free_skew, 'i', int, 0, 0)                                 \
    X(T, fixed, fixed, 'u', unsigned, 0, 0)                                    \
    X(T, _start, start, 'u', dltcal__py_ptr, 0, 0)                              \
    X(T, max_iterations, max_iterations, 'i', int, 0, 0)                       \
    X(T, reject_outliers, reject_outliers, 'i', int, 0, 0)                     \
    X(T, ransac_px, ransac_px, 'f', double, 0, 0)                              \
    X(T, confidence, confidence, 'f', double, 0, 0)                            \
    X(T, ransac_max_iterations, ransac_max_iterations, 'i', int, 0, 0)         \
    X(T, k_sigma, k_sigma, 'f', double, 0, 0)                                  \
    X(T, seed, seed, 'u', unsigned long, 0, 0)                                 \
    X(T, skip_bad_views, skip_bad_views, 'i', int, 0, 0)                       \
    X(T, _progress, progress, 'u', dltcal__py_ptr, 0, 0)                        \
    X(T, _progress_ctx, progress_ctx, 'u', dltcal__py_ptr, 0, 0)

#define DLTCAL_PY_LENS_REPORT(X, T)                                            \
    X(T, views_used, views_used, 'i', size_t, 0, 0)                            \
    X(T, bad_view, bad_view, 'i', size_t, 0, 0) X(T, n, n, 'i', size_t, 0, 0)  \
    X(T, n_outliers, n_outliers, 'i', size_t, 0, 0)                            \
    X(T, n_params, n_params, 'i', int, 0, 0)                                   \
    X(T, rms_px, rms_px, 'f', double, 0, 0) X(T, max_px, max_px, 'f', double, 0, 0) \
    X(T, max_view, max_view, 'i', size_t, 0, 0)                                \
    X(T, max_index, max_index, 'i', size_t, 0, 0)                              \
    X(T, rms_start_px, rms_start_px, 'f', double, 0, 0)                        \
    X(T, sigma_px, sigma_px, 'f', double, 0, 0)                                \
    X(T, sigma, sigma, 'f', double, DLTCAL_NPARAMS, 0)                         \
    X(T, iterations, iterations, 'i', int, 0, 0)                               \
    X(T, ransac_iterations, ransac_iterations, 'i', int, 0, 0)                 \
    X(T, rounds, rounds, 'i', int, 0, 0)

/* dltcal_triangulate_options, dltcal_triangulation */
#define DLTCAL_PY_TRIANGULATE_OPTIONS(X, T)                                    \
    X(T, linear, linear, 'i', int, 0, 0) X(T, sigma_px, sigma_px, 'f', double, 0, 0) \
    X(T, min_ray_angle_deg, min_ray_angle_deg, 'f', double, 0, 0)              \
    X(T, max_iterations, max_iterations, 'i', int, 0, 0)

#define DLTCAL_PY_TRIANGULATION(X, T)                                          \
    X(T, status, status, 'i', int, 0, 0) X(T, ncams, ncams, 'i', size_t, 0, 0) \
    X(T, rms_px, rms_px, 'f', double, 0, 0)                                    \
    X(T, dltdv_res_px, dltdv_res_px, 'f', double, 0, 0)                        \
    X(T, max_px, max_px, 'f', double, 0, 0) X(T, sigma, sigma, 'f', double, 3, 0) \
    X(T, cov, cov, 'f', double, 3, 3)                                          \
    X(T, max_ray_angle_deg, max_ray_angle_deg, 'f', double, 0, 0)              \
    X(T, n_behind, n_behind, 'i', size_t, 0, 0)                                \
    X(T, behind_camera, behind_camera, 'i', size_t, 0, 0)                      \
    X(T, iterations, iterations, 'i', int, 0, 0)

/* The rig: dltcal_rig_camera_state, dltcal_rig_body, dltcal_rig_obs,
 * dltcal_rig, dltcal_rig_options, dltcal_rig_report */
#define DLTCAL_PY_RIG_CAMERA_STATE(X, T)                                       \
    X(T, lensmodel, lens.lensmodel, 'i', dltcal_lensmodel, 0, 0)               \
    X(T, p, lens.p, 'f', double, DLTCAL_NPARAMS, 0)                            \
    X(T, R, pose.R, 'f', double, 3, 3) X(T, t, pose.t, 'f', double, 3, 0)      \
    X(T, free, free, 'u', unsigned, 0, 0) X(T, fix_pose, fix_pose, 'i', int, 0, 0) \
    X(T, status, status, 'i', int, 0, 0) X(T, n_obs, n_obs, 'i', size_t, 0, 0)  \
    X(T, n_outliers, n_outliers, 'i', size_t, 0, 0)                            \
    X(T, rms_px, rms_px, 'f', double, 0, 0)                                    \
    X(T, sigma, sigma, 'f', double, DLTCAL_NPARAMS, 0)                         \
    X(T, sigma_rot, sigma_rot, 'f', double, 3, 0)                              \
    X(T, sigma_centre, sigma_centre, 'f', double, 3, 0)                        \
    X(T, component, component, 'i', int, 0, 0)

#define DLTCAL_PY_RIG_BODY(X, T)                                               \
    X(T, kind, kind, 'i', dltcal_rig_body_kind, 0, 0)                          \
    X(T, first, first, 'i', size_t, 0, 0) X(T, n, n, 'i', size_t, 0, 0)        \
    X(T, x, x, 'f', double, 6, 0) X(T, status, status, 'i', int, 0, 0)

#define DLTCAL_PY_RIG_OBS(X, T)                                                \
    X(T, camera, camera, 'u', unsigned, 0, 0) X(T, mark, mark, 'u', unsigned, 0, 0) \
    X(T, q, q, 'f', double, 2, 0)

#define DLTCAL_PY_RIG(X, T)                                                    \
    X(T, ncams, ncams, 'i', size_t, 0, 0) X(T, _cams, cams, 'u', dltcal__py_ptr, 0, 0) \
    X(T, nbodies, nbodies, 'i', size_t, 0, 0)                                  \
    X(T, _bodies, bodies, 'u', dltcal__py_ptr, 0, 0)                            \
    X(T, nobs, nobs, 'i', size_t, 0, 0) X(T, _obs, obs, 'u', dltcal__py_ptr, 0, 0) \
    X(T, _weight, weight, 'u', dltcal__py_ptr, 0, 0)                            \
    X(T, _outlier, outlier, 'u', dltcal__py_ptr, 0, 0)                          \
    X(T, wand_length, wand_length, 'f', double, 0, 0)                          \
    X(T, nboard, nboard, 'i', size_t, 0, 0)                                    \
    X(T, _board, board, 'u', dltcal__py_ptr, 0, 0)

#define DLTCAL_PY_RIG_OPTIONS(X, T)                                            \
    X(T, max_iterations, max_iterations, 'i', int, 0, 0)                       \
    X(T, reject_outliers, reject_outliers, 'i', int, 0, 0)                     \
    X(T, k_sigma, k_sigma, 'f', double, 0, 0)                                  \
    X(T, _progress, progress, 'u', dltcal__py_ptr, 0, 0)                        \
    X(T, _progress_ctx, progress_ctx, 'u', dltcal__py_ptr, 0, 0)

#define DLTCAL_PY_RIG_REPORT(X, T)                                             \
    X(T, n_obs, n_obs, 'i', size_t, 0, 0)                                      \
    X(T, n_outliers, n_outliers, 'i', size_t, 0, 0)                            \
    X(T, n_params, n_params, 'i', int, 0, 0)                                   \
    X(T, rms_px, rms_px, 'f', double, 0, 0)                                    \
    X(T, rms_start_px, rms_start_px, 'f', double, 0, 0)                        \
    X(T, sigma_px, sigma_px, 'f', double, 0, 0)                                \
    X(T, iterations, iterations, 'i', int, 0, 0) X(T, rounds, rounds, 'i', int, 0, 0) \
    X(T, ncomponents, ncomponents, 'i', int, 0, 0)                             \
    X(T, bad_camera, bad_camera, 'i', size_t, 0, 0)                            \
    X(T, bad_pair, bad_pair, 'i', size_t, 2, 0)                                \
    X(T, bad_body, bad_body, 'i', size_t, 0, 0)

/* dltcal_alignment, dltcal_rig_wand_stats */
#define DLTCAL_PY_ALIGNMENT(X, T)                                              \
    X(T, s, s, 'f', double, 0, 0) X(T, R, R, 'f', double, 3, 3)                \
    X(T, t, t, 'f', double, 3, 0) X(T, n, n, 'i', size_t, 0, 0)                \
    X(T, rms, rms, 'f', double, 0, 0) X(T, max, max, 'f', double, 0, 0)        \
    X(T, max_index, max_index, 'i', size_t, 0, 0)                              \
    X(T, angle_deg, angle_deg, 'f', double, 0, 0)

#define DLTCAL_PY_WAND_STATS(X, T)                                             \
    X(T, n, n, 'i', size_t, 0, 0) X(T, n_failed, n_failed, 'i', size_t, 0, 0)  \
    X(T, mean, mean, 'f', double, 0, 0) X(T, sd, sd, 'f', double, 0, 0)        \
    X(T, median, median, 'f', double, 0, 0) X(T, min, min, 'f', double, 0, 0)  \
    X(T, max, max, 'f', double, 0, 0) X(T, score_pct, score_pct, 'f', double, 0, 0) \
    X(T, scale, scale, 'f', double, 0, 0)

/* Every record: R(enum id, Python name, C type, field list). */
#define DLTCAL_PY_RECORDS(R)                                                   \
    R(REC_CAMERA, "camera", dltcal_camera, DLTCAL_PY_CAMERA)                   \
    R(REC_REPORT, "report", dltcal_report, DLTCAL_PY_REPORT)                   \
    R(REC_LENS, "lens", dltcal_lens, DLTCAL_PY_LENS)                           \
    R(REC_RIG_CAMERA, "rig_camera", dltcal_rig_camera, DLTCAL_PY_RIG_CAMERA)   \
    R(REC_LENS_VIEW, "lens_view", dltcal_lens_view, DLTCAL_PY_LENS_VIEW)       \
    R(REC_LENS_OPTIONS, "lens_options", dltcal_lens_options, DLTCAL_PY_LENS_OPTIONS) \
    R(REC_LENS_REPORT, "lens_report", dltcal_lens_report, DLTCAL_PY_LENS_REPORT) \
    R(REC_TRIANGULATE_OPTIONS, "triangulate_options", dltcal_triangulate_options, \
      DLTCAL_PY_TRIANGULATE_OPTIONS)                                           \
    R(REC_TRIANGULATION, "triangulation", dltcal_triangulation, DLTCAL_PY_TRIANGULATION) \
    R(REC_RIG_CAMERA_STATE, "rig_camera_state", dltcal_rig_camera_state,       \
      DLTCAL_PY_RIG_CAMERA_STATE)                                              \
    R(REC_RIG_BODY, "rig_body", dltcal_rig_body, DLTCAL_PY_RIG_BODY)           \
    R(REC_RIG_OBS, "rig_obs", dltcal_rig_obs, DLTCAL_PY_RIG_OBS)               \
    R(REC_RIG, "rig", dltcal_rig, DLTCAL_PY_RIG)                               \
    R(REC_RIG_OPTIONS, "rig_options", dltcal_rig_options, DLTCAL_PY_RIG_OPTIONS) \
    R(REC_RIG_REPORT, "rig_report", dltcal_rig_report, DLTCAL_PY_RIG_REPORT)   \
    R(REC_ALIGNMENT, "alignment", dltcal_alignment, DLTCAL_PY_ALIGNMENT)       \
    R(REC_WAND_STATS, "wand_stats", dltcal_rig_wand_stats, DLTCAL_PY_WAND_STATS)

#define DLTCAL_PY_REC_ENUM_(id, name, T, F) DLTCAL_PY_##id,
enum { DLTCAL_PY_RECORDS(DLTCAL_PY_REC_ENUM_) DLTCAL_PY_NRECORDS };
#undef DLTCAL_PY_REC_ENUM_

#endif
