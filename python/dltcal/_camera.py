# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""dltcal.Camera, checked where it is made, and the conversions to and from
mrcal.cameramodel."""
import numbers

import numpy as _np

from . import _dltcal
from ._errors import InvalidError, NonFiniteError, UnsupportedError, raise_status
from ._tables import LENSMODELS, PARAMS, SKEW, lensmodel as _lensmodel

_EYE = _np.eye(3)
_ZERO3 = _np.zeros(3)


def rodrigues(r):
    """R (..., 3, 3) from Rodrigues vectors r (..., 3)."""
    return _dltcal.rodrigues(r, False)


def unrodrigues(R):
    """Rodrigues vectors (..., 3) from rotations R (..., 3, 3)."""
    return _dltcal.rodrigues(R, True)


def _imagersize(size, what):
    """(width, height) as two ints, or None: whole numbers of pixels > 0."""
    if size is None:
        return None
    try:
        pair = tuple(size)
    except TypeError:
        pair = ()
    if len(pair) != 2 or any(isinstance(v, (bool, _np.bool_)) or not isinstance(v, numbers.Real)
                             for v in pair):
        raise TypeError("%s: imagersize: expected (width, height), two numbers of pixels, "
                        "got %r" % (what, size))
    for v in pair:
        f = float(v)
        if not (f == f and f > 0 and f < 2 ** 31 and f == int(f)):
            raise_status(InvalidError.status, "%s: imagersize %r: expected (width, height), whole numbers "
                         "of pixels > 0" % (what, tuple(pair)))
    return (int(pair[0]), int(pair[1]))


class Camera:
    """A camera: intrinsics under a lens model and a world-to-camera pose,
    checked when it is made and unchangeable after.

    Camera(lensmodel='LENSMODEL_PINHOLE', intrinsics=..., R=identity,
           t=zeros, skew=0.0, imagersize=None)

    lensmodel: one of dltcal.lensmodels() (mrcal's names).
    intrinsics: (nparams,) fx fy cx cy, then the distortion in mrcal's order
      (k1 k2 p1 p2 k3 k4 k5 k6, as far as the model has them).
    R (3, 3), t (3,): the pose, x_cam = R X + t (mrcal's rt_cam_ref).
    skew: K[0, 1] (px); 0 for every mrcal model.
    imagersize: (width, height), whole numbers of pixels, or None.

    What a camera is, checked here (as at every boundary of dltcal): every
    number finite, fx and fy > 0, R a rotation to 1e-9 (|R R^T - I| <=
    1e-9 and det R = +1: a reflection, a scaled or a rounded matrix is
    refused, never made into a rotation), imagersize whole and positive.
    Raises InvalidError (a ValueError) or NonFiniteError (a ValueError)
    saying what is wrong, UnsupportedError for an unknown lens model,
    TypeError and ValueError for malformed arguments.

    Attributes (read-only): lensmodel, intrinsics, skew, R, t, imagersize,
    report (of the calibration that made it, or None), sigmas (a dict by
    parameter name, when a calibration made the camera); properties K
    (3, 3), rt (6,) (Rodrigues r, then t), P (3, 4) (pinhole cameras
    only). Methods: project(points), to_mrcal(), replace(**changes) (a new
    camera, checked again); dltcal.from_mrcal(model) is the inverse of
    to_mrcal().

    Example:
        >>> cam = dltcal.Camera(intrinsics=[1000, 1000, 640, 480], t=[0, 0, 4])
        >>> cam.project([[0.1, 0.2, 0.0]])
        array([[665., 530.]])
    """

    __slots__ = ("_lensmodel", "_intrinsics", "_skew", "_R", "_t", "_imagersize",
                 "_report", "_sigmas", "_packed")

    def __init__(self, lensmodel="LENSMODEL_PINHOLE", intrinsics=None, R=None, t=None,
                 skew=0.0, imagersize=None):
        value, n = _lensmodel(lensmodel)
        if intrinsics is None:
            raise ValueError("Camera: intrinsics: expected (%d,) for %s" % (n, lensmodel))
        if not isinstance(skew, numbers.Real):
            raise TypeError("Camera: skew: expected a number, got %s" % type(skew).__name__)
        parts = _dltcal.camera(value, intrinsics, float(skew), _EYE if R is None else R,
                               _ZERO3 if t is None else t)
        if parts[0] is None:
            raise_status(parts[1], "Camera: " + parts[2])
        self._fill(lensmodel, parts, _imagersize(imagersize, "Camera"), None, None)

    def _fill(self, lensmodel, parts, imagersize, report, sigmas):
        s = object.__setattr__
        s(self, "_lensmodel", lensmodel)
        s(self, "_intrinsics", parts[0])
        s(self, "_R", parts[1])
        s(self, "_t", parts[2])
        s(self, "_skew", parts[3])
        s(self, "_packed", parts[4])
        s(self, "_imagersize", imagersize)
        s(self, "_report", report)
        s(self, "_sigmas", sigmas)

    @classmethod
    def _made(cls, lensmodel, parts, imagersize=None, report=None, sigmas=None):
        """A camera the library made (parts: _dltcal.camera's), checked there."""
        cam = cls.__new__(cls)
        cam._fill(lensmodel, parts, imagersize, report, sigmas)
        return cam

    def _reported(self, report, sigmas):
        """This camera with the report and sigmas of the calibration that made it."""
        return Camera._made(self._lensmodel, (self._intrinsics, self._R, self._t, self._skew,
                                              self._packed), self._imagersize, report, sigmas)

    def __setattr__(self, name, value):
        raise AttributeError("dltcal.Camera is checked when made and cannot change: "
                             "cam.replace(%s=...) makes another" % name.lstrip("_"))

    lensmodel = property(lambda self: self._lensmodel, doc="mrcal's name of the lens model")
    intrinsics = property(lambda self: self._intrinsics,
                          doc="(nparams,) fx fy cx cy, then the distortion (read-only)")
    skew = property(lambda self: self._skew, doc="K[0, 1], px")
    R = property(lambda self: self._R, doc="(3, 3) world to camera (read-only)")
    t = property(lambda self: self._t, doc="(3,): x_cam = R X + t (read-only)")
    imagersize = property(lambda self: self._imagersize, doc="(width, height) or None")

    @property
    def report(self):
        """The report of the calibration that made the camera (a
        dltcal.Report), or None."""
        return self._report

    @property
    def sigmas(self):
        """{parameter name: 1-sigma} of the calibration that made the camera,
        or None."""
        s = self._sigmas
        if callable(s):
            s = s(self._report)
            object.__setattr__(self, "_sigmas", s)
        return s

    def replace(self, **changes):
        """A new Camera with some of lensmodel, intrinsics, R, t, skew,
        imagersize changed, checked as any new camera is (no report)."""
        args = dict(lensmodel=self._lensmodel, intrinsics=self._intrinsics, R=self._R,
                    t=self._t, skew=self._skew, imagersize=self._imagersize)
        unknown = set(changes) - set(args)
        if unknown:
            raise TypeError("replace: unknown %s" % ", ".join(sorted(unknown)))
        args.update(changes)
        return Camera(**args)

    def _params(self):
        """The 13 parameters of a dltcal_lens."""
        p = _np.zeros(len(PARAMS))
        p[:len(self._intrinsics)] = self._intrinsics
        p[SKEW] = self._skew
        return p

    @property
    def K(self):
        fx, fy, cx, cy = self._intrinsics[:4]
        return _np.array([[fx, self._skew, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])

    @property
    def rt(self):
        return _np.concatenate([unrodrigues(self._R), self._t])

    @property
    def P(self):
        if self._lensmodel != "LENSMODEL_PINHOLE":
            raise ValueError("P: a %s camera has no projection matrix" % self._lensmodel)
        P, _status, _bad = _dltcal.compose(self.K, self._R, self._t)
        return P

    def project(self, points):
        """Pixels (..., 2) of world points (..., 3): dltcal.project(self, points)."""
        q, _why, status, _bad = _dltcal.project(self._packed, points)
        if status:
            raise_status(status, "project")
        return q

    def to_mrcal(self, imagersize=None):
        """This camera as an mrcal.cameramodel (its extrinsics the pose).

        imagersize: (width, height); default self.imagersize, else the
        size whose centre is the principal point (2 cx + 1, 2 cy + 1).
        Raises ValueError if the skew is not 0 (no mrcal model has one),
        ImportError without python3-mrcal."""
        import mrcal
        if self._skew != 0:
            raise ValueError("to_mrcal: the skew is %g, and no mrcal lens model has a skew "
                             "(calibrate with skew=False)" % self._skew)
        size = _imagersize(imagersize, "to_mrcal") or self._imagersize
        if size is None:
            size = (int(round(2 * self._intrinsics[2] + 1)), int(round(2 * self._intrinsics[3] + 1)))
            if min(size) < 1:
                raise ValueError("to_mrcal: the principal point (%g, %g) gives no imager size: "
                                 "pass imagersize" % tuple(self._intrinsics[2:4]))
        return mrcal.cameramodel(intrinsics=(self._lensmodel, self._intrinsics.copy()),
                                 extrinsics_rt_fromref=self.rt,
                                 imagersize=_np.array(size, dtype=_np.int32))

    def __repr__(self):
        return "dltcal.Camera(%r, intrinsics=%s, skew=%r, rt=%s)" % (
            self._lensmodel, _np.array2string(self._intrinsics, separator=", "), self._skew,
            _np.array2string(self.rt, separator=", "))


def from_mrcal(model):
    """A dltcal.Camera from an mrcal.cameramodel (or a .cameramodel file
    name, read by mrcal): its lens model, intrinsics, imager size, and its
    extrinsics (rt_cam_ref) as R and t, checked as every Camera is.

    Raises UnsupportedError for a lens model dltcal lacks (the splined and
    CAHVOR models, ...).

    Example:
        >>> cam = dltcal.from_mrcal(mrcal.cameramodel('left.cameramodel'))
        >>> q = dltcal.project(cam, points_in_the_reference_frame)
    """
    import mrcal
    if not isinstance(model, mrcal.cameramodel):
        model = mrcal.cameramodel(model)
    lens, intrinsics = model.intrinsics()
    if lens not in LENSMODELS:
        raise_status(UnsupportedError.status, "from_mrcal: lens model %s" % lens)
    rt = _np.asarray(model.extrinsics_rt_fromref(), dtype=_np.float64)
    if not _np.isfinite(rt).all():
        raise_status(NonFiniteError.status, "from_mrcal: a NaN or infinity in the extrinsics "
                     "(rt_cam_ref %s)" % (rt.tolist(),))
    return Camera(lens, intrinsics, rodrigues(rt[:3]), rt[3:], imagersize=model.imagersize())


def as_camera(obj, what):
    """A Camera, or a (lensmodel, intrinsics) pair (returned as is), from
    what project(), triangulate() and calibrate_rig() take: a Camera, a
    Calibration (its camera()), an mrcal.cameramodel."""
    if isinstance(obj, Camera):
        return obj
    if isinstance(obj, tuple) and len(obj) == 2 and isinstance(obj[0], str):
        return obj
    if type(obj).__name__ == "Calibration" and hasattr(obj, "camera"):
        return obj.camera()
    if type(obj).__name__ == "cameramodel":
        return from_mrcal(obj)
    raise TypeError("%s: expected a dltcal.Camera, a dltcal.Calibration, an "
                    "mrcal.cameramodel or a (lensmodel, intrinsics) pair, got %s"
                    % (what, type(obj).__name__))


def pinhole_sigmas(report):
    """The 1-sigmas of a pinhole calibration's report, by parameter name."""
    return {k: report["sigma_" + k] for k in ("fx", "fy", "cx", "cy", "skew")}

