#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""bench_python.py BUILD: the Python module on several threads (make bench).

128 calls of dltcal.calibrate_lens (6 views of 200 points with outliers,
LENSMODEL_OPENCV5) on one thread, then 32 calls on each of 4 threads: since
the module releases the GIL around its C code, the threads share the cores.
Prints both times and their ratio, the best of 3 tries, with the target
(on a machine with 2 cores or more: the 4 threads in at most 0.85 of the
serial time) as met or NOT met, and the load average, since a shared
machine moves it. It measures; it asserts nothing (tests/python checks
that the GIL is released, without timing thresholds)."""
import os
import sys
import threading
import time

import numpy as np


def look_at(C):
    z = -C / np.linalg.norm(C)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    R = np.stack([x, np.cross(z, x), z])
    return R, -R @ C


def views(dltcal, rng, nviews=6, n=200, outliers=6):
    lens = [1000.0, 1003.0, 640.0, 480.0, -0.2, 0.08, 1e-4, -2e-4, -0.01]
    out = []
    for k in range(nviews):
        X = rng.uniform(-0.6, 0.6, (n, 3))
        R, t = look_at(np.array([np.cos(k) * 1.5, np.sin(k) * 1.0, -3.5 - 0.2 * k]))
        q = dltcal.project(("LENSMODEL_OPENCV5", lens), X @ R.T + t)
        q += rng.normal(0, 0.2, (n, 2))
        bad = rng.choice(n, outliers, replace=False)
        q[bad] += rng.uniform(30, 60, (outliers, 2))
        out.append((X, q))
    return out


def run(dltcal, v, nthreads, per_thread):
    def work():
        for _ in range(per_thread):
            dltcal.calibrate_lens(v, seed=3)
    threads = [threading.Thread(target=work) for _ in range(nthreads)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return time.perf_counter() - t0


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    sys.path.insert(0, os.path.join(build, "python"))
    import dltcal
    v = views(dltcal, np.random.default_rng(20261215))
    best = None
    for _ in range(3):
        serial = run(dltcal, v, 1, 128)
        parallel = run(dltcal, v, 4, 32)
        best = parallel / serial if best is None else min(best, parallel / serial)
        print("python module, calibrate_lens x 128: one thread %.3f s, 4 threads %.3f s "
              "(%.2f), load average %.1f" % (serial, parallel, parallel / serial,
                                            os.getloadavg()[0]))
    cores = os.cpu_count() or 1
    print("  target (%d cores): 4 threads in <= 0.85 of the serial time: %.2f: %s"
          % (cores, best, "met" if cores >= 2 and best <= 0.85 else "NOT met"))


if __name__ == "__main__":
    main()
