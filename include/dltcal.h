/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/*
 * dltcal.h: camera calibration by the normalized Direct Linear Transform.
 *
 * This header is the manual of the core library (libdltcal). The core is C99,
 * uses no heap, no stdio, no globals and no variable-length arrays, and its
 * memory does not depend on the number of points: it builds for
 * microcontrollers as well as for hosts.
 *
 * Conventions, stated once and kept everywhere:
 *
 *   Pixels     (0,0) is the centre of the top-left pixel (mrcal's and
 *              OpenCV's convention); u grows to the right, v downwards.
 *   Camera     x right, y down, z forward (the optical axis).
 *   Pose       a world point X maps to the camera as x_cam = R X + t
 *              (world to camera; mrcal calls this rt_cam_ref). The camera
 *              centre is C = -R^T t; t is never the centre.
 *   K          [fx skew cx; 0 fy cy; 0 0 1] (the alpha, beta, s, u0, v0 of
 *              the classic closed form; see dltcal_decompose()).
 *   Storage    matrices are row-major, vectors are columns.
 *   RMS        reprojection error: sqrt(sum(du^2 + dv^2) / n), in pixels.
 *
 * All functions are reentrant: they touch only the memory passed to them.
 * Every function that can fail returns an int status: DLTCAL_OK (0) or a
 * negative DLTCAL_E* code; dltcal_strerror() says what a code means.
 *
 * The API's conventions (dltcal_workflow.h keeps them too, and adds its
 * files' suffixes):
 *
 *   Arguments  the inputs first (a count before its array; what a call
 *              updates in place, as the views of dltcal_calibrate_lens(),
 *              among them), then the outputs, each marked out in its
 *              declaration (may be NULL where it says so):
 *              dltcal_estimate(n, world, image, P, report).
 *   Names      a computation is dltcal_VERB[_WHAT] (dltcal_calibrate_lens,
 *              dltcal_project_world), what a type does dltcal_TYPE_VERB
 *              (dltcal_pixels_transform); _from_X and _to_X convert (a
 *              lens from a camera; a P to another tool's pixel
 *              convention: _to_convention, _from_convention). Types are
 *              dltcal_NOUN, macros DLTCAL_*, internal helpers
 *              dltcal__name.
 *
 * 0.2.0's names (NEWS) stay in the shared library for programs linked
 * against it, undeclared, until 1.0.
 *
 * Contents, by topic (each function has a manual page by its own name,
 * `man dltcal_decompose`; `man 3 dltcal` is the overview):
 *
 *   Version and build configuration
 *   Status codes            DLTCAL_STATUS_LIST, dltcal_strerror()
 *   The pinhole DLT         points, P, the camera, the report;
 *                           dltcal_estimate(), dltcal_decompose(),
 *                           dltcal_compose(), dltcal_calibrate(),
 *                           dltcal_project_world()
 *   Lens models             DLTCAL_LENSMODEL_LIST, the parameters,
 *                           dltcal_lens, dltcal_project_camframe(),
 *                           dltcal_project_world_lens(), the names
 *   Internal                the solver's per-view work space
 *   Several views           dltcal_lens_view, dltcal_calibrate_lens(),
 *                           dltcal_calibrate_planar()
 *   Rigs                    dltcal_rig_camera, dltcal_triangulate();
 *                           pixel conventions and other tools' DLT
 *                           coefficients; calibrating several cameras
 *                           together; scale, origin and axes
 *                           (dltcal_align_*(), dltcal_rig_wand_lengths())
 */
#ifndef DLTCAL_H
#define DLTCAL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ===========================================================================
 * Version and build configuration
 */
#define DLTCAL_VERSION_MAJOR 0
#define DLTCAL_VERSION_MINOR 3
#define DLTCAL_VERSION_PATCH 0
#define DLTCAL_VERSION_STRING "0.3.0"

/* Build switches and capacities, one #ifndef each. They are read when the
 * library itself is compiled; defining them in a program that only links
 * the library changes nothing. The Makefile sets them (see README,
 * "Firmware").
 *
 *   DLTCAL_WITH_LAPACK   1: the homogeneous 12x12 solve calls LAPACK's
 *                        dgesvd_. 0: a built-in fixed-size solver is used and
 *                        nothing from LAPACK is linked. Default 1.
 *   DLTCAL_BLOCK         points summed into a block accumulator before the
 *                        block is added to the totals; bounds the rounding
 *                        error of the sums for large n. Default 256.
 *   DLTCAL_MAX_ITER      default cap on Levenberg-Marquardt iterations.
 *                        Default 100.
 *   DLTCAL_CHUNK         points staged at a time in the vectorized passes
 *                        (48 bytes of stack each). Default 32 on x86-64
 *                        hosts, 8 elsewhere (firmware stack budgets).
 *   DLTCAL_LANES         independent partial sums per quantity in those
 *                        passes (SIMD width; 320 bytes of stack each).
 *                        Default 4 on x86-64 and AArch64, 1 elsewhere. On
 *                        x86-64 the DLT's moment sums take 8 whatever it
 *                        is (src/core/chunk.h).
 *   DLTCAL_NO_CLONES     if defined, the passes over the points are built
 *                        for the baseline instruction set only; otherwise,
 *                        on x86-64 Linux, also for AVX2 and AVX-512, picked
 *                        at load time.
 */
#ifndef DLTCAL_WITH_LAPACK
#define DLTCAL_WITH_LAPACK 1
#endif
#ifndef DLTCAL_BLOCK
#define DLTCAL_BLOCK 256
#endif
#ifndef DLTCAL_MAX_ITER
#define DLTCAL_MAX_ITER 100
#endif
#ifndef DLTCAL_CHUNK
#if defined(__x86_64__)
#define DLTCAL_CHUNK 32
#else
#define DLTCAL_CHUNK 8
#endif
#endif
#ifndef DLTCAL_LANES
#if defined(__x86_64__) || defined(__aarch64__)
#define DLTCAL_LANES 4
#else
#define DLTCAL_LANES 1
#endif
#endif

/* Only the API is exported from the shared library. */
#if defined(DLTCAL_BUILD) && defined(__GNUC__)
#define DLTCAL_API __attribute__((visibility("default")))
#else
#define DLTCAL_API
#endif

/* The library's version, "MAJOR.MINOR.PATCH"; static, never NULL. It is
 * DLTCAL_VERSION_STRING of the library that is linked, not of this header. */
DLTCAL_API const char *dltcal_version(void);

/* ===========================================================================
 * Status codes
 *
 * DLTCAL_STATUS_LIST is the single list from which the enum,
 * dltcal_status_name()'s short words (as the command prints them) and
 * dltcal_strerror()'s messages are generated. The core returns
 * DLTCAL_OK to DLTCAL_ESOLVER, DLTCAL_EOUTLIERS (RANSAC's consensus) and
 * the planar method's DLTCAL_EVIEWS to DLTCAL_EEDGEON; the workflow library (dltcal_workflow.h) adds the file
 * and parsing codes DLTCAL_EIO to DLTCAL_EUNSUPPORTED.
 */
#define DLTCAL_STATUS_LIST(X)                                                  \
    X(DLTCAL_OK, 0, "ok", "success")                                           \
    X(DLTCAL_EINVAL, -1, "invalid",                                            \
      "invalid argument: a NULL pointer or a value out of range")              \
    X(DLTCAL_ETOOFEW, -2, "too-few-points",                                    \
      "too few points: the DLT needs at least 6 distinct world points")        \
    X(DLTCAL_ENONFINITE, -3, "non-finite",                                     \
      "NaN or infinity in the input, or produced by the computation")          \
    X(DLTCAL_ECOPLANAR, -4, "coplanar",                                        \
      "the world points are coplanar or collinear (exactly or within the "     \
      "noise): this method needs a non-planar target, points spread in depth") \
    X(DLTCAL_EDEGENERATE, -5, "degenerate",                                    \
      "degenerate configuration: the points and the camera centre lie on a "   \
      "twisted cubic, or on a plane and a line through the centre; the "       \
      "projection matrix is not unique")                                       \
    X(DLTCAL_ESINGULAR, -6, "singular",                                        \
      "the left 3x3 block of P is singular: not a finite projective camera")   \
    X(DLTCAL_EMIRRORED, -7, "mirrored",                                        \
      "the solution that reproduces P puts points behind the camera: the "     \
      "world frame is left-handed or the image is mirrored")                   \
    X(DLTCAL_ESOLVER, -8, "solver-failed",                                     \
      "the SVD solver failed (LAPACK's dgesvd or the built-in solver: an "     \
      "illegal argument or no convergence)")                                   \
    X(DLTCAL_EIO, -9, "io-error", "a file could not be read or written")       \
    X(DLTCAL_EPARSE, -10, "bad-input",                                         \
      "malformed input (the message says where)")                              \
    X(DLTCAL_ENOMEM, -11, "out-of-memory", "out of memory")                    \
    X(DLTCAL_EUNSUPPORTED, -12, "unsupported",                                 \
      "not supported (a lens model, image format or option this build lacks)") \
    X(DLTCAL_EVIEWS, -13, "too-few-views",                                     \
      "too few views for the planar method: it needs 3 views of the board, "   \
      "or 2 with the skew held at 0")                                          \
    X(DLTCAL_EPARALLEL, -14, "parallel-boards",                                \
      "the boards of the views are parallel, or nearly: their views do not "   \
      "determine the intrinsics (tilt the board differently in each view)")    \
    X(DLTCAL_EEDGEON, -15, "edge-on",                                          \
      "a board is seen edge-on: its points fall on a line in the image")       \
    X(DLTCAL_EUNSEEN, -16, "unseen",                                           \
      "fewer than two cameras see the point: it cannot be triangulated")       \
    X(DLTCAL_EBEHIND, -17, "behind-camera",                                    \
      "the triangulated point is behind a camera that sees it (a wrong "       \
      "match, or a camera's pose or pixel convention is wrong)")               \
    X(DLTCAL_ERAYS, -18, "parallel-rays",                                      \
      "the rays to the point are parallel or nearly (the cameras' baseline "   \
      "is too short for its distance): its depth is not determined")          \
    X(DLTCAL_EORIGIN, -19, "origin-on-principal-plane",                        \
      "the world origin is on the camera's principal plane (P34 = 0): the "    \
      "11 DLT coefficients (P / P34) cannot hold this camera; move the world " \
      "origin, or keep the 3x4 P")                                            \
    X(DLTCAL_EOUTLIERS, -20, "too-many-outliers",                              \
      "fewer than half the points of a view agree with one camera (RANSAC's "  \
      "consensus): the data are mostly wrong (mismatched or mirrored points, " \
      "another pixel convention) or the inlier threshold is too tight")    \
    X(DLTCAL_EDISCONNECTED, -21, "disconnected",                               \
      "the cameras form groups that share no observations: no common frame " \
      "can be found for them (more views that two groups see together "       \
      "would join them)")                                                     \
    X(DLTCAL_EDIVERGED, -22, "diverged",                                       \
      "the refinement did not converge (it ended at the iteration cap far "   \
      "from a minimum, or ran away): the start is too far off or the data "   \
      "are inconsistent; nothing it reached is an answer")

#define DLTCAL_ENUM_ENTRY_(name, value, word, message) name = value,
enum dltcal_status { DLTCAL_STATUS_LIST(DLTCAL_ENUM_ENTRY_) };
#undef DLTCAL_ENUM_ENTRY_

/* What a status code means: a static string, never NULL. For a code this
 * library does not define it returns "unknown dltcal status code". */
DLTCAL_API const char *dltcal_strerror(int status);

/* A status code's short name, one word as the dltcal command prints it in
 * its summaries ("ok", "too-few-points", "coplanar", ...): a static string,
 * never NULL; "failed" for a code this library does not define. */
DLTCAL_API const char *dltcal_status_name(int status);

/* ===========================================================================
 * The pinhole DLT
 *
 * A camera without distortion (K, R, t) from n >= 6 correspondences of a
 * non-planar target: dltcal_estimate() finds P, dltcal_decompose() splits
 * it, dltcal_calibrate() does both and refines the result.
 */

/* --- types --------------------------------------------------------------- */

/* A world point, in any length unit (the unit of t follows it). */
typedef struct { double x, y, z; } dltcal_point3;

/* A pixel; (0,0) is the centre of the top-left pixel. */
typedef struct { double u, v; } dltcal_point2;

/* A 3x4 projection matrix, row-major: [u v 1]^T ~ m [X Y Z 1]^T.
 * Defined up to a non-zero scale (of either sign). */
typedef struct { double m[3][4]; } dltcal_projection;

/* A finite projective camera: intrinsics K and the world-to-camera pose. */
typedef struct {
    double fx, fy, skew, cx, cy; /* K = [fx skew cx; 0 fy cy; 0 0 1] (px) */
    double R[3][3];              /* world to camera, rows r1 r2 r3 */
    double t[3];                 /* x_cam = R X + t (world unit) */
} dltcal_camera;

/* What a calibration saw and how much to trust it. Filled by
 * dltcal_estimate() and dltcal_calibrate(); the caller owns it. Fields that
 * a call does not compute are set to 0.
 *
 * The first-order standard deviations sigma_* are for the estimate that the
 * call returns (the DLT for dltcal_estimate, the refined camera for
 * dltcal_calibrate); they scale the noise measured in the residuals through
 * the local sensitivity of the solution. Compare sigma_fx / fx with the
 * accuracy you need: it grows without bound as the data approach a
 * degenerate configuration, before the answer itself goes visibly bad. */
typedef struct {
    size_t n;              /* points used */
    double singular[12];   /* singular values of the normalized 2n x 12 DLT
                            * system, descending. They are the square roots
                            * of the 12x12 normal matrix's: values below about
                            * 1e-8 * singular[0] are at rounding level. */
    double cond;           /* singular[0] / singular[10]: sensitivity of the
                            * DLT solution (1 is ideal) */
    double gap;            /* singular[10] / singular[11]: how far the
                            * solution stands above the next candidate; near
                            * 1 means the data do not determine P */
    double planarity;      /* smallest / largest eigenvalue of the scatter
                            * of the normalized world points (0: coplanar) */
    double rms_px;         /* RMS reprojection error of the returned result */
    double max_px;         /* largest reprojection error (px) */
    size_t max_index;      /* index of the point with the largest error */
    size_t n_behind;       /* points behind the camera (0 on success) */
    size_t bad_index;      /* ENONFINITE: the first point with a NaN or
                            * infinite coordinate (n if the input is finite
                            * but its sums overflowed) */
    double sigma_fx, sigma_fy, sigma_skew, sigma_cx, sigma_cy; /* 1-sigma, px */
    double rms_dlt_px;     /* RMS of the DLT before refinement */
    int    iterations;     /* Levenberg-Marquardt iterations (0: none) */
    int    refined;        /* 1 if the refinement improved on its start */
} dltcal_report;

/* --- estimate, decompose, compose ---------------------------------------- */

/* Estimate P from n 3D-2D correspondences by the normalized DLT.
 *
 * world[n], image[n]: correspondence i is world[i] <-> image[i].
 * P (out): the projection matrix, scaled so that its left 3x3 block has a
 *   positive determinant and its third row has unit norm over the first
 *   three columns; written only on success.
 * report (out, may be NULL): zeroed, then filled with what was measured,
 *   on success and on failure (on ECOPLANAR and EDEGENERATE the spectrum,
 *   on EMIRRORED the residuals and n_behind, on ENONFINITE bad_index).
 *
 * Both point sets are normalized (centroid to the origin, RMS distance
 * sqrt(3) and sqrt(2)) before anything is judged; the 2n x 12 system is
 * never built: its 12x12 normal matrix is summed in O(1) memory, the first
 * two rows of P are eliminated from it in closed form, and the third row's
 * 4x4 problem is solved by an SVD and Newton's method (the 12x12 by an SVD
 * where that elimination would lose accuracy); the answer is the same
 * null vector either way. Without a report, a passing judgement needs no
 * 12x12 spectrum and the last pass reads only the world points (their
 * depths). Every coordinate is checked with isfinite() before the SVD
 * sees it.
 *
 * Returns DLTCAL_OK, or
 *   DLTCAL_EINVAL       world, image or P is NULL;
 *   DLTCAL_ETOOFEW      n < 6, or fewer than 6 distinct world points;
 *   DLTCAL_ENONFINITE   a coordinate is NaN or infinite;
 *   DLTCAL_ECOPLANAR    the world points are coplanar or collinear, exactly
 *                       or within the noise of the pixels;
 *   DLTCAL_EDEGENERATE  another rank loss (twisted cubic through the camera
 *                       centre, a plane and a line through the centre);
 *   DLTCAL_ESINGULAR    the estimated left 3x3 block is singular;
 *   DLTCAL_EMIRRORED    the camera that reproduces P has points behind it
 *                       (report->n_behind says how many);
 *   DLTCAL_ESOLVER      the SVD (dgesvd, or the built-in solver) failed. */
DLTCAL_API int dltcal_estimate(size_t n, const dltcal_point3 *world,
                               const dltcal_point2 *image,
                               dltcal_projection *P /* out */,
                               dltcal_report *report /* out, may be NULL */);

/* Every point's leave-one-out residual of the DLT: loo_px[i] (out, px) is
 * the distance between point i's pixel and its projection by the DLT of
 * the other n - 1 points (DLTcal's "error analysis": a mis-clicked or
 * mis-numbered control point stands out, where its own residual in the
 * fit of all points is pulled down by the fit). The points are normalized
 * once, for all of them; each point's moments are then taken out of the
 * sums and the 12x12 system solved again: O(1) per point, whatever n.
 * loo_px[i] is NaN when the other points do not determine a P (fewer than
 * 6, or a spectrum without a gap).
 * Returns what dltcal_estimate() returns for all n points (nothing is
 * written then), or DLTCAL_OK. */
DLTCAL_API int dltcal_estimate_loo(size_t n, const dltcal_point3 *world,
                                   const dltcal_point2 *image,
                                   double *loo_px /* out */);

/* Decompose P into K, R and t in closed form.
 *
 * P = [A | p4] with A its left 3x3 block. A finite camera has
 * rho P = K [R | t] for a scale rho; the third row of K R is r3, a unit
 * vector, so |rho| = 1/|a3|. With a1, a2, a3 the rows of A multiplied by
 * rho = +-1/|a3| (a3 = r3, a2 = fy r2 + cy r3, a1 = fx r1 + skew r2 +
 * cx r3, R's rows orthonormal):
 *   cx = a1.a3,  cy = a2.a3,  fy = |a2 x a3|,
 *   skew = (a1.a2 - cx cy) / fy,  fx = sqrt(a1.a1 - skew^2 - cx^2),
 *   r1 = (a2 x a3) / fy,  r2 = r3 x r1,  r3 = a3,  t = K^-1 (rho p4).
 * (skew and fx are evaluated as a1.r2 and |a1.r1|, the same numbers
 * without the cancellation.)
 *
 * The sign of rho: K R = rho A and det(K R) = fx fy > 0, so only
 * sign(rho) = sign(det A) reproduces P; that camera is returned in cam.
 * The other sign gives the second solution (K, [r1; -r2; -r3], -t): every
 * a_i flips, r1 = (a2 x a3)/fy does not, and fx, fy, skew, cx, cy stay.
 * It never reproduces P: its K R differs from -rho A in the first row, by
 * 2 fx r1, which is zero only if fx = 0; and it puts the scene behind the
 * camera (its depths are minus cam's). Which side of cam the scene lies on
 * cannot be judged from P alone: dltcal_estimate() and dltcal_calibrate()
 * check it with the points (DLTCAL_EMIRRORED).
 *
 * P: any non-zero scale and sign; P, -P and 2.5 P give the same camera.
 * cam (out): the solution that reproduces P: K R = rho A with fx, fy > 0
 *   and det R = +1.
 * twin (out, may be NULL): the second solution, (K, [r1; -r2; -r3], -t).
 *
 * Returns DLTCAL_OK, DLTCAL_EINVAL (P or cam NULL), DLTCAL_ENONFINITE (a
 * non-finite element), DLTCAL_ESINGULAR (det A is zero to working
 * precision: not a finite projective camera). cam and twin are written only
 * on success. */
DLTCAL_API int dltcal_decompose(const dltcal_projection *P,
                                dltcal_camera *cam /* out */,
                                dltcal_camera *twin /* out, may be NULL */);

/* P = K [R | t], the inverse of dltcal_decompose(). cam and P must not be
 * NULL (nothing is written otherwise). */
DLTCAL_API void dltcal_compose(const dltcal_camera *cam,
                               dltcal_projection *P /* out */);

/* --- calibrate, project -------------------------------------------------- */

/* Options of dltcal_calibrate(). A zeroed struct (or NULL) means defaults. */
typedef struct {
    int free_skew;      /* nonzero: estimate the skew in the refinement;
                         * 0 (default): hold it at 0, as mrcal and OpenCV do */
    int no_refine;      /* nonzero: return the DLT's decomposition as is,
                         * skew included */
    int max_iterations; /* cap on refinement iterations; 0: DLTCAL_MAX_ITER */
} dltcal_options;

/* Calibrate a camera from n 3D-2D correspondences.
 *
 * By default: dltcal_estimate(), dltcal_decompose(), then Levenberg-
 * Marquardt on the reprojection error over fx, fy, cx, cy, R and t with the
 * skew held at 0, started from the DLT. The refinement never ends worse
 * than its start: it accepts only steps that lower the error.
 * opt (may be NULL): see dltcal_options.
 * cam (out): written on success.
 * report (out, may be NULL): as for dltcal_estimate(), with the RMS, the
 *   largest error and the sigmas of the returned camera.
 *
 * Returns what dltcal_estimate() returns (DLTCAL_EINVAL also when cam is
 * NULL or opt->max_iterations is negative), and DLTCAL_EMIRRORED if the
 * refined camera has points behind it. */
DLTCAL_API int dltcal_calibrate(size_t n, const dltcal_point3 *world,
                                const dltcal_point2 *image,
                                const dltcal_options *opt /* NULL: defaults */,
                                dltcal_camera *cam /* out */,
                                dltcal_report *report /* out, may be NULL */);

/* Project n world points with cam: image[i] = pixel of world[i].
 * image[n] (out). A point on the camera's plane z = 0 projects to
 * non-finite values; points behind the camera project as a pinhole would
 * (mirrored through the centre). Nothing is written if a pointer is NULL. */
DLTCAL_API void dltcal_project_world(const dltcal_camera *cam, size_t n,
                               const dltcal_point3 *world,
                               dltcal_point2 *image /* out */);

/* ===========================================================================
 * Lens models
 *
 * The list of models and their formulas; the parameters of the lens
 * refinement; dltcal_lens (intrinsics under a model) and dltcal_pose; the two
 * projections: camera-frame points through a lens model
 * (dltcal_project_camframe(), equal to mrcal_project()) and world points
 * through a lens and a pose (dltcal_project_world_lens()); the names of the
 * models and parameters, mrcal's.
 */

/* Lens models: mrcal's, with mrcal's parameter order and formulas (no mrcal
 * lens model has skew). With x = X/Z, y = Y/Z, r2 = x^2 + y^2:
 *   radial = (1 + k1 r2 + k2 r2^2 + k3 r2^3) / (1 + k4 r2 + k5 r2^2 + k6 r2^3)
 *   xd = x radial + 2 p1 x y + p2 (r2 + 2 x^2)
 *   yd = y radial + p1 (r2 + 2 y^2) + 2 p2 x y
 *   u = fx xd + cx,  v = fy yd + cy
 * with the coefficients a model lacks taken as 0. */
#define DLTCAL_LENSMODEL_LIST(X)                                               \
    X(DLTCAL_LENS_PINHOLE, 0, "LENSMODEL_PINHOLE", 4)  /* fx fy cx cy */       \
    X(DLTCAL_LENS_OPENCV4, 1, "LENSMODEL_OPENCV4", 8)  /* ... k1 k2 p1 p2 */   \
    X(DLTCAL_LENS_OPENCV5, 2, "LENSMODEL_OPENCV5", 9)  /* ... k3 */            \
    X(DLTCAL_LENS_OPENCV8, 3, "LENSMODEL_OPENCV8", 12) /* ... k3 k4 k5 k6 */

/* The lens models, generated from DLTCAL_LENSMODEL_LIST (value, mrcal's
 * name, number of intrinsics). */
#define DLTCAL_LENS_ENTRY_(name, value, mrcal_name, nparams) name = value,
typedef enum { DLTCAL_LENSMODEL_LIST(DLTCAL_LENS_ENTRY_) } dltcal_lensmodel;
#undef DLTCAL_LENS_ENTRY_

/* The most intrinsics any supported lens model has. */
#define DLTCAL_MAX_INTRINSICS 12

/* --- parameters ---------------------------------------------------------- */

/* The parameters of the lens refinement, as indices (and as bits,
 * 1u << index, of dltcal_lens_options.fixed): the intrinsics in mrcal's
 * order, then the skew. A lens model uses the first
 * dltcal_lensmodel_nparams() of the first twelve. */
enum {
    DLTCAL_PARAM_FX = 0, DLTCAL_PARAM_FY, DLTCAL_PARAM_CX, DLTCAL_PARAM_CY,
    DLTCAL_PARAM_K1, DLTCAL_PARAM_K2, DLTCAL_PARAM_P1, DLTCAL_PARAM_P2,
    DLTCAL_PARAM_K3, DLTCAL_PARAM_K4, DLTCAL_PARAM_K5, DLTCAL_PARAM_K6,
    DLTCAL_PARAM_SKEW,
    DLTCAL_NPARAMS /* 13 */
};

/* --- a lens, a pose, the projections ------------------------------------- */

/* A camera's intrinsics under a lens model: the companion of
 * dltcal_camera for lenses that distort.
 *   u = fx xd + skew yd + cx,  v = fy yd + cy
 * with (xd, yd) the distorted normalized point of the lens model above
 * (the skew enters as in Zhang's and Bouguet's models; every mrcal model
 * has skew 0). */
typedef struct {
    dltcal_lensmodel lensmodel;
    double p[DLTCAL_NPARAMS];     /* indexed by DLTCAL_PARAM_*; the entries
                                   * the model lacks are 0 */
} dltcal_lens;

/* A world-to-camera pose: x_cam = R X + t. */
typedef struct {
    double R[3][3];
    double t[3];
} dltcal_pose;

/* Project n points given in the camera frame (x right, y down, z forward)
 * through a lens model, as mrcal_project does.
 * intrinsics[dltcal_lensmodel_nparams(model)]: fx fy cx cy, then the
 *   distortion in mrcal's order.
 * q[n] (out): pixels.
 * dq_dp (out, may be NULL): [n][2][3], d(u, v) / d(X, Y, Z).
 * dq_dintrinsics (out, may be NULL): [n][2][nparams], d(u, v) / d(intr).
 * All derivatives are analytic. A point with Z = 0 gives non-finite values.
 * Returns DLTCAL_OK, or DLTCAL_EINVAL (a NULL pointer, an unknown model). */
DLTCAL_API int dltcal_project_camframe(dltcal_lensmodel model, const double *intrinsics,
                                   size_t n, const dltcal_point3 *p,
                                   dltcal_point2 *q /* out */,
                                   double *dq_dp /* out, may be NULL */,
                                   double *dq_dintrinsics /* out, NULL ok */);

/* Project n world points through a lens and a pose, skew included:
 * image[i] = pixel of world[i]. Returns DLTCAL_OK, DLTCAL_EINVAL (a NULL
 * pointer, an unknown lens model, fx or fy not above 0, R not a rotation:
 * to 1e-9, det +1) or DLTCAL_ENONFINITE (an intrinsic of the model, the
 * skew or the pose not finite); image is then not written. */
DLTCAL_API int dltcal_project_world_lens(const dltcal_lens *lens,
                                   const dltcal_pose *pose, size_t n,
                                   const dltcal_point3 *world,
                                   dltcal_point2 *image /* out */);

/* A pinhole camera as a lens and a pose: lens->lensmodel is
 * DLTCAL_LENS_PINHOLE, lens->p holds fx fy cx cy and, at DLTCAL_PARAM_SKEW,
 * the skew (every other entry 0); pose gets R and t. Returns DLTCAL_OK, or
 * DLTCAL_EINVAL (a NULL pointer). */
DLTCAL_API int dltcal_lens_from_camera(const dltcal_camera *cam,
                                       dltcal_lens *lens /* out */,
                                       dltcal_pose *pose /* out */);

/* The pinhole camera of a lens and a pose, the inverse of
 * dltcal_lens_from_camera(): fx fy cx cy and the skew from lens->p, R and t
 * from pose. Returns DLTCAL_OK, DLTCAL_EINVAL (a NULL pointer), or
 * DLTCAL_EUNSUPPORTED if lens->lensmodel is not DLTCAL_LENS_PINHOLE (a
 * dltcal_camera has no distortion); *cam is written only on DLTCAL_OK. */
DLTCAL_API int dltcal_camera_from_lens(const dltcal_lens *lens,
                                       const dltcal_pose *pose,
                                       dltcal_camera *cam /* out */);

/* --- rotations ----------------------------------------------------------- */

/* Rotation matrix <-> Rodrigues vector r (the axis times the angle, in
 * radians; mrcal's and OpenCV's rotation vectors): R = exp([r]x).
 * dltcal_matrix_to_rodrigues() returns |r| <= pi and is accurate near 0
 * and near pi. R is read only (it is not const-qualified because C99 does
 * not convert double[3][3] to const double[3][3] without a warning). */
DLTCAL_API void dltcal_rodrigues_to_matrix(const double r[3],
                                           double R[3][3] /* out */);
DLTCAL_API void dltcal_matrix_to_rodrigues(double R[3][3], double r[3] /* out */);

/* --- names and counts ---------------------------------------------------- */

/* The number of intrinsics of a lens model (4, 8, 9 or 12), or -1 for a
 * value that is not a dltcal_lensmodel. */
DLTCAL_API int dltcal_lensmodel_nparams(dltcal_lensmodel model);

/* mrcal's name of a lens model ("LENSMODEL_OPENCV8"), static; NULL for a
 * value that is not a dltcal_lensmodel. */
DLTCAL_API const char *dltcal_lensmodel_name(dltcal_lensmodel model);

/* The lens model called name (mrcal's names). Returns DLTCAL_OK, or
 * DLTCAL_EUNSUPPORTED for a model dltcal does not support (NULL: EINVAL). */
DLTCAL_API int dltcal_lensmodel_from_name(const char *name,
                                          dltcal_lensmodel *model /* out */);

/* mrcal's name of a parameter ("fx", "k1", "skew"), static; NULL for an
 * index out of range. */
DLTCAL_API const char *dltcal_param_name(int param);

/* The parameter called name; -1 if there is none. */
DLTCAL_API int dltcal_param_from_name(const char *name);

/* ===========================================================================
 * Internal: the solver's per-view work space
 *
 * Not part of the API: do not read or write it. It is defined here only
 * because dltcal_lens_view (below) embeds it by value, so that the caller
 * owns all memory and nothing is allocated. Its size is therefore part of
 * the ABI: sizeof(dltcal_lens_view) follows it, and a program's arrays of
 * views are laid out with it. Any change of its size or alignment is an ABI
 * break: a SONAME bump once the version is 1.0 (while it is 0.x, a minor
 * release may break the ABI and says so). Its fields may change at any time
 * as long as the size stays. Today it is 1168 of dltcal_lens_view's 1400
 * bytes on x86-64 Linux, 1160 of 1360 on a Cortex-M.
 */
/* What the lens refinement keeps per view between its iterations (nothing
 * is kept between calls). */
typedef struct {
    double c[3];                  /* centre of the view's world points */
    double R[3][3], tc[3];        /* pose: x_cam = R (X - c) + tc */
    double Rtry[3][3], tctry[3];  /* the pose being tried */
    double V[21];                 /* pose block of J^T J, packed */
    double W[DLTCAL_NPARAMS * 6]; /* intrinsics x pose block */
    double g[6];                  /* pose part of J^T r */
    double H[9];                  /* the planar method: the homography */
    double cost, max_sq;
    size_t max_index, n_behind, n_used;
} dltcal_lens_work_;

/* ===========================================================================
 * Several views: one camera with a lens model
 *
 * dltcal_calibrate_lens() from views of a 3D target, dltcal_calibrate_planar()
 * from views of a flat board (Zhang's method). Both take the views, the
 * options and the report below, and share one refinement of the intrinsics
 * and every pose, with outlier rejection and the 1-sigma of each parameter.
 */

/* One image of one camera: its correspondences (input) and what the lens
 * calibration made of it (output). Zero it, then fill the inputs. */
typedef struct {
    /* in */
    size_t n;                    /* correspondences */
    const dltcal_point3 *world;  /* [n] */
    const dltcal_point2 *image;  /* [n] */
    unsigned char *outlier;      /* [n] (out): 1 for each point rejected as
                                  * an outlier, else 0. Required when
                                  * outliers are rejected; may be NULL
                                  * otherwise (then it is not written). */
    const double *weight;        /* [n] or NULL (all 1): each point's
                                  * residual is multiplied by its weight
                                  * (1 / its pixel sigma, relative; mrcal's
                                  * 2^-level for mrgingham's corners). The
                                  * costs, RMS and the cut are then of the
                                  * weighted errors. */
    int fix_pose;                /* nonzero: pose is an input, held fixed */
    /* in (fix_pose) / out */
    dltcal_pose pose;
    /* out */
    int status;                  /* DLTCAL_OK, or why this view could not
                                  * be used (its DLT's status) */
    size_t n_used;               /* points used: n minus the outliers */
    double rms_px, max_px;       /* over the points used */
    size_t max_index;            /* point with the largest error (of those
                                  * used) */
    double sigma_r[3];           /* 1-sigma of the rotation, as a rotation
                                  * vector about the camera axes (rad) */
    double sigma_t[3];           /* 1-sigma of t (world unit) */
    dltcal_lens_work_ work_;     /* the solver's; do not touch */
} dltcal_lens_view;

/* Options of dltcal_calibrate_lens(). A zeroed struct (or NULL) means
 * defaults: pinhole, zero skew, every view's DLT for the start, no outlier
 * rejection. */
typedef struct {
    dltcal_lensmodel lensmodel; /* 0 is LENSMODEL_PINHOLE */
    int free_skew;          /* nonzero: estimate the skew too */
    unsigned fixed;         /* bits 1u << DLTCAL_PARAM_*: held at the start */
    const dltcal_lens *start; /* NULL: fx fy cx cy from the views' DLTs,
                             * distortion and skew 0. Else the start (its
                             * lensmodel is ignored; the poses still come
                             * from the DLTs); DLTCAL_EINVAL unless all
                             * its p are finite, fx and fy > 0. */
    int max_iterations;     /* per refinement; 0: DLTCAL_MAX_ITER */
    int reject_outliers;    /* nonzero: RANSAC, then the k-sigma cut */
    double ransac_px;       /* RANSAC's inlier threshold (px); 0: 8 */
    double confidence;      /* RANSAC's stopping confidence; 0: 0.999 */
    int ransac_max_iterations; /* per view; 0: 2000 */
    double k_sigma;         /* the cut, in sigmas of the pixel noise; 0: 5 */
    unsigned long seed;     /* RANSAC's generator (any value, 0 included) */
    int skip_bad_views;     /* nonzero: a view whose DLT fails, or that the
                             * cut leaves fewer than half or 6 of its points,
                             * is left out (its status says why) instead of
                             * failing the call */
    /* May be NULL. Called after every accepted refinement step with the
     * round (1: the first refinement, then one per change of the outlier
     * sets), the step and the RMS error so far (px): for progress
     * displays. It must not touch the views. */
    void (*progress)(void *ctx, int round, int iteration, double rms_px);
    void *progress_ctx;
} dltcal_lens_options;

/* What dltcal_calibrate_lens() measured, over all views used. */
typedef struct {
    size_t views_used;      /* views that took part */
    size_t bad_view;        /* on a view's failure: which one */
    size_t n;               /* points used */
    size_t n_outliers;      /* points rejected (in the views used) */
    int n_params;           /* parameters estimated: free intrinsics + 6
                             * per free pose */
    double rms_px;          /* RMS reprojection error of the points used */
    double max_px;          /* largest error of the points used */
    size_t max_view, max_index;
    double rms_start_px;    /* RMS of the start (shared DLT intrinsics) */
    double sigma_px;        /* the pixel noise the residuals show, per
                             * coordinate: sqrt(cost / (2 n - n_params)) */
    double sigma[DLTCAL_NPARAMS]; /* 1-sigma of each intrinsic (0: held
                             * fixed, or not in the model) */
    int iterations;         /* Levenberg-Marquardt iterations, all rounds */
    int ransac_iterations;  /* RANSAC samples drawn, all views */
    int rounds;             /* refinements run (1 without the cut) */
} dltcal_lens_report;

/* Calibrate one camera from several views of a 3D target (the world
 * points of each view are not coplanar), with a lens model.
 *
 * Each view's normalized DLT, decomposed, gives its pose and a pinhole
 * start; the start's fx fy cx cy are the point-weighted means over the
 * views (or opt->start). One Levenberg-Marquardt refinement then minimizes
 * the reprojection error of all views over the shared intrinsics and the
 * poses, by the Schur complement of the poses: its memory is the views'
 * own (dltcal_lens_view.work_) and a few KiB of stack, whatever n and nviews.
 * Any intrinsic (opt->fixed) and any pose (view.fix_pose) can be held.
 * The world of each view is centred on its own centroid for the
 * arithmetic, so far (UTM) coordinates lose nothing.
 *
 * With opt->reject_outliers: in each view, RANSAC over minimal 6-point
 * DLTs (seeded by opt->seed; the number of samples follows the inlier
 * ratio: enough for opt->confidence of drawing one clean sample), inliers
 * within opt->ransac_px of the pinhole. Then the lens refinement on the
 * inliers, repeated while the set changes: first readmitting every point
 * within max(ransac_px, k sigma) of the lens model (the pinhole's
 * threshold cannot see a distorted corner as good), then cutting every
 * point beyond k sigma (never less than 1e-6 px, so that noise-free data
 * keep every point), sigma being the pixel noise of the points kept.
 * A good point is cut with probability exp(-k^2/2) (3.7e-6 for k = 5).
 * view.outlier says which points were rejected.
 *
 * views[nviews]: in and out, see dltcal_lens_view.
 * lens (out): the intrinsics; lens->lensmodel = opt->lensmodel.
 * report (out, may be NULL): zeroed, then filled.
 *
 * Returns DLTCAL_OK, or
 *   DLTCAL_EINVAL       a NULL pointer, nviews 0, a bad option (lens model,
 *                       negative counts, confidence outside (0,1)), an
 *                       outlier array missing with reject_outliers;
 *   DLTCAL_ETOOFEW ...  a view's DLT status (report->bad_view says which;
 *                       with skip_bad_views only when no view is left);
 *   DLTCAL_ETOOFEW      more parameters than residuals, or fewer than 6
 *                       inliers left in a view;
 *   DLTCAL_EOUTLIERS    RANSAC or the cut kept less than half a view (a
 *                       view whose DLT puts most points behind the camera
 *                       is DLTCAL_EMIRRORED before RANSAC runs);
 *   DLTCAL_ENONFINITE   the refinement met a non-finite value;
 *   DLTCAL_EMIRRORED    the result puts points behind a camera. */
DLTCAL_API int dltcal_calibrate_lens(size_t nviews, dltcal_lens_view *views,
                                      const dltcal_lens_options *opt,
                                      dltcal_lens *lens /* out */,
                                      dltcal_lens_report *report /* out */);

/* Calibrate one camera from views of a flat board (Zhang's method): the
 * world points of each view lie on the board's plane z = 0 (its frame:
 * each view's pose is the board's pose in it).
 *
 * Each view's homography by the normalized DLT (RANSAC over 4-point
 * samples with opt->reject_outliers); K by Zhang's closed form from them
 * (3 views or more, or 2 with the skew held at 0; or opt->start); each
 * board's pose from its homography and K; k1 and k2 by Zhang's linear fit
 * when the lens model has them; then the refinement, the outlier cut and
 * the uncertainty of dltcal_calibrate_lens(), with the same views, options
 * and report.
 *
 * Returns what dltcal_calibrate_lens() returns, with DLTCAL_ETOOFEW for a
 * view of fewer than 4 points, DLTCAL_EINVAL also for a point off z = 0,
 * and
 *   DLTCAL_EVIEWS       fewer than 3 usable views (2 with zero skew);
 *   DLTCAL_EPARALLEL    the boards are parallel or nearly so: their
 *                       homographies do not determine K;
 *   DLTCAL_EEDGEON      a board seen edge-on (its pixels on a line);
 *   DLTCAL_EDEGENERATE  a view whose board points are on a line. */
DLTCAL_API int dltcal_calibrate_planar(size_t nviews, dltcal_lens_view *views,
                                       const dltcal_lens_options *opt,
                                       dltcal_lens *lens /* out */,
                                       dltcal_lens_report *report /* out */);

/* ===========================================================================
 * Rigs: 3D points from several calibrated cameras
 */

/* One camera of a rig, as triangulation sees it: a 3x4 projection matrix
 * (any skew, any non-zero scale and sign: the 11 DLT coefficients of the
 * motion-capture tools are one), or a lens camera (intrinsics under a lens
 * model, skew included, and its world-to-camera pose). The caller owns it. */
typedef struct {
    int has_lens;          /* 0: P is the camera; nonzero: lens and pose */
    dltcal_projection P;   /* world to pixels, when has_lens is 0 */
    dltcal_lens lens;      /* when has_lens is nonzero */
    dltcal_pose pose;      /* x_cam = R X + t, when has_lens is nonzero */
} dltcal_rig_camera;

/* Options of dltcal_triangulate(). A zeroed struct (or NULL): refined,
 * 1 px of pixel noise for the sigmas, rays parallel below 0.01 degrees. */
typedef struct {
    int linear;               /* nonzero: the linear solution, not refined */
    double sigma_px;          /* pixel noise (1-sigma per coordinate) that
                               * the sigmas of X are for; 0: 1 px */
    double min_ray_angle_deg; /* below this largest angle between two rays
                               * the point is DLTCAL_ERAYS; 0: 0.01 */
    int max_iterations;       /* refinement cap; 0: 50 */
} dltcal_triangulate_options;

/* What dltcal_triangulate() found for one point. The residual of each
 * tool is here by its own name (see dltcal_triangulate(3)). */
typedef struct {
    int status;               /* the call's return value */
    size_t ncams;             /* cameras that see the point (n) */
    double rms_px;            /* sqrt(sum(du^2 + dv^2) / n) */
    double dltdv_res_px;      /* sqrt(sum(du^2 + dv^2) / (2n - 3)): the
                               * residual DLTdv and Argus print */
    double max_px;            /* the largest camera's error */
    double sigma[3];          /* 1-sigma of X, Y, Z (world unit) */
    double cov[3][3];         /* their covariance, for opt->sigma_px */
    double max_ray_angle_deg; /* largest angle between two rays */
    size_t n_behind;          /* cameras that have the point behind them */
    size_t behind_camera;     /* the first of them (DLTCAL_EBEHIND) */
    int iterations;           /* refinement iterations */
} dltcal_triangulation;

/* Triangulate one world point from its pixels in ncams cameras.
 *
 * pixels[ncams]: the point's pixel in each camera, in dltcal's convention;
 *   NaN (in u or v) marks a camera that does not see it.
 * The linear start uses both rows (u and v) of every camera that sees the
 * point, in a world frame centred on those cameras' centres and scaled by
 * their spread, each row scaled to unit length; lens cameras enter with
 * their pixels undistorted. The refinement then minimizes the reprojection
 * error through each camera's lens model (Gauss-Newton, damped only when a
 * step does not lower the error). The sigmas are the first-order
 * uncertainty of X for opt->sigma_px of noise on every pixel coordinate.
 *
 * X (out): the point; NaN when it cannot be triangulated (it is written
 *   for DLTCAL_EBEHIND too).
 * result (out, may be NULL): zeroed, then filled.
 * camera_px[ncams] (out, may be NULL): each camera's reprojection error
 *   (px); NaN for the cameras that do not see the point.
 *
 * Returns DLTCAL_OK, or
 *   DLTCAL_EINVAL       a NULL pointer, ncams 0, a bad option, a lens
 *                       camera with an unknown lens model, fx or fy not
 *                       positive, or R not a rotation (to 1e-9, det +1);
 *   DLTCAL_ENONFINITE   an infinite pixel, a non-finite camera, or pixels
 *                       so far off that the arithmetic overflows (a
 *                       residual that is not finite is never ok);
 *   DLTCAL_ESINGULAR    a P camera whose left 3x3 block is singular;
 *   DLTCAL_EUNSEEN      fewer than two cameras see the point;
 *   DLTCAL_ERAYS        the rays are parallel or nearly (or every camera
 *                       that sees the point has the same centre);
 *   DLTCAL_EBEHIND      the point is behind a camera that sees it
 *                       (result->behind_camera says which). */
DLTCAL_API int dltcal_triangulate(size_t ncams, const dltcal_rig_camera *cams,
                                  const dltcal_point2 *pixels,
                                  const dltcal_triangulate_options *opt,
                                  dltcal_point3 *X /* out */,
                                  dltcal_triangulation *result /* out, NULL ok */,
                                  double *camera_px /* out, may be NULL */);

/* Triangulate npoints points (frames x markers) seen by the same cameras:
 * dltcal_triangulate() for each. pixels[npoints * ncams], point-major
 * (point i's pixel in camera k is pixels[i * ncams + k]); X[npoints] (out);
 * results[npoints] (out, may be NULL) with each point's status; nfailed
 * (out, may be NULL): how many points are not DLTCAL_OK. No memory per
 * point beyond the caller's arrays.
 * The cameras are checked once (their centres and orientations kept for
 * the first 8 of them, on the stack), not per point.
 * Returns DLTCAL_OK (each point's own status is in its result),
 * DLTCAL_EINVAL (a NULL pointer, ncams 0, a bad option or lens camera),
 * DLTCAL_ENONFINITE or DLTCAL_ESINGULAR (a camera, as for one point). */
DLTCAL_API int dltcal_triangulate_batch(size_t ncams, const dltcal_rig_camera *cams,
                                        size_t npoints, const dltcal_point2 *pixels,
                                        const dltcal_triangulate_options *opt,
                                        dltcal_point3 *X /* out */,
                                        dltcal_triangulation *results /* out */,
                                        size_t *nfailed /* out, may be NULL */);

/* ===========================================================================
 * Rigs: pixel conventions and the DLT coefficients of other tools
 */

/* The pixel conventions of the tools of the field, each an exact transform
 * of dltcal's pixels (u, v) (0-based pixel centres, origin at the top-left,
 * y down) for an image of height H. X(enum, value, name, needs H):
 *   opencv         (u, v): dltcal's, mrcal's and OpenCV's
 *   matlab         (u + 1, v + 1): 1-based, y down
 *   bottom-left    (u + 1, H - v): 1-based, origin bottom-left, y up
 *   bottom-left-0  (u, H - 1 - v): 0-based, y up
 * A y-up convention mirrors the image: a P in it decomposes into a camera
 * with det R = -1. Move such a P into dltcal's convention
 * (dltcal_projection_from_convention()) before decomposing it; the
 * conversion is exact. dltcal_triangulate(3) says which tool uses which. */
#define DLTCAL_PIXELS_LIST(X)                                                  \
    X(DLTCAL_PIXELS_OPENCV, 0, "opencv", 0)                                    \
    X(DLTCAL_PIXELS_MATLAB, 1, "matlab", 0)                                    \
    X(DLTCAL_PIXELS_BOTTOM_LEFT, 2, "bottom-left", 1)                          \
    X(DLTCAL_PIXELS_BOTTOM_LEFT_0, 3, "bottom-left-0", 1)

#define DLTCAL_PIXELS_ENTRY_(name, value, word, flips) name = value,
typedef enum { DLTCAL_PIXELS_LIST(DLTCAL_PIXELS_ENTRY_) } dltcal_pixels;
#undef DLTCAL_PIXELS_ENTRY_

/* A convention's name ("bottom-left"), static; NULL for an unknown value. */
DLTCAL_API const char *dltcal_pixels_name(dltcal_pixels conv);

/* The convention called name. Returns DLTCAL_OK, DLTCAL_EUNSUPPORTED (no
 * such convention) or DLTCAL_EINVAL (a NULL pointer). */
DLTCAL_API int dltcal_pixels_from_name(const char *name,
                                       dltcal_pixels *conv /* out */);

/* 1 if the convention needs the image height (it flips y), 0 if not, -1
 * for an unknown value. */
DLTCAL_API int dltcal_pixels_needs_height(dltcal_pixels conv);

/* T, with [u' v' 1]^T = T [u v 1]^T from dltcal's pixels to conv's.
 * height: the image's, in pixels (ignored unless the convention flips).
 * Returns DLTCAL_OK, or DLTCAL_EINVAL (T NULL, an unknown convention, a
 * height that is not positive and finite where one is needed). */
DLTCAL_API int dltcal_pixels_transform(dltcal_pixels conv, double height,
                                       double T[3][3] /* out */);

/* n pixels from dltcal's convention into conv's (_to_convention) or
 * back (_from_convention); out may be in. Exact: the transforms are
 * shifts and flips. Returns what dltcal_pixels_transform() returns (and
 * EINVAL for NULL arrays). */
DLTCAL_API int dltcal_point2_to_convention(dltcal_pixels conv, double height,
                                           size_t n, const dltcal_point2 *in,
                                           dltcal_point2 *out /* out */);
DLTCAL_API int dltcal_point2_from_convention(dltcal_pixels conv, double height,
                                             size_t n, const dltcal_point2 *in,
                                             dltcal_point2 *out /* out */);

/* A P into conv's pixels, P' = T P (_to_convention), or back,
 * P = T^-1 P' (_from_convention); out may be in. P34 is unchanged.
 * Returns as above. */
DLTCAL_API int dltcal_projection_to_convention(dltcal_pixels conv, double height,
                                               const dltcal_projection *in,
                                               dltcal_projection *out /* out */);
DLTCAL_API int dltcal_projection_from_convention(dltcal_pixels conv, double height,
                                                 const dltcal_projection *in,
                                                 dltcal_projection *out /* out */);

/* A plane's homography, row-major: [u v 1]^T ~ m [X Y 1]^T for the
 * plane's points (X, Y); up to a non-zero scale. */
typedef struct { double m[3][3]; } dltcal_homography;

/* The same for a homography. */
DLTCAL_API int dltcal_homography_to_convention(dltcal_pixels conv, double height,
                                               const dltcal_homography *in,
                                               dltcal_homography *out /* out */);
DLTCAL_API int dltcal_homography_from_convention(dltcal_pixels conv, double height,
                                                 const dltcal_homography *in,
                                                 dltcal_homography *out /* out */);

/* The 11 DLT coefficients of the motion-capture tools:
 *   u = (L1 X + L2 Y + L3 Z + L4) / (L9 X + L10 Y + L11 Z + 1)
 *   v = (L5 X + L6 Y + L7 Z + L8) / (L9 X + L10 Y + L11 Z + 1)
 * L is P / P34 read row by row, P34 left out (L[0] is L1).
 * Returns DLTCAL_OK, DLTCAL_EINVAL (NULL), DLTCAL_ENONFINITE, or
 * DLTCAL_EORIGIN when P34 is 0 or below 1e-14 of P's largest element (the
 * world origin on the camera's principal plane). */
DLTCAL_API int dltcal_dlt11_from_projection(const dltcal_projection *P,
                                            double L[11] /* out */);

/* P from the 11 coefficients, with P34 = 1. Returns DLTCAL_OK,
 * DLTCAL_EINVAL (NULL) or DLTCAL_ENONFINITE. */
DLTCAL_API int dltcal_projection_from_dlt11(const double L[11],
                                            dltcal_projection *P /* out */);

/* The 8 coefficients of a plane's 2D DLT: H / H33 row by row, H33 left
 * out; and back (H33 = 1). Returns as the two above. */
DLTCAL_API int dltcal_dlt8_from_homography(const dltcal_homography *H,
                                           double L[8] /* out */);
DLTCAL_API int dltcal_homography_from_dlt8(const double L[8],
                                           dltcal_homography *H /* out */);

/* ===========================================================================
 * Rigs: calibrating several cameras together
 *
 * A rig is up to DLTCAL_RIG_MAX_CAMERAS cameras that observe the same
 * bodies: 3D points (markers, background points), a wand (a rigid bar of
 * known length whose two ends are seen) at each instant, or a board (a
 * rigid target of known points, flat or not) at each instant.
 * dltcal_rig_start() finds every camera's pose and every body from the
 * observations and the cameras' starting intrinsics alone;
 * dltcal_rig_refine() is the bundle adjustment: one Levenberg-Marquardt
 * refinement of the poses, any of the intrinsics (per camera and per
 * parameter) and the bodies, the bodies eliminated by the Schur complement
 * one at a time, so that an iteration costs time linear in the
 * observations and no memory per body beyond the caller's arrays. The
 * reduced camera system lives in a caller-owned workspace of
 * dltcal_rig_work_size() bytes. dltcal_rig_calibrate() is the two in one
 * call, the refinement in stages as `dltcal calibrate-rig` runs it.
 * dltcal_rig_transform() moves a rig into another frame (scale, origin,
 * axes), such as one an alignment to axis points, a plane, gravity or
 * reference points has found.
 *
 * The world frame: the cameras whose pose is held (fix_pose) fix it, and
 * dltcal_rig_refine() needs one. dltcal_rig_start() builds the rig in the
 * frame of its reference camera, the first camera held (its pose kept as
 * given) or else camera 0 (put at the origin, its axes the world's). The
 * unit is the wand's (wand_length), the board's (the unit of board[]), or,
 * for points alone, the distance between the first two cameras held as
 * given, else 1 from the reference camera to the camera it forms the
 * best-determined pair with. dltcal_rig_refine() keeps that unit for
 * points alone by a gauge (see there).
 *
 * Residuals are weighted (each times its weight): every cost, RMS and
 * sigma_px below is of the weighted errors.
 */

#ifndef DLTCAL_RIG_MAX_CAMERAS
#define DLTCAL_RIG_MAX_CAMERAS 32 /* at most 64 */
#endif

/* What a body is. */
typedef enum {
    DLTCAL_RIG_POINT = 0, /* a 3D point: x[0..3) = X Y Z; mark 0 */
    DLTCAL_RIG_WAND = 1,  /* a wand at one instant: x[0..3) its centre, x[3..6)
                           * the unit direction from end 0 to end 1; the
                           * ends (marks 0 and 1) are centre -+
                           * (wand_length / 2) direction. The length is
                           * fixed: 5 unknowns */
    DLTCAL_RIG_BOARD = 2  /* a board at one instant: x[0..3) a rotation
                           * vector (axis times angle, rad), x[3..6) a
                           * translation, board to world:
                           * X_world = R(x[0..3)) X_board + x[3..6); mark
                           * m is the point board[m] */
} dltcal_rig_body_kind;

/* One body: what it is, where its observations are, and where it is. */
typedef struct {
    /* in */
    dltcal_rig_body_kind kind;
    size_t first, n;      /* its observations: obs[first .. first + n); the
                           * bodies' ranges in the bodies' order, disjoint
                           * (first >= the previous body's first + n) */
    /* in (the start of dltcal_rig_refine) / out */
    double x[6];          /* see dltcal_rig_body_kind (a point's x[3..6)
                           * unused) */
    /* in (dltcal_rig_refine) / out */
    int status;           /* DLTCAL_OK: the body takes part. Else why it
                           * does not: DLTCAL_EUNSEEN (too few cameras see
                           * it to place or determine it; x is then NaN
                           * after dltcal_rig_start). dltcal_rig_start sets
                           * every body's; dltcal_rig_refine refines the
                           * bodies whose status is DLTCAL_OK (a zeroed body
                           * is) and sets DLTCAL_EUNSEEN on those its
                           * observations no longer determine */
} dltcal_rig_body;

/* One observation: camera `camera` sees mark `mark` of a body at pixel q
 * (dltcal's pixel convention). mark: 0 for a point; 0 or 1, the end, for
 * a wand; the index into the board's points for a board. */
typedef struct {
    unsigned camera;
    unsigned mark;
    dltcal_point2 q;
} dltcal_rig_obs;

/* One camera of the rig. Zero it, then fill the inputs. */
typedef struct {
    /* in / out */
    dltcal_lens lens;     /* in: the starting intrinsics (fx, fy > 0; any
                           * lens model; the skew at DLTCAL_PARAM_SKEW);
                           * out: the result */
    dltcal_pose pose;     /* world to camera; in: the start of
                           * dltcal_rig_refine (dltcal_rig_start writes
                           * it), or the held pose; out: the result */
    /* in */
    unsigned free;        /* bits 1u << DLTCAL_PARAM_*: the intrinsics
                           * dltcal_rig_refine estimates (bits the lens
                           * model lacks are ignored; the skew's counts);
                           * 0: all held (the intrinsics are known) */
    int fix_pose;         /* nonzero: the pose is held (the world frame) */
    /* out */
    int status;           /* DLTCAL_OK, or why the camera failed the call
                           * (DLTCAL_ETOOFEW: too few observations) */
    size_t n_obs;         /* its observations used (outliers left out) */
    size_t n_outliers;    /* its observations rejected */
    double rms_px;        /* its RMS reprojection error,
                           * sqrt(sum(du^2 + dv^2) / n_obs) */
    double sigma[DLTCAL_NPARAMS]; /* 1-sigma of each intrinsic (0: held) */
    double sigma_rot[3];  /* 1-sigma of its orientation, as a small
                           * rotation about the world's axes (rad):
                           * R = R_true Rot(e), e ~ sigma_rot; 0 if held */
    double sigma_centre[3]; /* 1-sigma of its centre C = -R^T t (world
                           * unit), in the world's axes; 0 if held (and
                           * along the held line, see dltcal_rig_refine) */
    int component;        /* dltcal_rig_start: its group in the camera
                           * graph (0 for camera 0's, then 1, 2, ... by
                           * each group's lowest camera: cameras of
                           * different groups cannot be related); 0 when
                           * connected */
} dltcal_rig_camera_state;

/* The rig: cameras, bodies and observations. The caller owns every
 * array; nothing is kept between calls. */
typedef struct {
    size_t ncams;                    /* 1 .. DLTCAL_RIG_MAX_CAMERAS */
    dltcal_rig_camera_state *cams;   /* [ncams] */
    size_t nbodies;
    dltcal_rig_body *bodies;         /* [nbodies] */
    size_t nobs;
    const dltcal_rig_obs *obs;       /* [nobs], grouped by body */
    const double *weight;            /* [nobs] or NULL (all 1): each
                                      * residual times its weight (>= 0,
                                      * finite; 0 leaves the observation
                                      * out) */
    unsigned char *outlier;          /* [nobs] (out): 1 for each observation
                                      * rejected by dltcal_rig_refine's cut,
                                      * else 0 (cleared at its start);
                                      * required with reject_outliers, else
                                      * may be NULL */
    double wand_length;              /* wands: the distance between the
                                      * ends (world unit, > 0) */
    size_t nboard;
    const dltcal_point3 *board;      /* [nboard]: boards, their points in
                                      * the board's frame (a flat board:
                                      * z = 0 for every point) */
} dltcal_rig;

/* Options of dltcal_rig_refine() and dltcal_rig_calibrate(). A zeroed
 * struct (or NULL): no outlier rejection, DLTCAL_MAX_ITER iterations. */
typedef struct {
    int max_iterations;     /* per round; 0: DLTCAL_MAX_ITER */
    int reject_outliers;    /* nonzero: refine, cut every observation beyond
                             * k_sigma of the noise, refine again while the
                             * set changes (as dltcal_calibrate_lens) */
    double k_sigma;         /* 0: 5 */
    /* May be NULL. Called after every accepted step with the round (1,
     * then one per change of the outlier marks), the step and the RMS so
     * far (px). It must not touch the rig. */
    void (*progress)(void *ctx, int round, int iteration, double rms_px);
    void *progress_ctx;
} dltcal_rig_options;

/* What dltcal_rig_start(), dltcal_rig_refine() and dltcal_rig_calibrate()
 * measured. Zeroed, then filled as far as the call got, on failure too. */
typedef struct {
    size_t n_obs;           /* observations used */
    size_t n_outliers;
    int n_params;           /* unknowns estimated (cameras and bodies) */
    double rms_px;          /* sqrt(sum(du^2 + dv^2) / n_obs) */
    double rms_start_px;    /* ... at the start (dltcal_rig_start: of its
                             * result, the same as rms_px) */
    double sigma_px;        /* the noise per coordinate the residuals show:
                             * sqrt(cost / (2 n_obs - n_params)) */
    int iterations, rounds; /* Levenberg-Marquardt steps, all rounds; the
                             * refinements run (1 without the cut; for
                             * dltcal_rig_calibrate over its stages, 0
                             * when it failed before one: the start) */
    int ncomponents;        /* groups of cameras (1: connected) */
    size_t bad_camera;      /* on a camera's failure: which */
    size_t bad_pair[2];     /* on a pair's failure (DLTCAL_ECOPLANAR,
                             * DLTCAL_EDEGENERATE of a pair): which, lower
                             * first */
    size_t bad_body;        /* on a body's failure: which */
} dltcal_rig_report;

/* Find every camera's pose and every body of rig without a guess, from the
 * cameras' starting intrinsics (rig->cams[i].lens) and the observations.
 *
 * Every observation is undistorted into its ray with its camera's
 * starting intrinsics. Points and wands: for each pair of cameras that
 * shares at least 8 marks, the essential matrix by the normalized linear
 * method on the rays, the pose among its four by cheirality; a maximum
 * spanning tree over the cameras, each pair weighted by its shared marks
 * times the median angle between their rays (measured the best of three
 * weights; ties to the lower cameras), grown from its heaviest pair: that
 * pair's marks triangulated with a unit baseline, then each camera in the
 * tree's order resected on the marks triangulated so far (or, where that
 * fails, posed along its tree edge, the baseline scaled by the median
 * depth ratio of the marks the pair shares), the marks triangulated again
 * after each. Wands: the scale from the median of the wands' triangulated
 * lengths (one runaway end cannot move it). Boards: each view's board
 * pose (a camera's observations of one board, at least 4 marks) by
 * calibrated resection on its rays (a flat board through its homography,
 * a 3D target by the DLT), two cameras related by the component-wise
 * median of the relative poses of the instants they share, the same tree
 * weighted by those instants, each board posed from the camera that sees
 * most of its marks. Points and wands among boards are triangulated from
 * the cameras the boards place. The frame and unit: see the banner above;
 * the poses of cameras held are kept as given. Every body's status is set
 * (DLTCAL_EUNSEEN, x NaN, for those not placed: a point or a wand end seen
 * by fewer than two cameras, a board by none with 4 marks). fix_pose, free
 * and the lenses are not changed. Deterministic: the same input gives the
 * same bits. A tracker's wrong points (a wrong end in a tenth of the
 * instants, say): a pair's essential matrix that fails or leaves
 * correspondences beyond 10 robust sigmas is found again by least median
 * of squares, a resection is done again without the marks beyond 10
 * robust sigmas, and a wand's end seen by three cameras or more is
 * triangulated again without its one ray beyond 10 robust sigmas (data
 * without such points keep the plain answer); points, and ends of two
 * rays, stay off, for dltcal_rig_refine()'s outlier cut to take.
 *
 * work[work_size]: at least dltcal_rig_work_size(ncams, 6 * ncams, nobs)
 *   bytes, any alignment; the caller owns it; its contents are scratch.
 * report (out, may be NULL).
 *
 * Returns DLTCAL_OK, or
 *   DLTCAL_EINVAL        a NULL pointer, ncams 0 or above
 *                        DLTCAL_RIG_MAX_CAMERAS, a camera index, mark or
 *                        kind out of range, bodies' ranges out of order
 *                        or beyond nobs, a lens model unknown, fx or fy
 *                        not positive, a bit of free beyond the
 *                        parameters, wands without a positive length,
 *                        boards without board points, a weight negative
 *                        or not finite, the workspace too small, a held
 *                        pose whose R is not a rotation (to 1e-9, det +1)
 *                        (report->bad_body, bad_camera say where);
 *   DLTCAL_ENONFINITE    a non-finite pixel (report->bad_body),
 *                        intrinsic or held pose (report->bad_camera);
 *   DLTCAL_EDISCONNECTED the cameras form groups that cannot be related
 *                        (points, wands: pairs sharing 8 marks, or a
 *                        camera that sees 6 marks two cameras of a group
 *                        see; boards: a shared instant): each camera's
 *                        component says which, report->ncomponents how
 *                        many;
 *   DLTCAL_ETOOFEW       a camera sees too few marks to be placed (fewer
 *                        than 6 that another camera sees; no view of a
 *                        board with 4 marks; no pair nor resection places
 *                        it): report->bad_camera;
 *   DLTCAL_ECOPLANAR     the marks a pair shares are all in a plane or on
 *                        a line, and no other pair nor a resection places
 *                        those cameras (report->bad_pair);
 *   DLTCAL_EDEGENERATE   the same for a pair whose shared marks are wand
 *                        ends alone: the wand never moved in depth
 *                        (report->bad_pair); or the wands' median length
 *                        is 0;
 *   DLTCAL_EMIRRORED     the marks of a pair (report->bad_pair) are behind
 *                        the cameras in every solution (a mirrored pixel
 *                        convention), and nothing else places them.
 * On failure the cameras' poses and the bodies are unspecified. */
DLTCAL_API int dltcal_rig_start(dltcal_rig *rig, void *work, size_t work_size,
                                dltcal_rig_report *report /* out, may be NULL */);

/* Refine rig: the poses of the cameras not fix_pose, their free
 * intrinsics and every body taking part (status DLTCAL_OK), minimizing
 * the weighted reprojection error over every observation not an outlier.
 *
 * Levenberg-Marquardt on the reduced camera system: the bodies eliminated
 * by the Schur complement one at a time (a pass costs time linear in the
 * observations, times the square of the cameras that see one body), the
 * system dense in work, the damping of dltcal_calibrate_lens (Gauss-
 * Newton until a step fails). A step that puts more marks behind their
 * cameras is refused. The unknowns: per camera not held, a rotation
 * (left-multiplied, in its axes) and its centre; its free intrinsics; a
 * point's X, a wand's centre and direction (2 angles; its length fixed),
 * a board's rotation and translation. Bodies a body's observations no
 * longer determine (a point or both wand ends seen by fewer than 2
 * cameras, a board with fewer than 4 observations) are left out with
 * DLTCAL_EUNSEEN.
 *
 * The gauge: the cameras held fix the frame, and at least one must be.
 * Points alone (no wand nor board takes part) with a single camera held
 * leave the scale free: the camera not held farthest from the held one
 * keeps the component of its centre along the line between them as it
 * was (its centre moves in the plane across that line; its sigma_centre
 * along the line is then 0). Hold two cameras to fix the scale yourself.
 * With every intrinsic free and points alone, cameras are determined up
 * to a projective map unless there are 8 of them (zero skew is one
 * constraint each): hold the principal points, or use a wand or boards.
 *
 * With opt->reject_outliers: mark the observations beyond 20 times their
 * camera's median error at the start (a tracker's wrong points), refine,
 * mark every observation whose error is beyond k_sigma sigma_px (never
 * below 1e-6 px, so that noise-free data keep every one) or behind its
 * camera, judging every mark again, refine again while the marks change
 * (at most 10 rounds); a good observation is cut with probability
 * exp(-k^2/2) (3.7e-6 for k = 5). rig->outlier says which.
 *
 * Then each camera's statistics and the 1-sigma of its free parameters
 * from the inverse of the undamped reduced camera system (the marginal
 * covariance of the cameras' unknowns, the bodies' uncertainty in it),
 * scaled by the fitted noise sigma_px: first order, honest while the
 * noise keeps the problem linear (checked by Monte Carlo to 10 % at
 * 0.25 px).
 *
 * work[work_size]: at least dltcal_rig_work_size(ncams, nfree, nobs)
 *   bytes, nfree = 6 per camera not held plus each camera's free
 *   intrinsics that its lens model has (the skew counts); the caller owns
 *   it; its contents are scratch.
 * opt (may be NULL), report (out, may be NULL).
 *
 * Returns DLTCAL_OK, or
 *   DLTCAL_EINVAL      as dltcal_rig_start, or a bad option (negative
 *                      max_iterations, k_sigma negative or not finite), an
 *                      outlier array missing with opt->reject_outliers, no
 *                      camera held, a pose (held, or the start of one not
 *                      held) whose R is not a rotation (report->bad_camera);
 *   DLTCAL_ENONFINITE  a non-finite pixel, intrinsic, pose
 *                      (report->bad_camera) or body state of a body taking
 *                      part (report->bad_body; a wand's direction 0 too),
 *                      or a non-finite cost met;
 *   DLTCAL_ETOOFEW     a camera with unknowns left with no more residuals
 *                      than unknowns (report->bad_camera, its status), or
 *                      no more residuals than unknowns in all;
 *   DLTCAL_EMIRRORED   the result puts marks behind a camera that sees
 *                      them (a pose held wrongly, a mirrored convention),
 *                      or, with opt->reject_outliers, more than half of a
 *                      camera's observations were behind it when the cut
 *                      judged them (report->bad_camera): not outliers;
 *   DLTCAL_EDIVERGED   the refinement did not converge: the iteration cap
 *                      reached while a step still gained more than 1e-6
 *                      of the cost, no step found although the linear
 *                      model predicted such a gain, or a focal length run
 *                      to 0 or infinity.
 * On DLTCAL_EINVAL and the input's DLTCAL_ENONFINITE nothing is written;
 * on the others, rig holds the state the refinement reached (an answer
 * only on DLTCAL_OK). */
DLTCAL_API int dltcal_rig_refine(dltcal_rig *rig, const dltcal_rig_options *opt,
                                 void *work, size_t work_size,
                                 dltcal_rig_report *report /* out, may be NULL */);

/* Calibrate rig in one call: dltcal_rig_start(), then dltcal_rig_refine()
 * in stages, as `dltcal calibrate-rig` and Python's dltcal.calibrate_rig
 * run it.
 *
 * The stages: when some camera has an intrinsic free beyond fx, fy, cx,
 * cy (one its lens model has; the skew counts), a first refinement frees
 * only those four of each camera's free ones and cuts no outlier (a
 * distortion started at 0 while the poses are still rough can run off to
 * another minimum); then the refinement with every free intrinsic and the
 * cut of opt->reject_outliers. Each is dltcal_rig_refine() with opt's
 * max_iterations and k_sigma, so that the result is, bit for bit, those
 * calls made by hand; free is changed for the first stage and put back.
 * opt->progress sees round 0 during the first stage, then the rounds of
 * the last (1, then one per change of the outlier marks).
 *
 * work[work_size]: at least dltcal_rig_work_size(ncams, nfree, nobs)
 *   bytes, nfree the larger of 6 ncams (the start) and what
 *   dltcal_rig_refine() asks for the cameras as given (6 per camera not
 *   held plus each camera's free intrinsics that its lens model has, the
 *   skew counting); the caller owns it; its contents are scratch.
 * opt (may be NULL: the defaults, no cut), report (out, may be NULL): the
 *   last call's report, with rounds and iterations summed over the
 *   refinements (a refinement that failed counts at least one) and
 *   rms_start_px the start's RMS. report->rounds says where a failure
 *   was: 0 in the arguments or the start (its report, bad_camera,
 *   bad_pair, ncomponents as dltcal_rig_start says them), 1 or more in
 *   the refinement (bad_camera, bad_body as dltcal_rig_refine says them).
 *
 * Returns DLTCAL_OK, or
 *   DLTCAL_EINVAL      what either call refuses (dltcal_rig_start's
 *                      arguments, opt as dltcal_rig_refine checks it, no
 *                      camera held, the workspace above too small), found
 *                      before the start: rig is not changed;
 *   DLTCAL_ENONFINITE  a non-finite pixel or intrinsic (before the start:
 *                      rig is not changed), or the refinement's;
 *   any other status of dltcal_rig_start() (the cameras' poses and the
 *   bodies are then unspecified) or of dltcal_rig_refine() (rig holds the
 *   state it reached: an answer only on DLTCAL_OK). */
DLTCAL_API int dltcal_rig_calibrate(dltcal_rig *rig, const dltcal_rig_options *opt,
                                    void *work, size_t work_size,
                                    dltcal_rig_report *report /* out, may be NULL */);

/* Move rig into another frame: X' = s R X + t for every body and camera
 * (poses: R' = R_cam R^T, t' = s t_cam - R' t; centres C' = s R C + t;
 * wands' directions rotated; boards' poses composed; intrinsics
 * unchanged; wand_length times s; sigma_centre times s, the sigmas still
 * about the old axes). R a rotation (R R^T = I to 1e-9, det +1), s > 0
 * and finite, t finite. A rig with boards keeps the board's unit: s must
 * be 1 (scale the board's points instead). Returns DLTCAL_OK, or
 * DLTCAL_EINVAL (a NULL pointer, R not a rotation, s or t bad, s not 1
 * with boards) or DLTCAL_ENONFINITE (a number moved would overflow: a
 * huge s or t); nothing is changed then. */
DLTCAL_API int dltcal_rig_transform(dltcal_rig *rig, const double R[3][3],
                                    const double t[3], double s);

/* The bytes of workspace dltcal_rig_start() and dltcal_rig_refine() need
 * for a rig of ncams cameras, nfree rows of the reduced camera system (6
 * per camera not held plus each camera's free intrinsics; the start asks
 * 6 ncams) and nobs observations:
 *     8 (256 ncams + nfree^2 + 4 nfree + 10 nobs) + 64
 * (per camera its state, the reduced system and four vectors, per
 * observation the rays, marks and trial states, and the alignment). 0 when
 * it would overflow a size_t. */
DLTCAL_API size_t dltcal_rig_work_size(size_t ncams, size_t nfree, size_t nobs);

/* ===========================================================================
 * Rigs: scale, origin and axes
 *
 * A rig comes out of dltcal_rig_start() in camera 0's frame. These find
 * the change of frame X' = s R X + t that puts it in the lab's, from
 * reference points of known coordinates (a similarity fit), 1 to 4 axis
 * points, points on the floor, or a falling object's track;
 * dltcal_rig_transform() applies it. Every frame found is right-handed:
 * data that need a reflection (a y-up pixel file read as y-down, a
 * left-handed survey) are DLTCAL_EMIRRORED, never a reflection returned.
 * dltcal_rig_wand_lengths() measures the wand with the final cameras, for
 * the scale and for the wand score.
 */

/* A change of frame, X' = s R X + t, and how well the data fitted it. */
typedef struct {
    double s;          /* scale, > 0 (1 where the function fits none) */
    double R[3][3];    /* rotation, det +1: its rows are the new axes in
                        * the old frame */
    double t[3];       /* translation, in the new frame's unit */
    size_t n;          /* points used */
    double rms;        /* RMS residual (each function says of what), in
                        * the new frame's unit */
    double max;        /* the largest residual */
    size_t max_index;  /* the point it belongs to */
    double angle_deg;  /* dltcal_align_axes: how far the axis points are
                        * from a right-angled frame (degrees); 0 for the
                        * others */
} dltcal_alignment;

/* The similarity that best maps from[i] onto to[i] (Umeyama's least
 * squares): to[i] ~ s R from[i] + t over n >= 3 point pairs, e.g. the
 * rig's triangulated reference markers (from) and their surveyed
 * coordinates (to). weight[n] (may be NULL: all 1): each pair's weight,
 * >= 0; pairs of weight 0 take no part. a (out): the fit; its residuals
 * are |to[i] - (s R from[i] + t)|, rms = sqrt(sum w r^2 / sum w), max
 * over the pairs of positive weight. Points on a plane cannot tell a
 * rotation from the reflection through that plane: they get the
 * rotation. Returns DLTCAL_OK, or
 *   DLTCAL_EINVAL       a NULL pointer, a negative or non-finite weight;
 *   DLTCAL_ETOOFEW      fewer than 3 pairs of positive weight;
 *   DLTCAL_ENONFINITE   a non-finite coordinate (of a pair that counts);
 *   DLTCAL_EDEGENERATE  either set on a line or in one point, exactly or
 *                       within the residual (the rotation about the line
 *                       is not determined);
 *   DLTCAL_EMIRRORED    the best fit is a reflection: the rotation's RMS
 *                       residual is more than twice the reflection's (a
 *                       mirrored frame: fix the convention, never the
 *                       fit). a holds the rotation's fit. */
DLTCAL_API int dltcal_align_similarity(size_t n, const dltcal_point3 *from,
                                       const dltcal_point3 *to,
                                       const double *weight /* may be NULL */,
                                       dltcal_alignment *a /* out */);

/* The frame of 1 to 4 axis points (easyWand's and Argus's): axis[0] the
 * origin; axis[1] a point on the +x axis; axis[2] a point on the +y side
 * of the x axis, in the x-y plane; axis[3] a point on the +z side of the
 * x-y plane. x = axis[1] - axis[0]; y the part of axis[2] - axis[0] at
 * right angles to x; z = x cross y (right-handed); with axis[3] the side
 * of z is checked, not chosen. With fewer points the rest of the frame
 * keeps the old one's as nearly as it can: 1 point moves the origin only;
 * 2 points keep the old y axis as near as possible (the old z when the
 * old y is within 6 degrees of x). s = 1; t = -R axis[0];
 * a->angle_deg: the largest of |90 - the angle of x and axis[2] -
 * axis[0]| and the angle of z and axis[3] - axis[0] (0 with 1 or 2
 * points); rms and max are 0. Returns DLTCAL_OK, or
 *   DLTCAL_EINVAL       a NULL pointer, n = 0 or n > 4;
 *   DLTCAL_ENONFINITE   a non-finite coordinate;
 *   DLTCAL_EDEGENERATE  axis[1] at the origin, axis[2] on the x axis, or
 *                       axis[3] in the x-y plane;
 *   DLTCAL_EMIRRORED    axis[3] on the -z side: the axis points (or the
 *                       rig) are mirrored. */
DLTCAL_API int dltcal_align_axes(size_t n, const dltcal_point3 *axis,
                                 dltcal_alignment *a /* out */);

/* The frame of points on a plane (the floor): the least-squares plane
 * through n >= 3 points, z its normal turned towards the side of the
 * plane where most of the ncentres >= 1 camera centres are (on a tie,
 * where their signed distances sum positive), the origin at the points'
 * centroid, x the old x axis laid into the plane (the old y where the old
 * x is within 6 degrees of the normal), y = z cross x. s = 1; the
 * residuals are the points' distances from the plane. Returns DLTCAL_OK,
 * or
 *   DLTCAL_EINVAL       a NULL pointer, ncentres = 0;
 *   DLTCAL_ETOOFEW      n < 3;
 *   DLTCAL_ENONFINITE   a non-finite coordinate;
 *   DLTCAL_EDEGENERATE  the points on a line or in one point (no plane),
 *                       or the cameras' signed distances sum to 0 (the
 *                       side is not determined). */
DLTCAL_API int dltcal_align_plane(size_t n, const dltcal_point3 *points,
                                  size_t ncentres, const dltcal_point3 *centres,
                                  dltcal_alignment *a /* out */);

/* The frame of gravity: the track of a falling (thrown, swinging free)
 * object, positions track[i] at times time[i] (seconds: frame / fps), a
 * least-squares parabola X(t) = p + v t + g t^2 / 2 in each coordinate;
 * z = -g / |g| (up), x the old x axis laid at right angles to it (the old
 * y where the old x is within 6 degrees of g), y = z cross x; s = 1,
 * t = 0 (the origin stays). A position with a NaN coordinate is a frame
 * where the object was not seen: it is left out. The residuals are the
 * positions' distances from the parabola. g (out, may be NULL): |g| in
 * the rig's unit per s^2 (9.81 for metres: a check of the scale);
 * sigma_g (out, may be NULL): its 1-sigma from the residuals. Returns
 * DLTCAL_OK, or
 *   DLTCAL_EINVAL       a NULL pointer, or times within about 1e-154
 *                       seconds of each other (their squares underflow);
 *   DLTCAL_ETOOFEW      fewer than 4 positions seen at distinct times: too
 *                       short a track for a parabola and its residual;
 *   DLTCAL_ENONFINITE   an infinite coordinate, a non-finite time;
 *   DLTCAL_EDEGENERATE  the track does not accelerate: |g| not above 5
 *                       times its sigma (or at rounding level). */
DLTCAL_API int dltcal_align_gravity(size_t n, const double *time,
                                    const dltcal_point3 *track,
                                    dltcal_alignment *a /* out */,
                                    double *g /* out, may be NULL */,
                                    double *sigma_g /* out, may be NULL */);

/* The wand's lengths as the final cameras measure them. */
typedef struct {
    size_t n;            /* wand instants with both ends triangulated */
    size_t n_failed;     /* wand instants with an end not triangulated */
    double mean, sd;     /* of the lengths (world unit; sd with n - 1) */
    double median, min, max;
    double score_pct;    /* 100 sd / mean: easyWand's and Argus's wand
                          * score */
    double scale;        /* rig->wand_length / median (0 when wand_length
                          * is 0): the factor that gives the rig the wand's
                          * length (dltcal_rig_transform); one runaway
                          * instant does not move it, as it moves the
                          * mean */
} dltcal_rig_wand_stats;

/* Measure the wand of rig with its cameras as they are: each body of kind
 * DLTCAL_RIG_WAND has its two ends (marks 0 and 1) triangulated again from
 * their pixels (dltcal_triangulate with opt, may be NULL; observations
 * marked in rig->outlier, when it is not NULL, left out), never taken from
 * the bodies' x (points the optimizer was told the length of would give a
 * meaningless score).
 * cams[rig->ncams] (out): the rig's cameras as dltcal_triangulate takes
 *   them (lens cameras: rig->cams[k].lens and pose), written first; the
 *   caller may triangulate more with them.
 * lengths[rig->nbodies] (out): each wand instant's length, NaN for the
 *   other bodies and for an instant with an end not triangulated.
 * stats (out). The median is found without storage beyond lengths.
 * Returns DLTCAL_OK, or
 *   DLTCAL_EINVAL       a NULL pointer, ncams 0 or above
 *                       DLTCAL_RIG_MAX_CAMERAS, a body's observations
 *                       outside obs, a camera index out of range, a wand
 *                       mark not 0 or 1, an end seen twice by one camera,
 *                       a lens camera dltcal_triangulate refuses;
 *   DLTCAL_ENONFINITE   a non-finite camera, an infinite pixel;
 *   DLTCAL_ETOOFEW      no wand instant with both ends triangulated. */
DLTCAL_API int dltcal_rig_wand_lengths(const dltcal_rig *rig,
                                       dltcal_rig_camera *cams /* out */,
                                       const dltcal_triangulate_options *opt,
                                       double *lengths /* out */,
                                       dltcal_rig_wand_stats *stats /* out */);

#ifdef __cplusplus
}
#endif

#endif /* DLTCAL_H */
