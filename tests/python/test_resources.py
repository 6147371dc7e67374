# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""10^5 calls leave the process's memory flat (no reference leak, on the
error paths too); the GIL is released while the C code runs: the main
thread runs during a long calibrate_lens. (How much 4 threads gain is
measured by make bench, tools/bench/bench_python.py: no timing thresholds
here.)"""
import os
import threading
import time

import numpy as np

import dltcal
from conftest import lens_views, look_at, pinhole_view

CALLS = 100000


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def calls(rng):
    """A cycle of calls over every function and the error paths."""
    X, q = pinhole_view(rng, n=8)
    cam = dltcal.calibrate(X, q)
    P = cam.P
    R, t = look_at(np.array([1.0, 0, -4]))
    cams = [cam, dltcal.Camera(intrinsics=[1200, 1190, 640, 470], R=R, t=t)]
    X1 = X[:1]
    qq = np.stack([c.project(X1) for c in cams], axis=1)
    views = lens_views(rng, nviews=2, n=20)
    bad = np.full((3, 4), np.nan)

    def too_few():
        try:
            dltcal.estimate(X[:5], q[:5])
        except dltcal.TooFewPointsError:
            pass

    def non_finite():
        try:
            dltcal.decompose(bad)
        except dltcal.NonFiniteError:
            pass

    def bad_shape():
        try:
            dltcal.project(cam, q)
        except ValueError:
            pass
    return [lambda: dltcal.estimate(X, q), lambda: dltcal.decompose(P, second=True),
            lambda: dltcal.compose(cam.K, cam.R, cam.t), lambda: cam.project(X),
            lambda: dltcal.project(("LENSMODEL_OPENCV5", views and [1000, 1000, 640, 480,
                                                                    0.1, 0, 0, 0, 0]), X),
            lambda: dltcal.triangulate(cams, qq), too_few, non_finite, bad_shape,
            lambda: dltcal.calibrate(X, q)], lambda: dltcal.calibrate_lens(views)


def test_memory_is_flat(rng):
    cycle, lens = calls(rng)
    for i in range(CALLS // 10):
        cycle[i % len(cycle)]()
    lens()
    before = rss_kib()
    for i in range(CALLS):
        cycle[i % len(cycle)]()
        if i % 1000 == 0:
            lens()
    grown = rss_kib() - before
    print("memory: %d calls, RSS grew by %d KiB" % (CALLS + CALLS // 1000, grown))
    assert grown <= 1024


def test_gil_released_during_the_c_call(rng):
    """While a thread is inside one long calibrate_lens, the main thread
    keeps running Python: its longest pause is a fraction of the call.
    This holds on a loaded machine and on one core. (Built with the GIL
    held through the C code, the pause was 0.127 s of a 0.147 s call; with
    it released, 0.036 s of 0.585 s.)"""
    views = lens_views(rng, nviews=20, n=1000, outliers=20)
    done = threading.Event()
    inside = []

    def work():
        dltcal.calibrate_lens(views, lensmodel="LENSMODEL_OPENCV8", seed=1)
        done.set()
    th = threading.Thread(target=work)
    t0 = time.perf_counter()
    th.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        inside.append(time.perf_counter())
    th.join()
    wall = time.perf_counter() - t0
    # the main thread ran during most of the call, not only before and after
    gaps = np.diff([t0] + inside + [time.perf_counter()])
    print("GIL: %.3f s call, %d main-thread iterations, longest pause %.4f s"
          % (wall, ticks, gaps.max()))
    assert gaps.max() <= 0.5 * wall


def test_triangulation_touches_only_its_outputs(rng):
    """dltcal.triangulate of 10^5 points writes X and a status per point:
    the page faults of a call stay within twice those arrays' pages (8646
    a call when every call filled the full report, about 3 times them)."""
    import resource
    cams = [dltcal.Camera(intrinsics=[1200, 1190, 640, 470], R=R, t=t)
            for R, t in (look_at(np.array(C)) for C in ([-1.0, 0, -4], [1.0, 0, -4]))]
    X = rng.uniform(-0.5, 0.5, (100000, 3))
    q = np.stack([c.project(X) for c in cams], axis=1)
    dltcal.triangulate(cams, q)
    faults = []
    for _ in range(3):
        before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        Xt, rep = dltcal.triangulate(cams, q)
        faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
        del Xt, rep
    pages = (100000 * (24 + 4)) // os.sysconf("SC_PAGE_SIZE")
    print("triangulate, 10^5 points: %s page faults a call, the outputs %d pages"
          % (faults, pages))
    assert min(faults) <= 2 * pages
