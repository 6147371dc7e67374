# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""dltcal.calibrate_lens, dltcal.calibrate_planar and their result."""
import numpy as _np

from . import _dltcal
from ._camera import Camera, _imagersize, unrodrigues
from ._errors import InvalidError, raise_status
from ._tables import DTYPES, PARAMS, SKEW, Report, count, floats, real, lensmodel as _lensmodel


class Calibration:
    """The result of calibrate_lens() or calibrate_planar(): one camera
    seen in several views.

    lensmodel: mrcal's name of the lens model.
    intrinsics: (nparams,) fx fy cx cy, then the distortion (mrcal's order).
    skew: K[0, 1] (0 unless skew=True).
    poses: (nviews, 6), each view's rt_cam_ref (Rodrigues r, then t):
      x_cam = R(r) X + t for that view's world (board) points.
    R (nviews, 3, 3), t (nviews, 3): the same poses as matrices.
    sigmas: {parameter name: 1-sigma} of the intrinsics estimated (0 for a
      parameter held fixed), skew included when it was estimated.
    outliers: a list of boolean arrays, one (N,) per view: True for each
      point rejected as an outlier.
    rms: the RMS reprojection error (px) of the points used.
    report: a dltcal.Report of the C report (views_used, bad_view, n,
      n_outliers, n_params, rms_px, max_px, max_view, max_index,
      rms_start_px, sigma_px, iterations, ransac_iterations, rounds, sigma
      (13,)) and 'views', a Report per view (n, fix_pose, R, t, status,
      n_used, rms_px, max_px, max_index, sigma_r (3,) rad, sigma_t (3,)).
    imagersize: (width, height) or None.
    to_mrcal(view=None): an mrcal.cameramodel; camera(view=None): a
    dltcal.Camera. With a view, the camera is posed in that view's board
    (world) frame; without, at the identity.
    """

    def __init__(self, lensmodel, lens, report, views, outliers, imagersize):
        n = _lensmodel(lensmodel)[1]
        self.lensmodel = lensmodel
        self.intrinsics = lens["p"][:n].copy()
        self.skew = float(lens["p"][SKEW])
        self.R = views["R"].copy()
        self.t = views["t"].copy()
        self.poses = _np.concatenate([unrodrigues(self.R), self.t], axis=-1) \
            if len(views) else _np.zeros((0, 6))
        self.outliers = outliers
        self.rms = float(report["rms_px"])
        names = list(PARAMS[:n]) + ["skew"]
        self.sigmas = {k: float(report["sigma"][PARAMS.index(k)]) for k in names}
        self.report = Report(report, extra={"views": [Report(views[i, ...])
                                                      for i in range(len(views))]})
        self.imagersize = imagersize

    def camera(self, view=None):
        """A dltcal.Camera: posed in view's board frame, or at the identity."""
        R, t = (None, None) if view is None else (self.R[view], self.t[view])
        return Camera(self.lensmodel, self.intrinsics, R, t, skew=self.skew,
                      imagersize=self.imagersize)._reported(self.report, self.sigmas)

    def to_mrcal(self, view=None, imagersize=None):
        """The camera as an mrcal.cameramodel, posed as camera(view) is.
        imagersize as for Camera.to_mrcal()."""
        return self.camera(view).to_mrcal(imagersize)

    def __repr__(self):
        return "dltcal.Calibration(%r, rms=%.6g px, %d views)" % (
            self.lensmodel, self.rms, len(self.poses))


def _view(i, v):
    if not isinstance(v, (tuple, list)) or len(v) not in (2, 3):
        raise TypeError("views[%d]: expected (points (N, 3), pixels (N, 2)) or "
                        "(points, pixels, weights (N,))" % i)
    return (v[0], v[1], None if len(v) == 2 else v[2])


def _fixed(fix):
    bits = 0
    for name in ([fix] if isinstance(fix, str) else fix):
        if name not in PARAMS:
            raise ValueError("fix: unknown parameter %r (expected some of %s)"
                             % (name, ", ".join(PARAMS)))
        bits |= 1 << PARAMS.index(name)
    return bits


def _calibrate(planar, views, lensmodel, fix, shared_intrinsics, reject_outliers, seed,
               skew, start, max_iterations, ransac_px, confidence, ransac_max_iterations,
               k_sigma, skip_bad_views, imagersize):
    value, n = _lensmodel(lensmodel)
    size = _imagersize(imagersize, "calibrate_planar" if planar else "calibrate_lens")
    vs = [_view(i, v) for i, v in enumerate(views)]
    if not shared_intrinsics:
        return [_calibrate(planar, [v], lensmodel, fix, True, reject_outliers, seed, skew,
                           start, max_iterations, ransac_px, confidence,
                           ransac_max_iterations, k_sigma, skip_bad_views, size)
                for v in vs]
    if start is not None:
        s = _np.zeros(len(PARAMS))
        s[:n] = floats(start, "start", (n,))
        if not _np.isfinite(s).all() or not (s[0] > 0 and s[1] > 0):
            raise InvalidError("start: expected a camera's intrinsics (finite, fx and fy > 0), "
                               "got %r" % (s[:n].tolist(),))
        start = s
    opt = _np.zeros((), DTYPES["lens_options"])
    opt["lensmodel"], opt["free_skew"], opt["fixed"] = value, bool(skew), _fixed(fix)
    opt["max_iterations"] = count(max_iterations, "max_iterations")
    opt["ransac_max_iterations"] = count(ransac_max_iterations, "ransac_max_iterations")
    opt["seed"] = count(seed, "seed", 2 ** 64)
    opt["reject_outliers"], opt["skip_bad_views"] = bool(reject_outliers), bool(skip_bad_views)
    opt["ransac_px"] = real(ransac_px, "ransac_px")
    opt["confidence"] = real(confidence, "confidence", 0.0, 1.0)
    opt["k_sigma"] = real(k_sigma, "k_sigma")
    status, lens, report, views, outliers = _dltcal.calibrate_views(planar, vs, start, opt)
    if status:
        view = int(report["bad_view"]) if _np.any(views["status"] != 0) else None
        raise_status(status, "calibrate_planar" if planar else "calibrate_lens", view=view,
                     report=Report(report))
    return Calibration(lensmodel, lens, report, views, outliers, size)


def calibrate_lens(views, lensmodel="LENSMODEL_OPENCV5", fix=(), shared_intrinsics=True,
                   reject_outliers=True, seed=0, skew=False, start=None, max_iterations=0,
                   ransac_px=0.0, confidence=0.0, ransac_max_iterations=0, k_sigma=0.0,
                   skip_bad_views=False, imagersize=None):
    """Calibrate one camera with a lens model from views of a 3D target.

    views: a sequence of (points (N, 3), pixels (N, 2)) pairs, one per
      image (N may differ), or triples (points, pixels, weights (N,)): each
      point's residual is multiplied by its weight (relative 1/sigma). The
      world points of a view must not be coplanar (for a flat board, use
      calibrate_planar).
    lensmodel: 'LENSMODEL_PINHOLE', 'LENSMODEL_OPENCV4', 'LENSMODEL_OPENCV5'
      (default) or 'LENSMODEL_OPENCV8': mrcal's models and formulas.
    fix: names of parameters held at their start ('k3', 'p1', 'cx', ...;
      dltcal.param_names()).
    shared_intrinsics: True: one camera for all views (default); False:
      each view calibrated on its own, and a list of results returned.
    reject_outliers: RANSAC in each view, then the k-sigma cut (default
      True); the result's outliers say which points were rejected.
    seed: RANSAC's generator (results are reproducible for a seed).
    skew: estimate the skew too (mrcal models cannot hold it).
    start: (nparams,) the intrinsics to start from (default: the views'
      DLTs).
    max_iterations, ransac_px (8), confidence (0.999),
      ransac_max_iterations (2000), k_sigma (5): 0 means the default in ().
    skip_bad_views: leave out a view whose DLT fails (its
      report['views'][i]['status'] says why) instead of failing.
    imagersize: (width, height), kept for to_mrcal().

    Returns a dltcal.Calibration (lensmodel, intrinsics, poses (rt_cam_ref
    per view), sigmas, outliers, rms, report, to_mrcal(view=None)).

    Raises InvalidError (a bad option), TooFewPointsError, NonFiniteError,
    CoplanarError, DegenerateError, MirroredError ... (a view's DLT: .view
    says which); UnsupportedError (a lens model dltcal lacks); ValueError,
    TypeError for malformed views.

    Example:
        >>> cal = dltcal.calibrate_lens([(X1, q1), (X2, q2)],
        ...                             lensmodel='LENSMODEL_OPENCV5')
        >>> cal.intrinsics, cal.sigmas['k1'], cal.rms
        >>> cal.to_mrcal().write('camera.cameramodel')
    """
    return _calibrate(False, views, lensmodel, fix, shared_intrinsics, reject_outliers, seed,
                      skew, start, max_iterations, ransac_px, confidence,
                      ransac_max_iterations, k_sigma, skip_bad_views, imagersize)


def calibrate_planar(views, lensmodel="LENSMODEL_OPENCV5", fix=(), shared_intrinsics=True,
                     reject_outliers=True, seed=0, skew=False, start=None, max_iterations=0,
                     ransac_px=0.0, confidence=0.0, ransac_max_iterations=0, k_sigma=0.0,
                     skip_bad_views=False, imagersize=None):
    """Calibrate one camera from views of a flat board (Zhang's method).

    views: a sequence of (points (N, 3), pixels (N, 2)) pairs (or triples
      with weights), one per image; each view's points lie on the board's
      plane z = 0, in the board's frame (so poses[i] is the board's pose in
      view i: x_cam = R(r) X + t). Points (N, 2) are taken as (x, y, 0).
    The other arguments are those of calibrate_lens().

    Returns a dltcal.Calibration, as calibrate_lens() does.

    Each view's homography (RANSAC over 4-point samples with
    reject_outliers), K by Zhang's closed form (3 views or more, 2 with the
    skew held at 0), the poses, k1 and k2 by Zhang's linear fit, then the
    refinement of calibrate_lens().

    Raises TooFewViewsError (fewer than 3 usable views, 2 with zero skew),
    ParallelBoardsError, EdgeOnError, DegenerateError (board points on a
    line), InvalidError (a point off z = 0), TooFewPointsError (a view of
    fewer than 4 points), and what calibrate_lens() raises.

    Example (mrcal's corners, one board per image):
        >>> obs = ...  # (nviews, H, W, 3) from mrcal's corner finder
        >>> board = mrcal.ref_calibration_object(W, H, spacing)
        >>> views = [(board.reshape(-1, 3), o[..., :2].reshape(-1, 2)) for o in obs]
        >>> cal = dltcal.calibrate_planar(views, imagersize=(4000, 2200))
        >>> cal.to_mrcal().write('camera.cameramodel')
    """
    views = [_flat(i, v) for i, v in enumerate(views)]
    return _calibrate(True, views, lensmodel, fix, shared_intrinsics, reject_outliers, seed,
                      skew, start, max_iterations, ransac_px, confidence,
                      ransac_max_iterations, k_sigma, skip_bad_views, imagersize)


def _flat(i, v):
    """A view whose points are (N, 2) board coordinates, as (N, 3) with z = 0."""
    if isinstance(v, (tuple, list)) and len(v) in (2, 3) and _np.ndim(v[0]) == 2 and \
            _np.shape(v[0])[1] == 2:
        p = floats(v[0], "views[%d] points" % i, (-1, 2))
        return (_np.concatenate([p, _np.zeros((len(p), 1))], axis=1),) + tuple(v[1:])
    return v
