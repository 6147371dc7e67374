#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""check_exports_formats.py BUILD: dltcal export and import checked by the
other programs' own readers: cv2.FileStorage and cv2.projectPoints (OpenCV),
PyYAML (ROS, Kalibr), COLMAP's camera formulas written out here, tomllib
and OpenCV as aniposelib projects (Anipose); the refusals named; the round
trips export -> import exact."""
import os
import subprocess
import sys
import tempfile
import tomllib

import cv2
import numpy as np
import yaml

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
DLTCAL = os.path.join(BUILD, "dltcal")
W, H = 1280, 960
TOL = 1e-9
failed = 0
rng = np.random.default_rng(13)


def check(ok, what):
    global failed
    print(("ok  " if ok else "FAIL") + " formats: " + what)
    failed += 0 if ok else 1


def run(*args):
    return subprocess.run([DLTCAL, *args], capture_output=True, text=True)


# Distortion per lens model, small enough that the points stay in the image.
LENSES = {
    "LENSMODEL_PINHOLE": [],
    "LENSMODEL_OPENCV4": [-0.12, 0.03, 0.001, -0.0015],
    "LENSMODEL_OPENCV5": [-0.12, 0.03, 0.001, -0.0015, 0.004],
    "LENSMODEL_OPENCV8": [-0.12, 0.03, 0.001, -0.0015, 0.004, 0.05, -0.01, 0.002],
}


def write_model(path, lens, rt):
    k = [1000 + rng.uniform(-50, 50), 1000 + rng.uniform(-50, 50),
         (W - 1) / 2 + rng.uniform(-20, 20), (H - 1) / 2 + rng.uniform(-20, 20)]
    k += [d * rng.uniform(0.8, 1.2) for d in LENSES[lens]]
    with open(path, "w") as f:
        f.write("{\n 'lensmodel': '%s',\n 'intrinsics': [%s],\n 'extrinsics': [%s],\n"
                " 'imagersize': [%d, %d],\n}\n" % (lens, ", ".join(map(repr, k)),
                                                  ", ".join(map(repr, rt)), W, H))
    return np.array(k), np.array(rt)


def points(rt, n=50):
    """World points in front of the camera rt (they land in the image)."""
    R, _ = cv2.Rodrigues(np.array(rt[:3]))
    z = rng.uniform(2, 6, n)
    p = np.c_[rng.uniform(-0.4, 0.4, n) * z, rng.uniform(-0.3, 0.3, n) * z, z]
    return (R.T @ (p - rt[3:]).T).T


def project_dltcal(model, X, tmp):
    path = os.path.join(tmp, "points.vnl")
    np.savetxt(path, X, fmt="%.17g", header="X Y Z", comments="# ")
    r = run("project", model, path)
    rows = [l.split() for l in r.stdout.splitlines() if l and not l.startswith("#")]
    return np.array([[float(v) for v in row[3:5]] for row in rows])


def worst(a, b):
    a, b = np.asarray(a, float).reshape(-1, 2), np.asarray(b, float).reshape(-1, 2)
    return float(np.max(np.abs(a - b))) if a.shape == b.shape and len(a) else np.inf


def cv_project(X, rt, K, d):
    q, _ = cv2.projectPoints(X.reshape(-1, 1, 3), np.array(rt[:3]), np.array(rt[3:]),
                             np.asarray(K, float), np.asarray(d, float))
    return q.reshape(-1, 2)


def random_rt():
    return list(rng.uniform(-0.3, 0.3, 3)) + list(rng.uniform(-1, 1, 3))


def opencv_matrix(loader, node):
    m = loader.construct_mapping(node, deep=True)
    return np.array(m["data"], float).reshape(m["rows"], m["cols"])


def test_opencv(tmp, models):
    yaml.add_constructor("tag:yaml.org,2002:opencv-matrix", opencv_matrix,
                         Loader=yaml.SafeLoader)
    for lens, (model, k, rt, X, q) in models.items():
        for fmt, ext in (("opencv", "yml"), ("opencv-xml", "xml")):
            out = os.path.join(tmp, "cv_%s.%s" % (lens, ext))
            r = run("export", "--format", fmt, model, "-o", out, "--rms", "0.25")
            fs = cv2.FileStorage(out, cv2.FILE_STORAGE_READ) if r.returncode == 0 else None
            if not fs or not fs.isOpened():
                check(False, "%s %s: cv2.FileStorage reads it (%s)" % (fmt, lens, r.stderr))
                continue
            K = fs.getNode("camera_matrix").mat()
            d = fs.getNode("distortion_coefficients").mat()
            size = (int(fs.getNode("image_width").real()), int(fs.getNode("image_height").real()))
            rms = fs.getNode("avg_reprojection_error").real()
            e = worst(cv_project(X, rt, K, d), q)
            check(e <= TOL and size == (W, H) and rms == 0.25,
                  "%s %s: cv2.FileStorage + cv2.projectPoints = dltcal project "
                  "(%.2g px), image size, avg_reprojection_error" % (fmt, lens, e))
        with open(os.path.join(tmp, "cv_%s.yml" % lens)) as f:
            text = f.read()
        y = yaml.load(text, Loader=yaml.SafeLoader)
        check(text.startswith("%YAML 1.1\n---\n") and
              np.array_equal(y["camera_matrix"], K) and y["image_width"] == W,
              "opencv %s: '%%YAML 1.1' and '---'; PyYAML reads the same K" % lens)
    # OpenCV's own files, YAML ("%YAML:1.0", which libyaml refuses) and XML,
    # with numbers that need all 17 digits, import exactly (--format opencv
    # reads both; opencv-xml is the same reader).
    Kown = np.array([[900.5 + 1 / 3, 0, 600.25], [0, 901.5, 450.75 + 1 / 7], [0, 0, 1]])
    down = np.array([-0.1, 0.02, 0.001, 0.002, 1 / 3, 1e-5 / 3, -2 / 3, 0.1 / 7])
    for ext, fmt, nd, lm in (("yml", "opencv", 5, "LENSMODEL_OPENCV5"),
                             ("xml", "opencv", 5, "LENSMODEL_OPENCV5"),
                             ("xml", "opencv-xml", 8, "LENSMODEL_OPENCV8")):
        own = os.path.join(tmp, "own_%s_%d.%s" % (fmt, nd, ext))
        fs = cv2.FileStorage(own, cv2.FILE_STORAGE_WRITE)
        fs.write("calibration_time", "Tue Dec 15 08:00:00 2026")
        fs.writeComment("flags: +fix_principal_point")  # as OpenCV's calibration tutorial
        fs.write("image_width", 1200)
        fs.write("image_height", 900)
        fs.write("camera_matrix", Kown)
        fs.write("distortion_coefficients", down[:nd].reshape(nd, 1))
        fs.write("per_view_reprojection_errors", np.array([[0.25], [0.5]]))
        fs.release()
        outdir = own + ".d"
        os.mkdir(outdir)
        r = run("import", "--format", fmt, own, "--outdir", outdir)
        head = "%YAML:1.0" if ext == "yml" else '<?xml version="1.0"?>\n<opencv_storage>'
        text = open(own).read()
        ok = r.returncode == 0 and text.startswith(head) and "flags: +fix" in text
        if ok:
            import mrcal
            m = mrcal.cameramodel(os.path.join(outdir, os.path.basename(own)[:-4]
                                               + ".cameramodel"))
            got_lm, intr = m.intrinsics()
            want = [Kown[0, 0], Kown[1, 1], Kown[0, 2], Kown[1, 2], *down[:nd]]
            ok = got_lm == lm and np.array_equal(intr, want) and \
                tuple(m.imagersize()) == (1200, 900)
        check(ok, "%s: a file cv2.FileStorage wrote (%s, %d coefficients) imports exactly %s"
              % (fmt, ext, nd, r.stderr))
    # OpenCV's 14 coefficients have no dltcal lens model: refused by name.
    own = os.path.join(tmp, "own14.xml")
    fs = cv2.FileStorage(own, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", 1200)
    fs.write("image_height", 900)
    fs.write("camera_matrix", Kown)
    fs.write("distortion_coefficients", np.r_[down, np.zeros(5), 1e-3].reshape(14, 1))
    fs.release()
    r = run("import", "--format", "opencv", own, "--outdir", tmp)
    check(r.returncode == 2 and "14 of them" in r.stderr and own + ":" in r.stderr,
          "opencv: cv2.FileStorage's 14 coefficients refused by name: " + r.stderr.strip())
    # From standard input the camera has no file name to take: it is
    # "camera" (once named "c", the first letter of it).
    d = os.path.join(tmp, "stdin")
    os.mkdir(d)
    with open(os.path.join(tmp, "own_opencv_5.yml")) as f:
        r = subprocess.run([DLTCAL, "import", "--format", "opencv", "-", "--outdir", d],
                           stdin=f, capture_output=True, text=True)
    check(r.returncode == 0 and os.listdir(d) == ["camera.cameramodel"],
          "opencv: from standard input the model is camera.cameramodel: %s %s"
          % (os.listdir(d), r.stderr.strip()))


def test_ros(tmp, models):
    for lens, (model, k, rt, X, q) in models.items():
        out = os.path.join(tmp, "ros_%s.yaml" % lens)
        r = run("export", "--format", "ros", model, "-o", out)
        if r.returncode != 0:
            check(False, "ros %s: exported (%s)" % (lens, r.stderr))
            continue
        with open(out) as f:
            y = yaml.safe_load(f)
        K = np.array(y["camera_matrix"]["data"]).reshape(3, 3)
        D = y["distortion_coefficients"]["data"]
        P = np.array(y["projection_matrix"]["data"]).reshape(3, 4)
        model_name = "rational_polynomial" if lens.endswith("8") else "plumb_bob"
        fields = (y["image_width"] == W and y["image_height"] == H and
                  y["camera_name"] == lens and y["distortion_model"] == model_name and
                  len(D) == (8 if lens.endswith("8") else 5) and
                  y["distortion_coefficients"]["cols"] == len(D) and
                  y["rectification_matrix"]["data"] == [1, 0, 0, 0, 1, 0, 0, 0, 1] and
                  np.array_equal(P, np.c_[K, np.zeros(3)]))
        e = worst(cv_project(X, rt, K, D), q)
        check(fields and e <= TOL, "ros %s: PyYAML reads camera_info (%s, R = I, P = [K|0]);"
              " cv2.projectPoints = dltcal project (%.2g px)" % (lens, model_name, e))


def qvec2rotmat(q):
    """COLMAP's (scripts/python/read_write_model.py), written out here."""
    w, x, y, z = q
    return np.array([[1 - 2 * y * y - 2 * z * z, 2 * x * y - 2 * w * z, 2 * z * x + 2 * w * y],
                     [2 * x * y + 2 * w * z, 1 - 2 * x * x - 2 * z * z, 2 * y * z - 2 * w * x],
                     [2 * z * x - 2 * w * y, 2 * y * z + 2 * w * x, 1 - 2 * x * x - 2 * y * y]])


def colmap_project(model, params, q, t, X):
    """COLMAP's camera models (src/colmap/sensor/models.h): pixels with the
    origin at the corner of the top-left pixel."""
    p = (qvec2rotmat(q) @ X.T).T + t
    u, v = p[:, 0] / p[:, 2], p[:, 1] / p[:, 2]
    fx, fy, cx, cy = params[:4]
    if model != "PINHOLE":
        k = list(params[4:]) + [0] * 8
        k1, k2, p1, p2, k3, k4, k5, k6 = k[:8]
        u2, uv, v2 = u * u, u * v, v * v
        r2 = u2 + v2
        if model == "OPENCV":
            radial = k1 * r2 + k2 * r2 * r2
            du = u * radial + 2 * p1 * uv + p2 * (r2 + 2 * u2)
            dv = v * radial + 2 * p2 * uv + p1 * (r2 + 2 * v2)
        else:
            r4, r6 = r2 * r2, r2 * r2 * r2
            radial = (1 + k1 * r2 + k2 * r4 + k3 * r6) / (1 + k4 * r2 + k5 * r4 + k6 * r6)
            du = u * radial + 2 * p1 * uv + p2 * (r2 + 2 * u2) - u
            dv = v * radial + 2 * p2 * uv + p1 * (r2 + 2 * v2) - v
        u, v = u + du, v + dv
    return np.c_[fx * u + cx, fy * v + cy]


def read_colmap(cameras, images):
    """As read_write_model.py reads the text files."""
    cams, imgs = {}, []
    for line in open(cameras):
        e = line.split()
        if e and not e[0].startswith("#"):
            cams[int(e[0])] = (e[1], int(e[2]), int(e[3]), np.array(e[4:], float))
    with open(images) as f:
        while True:
            line = f.readline()
            if not line:
                break
            e = line.split()
            if e and not e[0].startswith("#"):
                imgs.append((np.array(e[1:5], float), np.array(e[5:8], float), int(e[8]), e[9]))
                f.readline()
    return cams, imgs


def test_colmap(tmp, models):
    out = os.path.join(tmp, "colmap", "cameras.txt")
    os.mkdir(os.path.dirname(out))
    r = run("export", "--format", "colmap", "-o", out, *[m[0] for m in models.values()])
    if r.returncode != 0:
        return check(False, "colmap: exported (%s)" % r.stderr)
    cams, imgs = read_colmap(out, os.path.join(os.path.dirname(out), "images.txt"))
    want = {"LENSMODEL_PINHOLE": "PINHOLE", "LENSMODEL_OPENCV4": "OPENCV",
            "LENSMODEL_OPENCV5": "FULL_OPENCV", "LENSMODEL_OPENCV8": "FULL_OPENCV"}
    for (q, t, cid, name), (lens, (model, k, rt, X, qpx)) in zip(imgs, models.items()):
        cm, w, h, params = cams[cid]
        e = worst(colmap_project(cm, params, q, t, X), qpx + 0.5)
        half = params[2] - k[2] == 0.5 and params[3] - k[3] == 0.5
        check(name == lens and cm == want[lens] and (w, h) == (W, H) and q[0] >= 0 and
              e <= TOL and half, "colmap %s: %s; COLMAP's formulas = dltcal project + 0.5 "
              "(%.2g px); cx, cy + 0.5" % (lens, cm, e))


def test_kalibr(tmp, models):
    lenses = ["LENSMODEL_OPENCV4", "LENSMODEL_PINHOLE"]
    out = os.path.join(tmp, "camchain.yaml")
    r = run("export", "--format", "kalibr", "-o", out, *[models[l][0] for l in lenses])
    if r.returncode != 0:
        return check(False, "kalibr: exported (%s)" % r.stderr)
    with open(out) as f:
        y = yaml.safe_load(f)
    T = []
    for l in lenses:
        R, _ = cv2.Rodrigues(models[l][2][:3])
        T.append(np.r_[np.c_[R, models[l][2][3:]], [[0, 0, 0, 1]]])
    Trel = np.array(y["cam1"]["T_cn_cnm1"])
    erel = float(np.max(np.abs(Trel - T[1] @ np.linalg.inv(T[0]))))
    for i, l in enumerate(lenses):
        c = y["cam%d" % i]
        model, k, rt, X, q = models[l]
        fu, fv, pu, pv = c["intrinsics"]
        e = worst(cv_project(X, rt, [[fu, 0, pu], [0, fv, pv], [0, 0, 1]],
                             c["distortion_coeffs"]), q)
        check(c["camera_model"] == "pinhole" and c["distortion_model"] == "radtan" and
              c["resolution"] == [W, H] and len(c["distortion_coeffs"]) == 4 and
              ("T_cn_cnm1" in c) == (i > 0) and e <= TOL,
              "kalibr cam%d %s: PyYAML reads pinhole-radtan; OpenCV's projection of it = "
              "dltcal project (%.2g px)" % (i, l, e))
    check(erel <= 1e-12, "kalibr: T_cn_cnm1 = T_cam1 T_cam0^-1 (%.2g)" % erel)
    # import writes its models all or none: cam1's path is a folder, so
    # cam0 must not be written either.
    d = os.path.join(tmp, "allornone")
    os.makedirs(os.path.join(d, "cam1.cameramodel"))
    r = run("import", "--format", "kalibr", out, "--outdir", d)
    check(r.returncode != 0 and sorted(os.listdir(d)) == ["cam1.cameramodel"] and
          "cam1.cameramodel" in r.stderr and not r.stdout,
          "kalibr: import writes every model or none (%s; %s)"
          % (sorted(os.listdir(d)), r.stderr.strip()))
    # Kalibr's ConfigReader.py refuses a focal length or principal point that
    # YAML reads as an integer: 1000 must be written 1000.0.
    whole = os.path.join(tmp, "whole.cameramodel")
    with open(whole, "w") as f:
        f.write("{'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1000, 1000, 640, 480], "
                "'extrinsics': [0, 0, 0, 0, 0, 0], 'imagersize': [%d, %d]}\n" % (W, H))
    r = run("export", "--format", "kalibr", whole)
    c = yaml.safe_load(r.stdout)["cam0"] if r.returncode == 0 else {}
    check(c and all(isinstance(x, float) for x in c["intrinsics"]) and
          all(isinstance(x, int) for x in c["resolution"]),
          "kalibr: whole-number intrinsics are YAML floats, the resolution integers")


def test_anipose(tmp, models):
    lenses = ["LENSMODEL_PINHOLE", "LENSMODEL_OPENCV4", "LENSMODEL_OPENCV5"]
    out = os.path.join(tmp, "calibration.toml")
    r = run("export", "--format", "anipose", "-o", out, *[models[l][0] for l in lenses])
    if r.returncode != 0:
        return check(False, "anipose: exported (%s)" % r.stderr)
    with open(out, "rb") as f:
        t = tomllib.load(f)
    for i, l in enumerate(lenses):
        c = t["cam_%d" % i]
        model, k, rt, X, q = models[l]
        # aniposelib's Camera.project: cv2.projectPoints(points, rvec, tvec,
        # matrix, dist) with the values of the TOML.
        e = worst(cv_project(X, np.r_[c["rotation"], c["translation"]], c["matrix"],
                             c["distortions"]), q)
        check(c["name"] == l and c["size"] == [W, H] and len(c["distortions"]) == 5 and
              c["rotation"] == list(rt[:3]) and e <= TOL,
              "anipose cam_%d %s: tomllib reads it; aniposelib's projection = dltcal "
              "project (%.2g px)" % (i, l, e))


def test_refusals(tmp, models):
    cahvor = os.path.join(tmp, "cahvor.cameramodel")
    with open(cahvor, "w") as f:
        f.write("{'lensmodel': 'LENSMODEL_CAHVOR', 'intrinsics': [1000, 1000, 640, 480, "
                "0, 0, 0, 0, 0], 'extrinsics': [0, 0, 0, 0, 0, 0], 'imagersize': [%d, %d]}\n"
                % (W, H))
    cases = [("kalibr", "LENSMODEL_OPENCV5", "kalibr (pinhole-radtan)"),
             ("kalibr", "LENSMODEL_OPENCV8", "kalibr (pinhole-radtan)"),
             ("anipose", "LENSMODEL_OPENCV8", "anipose")]
    for fmt, lens, name in cases:
        out = os.path.join(tmp, "refused")
        r = run("export", "--format", fmt, models[lens][0], "-o", out)
        check(r.returncode == 2 and name in r.stderr and lens in r.stderr and
              not os.path.exists(out), "%s refuses %s by name, nothing written: %s"
              % (fmt, lens, r.stderr.strip()))
    for fmt in ("opencv", "opencv-xml", "ros", "colmap", "kalibr", "anipose"):
        out = os.path.join(tmp, "refused.txt")
        r = run("export", "--format", fmt, cahvor, "-o", out)
        check(r.returncode == 2 and "LENSMODEL_CAHVOR" in r.stderr and
              not os.path.exists(out), "%s refuses LENSMODEL_CAHVOR by name" % fmt)
    two = [models["LENSMODEL_OPENCV4"][0]] * 2
    for fmt in ("opencv", "ros"):
        r = run("export", "--format", fmt, *two)
        check(r.returncode == 2 and "one camera" in r.stderr and r.stdout == "",
              "%s holds one camera: %s" % (fmt, r.stderr.strip()))
    r = run("export", "--format", "colmap", two[0])
    check(r.returncode == 2 and "-o" in r.stderr, "colmap without -o: " + r.stderr.strip())
    r = run("export", "--format", "bogus", two[0])
    check(r.returncode == 2 and "bogus" in r.stderr, "an unknown format named")


def imported(outdir, name):
    import mrcal
    m = mrcal.cameramodel(os.path.join(outdir, name + ".cameramodel"))
    return m.intrinsics(), m.extrinsics_rt_fromref(), tuple(m.imagersize())


def roundtrip(tmp, models, fmt, lenses, poses):
    """export -> import: intrinsics, lens model and image size bit for bit;
    poses: 'exact', 'close' (through a quaternion) or 'none' (not held)."""
    d = os.path.join(tmp, "rt_" + fmt)
    os.mkdir(d)
    single = fmt in ("opencv", "opencv-xml", "ros")
    groups = [[l] for l in lenses] if single else [lenses]
    for g in groups:
        out = os.path.join(d, ("cameras.txt" if fmt == "colmap" else g[0] + ".file"))
        r1 = run("export", "--format", fmt, "-o", out, *[models[l][0] for l in g])
        r2 = run("import", "--format", fmt, out, "--outdir", d)
        if r1.returncode or r2.returncode:
            check(False, "%s round trip of %s: %s%s" % (fmt, g, r1.stderr, r2.stderr))
            continue
        for i, l in enumerate(g):
            name = "cam%d" % i if fmt == "kalibr" else l
            (lm, intr), rt, size = imported(d, name)
            want = models[l]
            exact = lm == l and np.array_equal(intr, want[1]) and size == (W, H)
            if poses == "exact":
                pose_ok = np.array_equal(rt, want[2])
            elif poses == "close":
                pose_ok = np.max(np.abs(rt - want[2])) <= 1e-12
            else:
                pose_ok = not np.any(rt) if fmt != "kalibr" or i == 0 else True
            check(exact and pose_ok, "%s round trip %s: lens model, intrinsics and "
                  "image size exact; pose %s" % (fmt, l, poses))


def test_hostile(tmp, models):
    src = {"opencv": os.path.join(tmp, "cv_LENSMODEL_OPENCV5.yml"),
           "opencv-xml": os.path.join(tmp, "cv_LENSMODEL_OPENCV5.xml"),
           "ros": os.path.join(tmp, "ros_LENSMODEL_OPENCV5.yaml"),
           "kalibr": os.path.join(tmp, "camchain.yaml"),
           "anipose": os.path.join(tmp, "calibration.toml"),
           "colmap": os.path.join(tmp, "colmap", "cameras.txt")}
    for fmt, path in src.items():
        data = open(path, "rb").read()
        for what, bad in (("truncated", data[:len(data) * 2 // 3]), ("empty", b""),
                          ("a NUL byte", data[:40] + b"\0" + data[40:])):
            d = os.path.join(tmp, "hostile_%s_%d" % (fmt, len(bad)))
            os.mkdir(d)
            f = os.path.join(d, "cameras.txt" if fmt == "colmap" else "input")
            open(f, "wb").write(bad)
            r = run("import", "--format", fmt, f, "--outdir", d)
            check(r.returncode == 2 and f in r.stderr and os.listdir(d) == [os.path.basename(f)],
                  "%s import of %s input: named, nothing written: %s" % (fmt, what,
                                                                       r.stderr.strip()))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        models = {}
        for lens in LENSES:
            path = os.path.join(tmp, lens + ".cameramodel")
            k, rt = write_model(path, lens, random_rt())
            X = points(rt)
            models[lens] = (path, k, rt, X, project_dltcal(path, X, tmp))
        test_opencv(tmp, models)
        test_ros(tmp, models)
        test_colmap(tmp, models)
        test_kalibr(tmp, models)
        test_anipose(tmp, models)
        test_refusals(tmp, models)
        every = list(LENSES)
        roundtrip(tmp, models, "opencv", every, "none")
        roundtrip(tmp, models, "opencv-xml", every, "none")
        roundtrip(tmp, models, "ros", every, "none")
        roundtrip(tmp, models, "colmap", every, "close")
        roundtrip(tmp, models, "kalibr", ["LENSMODEL_OPENCV4", "LENSMODEL_PINHOLE"], "none")
        roundtrip(tmp, models, "anipose", every[:3], "exact")
        test_hostile(tmp, models)
    sys.exit(1 if failed else 0)


main()
