# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""The C library's tables as the module sees them: lens models, parameter
names, the records' numpy dtypes (python/records.h: each dtype's layout is
the C struct's), the reports made of those records, and the one rule by
which arguments become arrays."""
import numbers
from collections.abc import Mapping

from . import _dltcal
from ._errors import InvalidError, UnsupportedError, raise_status

# {name: numpy dtype} of every C struct the module hands over; the tests
# build their ctypes calls on the same dtypes.
DTYPES = dict(_dltcal.dtypes)

LENSMODELS = {name: (value, n) for value, name, n in _dltcal.lensmodels()}
LENSMODEL_NAMES = {value: name for name, (value, _n) in LENSMODELS.items()}
PARAMS = tuple(_dltcal.param_names())
SKEW = PARAMS.index("skew")
MAX_CAMERAS = _dltcal.MAX_CAMERAS


def lensmodel(name, what="lensmodel"):
    """(value, nparams) of the lens model named name (mrcal's names)."""
    if not isinstance(name, str):
        raise TypeError("%s: expected a string such as 'LENSMODEL_OPENCV5', got %s"
                        % (what, type(name).__name__))
    if name not in LENSMODELS:
        raise_status(UnsupportedError.status, "%s %r (dltcal supports %s)" % (what, name, ", ".join(LENSMODELS)))
    return LENSMODELS[name]


def floats(a, name, tail, leading=False):
    """a as a C-contiguous float64 array by the module's rule (binding.c):
    float64, float32 or integers of 16 bits or more, not masked; its last
    dimensions tail (-1: any size), with leading dimensions if leading."""
    return _dltcal.floats(a, name, tuple(tail), leading)


def count(x, name, limit=2 ** 31):
    """x as an int: a whole number (not a bool) from 0 to below limit (the
    C field's range: 2^31 for an int); else InvalidError naming it."""
    if type(x) is int and 0 <= x < limit:  # the common case, without the ABC's check
        return x
    if not isinstance(x, numbers.Integral) or isinstance(x, bool) or not 0 <= x < limit:
        raise InvalidError("%s: expected an integer >= 0 and below %s, got %r"
                           % (name, "2^31" if limit == 2 ** 31 else "2^64", x))
    return int(x)


def real(x, name, lo=0.0, hi=float("inf")):
    """x as a float: a real number (not a bool) with lo <= x < hi; else
    InvalidError naming it."""
    if type(x) is float and lo <= x < hi:
        return x
    if not isinstance(x, numbers.Real) or isinstance(x, bool) or not lo <= x < hi:
        raise InvalidError("%s: expected a number >= %g and below %g, got %r" % (name, lo, hi, x))
    return float(x)


def _read_only(a):
    """a, or a view of it, that cannot be made writeable again (numpy lets
    an array that owns its data be, not a view of a read-only one)."""
    if a.flags.writeable or a.base is None:
        a.flags.writeable = False
        return a.view()
    return a


class Report(Mapping):
    """What a call measured: a read-only mapping from field name to value,
    over one C record (a scalar per field) or an array of them (an array
    of the records' shape per field).

    Its fields are the C struct's (dltcal_report, dltcal_lens_report,
    dltcal_triangulation, ...: see the function that returns it); a field
    of one record is a Python int or float, or an array for the fields
    that are arrays in C (singular, sigma, cov). dict(report) copies it;
    report.record is the numpy record (structured) array itself. Some
    reports are computed when first read (the pinhole DLT's, for small
    inputs: the call runs again with the report, which changes nothing of
    its result)."""

    __slots__ = ("_rec", "_make", "_extra")

    def __init__(self, record=None, make=None, extra=None):
        self._rec = None if record is None else _read_only(record)
        self._make = make
        self._extra = extra or {}

    @property
    def record(self):
        """The numpy structured array of the C records (read-only)."""
        if self._rec is None:
            self._rec = _read_only(self._make())
            self._make = None
        return self._rec

    def _names(self):
        return [n for n in self.record.dtype.names if n[0] != "_"]

    def __getitem__(self, key):
        if key in self._extra:
            return self._extra[key]
        if not isinstance(key, str) or key[:1] == "_" or key not in self.record.dtype.names:
            raise KeyError(key)
        value = self.record[key]
        return value.item() if value.ndim == 0 else value

    def __iter__(self):
        names = self._names()
        yield from names
        yield from (k for k in self._extra if k not in names)

    def __len__(self):
        return len(set(self._names()) | set(self._extra))

    def __contains__(self, key):
        return key in self._extra or (isinstance(key, str) and key[:1] != "_" and
                                      key in self.record.dtype.names)

    def __repr__(self):
        if self.record.ndim:
            return "dltcal.Report(%s records: %s)" % (
                "x".join(map(str, self.record.shape)), ", ".join(self._names()))
        return "dltcal.Report(%r)" % (dict(self),)
