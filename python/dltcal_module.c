/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/*
 * dltcal_module.c: the extension module dltcal._dltcal, numpy's C API over
 * libdltcal: its tables (statuses, lens models, parameters, the records'
 * dtypes), cameras checked and packed, the pinhole DLT (estimate,
 * decompose, compose, calibrate), projection and rotations. The lens
 * calibrations and triangulation are in views.c, the rig in rig.c, what
 * they share in binding.c.
 *
 * Every function converts and checks its own arguments by binding.c's
 * rule and prototypes, runs the library with the GIL released, and
 * returns arrays (the records' own layout: no packing) with each slice's
 * status; dltcal/_errors.py raises the exceptions, the other files of
 * dltcal/ make the objects.
 */
#define DLTCAL_PY_MAIN
#include "binding.h"

#include <math.h>
#include <string.h>

#include "dltcal.h"
#include "dltcal_workflow.h"

#define DATA(a) PyArray_DATA((PyArrayObject *)(a))

/* ---------------------------------------------------------------------------
 * Tables: the status codes and lens models from the header's own lists. */

#define STATUS_TUPLE_(name, value, word, message)                              \
    t = Py_BuildValue("(isss)", value, #name, word, dltcal_strerror(value));   \
    if (t == NULL || PyList_Append(list, t) < 0) goto fail;                    \
    Py_DECREF(t);

static PyObject *py_statuses(PyObject *self, PyObject *args)
{
    (void)self; (void)args;
    PyObject *list = PyList_New(0), *t = NULL;
    if (list == NULL)
        return NULL;
    DLTCAL_STATUS_LIST(STATUS_TUPLE_)
    return list;
fail:
    Py_XDECREF(t);
    Py_DECREF(list);
    return NULL;
}

#define LENS_TUPLE_(name, value, mrcal_name, nparams)                          \
    t = Py_BuildValue("(isi)", value, mrcal_name, nparams);                    \
    if (t == NULL || PyList_Append(list, t) < 0) goto fail;                    \
    Py_DECREF(t);

static PyObject *py_lensmodels(PyObject *self, PyObject *args)
{
    (void)self; (void)args;
    PyObject *list = PyList_New(0), *t = NULL;
    if (list == NULL)
        return NULL;
    DLTCAL_LENSMODEL_LIST(LENS_TUPLE_)
    return list;
fail:
    Py_XDECREF(t);
    Py_DECREF(list);
    return NULL;
}

static PyObject *py_param_names(PyObject *self, PyObject *args)
{
    (void)self; (void)args;
    PyObject *list = PyList_New(DLTCAL_NPARAMS);
    for (int i = 0; list && i < DLTCAL_NPARAMS; i++)
        PyList_SET_ITEM(list, i, PyUnicode_FromString(dltcal_param_name(i)));
    return list;
}

/* ---------------------------------------------------------------------------
 * Cameras: what a camera is, checked where it enters. */

/* 0 if lens (and pose, if not NULL) describe a camera: a known lens model,
 * finite numbers, fx and fy > 0, R a rotation to 1e-9 (|R R^T - I|, det R
 * > 0). Else the status, with what is wrong in why[cap]. */
static int camera_check(const dltcal_lens *lens, const dltcal_pose *pose, char *why,
                        size_t cap)
{
    const int np = dltcal_lensmodel_nparams(lens->lensmodel);
    if (np < 0) {
        snprintf(why, cap, "lens model %d is not one dltcal has", (int)lens->lensmodel);
        return DLTCAL_EUNSUPPORTED;
    }
    for (int i = 0; i < DLTCAL_NPARAMS; i++)
        if ((i < np || i == DLTCAL_PARAM_SKEW) && !isfinite(lens->p[i])) {
            snprintf(why, cap, "%s is %g", dltcal_param_name(i), lens->p[i]);
            return DLTCAL_ENONFINITE;
        }
    if (!(lens->p[DLTCAL_PARAM_FX] > 0) || !(lens->p[DLTCAL_PARAM_FY] > 0)) {
        snprintf(why, cap, "fx and fy must be > 0, got fx %g, fy %g",
                 lens->p[DLTCAL_PARAM_FX], lens->p[DLTCAL_PARAM_FY]);
        return DLTCAL_EINVAL;
    }
    if (pose == NULL)
        return DLTCAL_OK;
    double e = 0;
    for (int i = 0; i < 3; i++) {
        if (!isfinite(pose->t[i]) || !isfinite(pose->R[i][0]) || !isfinite(pose->R[i][1]) ||
            !isfinite(pose->R[i][2])) {
            snprintf(why, cap, "a NaN or infinity in %s", isfinite(pose->t[i]) ? "R" : "t");
            return DLTCAL_ENONFINITE;
        }
        for (int j = 0; j < 3; j++) {
            const double d = pose->R[i][0] * pose->R[j][0] + pose->R[i][1] * pose->R[j][1] +
                             pose->R[i][2] * pose->R[j][2] - (i == j);
            e += d * d;
        }
    }
    const double (*R)[3] = pose->R;
    const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                       R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                       R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
    if (!(e <= 1e-18) || !(det > 0)) {
        snprintf(why, cap, "R is not a rotation: |R R^T - I| = %.3g, det R = %.6g (R must "
                 "be orthonormal to 1e-9 with det +1%s)", sqrt(e), det,
                 det < 0 ? ": this one is a reflection" : "");
        return DLTCAL_EINVAL;
    }
    return DLTCAL_OK;
}

/* A camera's arrays as Camera keeps them, read-only: intrinsics (np,), R
 * (3,3), t (3,), and its dltcal_rig_camera as bytes. */
static PyObject *camera_parts(const dltcal_lens *lens, const dltcal_pose *pose)
{
    const int np = dltcal_lensmodel_nparams(lens->lensmodel);
    npy_intp dn[] = { np }, d33[] = { 3, 3 }, d3[] = { 3 };
    PyObject *in = PyArray_SimpleNew(1, dn, NPY_DOUBLE), *R = PyArray_SimpleNew(2, d33, NPY_DOUBLE);
    PyObject *t = PyArray_SimpleNew(1, d3, NPY_DOUBLE);
    dltcal_rig_camera c;
    memset(&c, 0, sizeof c);
    c.has_lens = 1; /* field by field: the padding stays zero, the bytes a function of the camera */
    c.lens.lensmodel = lens->lensmodel;
    memcpy(c.lens.p, lens->p, sizeof c.lens.p);
    memcpy(c.pose.R, pose->R, sizeof c.pose.R);
    memcpy(c.pose.t, pose->t, sizeof c.pose.t);
    PyObject *packed = PyBytes_FromStringAndSize((const char *)&c, sizeof c);
    if (!in || !R || !t || !packed) {
        Py_XDECREF(in); Py_XDECREF(R); Py_XDECREF(t); Py_XDECREF(packed);
        return NULL;
    }
    memcpy(DATA(in), lens->p, (size_t)np * sizeof(double));
    memcpy(DATA(R), pose->R, sizeof pose->R);
    memcpy(DATA(t), pose->t, sizeof pose->t);
    return Py_BuildValue("(NNNdN)", dltcal__py_frozen(in), dltcal__py_frozen(R),
                         dltcal__py_frozen(t), lens->p[DLTCAL_PARAM_SKEW], packed);
}

static const dltcal__py_arg camera_args[] = {
    { "intrinsics", 1, { DLTCAL_PY_ANY }, 0 },
    { "R", 2, { 3, 3 }, 0 },
    { "t", 1, { 3 }, 0 },
};

/* camera(lensmodel, intrinsics, skew, R, t) -> (intrinsics, R, t, skew,
 * packed) of camera_parts, or (None, status, what is wrong). */
static PyObject *py_camera(PyObject *self, PyObject *args)
{
    (void)self;
    int model;
    double skew;
    PyObject *o[3];
    if (!PyArg_ParseTuple(args, "iOdOO", &model, &o[0], &skew, &o[1], &o[2]))
        return NULL;
    const int np = dltcal_lensmodel_nparams((dltcal_lensmodel)model);
    if (np < 0)
        return Py_BuildValue("(Ois)", Py_None, DLTCAL_EUNSUPPORTED, "unknown lens model");
    dltcal__py_arg a[3] = { camera_args[0], camera_args[1], camera_args[2] };
    a[0].dim[0] = np;
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, 3, a, o) < 0)
        return NULL;
    dltcal_lens lens;
    dltcal_pose pose;
    memset(&lens, 0, sizeof lens);
    lens.lensmodel = (dltcal_lensmodel)model;
    memcpy(lens.p, DATA(b.a[0]), (size_t)np * sizeof(double));
    lens.p[DLTCAL_PARAM_SKEW] = skew;
    memcpy(pose.R, DATA(b.a[1]), sizeof pose.R);
    memcpy(pose.t, DATA(b.a[2]), sizeof pose.t);
    dltcal__py_bcast_free(&b);
    char why[256];
    const int st = camera_check(&lens, &pose, why, sizeof why);
    if (st != DLTCAL_OK)
        return Py_BuildValue("(Ois)", Py_None, st, why);
    return camera_parts(&lens, &pose);
}

/* The camera of a packed dltcal_rig_camera (bytes), checked. */
static int packed_camera(PyObject *o, dltcal_rig_camera *c)
{
    if (!PyBytes_Check(o) || PyBytes_GET_SIZE(o) != (Py_ssize_t)sizeof *c) {
        PyErr_SetString(PyExc_TypeError, "a packed camera: expected the bytes of a "
                        "dltcal.Camera");
        return -1;
    }
    memcpy(c, PyBytes_AS_STRING(o), sizeof *c);
    return 0;
}

/* projection(P (3, 4), name) -> the packed dltcal_rig_camera of P (the
 * library checks it where it is used). */
static PyObject *py_projection(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *o;
    const char *name;
    if (!PyArg_ParseTuple(args, "Os", &o, &name))
        return NULL;
    const dltcal__py_arg a = { name, 2, { 3, 4 }, 0 };
    PyArrayObject *P = dltcal__py_floats(o, &a);
    if (P == NULL)
        return NULL;
    dltcal_rig_camera c;
    memset(&c, 0, sizeof c);
    memcpy(c.P.m, PyArray_DATA(P), sizeof c.P.m);
    Py_DECREF(P);
    return PyBytes_FromStringAndSize((const char *)&c, sizeof c);
}

/* ---------------------------------------------------------------------------
 * The pinhole DLT */

/* Inputs at most this many doubles may be kept for a report read later. */
#define LAZY_MAX 16384

static const dltcal__py_arg pairs_args[] = {
    { "points", 2, { DLTCAL_PY_N, 3 }, DLTCAL_PY_LEAD },
    { "pixels", 2, { DLTCAL_PY_N, 2 }, DLTCAL_PY_LEAD },
};

/* The report mode: 1 always; 2 only for inputs too large to keep, the
 * inputs kept (as the module's own copies) otherwise. */
static int keep_inputs(int mode, PyObject *const *o, int n)
{
    if (mode != 2)
        return 0;
    npy_intp size = 0;
    for (int k = 0; k < n; k++) {
        if (!PyArray_Check(o[k]))
            return 0;
        size += PyArray_SIZE((PyArrayObject *)o[k]);
    }
    return size <= LAZY_MAX;
}

static PyObject *kept(dltcal__py_bcast *b, int keep)
{
    if (!keep)
        return NULL;
    return Py_BuildValue("(OO)", b->a[0], b->a[1]);
}

/* estimate(points (..., N, 3), pixels (..., N, 2), report mode) -> (P
 * (..., 3, 4), report records or None, status, first failed, kept inputs
 * or None) */
static PyObject *py_estimate(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *o[2];
    int mode;
    if (!PyArg_ParseTuple(args, "OOi", &o[0], &o[1], &mode))
        return NULL;
    const int keep = keep_inputs(mode, o, 2);
    dltcal__py_arg a[2] = { pairs_args[0], pairs_args[1] };
    a[0].flags |= keep ? DLTCAL_PY_COPY : 0;
    a[1].flags |= keep ? DLTCAL_PY_COPY : 0;
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, 2, a, o) < 0)
        return NULL;
    static const npy_intp t34[] = { 3, 4 };
    PyObject *out[3] = { dltcal__py_new(&b, 2, t34, -1),
                         keep ? NULL : dltcal__py_new(&b, 0, NULL, DLTCAL_PY_REC_REPORT),
                         kept(&b, keep) };
    PyObject *st = dltcal__py_new(&b, 0, NULL, -2);
    npy_intp bad = -1;
    if (!out[0] || (!keep && !out[1]) || (keep && !out[2]) || !st) {
        Py_XDECREF(out[0]); Py_XDECREF(out[1]); Py_XDECREF(out[2]); Py_XDECREF(st);
        dltcal__py_bcast_free(&b);
        return NULL;
    }
    const size_t n = (size_t)b.named[0];
    dltcal_projection *P = DATA(out[0]);
    dltcal_report *r = out[1] ? DATA(out[1]) : NULL;
    int *s = DATA(st);
    Py_BEGIN_ALLOW_THREADS
    for (npy_intp i = 0; i < b.count; i++) {
        s[i] = dltcal_estimate(n, (const dltcal_point3 *)dltcal__py_at(&b, 0, i),
                               (const dltcal_point2 *)dltcal__py_at(&b, 1, i), P + i,
                               r ? r + i : NULL);
        if (s[i] != DLTCAL_OK && bad < 0)
            bad = i;
    }
    Py_END_ALLOW_THREADS
    dltcal__py_bcast_free(&b);
    dltcal__py_frozen(out[1]);
    return dltcal__py_result(3, out, st, bad);
}

/* calibrate(points (N, 3), pixels (N, 2), free_skew, no_refine,
 * max_iterations, report mode) -> (camera parts (see py_camera) or None,
 * report record or None, status, first failed, kept inputs or None) */
static PyObject *py_calibrate(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *o[2];
    dltcal_options opt;
    int mode;
    memset(&opt, 0, sizeof opt);
    if (!PyArg_ParseTuple(args, "OOiiii", &o[0], &o[1], &opt.free_skew, &opt.no_refine,
                          &opt.max_iterations, &mode))
        return NULL;
    const int keep = keep_inputs(mode, o, 2);
    dltcal__py_arg a[2] = { pairs_args[0], pairs_args[1] };
    for (int k = 0; k < 2; k++)
        a[k].flags = keep ? DLTCAL_PY_COPY : 0;
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, 2, a, o) < 0)
        return NULL;
    PyObject *out[3] = { NULL, keep ? NULL : dltcal__py_new(NULL, 0, NULL, DLTCAL_PY_REC_REPORT),
                         kept(&b, keep) };
    if ((!keep && !out[1]) || (keep && !out[2])) {
        Py_XDECREF(out[1]); Py_XDECREF(out[2]);
        dltcal__py_bcast_free(&b);
        return NULL;
    }
    dltcal_camera cam;
    dltcal_report *r = out[1] ? DATA(out[1]) : NULL;
    int s;
    Py_BEGIN_ALLOW_THREADS
    s = dltcal_calibrate((size_t)b.named[0], (const dltcal_point3 *)DATA(b.a[0]),
                         (const dltcal_point2 *)DATA(b.a[1]), &opt, &cam, r);
    Py_END_ALLOW_THREADS
    dltcal__py_bcast_free(&b);
    if (s == DLTCAL_OK) {
        dltcal_lens lens;
        dltcal_pose pose;
        dltcal_lens_from_camera(&cam, &lens, &pose);
        out[0] = camera_parts(&lens, &pose);
        if (out[0] == NULL) {
            Py_XDECREF(out[1]); Py_XDECREF(out[2]);
            return NULL;
        }
    }
    dltcal__py_frozen(out[1]);
    return dltcal__py_result(3, out, PyLong_FromLong(s), s == DLTCAL_OK ? -1 : 0);
}

/* decompose(P (..., 3, 4)) -> (camera records, twin records, status, first
 * failed) */
static PyObject *py_decompose(PyObject *self, PyObject *args)
{
    (void)self;
    static const dltcal__py_arg a[] = { { "P", 2, { 3, 4 }, DLTCAL_PY_LEAD } };
    PyObject *o[1];
    if (!PyArg_ParseTuple(args, "O", &o[0]))
        return NULL;
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, 1, a, o) < 0)
        return NULL;
    PyObject *out[2] = { dltcal__py_new(&b, 0, NULL, DLTCAL_PY_REC_CAMERA),
                         dltcal__py_new(&b, 0, NULL, DLTCAL_PY_REC_CAMERA) };
    PyObject *st = dltcal__py_new(&b, 0, NULL, -2);
    npy_intp bad = -1;
    if (!out[0] || !out[1] || !st) {
        Py_XDECREF(out[0]); Py_XDECREF(out[1]); Py_XDECREF(st);
        dltcal__py_bcast_free(&b);
        return NULL;
    }
    dltcal_camera *c = DATA(out[0]), *tw = DATA(out[1]);
    int *s = DATA(st);
    Py_BEGIN_ALLOW_THREADS
    for (npy_intp i = 0; i < b.count; i++) {
        s[i] = dltcal_decompose((const dltcal_projection *)dltcal__py_at(&b, 0, i), c + i, tw + i);
        if (s[i] != DLTCAL_OK && bad < 0)
            bad = i;
    }
    Py_END_ALLOW_THREADS
    dltcal__py_bcast_free(&b);
    return dltcal__py_result(2, out, st, bad);
}

/* compose(K (..., 3, 3), R (..., 3, 3), t (..., 3)) -> (P (..., 3, 4),
 * status, first failed): DLTCAL_EINVAL for a K not [[fx, s, cx], [0, fy,
 * cy], [0, 0, 1]]. */
static PyObject *py_compose(PyObject *self, PyObject *args)
{
    (void)self;
    static const dltcal__py_arg a[] = { { "K", 2, { 3, 3 }, DLTCAL_PY_LEAD },
                                        { "R", 2, { 3, 3 }, DLTCAL_PY_LEAD },
                                        { "t", 1, { 3 }, DLTCAL_PY_LEAD } };
    PyObject *o[3];
    if (!PyArg_ParseTuple(args, "OOO", &o[0], &o[1], &o[2]))
        return NULL;
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, 3, a, o) < 0)
        return NULL;
    static const npy_intp t34[] = { 3, 4 };
    PyObject *out[1] = { dltcal__py_new(&b, 2, t34, -1) };
    PyObject *st = dltcal__py_new(&b, 0, NULL, -2);
    npy_intp bad = -1;
    if (!out[0] || !st) {
        Py_XDECREF(out[0]); Py_XDECREF(st);
        dltcal__py_bcast_free(&b);
        return NULL;
    }
    dltcal_projection *P = DATA(out[0]);
    int *s = DATA(st);
    Py_BEGIN_ALLOW_THREADS
    for (npy_intp i = 0; i < b.count; i++) {
        const double (*K)[3] = (const double (*)[3])dltcal__py_at(&b, 0, i);
        dltcal_camera c = { K[0][0], K[1][1], K[0][1], K[0][2], K[1][2], { { 0 } }, { 0 } };
        memcpy(c.R, dltcal__py_at(&b, 1, i), sizeof c.R);
        memcpy(c.t, dltcal__py_at(&b, 2, i), sizeof c.t);
        s[i] = K[1][0] == 0 && K[2][0] == 0 && K[2][1] == 0 && K[2][2] == 1 ? DLTCAL_OK
                                                                            : DLTCAL_EINVAL;
        if (s[i] == DLTCAL_OK)
            dltcal_compose(&c, P + i);
        else if (bad < 0)
            bad = i;
    }
    Py_END_ALLOW_THREADS
    dltcal__py_bcast_free(&b);
    return dltcal__py_result(1, out, st, bad);
}

/* ---------------------------------------------------------------------------
 * Projection */

/* project(camera, points (..., 3)) -> (pixels (..., 2), status, -1 or 0).
 * camera: a packed dltcal_rig_camera (bytes): world points through its
 * pose and lens (a pinhole camera as dltcal_project_world does it); or
 * (lensmodel, intrinsics (np,)): camera-frame points through the lens. */
static PyObject *py_project(PyObject *self, PyObject *args)
{
    (void)self;
    static const dltcal__py_arg a[] = { { "points", 1, { 3 }, DLTCAL_PY_LEAD },
                                        { "intrinsics", 1, { DLTCAL_PY_ANY }, 0 } };
    PyObject *co, *o[2];
    if (!PyArg_ParseTuple(args, "OO", &co, &o[0]))
        return NULL;
    dltcal_rig_camera c;
    memset(&c, 0, sizeof c);
    char why[256] = "";
    int st = DLTCAL_OK, model;
    if (PyTuple_Check(co)) {
        if (!PyArg_ParseTuple(co, "iO", &model, &o[1]))
            return NULL;
        const int np = dltcal_lensmodel_nparams((dltcal_lensmodel)model);
        dltcal__py_arg ai = a[1];
        ai.dim[0] = np > 0 ? np : 0;
        PyArrayObject *p = np < 0 ? NULL : dltcal__py_floats(o[1], &ai);
        if (np >= 0 && p == NULL)
            return NULL;
        c.lens.lensmodel = (dltcal_lensmodel)model;
        if (p != NULL)
            memcpy(c.lens.p, PyArray_DATA(p), (size_t)np * sizeof(double));
        Py_XDECREF(p);
        st = camera_check(&c.lens, NULL, why, sizeof why);
    } else if (packed_camera(co, &c) < 0) {
        return NULL;
    }
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, 1, a, o) < 0)
        return NULL;
    static const npy_intp t2[] = { 2 };
    PyObject *q = dltcal__py_new(&b, 1, t2, -1);
    if (q == NULL) {
        dltcal__py_bcast_free(&b);
        return NULL;
    }
    const dltcal_point3 *X = (const dltcal_point3 *)DATA(b.a[0]);
    dltcal_point2 *u = DATA(q);
    const size_t m = (size_t)b.count;
    const int camframe = PyTuple_Check(co);
    if (st == DLTCAL_OK) {
        Py_BEGIN_ALLOW_THREADS
        dltcal_camera cam;
        if (camframe)
            st = dltcal_project_camframe(c.lens.lensmodel, c.lens.p, m, X, u, NULL, NULL);
        else if (c.lens.lensmodel != DLTCAL_LENS_PINHOLE)
            st = dltcal_project_world_lens(&c.lens, &c.pose, m, X, u);
        else if ((st = dltcal_camera_from_lens(&c.lens, &c.pose, &cam)) == DLTCAL_OK)
            dltcal_project_world(&cam, m, X, u);
        Py_END_ALLOW_THREADS
    }
    dltcal__py_bcast_free(&b);
    PyObject *out[2] = { q, st == DLTCAL_OK ? NULL : PyUnicode_FromString(why) };
    return dltcal__py_result(2, out, PyLong_FromLong(st), st == DLTCAL_OK ? -1 : 0);
}

/* ---------------------------------------------------------------------------
 * Rotations */

/* rodrigues(r (..., 3)) -> R (..., 3, 3); inverse 1: R (..., 3, 3) -> r. */
static PyObject *py_rodrigues(PyObject *self, PyObject *args)
{
    (void)self;
    static const dltcal__py_arg ar[] = { { "r", 1, { 3 }, DLTCAL_PY_LEAD } };
    static const dltcal__py_arg aR[] = { { "R", 2, { 3, 3 }, DLTCAL_PY_LEAD } };
    PyObject *o[1];
    int inverse;
    if (!PyArg_ParseTuple(args, "Op", &o[0], &inverse))
        return NULL;
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, 1, inverse ? aR : ar, o) < 0)
        return NULL;
    static const npy_intp t33[] = { 3, 3 }, t3[] = { 3 };
    PyObject *out = inverse ? dltcal__py_new(&b, 1, t3, -1) : dltcal__py_new(&b, 2, t33, -1);
    if (out) {
        double *y = DATA(out);
        Py_BEGIN_ALLOW_THREADS
        for (npy_intp i = 0; i < b.count; i++) {
            double *x = (double *)dltcal__py_at(&b, 0, i);
            if (inverse)
                dltcal_matrix_to_rodrigues((double (*)[3])x, y + 3 * i);
            else
                dltcal_rodrigues_to_matrix(x, (double (*)[3])(y + 9 * i));
        }
        Py_END_ALLOW_THREADS
    }
    dltcal__py_bcast_free(&b);
    return out;
}

/* floats(obj, name, tail, leading) -> the array by the module's rule: what
 * the pure-Python part converts with. tail: a tuple of sizes (-1: any). */
static PyObject *py_floats(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *obj, *tail;
    const char *name;
    int lead;
    if (!PyArg_ParseTuple(args, "OsO!p", &obj, &name, &PyTuple_Type, &tail, &lead))
        return NULL;
    dltcal__py_arg a = { name, (int)PyTuple_GET_SIZE(tail), { 0, 0, 0 }, lead ? DLTCAL_PY_LEAD : 0 };
    if (a.ndim > 3) {
        PyErr_SetString(PyExc_ValueError, "floats: at most 3 trailing dimensions");
        return NULL;
    }
    for (int i = 0; i < a.ndim; i++) {
        const long d = PyLong_AsLong(PyTuple_GET_ITEM(tail, i));
        if (d == -1 && PyErr_Occurred())
            return NULL;
        a.dim[i] = d < 0 ? DLTCAL_PY_ANY : d;
    }
    return (PyObject *)dltcal__py_floats(obj, &a);
}

static PyMethodDef methods[] = {
    { "statuses", py_statuses, METH_NOARGS, "[(code, enum name, word, message)]" },
    { "lensmodels", py_lensmodels, METH_NOARGS, "[(value, mrcal name, nparams)]" },
    { "param_names", py_param_names, METH_NOARGS, "the 13 parameter names" },
    { "camera", py_camera, METH_VARARGS, "a camera checked and packed" },
    { "projection", py_projection, METH_VARARGS, "a P packed as a rig camera" },
    { "estimate", py_estimate, METH_VARARGS, "see dltcal.estimate" },
    { "calibrate", py_calibrate, METH_VARARGS, "see dltcal.calibrate" },
    { "decompose", py_decompose, METH_VARARGS, "see dltcal.decompose" },
    { "compose", py_compose, METH_VARARGS, "see dltcal.compose" },
    { "project", py_project, METH_VARARGS, "see dltcal.project" },
    { "rodrigues", py_rodrigues, METH_VARARGS, "r <-> R" },
    { "floats", py_floats, METH_VARARGS, "an argument as float64 by the module's rule" },
    { NULL, NULL, 0, NULL }
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "dltcal._dltcal",
    "The C part of the dltcal module: use dltcal, not this.", -1, methods,
    NULL, NULL, NULL, NULL
};

PyMODINIT_FUNC PyInit__dltcal(void)
{
    import_array();
    PyObject *m = PyModule_Create(&module);
    if (m == NULL)
        return NULL;
    if (dltcal__py_records_init(m) < 0 ||
        PyModule_AddFunctions(m, dltcal__py_views_methods) < 0 ||
        PyModule_AddFunctions(m, dltcal__py_rig_methods) < 0 ||
        PyModule_AddIntConstant(m, "MAX_CAMERAS", DLTCAL_RIG_MAX_CAMERAS) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
