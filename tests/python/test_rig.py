# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""calibrate_rig on rigs made without dltcal (tests/python/rigsynth.py:
numpy and mrcal.project): 2 to 8 cameras, pinhole and OPENCV5, wand and
board; noise-free back to the truth to 1e-9 and bit for bit what
dltcal_rig_calibrate gives through ctypes on the same input; the cameras
`dltcal calibrate-rig` gives on the same data; every status the rig can
meet raised as its class with its detail (the groups of a disconnected
graph, the camera, the pair); the results as mrcal models; the
alignments (bit for bit the C's), the wand's lengths, a change of
frame."""
import ctypes
import os
import subprocess

import numpy as np
import pytest

import dltcal
from conftest import BUILD, DT, rig_c
from rigsynth import WAND, Rig, rotvec_matrix

mrcal = pytest.importorskip("mrcal")

CASES = [(nc, model, kind) for kind in ("wand", "board")
         for model in ("LENSMODEL_PINHOLE", "LENSMODEL_OPENCV5") for nc in (2, 3, 5, 8)]


def make(nc, model, kind, seed=None):
    rng = np.random.default_rng(seed if seed is not None else
                                nc * 10 + (kind == "board") + 100 * (model[-1] == "5"))
    return Rig(rng, nc, model, kind, 40 if kind == "wand" else 12), rng


def starting(t, rng, off=True):
    """The cameras calibrate_rig starts from: the intrinsics 1 % and 3 px
    off (the truth's if not off), camera 0 at its true pose (the world's
    frame), the others as (lensmodel, intrinsics) pairs."""
    out = []
    for k, (m, p, R, tt) in enumerate(t.cams):
        p0 = p.copy()
        if off:
            p0[:2] *= 1 + 0.01 * rng.standard_normal(2)
            p0[2:4] += 3 * rng.standard_normal(2)
        out.append(dltcal.Camera(m, p0, R, tt, imagersize=(1280, 960)) if k == 0 else (m, p0))
    return out


def error(rig, t):
    """The largest difference from the truth: intrinsics (fx fy cx cy
    relative to fx), centres (m), rotations."""
    e = 0.0
    for k, c in enumerate(rig.cameras):
        _m, p, R, _t = t.cams[k]
        e = max(e, np.max(np.abs(c.intrinsics[:4] - p[:4])) / p[0],
                np.max(np.abs(c.intrinsics[4:] - p[4:]), initial=0),
                np.max(np.abs(rig.centres[k] - t.centre(k))), np.max(np.abs(c.R - R)))
    return e


@pytest.mark.parametrize("nc,model,kind", CASES)
def test_noise_free_rig_back_to_the_truth_and_equal_to_c(ref, nc, model, kind):
    t, rng = make(nc, model, kind)
    cams = starting(t, rng)
    perm = rng.permutation(len(t.obs))  # any order: the module groups by body
    rig = dltcal.calibrate_rig(cams, t.obs[perm], bodies=kind, wand_length=WAND,
                               board=t.board, free="all")
    e = error(rig, t)
    print("%s %s %d cameras, %d observations: error %.3g, rms %.3g px, %d iterations"
          % (kind, model, nc, len(t.obs), e, rig.report["rms_px"], rig.report["iterations"]))
    assert e <= 1e-9 and rig.report["rms_px"] <= 1e-9
    assert not rig.outliers.any() and rig.outliers.shape == (len(t.obs),)
    # the same input through ctypes, the observations in the order the
    # module grouped them by body (the sums' order makes the last bits)
    order = np.argsort(t.obs[perm][:, 1], kind="stable")
    o = t.obs[perm][order]
    state = np.zeros(nc, DT["rig_camera_state"])
    for k, c in enumerate(cams):
        m, p0 = (c.lensmodel, c.intrinsics) if isinstance(c, dltcal.Camera) else c
        state[k]["lensmodel"] = list(dltcal.lensmodels()).index(m)
        state[k]["p"][:len(p0)] = p0
        state[k]["R"] = c.R if isinstance(c, dltcal.Camera) else np.eye(3)
        state[k]["t"] = c.t if isinstance(c, dltcal.Camera) else 0
        state[k]["free"] = (1 << len(p0)) - 1
    state[0]["fix_pose"] = 1
    nb = int(o[:, 1].max()) + 1
    bodies = np.zeros(nb, DT["rig_body"])
    bodies["kind"] = 1 if kind == "wand" else 2
    bodies["n"] = np.bincount(o[:, 1].astype(int), minlength=nb)
    bodies["first"] = np.concatenate([[0], np.cumsum(bodies["n"])[:-1]])
    obs = np.zeros(len(o), DT["rig_obs"])
    obs["camera"], obs["mark"], obs["q"] = o[:, 0], o[:, 2], o[:, 3:]
    st, rep, outl = rig_c(ref, state, bodies, obs, WAND if kind == "wand" else 0.0,
                          t.board)
    assert st == 0
    for k, c in enumerate(rig.cameras):
        assert c.R.tobytes() == state[k]["R"].tobytes()
        assert c.t.tobytes() == state[k]["t"].tobytes()
        assert c.intrinsics.tobytes() == state[k]["p"][:len(c.intrinsics)].tobytes()
        assert c.report.record.tobytes() == state[k].tobytes()
    assert rig.bodies.record.tobytes() == bodies.tobytes()
    assert rig.report.record.tobytes() == rep.tobytes()
    assert np.array_equal(rig.outliers[order], outl.astype(bool))


def write_inputs(tmp, t, cams, obs):
    """The starting models (every number at 17 digits) and the wand's
    tracks ('# frame point camera u v', 1-based) for dltcal calibrate-rig;
    the starting cameras as those files hold them."""
    paths = [str(tmp / ("start%d.cameramodel" % k)) for k in range(len(cams))]
    for (m, p), path in zip(cams, paths):
        with open(path, "w") as f:
            f.write("{'lensmodel': '%s', 'intrinsics': [%s], 'extrinsics': [0, 0, 0, 0, 0, 0], "
                    "'imagersize': [1280, 960]}\n" % (m, ", ".join("%.17g" % x for x in p)))
    rows = ["# frame point camera u v"] + ["%d %d %d %.17g %.17g" % (
        int(b) + 1, int(i) + 1, int(k) + 1, u, v) for k, b, i, u, v in obs]
    (tmp / "wand.vnl").write_text("\n".join(rows) + "\n")
    return paths, [(m, mrcal.cameramodel(path).intrinsics()[1]) for (m, _), path in
                   zip(cams, paths)]


def test_the_command_gives_the_same_cameras(tmp_path):
    """dltcal calibrate-rig and calibrate_rig on one OPENCV5 wand rig (0.3 px
    of noise, the start's focal lengths 2 % off and no distortion, every
    intrinsic free, the outliers cut): the same cameras to 1e-12, both being
    dltcal_rig_calibrate (the module refined once, the command in stages)."""
    t, rng = make(4, "LENSMODEL_OPENCV5", "wand", seed=11)
    obs = t.obs[np.lexsort((t.obs[:, 0], t.obs[:, 2], t.obs[:, 1]))]  # the command's order
    obs[:, 3:] = np.round(obs[:, 3:] + rng.normal(0, 0.3, (len(obs), 2)), 6)
    cams = [(m, np.r_[p[:2] * (1.02, 0.98), p[2:4], np.zeros(len(p) - 4)])
            for m, p, _R, _t in t.cams]
    paths, cams = write_inputs(tmp_path, t, cams, obs)
    out = tmp_path / "out"
    r = subprocess.run([os.path.join(BUILD, "dltcal"), "calibrate-rig", "--models",
                        ",".join(paths), "--wand-length", str(WAND), str(tmp_path / "wand.vnl"),
                        "--outdir", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rig = dltcal.calibrate_rig(cams, obs, bodies="wand", wand_length=WAND, free="all")
    assert rig.report["rounds"] >= 2 and rig.report["n_outliers"] == 0
    for k, c in enumerate(rig.cameras):
        m = mrcal.cameramodel(str(out / ("camera-%d.cameramodel" % k)))
        rt = m.extrinsics_rt_fromref()
        e = max(np.max(np.abs(m.intrinsics()[1] - c.intrinsics)) / c.intrinsics[0],
                np.max(np.abs(mrcal.R_from_r(rt[:3]) - c.R)), np.max(np.abs(rt[3:] - c.t)))
        print("camera %d: the command's and the module's %.3g apart" % (k, e))
        assert e <= 1e-12


def test_results_are_mrcal_models_in_the_world_frame():
    t, rng = make(4, "LENSMODEL_OPENCV5", "wand")
    rig = dltcal.calibrate_rig(starting(t, rng), t.obs, bodies="wand", wand_length=WAND,
                               free="all")
    models = rig.to_mrcal()
    assert len(models) == 4 and all(isinstance(m, mrcal.cameramodel) for m in models)
    assert tuple(models[0].imagersize()) == (1280, 960)
    for row in t.obs[::7]:
        k, b, i = int(row[0]), int(row[1]), int(row[2])
        X = t.marks[b][i]
        q = mrcal.project(mrcal.transform_point_rt(models[k].extrinsics_rt_fromref(), X),
                          *models[k].intrinsics())
        assert np.max(np.abs(q - row[3:])) <= 1e-6
    back = [dltcal.from_mrcal(m) for m in models]
    X, rep = dltcal.triangulate(back, np.stack([mrcal.project(
        t.marks[0] @ R.T + tt, m, p) for m, p, R, tt in t.cams], axis=1))
    assert np.max(np.abs(X - t.marks[0])) <= 1e-8


def test_noise_gives_sigmas_and_cuts_outliers():
    t, rng = make(4, "LENSMODEL_PINHOLE", "wand", seed=7)
    obs = t.obs.copy()
    obs[:, 3:] += rng.normal(0, 0.25, (len(obs), 2))
    bad = rng.choice(len(obs), 6, replace=False)
    obs[bad, 3:] += 40
    rig = dltcal.calibrate_rig(starting(t, rng), obs, bodies="wand", wand_length=WAND,
                               free=("fx", "fy", "cx", "cy"))
    assert set(np.flatnonzero(rig.outliers)) == set(bad)
    assert 0.2 <= rig.report["sigma_px"] <= 0.3 and rig.report["n_outliers"] == 6
    for k, c in enumerate(rig.cameras[1:], 1):
        s = c.report["sigma_centre"]
        assert np.all(s > 0) and np.all(np.abs(rig.centres[k] - t.centre(k)) <= 6 * s)
        assert 0 < c.sigmas["fx"] < 10 and c.report["n_outliers"] >= 0
    w = rig.wand_lengths()
    assert w["n"] == 40 and abs(w["median"] - WAND) <= 0.01 and 0 < w["score_pct"] < 5
    assert np.isnan(w["lengths"]).sum() == 0 and w["lengths"].shape == (40,)


def test_wand_lengths_noise_free():
    t, rng = make(3, "LENSMODEL_PINHOLE", "wand")
    rig = dltcal.calibrate_rig(starting(t, rng, off=False), t.obs, bodies="wand",
                               wand_length=WAND)
    w = rig.wand_lengths()
    assert abs(w["mean"] - WAND) <= 1e-9 and w["score_pct"] <= 1e-7 and w["n_failed"] == 0


def test_known_start_refines_to_the_same():
    t, rng = make(3, "LENSMODEL_PINHOLE", "wand")
    cams = [dltcal.Camera(m, p, R, tt) for m, p, R, tt in t.cams]
    x = np.zeros((40, 6))
    for b, X in enumerate(t.marks):
        x[b, :3] = X.mean(axis=0)
        x[b, 3:] = (X[1] - X[0]) / np.linalg.norm(X[1] - X[0])
    rig = dltcal.calibrate_rig(cams, t.obs, bodies="wand", wand_length=WAND, body_start=x)
    assert error(rig, t) <= 1e-12 and rig.report["rms_start_px"] <= 1e-9


def test_free_per_camera():
    """Camera 0's intrinsics known, the others' free: back to the truth, and
    the sigmas say which were estimated."""
    t, rng = make(3, "LENSMODEL_OPENCV5", "wand")
    cams = starting(t, rng)
    cams[0] = cams[0].replace(intrinsics=t.cams[0][1])
    rig = dltcal.calibrate_rig(cams, t.obs, bodies="wand", wand_length=WAND,
                               free=[(), "all", ("fx", "fy", "cx", "cy", "k1", "k2", "p1",
                                                 "p2", "k3")])
    assert error(rig, t) <= 1e-9
    assert all(v == 0 for v in rig.cameras[0].sigmas.values())
    assert all(rig.cameras[1].sigmas[k] > 0 for k in ("fx", "k3"))
    assert rig.cameras[1].sigmas["skew"] == 0
    assert list(rig._state["free"]) == [0, 511, 511]


def test_mixed_bodies_and_weights():
    """Wands and background points together (a kind per body), weights."""
    t, rng = make(3, "LENSMODEL_PINHOLE", "wand")
    P = rng.uniform(-1, 1, (30, 3))
    rows = [(k, 40 + b, 0, *mrcal.project(P[b] @ R.T + tt, m, p))
            for b in range(30) for k, (m, p, R, tt) in enumerate(t.cams)]
    obs = np.vstack([t.obs, rows])
    kinds = ["wand"] * 40 + ["point"] * 30
    rig = dltcal.calibrate_rig(starting(t, rng, off=False), obs, bodies=kinds,
                               wand_length=WAND, weights=np.full(len(obs), 0.5))
    assert error(rig, t) <= 1e-9
    assert list(rig.bodies["kind"]) == [1] * 40 + [0] * 30
    assert np.max(np.abs(rig.bodies["x"][40:, :3] - P)) <= 1e-9
    with pytest.raises(ValueError, match="69 kinds for observations of 70 bodies"):
        dltcal.calibrate_rig(starting(t, rng), obs, bodies=kinds[:-1], wand_length=WAND)


# --- failures, each with its detail ----------------------------------------

def expect(cls, *args, **kw):
    with pytest.raises(cls) as e:
        dltcal.calibrate_rig(*args, **kw)
    assert isinstance(e.value, dltcal.Error) and e.value.status == cls.status
    print(e.value)
    return e.value


def test_disconnected_names_the_groups():
    t, rng = make(4, "LENSMODEL_PINHOLE", "wand")
    o = t.obs
    keep = ((o[:, 0] < 2) & (o[:, 1] < 20)) | ((o[:, 0] >= 2) & (o[:, 1] >= 20))
    e = expect(dltcal.DisconnectedError, starting(t, rng), o[keep], bodies="wand",
               wand_length=WAND)
    assert e.groups == [[0, 1], [2, 3]] and "groups [0, 1], [2, 3]" in str(e)
    assert e.report["ncomponents"] == 2


def test_a_camera_that_sees_too_few():
    t, rng = make(4, "LENSMODEL_PINHOLE", "wand")
    o = t.obs
    keep = (o[:, 0] != 2) | (o[:, 1] < 2)
    e = expect(dltcal.TooFewPointsError, starting(t, rng), o[keep], bodies="wand",
               wand_length=WAND)
    assert e.camera == 2 and "camera 2" in str(e)


def test_a_held_camera_facing_away_is_mirrored():
    """A held camera turned about its y axis sees the same pixels with every
    mark behind it: the refinement refuses it, naming the camera, with the
    outlier cut too (it once cut all of that camera's observations and
    called the rig fine)."""
    t, rng = make(3, "LENSMODEL_PINHOLE", "wand")
    cams = [dltcal.Camera(m, p, R, tt) for m, p, R, tt in t.cams]
    F = np.diag([-1.0, 1, -1])
    cams[1] = cams[1].replace(R=F @ cams[1].R, t=F @ cams[1].t)
    e = expect(dltcal.MirroredError, cams, t.obs, bodies="wand", wand_length=WAND,
               fix_pose=(0, 1), reject_outliers=False)
    assert e.camera == 1 and "camera 1" in str(e)
    e = expect(dltcal.MirroredError, cams, t.obs, bodies="wand", wand_length=WAND,
               fix_pose=(0, 1))
    assert e.camera == 1 and "camera 1" in str(e)


def test_coplanar_points_name_the_pair():
    rng = np.random.default_rng(3)
    t = Rig(rng, 2, "LENSMODEL_PINHOLE", "wand", 1)
    X = np.hstack([rng.uniform(-0.6, 0.6, (60, 2)), np.zeros((60, 1))])
    rows = []
    for k, (m, p, R, tt) in enumerate(t.cams):
        q = mrcal.project(X @ R.T + tt, m, p)
        rows += [(k, b, 0, q[b, 0], q[b, 1]) for b in range(60)]
    cams = [dltcal.Camera(m, p, R, tt) for m, p, R, tt in t.cams]
    e = expect(dltcal.CoplanarError, cams, np.array(rows), fix_pose=(0, 1))
    assert e.pair == (0, 1)


def test_a_wand_that_never_moves_in_depth():
    rng = np.random.default_rng(4)
    t = Rig(rng, 2, "LENSMODEL_PINHOLE", "wand", 1)
    rows = []
    for b in range(40):
        c = np.array([rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), 0.0])
        a = rng.uniform(0, np.pi)
        ends = [c - WAND / 2 * np.array([np.cos(a), np.sin(a), 0]),
                c + WAND / 2 * np.array([np.cos(a), np.sin(a), 0])]
        for k, (m, p, R, tt) in enumerate(t.cams):
            q = mrcal.project(np.array(ends) @ R.T + tt, m, p)
            rows += [(k, b, i, q[i, 0], q[i, 1]) for i in range(2)]
    with pytest.raises((dltcal.DegenerateError, dltcal.CoplanarError)) as e:
        dltcal.calibrate_rig([dltcal.Camera(m, p, R, tt) for m, p, R, tt in t.cams],
                             np.array(rows), bodies="wand", wand_length=WAND)
    assert e.value.pair == (0, 1)


def test_diverged():
    t, rng = make(3, "LENSMODEL_OPENCV5", "wand")
    expect(dltcal.DivergedError, starting(t, rng), t.obs, bodies="wand", wand_length=WAND,
           free="all", max_iterations=1)


@pytest.mark.parametrize("change,cls,words", [
    (lambda o: o.__setitem__((5, 0), 7), dltcal.InvalidError, r"camera 7.0: .*observation 5"),
    (lambda o: o.__setitem__((5, 2), 2), dltcal.InvalidError, r"mark 2: .*observation 5"),
    (lambda o: o.__setitem__((5, 1), 1.5), dltcal.InvalidError, r"body 1.5: .*observation 5"),
    (lambda o: o.__setitem__((5, 3), np.nan), dltcal.NonFiniteError, r"pixel .*observation 5"),
], ids=["camera", "mark", "body", "pixel"])
def test_bad_observations_are_named(change, cls, words):
    t, rng = make(3, "LENSMODEL_PINHOLE", "wand")
    o = t.obs.copy()
    change(o)
    e = expect(cls, starting(t, rng), o, bodies="wand", wand_length=WAND)
    assert e.observation == 5
    with pytest.raises(cls, match=words):
        dltcal.calibrate_rig(starting(t, rng), o, bodies="wand", wand_length=WAND)


def test_bad_arguments():
    t, rng = make(3, "LENSMODEL_PINHOLE", "wand")
    cams = starting(t, rng)
    expect(dltcal.InvalidError, cams, t.obs, bodies="wand")
    expect(dltcal.InvalidError, cams, t.obs, bodies="board")
    with pytest.raises(ValueError, match="free: camera 0"):
        dltcal.calibrate_rig(cams, t.obs, bodies="wand", wand_length=WAND, free=("k1",))
    with pytest.raises(ValueError, match="fix_pose"):
        dltcal.calibrate_rig(cams, t.obs, bodies="wand", wand_length=WAND, fix_pose=(5,))
    with pytest.raises(dltcal.InvalidError, match="dltcal_rig_calibrate: its arguments"):
        dltcal.calibrate_rig(cams, t.obs, bodies="wand", wand_length=WAND, fix_pose=())
    with pytest.raises(ValueError, match="bodies"):
        dltcal.calibrate_rig(cams, t.obs, bodies="stick", wand_length=WAND)
    with pytest.raises(TypeError, match="masked"):
        dltcal.calibrate_rig(cams, np.ma.masked_array(t.obs), bodies="wand", wand_length=WAND)
    with pytest.raises(ValueError, match="1 to 32"):
        dltcal.calibrate_rig(cams * 11, t.obs, bodies="wand", wand_length=WAND)
    with pytest.raises(dltcal.InvalidError, match="fx and fy"):
        dltcal.calibrate_rig([("LENSMODEL_PINHOLE", [0, 1000, 640, 480])] + cams[1:], t.obs,
                             bodies="wand", wand_length=WAND)


# --- frames -----------------------------------------------------------------

def test_transform_and_alignments():
    t, rng = make(3, "LENSMODEL_PINHOLE", "wand")
    rig = dltcal.calibrate_rig(starting(t, rng, off=False), t.obs, bodies="wand",
                               wand_length=WAND)
    R = rotvec_matrix(np.array([0.3, -0.2, 0.5]))
    tt, s = np.array([1.0, -2.0, 0.5]), 2.5
    moved = rig.transform(R, tt, s)
    assert np.max(np.abs(moved.centres - (rig.centres @ R.T * s + tt))) <= 1e-12
    assert abs(moved.wand_length - s * WAND) <= 1e-15
    # the similarity between the two frames, from the camera centres
    a = dltcal.align_similarity(rig.centres, moved.centres)
    assert abs(a.s - s) <= 1e-12 and np.max(np.abs(a.R - R)) <= 1e-12
    assert np.max(np.abs(a.t - tt)) <= 1e-12 and a["rms"] <= 1e-12
    back = moved.transform(a.R.T, -a.R.T @ a.t / a.s, 1 / a.s)
    assert np.max(np.abs(back.centres - rig.centres)) <= 1e-12
    with pytest.raises(dltcal.MirroredError):
        dltcal.align_similarity(rig.centres.tolist() + [[0, 0, 0.0]],
                                (np.vstack([rig.centres, [[0, 0, 0]]]) * [1, 1, -1]))
    with pytest.raises(dltcal.InvalidError):
        rig.transform(np.diag([1.0, 1, -1]))
    # axis points: the origin, +x, +y side, +z side
    axis = np.array([[0.1, 0.2, 0.0], [1.1, 0.2, 0.0], [0.1, 1.0, 0.0], [0.1, 0.2, 1.0]])
    a = dltcal.align_axes(axis)
    assert np.max(np.abs(a.R - np.eye(3))) <= 1e-12 and np.max(np.abs(a.t + axis[0])) <= 1e-12
    with pytest.raises(dltcal.MirroredError):
        dltcal.align_axes(axis * [1, 1, -1])
    with pytest.raises(dltcal.DegenerateError):
        dltcal.align_axes(axis[[0, 0]])
    floor = np.hstack([rng.uniform(-1, 1, (20, 2)), np.zeros((20, 1))])
    a = dltcal.align_plane(floor, rig.centres)
    assert a["rms"] <= 1e-12 and abs(abs(a.R[2, 2]) - 1) <= 1e-12
    # gravity: a thrown ball at 100 frames per second, 9.81 m/s^2 down -y
    times = np.arange(30) / 100.0
    track = np.array([0.1, 0.5, 2.0]) + np.outer(times, [0.5, 2.0, 0.1]) \
        + 0.5 * np.outer(times ** 2, [0, -9.81, 0])
    track[4] = np.nan
    a = dltcal.align_gravity(times, track)
    assert abs(a["g"] - 9.81) <= 1e-9 and np.max(np.abs(a.R[2] - [0, 1, 0])) <= 1e-12
    with pytest.raises(dltcal.DegenerateError):
        dltcal.align_gravity(times, np.outer(times, [1.0, 0, 0]))
    with pytest.raises(dltcal.TooFewPointsError):
        dltcal.align_gravity(times[:3], track[:3])


def test_boards_keep_their_unit():
    t, rng = make(2, "LENSMODEL_PINHOLE", "board")
    rig = dltcal.calibrate_rig(starting(t, rng, off=False), t.obs, bodies="board",
                               board=t.board[:, :2])
    assert error(rig, t) <= 1e-9
    with pytest.raises(dltcal.InvalidError):
        rig.transform(s=2.0)
    moved = rig.transform(np.eye(3), [0, 0, 1.0])
    assert np.max(np.abs(moved.centres - rig.centres - [0, 0, 1])) <= 1e-12


def test_alignments_equal_c(ref):
    """Each alignment bit for bit the C function's on the same points."""
    rng = np.random.default_rng(9)
    A = rng.uniform(-1, 1, (12, 3))
    Rt = rotvec_matrix(np.array([0.2, 0.4, -0.3]))
    B = 1.7 * A @ Rt.T + [0.3, -0.1, 2.0] + rng.normal(0, 1e-3, A.shape)
    centres = rng.uniform(-1, 1, (3, 3)) + [0, 0, 3]
    times = np.arange(20) / 50.0
    track = np.outer(times, [0.3, 1.0, 0.2]) + 0.5 * np.outer(times ** 2, [0, 0, -9.81])
    lib = ref.lib
    for name, got, call in (
            ("similarity", dltcal.align_similarity(A, B),
             lambda a: lib.dltcal_align_similarity(ctypes.c_size_t(12), A.ctypes.data,
                                                   B.ctypes.data, None, a.ctypes.data)),
            ("axes", dltcal.align_axes(A[:4]),
             lambda a: lib.dltcal_align_axes(ctypes.c_size_t(4), A.ctypes.data, a.ctypes.data)),
            ("plane", dltcal.align_plane(A, centres),
             lambda a: lib.dltcal_align_plane(ctypes.c_size_t(12), A.ctypes.data,
                                              ctypes.c_size_t(3), centres.ctypes.data,
                                              a.ctypes.data)),
            ("gravity", dltcal.align_gravity(times, track),
             lambda a: lib.dltcal_align_gravity(ctypes.c_size_t(20), times.ctypes.data,
                                                track.ctypes.data, a.ctypes.data, None, None))):
        a = np.zeros((), DT["alignment"])
        assert call(a) == 0, name
        assert got.record.tobytes() == a.tobytes(), name


def test_wand_lengths_equal_c(ref):
    t, rng = make(3, "LENSMODEL_PINHOLE", "wand", seed=11)
    obs = t.obs.copy()
    obs[:, 3:] += rng.normal(0, 0.3, (len(obs), 2))
    rig = dltcal.calibrate_rig(starting(t, rng, off=False), obs, bodies="wand",
                               wand_length=WAND)
    w = rig.wand_lengths()
    c = np.zeros((), DT["rig"])
    outlier = rig._outlier.copy()
    c["ncams"], c["_cams"] = len(rig._state), rig._state.ctypes.data
    c["nbodies"], c["_bodies"] = len(rig._bodies), rig._bodies.ctypes.data
    c["nobs"], c["_obs"] = len(rig._obs), rig._obs.ctypes.data
    c["_outlier"], c["wand_length"] = outlier.ctypes.data, WAND
    cams = np.zeros(3, DT["rig_camera"])
    lengths = np.zeros(len(rig._bodies))
    stats = np.zeros((), DT["wand_stats"])
    assert ref.lib.dltcal_rig_wand_lengths(c.ctypes.data, cams.ctypes.data, None,
                                           lengths.ctypes.data, stats.ctypes.data) == 0
    assert w.record.tobytes() == stats.tobytes() and w["lengths"].tobytes() == lengths.tobytes()
    assert 0.05 < w["score_pct"] < 1 and abs(w["median"] - WAND) <= 2e-3
