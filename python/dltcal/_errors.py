# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""dltcal's exceptions: dltcal.Error and one subclass per status code of the
C library's DLTCAL_STATUS_LIST, written out here (tests/python/test_errors.py
checks that they are the C list, code for code and word for word).

A class is named after the status's word (dltcal_status_name(3)), each
part capitalized, with "Error" after it (io-error is IoError). The
statuses about the caller's input are also the Python exception that
says so: InvalidError, NonFiniteError and BadInputError are ValueErrors,
IoError an OSError, OutOfMemoryError a MemoryError."""
from . import _dltcal

_MESSAGES = {code: text for code, _enum, _word, text in _dltcal.statuses()}

# What an exception can say besides its message, and how the message says it.
_DETAIL = (("where", "at %s of the leading dimensions"), ("view", "view %d"),
           ("camera", "camera %d"), ("pair", "cameras %d and %d"), ("body", "body %d"),
           ("observation", "observation %d"), ("index", "point %d"), ("groups", "groups %s"))


class Error(Exception):
    """A failure of the C library.

    Attributes: status (the C code, negative), name (its short word, as the
    dltcal command prints it), message (what was being done, then
    dltcal_strerror()'s text and the detail), and the detail, each None
    unless the failure names it:
      index    the offending point (estimate's non-finite point,
               triangulate's failed point, flat over the leading dimensions)
      where    the index into the leading dimensions of a broadcast call
      view     the view (calibrate_lens, calibrate_planar)
      camera   the camera (triangulate: the one a point is behind;
               calibrate_rig: the one that failed)
      pair     calibrate_rig: the two cameras whose shared marks failed
      body     calibrate_rig: the body (point, wand instant, board instant)
      observation  calibrate_rig: the row of observations
      groups   calibrate_rig (DisconnectedError): the cameras of each group
               of the camera graph, as lists
      report   the C report of the call that failed, when there is one

    Each status has its subclass: see STATUS_ERRORS (code -> class)."""

    status = None
    name = None

    def __init__(self, message, **detail):
        super().__init__(message)
        self.message = message
        self.index = self.where = self.view = self.camera = None
        self.pair = self.body = self.observation = self.groups = self.report = None
        for key, value in detail.items():
            setattr(self, key, value)


class InvalidError(Error, ValueError):
    """invalid (DLTCAL_EINVAL, -1): an argument out of range: a bad option,
    a camera that is not one (fx or fy not > 0, R not a rotation), an index
    out of range."""
    status, name = -1, "invalid"


class TooFewPointsError(Error):
    """too-few-points (DLTCAL_ETOOFEW, -2): too few points (the DLT needs 6
    distinct ones; a planar view 4), or a rig camera that sees too few."""
    status, name = -2, "too-few-points"


class NonFiniteError(Error, ValueError):
    """non-finite (DLTCAL_ENONFINITE, -3): a NaN or an infinity in the
    input (.index names the point where the call knows it), or produced by
    the computation."""
    status, name = -3, "non-finite"


class CoplanarError(Error):
    """coplanar (DLTCAL_ECOPLANAR, -4): the world points are coplanar or
    collinear, within the noise: the DLT needs points spread in depth (a
    flat board: calibrate_planar); for a rig, the marks a pair of cameras
    shares (.pair)."""
    status, name = -4, "coplanar"


class DegenerateError(Error):
    """degenerate (DLTCAL_EDEGENERATE, -5): the data do not determine the
    answer (a twisted cubic through the camera centre; board points on a
    line; a wand that never moved in depth, .pair; axis points on a
    line)."""
    status, name = -5, "degenerate"


class SingularError(Error):
    """singular (DLTCAL_ESINGULAR, -6): a projection matrix whose left 3x3
    block is singular: not a finite projective camera."""
    status, name = -6, "singular"


class MirroredError(Error):
    """mirrored (DLTCAL_EMIRRORED, -7): the solution puts points behind the
    camera: the world frame is left-handed or the image mirrored (a y-up
    pixel convention read as y-down)."""
    status, name = -7, "mirrored"


class SolverFailedError(Error):
    """solver-failed (DLTCAL_ESOLVER, -8): the SVD failed (an illegal
    argument or no convergence)."""
    status, name = -8, "solver-failed"


class IoError(Error, OSError):
    """io-error (DLTCAL_EIO, -9): a file could not be read or written (the
    workflow library's files)."""
    status, name = -9, "io-error"


class BadInputError(Error, ValueError):
    """bad-input (DLTCAL_EPARSE, -10): malformed input (a file of the workflow
    library; the message says where)."""
    status, name = -10, "bad-input"


class OutOfMemoryError(Error, MemoryError):
    """out-of-memory (DLTCAL_ENOMEM, -11): out of memory (the workflow
    library's allocations)."""
    status, name = -11, "out-of-memory"


class UnsupportedError(Error):
    """unsupported (DLTCAL_EUNSUPPORTED, -12): a lens model dltcal lacks
    (the splined and CAHVOR models), or an option this build lacks."""
    status, name = -12, "unsupported"


class TooFewViewsError(Error):
    """too-few-views (DLTCAL_EVIEWS, -13): calibrate_planar needs 3 views of
    the board, or 2 with the skew held at 0."""
    status, name = -13, "too-few-views"


class ParallelBoardsError(Error):
    """parallel-boards (DLTCAL_EPARALLEL, -14): the boards of the views are
    parallel, or nearly: tilt the board differently in each view."""
    status, name = -14, "parallel-boards"


class EdgeOnError(Error):
    """edge-on (DLTCAL_EEDGEON, -15): a board seen edge-on (.view)."""
    status, name = -15, "edge-on"


class UnseenError(Error):
    """unseen (DLTCAL_EUNSEEN, -16): fewer than two cameras see the point."""
    status, name = -16, "unseen"


class BehindCameraError(Error):
    """behind-camera (DLTCAL_EBEHIND, -17): the triangulated point is behind
    a camera that sees it (.camera)."""
    status, name = -17, "behind-camera"


class ParallelRaysError(Error):
    """parallel-rays (DLTCAL_ERAYS, -18): the rays to the point are parallel
    or nearly: its depth is not determined."""
    status, name = -18, "parallel-rays"


class OriginOnPrincipalPlaneError(Error):
    """origin-on-principal-plane (DLTCAL_EORIGIN, -19): P34 = 0: the 11 DLT
    coefficients cannot hold this camera."""
    status, name = -19, "origin-on-principal-plane"


class TooManyOutliersError(Error):
    """too-many-outliers (DLTCAL_EOUTLIERS, -20): fewer than half the points
    of a view agree with one camera (RANSAC's consensus)."""
    status, name = -20, "too-many-outliers"


class DisconnectedError(Error):
    """disconnected (DLTCAL_EDISCONNECTED, -21): the rig's cameras form
    groups that share no observations (.groups lists them): more views
    that two groups see together would join them."""
    status, name = -21, "disconnected"


class DivergedError(Error):
    """diverged (DLTCAL_EDIVERGED, -22): the refinement did not converge;
    nothing it reached is an answer."""
    status, name = -22, "diverged"


STATUS_ERRORS = {cls.status: cls for cls in (
    InvalidError, TooFewPointsError, NonFiniteError, CoplanarError, DegenerateError,
    SingularError, MirroredError, SolverFailedError, IoError, BadInputError,
    OutOfMemoryError, UnsupportedError, TooFewViewsError, ParallelBoardsError, EdgeOnError,
    UnseenError, BehindCameraError, ParallelRaysError, OriginOnPrincipalPlaneError,
    TooManyOutliersError, DisconnectedError, DivergedError)}

TooFewError = TooFewPointsError

__all__ = [cls.__name__ for cls in STATUS_ERRORS.values()]


def raise_status(status, what, **detail):
    """Raise status's class: "what: the C message (the detail)"."""
    status = int(status)
    cls = STATUS_ERRORS.get(status, Error)
    msg = "%s: %s" % (what, _MESSAGES.get(status, "unknown status %d" % status))
    said = []
    for key, fmt in _DETAIL:
        value = detail.get(key)
        if value is None:
            continue
        if key == "groups":
            value = ", ".join("[%s]" % ", ".join(map(str, g)) for g in value)
        said.append(fmt % (tuple(value) if key == "pair" else (value,)))
    if said:
        msg += " (" + "; ".join(said) + ")"
    raise cls(msg, **detail)
