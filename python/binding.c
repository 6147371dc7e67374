/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/*
 * binding.c: the module's arguments and records (binding.h): the rule by
 * which an argument becomes a float64 array, prototypes and broadcasting,
 * the records of records.h as numpy dtypes.
 */
#include "binding.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* numpy.ma.MaskedArray, looked up at import. */
static PyObject *masked_type;

/* ---------------------------------------------------------------------------
 * Messages */

/* A prototype's shape as the messages show it: "(..., N, 3)", "(N, 2)". */
static void shape_text(const dltcal__py_arg *a, char *out, size_t cap)
{
    size_t k = (size_t)snprintf(out, cap, "(%s", a->flags & DLTCAL_PY_LEAD ? "..." : "");
    for (int i = 0; i < a->ndim && k < cap; i++) {
        const npy_intp d = a->dim[i];
        const char *sep = (i > 0 || (a->flags & DLTCAL_PY_LEAD)) ? ", " : "";
        if (d >= 0)
            k += (size_t)snprintf(out + k, cap - k, "%s%zd", sep, (Py_ssize_t)d);
        else
            k += (size_t)snprintf(out + k, cap - k, "%s%s", sep,
                                  d == DLTCAL_PY_N ? "N" : d == DLTCAL_PY_C ? "C" : "M");
    }
    if (k < cap)
        snprintf(out + k, cap - k, "%s)", a->ndim == 1 && !(a->flags & DLTCAL_PY_LEAD) ? "," : "");
}

/* An array's shape as Python prints it. */
static PyObject *shape_of(PyArrayObject *a)
{
    PyObject *t = PyTuple_New(PyArray_NDIM(a));
    for (int i = 0; t && i < PyArray_NDIM(a); i++)
        PyTuple_SET_ITEM(t, i, PyLong_FromSsize_t((Py_ssize_t)PyArray_DIM(a, i)));
    return t;
}

static int bad_shape(const dltcal__py_arg *a, PyArrayObject *arr)
{
    char want[96];
    shape_text(a, want, sizeof want);
    PyObject *got = shape_of(arr);
    if (got)
        PyErr_Format(PyExc_ValueError, "%s: expected shape %s, got %R", a->name, want, got);
    Py_XDECREF(got);
    return -1;
}

/* ---------------------------------------------------------------------------
 * The rule */

/* 0 if arrays of descr d may be read as real numbers, else -1 with
 * TypeError: 8-bit integers cannot hold a pixel or a coordinate past 255
 * (a value that wrapped before it came here looks valid), long double
 * would lose digits, the rest are not real numbers. */
static int real_kind(PyArray_Descr *d, const char *name)
{
    const int size = d->elsize;
    if ((d->kind == 'f' && size <= 8) || ((d->kind == 'i' || d->kind == 'u') && size >= 2))
        return 0;
    if (d->kind == 'i' || d->kind == 'u')
        PyErr_Format(PyExc_TypeError,
                     "%s: dtype %S: 8-bit integers hold no pixel or coordinate past %d "
                     "(a value that wrapped looks valid): pass float64, or .astype(float) "
                     "if these values are the ones meant", name, (PyObject *)d,
                     d->kind == 'u' ? 255 : 127);
    else
        PyErr_Format(PyExc_TypeError, "%s: expected real numbers (float64, float32 or "
                     "integers of 16 bits or more), got dtype %S", name, (PyObject *)d);
    return -1;
}

/* A masked array: its data with NaN where masked (DLTCAL_PY_MASK_NAN), or
 * TypeError. */
static PyObject *unmask(PyObject *obj, const dltcal__py_arg *a)
{
    PyObject *data = PyObject_GetAttrString(obj, "data");
    if (data == NULL)
        return NULL;
    if (!PyArray_Check(data) || real_kind(PyArray_DESCR((PyArrayObject *)data), a->name) < 0) {
        if (!PyErr_Occurred())
            PyErr_Format(PyExc_TypeError, "%s: a masked array of no real dtype", a->name);
        Py_DECREF(data);
        return NULL;
    }
    Py_DECREF(data);
    if (!(a->flags & DLTCAL_PY_MASK_NAN)) {
        PyErr_Format(PyExc_TypeError,
                     "%s: a masked array, whose mask this function would ignore: leave "
                     "the masked points out (a[~a.mask.any(axis=-1)]), or pass "
                     "a.filled(...) with the values meant", a->name);
        return NULL;
    }
    PyObject *f = PyObject_CallMethod(obj, "astype", "s", "float64");
    PyObject *out = f ? PyObject_CallMethod(f, "filled", "d", (double)NAN) : NULL;
    Py_XDECREF(f);
    return out;
}

PyArrayObject *dltcal__py_floats(PyObject *obj, const dltcal__py_arg *a)
{
    PyArrayObject *arr;
    if (PyArray_CheckExact(obj)) {
        arr = (PyArrayObject *)obj;
        Py_INCREF(obj);
    } else if (masked_type && PyObject_IsInstance(obj, masked_type) == 1) {
        arr = (PyArrayObject *)unmask(obj, a);
        if (arr == NULL)
            return NULL;
    } else {
        arr = (PyArrayObject *)PyArray_FromAny(obj, NULL, 0, 0, NPY_ARRAY_ENSUREARRAY, NULL);
        if (arr == NULL) {
            PyErr_Clear();
            PyErr_Format(PyExc_TypeError, "%s: expected an array of real numbers, got %s",
                         a->name, Py_TYPE(obj)->tp_name);
            return NULL;
        }
    }
    if (real_kind(PyArray_DESCR(arr), a->name) < 0)
        goto fail;
    const int nd = PyArray_NDIM(arr);
    if (nd < a->ndim || (!(a->flags & DLTCAL_PY_LEAD) && nd != a->ndim)) {
        bad_shape(a, arr);
        goto fail;
    }
    for (int i = 0; i < a->ndim; i++)
        if (a->dim[i] >= 0 && PyArray_DIM(arr, nd - a->ndim + i) != a->dim[i]) {
            bad_shape(a, arr);
            goto fail;
        }
    /* The caller's memory: obj itself, or a view of it or of its buffer
     * (an ndarray subclass, a memoryview): what DLTCAL_PY_COPY must copy. */
    const int aliased = (PyObject *)arr == obj || PyArray_BASE(arr) != NULL;
    if (PyArray_TYPE(arr) == NPY_DOUBLE && PyArray_ISCARRAY_RO(arr) &&
        PyArray_ISNOTSWAPPED(arr) && !((a->flags & DLTCAL_PY_COPY) && aliased))
        return arr;
    PyArrayObject *out = (PyArrayObject *)PyArray_FROMANY(
        (PyObject *)arr, NPY_DOUBLE, 0, 0,
        NPY_ARRAY_IN_ARRAY | ((a->flags & DLTCAL_PY_COPY) ? NPY_ARRAY_ENSURECOPY : 0));
    Py_DECREF(arr);
    return out;
fail:
    Py_DECREF(arr);
    return NULL;
}

/* ---------------------------------------------------------------------------
 * Broadcasting */

void dltcal__py_bcast_free(dltcal__py_bcast *b)
{
    for (int k = 0; k < b->n; k++)
        Py_CLEAR(b->a[k]);
    b->n = 0;
}

/* The named sizes of argument k agree with those seen so far. */
static int named_sizes(dltcal__py_bcast *b, int k, const dltcal__py_arg *args, int *from)
{
    const dltcal__py_arg *a = &args[k];
    const int nd = PyArray_NDIM(b->a[k]);
    for (int i = 0; i < a->ndim; i++) {
        const npy_intp d = a->dim[i];
        if (d != DLTCAL_PY_N && d != DLTCAL_PY_C)
            continue;
        const int w = d == DLTCAL_PY_N ? 0 : 1;
        const npy_intp got = PyArray_DIM(b->a[k], nd - a->ndim + i);
        if (b->named[w] < 0) {
            b->named[w] = got;
            from[w] = k;
        } else if (b->named[w] != got) {
            PyObject *s1 = shape_of(b->a[from[w]]), *s2 = shape_of(b->a[k]);
            if (s1 && s2)
                PyErr_Format(PyExc_ValueError, "%s %R and %s %R: expected the same %s",
                             args[from[w]].name, s1, a->name, s2, w ? "C" : "N");
            Py_XDECREF(s1);
            Py_XDECREF(s2);
            return -1;
        }
    }
    return 0;
}

/* The leading shape of every argument, broadcast as numpy does. */
static int leading(dltcal__py_bcast *b, const dltcal__py_arg *args)
{
    b->ndim = 0;
    for (int k = 0; k < b->n; k++) {
        const int lead = PyArray_NDIM(b->a[k]) - args[k].ndim;
        if (lead > b->ndim)
            b->ndim = lead;
    }
    for (int d = 0; d < b->ndim; d++)
        b->dim[d] = 1;
    for (int k = 0; k < b->n; k++) {
        const int lead = PyArray_NDIM(b->a[k]) - args[k].ndim, off = b->ndim - lead;
        for (int d = 0; d < lead; d++) {
            const npy_intp s = PyArray_DIM(b->a[k], d);
            if (s == b->dim[off + d] || s == 1)
                continue;
            if (b->dim[off + d] != 1) {
                PyErr_Format(PyExc_ValueError, "%s: its leading dimensions do not "
                             "broadcast with the other arguments'", args[k].name);
                return -1;
            }
            b->dim[off + d] = s;
        }
    }
    b->count = 1;
    for (int d = 0; d < b->ndim; d++)
        b->count *= b->dim[d];
    for (int k = 0; k < b->n; k++) {
        PyArrayObject *a = b->a[k];
        const int lead = PyArray_NDIM(a) - args[k].ndim, off = b->ndim - lead;
        b->slice[k] = PyArray_ITEMSIZE(a);
        for (int i = lead; i < PyArray_NDIM(a); i++)
            b->slice[k] *= PyArray_DIM(a, i);
        b->whole[k] = lead == b->ndim;
        for (int d = 0; d < b->ndim; d++) {
            const int own = d - off;
            const int real = own >= 0 && PyArray_DIM(a, own) == b->dim[d];
            b->stride[k][d] = real && b->dim[d] > 1 ? PyArray_STRIDE(a, own) : 0;
            if (own >= 0 && PyArray_DIM(a, own) != b->dim[d])
                b->whole[k] = 0;
        }
    }
    return 0;
}

int dltcal__py_broadcast(dltcal__py_bcast *b, int n, const dltcal__py_arg *args,
                         PyObject *const *objs)
{
    int from[2] = { 0, 0 };
    b->n = 0;
    b->named[0] = b->named[1] = -1;
    for (int k = 0; k < n; k++) {
        if ((b->a[k] = dltcal__py_floats(objs[k], &args[k])) == NULL)
            goto fail;
        b->n = k + 1;
        if (named_sizes(b, k, args, from) < 0)
            goto fail;
    }
    if (leading(b, args) < 0)
        goto fail;
    return 0;
fail:
    dltcal__py_bcast_free(b);
    return -1;
}

/* ---------------------------------------------------------------------------
 * Records */

typedef struct {
    const char *name;
    char kind;
    size_t size, offset;
    int d0, d1;
} field_;

typedef struct {
    const char *name;
    size_t size;
    const field_ *fields;
    size_t nfields;
} record_;

#define DIMS_(d0, d1) ((size_t)((d0) ? (d0) : 1) * (size_t)((d1) ? (d1) : 1))
#define FIELD_(T, py, member, kind, elem, d0, d1)                              \
    { #py, kind, sizeof(elem), offsetof(T, member), d0, d1 },
/* Every field's size as the list says, at compile time. */
#define CHECK_(T, py, member, kind, elem, d0, d1)                              \
    char py[sizeof(((T *)0)->member) == sizeof(elem) * DIMS_(d0, d1) ? 1 : -1];
#define FIELDS_(id, name, T, F)                                                \
    static const field_ fields_##id[] = { F(FIELD_, T) };                      \
    struct check_##id { F(CHECK_, T) };
DLTCAL_PY_RECORDS(FIELDS_)
#define RECORD_(id, name, T, F)                                                \
    { name, sizeof(T), fields_##id, sizeof fields_##id / sizeof fields_##id[0] },
static const record_ records[] = { DLTCAL_PY_RECORDS(RECORD_) };

static PyArray_Descr *dtypes[DLTCAL_PY_NRECORDS];

PyArray_Descr *dltcal__py_dtype(int rec)
{
    return dtypes[rec];
}

/* numpy's format of a field: "(3,3)f8", "u8". */
static PyObject *format_of(const field_ *f)
{
    char fmt[32], dims[16] = "";
    if (f->d1)
        snprintf(dims, sizeof dims, "(%d,%d)", f->d0, f->d1);
    else if (f->d0)
        snprintf(dims, sizeof dims, "(%d,)", f->d0);
    snprintf(fmt, sizeof fmt, "%s%c%zu", dims, f->kind, f->size);
    return PyUnicode_FromString(fmt);
}

static PyArray_Descr *make_dtype(const record_ *r)
{
    PyObject *names = PyList_New(0), *formats = PyList_New(0), *offsets = PyList_New(0);
    PyObject *spec = NULL;
    PyArray_Descr *d = NULL;
    for (size_t i = 0; names && formats && offsets && i < r->nfields; i++) {
        PyObject *n = PyUnicode_FromString(r->fields[i].name), *f = format_of(&r->fields[i]);
        PyObject *o = PyLong_FromSize_t(r->fields[i].offset);
        const int ok = n && f && o && PyList_Append(names, n) == 0 &&
                       PyList_Append(formats, f) == 0 && PyList_Append(offsets, o) == 0;
        Py_XDECREF(n);
        Py_XDECREF(f);
        Py_XDECREF(o);
        if (!ok)
            goto done;
    }
    if (names && formats && offsets)
        spec = Py_BuildValue("{sOsOsOsn}", "names", names, "formats", formats, "offsets",
                             offsets, "itemsize", (Py_ssize_t)r->size);
    if (spec && !PyArray_DescrConverter(spec, &d))
        d = NULL;
done:
    Py_XDECREF(names);
    Py_XDECREF(formats);
    Py_XDECREF(offsets);
    Py_XDECREF(spec);
    return d;
}

/* The dtypes, and module.dtypes {name: dtype, ...}; numpy.ma's class. */
int dltcal__py_records_init(PyObject *module)
{
    PyObject *dict = PyDict_New();
    if (dict == NULL)
        return -1;
    for (int i = 0; i < DLTCAL_PY_NRECORDS; i++) {
        if ((dtypes[i] = make_dtype(&records[i])) == NULL ||
            PyDict_SetItemString(dict, records[i].name, (PyObject *)dtypes[i]) < 0) {
            Py_DECREF(dict);
            return -1;
        }
    }
    if (PyModule_AddObject(module, "dtypes", dict) < 0) {
        Py_DECREF(dict);
        return -1;
    }
    PyObject *ma = PyImport_ImportModule("numpy.ma");
    masked_type = ma ? PyObject_GetAttrString(ma, "MaskedArray") : NULL;
    Py_XDECREF(ma);
    return masked_type ? 0 : -1;
}

int dltcal__py_record_array(PyObject *obj, int rec, const char *name, npy_intp n,
                            void **data, npy_intp *count)
{
    PyArrayObject *a = (PyArrayObject *)obj;
    if (!PyArray_Check(obj) || !PyArray_EquivTypes(PyArray_DESCR(a), dtypes[rec])) {
        PyErr_Format(PyExc_TypeError, "%s: expected an array of dltcal's %s records",
                     name, records[rec].name);
        return -1;
    }
    if (!PyArray_ISCARRAY(a) || PyArray_NDIM(a) > 1 || (n >= 0 && PyArray_SIZE(a) != n)) {
        PyErr_Format(PyExc_ValueError, "%s: expected a writable contiguous array of %zd "
                     "%s records", name, (Py_ssize_t)n, records[rec].name);
        return -1;
    }
    *data = PyArray_DATA(a);
    *count = PyArray_SIZE(a);
    return 0;
}

int dltcal__py_record_copy(PyObject *obj, int rec, const char *name, void *dst)
{
    PyArrayObject *a = (PyArrayObject *)obj;
    if (!PyArray_Check(obj) || !PyArray_EquivTypes(PyArray_DESCR(a), dtypes[rec]) ||
        PyArray_SIZE(a) != 1 || !PyArray_ISCONTIGUOUS(a)) {
        PyErr_Format(PyExc_TypeError, "%s: expected one of dltcal's %s records", name,
                     records[rec].name);
        return -1;
    }
    memcpy(dst, PyArray_DATA(a), records[rec].size);
    return 0;
}

/* ---------------------------------------------------------------------------
 * Outputs */

PyObject *dltcal__py_new(const dltcal__py_bcast *b, int ntail, const npy_intp *tail, int rec)
{
    npy_intp dims[NPY_MAXDIMS];
    int nd = 0;
    if ((b ? b->ndim : 0) + ntail > NPY_MAXDIMS) {
        /* a result of fewer dimensions would be written past its end */
        PyErr_Format(PyExc_ValueError,
                     "too many dimensions: %d leading and the result's %d exceed numpy's %d",
                     b->ndim, ntail, NPY_MAXDIMS);
        return NULL;
    }
    for (int d = 0; b && d < b->ndim; d++)
        dims[nd++] = b->dim[d];
    for (int d = 0; d < ntail; d++)
        dims[nd++] = tail[d];
    PyArray_Descr *descr = rec >= 0 ? dtypes[rec] : PyArray_DescrFromType(
        rec == -2 ? NPY_INT32 : NPY_DOUBLE);
    if (rec >= 0)
        Py_INCREF(descr);
    return PyArray_Zeros(nd, dims, descr, 0);
}

PyObject *dltcal__py_frozen(PyObject *a)
{
    if (!a || !PyArray_Check(a))
        return a;
    /* numpy lets the owner of its data be made writeable again, but not a
     * view of a read-only owner: the caller gets the view */
    PyArray_CLEARFLAGS((PyArrayObject *)a, NPY_ARRAY_WRITEABLE);
    PyObject *v = PyArray_View((PyArrayObject *)a, NULL, NULL);
    Py_DECREF(a);
    return v;
}

PyObject *dltcal__py_result(int n, PyObject **outs, PyObject *status, npy_intp bad)
{
    PyObject *t = PyTuple_New(n + 2);
    if (t == NULL) {
        for (int i = 0; i < n; i++)
            Py_XDECREF(outs[i]);
        Py_XDECREF(status);
        return NULL;
    }
    for (int i = 0; i < n; i++) {
        if (outs[i] == NULL) {
            Py_INCREF(Py_None);
            outs[i] = Py_None;
        }
        PyTuple_SET_ITEM(t, i, outs[i]);
    }
    PyTuple_SET_ITEM(t, n, status);
    PyTuple_SET_ITEM(t, n + 1, PyLong_FromSsize_t((Py_ssize_t)bad));
    return t;
}
