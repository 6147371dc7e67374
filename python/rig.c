/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/*
 * rig.c: dltcal._dltcal's rig calibration (dltcal_rig_calibrate,
 * dltcal_rig_refine, dltcal_rig_transform, dltcal_rig_wand_lengths) and
 * the alignments (dltcal_align_*). The rig's cameras, bodies and
 * observations are numpy arrays of records.h's records, made and checked
 * by dltcal/_rig.py; the library works on them in place.
 */
#include "binding.h"

#include <stdlib.h>
#include <string.h>

#include "dltcal.h"

#define DATA(a) PyArray_DATA((PyArrayObject *)(a))

/* A dltcal_rig on the caller's arrays, and the arrays converted here. */
typedef struct {
    dltcal_rig rig;
    PyArrayObject *weight, *board;
} rig_;

static void rig_free(rig_ *r)
{
    Py_CLEAR(r->weight);
    Py_CLEAR(r->board);
}

/* (cams, bodies, obs, weight or None, outlier (nobs,) uint8 or None,
 * wand_length, board (M, 3) or None) as a dltcal_rig. */
static int rig_from(PyObject *const *o, double wand_length, rig_ *r)
{
    static const dltcal__py_arg wa = { "weights", 1, { DLTCAL_PY_ANY }, 0 };
    static const dltcal__py_arg ba = { "board", 2, { DLTCAL_PY_ANY, 3 }, 0 };
    void *d[3];
    npy_intp n[3];
    memset(r, 0, sizeof *r);
    if (dltcal__py_record_array(o[0], DLTCAL_PY_REC_RIG_CAMERA_STATE, "cameras", -1, &d[0],
                                &n[0]) < 0 ||
        dltcal__py_record_array(o[1], DLTCAL_PY_REC_RIG_BODY, "bodies", -1, &d[1], &n[1]) < 0 ||
        dltcal__py_record_array(o[2], DLTCAL_PY_REC_RIG_OBS, "observations", -1, &d[2],
                                &n[2]) < 0)
        return -1;
    r->rig.ncams = (size_t)n[0];
    r->rig.cams = d[0];
    r->rig.nbodies = (size_t)n[1];
    r->rig.bodies = d[1];
    r->rig.nobs = (size_t)n[2];
    r->rig.obs = d[2];
    r->rig.wand_length = wand_length;
    if (o[3] != Py_None) {
        if (!(r->weight = dltcal__py_floats(o[3], &wa)))
            return -1;
        if (PyArray_DIM(r->weight, 0) != n[2]) {
            PyErr_SetString(PyExc_ValueError, "weights: expected one per observation");
            goto fail;
        }
        r->rig.weight = PyArray_DATA(r->weight);
    }
    if (o[4] != Py_None) {
        PyArrayObject *a = (PyArrayObject *)o[4];
        if (!PyArray_Check(o[4]) || PyArray_TYPE(a) != NPY_UINT8 || !PyArray_ISCARRAY(a) ||
            PyArray_SIZE(a) != n[2]) {
            PyErr_SetString(PyExc_TypeError, "outlier: expected a writable uint8 array, one "
                            "per observation");
            goto fail;
        }
        r->rig.outlier = PyArray_DATA(a);
    }
    if (o[5] != Py_None) {
        if (!(r->board = dltcal__py_floats(o[5], &ba)))
            goto fail;
        r->rig.nboard = (size_t)PyArray_DIM(r->board, 0);
        r->rig.board = PyArray_DATA(r->board);
    }
    return 0;
fail:
    rig_free(r);
    return -1;
}

/* The rows of the reduced camera system dltcal_rig_refine needs. */
static size_t free_rows(const dltcal_rig *rig)
{
    size_t nfree = 0;
    for (size_t i = 0; i < rig->ncams; i++) {
        const dltcal_rig_camera_state *c = &rig->cams[i];
        const int np = dltcal_lensmodel_nparams(c->lens.lensmodel);
        nfree += c->fix_pose ? 0 : 6;
        for (int k = 0; k < DLTCAL_NPARAMS; k++)
            nfree += ((c->free >> k) & 1u) && (k < np || k == DLTCAL_PARAM_SKEW);
    }
    return nfree;
}

/* rig_run(cams, bodies, obs, weight, outlier, wand_length, board, start,
 * options (a rig_options record)) -> (stage, status, report): with start,
 * dltcal_rig_calibrate (the start, then the refinement in stages), else
 * dltcal_rig_refine from the state given; stage "start" or "refine", where
 * status came from (the report's rounds: 0 when the start failed). */
static PyObject *py_rig_run(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *o[6], *opto;
    double wand;
    int start;
    if (!PyArg_ParseTuple(args, "OOOOOdOpO", &o[0], &o[1], &o[2], &o[3], &o[4], &wand, &o[5],
                          &start, &opto))
        return NULL;
    dltcal_rig_options opt;
    if (dltcal__py_record_copy(opto, DLTCAL_PY_REC_RIG_OPTIONS, "options", &opt) < 0)
        return NULL;
    opt.progress = NULL;
    opt.progress_ctx = NULL;
    rig_ r;
    if (rig_from(o, wand, &r) < 0)
        return NULL;
    PyObject *rep = dltcal__py_new(NULL, 0, NULL, DLTCAL_PY_REC_RIG_REPORT);
    const size_t nc = r.rig.ncams, nobs = r.rig.nobs;
    size_t size = dltcal_rig_work_size(nc, 6 * nc, nobs);
    const size_t refine = dltcal_rig_work_size(nc, free_rows(&r.rig), nobs);
    size = refine > size ? refine : size;
    void *work = size ? malloc(size) : NULL;
    if (!rep || !work) {
        Py_XDECREF(rep);
        free(work);
        rig_free(&r);
        return rep ? PyErr_NoMemory() : NULL;
    }
    dltcal_rig_report *report = DATA(rep);
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = start ? dltcal_rig_calibrate(&r.rig, &opt, work, size, report)
               : dltcal_rig_refine(&r.rig, &opt, work, size, report);
    Py_END_ALLOW_THREADS
    free(work);
    rig_free(&r);
    const char *stage = start && report->rounds == 0 ? "start" : "refine";
    return Py_BuildValue("(siN)", stage, st, dltcal__py_frozen(rep));
}

/* rig_wand_lengths(cams, bodies, obs, outlier, wand_length, options (a
 * triangulate_options record)) -> (status, cameras (packed
 * dltcal_rig_camera records), lengths (nbodies,), stats record) */
static PyObject *py_rig_wand_lengths(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *o[6] = { NULL, NULL, NULL, Py_None, NULL, Py_None }, *opto;
    double wand;
    if (!PyArg_ParseTuple(args, "OOOOdO", &o[0], &o[1], &o[2], &o[4], &wand, &opto))
        return NULL;
    dltcal_triangulate_options topt;
    if (dltcal__py_record_copy(opto, DLTCAL_PY_REC_TRIANGULATE_OPTIONS, "options", &topt) < 0)
        return NULL;
    rig_ r;
    if (rig_from(o, wand, &r) < 0)
        return NULL;
    npy_intp nb = (npy_intp)r.rig.nbodies;
    PyObject *lengths = dltcal__py_new(NULL, 1, &nb, -1);
    PyObject *stats = dltcal__py_new(NULL, 0, NULL, DLTCAL_PY_REC_WAND_STATS);
    PyObject *cams = PyBytes_FromStringAndSize(NULL, (Py_ssize_t)(r.rig.ncams *
                                                                  sizeof(dltcal_rig_camera)));
    if (!lengths || !stats || !cams) {
        Py_XDECREF(lengths); Py_XDECREF(stats); Py_XDECREF(cams);
        rig_free(&r);
        return NULL;
    }
    memset(PyBytes_AS_STRING(cams), 0, (size_t)PyBytes_GET_SIZE(cams));
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = dltcal_rig_wand_lengths(&r.rig, (dltcal_rig_camera *)PyBytes_AS_STRING(cams), &topt,
                                 DATA(lengths), DATA(stats));
    Py_END_ALLOW_THREADS
    rig_free(&r);
    return Py_BuildValue("(iNNN)", st, cams, dltcal__py_frozen(lengths),
                         dltcal__py_frozen(stats));
}

/* rig_transform(cams, bodies, obs, wand_length, R (3, 3), t (3,), s) ->
 * (status, the new wand_length) */
static PyObject *py_rig_transform(PyObject *self, PyObject *args)
{
    (void)self;
    static const dltcal__py_arg a[] = { { "R", 2, { 3, 3 }, 0 }, { "t", 1, { 3 }, 0 } };
    PyObject *o[6] = { NULL, NULL, NULL, Py_None, Py_None, Py_None }, *Rt[2];
    double wand, s;
    if (!PyArg_ParseTuple(args, "OOOdOOd", &o[0], &o[1], &o[2], &wand, &Rt[0], &Rt[1], &s))
        return NULL;
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, 2, a, Rt) < 0)
        return NULL;
    rig_ r;
    if (rig_from(o, wand, &r) < 0) {
        dltcal__py_bcast_free(&b);
        return NULL;
    }
    const int st = dltcal_rig_transform(&r.rig, (const double (*)[3])DATA(b.a[0]),
                                        DATA(b.a[1]), s);
    wand = r.rig.wand_length;
    rig_free(&r);
    dltcal__py_bcast_free(&b);
    return Py_BuildValue("(id)", st, wand);
}

/* ---------------------------------------------------------------------------
 * Alignments: (status, alignment record, g, sigma_g) */

static PyObject *aligned(int st, PyObject *a, double g, double sg)
{
    return a ? Py_BuildValue("(iNdd)", st, dltcal__py_frozen(a), g, sg) : NULL;
}

/* align(kind, A, B, weights or None): kind "similarity" (from, to,
 * weights), "axes" (axis points), "plane" (points, centres), "gravity"
 * (times, track). */
static PyObject *py_align(PyObject *self, PyObject *args)
{
    (void)self;
    const char *kind;
    PyObject *o[3] = { Py_None, Py_None, Py_None };
    if (!PyArg_ParseTuple(args, "sO|OO", &kind, &o[0], &o[1], &o[2]))
        return NULL;
    const int sim = !strcmp(kind, "similarity"), axes = !strcmp(kind, "axes");
    const int plane = !strcmp(kind, "plane"), grav = !strcmp(kind, "gravity");
    if (!sim && !axes && !plane && !grav) {
        PyErr_Format(PyExc_ValueError, "align: unknown kind %s", kind);
        return NULL;
    }
    dltcal__py_arg a[3] = { { sim ? "from" : grav ? "times" : "points", grav ? 1 : 2,
                              { DLTCAL_PY_N, 3 }, 0 },
                            { sim ? "to" : plane ? "centres" : "track", 2,
                              { plane ? DLTCAL_PY_ANY : DLTCAL_PY_N, 3 }, DLTCAL_PY_MASK_NAN },
                            { "weights", 1, { DLTCAL_PY_N }, 0 } };
    if (!grav)
        a[1].flags = 0;
    const int n = axes ? 1 : (sim && o[2] != Py_None) ? 3 : 2;
    dltcal__py_bcast b;
    if (dltcal__py_broadcast(&b, n, a, o) < 0)
        return NULL;
    PyObject *rec = dltcal__py_new(NULL, 0, NULL, DLTCAL_PY_REC_ALIGNMENT);
    if (rec == NULL) {
        dltcal__py_bcast_free(&b);
        return NULL;
    }
    const size_t m = (size_t)b.named[0];
    dltcal_alignment *al = DATA(rec);
    double g = 0, sg = 0;
    const void *A = DATA(b.a[0]), *B = n > 1 ? DATA(b.a[1]) : NULL;
    int st;
    if (sim)
        st = dltcal_align_similarity(m, A, B, n > 2 ? DATA(b.a[2]) : NULL, al);
    else if (axes)
        st = dltcal_align_axes(m, A, al);
    else if (plane)
        st = dltcal_align_plane(m, A, (size_t)PyArray_DIM(b.a[1], 0), B, al);
    else
        st = dltcal_align_gravity(m, A, B, al, &g, &sg);
    dltcal__py_bcast_free(&b);
    return aligned(st, rec, g, sg);
}

PyMethodDef dltcal__py_rig_methods[] = {
    { "rig_run", py_rig_run, METH_VARARGS, "see dltcal.calibrate_rig" },
    { "rig_wand_lengths", py_rig_wand_lengths, METH_VARARGS, "see dltcal.Rig.wand" },
    { "rig_transform", py_rig_transform, METH_VARARGS, "see dltcal.Rig.transform" },
    { "align", py_align, METH_VARARGS, "see dltcal.align_similarity and the others" },
    { NULL, NULL, 0, NULL }
};
