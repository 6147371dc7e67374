# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""dltcal: camera calibration by the normalized DLT, on numpy arrays.

The C library libdltcal (normalized DLT, closed-form decomposition,
Levenberg-Marquardt refinement, mrcal's lens models, Zhang's planar method,
triangulation, rigs of several cameras calibrated together from points, a
wand or boards) as functions on numpy arrays, with results that convert to
and from mrcal.cameramodel when python3-mrcal is installed. The C code runs
with the GIL released: threads calibrate in parallel.

Conventions (those of the C library and of mrcal):

  pixels   (0,0) is the centre of the top-left pixel; u right, v down.
  camera   x right, y down, z forward.
  pose     a world point X maps to the camera as x_cam = R X + t (world to
           camera, mrcal's rt_cam_ref); the centre is C = -R^T t.
  rt       a pose as 6 numbers: a Rodrigues rotation vector r, then t.
  K        [[fx, skew, cx], [0, fy, cy], [0, 0, 1]], in pixels.
  RMS      sqrt(sum(du^2 + dv^2) / n), in pixels.
  shapes   points (..., N, 3), pixels (..., N, 2), P (..., 3, 4):
           leading dimensions broadcast, as in numpy and mrcal.

Inputs may be float64, float32 or integer arrays of 16 bits or more (or
nested lists) of any memory layout; they are converted to C-contiguous
float64. Anything else (complex, bool, object, long double, and 8-bit
integers, which hold no pixel past 255: a value that wrapped before it came
here would look valid) raises TypeError naming the argument; a wrong shape
raises ValueError naming the argument and the shape expected. A masked
array is refused (its mask would be ignored), but where a missing value has
a meaning: in triangulate's pixels a masked u or v is an unseen camera, as
NaN is.

A Camera is checked when it is made (finite, fx and fy > 0, R a rotation to
1e-9, a whole imager size) and cannot change after: see Camera.

A failure of the C library raises a subclass of dltcal.Error, one per
status code (dltcal.CoplanarError, dltcal.MirroredError, ...), with what
failed as attributes (the point, the view, the camera, the pair, the
groups of cameras): see Error. What a call measured is a dltcal.Report, a
read-only mapping over the C library's own report record.

Example:

    >>> import numpy as np, dltcal
    >>> rng = np.random.default_rng(0)
    >>> X = rng.uniform(-1, 1, (50, 3)) + [0, 0, 6]
    >>> K = np.array([[1000., 0, 640], [0, 1000, 480], [0, 0, 1]])
    >>> x = X @ K.T
    >>> q = x[:, :2] / x[:, 2:]
    >>> cam = dltcal.calibrate(X, q)
    >>> np.allclose(cam.K, K) and cam.report['rms_px'] < 1e-9
    True

See also: dltcal(3), dltcal-python(7) (a calibration from mrcal's corners,
a rig from a wand, the rules of the binding).
"""
from ._errors import *  # noqa: F401,F403 (the exception classes)
from ._errors import Error, STATUS_ERRORS, TooFewError, __all__ as _error_names
from ._tables import PARAMS as _PARAMS, LENSMODELS as _LENSMODELS, Report
from ._camera import Camera, from_mrcal
from ._pinhole import estimate, decompose, compose, calibrate
from ._views import Calibration, calibrate_lens, calibrate_planar
from ._triangulate import project, triangulate
from ._rig import (Rig, Alignment, calibrate_rig, align_similarity, align_axes, align_plane,
                   align_gravity)

__all__ = ["Error", "Camera", "Calibration", "Report", "Rig", "Alignment", "estimate",
           "decompose", "compose", "calibrate", "calibrate_lens", "calibrate_planar",
           "project", "triangulate", "calibrate_rig", "align_similarity", "align_axes",
           "align_plane", "align_gravity", "from_mrcal", "lensmodels", "param_names",
           "STATUS_ERRORS", "TooFewError"] + _error_names


def lensmodels():
    """The lens models dltcal supports, {mrcal name: number of intrinsics}:
    LENSMODEL_PINHOLE (fx fy cx cy), LENSMODEL_OPENCV4 (... k1 k2 p1 p2),
    LENSMODEL_OPENCV5 (... k3), LENSMODEL_OPENCV8 (... k4 k5 k6)."""
    return {name: n for name, (_v, n) in _LENSMODELS.items()}


def param_names():
    """The names of the parameters, in mrcal's order, then 'skew'."""
    return list(_PARAMS)


for _name in __all__:  # the public classes print as dltcal.X, where they are documented
    if isinstance(globals()[_name], type):
        globals()[_name].__module__ = __name__
del _name
