/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/*
 * views.c: dltcal._dltcal's calibration from several views
 * (dltcal_calibrate_lens, dltcal_calibrate_planar) and triangulation
 * (dltcal_triangulate_batch), on the records of records.h.
 */
#include "binding.h"

#include <stdlib.h>
#include <string.h>

#include "dltcal.h"

#define DATA(a) PyArray_DATA((PyArrayObject *)(a))

/* ---------------------------------------------------------------------------
 * Several views */

/* The views' arrays, owned here while the C views point into them. */
typedef struct {
    Py_ssize_t n;
    PyArrayObject **arrays; /* 3 per view: points, pixels, weights (or NULL) */
    PyObject **outliers;    /* a bool array per view */
} views_;

static void views_free(views_ *w)
{
    for (Py_ssize_t i = 0; w->arrays && i < 3 * w->n; i++)
        Py_XDECREF(w->arrays[i]);
    for (Py_ssize_t i = 0; w->outliers && i < w->n; i++)
        Py_XDECREF(w->outliers[i]);
    free(w->arrays);
    free(w->outliers);
}

/* The pending exception, its message prefixed by "views[i] ", of its own
 * class; or kept as it was when that class cannot be made from a message
 * (numpy's MemoryError for an array too large wants its shape). */
static void view_named(Py_ssize_t i)
{
    PyObject *type, *value, *tb, *t2, *v2, *tb2;
    PyErr_Fetch(&type, &value, &tb);
    PyErr_NormalizeException(&type, &value, &tb);
    PyErr_Format(type, "views[%zd] %S", i, value);
    PyErr_Fetch(&t2, &v2, &tb2);
    PyErr_NormalizeException(&t2, &v2, &tb2);
    if (t2 == type) {
        Py_XDECREF(type); Py_XDECREF(value); Py_XDECREF(tb);
        PyErr_Restore(t2, v2, tb2);
    } else {
        Py_XDECREF(t2); Py_XDECREF(v2); Py_XDECREF(tb2);
        PyErr_Restore(type, value, tb);
    }
}

/* View i from its (points (N,3), pixels (N,2), weights (N,) or None). */
static int view_fill(views_ *w, Py_ssize_t i, PyObject *item, dltcal_lens_view *v)
{
    static const dltcal__py_arg a[] = { { "points", 2, { DLTCAL_PY_N, 3 }, 0 },
                                        { "pixels", 2, { DLTCAL_PY_N, 2 }, 0 },
                                        { "weights", 1, { DLTCAL_PY_N }, 0 } };
    PyObject *o[3];
    if (!PyTuple_Check(item) || !PyArg_ParseTuple(item, "OOO", &o[0], &o[1], &o[2])) {
        PyErr_Format(PyExc_TypeError, "views[%zd]: expected (points, pixels, weights or "
                     "None)", i);
        return -1;
    }
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, o[2] == Py_None ? 2 : 3, a, o) < 0) {
        view_named(i);
        return -1;
    }
    npy_intp n = b.named[0];
    for (int k = 0; k < b.n; k++) {
        w->arrays[3 * i + k] = b.a[k];
        b.a[k] = NULL;
    }
    if (!(w->outliers[i] = PyArray_ZEROS(1, &n, NPY_BOOL, 0)))
        return -1;
    PyArrayObject **arr = w->arrays + 3 * i;
    v->n = (size_t)n;
    v->world = (const dltcal_point3 *)PyArray_DATA(arr[0]);
    v->image = (const dltcal_point2 *)PyArray_DATA(arr[1]);
    v->weight = arr[2] ? (const double *)PyArray_DATA(arr[2]) : NULL;
    v->outlier = (unsigned char *)DATA(w->outliers[i]);
    return 0;
}

/* The options record, its pointers the module's: start or NULL. */
static int lens_options(PyObject *o, dltcal_lens_options *opt)
{
    if (dltcal__py_record_copy(o, DLTCAL_PY_REC_LENS_OPTIONS, "options", opt) < 0)
        return -1;
    opt->start = NULL;
    opt->progress = NULL;
    opt->progress_ctx = NULL;
    return 0;
}

/* calibrate_views(planar, views [(points, pixels, weights|None)], start
 * (13,) or None, options (a lens_options record)) -> (status, lens record,
 * report record, view records, [outliers per view]) */
static PyObject *py_calibrate_views(PyObject *self, PyObject *args)
{
    (void)self;
    static const dltcal__py_arg sa = { "start", 1, { DLTCAL_NPARAMS }, 0 };
    int planar, st;
    PyObject *list, *starto, *opto;
    dltcal_lens_options opt;
    dltcal_lens start;
    views_ w = { 0, NULL, NULL };
    if (!PyArg_ParseTuple(args, "pO!OO", &planar, &PyList_Type, &list, &starto, &opto) ||
        lens_options(opto, &opt) < 0)
        return NULL;
    if (starto != Py_None) {
        PyArrayObject *s = dltcal__py_floats(starto, &sa);
        if (s == NULL)
            return NULL;
        memcpy(start.p, PyArray_DATA(s), sizeof start.p);
        Py_DECREF(s);
        start.lensmodel = opt.lensmodel;
        opt.start = &start;
    }
    w.n = PyList_GET_SIZE(list);
    npy_intp nv = w.n;
    PyObject *vrec = dltcal__py_new(NULL, 1, &nv, DLTCAL_PY_REC_LENS_VIEW);
    PyObject *lens = dltcal__py_new(NULL, 0, NULL, DLTCAL_PY_REC_LENS);
    PyObject *rep = dltcal__py_new(NULL, 0, NULL, DLTCAL_PY_REC_LENS_REPORT);
    PyObject *outl = PyList_New(w.n);
    w.arrays = calloc((size_t)(3 * w.n + 1), sizeof *w.arrays);
    w.outliers = calloc((size_t)(w.n + 1), sizeof *w.outliers);
    if (!vrec || !lens || !rep || !outl || !w.arrays || !w.outliers) {
        if (!PyErr_Occurred())
            PyErr_NoMemory();
        goto fail;
    }
    dltcal_lens_view *v = DATA(vrec);
    for (Py_ssize_t i = 0; i < w.n; i++)
        if (view_fill(&w, i, PyList_GET_ITEM(list, i), v + i) < 0)
            goto fail;
    Py_BEGIN_ALLOW_THREADS
    st = (planar ? dltcal_calibrate_planar : dltcal_calibrate_lens)(
        (size_t)w.n, v, &opt, (dltcal_lens *)DATA(lens), (dltcal_lens_report *)DATA(rep));
    Py_END_ALLOW_THREADS
    for (Py_ssize_t i = 0; i < w.n; i++) {
        v[i].world = NULL; /* the arrays go; the records stay */
        v[i].image = NULL;
        v[i].weight = NULL;
        v[i].outlier = NULL;
        PyList_SET_ITEM(outl, i, w.outliers[i]);
        w.outliers[i] = NULL;
    }
    views_free(&w);
    return Py_BuildValue("(iNNNN)", st, lens, dltcal__py_frozen(rep), dltcal__py_frozen(vrec),
                         outl);
fail:
    views_free(&w);
    Py_XDECREF(vrec); Py_XDECREF(lens); Py_XDECREF(rep); Py_XDECREF(outl);
    return NULL;
}

/* ---------------------------------------------------------------------------
 * Triangulation */

/* Points triangulated at a time when only the statuses are asked for: the
 * batch runs without results, and a chunk in which a point failed runs
 * again with them (into this scratch) for its statuses. */
#define CHUNK 256

/* The cameras of a rig (the bytes of ncams dltcal_rig_camera records). */
static int rig_cameras(PyObject *o, const dltcal_rig_camera **cams, size_t *ncams)
{
    if (!PyBytes_Check(o) || PyBytes_GET_SIZE(o) == 0 ||
        PyBytes_GET_SIZE(o) % (Py_ssize_t)sizeof(dltcal_rig_camera) != 0) {
        PyErr_SetString(PyExc_TypeError, "cameras: expected packed dltcal_rig_camera records");
        return -1;
    }
    *cams = (const dltcal_rig_camera *)PyBytes_AS_STRING(o);
    *ncams = (size_t)PyBytes_GET_SIZE(o) / sizeof(dltcal_rig_camera);
    return 0;
}

/* Each point's status alone: chunks without results, again with them
 * where a point failed. Returns the call's status. */
static int statuses_only(size_t nc, const dltcal_rig_camera *cams, size_t m,
                         const dltcal_point2 *q, const dltcal_triangulate_options *opt,
                         dltcal_point3 *X, int *status, dltcal_triangulation *scratch)
{
    for (size_t i = 0; i < m; i += CHUNK) {
        const size_t k = m - i < CHUNK ? m - i : CHUNK;
        size_t failed = 0;
        int st = dltcal_triangulate_batch(nc, cams, k, q + i * nc, opt, X + i, NULL, &failed);
        if (st == DLTCAL_OK && failed)
            st = dltcal_triangulate_batch(nc, cams, k, q + i * nc, opt, X + i, scratch, NULL);
        if (st != DLTCAL_OK)
            return st;
        for (size_t j = 0; j < k; j++)
            status[i + j] = failed ? scratch[j].status : DLTCAL_OK;
    }
    return DLTCAL_OK;
}

/* triangulate(cameras (packed), pixels (..., C, 2), options (a
 * triangulate_options record), full) -> (X (..., 3), results records
 * (full) or statuses (...), call status, -1) */
static PyObject *py_triangulate(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *co, *o[1], *opto;
    int full;
    const dltcal_rig_camera *cams;
    size_t nc;
    if (!PyArg_ParseTuple(args, "OOOp", &co, &o[0], &opto, &full) || rig_cameras(co, &cams, &nc) < 0)
        return NULL;
    dltcal_triangulate_options opt;
    if (dltcal__py_record_copy(opto, DLTCAL_PY_REC_TRIANGULATE_OPTIONS, "options", &opt) < 0)
        return NULL;
    const dltcal__py_arg a[] = { { "pixels", 2, { (npy_intp)nc, 2 },
                                   DLTCAL_PY_LEAD | DLTCAL_PY_MASK_NAN } };
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, 1, a, o) < 0)
        return NULL;
    static const npy_intp t3[] = { 3 };
    PyObject *out[2] = { dltcal__py_new(&b, 1, t3, -1),
                         dltcal__py_new(&b, 0, NULL, full ? DLTCAL_PY_REC_TRIANGULATION : -2) };
    dltcal_triangulation *scratch = full ? NULL : malloc(CHUNK * sizeof *scratch);
    if (!out[0] || !out[1] || (!full && !scratch)) {
        Py_XDECREF(out[0]); Py_XDECREF(out[1]);
        free(scratch);
        dltcal__py_bcast_free(&b);
        return scratch || full ? NULL : PyErr_NoMemory();
    }
    const dltcal_point2 *q = (const dltcal_point2 *)DATA(b.a[0]);
    dltcal_point3 *X = DATA(out[0]);
    const size_t m = (size_t)b.count;
    int st;
    Py_BEGIN_ALLOW_THREADS
    if (full || m == 0) /* (with no point, for the cameras' check) */
        st = dltcal_triangulate_batch(nc, cams, m, q, &opt, X, full ? DATA(out[1]) : NULL, NULL);
    else
        st = statuses_only(nc, cams, m, q, &opt, X, DATA(out[1]), scratch);
    Py_END_ALLOW_THREADS
    free(scratch);
    dltcal__py_bcast_free(&b);
    dltcal__py_frozen(out[1]);
    return dltcal__py_result(2, out, PyLong_FromLong(st), st == DLTCAL_OK ? -1 : 0);
}

PyMethodDef dltcal__py_views_methods[] = {
    { "calibrate_views", py_calibrate_views, METH_VARARGS, "see dltcal.calibrate_lens" },
    { "triangulate", py_triangulate, METH_VARARGS, "see dltcal.triangulate" },
    { NULL, NULL, 0, NULL }
};
