# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""The pinhole DLT: dltcal.estimate, decompose, compose, calibrate."""
import numpy as _np

from . import _dltcal
from ._camera import Camera, _imagersize, pinhole_sigmas
from ._errors import InvalidError, NonFiniteError, raise_status
from ._tables import Report, count

# The report mode of _dltcal.estimate and calibrate: the report with the
# call (1), or, for inputs small enough to keep, when first read (2).
_NOW, _LAZY = 1, 2


def _where(status, bad):
    return tuple(int(i) for i in _np.unravel_index(bad, status.shape)) if _np.ndim(status) \
        else None


def _fail(what, status, bad, rec):
    """Raise the status of slice bad (flat), naming the point for a
    non-finite input."""
    st = int(_np.ravel(status)[bad])
    r = rec.reshape(-1)[bad] if rec.ndim else rec[()]
    index = int(r["bad_index"]) if st == NonFiniteError.status else None
    raise_status(st, what, index=index, where=_where(status, bad), report=Report(rec))


def _same(a, b, what):
    if bytes(a) != bytes(b):
        raise RuntimeError("dltcal: %s run again for its report gave another answer: the "
                           "library's result depends on whether a report is asked for" % what)


def estimate(points, pixels):
    """Estimate projection matrices P by the normalized DLT.

    points: (..., N, 3) world points (any length unit), N >= 6, not coplanar.
    pixels: (..., N, 2) their pixels (u, v), (0,0) the centre of the
      top-left pixel. The leading dimensions broadcast: a stack of views is
      a stack of independent estimates.

    Returns (P, report): P (..., 3, 4), with [u v 1] ~ P [X Y Z 1], scaled
    so that its left 3x3 block has a positive determinant and its third row
    unit norm over the first three columns; report a dltcal.Report (a
    read-only mapping) of the C report, each field of the leading shape (a
    scalar without leading dimensions): n, cond, gap, planarity, rms_px,
    max_px, max_index, n_behind, bad_index, sigma_fx, sigma_fy, sigma_skew,
    sigma_cx, sigma_cy (1-sigma, px), singular (..., 12), the singular
    values of the normalized system (see dltcal_estimate(3)). For inputs
    of up to 16384 numbers the report is computed when first read (a
    report costs the C call 3 to 4 times its time at n = 6).

    Raises TooFewPointsError (N < 6 or fewer than 6 distinct points),
    NonFiniteError (a NaN or infinity; .index is the point), CoplanarError,
    DegenerateError, SingularError, MirroredError, SolverFailedError; for a
    stack, the first estimate that fails (.where is its index).

    Example:
        >>> P, report = dltcal.estimate(X, q)      # X (50, 3), q (50, 2)
        >>> report['rms_px']
    """
    P, rec, kept, status, bad = _dltcal.estimate(points, pixels, _LAZY)
    if bad >= 0:
        _fail("estimate", status, bad, rec if rec is not None else
              _dltcal.estimate(kept[0], kept[1], _NOW)[1])
    if rec is not None:
        return P, Report(rec)

    def report():
        P2, rec2 = _dltcal.estimate(kept[0], kept[1], _NOW)[:2]
        _same(P.tobytes(), P2.tobytes(), "estimate")
        return rec2
    return P, Report(make=report)


def _K(cam):
    K = _np.zeros(cam.shape + (3, 3))
    K[..., 0, 0], K[..., 1, 1], K[..., 0, 1] = cam["fx"], cam["fy"], cam["skew"]
    K[..., 0, 2], K[..., 1, 2], K[..., 2, 2] = cam["cx"], cam["cy"], 1.0
    return K


def decompose(P, second=False):
    """Decompose projection matrices into K, R and t, in closed form.

    P: (..., 3, 4), any non-zero scale and sign; leading dimensions
      broadcast.
    second: also return the second solution (K, [r1; -r2; -r3], -t), which
      never reproduces P and puts the scene behind the camera (see
      dltcal_decompose(3)).

    Returns (K, R, t): K (..., 3, 3) upper triangular with fx, fy > 0, R
    (..., 3, 3) with det R = +1 and t (..., 3), with P ~ K [R | t]
    (x_cam = R X + t); with second=True, ((K, R, t), (K2, R2, t2)).

    Raises NonFiniteError, SingularError (not a finite projective camera).

    Example:
        >>> K, R, t = dltcal.decompose(P)
    """
    cam, twin, status, bad = _dltcal.decompose(P)
    if bad >= 0:
        raise_status(_np.ravel(status)[bad], "decompose", where=_where(status, bad))
    first = (_K(cam), cam["R"], cam["t"])
    return (first, (_K(twin), twin["R"], twin["t"])) if second else first


def compose(K, R, t):
    """P = K [R | t], the inverse of decompose().

    K: (..., 3, 3), [[fx, skew, cx], [0, fy, cy], [0, 0, 1]]; R: (..., 3, 3)
    world to camera; t: (..., 3). Leading dimensions broadcast.
    Returns P (..., 3, 4). Raises InvalidError (a ValueError) for a K that
    is not of that form.

    Example:
        >>> P = dltcal.compose(K, R, t)
    """
    P, status, bad = _dltcal.compose(K, R, t)
    if bad >= 0:
        raise_status(InvalidError.status, "compose: K: expected [[fx, skew, cx], [0, fy, cy], [0, 0, 1]]",
                     where=_where(status, bad))
    return P


def calibrate(points, pixels, skew=False, refine=True, max_iterations=0, imagersize=None):
    """Calibrate a pinhole camera (K, R, t) from 3D-2D correspondences.

    points: (N, 3) world points, N >= 6, spread in depth (not coplanar).
    pixels: (N, 2) their pixels.
    skew: estimate the skew too (default: held at 0, as mrcal and OpenCV
      do; mrcal models cannot hold a skew).
    refine: refine the DLT's camera by Levenberg-Marquardt on the
      reprojection error (default); False returns the DLT's decomposition,
      skew included.
    max_iterations: cap on the refinement's iterations (0: the library's).
    imagersize: (width, height), kept for to_mrcal().

    Returns a Camera (lensmodel LENSMODEL_PINHOLE): .K, .R, .t (x_cam =
    R X + t, in the unit of points), .rt, .P, .report (the dltcal.Report
    of estimate(), for the returned camera: rms_px, max_px, sigma_fx ...,
    rms_dlt_px, iterations; computed when first read for N up to 3276),
    .sigmas, .to_mrcal().

    Raises what estimate() raises, and MirroredError if the refined camera
    has points behind it.

    Example:
        >>> cam = dltcal.calibrate(X, q)
        >>> cam.K, cam.report['rms_px'], cam.report['sigma_fx']
    """
    size = _imagersize(imagersize, "calibrate")
    opts = (int(bool(skew)), int(not refine), count(max_iterations, "max_iterations"))
    parts, rec, kept, status, _bad = _dltcal.calibrate(points, pixels, *opts, _LAZY)
    if status:
        if rec is None:
            rec = _dltcal.calibrate(kept[0], kept[1], *opts, _NOW)[1]
        _fail("calibrate", status, 0, rec)
    if rec is not None:
        report = Report(rec)
    else:
        def again():
            parts2, rec2 = _dltcal.calibrate(kept[0], kept[1], *opts, _NOW)[:2]
            _same(parts[4], parts2[4], "calibrate")
            return rec2
        report = Report(make=again)
    return Camera._made("LENSMODEL_PINHOLE", parts, size, report, pinhole_sigmas)
