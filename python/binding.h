/* SPDX-License-Identifier: BSD-2-Clause
 * Copyright (c) 2026 The dltcal authors */
/*
 * binding.h: what the C files of dltcal._dltcal share (binding.c): the one
 * rule by which arguments become float64 arrays, the prototypes that
 * declare each array argument's trailing shape, the broadcasting of their
 * leading dimensions, and the records of records.h as numpy dtypes.
 *
 * A function of the module declares its array arguments' prototypes (as
 * numpysane_pywrap's prototypes do: fixed sizes and named dimensions that
 * must agree across arguments), lets dltcal__py_broadcast() convert and
 * check them and find the leading shape, makes its outputs of that shape
 * with dltcal__py_new(), and loops over the slices with the GIL released,
 * calling the library on each (dltcal__py_at() finds a slice, broadcast
 * arguments repeated without copies). It returns the outputs, the status
 * of each slice and the flat index of the first that failed (-1: none):
 * the exceptions are the Python layer's (dltcal/_errors.py).
 */
#ifndef DLTCAL_PY_BINDING_H
#define DLTCAL_PY_BINDING_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#define PY_ARRAY_UNIQUE_SYMBOL dltcal__ARRAY_API
#ifndef DLTCAL_PY_MAIN
#define NO_IMPORT_ARRAY
#endif
#include <numpy/arrayobject.h>

#include "records.h"

/* Sizes in a prototype: >= 0 that size; named sizes, equal wherever the
 * same name appears in one call; any size. */
#define DLTCAL_PY_N (-1)
#define DLTCAL_PY_C (-2)
#define DLTCAL_PY_ANY (-3)

/* Flags of an argument. */
#define DLTCAL_PY_LEAD 1     /* leading dimensions allowed (broadcast) */
#define DLTCAL_PY_MASK_NAN 2 /* a masked array's masked values become NaN
                              * (else a masked array is refused) */
#define DLTCAL_PY_COPY 4     /* the array is the module's own (a copy if
                              * the caller's would be used in place) */

/* One array argument. */
typedef struct {
    const char *name; /* as the messages name it */
    int ndim;         /* trailing dimensions */
    npy_intp dim[3];
    int flags;
} dltcal__py_arg;

/* obj as a C-contiguous float64 array by the module's rule (float64,
 * float32, float16, integers of 16 bits or more; not bool, complex, long
 * double, 8-bit integers, objects; a masked array refused unless
 * DLTCAL_PY_MASK_NAN), its trailing shape a's (named sizes unchecked
 * here). A new reference, or NULL with TypeError or ValueError naming the
 * argument. */
PyArrayObject *dltcal__py_floats(PyObject *obj, const dltcal__py_arg *a);

#define DLTCAL_PY_MAXARGS 4

/* The arguments of one call, converted, and their broadcast. */
typedef struct {
    int n;
    PyArrayObject *a[DLTCAL_PY_MAXARGS]; /* owned */
    int ndim;                            /* the leading shape */
    npy_intp dim[NPY_MAXDIMS];
    npy_intp count;                      /* slices: the product of dim */
    npy_intp named[2];                   /* DLTCAL_PY_N's, DLTCAL_PY_C's */
    npy_intp slice[DLTCAL_PY_MAXARGS];   /* bytes of one slice */
    int whole[DLTCAL_PY_MAXARGS];        /* 1: no broadcast, slice i at i */
    npy_intp stride[DLTCAL_PY_MAXARGS][NPY_MAXDIMS]; /* 0 where broadcast */
} dltcal__py_bcast;

/* Convert objs[0..n) by args[] and broadcast them. Returns 0, or -1 with
 * an exception (b is then already freed). */
int dltcal__py_broadcast(dltcal__py_bcast *b, int n, const dltcal__py_arg *args,
                         PyObject *const *objs);
void dltcal__py_bcast_free(dltcal__py_bcast *b);

/* Argument k's slice i (flat over the leading shape). */
static inline char *dltcal__py_at(const dltcal__py_bcast *b, int k, npy_intp i)
{
    char *p = (char *)PyArray_DATA(b->a[k]);
    if (b->whole[k])
        return p + i * b->slice[k];
    for (int d = b->ndim - 1; d >= 0; d--) {
        p += (i % b->dim[d]) * b->stride[k][d];
        i /= b->dim[d];
    }
    return p;
}

/* A new zeroed array of the leading shape of b (NULL: none) and trailing
 * shape tail[ntail], of record rec's dtype (-1: float64; -2: int32). */
PyObject *dltcal__py_new(const dltcal__py_bcast *b, int ntail, const npy_intp *tail,
                         int rec);

/* Record rec's dtype (borrowed), made at import from records.h. */
PyArray_Descr *dltcal__py_dtype(int rec);
int dltcal__py_records_init(PyObject *module);

/* obj as an array of record rec: C-contiguous, writable, of exactly its
 * dtype, n records (-1: any). Its data and count in *data, *count.
 * Returns 0, or -1 with TypeError or ValueError naming it. */
int dltcal__py_record_array(PyObject *obj, int rec, const char *name, npy_intp n,
                            void **data, npy_intp *count);

/* Copy the one record of obj (an array of record rec's dtype, any
 * layout, read-only too) into dst. Returns 0, or -1 with TypeError. */
int dltcal__py_record_copy(PyObject *obj, int rec, const char *name, void *dst);

/* An array that Python may read but not change: a view of a (steals it)
 * made read-only, whose WRITEABLE flag numpy will not set again (it would
 * on a itself, which owns its data). NULL (an exception) on failure. */
PyObject *dltcal__py_frozen(PyObject *a);

/* (outputs..., status, first failed index) as the functions return them:
 * steals the references of the n objects. */
PyObject *dltcal__py_result(int n, PyObject **outs, PyObject *status, npy_intp bad);

/* The module's methods by file. */
extern PyMethodDef dltcal__py_views_methods[];
extern PyMethodDef dltcal__py_rig_methods[];

#endif
