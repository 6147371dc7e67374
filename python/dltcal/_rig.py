# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""dltcal.calibrate_rig, its result dltcal.Rig, and the alignments that put
a rig in the lab's frame (dltcal_rig_calibrate(3), dltcal_rig_refine(3),
dltcal_rig_transform(3), dltcal_align_similarity(3) and the others,
dltcal_rig_wand_lengths(3))."""
import numbers

import numpy as _np

from . import _dltcal
from ._camera import Camera, as_camera, rodrigues
from ._errors import (CoplanarError, DegenerateError, DisconnectedError, InvalidError,
                      MirroredError, NonFiniteError, TooFewPointsError, raise_status)
from ._tables import (DTYPES, LENSMODEL_NAMES, MAX_CAMERAS, PARAMS, SKEW, Report, count,
                      floats, lensmodel as _lensmodel, real)
from ._triangulate import triangulate, triangulate_options

# What a body is: dltcal_rig_body_kind.
KINDS = {"point": 0, "wand": 1, "board": 2}
_MARKS = {0: "a point has mark 0", 1: "a wand's marks are 0 and 1 (its ends)",
          2: "a board's marks index its points"}


def _starting_cameras(cameras):
    """The cameras as Camera objects (a (lensmodel, intrinsics) pair at the
    identity pose)."""
    if isinstance(cameras, (Camera, str, bytes)) or not hasattr(cameras, "__len__"):
        raise TypeError("cameras: expected a sequence of starting cameras")
    if not 1 <= len(cameras) <= MAX_CAMERAS:
        raise ValueError("cameras: expected 1 to %d cameras, got %d" % (MAX_CAMERAS, len(cameras)))
    out = []
    for i, c in enumerate(cameras):
        c = as_camera(c, "cameras[%d]" % i)
        out.append(Camera(c[0], c[1]) if isinstance(c, tuple) else c)
    return out


def _indices(col, what, limit=None):
    """A column of whole numbers >= 0 (below limit, and below 2^53, where
    doubles stop being whole numbers one by one) as int64."""
    ok = _np.isfinite(col) & (col >= 0) & (col == _np.floor(col)) & (col < 2.0 ** 53)
    if limit is not None:
        ok &= col < limit
    if not ok.all():
        i = int(_np.flatnonzero(~ok)[0])
        raise_status(InvalidError.status, "calibrate_rig: %s %r: expected a whole number >= 0%s"
                     % (what, col[i], " below 2^53" if limit is None else " below %d" % limit),
                     observation=i)
    return col.astype(_np.int64)


def _free_bits(free, cams):
    """Each camera's free intrinsics as dltcal_rig_camera_state.free bits:
    free names them for every camera ('all', a name, a sequence of names)
    or, as a list of such per camera, for each."""
    per_camera = isinstance(free, list) and len(free) == len(cams) and \
        all(isinstance(f, (list, tuple)) or f == "all" for f in free)
    bits = []
    for k, (names, cam) in enumerate(zip(free if per_camera else [free] * len(cams), cams)):
        n = len(cam.intrinsics)
        names = PARAMS[:n] if names == "all" else ([names] if isinstance(names, str) else names)
        b = 0
        for name in names:
            if name not in PARAMS or (PARAMS.index(name) >= n and name != "skew"):
                raise ValueError("free: camera %d (%s) has no parameter %r (it has %s, skew)"
                                 % (k, cam.lensmodel, name, ", ".join(PARAMS[:n])))
            b |= 1 << PARAMS.index(name)
        bits.append(b)
    return bits


def _kinds(bodies, nbodies):
    """Each body's kind (int), nbodies of them (a sequence gives its own)."""
    if isinstance(bodies, str):
        if bodies not in KINDS:
            raise ValueError("bodies: expected one of %s, or one kind per body, got %r"
                             % (", ".join(KINDS), bodies))
        return _np.full(nbodies, KINDS[bodies], _np.int32)
    kinds = [KINDS.get(b, b) if isinstance(b, str) else b for b in bodies]
    if not all(isinstance(k, numbers.Integral) and k in (0, 1, 2) for k in kinds):
        raise ValueError("bodies: expected 'point', 'wand' or 'board' (or 0, 1, 2) per body")
    if len(kinds) < nbodies:
        raise ValueError("bodies: %d kinds for observations of %d bodies" % (len(kinds), nbodies))
    return _np.array(kinds, _np.int32)


def _observations(observations, ncams):
    """(camera, body, mark, u, v) rows checked, as columns."""
    o = floats(observations, "observations", (-1, 5))
    cam = _indices(o[:, 0], "camera", ncams)
    body = _indices(o[:, 1], "body")
    mark = _indices(o[:, 2], "mark")
    bad = ~_np.isfinite(o[:, 3:]).all(axis=1)
    if bad.any():
        i = int(_np.flatnonzero(bad)[0])
        raise_status(NonFiniteError.status, "calibrate_rig: pixel (%r, %r) (leave out what a camera does not "
                     "see)" % (o[i, 3], o[i, 4]), observation=i)
    return cam, body, mark, _np.ascontiguousarray(o[:, 3:])


def _check_marks(kinds, body, mark, nboard):
    limit = _np.array([1, 2, max(nboard, 0)])[kinds[body]]
    bad = mark >= limit
    if bad.any():
        i = int(_np.flatnonzero(bad)[0])
        raise_status(InvalidError.status, "calibrate_rig: mark %d: %s" % (
            mark[i], _MARKS[int(kinds[body[i]])] + (" (%d of them)" % nboard
                                                    if kinds[body[i]] == 2 else "")),
            observation=i, body=int(body[i]))


def _state(cams, free, fix_pose):
    rec = _np.zeros(len(cams), DTYPES["rig_camera_state"])
    for k, c in enumerate(cams):
        rec[k]["lensmodel"] = _lensmodel(c.lensmodel)[0]
        rec[k]["p"] = c._params()
        rec[k]["R"], rec[k]["t"] = c.R, c.t
    rec["free"] = _free_bits(free, cams)
    if isinstance(fix_pose, bool) or not isinstance(fix_pose, (numbers.Integral, list, tuple,
                                                                 range, _np.ndarray)):
        raise ValueError("fix_pose: expected a camera's index or a sequence of them, got %r"
                         % (fix_pose,))
    held = [fix_pose] if isinstance(fix_pose, numbers.Integral) else list(fix_pose)
    for k in held:
        if not isinstance(k, numbers.Integral) or isinstance(k, bool) or not 0 <= k < len(cams):
            raise ValueError("fix_pose: camera %r is not one of the %d" % (k, len(cams)))
        rec[k]["fix_pose"] = 1
    return rec


def _board(board):
    if board is None:
        return None
    b = floats(board, "board", (-1, -1))
    if b.shape[1] == 2:
        b = _np.concatenate([b, _np.zeros((len(b), 1))], axis=1)
    elif b.shape[1] != 3:
        raise ValueError("board: expected shape (M, 3) or (M, 2), got %s" % (b.shape,))
    return b


def _options(reject_outliers, k_sigma, max_iterations):
    opt = _np.zeros((), DTYPES["rig_options"])
    opt["max_iterations"] = count(max_iterations, "max_iterations")
    opt["reject_outliers"] = bool(reject_outliers)
    opt["k_sigma"] = real(k_sigma, "k_sigma")
    return opt


def _marks_world(bodies, obs, wand_length, board):
    """Each observation's mark in the world, from its body's state."""
    body = _np.repeat(_np.arange(len(bodies)), bodies["n"])
    x, kind, mark = bodies["x"][body], bodies["kind"][body], obs["mark"].astype(int)
    X = x[:, :3].copy()
    wand = kind == 1
    sign = _np.where(mark == 0, -0.5, 0.5) * wand_length
    X[wand] += sign[wand, None] * x[wand, 3:]
    for i in _np.flatnonzero(kind == 2):
        X[i] = rodrigues(x[i, :3]) @ board[mark[i]] + x[i, 3:]
    return X


def _behind(cams, bodies, obs, wand_length, board):
    """The camera with the most marks behind it (the refinement's
    MirroredError does not say which), or None."""
    X = _marks_world(bodies, obs, wand_length, board)
    k = obs["camera"].astype(int)
    z = _np.einsum("ij,ij->i", cams["R"][k][:, 2], X) + cams["t"][k][:, 2]
    counts = _np.bincount(k[z <= 0], minlength=len(cams))
    return int(counts.argmax()) if counts.any() else None


def _failed(stage, status, report, cams, behind, start):
    """Raise the status of calibrate_rig's call with its detail."""
    what = "calibrate_rig (%s)" % (
        "dltcal_rig_refine" if not start else
        "dltcal_rig_calibrate: the refinement" if stage == "refine" else
        "dltcal_rig_calibrate: its arguments" if status == InvalidError.status else
        "dltcal_rig_calibrate: the start")
    r = report[()]
    detail = dict(report=Report(report))
    if status == DisconnectedError.status:
        comp = cams["component"]
        detail["groups"] = [[int(k) for k in _np.flatnonzero(comp == g)]
                            for g in range(max(int(r["ncomponents"]), int(comp.max()) + 1))]
    elif status == TooFewPointsError.status:
        detail["camera"] = int(r["bad_camera"])
    elif status in (CoplanarError.status, DegenerateError.status, MirroredError.status) and \
            stage == "start" and r["bad_pair"][0] != r["bad_pair"][1]:
        detail["pair"] = (int(r["bad_pair"][0]), int(r["bad_pair"][1]))
    elif status == MirroredError.status:
        detail["camera"] = behind()
    raise_status(status, what, **detail)


def calibrate_rig(cameras, observations, bodies="point", wand_length=None, board=None,
                  free=(), fix_pose=(0,), weights=None, reject_outliers=True, k_sigma=0.0,
                  max_iterations=0, body_start=None):
    """Calibrate several cameras together from what they all see: 3D points,
    a wand of known length, or a board of known points
    (dltcal_rig_calibrate: dltcal_rig_start, then dltcal_rig_refine in
    stages, the focal lengths and principal points first when more is
    free, as dltcal calibrate-rig; no guess of the poses is needed).

    cameras: a sequence of 1 to 32 starting cameras: dltcal.Camera,
      mrcal.cameramodel, Calibration, or (lensmodel, intrinsics) pairs:
      their lens models and intrinsics start the refinement (any lens model
      of dltcal; fx, fy > 0), and the poses of the cameras held (fix_pose)
      are the world's frame (a pair is at the identity pose).
    observations: (N, 5), one row per observation: camera (index into
      cameras), body (0, 1, ...), mark, u, v (pixels, dltcal's convention:
      (0, 0) the centre of the top-left pixel). mark: 0 for a point; 0 or
      1, the end, for a wand; the index into board for a board. What a
      camera does not see is left out (no NaN rows). Any order: rows are
      grouped by body here.
    bodies: what each body is: 'point', 'wand' or 'board' for all of them,
      or one kind per body (the bodies are then len(bodies)).
    wand_length: the distance between a wand's ends (world unit), > 0:
      required with wands; it sets the rig's unit.
    board: (M, 3) (or (M, 2), z = 0) the board's points in its own frame:
      required with boards; the board's unit is the rig's.
    free: the intrinsics estimated, by name (dltcal.param_names(): 'fx',
      'cx', 'k1', ..., 'skew') or 'all' (every parameter of the camera's
      model, not the skew), for every camera; or a list with one such per
      camera ([(), 'all', ('fx', 'fy')]); () (default): the intrinsics are
      known and held.
    fix_pose: the cameras whose pose is held (default camera 0): they fix
      the world frame; with points alone, hold two to fix the scale too.
    weights: (N,) each observation's weight (>= 0, relative 1/sigma), or
      None.
    reject_outliers: the k_sigma cut of the last refinement (default True);
      k_sigma (0: 5), max_iterations (0: the library's) per round.
    body_start: None (default): dltcal_rig_start finds every pose and body
      from the intrinsics alone; or (nbodies, 6) each body's starting state
      (dltcal_rig_body.x: a point's X Y Z, a wand's centre and unit
      direction, a board's rotation vector and translation, board to
      world), and the cameras' own poses start the refinement (one
      dltcal_rig_refine, no stages).

    Returns a dltcal.Rig: .cameras (dltcal.Camera per camera, posed in the
    rig's world frame: x_cam = R X + t; .report a dltcal.Report of its
    dltcal_rig_camera_state: status, n_obs, n_outliers, rms_px, sigma,
    sigma_rot, sigma_centre, component; .sigmas by parameter name),
    .report (dltcal_rig_report: n_obs, n_outliers, n_params, rms_px,
    rms_start_px (the start's), sigma_px, iterations and rounds (over the
    stages), ncomponents), .bodies (kind, status, x per body), .outliers (N,)
    bool in the order of observations, .to_mrcal() (an mrcal.cameramodel
    per camera), .wand_lengths(), .transform(), .triangulate().

    Raises, with the detail as attributes and in the message:
    DisconnectedError (.groups: the cameras of each group of the camera
    graph), TooFewPointsError (.camera: one that sees too few marks),
    CoplanarError, DegenerateError (a wand that never moved in depth),
    MirroredError (.pair: the two cameras whose shared marks failed;
    MirroredError from the refinement: .camera), DivergedError,
    InvalidError and NonFiniteError (ValueErrors: .observation names the
    row of observations, .body the body); each with .report, the C report.

    Example (a 0.5 m wand seen by cameras whose intrinsics are known):
        >>> rig = dltcal.calibrate_rig([cam0, cam1, cam2], obs, bodies='wand',
        ...                            wand_length=0.5)
        >>> [m.write('cam%d.cameramodel' % i) for i, m in enumerate(rig.to_mrcal())]
    """
    cams = _starting_cameras(cameras)
    nc = len(cams)
    board = _board(board)
    cam, body, mark, q = _observations(observations, nc)
    nbodies = int(body.max()) + 1 if len(body) else 0
    kinds = _kinds(bodies, nbodies)
    nbodies = len(kinds)
    _check_marks(kinds, body, mark, 0 if board is None else len(board))
    if (kinds == 1).any() and not (isinstance(wand_length, numbers.Real) and
                                   0 < wand_length < _np.inf):
        raise_status(InvalidError.status, "calibrate_rig: wand_length %r: wands need their length, a number > 0"
                     % (wand_length,))
    if (kinds == 2).any() and board is None:
        raise_status(InvalidError.status, "calibrate_rig: boards need the board's points (board=)")
    order = _np.argsort(body, kind="stable")
    obs = _np.zeros(len(order), DTYPES["rig_obs"])
    obs["camera"], obs["mark"], obs["q"] = cam[order], mark[order], q[order]
    rec_b = _np.zeros(nbodies, DTYPES["rig_body"])
    rec_b["kind"] = kinds
    rec_b["n"] = _np.bincount(body, minlength=nbodies)
    rec_b["first"] = _np.concatenate([[0], _np.cumsum(rec_b["n"])[:-1]]) if nbodies else []
    if body_start is not None:
        rec_b["x"] = floats(body_start, "body_start", (nbodies, 6))
    w = None
    if weights is not None:
        w = floats(weights, "weights", (len(order),))[order]
        bad = ~(_np.isfinite(w) & (w >= 0))
        if bad.any():
            i = int(order[_np.flatnonzero(bad)[0]])
            raise_status(InvalidError.status, "calibrate_rig: weights: %r: expected a finite "
                         "number >= 0" % (float(w[bad][0]),), observation=i)
    state = _state(cams, free, fix_pose)
    outlier = _np.zeros(len(order), _np.uint8)
    stage, status, rep = _dltcal.rig_run(
        state, rec_b, obs, w, outlier, float(wand_length or 0.0), board, body_start is None,
        _options(reject_outliers, k_sigma, max_iterations))
    if status:
        _failed(stage, status, rep, state,
                lambda: _behind(state, rec_b, obs, float(wand_length or 0.0), board),
                body_start is None)
    return Rig(state, rec_b, obs, outlier, order, float(wand_length or 0.0), board,
               Report(rep), [c.imagersize for c in cams])


class Rig:
    """A calibrated rig: the result of calibrate_rig().

    cameras: a dltcal.Camera per camera, posed in the rig's world frame (the
      frame of the cameras held; the unit of the wand, the board or the
      cameras held), each with .report (a dltcal.Report of its
      dltcal_rig_camera_state: status, n_obs, n_outliers, rms_px, sigma
      (13,), sigma_rot (3,) rad about the world's axes, sigma_centre (3,)
      in the world unit, component) and .sigmas ({parameter name: 1-sigma}
      of its intrinsics, 0 for those held).
    report: the dltcal_rig_report of dltcal_rig_calibrate (n_obs,
      n_outliers, n_params, rms_px, rms_start_px: the start's, sigma_px,
      iterations and rounds: over the refinements, ncomponents), or of
      dltcal_rig_refine from body_start.
    bodies: a dltcal.Report of the bodies (kind, first, n, x (6,), status:
      UnseenError's code for a body its observations do not determine).
    outliers: (N,) bool, the observations the refinement cut, in the order
      calibrate_rig() was given them.
    centres: (ncams, 3) the cameras' centres C = -R^T t.
    wand_length: the wand's length in the rig's unit (0 without wands).

    Methods: to_mrcal() (a list of mrcal.cameramodel, one per camera),
    wand_lengths() (the wand measured again by triangulation),
    transform(R, t, s) or transform(alignment) (a new Rig in another frame),
    triangulate(pixels, ...) (dltcal.triangulate with these cameras).
    """

    def __init__(self, state, bodies, obs, outlier, order, wand_length, board, report, sizes):
        for a in (state, bodies):  # their views (reports, cameras) stay read-only
            a.flags.writeable = False
        self._state, self._bodies, self._obs = state, bodies, obs
        self._outlier, self._order = outlier, order  # the C's order, and the caller's
        self.outliers = _np.zeros(len(order), bool)
        self.outliers[order] = outlier != 0
        self.wand_length = wand_length
        self._board = board
        self.report = report
        self._sizes = sizes
        self.bodies = Report(bodies)
        self.cameras = [self._camera(k) for k in range(len(state))]
        self.centres = _np.array([-c.R.T @ c.t for c in self.cameras])

    def _camera(self, k):
        s = self._state[k, ...]
        lens = LENSMODEL_NAMES[int(s["lensmodel"])]
        n = _lensmodel(lens)[1]
        parts = _dltcal.camera(int(s["lensmodel"]), s["p"][:n], float(s["p"][SKEW]), s["R"],
                               s["t"])
        if parts[0] is None:
            raise_status(parts[1], "calibrate_rig: camera %d: %s" % (k, parts[2]), camera=k)
        names = list(PARAMS[:n]) + ["skew"]
        sig = {name: float(s["sigma"][PARAMS.index(name)]) for name in names}
        return Camera._made(lens, parts, self._sizes[k], Report(s), sig)

    def to_mrcal(self):
        """A list of mrcal.cameramodel, one per camera, each posed in the
        rig's world frame (extrinsics rt_cam_ref: the world is mrcal's
        reference frame). Imager sizes from the starting cameras, else from
        the principal points."""
        return [c.to_mrcal() for c in self.cameras]

    def wand_lengths(self, linear=False, sigma_px=0.0, min_ray_angle_deg=0.0, max_iterations=0):
        """The wand measured with the final cameras (dltcal_rig_wand_lengths):
        each wand instant's ends triangulated again from their pixels (the
        outliers left out), never taken from the refined bodies. Returns a
        dltcal.Report: n, n_failed, mean, sd, median, min, max, score_pct
        (100 sd / mean, easyWand's and Argus's wand score), scale (the
        factor giving the rig the wand's length), and lengths (nbodies,)
        (NaN for bodies that are no wand, and for instants not
        triangulated). The options are triangulate()'s. Raises
        TooFewPointsError when no instant has both ends triangulated."""
        opt = triangulate_options(linear, sigma_px, min_ray_angle_deg, max_iterations)
        status, _cams, lengths, stats = _dltcal.rig_wand_lengths(  # (the C wants them writable)
            self._state.copy(), self._bodies.copy(), self._obs, self._outlier.copy(),
            self.wand_length, opt)
        if status:
            raise_status(status, "wand_lengths")
        return Report(stats, extra={"lengths": lengths})

    def transform(self, R=None, t=None, s=1.0):
        """The rig moved into another frame, X' = s R X + t, for every camera
        and body (dltcal_rig_transform): R a rotation, s > 0 (1 with
        boards, which keep the board's unit). transform(alignment) takes an
        Alignment's s, R and t. Returns a new Rig; this one is unchanged.
        Raises InvalidError for R not a rotation or a bad s."""
        if isinstance(R, Alignment):
            R, t, s = R.R, R.t, R.s
        R = _np.eye(3) if R is None else R
        t = _np.zeros(3) if t is None else t
        state, bodies = self._state.copy(), self._bodies.copy()
        status, wand = _dltcal.rig_transform(state, bodies, self._obs, self.wand_length, R, t,
                                             float(s))
        if status:
            raise_status(status, "transform (R a rotation, s > 0, s = 1 with boards, the moved "
                         "rig finite)")
        return Rig(state, bodies, self._obs, self._outlier, self._order, wand, self._board,
                   self.report, self._sizes)

    def triangulate(self, pixels, **options):
        """dltcal.triangulate(self.cameras, pixels, **options)."""
        return triangulate(self.cameras, pixels, **options)

    def __repr__(self):
        return "dltcal.Rig(%d cameras, rms %.6g px, %d observations, %d outliers)" % (
            len(self.cameras), self.report["rms_px"], self.report["n_obs"],
            self.report["n_outliers"])


class Alignment(Report):
    """A change of frame X' = s R X + t and how well the data fitted it:
    a dltcal.Report of dltcal_alignment (s, R (3, 3), t (3,), n, rms, max,
    max_index, angle_deg; g and sigma_g for align_gravity), with .s, .R,
    .t; rig.transform(alignment) applies it."""

    __slots__ = ()

    s = property(lambda self: self["s"])
    R = property(lambda self: self["R"])
    t = property(lambda self: self["t"])


def _align(kind, what, *args, extra=False):
    status, rec, g, sigma_g = _dltcal.align(kind, *args)
    if status:
        raise_status(status, what, report=Report(rec))
    return Alignment(rec, extra={"g": g, "sigma_g": sigma_g} if extra else None)


def align_similarity(from_points, to_points, weights=None):
    """The similarity to ~ s R from + t that best maps from_points (N, 3),
    e.g. markers triangulated with the rig, onto to_points (N, 3), their
    surveyed coordinates (Umeyama's least squares, dltcal_align_similarity).
    weights (N,) or None. Returns an Alignment (rms, max: the residuals
    |to - (s R from + t)|). Raises TooFewPointsError (fewer than 3),
    DegenerateError (points on a line), MirroredError (the best fit is a
    reflection: a mirrored frame), NonFiniteError.

    Example:
        >>> a = dltcal.align_similarity(X_rig, X_survey)
        >>> rig = rig.transform(a)
    """
    return _align("similarity", "align_similarity", from_points, to_points, weights)


def align_axes(axis_points):
    """The frame of 1 to 4 axis points (easyWand's and Argus's,
    dltcal_align_axes): (k, 3), the origin, a point on +x, a point on the
    +y side in the x-y plane, a point on the +z side. Returns an Alignment
    (s = 1; angle_deg: how far the points are from a right-angled frame).
    Raises DegenerateError, MirroredError (the 4th point on the -z side).

    Example:
        >>> rig = rig.transform(dltcal.align_axes(X_axis_markers))
    """
    return _align("axes", "align_axes", axis_points)


def align_plane(points, centres):
    """The frame of points on a plane, the floor (dltcal_align_plane): z
    its normal towards most of the camera centres (ncentres, 3) (e.g.
    rig.centres), the origin at the points' centroid. Returns an Alignment
    (rms, max: the points' distances from the plane). Raises
    TooFewPointsError, DegenerateError.

    Example:
        >>> rig = rig.transform(dltcal.align_plane(X_floor, rig.centres))
    """
    return _align("plane", "align_plane", points, centres)


def align_gravity(times, track):
    """The frame of gravity from a falling object's track (dltcal_align_gravity):
    times (N,) in seconds, track (N, 3) its positions (NaN, or masked: not
    seen). z points up, the origin stays. Returns an Alignment with g (|g|
    in the rig's unit per s^2: 9.81 for metres) and sigma_g. Raises
    TooFewPointsError (fewer than 4 positions), DegenerateError (no
    acceleration).

    Example:
        >>> a = dltcal.align_gravity(frames / fps, X_ball)
        >>> a['g']
    """
    return _align("gravity", "align_gravity", times, track, extra=True)
