# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""dltcal.project and dltcal.triangulate."""
import functools
import math

import numpy as _np

from . import _dltcal
from ._camera import Camera, as_camera
from ._errors import BehindCameraError, raise_status
from ._tables import DTYPES, Report, count, lensmodel as _lensmodel


def project(camera_or_lens, points):
    """Project points to pixels, through any lens model.

    camera_or_lens:
      a dltcal.Camera (or a Calibration: its camera(), at the identity
        pose), or an mrcal.cameramodel: points are world (reference-frame)
        points, x_cam = R X + t, then the lens (skew included); a pinhole
        Camera projects exactly as dltcal_project_world(3) does;
      a (lensmodel, intrinsics) pair, as mrcal.project takes: points are in
        the camera frame (x right, y down, z forward), projected as
        dltcal_project_camframe(3), equal to mrcal.project. The pair is
        checked as a Camera's intrinsics are (finite, fx and fy > 0).
    points: (..., 3).

    Returns pixels (..., 2). A point on the camera's plane z = 0 gives
    non-finite pixels. Raises UnsupportedError for an unknown lens model,
    InvalidError and NonFiniteError (ValueErrors) for intrinsics that are
    no camera's, ValueError for intrinsics of the wrong length.

    Example:
        >>> q = dltcal.project(('LENSMODEL_OPENCV8', intrinsics), p_cam)
        >>> q = dltcal.project(cal.camera(view=0), board_points)
    """
    cam = as_camera(camera_or_lens, "camera_or_lens")
    packed = (_lensmodel(cam[0])[0], cam[1]) if isinstance(cam, tuple) else cam._packed
    q, why, status, _bad = _dltcal.project(packed, points)
    if status:
        raise_status(status, "project" + (": " + why if why else ""))
    return q


def _pack(i, obj):
    """Camera i of a rig as the bytes of its dltcal_rig_camera."""
    if isinstance(obj, Camera):
        return obj._packed
    if not isinstance(obj, tuple) and (type(obj).__name__ in ("Calibration", "cameramodel")):
        return as_camera(obj, "cameras[%d]" % i)._packed
    if isinstance(obj, tuple) and len(obj) == 2 and isinstance(obj[0], str):
        raise TypeError("cameras[%d]: a (lensmodel, intrinsics) pair has no pose" % i)
    return _dltcal.projection(obj, "cameras[%d]" % i)


@functools.lru_cache(maxsize=64)
def _options(linear, sigma_px, min_ray_angle_deg, max_iterations):
    """The dltcal_triangulate_options record (made once per set of values)."""
    opt = _np.zeros((), DTYPES["triangulate_options"])
    opt["linear"], opt["sigma_px"] = linear, sigma_px
    opt["min_ray_angle_deg"], opt["max_iterations"] = min_ray_angle_deg, max_iterations
    opt.flags.writeable = False
    return opt


def triangulate_options(linear, sigma_px, min_ray_angle_deg, max_iterations):
    for name, x in (("sigma_px", sigma_px), ("min_ray_angle_deg", min_ray_angle_deg)):
        if not isinstance(x, (int, float, _np.floating, _np.integer)) or not math.isfinite(x) \
                or x < 0:
            raise ValueError("%s: expected a finite number >= 0, got %r" % (name, x))
    return _options(int(bool(linear)), float(sigma_px), float(min_ray_angle_deg),
                    count(max_iterations, "max_iterations"))


_STATUS_ONLY = _np.dtype([("status", _np.int32)])


def triangulate(cameras, pixels, linear=False, sigma_px=0.0, min_ray_angle_deg=0.0,
                max_iterations=0, strict=False, full=False):
    """Triangulate world points from their pixels in several calibrated cameras.

    cameras: a sequence of C cameras, each a dltcal.Camera (any lens model,
      its pose world to camera), an mrcal.cameramodel (the world is its
      reference frame), or a (3, 4) projection matrix P (any scale and
      sign: the 11 DLT coefficients of the motion-capture tools are one,
      with P34 = 1).
    pixels: (..., C, 2), each point's pixel in each camera, in dltcal's
      convention; NaN (in u or v) marks a camera that does not see the
      point, and so does a masked value of a masked array. Leading
      dimensions are the points (frames x markers, ...).
    linear: the linear solution only, not refined.
    sigma_px: the pixel noise (1-sigma per coordinate) the sigmas are for
      (0: 1 px). min_ray_angle_deg: below this largest angle between two
      rays a point is ParallelRays (0: 0.01 deg). max_iterations (0: 50).
    full: every field of each point's dltcal_triangulation in the report
      (its residuals, sigmas, covariance cost the C batch about a third of
      its time); by default the report holds each point's status alone.
    strict: raise for the first point that fails (UnseenError,
      ParallelRaysError, BehindCameraError: .index is the point, flattened
      over the leading dimensions, and .where its index in them; .camera the
      camera it is behind) instead of returning its status.

    Returns (X, report): X (..., 3), NaN for a point that cannot be
    triangulated (seen by fewer than two cameras, parallel rays; for a point
    behind a camera X is what the solver found); report a dltcal.Report of
    arrays of the leading shape: status (0 or a negative status code; see
    dltcal.STATUS_ERRORS) and, with full=True, ncams, rms_px, dltdv_res_px
    (the residual DLTdv and Argus print), max_px, sigma (..., 3), cov
    (..., 3, 3), max_ray_angle_deg, n_behind, behind_camera, iterations.

    Raises (for the cameras; for single points only with strict) InvalidError,
    NonFiniteError, SingularError (a P whose left 3x3 block is singular),
    UnsupportedError; TypeError, ValueError for malformed arguments.

    Example:
        >>> X, rep = dltcal.triangulate([cam0, cam1, cam2], q)  # q (F, 3, 2)
        >>> X[rep['status'] != 0]    # NaN
    """
    if isinstance(cameras, (Camera, str, bytes)) or not hasattr(cameras, "__len__") \
            or type(cameras).__name__ == "Calibration":
        raise TypeError("cameras: expected a sequence of cameras")
    if len(cameras) == 0:
        raise ValueError("cameras: expected at least one camera")
    packed = b"".join([_pack(i, c) for i, c in enumerate(cameras)])
    opt = triangulate_options(linear, sigma_px, min_ray_angle_deg, max_iterations)
    full = bool(full or strict)
    X, res, status, _bad = _dltcal.triangulate(packed, pixels, opt, full)
    if status:
        raise_status(status, "triangulate")
    report = Report(res if full else res.view(_STATUS_ONLY))
    if strict:
        bad = _np.flatnonzero(res["status"])
        if bad.size:
            i = int(bad[0])
            r = res.reshape(-1)[i]
            behind = int(r["behind_camera"]) if r["status"] == BehindCameraError.status else None
            where = tuple(int(k) for k in _np.unravel_index(i, res.shape)) or None
            raise_status(r["status"], "triangulate", index=i, where=where, camera=behind)
    return X, report
