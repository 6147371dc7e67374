/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/*
 * dltcal_workflow.h: the workflow library (libdltcal_workflow): files in and
 * out of an mrcal-style calibration workflow.
 *
 * It reads vnlog text (target layouts, AprilTag detections as the
 * `apriltag --vnlog` command prints them, 3D-2D correspondences, a 3x4 P),
 * reads and writes mrcal .cameramodel files, and detects AprilTags in images
 * with libapriltag. It is built on the core (dltcal.h) and uses the heap and
 * stdio; it never prints: every function that can fail returns a status
 * (DLTCAL_OK or a negative DLTCAL_E* code from dltcal.h) and fills the
 * caller's dltcal_error with a message that names the file and line.
 *
 * Pixels everywhere in this API are in mrcal's convention: (0,0) is the
 * centre of the top-left pixel. Detections from AprilTag are converted once,
 * when they are read or detected (see dltcal_detections_read()).
 *
 * The API's conventions (dltcal.h's, and these for files):
 *
 *   Arguments  the file's path first (or the text: text, len and a name
 *              for messages), then the other inputs, then the outputs
 *              (marked out), then dltcal_error *err, last: the order of
 *              dltcal.h, dltcal_estimate(n, world, image, P, report).
 *              The object a call works on (a reader, a batch) comes first.
 *   _read      a file by path ("-": standard input)
 *   _parse     the same from text in memory (a reader's: _open_text)
 *   _write     a file by path ("-": standard output), whole or not at all
 *   _open, _close    a reader (dltcal_vnlog)
 *   _create, _free   an opaque object (dltcal_detector)
 *   _free      what this library allocated: a struct it filled by the
 *              struct's own _free (dltcal_model_free(), dltcal_views_free(),
 *              ...), a bare array or string it returned by dltcal_free();
 *              each is the caller's from the call that returns it
 *   _from_X, _to_X   conversions (a model from a camera, to a lens)
 *   Other programs' files are read and written as dltcal_FORMAT_read and
 *   dltcal_FORMAT_write (dltcal_opencv_read(), ...); "export" and "import"
 *   name only the dltcal command's export and import of them.
 *
 * 0.2.0's names and argument orders (NEWS) stay in the shared library for
 * programs linked against it, undeclared, until 1.0.
 *
 * Every function has a manual page by its own name (`man dltcal_model_read`;
 * they open dltcal_workflow(3), the overview).
 */
#ifndef DLTCAL_WORKFLOW_H
#define DLTCAL_WORKFLOW_H

#include <stddef.h>
#include "dltcal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------
 * Errors
 */

/* What went wrong and where. The caller owns it; a zeroed one is ready. */
typedef struct {
    char message[512]; /* "file:line: what is wrong" */
    long line;         /* 0 if not about a line */
} dltcal_error;

/* ---------------------------------------------------------------------------
 * Capacities: the most a reader takes of each kind of input, so that
 * /dev/zero or an endless pipe is refused by name (DLTCAL_EPARSE: "FILE:
 * more than N bytes, the most dltcal reads of KIND (DLTCAL_MAX_..._BYTES)")
 * instead of being read until memory runs out. One #ifndef each, read
 * when the library is compiled (as dltcal.h's).
 *
 *   DLTCAL_MAX_TRACKS_BYTES    tracks: vnlog, xypts.csv, DeepLabCut's
 *                              CSV (each file). Default 2 GiB.
 *   DLTCAL_MAX_RECORDS_BYTES   any other vnlog (points, corners,
 *                              detections, layouts). Default 2 GiB.
 *   DLTCAL_MAX_MODEL_BYTES     a .cameramodel (its optimization_inputs
 *                              included). Default 1 GiB.
 *   DLTCAL_MAX_CAMERAS_BYTES   a file of cameras: DLT coefficients, a P,
 *                              a profile, OpenCV's, ROS's, Kalibr's,
 *                              Anipose's, COLMAP's cameras.txt and
 *                              images.txt. Default 256 MiB.
 *   DLTCAL_MAX_XYZPTS_CELLS    the frames x points of an xyzpts.csv
 *                              written from sparse tracks, at least (see
 *                              dltcal_xyzpts_write()). Default 2^22.
 *   DLTCAL_MAX_YAML_DEPTH      the nesting of YAML and TOML a reader
 *                              follows. Default 32.
 */
#ifndef DLTCAL_MAX_TRACKS_BYTES
#define DLTCAL_MAX_TRACKS_BYTES ((size_t)1 << 31)
#endif
#ifndef DLTCAL_MAX_RECORDS_BYTES
#define DLTCAL_MAX_RECORDS_BYTES ((size_t)1 << 31)
#endif
#ifndef DLTCAL_MAX_MODEL_BYTES
#define DLTCAL_MAX_MODEL_BYTES ((size_t)1 << 30)
#endif
#ifndef DLTCAL_MAX_CAMERAS_BYTES
#define DLTCAL_MAX_CAMERAS_BYTES ((size_t)1 << 28)
#endif
#ifndef DLTCAL_MAX_XYZPTS_CELLS
#define DLTCAL_MAX_XYZPTS_CELLS ((size_t)1 << 22)
#endif
#ifndef DLTCAL_MAX_YAML_DEPTH
#define DLTCAL_MAX_YAML_DEPTH 32
#endif

/* ---------------------------------------------------------------------------
 * Memory
 */

/* Free an array or a string this library returned bare: the cameras of
 * dltcal_opencv_read() and the other readers of other programs' files,
 * the coefficients of dltcal_dlt_parse() and dltcal_dlt_read(), the
 * cameras of dltcal_dlt_read_cameras(), the profiles of
 * dltcal_profile_read(), the notes of
 * dltcal_views_from_detections(), the text of
 * dltcal_optimization_inputs(). NULL is accepted. (What the library
 * allocates inside a struct it fills is freed by the struct's own _free.) */
DLTCAL_API void dltcal_free(void *p);

/* ---------------------------------------------------------------------------
 * Quoting: text from outside (a file's or a camera's name) written into
 * another language, so that it stays text there. Every writer of the
 * library and of the dltcal command quotes through these.
 */

/* The languages: X(ID, name, what dltcal_quote() writes). */
#define DLTCAL_QUOTE_LANGS(X)                                                  \
    X(GNUPLOT, "gnuplot",                                                      \
      "a single-quoted gnuplot string ('...', a quote doubled), in which "     \
      "neither backquotes nor @ are expanded; controls and bytes that are "    \
      "not UTF-8 shown as the text \\xNN")                                     \
    X(TERMINAL, "terminal",                                                    \
      "the text for a terminal or a log: controls (C0, DEL, C1, U+2028, "      \
      "U+2029, U+FEFF) and bytes that are not UTF-8 as \\xNN, a backslash "    \
      "as \\\\; no quotes around it")                                           \
    X(YAML, "yaml",                                                            \
      "a double-quoted YAML scalar (\\\" \\\\ \\n \\t, other controls \\uXXXX)")  \
    X(XML, "xml",                                                              \
      "XML character data, for an element or a quoted attribute (& < > \" ' "  \
      "tab, line feed and carriage return as &#N;); other C0 controls refused") \
    X(TOML, "toml",                                                            \
      "a TOML basic string (\\\" \\\\ \\n \\t, other controls \\uXXXX)")      \
    X(CSV, "csv",                                                              \
      "a CSV field (RFC 4180): in double quotes, a quote doubled, when it "    \
      "holds a comma, a quote, a line break or a blank at either end")         \
    X(VNLOG, "vnlog",                                                          \
      "one vnlog field, which has no quoting: blanks, controls and bytes "     \
      "that are not UTF-8 as ?, a leading # (a comment) and a lone - (the "    \
      "empty field) as ?, the empty text as -")

#define DLTCAL_QUOTE_ENUM_(id, name, what) DLTCAL_QUOTE_##id,
typedef enum { DLTCAL_QUOTE_LANGS(DLTCAL_QUOTE_ENUM_) } dltcal_quote_lang;
#undef DLTCAL_QUOTE_ENUM_

/* s[0..len) (it may hold NUL bytes) quoted for lang into out[cap],
 * NUL-terminated. *need (out, may be NULL): the length of the quoted text
 * without its NUL, also when it does not fit (call with cap 0 to size
 * out). YAML, XML, TOML and CSV need UTF-8; gnuplot and the terminal show
 * a byte that is not as \xNN. Returns DLTCAL_OK; DLTCAL_EUNSUPPORTED when
 * lang cannot hold s (not UTF-8, or a control XML forbids); DLTCAL_EINVAL
 * (s NULL, out NULL with cap > 0, an unknown lang, or cap <= *need; out
 * then holds "" if cap > 0). */
DLTCAL_API int dltcal_quote(dltcal_quote_lang lang, const char *s, size_t len,
                            char *out /* out: [cap] */, size_t cap,
                            size_t *need /* out, may be NULL */);

/* A language's name ("gnuplot", "yaml", ...): static; NULL for a value
 * that is not a dltcal_quote_lang. */
DLTCAL_API const char *dltcal_quote_lang_name(dltcal_quote_lang lang);

/* ---------------------------------------------------------------------------
 * vnlog: whitespace-separated ASCII; the first line that starts with a
 * single '#' is the legend; '##' lines are comments; '-' is an empty field.
 */

typedef struct dltcal_vnlog dltcal_vnlog;

/* Open path ("-" is standard input) and read its legend.
 * out (out): the reader, owned by the caller (dltcal_vnlog_close).
 * Returns DLTCAL_OK, DLTCAL_EIO (cannot open), DLTCAL_EPARSE (no legend, or a
 * data row before it), DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_vnlog_open(const char *path, dltcal_vnlog **out /* out */,
                                 dltcal_error *err);

/* The same, reading from text of len bytes (not copied: it must outlive
 * the reader); name is used in messages. */
DLTCAL_API int dltcal_vnlog_open_text(const char *text, size_t len,
                                      const char *name,
                                      dltcal_vnlog **out /* out */,
                                      dltcal_error *err);

/* Close the reader (NULL is accepted). */
DLTCAL_API void dltcal_vnlog_close(dltcal_vnlog *v);

/* The index of the legend's column called name, or -1. */
DLTCAL_API int dltcal_vnlog_column(const dltcal_vnlog *v, const char *name);

/* The number of columns of the legend. */
DLTCAL_API int dltcal_vnlog_columns(const dltcal_vnlog *v);

/* Read the next data row. Returns 1 (a row), 0 (end of input) or a negative
 * status: DLTCAL_EPARSE when the row has more or fewer fields than the
 * legend, or at a NUL byte (a file is read 1 MiB at a time, never whole:
 * a NUL past the first MiB is found when the reader reaches it),
 * DLTCAL_EIO on a read error, DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_vnlog_next(dltcal_vnlog *v, dltcal_error *err);

/* Field col of the current row as text; NULL for '-' (empty). Valid until
 * the next dltcal_vnlog_next(). */
DLTCAL_API const char *dltcal_vnlog_field(const dltcal_vnlog *v, int col);

/* Field col as a finite number. Returns DLTCAL_OK, or DLTCAL_EPARSE naming
 * file, line and column (empty, not a number, trailing characters,
 * non-finite). */
DLTCAL_API int dltcal_vnlog_number(const dltcal_vnlog *v, int col,
                                   double *x /* out */, dltcal_error *err);

/* The line number of the current row, and the input's name. */
DLTCAL_API long dltcal_vnlog_line(const dltcal_vnlog *v);
DLTCAL_API const char *dltcal_vnlog_name(const dltcal_vnlog *v);

/* ---------------------------------------------------------------------------
 * Camera models: mrcal's .cameramodel files (a Python dict literal).
 */

/* A camera model as mrcal stores it. */
typedef struct {
    char lensmodel[160];   /* e.g. "LENSMODEL_PINHOLE" */
    int nintrinsics;
    double *intrinsics;    /* [nintrinsics]: fx fy cx cy, then distortion */
    double extrinsics[6];  /* rt_cam_ref: Rodrigues r, then t */
    unsigned imagersize[2];/* width, height */
} dltcal_model;

/* Read a .cameramodel file ("-": standard input). Strict: comments and
 * unknown keys are skipped (valid_intrinsics_region, icam_intrinsics,
 * optimization_inputs, ...), but a duplicate key, a missing lensmodel /
 * intrinsics / extrinsics / imagersize, a number of intrinsics that does
 * not match the lens model (mrcal's counts), a non-finite number, or
 * anything after the closing brace is an error naming file and line.
 * m (out): filled on success; free its intrinsics with dltcal_model_free.
 * Returns DLTCAL_OK, DLTCAL_EIO, DLTCAL_EPARSE, DLTCAL_EUNSUPPORTED (a lens
 * model mrcal does not know), DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_model_read(const char *path, dltcal_model *m /* out */,
                                 dltcal_error *err);

/* The same, from text of len bytes; name is used in messages. */
DLTCAL_API int dltcal_model_parse(const char *text, size_t len,
                                  const char *name, dltcal_model *m /* out */,
                                  dltcal_error *err);

/* Free the intrinsics of m (m itself is the caller's). */
DLTCAL_API void dltcal_model_free(dltcal_model *m);

/* Write m to path, every number with 17 significant digits, so that mrcal's
 * readers get back exactly these doubles. The file is written whole or not
 * at all: to a temporary name in the same directory, then renamed. comment
 * (may be NULL) is written as '#' lines at the top, one per line of it,
 * each quoted for a terminal (DLTCAL_QUOTE_TERMINAL: a control cannot end
 * the comment). path "-" writes to standard output. Returns DLTCAL_OK,
 * DLTCAL_EIO, DLTCAL_EINVAL (a non-finite number, nintrinsics < 4, or a
 * lens model mrcal does not know with nintrinsics). */
DLTCAL_API int dltcal_model_write(const char *path, const dltcal_model *m,
                                  const char *comment, dltcal_error *err);

/* A LENSMODEL_PINHOLE model of cam (fx fy cx cy; R as a Rodrigues vector).
 * The skew of cam has no place in mrcal's models and is dropped; *skew_lost
 * (may be NULL) receives it. m->intrinsics is allocated (dltcal_model_free).
 * Returns DLTCAL_OK or DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_model_from_camera(const dltcal_camera *cam,
                                        unsigned width, unsigned height,
                                        dltcal_model *m /* out */,
                                        double *skew_lost /* out, may be NULL */);

/* The pinhole camera of m (skew 0). Returns DLTCAL_OK, or
 * DLTCAL_EUNSUPPORTED if m is not LENSMODEL_PINHOLE. */
DLTCAL_API int dltcal_model_to_camera(const dltcal_model *m,
                                      dltcal_camera *cam /* out */);

/* A model of lens and pose: lens->lensmodel's name and intrinsics, the
 * pose as rt_cam_ref. The skew has no place in mrcal's models and is
 * dropped; *skew_lost (may be NULL) receives it. m->intrinsics is
 * allocated (dltcal_model_free). Returns DLTCAL_OK, DLTCAL_EINVAL (an
 * unknown lens model, a number not finite, fx or fy not positive, R not a
 * rotation to 1e-9) or DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_model_from_lens(const dltcal_lens *lens,
                                      const dltcal_pose *pose, unsigned width,
                                      unsigned height, dltcal_model *m /* out */,
                                      double *skew_lost /* out, may be NULL */);

/* The lens (skew 0) and pose of m. Returns DLTCAL_OK,
 * DLTCAL_EUNSUPPORTED for a lens model the core lacks (the splined and
 * CAHVOR families, ...), or DLTCAL_EINVAL for what is not a camera (a
 * number not finite, fx or fy not positive). */
DLTCAL_API int dltcal_model_to_lens(const dltcal_model *m,
                                    dltcal_lens *lens /* out */,
                                    dltcal_pose *pose /* out */);

/* ---------------------------------------------------------------------------
 * mrcal's optimization_inputs: a flat-board calibration stored in its
 * .cameramodel the way mrcal 2.x stores its own (see dltcal-formats(5)),
 * so that mrcal's tools (mrcal-show-residuals,
 * mrcal-show-residuals-board-observation,
 * mrcal-show-projection-uncertainty, mrcal.optimizer_callback) run on it.
 * A 3D target has no such representation in mrcal 2.2.
 */

/* One camera's calibration from views of a flat grid of corners (a
 * chessboard, the corners of `dltcal corners`): the views as
 * dltcal_calibrate_planar() or dltcal_calibrate_lens() left them (points,
 * weights, outlier marks, poses, status). The caller owns everything. */
typedef struct {
    size_t nviews;
    const dltcal_lens_view *views; /* [nviews]; views whose status is not
                                    * DLTCAL_OK are left out */
    int width_n, height_n;         /* the grid's corners along x and y */
    double spacing;                /* between corners (world unit): corner
                                    * (i, j) is at (i spacing, j spacing, 0) */
    unsigned fixed;                /* bits 1u << DLTCAL_PARAM_* held fixed (as
                                    * dltcal_lens_options.fixed) */
} dltcal_board_solve;

/* mrcal's optimization_inputs of solve, as base85 text (Python's
 * base64.b85encode alphabet) of a numpy .npz archive (a zip of stored
 * .npy entries) of mrcal.optimize()'s keyword arguments: the lens model,
 * intrinsics [1][nintrinsics] and image size of m (its skew-free
 * intrinsics: a calibration with skew has residuals mrcal would not
 * reproduce), no camera extrinsics (the camera is the reference), one
 * frame per view used with its pose as rt_cam_board, observations_board
 * [frames][height_n][width_n][3] (u, v, weight: the point's weight, 1 if
 * the view has none; -1 for an outlier and, at (-1, -1), for a corner
 * the view lacks, as mrcal marks them), the do_optimize_* flags (the
 * core's and the distortions' false when all of them are held fixed;
 * frames and extrinsics true (there are none, but mrcal's uncertainty
 * refuses false), calobject_warp false and None), no regularization,
 * no outlier rejection (the outliers are marked), and
 * observed_pixel_uncertainty = the residuals' noise per coordinate,
 * sqrt(cost / (2 n - parameters)).
 * text (out): malloc'ed, NUL-terminated, the caller's (dltcal_free());
 * *len (out, may be NULL) its length.
 * Returns DLTCAL_OK, DLTCAL_EINVAL (a NULL pointer, no view used, a grid
 * size or spacing not positive, a number that is not finite),
 * DLTCAL_EUNSUPPORTED (a point that is not a corner of the grid, two
 * points at one corner of a view, a point kept with a weight <= 0, which
 * mrcal would take for an outlier), DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_optimization_inputs(const dltcal_model *m,
                                          const dltcal_board_solve *solve,
                                          char **text /* out */,
                                          size_t *len /* out, may be NULL */,
                                          dltcal_error *err);

/* dltcal_model_write() with two more keys, 'icam_intrinsics': 0 and
 * 'optimization_inputs': the bytes of dltcal_optimization_inputs(m,
 * solve); solve NULL writes what dltcal_model_write() does. The file grows
 * by about 30 bytes per corner of the grid and view (e.g. 60 KiB for 20
 * views of a 10 x 10 board). Returns what both return. */
DLTCAL_API int dltcal_model_write_board(const char *path, const dltcal_model *m,
                                        const dltcal_board_solve *solve,
                                        const char *comment, dltcal_error *err);

/* A rig of cameras calibrated together from a flat board (dltcal_rig of
 * dltcal.h, refined). The caller owns everything. */
typedef struct {
    const dltcal_rig *rig;        /* its cameras (one lens model for all,
                                   * no skew), their poses in any world
                                   * frame, the board bodies taking part
                                   * (status DLTCAL_OK; no other body may
                                   * take part), the observations, weights
                                   * and outlier marks */
    const unsigned *imagersizes;  /* [2 ncams]: each camera's width, height */
    int width_n, height_n;        /* the grid's corners along x and y */
    double spacing;               /* rig->board[m] must be a corner
                                   * (i spacing, j spacing, 0) */
    double sigma_px;              /* the noise per coordinate the residuals
                                   * show (dltcal_rig_report's sigma_px);
                                   * 0: 1 */
} dltcal_rig_board_solve;

/* mrcal's optimization_inputs of a board rig, as
 * dltcal_optimization_inputs() but with the cameras of mrcal-calibrate-
 * cameras: intrinsics [ncams][nintrinsics], camera 0 the reference
 * (extrinsics_rt_fromref [ncams - 1][6]: each camera's pose from camera
 * 0's, whatever world frame the rig is in), a frame per board instant
 * taking part (frames_rt_toref: the board in camera 0's frame), an
 * observation per instant and camera that sees it, in that order
 * (observations_board [nobs][height_n][width_n][3], indices (frame,
 * camera, camera - 1)), outliers and observations of weight 0 at weight
 * -1, corners not seen at (-1, -1, -1); do_optimize_intrinsics_core
 * (distortions) true when some camera frees one of fx fy cx cy (of the
 * distortion): mrcal frees all cameras' alike, so a rig that holds some
 * of them has another minimum in mrcal's optimizer; observed_pixel_
 * uncertainty sigma_px; no regularization. Each camera's model then gets
 * it with icam_intrinsics its index (dltcal_model_write_rig_batch()).
 * text (out): malloc'ed, NUL-terminated, the caller's (dltcal_free());
 * *len (out, may be NULL) its length. Returns DLTCAL_OK, DLTCAL_EINVAL (a
 * NULL pointer, no camera, a grid size or spacing not positive, a number
 * that is not finite, no board instant taking part), DLTCAL_EUNSUPPORTED
 * (cameras of different lens models, a skew, a body that is not a board,
 * a board point that is not a corner of the grid, a corner seen twice by
 * one camera at one instant), DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_optimization_inputs_rig(const dltcal_rig_board_solve *solve,
                                              char **text /* out */,
                                              size_t *len /* out, may be NULL */,
                                              dltcal_error *err);


/* ---------------------------------------------------------------------------
 * A 3x4 projection matrix as text: 12 numbers, row-major, or the 11 DLT
 * coefficients L1..L11 (then P34 = 1), separated by white space (any line
 * breaks; '#' starts a comment to the end of line). Returns DLTCAL_OK,
 * DLTCAL_EIO, DLTCAL_EPARSE (not 11 or 12 numbers, a non-number, a
 * non-finite number, a NUL byte: the message says which and where).
 */
DLTCAL_API int dltcal_projection_read(const char *path,
                                      dltcal_projection *P /* out */,
                                      dltcal_error *err);
DLTCAL_API int dltcal_projection_parse(const char *text, size_t len,
                                       const char *name,
                                       dltcal_projection *P /* out */,
                                       dltcal_error *err);

/* ---------------------------------------------------------------------------
 * Correspondences, grouped by image.
 */

/* Where a correspondence came from, for messages and reports. */
typedef struct {
    long line;    /* line of the input row (points file or detections) */
    int tag_id;   /* AprilTag id, or -1 */
    int corner;   /* AprilTag corner 0..3, or -1 */
} dltcal_origin;

/* The correspondences of one image. */
typedef struct {
    char *name;             /* the image ("" for a file without an image
                             * column) */
    size_t n;
    dltcal_point3 *world;   /* [n] */
    dltcal_point2 *image;   /* [n], mrcal's pixel convention */
    dltcal_origin *origin;  /* [n] */
    double *weight;         /* [n], or NULL (every weight 1): mrcal's
                             * corner weights, 2^-level */
} dltcal_view;

/* A set of views, in the order their images first appear. */
typedef struct {
    size_t nviews;
    dltcal_view *views;
} dltcal_views;

DLTCAL_API void dltcal_views_free(dltcal_views *v);

/* Read mrcal's chessboard corners (what mrgingham writes, and
 * mrcal-calibrate-cameras --corners-cache reads): vnlog '# filename x y
 * [level]', one row per corner of a width_n x height_n grid, row-major,
 * each image's rows together. An image has width_n * height_n rows, or a
 * single row when no board was found (it is left out). A corner whose x,
 * y or level is '-', or negative, is missing; the others weigh 2^-level
 * (1 without the level column). The board is mrcal's: corner (row, col)
 * at X = col * spacing, Y = row * spacing, Z = 0. origin[i].line is the
 * corner's line, origin[i].corner its index in the grid.
 * Returns DLTCAL_OK, DLTCAL_EINVAL (spacing, width_n or height_n not
 * positive), DLTCAL_EIO, DLTCAL_EPARSE (a missing column, a bad number, an
 * image with another number of rows, an image given twice, a level above
 * 100: file:line; no image with a corner), DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_corners_read(const char *path, double spacing,
                                   int width_n, int height_n,
                                   dltcal_views *out /* out */,
                                   dltcal_error *err);

/* Read correspondences: vnlog with the columns X Y Z u v, and optionally
 * image (one view per distinct image; without it, one view). Pixels are in
 * mrcal's convention. Every number must be finite.
 * Returns DLTCAL_OK, DLTCAL_EIO, DLTCAL_EPARSE (a missing column, a bad
 * number: file:line), DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_points_read(const char *path, dltcal_views *out /* out */,
                                  dltcal_error *err);

/* Read caliscope's xy.csv (path, "-": standard input): comma-separated,
 * a header naming the columns, of which sync_index, cam_id, img_loc_x,
 * img_loc_y, obj_loc_x, obj_loc_y (and obj_loc_z, 0 when absent) are
 * read: the board points (obj_loc, the board's frame and unit) each
 * camera saw at each synchronized instant, at pixels in OpenCV's
 * convention (dltcal's). One view per camera and instant, named
 * "syncS-camC" (S the sync_index, C the cam_id; the `dltcal
 * calibrate-rig` globs 'sync*-cam0' ... name its cameras), in the order
 * they first appear; origin[i].line is the row's line. The pixels are in
 * the frames as the camera recorded them, whatever the rotation_count of
 * caliscope's camera_array.toml (dltcal-rigs(7)). Returns DLTCAL_OK,
 * DLTCAL_EINVAL (a NULL pointer), DLTCAL_EIO, DLTCAL_ENOMEM or
 * DLTCAL_EPARSE naming file and line (a missing column, a row of another
 * width, a field that is not a number, a sync_index or cam_id that is not
 * a whole number >= 0, a NUL byte, no rows). */
DLTCAL_API int dltcal_caliscope_read(const char *path, dltcal_views *out /* out */,
                                     dltcal_error *err);

/* ---------------------------------------------------------------------------
 * Target layouts: where each tag corner is on the target.
 * vnlog '# tag_id corner X Y Z'; corner is AprilTag's p[] index (0
 * bottom-left, 1 bottom-right, 2 top-right, 3 top-left of the tag as
 * printed); any length unit.
 */

typedef struct {
    int tag_id, corner;
    dltcal_point3 X;
    long line;
} dltcal_layout_point;

typedef struct {
    size_t n;
    dltcal_layout_point *points; /* sorted by tag_id, then corner */
} dltcal_layout;

/* Read a layout. A (tag_id, corner) given twice, a corner outside 0..3, a
 * negative or fractional id, or a bad number is an error naming file and
 * line. Returns DLTCAL_OK, DLTCAL_EIO, DLTCAL_EPARSE, DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_layout_read(const char *path, dltcal_layout *out /* out */,
                                  dltcal_error *err);
DLTCAL_API void dltcal_layout_free(dltcal_layout *l);

/* Write a layout as vnlog, whole or not at all. Returns DLTCAL_OK,
 * DLTCAL_EIO or DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_layout_write(const char *path, const dltcal_layout *l,
                                   const char *comment, dltcal_error *err);

/* The layout point of (tag_id, corner), or NULL. */
DLTCAL_API const dltcal_layout_point *
dltcal_layout_find(const dltcal_layout *l, int tag_id, int corner);

/* A flat tag board as mrcal's chessboard: the corners 0 of its tags on a
 * regular w x h grid of one spacing, (x0, y0) the first, row-major
 * (rows along y). */
typedef struct {
    int w, h;
    double spacing, x0, y0;
} dltcal_layout_grid;

/* The grid of layout l's corners 0. Returns DLTCAL_OK, or DLTCAL_EPARSE
 * naming why l is not such a board: a point off z = 0 (its line), fewer
 * than 4 tags, corners 0 not on one full regular grid (how many tags and
 * positions); DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_layout_grid_find(const dltcal_layout *l,
                                       dltcal_layout_grid *g /* out */,
                                       dltcal_error *err);

/* The row-major index on g of the board point X (rounded to the nearest
 * grid point), or -1 when X is off the grid by more than a tenth of its
 * spacing or outside it. */
DLTCAL_API long dltcal_layout_grid_cell(const dltcal_layout_grid *g,
                                        const dltcal_point3 *X);

/* ---------------------------------------------------------------------------
 * AprilTag detections.
 */

/* One detected tag. Pixels in mrcal's convention. */
typedef struct {
    int id, hamming;
    double margin;
    dltcal_point2 centre;
    dltcal_point2 p[4];  /* AprilTag's p[0..3]: the tag's own bottom-left,
                          * bottom-right, top-right, top-left outer corners */
    long line;           /* in the detections file (0 if detected here) */
} dltcal_tag;

/* The tags of one image. */
typedef struct {
    char *path;
    size_t ntags;
    dltcal_tag *tags;
} dltcal_tag_image;

typedef struct {
    size_t nimages;
    dltcal_tag_image *images;
} dltcal_detections;

/* AprilTag's coordinates are mrcal's plus this, in both axes: measured with
 * the `apriltag` command's defaults on rendered images with known truth
 * (a mean of 0.506 px over 192 corners; tests/check_endtoend.c keeps it). */
#define DLTCAL_APRILTAG_OFFSET 0.5

/* Read what `apriltag --vnlog` (or `dltcal detect`) prints: the legend
 * '# path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt
 * ylt', one summary row per image ('path N - - ...'), one row per tag.
 * Unless mrcal_pixels is set, the coordinates are in AprilTag's convention
 * and are moved to mrcal's here, once (minus DLTCAL_APRILTAG_OFFSET).
 * Returns DLTCAL_OK, DLTCAL_EIO, DLTCAL_EPARSE (a missing column, a bad
 * number, a row that is neither a summary nor a tag: file:line),
 * DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_detections_read(const char *path, int mrcal_pixels,
                                      dltcal_detections *out /* out */,
                                      dltcal_error *err);
DLTCAL_API void dltcal_detections_free(dltcal_detections *d);

/* The AprilTag families the detector knows, the default first: libapriltag's
 * names, each also the prefix of libapriltag's name_create() and
 * name_destroy(). */
#define DLTCAL_TAG_FAMILY_LIST(X)                                              \
    X(tag36h11) X(tag36h10) X(tag25h9) X(tag16h5) X(tagCircle21h7)             \
    X(tagCircle49h12) X(tagCustom48h12) X(tagStandard41h12)                    \
    X(tagStandard52h13)

/* The name of the i-th family of DLTCAL_TAG_FAMILY_LIST ("tag36h11" for 0,
 * the default), static; NULL past the last: `for (size_t i = 0;
 * dltcal_tag_family_name(i); i++)` visits them all. */
DLTCAL_API const char *dltcal_tag_family_name(size_t i);

/* Detector settings; a zeroed struct means the `apriltag` command's
 * defaults (tag36h11, no decimation, 1 thread, edges refined, no blur, at
 * most 1 corrected bit) and images read by mrcal's loader. */
typedef struct {
    const char *family;   /* one of DLTCAL_TAG_FAMILY_LIST; NULL:
                           * "tag36h11" */
    double decimate;      /* 0: 1 (none) */
    int threads;          /* 0: 1 */
    int no_refine_edges;  /* nonzero: AprilTag's refine_edges off */
    double blur;          /* quad_sigma; 0: none, negative sharpens */
    int max_hamming;      /* 0: 1 */
    int apriltag_jpeg;    /* nonzero: decode JPEG with AprilTag's own
                           * baseline decoder (pjpeg) instead of mrcal's */
    unsigned long max_pixels; /* an image with more pixels is refused from
                           * its header, before it is read; 0:
                           * DLTCAL_MAX_IMAGE_PIXELS */
} dltcal_detect_options;

/* The largest image dltcal_detector_detect() reads by default, in pixels
 * (2^28: 16384 x 16384); raise it with dltcal_detect_options.max_pixels.
 * The detector also needs DLTCAL_MIN_IMAGE_SIDE pixels on each side after
 * decimation (libapriltag crashes on images 2 pixels tall), and runs at
 * most DLTCAL_MAX_THREADS threads. */
#ifndef DLTCAL_MAX_IMAGE_PIXELS
#define DLTCAL_MAX_IMAGE_PIXELS (1ul << 28)
#endif
#define DLTCAL_MIN_IMAGE_SIDE 16
#define DLTCAL_MAX_THREADS 256

/* A libapriltag detector, made once for many images. */
typedef struct dltcal_detector dltcal_detector;

/* Make a detector. opt may be NULL (defaults). out (out): owned by the
 * caller (dltcal_detector_free). Returns DLTCAL_OK, DLTCAL_EUNSUPPORTED (an
 * unknown family; the message lists the known ones), DLTCAL_EINVAL (a
 * decimation below 1, threads below 0 or above DLTCAL_MAX_THREADS),
 * DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_detector_create(const dltcal_detect_options *opt,
                                      dltcal_detector **out /* out */,
                                      dltcal_error *err);
DLTCAL_API void dltcal_detector_free(dltcal_detector *d);

/* Detect the tags in the image at path (PNG, JPEG or PGM, any bit depth or
 * colour: converted to 8-bit grey). out (out): the path and the tags, in
 * mrcal's pixel convention, owned by the caller (dltcal_tag_image_free).
 * Only regular files are read (a FIFO would block). Returns DLTCAL_OK,
 * DLTCAL_EIO (cannot read or decode the image; not a regular file),
 * DLTCAL_EUNSUPPORTED (more pixels than max_pixels, or fewer than
 * DLTCAL_MIN_IMAGE_SIDE on a side after decimation: the message says
 * which), DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_detector_detect(dltcal_detector *d, const char *path,
                                      dltcal_tag_image *out /* out */,
                                      dltcal_error *err);
DLTCAL_API void dltcal_tag_image_free(dltcal_tag_image *t);

/* Join detections and a layout into one view per image: every corner of
 * every tag the layout knows becomes a correspondence, its origin naming
 * the tag, corner and line. Tags the layout lacks, and tags seen twice in
 * one image (both are dropped: which is which cannot be known), are not
 * errors: they are described in *notes (malloc'ed, one line each; NULL if
 * none; the caller's: dltcal_free()). Returns DLTCAL_OK or DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_views_from_detections(const dltcal_detections *d,
                                            const dltcal_layout *l,
                                            dltcal_views *out /* out */,
                                            char **notes /* out */);

/* ---------------------------------------------------------------------------
 * Files
 */

/* Write size bytes to path whole or not at all: to a temporary file
 * ".NAME.dltcal-tmp-XXXXXX" in the same directory, synced, then renamed
 * over path. A symlink is written through: the file it names is replaced
 * (beside it), the link kept. Anything that is not a regular file or a
 * symlink to one (a FIFO, a device such as /dev/null, a directory) is
 * refused, since renaming over it would replace it. "-" writes to standard
 * output. A crash or SIGKILL while writing can leave a
 * .NAME.dltcal-tmp-XXXXXX file (never a partly written NAME): it is
 * dltcal's and may be removed. Returns DLTCAL_OK, DLTCAL_EINVAL or
 * DLTCAL_EIO (the message says why). */
DLTCAL_API int dltcal_file_write(const char *path, const void *data,
                                 size_t size, dltcal_error *err);

/* Whether dltcal_file_write() could write path, without writing: what it
 * names is a regular file (symlinks followed) or nothing yet, in a folder
 * that is there; "-" (standard output) is. For a program's outputs,
 * checked before it computes them (permissions and space are known only
 * when writing). Returns DLTCAL_OK, DLTCAL_EINVAL (NULL or '') or
 * DLTCAL_EIO (the message names path and why). */
DLTCAL_API int dltcal_file_check(const char *path, dltcal_error *err);

/* Files written together, whole or not at all, at the cost of about one
 * sync instead of one per file: dltcal_file_batch_add() writes each file's
 * bytes to a temporary file beside it, dltcal_file_batch_commit() syncs
 * them all, renames them over their paths and syncs each folder once. A
 * zeroed struct is an empty batch; its arrays are the batch's own
 * (malloc'ed), freed by the commit or dltcal_file_batch_abort(). */
typedef struct {
    size_t n, cap;
    char **temp;     /* [n]: the temporary files, written and closed */
    char **target;   /* [n]: the path each one becomes (symlinks followed) */
} dltcal_file_batch;

/* Add size bytes for path to b: path is checked as dltcal_file_write()
 * checks it and the bytes are written to ".NAME.dltcal-tmp-XXXXXX" beside
 * it, not yet synced (on Linux their writing to the disk is begun, so that
 * the commit's syncs have less to wait for): nothing is in place until
 * the commit. "-" writes to
 * standard output at once. On failure the whole batch is given up (every
 * temporary removed, b emptied). Returns DLTCAL_OK, DLTCAL_EINVAL,
 * DLTCAL_ENOMEM or DLTCAL_EIO (the message names path and why). */
DLTCAL_API int dltcal_file_batch_add(dltcal_file_batch *b, const char *path,
                                     const void *data, size_t size,
                                     dltcal_error *err);

/* Put every file of b in place: sync every temporary file (on several
 * threads, so that the file system commits them together), then rename
 * each over its path in the order added, then sync each folder once. If a
 * sync fails, nothing is renamed and every temporary is removed. If a
 * rename fails (rare: the temporary is in the target's own folder), the
 * files renamed before it that were new are removed again, those that
 * replaced a file keep their new contents (the old ones are gone), and the
 * temporaries left are removed. b is emptied in every case. A crash (or
 * SIGKILL) at any moment leaves each path either as it was or whole with
 * its new contents, never partly written, plus possibly
 * .NAME.dltcal-tmp-XXXXXX files, which are dltcal's and may be removed;
 * before the folders are synced, a crash may keep some renames and lose
 * others. If a folder cannot be synced, the files are in place but may
 * not survive a crash, and the status says so. Returns DLTCAL_OK, DLTCAL_ENOMEM or DLTCAL_EIO (the first
 * failing file, in the order added, named). */
DLTCAL_API int dltcal_file_batch_commit(dltcal_file_batch *b, dltcal_error *err);

/* Move every file of from to the end of b, in from's order, and empty
 * from: nothing is written, synced or renamed. Batches filled apart (on
 * several threads, each its own, with dltcal_file_batch_add() or
 * dltcal_model_write_batch()) are so joined, in the order the caller
 * chooses, and committed as one. On failure both are given up (every
 * temporary of either removed, both emptied). Returns DLTCAL_OK,
 * DLTCAL_EINVAL (b or from NULL, or the same batch) or DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_file_batch_merge(dltcal_file_batch *b, dltcal_file_batch *from,
                                       dltcal_error *err);

/* Give up b: remove every temporary file, empty b. */
DLTCAL_API void dltcal_file_batch_abort(dltcal_file_batch *b);

/* dltcal_model_write_board() into the batch b (dltcal_file_batch_add()):
 * in place only when b is committed; solve NULL writes what
 * dltcal_model_write() does. On failure b is given up. Returns what
 * dltcal_model_write_board() returns, or DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_model_write_batch(dltcal_file_batch *b, const char *path,
                                        const dltcal_model *m,
                                        const dltcal_board_solve *solve,
                                        const char *comment, dltcal_error *err);

/* dltcal_model_write_batch() of one camera of a rig: the model m with
 * 'icam_intrinsics': icam_intrinsics and 'optimization_inputs': inputs
 * (the text of dltcal_optimization_inputs_rig(); NULL: neither key), into
 * the batch b (in place only when b is committed). On failure b is given
 * up. Returns what dltcal_model_write() returns, DLTCAL_EINVAL (a NULL
 * pointer, icam_intrinsics negative) or DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_model_write_rig_batch(dltcal_file_batch *b, const char *path,
                                            const dltcal_model *m, int icam_intrinsics,
                                            const char *inputs, const char *comment,
                                            dltcal_error *err);

/* ---------------------------------------------------------------------------
 * Images
 */

/* The width and height of a PNG, JPEG, PGM/PPM, BMP or TIFF file (TIFF in
 * either byte order, ImageWidth and ImageLength of its first IFD, SHORT or
 * LONG), from its header (nothing is decoded). Returns DLTCAL_OK,
 * DLTCAL_EIO (cannot open, or not a regular file), DLTCAL_EUNSUPPORTED
 * (none of those formats, or BigTIFF), DLTCAL_EPARSE (a header that is
 * truncated, points beyond the end of the file, or claims 0 pixels or
 * more than DLTCAL_MAX_IMAGE_PIXELS; the message says which). */
DLTCAL_API int dltcal_image_size(const char *path, unsigned *width /* out */,
                                 unsigned *height /* out */, dltcal_error *err);

/* ---------------------------------------------------------------------------
 * DLT coefficient files (DLTdv, DLTcal, easyWand, Argus, Anipose): 11 rows
 * (8 for a plane's 2D DLT), one column per camera, the numbers separated
 * by commas (blanks are accepted too), no header. See dltcal_dlt(5).
 */

/* Parse len bytes of text (name is used in messages) as a table of rows
 * (11 or 8) coefficients per camera.
 * ncams (out): the number of columns.
 * coefs (out): malloc'ed, owned by the caller (dltcal_free()), camera-major:
 *   camera c's coefficient k (0-based: L1 is k = 0) is coefs[c * rows + k].
 * Returns DLTCAL_OK, DLTCAL_EINVAL, DLTCAL_ENOMEM, or DLTCAL_EPARSE (with
 * the line: a field that is not a finite number, a NUL byte, rows of
 * unequal width, not exactly rows rows). */
DLTCAL_API int dltcal_dlt_parse(const char *text, size_t len, const char *name,
                                int rows, size_t *ncams /* out */,
                                double **coefs /* out */, dltcal_error *err);

/* The same from the file path ("-": standard input). Also DLTCAL_EIO. */
DLTCAL_API int dltcal_dlt_read(const char *path, int rows,
                               size_t *ncams /* out */, double **coefs /* out */,
                               dltcal_error *err);

/* Write coefs (camera-major, as dltcal_dlt_parse() returns them) as a
 * coefficient file, every number at %.17g, whole or not at all
 * (dltcal_file_write()). Returns DLTCAL_OK, DLTCAL_EINVAL (a non-finite
 * coefficient, named), DLTCAL_ENOMEM, DLTCAL_EIO. */
DLTCAL_API int dltcal_dlt_write(const char *path, int rows, size_t ncams,
                                const double *coefs, dltcal_error *err);

/* Read an 11-row file as cameras: P (P34 = 1) moved from the pixel
 * convention conv into dltcal's (dltcal_projection_from_convention()).
 * heights[nheights]: the image height of every camera (nheights = ncams)
 * or of all (nheights = 1); needed only when conv flips y (may be NULL
 * otherwise). P (out): malloc'ed [*ncams], owned by the caller
 * (dltcal_free()).
 * Returns what dltcal_dlt_read() returns, and DLTCAL_EINVAL for a missing
 * or wrong height. */
DLTCAL_API int dltcal_dlt_read_cameras(const char *path, dltcal_pixels conv,
                                       size_t nheights, const double *heights,
                                       size_t *ncams /* out */,
                                       dltcal_projection **P /* out */,
                                       dltcal_error *err);

/* Write ncams cameras as an 11-row file in the pixel convention conv
 * (heights as above). Returns what dltcal_dlt_write() returns, and
 * DLTCAL_EORIGIN when a camera has P34 = 0 (the message names it: move the
 * world origin off its principal plane). */
DLTCAL_API int dltcal_dlt_write_cameras(const char *path, dltcal_pixels conv,
                                        size_t nheights, const double *heights,
                                        size_t ncams, const dltcal_projection *P,
                                        dltcal_error *err);

/* The same into the batch b (dltcal_file_batch_add()): in place only when
 * b is committed, with a command's other outputs. On failure b is given
 * up. Returns what dltcal_dlt_write_cameras() returns. */
DLTCAL_API int dltcal_dlt_write_cameras_batch(dltcal_file_batch *b, const char *path,
                                              dltcal_pixels conv, size_t nheights,
                                              const double *heights, size_t ncams,
                                              const dltcal_projection *P,
                                              dltcal_error *err);

/* One camera's profile, the row Argus, easyWand and DLTdv 8 read with the
 * DLT coefficients of undistorted pixels: cam# f w h cx cy AR k1 k2 t1 t2
 * k3 (dltcal-dlt(5) says what each tool makes of each field). The
 * distortion is OpenCV's 5-parameter model (t1 t2 are its p1 p2) in the
 * normalized point ((u - cx) / f, (v - cy) / f), one focal length, no
 * skew, in the profile's pixel convention. */
typedef struct {
    double f;             /* focal length (px), for both axes */
    double width, height; /* the image (px) */
    double cx, cy;        /* principal point, in the profile's convention */
    double aspect;        /* written as 1 (see dltcal-dlt(5)) */
    double k1, k2, t1, t2, k3;
} dltcal_profile;

/* The profile of a lens camera of an image width x height in the pixel
 * convention conv: f the mean of fx and fy; cx, cy moved into conv; a
 * convention that flips y negates t1 (OpenCV's p1). The profile holds the
 * camera exactly when fx = fy and the skew is 0; max_move_px (out, may be
 * NULL) says by how much it misses otherwise: the largest distance
 * between the camera's distorted pixel and the profile's for the same
 * undistorted pixel (that of the DLT of lens's fx fy cx cy and skew), over
 * a 9 x 9 grid of the image. Returns DLTCAL_OK, DLTCAL_EINVAL (a NULL
 * pointer, a zero size, an unknown model or convention, fx or fy not
 * positive),
 * DLTCAL_ENONFINITE, or DLTCAL_EUNSUPPORTED for a lens model the profile
 * cannot hold (anything but LENSMODEL_PINHOLE, OPENCV4 and OPENCV5). */
DLTCAL_API int dltcal_profile_from_lens(const dltcal_lens *lens, unsigned width,
                                        unsigned height, dltcal_pixels conv,
                                        dltcal_profile *profile /* out */,
                                        double *max_move_px /* out, may be NULL */);

/* Write n profiles to path, one row each, cam# (from 1) then the fields
 * at 17 digits, separated by blanks (numpy.loadtxt and MATLAB's load
 * read it); whole or not at all (dltcal_file_write()). Returns DLTCAL_OK,
 * DLTCAL_EINVAL, DLTCAL_ENONFINITE, DLTCAL_ENOMEM or DLTCAL_EIO. */
DLTCAL_API int dltcal_profile_write(const char *path, size_t n,
                                    const dltcal_profile *profiles,
                                    dltcal_error *err);

/* The same into the batch b, as dltcal_dlt_write_cameras_batch(). */
DLTCAL_API int dltcal_profile_write_batch(dltcal_file_batch *b, const char *path,
                                          size_t n, const dltcal_profile *profiles,
                                          dltcal_error *err);
/* Read the camera profiles of path ("-": standard input), one row per
 * camera, numbers separated by blanks or commas, '#' lines skipped: rows
 * of 12 (easyWand's, DLTdv 8's and what dltcal_profile_write() writes:
 * cam# f w h cx cy AR k1 k2 t1 t2 k3, cam# counting the rows from 1) or
 * of 17 (Argus's NAME-sba-profile.txt: f cx cy AR s r2 r4 t1 t2 r6 q0 qi
 * qj qk tx ty tz; r2 r4 r6 are k1 k2 k3; the skew s must be 0; the pose,
 * q and t, is left out; width and height are 2 cx and 2 cy, as in the
 * profiles Argus writes), all rows of one kind. aspect is the column as
 * read (see dltcal_lens_from_profile()). profiles (out): malloc'ed [*n],
 * the caller's (dltcal_free()). Returns DLTCAL_OK, DLTCAL_EINVAL (a NULL
 * pointer), DLTCAL_EIO, DLTCAL_ENOMEM, DLTCAL_EUNSUPPORTED (a skew), or
 * DLTCAL_EPARSE naming file and line (a field that is not a finite
 * number, a row of another length, cam# out of order, a focal length or
 * image size not positive, a NUL byte, no row). */
DLTCAL_API int dltcal_profile_read(const char *path, size_t *n /* out */,
                                   dltcal_profile **profiles /* out */,
                                   dltcal_error *err);

/* The lens of a profile whose cx, cy (and pixels) are in the pixel
 * convention conv, in dltcal's convention: fx = f; fy = f, or f times
 * aspect when aspect is neither 0 nor 1 (easyWand's seventh column may be
 * a flag of the primary camera: 0 or 1 mean no aspect); cx, cy moved from
 * conv (its image height p->height); k1 k2 p1 p2 k3 = k1 k2 t1 t2 k3,
 * with t1 negated when conv flips y (dltcal_profile_from_lens() read
 * back); the smallest lens model that holds them: LENSMODEL_PINHOLE when
 * all five are 0, OPENCV4 when k3 is, else OPENCV5; no skew. Returns
 * DLTCAL_OK, DLTCAL_EINVAL (a NULL pointer, an unknown convention, f not
 * positive, a negative aspect, a height not positive where conv needs it)
 * or DLTCAL_ENONFINITE. */
DLTCAL_API int dltcal_lens_from_profile(const dltcal_profile *p, dltcal_pixels conv,
                                        dltcal_lens *lens /* out */);

/* ---------------------------------------------------------------------------
 * Tracks: points followed over frames by several cameras, for
 * triangulation and the rig calibration. Three formats are read: vnlog
 * (`# frame point camera u v`: camera 1-based, frame and point whole
 * numbers, '-' in u or v for unseen) and DLTdv's and Argus's xypts.csv (a
 * header `pt1_cam1_X,pt1_cam1_Y,pt1_cam2_X,...` or Argus's
 * `Track 1_cam_1_x,...`, one row per frame numbered from 1, NaN or empty
 * for unseen), told apart by their content; and DeepLabCut's CSV, one file
 * per camera (dltcal_deeplabcut_read()). dltcal-dlt(5) has the details.
 *
 * They are kept sparse, as a list of observations: memory grows with what
 * the cameras saw, never with frames x points. The observations of one
 * point in one frame (its cameras, ascending) are a sighting; sightings
 * are in the order of their frame, then their point, so that a frame's
 * are consecutive (frame_first) and a point's cameras are one range.
 */

/* The formats, as dltcal_tracks.format says which was read. */
typedef enum {
    DLTCAL_TRACKS_VNLOG = 0,     /* # frame point camera u v */
    DLTCAL_TRACKS_XYPTS = 1,     /* DLTdv's and Argus's xypts.csv */
    DLTCAL_TRACKS_DEEPLABCUT = 2 /* DeepLabCut's CSV, a file per camera */
} dltcal_tracks_format;

/* One camera's pixel of a point. */
typedef struct {
    unsigned camera;     /* 0-based: the camera's place in the camera list */
    dltcal_point2 q;     /* the pixel as read, in the file's own pixel
                          * convention; finite */
} dltcal_track_obs;

/* One point in one frame, and the cameras that saw it. */
typedef struct {
    size_t frame, point; /* indices into dltcal_tracks.frame and .point */
    size_t first, n;     /* its observations: obs[first .. first + n),
                          * n >= 1, cameras ascending, each at most once */
} dltcal_sighting;

/* Tracks. Every array is the library's (dltcal_tracks_free()). */
typedef struct {
    size_t ncams;
    size_t nframes;
    long *frame;             /* [nframes]: the frames' numbers, ascending:
                              * every frame the file names (xypts: 1 to its
                              * rows), seen or not */
    size_t *frame_first;     /* [nframes + 1]: frame f's sightings are
                              * sighting[frame_first[f] .. frame_first[f+1]) */
    size_t npoints;
    long *point;             /* [npoints]: the points' numbers, ascending
                              * (xypts: the N of ptN; DeepLabCut: 1, 2, ...
                              * in the order the first file names them) */
    char **point_name;       /* [npoints], or NULL: DeepLabCut's names
                              * ("bodypart", or "individual/bodypart") */
    size_t nsightings;
    dltcal_sighting *sighting; /* [nsightings]: by frame, then point */
    size_t nobs;
    dltcal_track_obs *obs;   /* [nobs]: by sighting */
    dltcal_tracks_format format;
} dltcal_tracks;

/* Read tracks of ncams cameras from path ("-": standard input), or from
 * len bytes of text, vnlog or xypts.csv. t (out): owned by the caller
 * (dltcal_tracks_free), zeroed on failure. Returns DLTCAL_OK,
 * DLTCAL_EIO, DLTCAL_ENOMEM, DLTCAL_EINVAL (a NULL pointer, ncams 0 or
 * above 65535), or DLTCAL_EPARSE naming file and line (a camera outside
 * 1..ncams, an observation given twice, a '-' in frame, point or camera,
 * a non-finite pixel, an xypts column that is not ptN_camC_X/Y, given
 * twice or missing, a point's name without its number, rows of the wrong
 * width, a blank line between frames, a NUL byte, no observations, a file
 * larger than DLTCAL_MAX_TRACKS_BYTES). */
DLTCAL_API int dltcal_tracks_read(const char *path, size_t ncams,
                                  dltcal_tracks *t /* out */, dltcal_error *err);
DLTCAL_API int dltcal_tracks_parse(const char *text, size_t len,
                                   const char *name, size_t ncams,
                                   dltcal_tracks *t /* out */,
                                   dltcal_error *err);

/* Read DeepLabCut's CSV of each of ncams cameras, paths[ncams] (one file
 * per camera, "-" for standard input at most once), or texts[ncams] of
 * lens[ncams] bytes named names[ncams]: the header rows scorer, (in
 * multi-animal projects) individuals, bodyparts and coords, then a row per
 * frame: its number, then x, y and likelihood of each point. A point is a
 * body part, or an individual's body part ("individual/bodypart"),
 * matched across the files by its name; it is unseen in a frame where x
 * or y is empty or NaN, or its likelihood is NaN or below min_likelihood
 * (0: keep every point DeepLabCut wrote). t (out) as dltcal_tracks_read().
 * Returns the statuses of dltcal_tracks_read(); DLTCAL_EPARSE also for a
 * header that is not DeepLabCut's (the message says which row), a column
 * given twice, a point without its x, y or likelihood, a frame number that
 * is not a whole number (DeepLabCut's labelled-data files, indexed by
 * image, are not tracks), a frame given twice; DLTCAL_EINVAL also for
 * min_likelihood negative or not finite. */
DLTCAL_API int dltcal_deeplabcut_read(size_t ncams, const char *const *paths,
                                      double min_likelihood,
                                      dltcal_tracks *t /* out */,
                                      dltcal_error *err);
DLTCAL_API int dltcal_deeplabcut_parse(size_t ncams, const char *const *texts,
                                       const size_t *lens,
                                       const char *const *names,
                                       double min_likelihood,
                                       dltcal_tracks *t /* out */,
                                       dltcal_error *err);

/* Free what t holds and zero it (NULL is accepted). */
DLTCAL_API void dltcal_tracks_free(dltcal_tracks *t);

/* The sighting of point index point in frame index frame, or
 * t->nsightings when there is none (a binary search in the frame's). */
DLTCAL_API size_t dltcal_tracks_find(const dltcal_tracks *t, size_t frame,
                                     size_t point);

/* Write DLTdv's xyzpts.csv (header pt1_X,pt1_Y,pt1_Z,... for every point
 * of t, by its number) and xyzres.csv (pt1_dltres,...: the DLTdv
 * residual, sqrt(sum / (2n - 3))) of the triangulated sightings: X and
 * res [t->nsightings]. DLTdv reads a row as a frame: the rows are the
 * frames from min(1, t->frame[0]) to the last, NaN where a frame or a
 * point was not triangulated (status not DLTCAL_OK). Either path may be
 * NULL (not written); both are written whole or neither
 * (dltcal_file_batch_commit()), at 17 digits. This table is frames x points, however sparse the
 * tracks: it is refused (DLTCAL_EINVAL, named) above
 * max(DLTCAL_MAX_XYZPTS_CELLS, 64 t->nsightings) cells. Returns
 * DLTCAL_OK, DLTCAL_EINVAL, DLTCAL_ENOMEM or DLTCAL_EIO. */
DLTCAL_API int dltcal_xyzpts_write(const char *xyzpts, const char *xyzres,
                                   const dltcal_tracks *t,
                                   const dltcal_point3 *X,
                                   const dltcal_triangulation *res,
                                   dltcal_error *err);

/* The same into the batch b (dltcal_file_batch_add()): in place only when
 * b is committed, with a command's other outputs. On failure b is given
 * up. Returns what dltcal_xyzpts_write() returns. */
DLTCAL_API int dltcal_xyzpts_write_batch(dltcal_file_batch *b, const char *xyzpts,
                                         const char *xyzres,
                                         const dltcal_tracks *t,
                                         const dltcal_point3 *X,
                                         const dltcal_triangulation *res,
                                         dltcal_error *err);

/* A wand of known length: the distance between points a and b (indices
 * into t->point) in every frame where both were triangulated. */
typedef struct {
    size_t frames;      /* frames where both ends were triangulated */
    double length;      /* the known length */
    double mean, sd;    /* of the measured length (sd: n - 1) */
    double score_pct;   /* 100 sd / mean: Argus's and easyWand's wand score */
    double scale;       /* length / mean: the factor that would correct
                         * the rig's scale */
} dltcal_wand;

/* Measure the wand from the triangulated sightings X and res
 * [t->nsightings]. Returns DLTCAL_OK, DLTCAL_EINVAL (bad arguments,
 * a == b) or DLTCAL_ETOOFEW (no frame has both ends). */
DLTCAL_API int dltcal_wand_measure(const dltcal_tracks *t, const dltcal_point3 *X,
                                   const dltcal_triangulation *res, size_t a,
                                   size_t b, double length,
                                   dltcal_wand *w /* out */);

/* ---------------------------------------------------------------------------
 * Other programs' camera files: OpenCV's FileStorage (YAML, XML), ROS
 * camera_info, COLMAP's cameras.txt and images.txt, Kalibr's camchain and
 * Anipose's calibration.toml (dltcal-formats(5): the fields, the
 * conventions, and where each project's own reader was checked). Every
 * writer writes whole or not at all (dltcal_file_write()), every number
 * with 17 significant digits in the C locale, and refuses by name what the
 * format cannot hold exactly (a skew other than 0, a lens model it lacks)
 * with DLTCAL_EUNSUPPORTED. Readers give back exactly what the writers
 * wrote. Pixels are dltcal's ((0,0) the centre of the top-left pixel);
 * COLMAP's are converted where they are read and written.
 */

/* One camera as these formats hold it. */
typedef struct {
    char name[64];           /* the file's name for it (e.g. "cam0") */
    dltcal_lens lens;        /* skew at DLTCAL_PARAM_SKEW */
    double rt[6];            /* world to camera (rt_cam_ref): Rodrigues r, t */
    unsigned imagersize[2];  /* width, height */
} dltcal_xcamera;

/* The camera of an mrcal model, named name (truncated to 63 bytes).
 * Returns DLTCAL_OK, or DLTCAL_EUNSUPPORTED (named) for a lens model the
 * core lacks (splined, CAHVOR, ...). */
DLTCAL_API int dltcal_xcamera_from_model(const dltcal_model *m,
                                         const char *name,
                                         dltcal_xcamera *c /* out */,
                                         dltcal_error *err);

/* The mrcal model of c. m->intrinsics is allocated (dltcal_model_free).
 * Returns DLTCAL_OK, DLTCAL_EUNSUPPORTED (a skew other than 0: mrcal's
 * models have none), DLTCAL_EINVAL (an unknown lens model) or
 * DLTCAL_ENOMEM. */
DLTCAL_API int dltcal_xcamera_to_model(const dltcal_xcamera *c,
                                       dltcal_model *m /* out */,
                                       dltcal_error *err);

/* OpenCV's FileStorage: image_width, image_height, camera_matrix and
 * distortion_coefficients (!!opencv-matrix, 4, 5 or 8 x 1; LENSMODEL_PINHOLE
 * as 4 zeros), and avg_reprojection_error when rms is finite (NAN: none).
 * xml 0 writes YAML with a "%YAML 1.1" header and "---" (read by
 * cv2.FileStorage and by libyaml/PyYAML), xml 1 OpenCV's XML. One camera;
 * its pose is not written. Returns DLTCAL_OK, DLTCAL_EUNSUPPORTED,
 * DLTCAL_EINVAL (a non-finite number), DLTCAL_ENOMEM, DLTCAL_EIO. */
DLTCAL_API int dltcal_opencv_write(const char *path, const dltcal_xcamera *c,
                                   double rms, int xml, dltcal_error *err);

/* ROS camera_info YAML: plumb_bob (5 coefficients; LENSMODEL_PINHOLE,
 * OPENCV4, OPENCV5) or rational_polynomial (8: OPENCV8); R identity and
 * P = [K | 0] (a monocular camera, not rectified). One camera; its pose is
 * not written. Returns as dltcal_opencv_write(). */
DLTCAL_API int dltcal_ros_write(const char *path, const dltcal_xcamera *c,
                                dltcal_error *err);

/* COLMAP's cameras.txt at cameras_path (PINHOLE, OPENCV for OPENCV4,
 * FULL_OPENCV for OPENCV5 with k4 = k5 = k6 = 0 and OPENCV8; cx and cy
 * gain 0.5, COLMAP's origin being the corner of the top-left pixel) and
 * images.txt at images_path: camera i+1 seen by image i+1, named
 * c[i].name, with the world-to-camera quaternion QW QX QY QZ (QW >= 0) and
 * TX TY TZ. Both are checked before either is written. Returns as
 * dltcal_opencv_write(). */
DLTCAL_API int dltcal_colmap_write(const char *cameras_path,
                                   const char *images_path, size_t n,
                                   const dltcal_xcamera *c, dltcal_error *err);

/* Kalibr's camchain YAML: cam0, cam1, ... with camera_model pinhole,
 * intrinsics [fu fv pu pv], distortion_model radtan, distortion_coeffs
 * [k1 k2 r1 r2] (LENSMODEL_OPENCV4 only, or PINHOLE as zeros), resolution
 * and, from cam1 on, T_cn_cnm1 (camera n-1 to camera n, 4x4) from the
 * poses. Returns as dltcal_opencv_write(). */
DLTCAL_API int dltcal_kalibr_write(const char *path, size_t n,
                                   const dltcal_xcamera *c, dltcal_error *err);

/* Anipose's calibration.toml: a table [cam_I] per camera with name, size,
 * matrix, distortions (5: k1 k2 p1 p2 k3; PINHOLE, OPENCV4, OPENCV5),
 * rotation (Rodrigues, world to camera) and translation. Returns as
 * dltcal_opencv_write(). */
DLTCAL_API int dltcal_anipose_write(const char *path, size_t n,
                                    const dltcal_xcamera *c, dltcal_error *err);

/* The readers: the cameras of path ("-": standard input). *c (out):
 * malloc'ed [*n], owned by the caller (dltcal_free()). A camera whose
 * coefficients are all 0 is LENSMODEL_PINHOLE; a trailing k3 of 0 in a
 * 5-coefficient list gives OPENCV4, k4 = k5 = k6 = 0 in FULL_OPENCV gives
 * OPENCV5 (the same projections). What the file does not hold is 0: the
 * pose in OpenCV's and ROS's files, cam0's pose in Kalibr's (its chain is
 * relative), the skew everywhere. Returns DLTCAL_OK, DLTCAL_EIO,
 * DLTCAL_EPARSE (naming file, line and field: a missing or duplicate
 * field, a wrong shape, a non-number, a non-finite number, a NUL byte),
 * DLTCAL_EUNSUPPORTED (a model or a distortion the reader does not know),
 * DLTCAL_ENOMEM. The OpenCV reader takes YAML (OpenCV's own "%YAML:1.0"
 * header is accepted) and OpenCV's XML, told apart by the first non-blank
 * character ('<': XML; CDATA, DOCTYPE, entities and comments inside text
 * refused; 12 and 14 coefficients DLTCAL_EUNSUPPORTED); the COLMAP reader
 * takes images_path (may be NULL: no poses) beside cameras_path. */
DLTCAL_API int dltcal_opencv_read(const char *path, size_t *n /* out */,
                                  dltcal_xcamera **c /* out */,
                                  dltcal_error *err);
DLTCAL_API int dltcal_ros_read(const char *path, size_t *n /* out */,
                               dltcal_xcamera **c /* out */, dltcal_error *err);
DLTCAL_API int dltcal_colmap_read(const char *cameras_path,
                                  const char *images_path, size_t *n /* out */,
                                  dltcal_xcamera **c /* out */,
                                  dltcal_error *err);
DLTCAL_API int dltcal_kalibr_read(const char *path, size_t *n /* out */,
                                  dltcal_xcamera **c /* out */,
                                  dltcal_error *err);
DLTCAL_API int dltcal_anipose_read(const char *path, size_t *n /* out */,
                                   dltcal_xcamera **c /* out */,
                                   dltcal_error *err);

#ifdef __cplusplus
}
#endif

#endif /* DLTCAL_WORKFLOW_H */
