"""One generated CasADi function called through ctypes: a checked path, an unchecked fast path, a batch path.

Buffers: every input has its own C buffer (`inputs[i]`, flat float64, column-major for matrices) and every
output too (`outputs[i]`), named from the manifest (`inputs.a_hat`, `outputs.tau_a`); `raw()` runs C on
whatever is in the buffers. `model.functions[name]` is shared by every user of the robot in the process (its
buffers are the checked calls' scratch); a caller that keeps state in the buffers between calls (a
controller's estimate and gains, an observer's terms) takes its own copy, `f.workspace()`. Ways in:

- ``f(*xs, out=None)``: checked. The argument count must match (a missing argument is named, never
  taken from the previous call), no argument may be None, every shape must match (the argument is named)
  and every entry must be finite (NaN anywhere, or +-inf outside the bound arguments `a_min`, `tau_max`,
  raises ValueError naming the argument). Returns new arrays, or writes into ``out``.
- ``f.fast(*xs, out=None)``: unchecked (only the argument count is checked). Inputs are written straight
  into the C buffers; with ``out`` (float64, contiguous; F-ordered for matrices) C writes straight into the
  caller's array (zero copies); without ``out`` it returns the function's own output buffers, overwritten
  by the next call. NaN passes through (the runtime's fault check sees it downstream).
- ``f.batch(*xs, out=None, threads=None)``: N states in one C loop. An argument is either (N, *shape) or one
  state's shape (the same for every call, not copied N times). Checked like ``f(...)``; returns (N, *shape).
  ``threads=k`` splits it over k threads (opt-in; the same results bit for bit).
- ``f.bind(*xs, out=...)``: a zero-copy call for a hot loop: C reads the caller's own arrays `xs` and writes
  the caller's `out` arrays; the returned no-argument callable runs C on whatever those arrays hold now
  (no copy in or out, no check; float64, contiguous, F-ordered for matrices, checked once at bind time).
- ``f.plan(N)``: a BatchPlan, the batch path on fixed buffers for a hot loop: fill ``plan.inputs[i]``
  ((N, *shape) arrays), call ``plan.run()`` (unchecked), read ``plan.outputs[j]`` ((N, *shape) views).

Not thread-safe: one set of buffers per CFunction (a workspace has its own); the threaded batch gives each of
its threads its own.
"""

from __future__ import annotations

import copy
import ctypes
from typing import TYPE_CHECKING

import numpy as np

from armguard.runtime.model.batch_call import BatchPath, batch_threads  # noqa: F401 (re-exported)
from armguard.runtime.model.call_slots import SLOTS, SlotPool, address, slot_pool  # noqa: F401 (re-exported)
from armguard.runtime.model.checked_call import ALLOW_INF, CheckedPath, count_msg
from armguard.runtime.native.calls import CheckedCall

if TYPE_CHECKING:
    from armguard.runtime.model.bound_calls import Bound



_addr = address


def _checked_entry(lib):
    """`armguard_checked` of the library, typed (None for a library built without it)."""
    fn = getattr(lib, "armguard_checked", None)
    if fn is not None and fn.argtypes is None:
        fn.restype, fn.argtypes = ctypes.c_int, [ctypes.c_void_p]
    return fn


class Buffers(list):
    """A function's input or output buffers: a list (``inputs[5]``) whose entries are also named from the
    manifest (``inputs.a_hat``). Each entry is a flat float64 array (column-major for a matrix)."""

    def __init__(self, arrays, names):
        super().__init__(arrays)
        self._index = {nm: i for i, nm in enumerate(names)}
        for nm, a in zip(names, arrays):
            if hasattr(list, nm):
                raise ValueError(f"buffer name {nm!r} is also a list attribute")
            self.__dict__[nm] = a            # a plain attribute: as cheap to read as a list index

    def __getattr__(self, name):
        try:
            return self[self._index[name]]
        except KeyError:
            raise AttributeError(f"no buffer named {name!r} (the function's are {', '.join(self._index)})") from None

    @property
    def names(self) -> list[str]:
        return list(self._index)


class CFunction(CheckedPath, BatchPath):
    """A generated function bound to preallocated buffers; see the module docstring for the three paths (the
    checked one in `checked_call.CheckedPath`, the batch in `batch_call.BatchPath`, the unchecked ones here).

    Attributes: name, sig (manifest entry), in_names, out_names, in_shapes, out_shapes ((rows, cols)),
    inputs, outputs (flat C buffers), raw (bound no-argument C call, returns the CasADi status).
    """

    def __init__(self, lib: ctypes.CDLL, sig: dict, slot: int | None = None):
        self.name = sig["name"]
        self.sig = sig
        fn = getattr(lib, self.name)
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_int]
        self._fn = fn
        work = getattr(lib, self.name + "_work")
        sz = [ctypes.c_longlong() for _ in range(4)]
        work.argtypes = [ctypes.POINTER(ctypes.c_longlong)] * 4
        work(*[ctypes.byref(s) for s in sz])
        self._sz_arg, self._sz_res, sz_iw, sz_w = (max(int(s.value), 1) for s in sz)
        self.in_names = [a["name"] for a in sig["inputs"]]
        self.out_names = [a["name"] for a in sig["outputs"]]
        self.in_shapes = [tuple(a["shape"]) for a in sig["inputs"]]
        self.out_shapes = [tuple(a["shape"]) for a in sig["outputs"]]
        self.n_in, self.n_out = len(self.in_shapes), len(self.out_shapes)
        self._vectors_only = all(c == 1 for _, c in self.in_shapes)
        self._sz_arg = max(self._sz_arg, self.n_in)
        self._sz_res = max(self._sz_res, self.n_out)
        self._sz_iw, self._sz_w = sz_iw, sz_w
        self.fn_address = ctypes.cast(fn, ctypes.c_void_p).value
        self._lib = lib
        self._batch = lib.armguard_batch
        self._batch.restype = ctypes.c_long
        self._batch.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int] + [ctypes.c_void_p] * 8 + [ctypes.c_long]
        self._batch_mt = lib.armguard_batch_threads
        self._batch_mt.restype = ctypes.c_long
        self._batch_mt.argtypes = ([ctypes.c_void_p, ctypes.c_int, ctypes.c_int] + [ctypes.c_void_p] * 4
                                   + [ctypes.c_longlong] * 4 + [ctypes.c_long, ctypes.c_int])
        self._sz_work = (self._sz_arg, self._sz_res, sz_iw, sz_w)
        self._alloc()

    def workspace(self) -> "CFunction":
        """The same function on buffers of its own: what a controller or monitor keeps its state in.

        The Model's own CFunction (``model.functions[name]``) is shared by everyone who uses that robot in the
        process, and its buffers are scratch for the checked calls; a caller that keeps values in the buffers
        between calls (an estimate, gains) takes a workspace. Same methods; its fast call slots go back to the
        library when it is garbage-collected."""
        ws = copy.copy(self)
        ws._alloc()
        return ws

    def _alloc(self) -> None:
        """This object's buffers, C pointer arrays and fast call slots (see `workspace`)."""
        # all inputs in one block, strict (finite) arguments first: one sum checks them all
        sizes = [r * c for r, c in self.in_shapes]
        order = sorted(range(self.n_in), key=lambda i: self.in_names[i] in ALLOW_INF)
        self._block = np.zeros(max(sum(sizes), 1))
        inputs = [None] * self.n_in
        off = 0
        for i in order:
            inputs[i] = self._block[off:off + sizes[i]]
            off += sizes[i]
        self.inputs = Buffers(inputs, self.in_names)
        self._n_strict = sum(sizes[i] for i in order if self.in_names[i] not in ALLOW_INF)
        self._strict = self._block[:self._n_strict]
        self._loose = [i for i in order if self.in_names[i] in ALLOW_INF]
        self._mv = [memoryview(b) for b in self.inputs]
        self.outputs = Buffers([np.zeros(r * c) for r, c in self.out_shapes], self.out_names)
        self._arg = (ctypes.c_void_p * self._sz_arg)(*[_addr(b) for b in self.inputs])
        self._res = (ctypes.c_void_p * self._sz_res)(*[_addr(b) for b in self.outputs])
        self._res_out = (ctypes.c_void_p * self._sz_res)(*[_addr(b) for b in self.outputs])
        self._out_bound = [None] * self.n_out          # caller arrays the out= slot writes into
        self._iw = np.zeros(max(self._sz_iw, 1), dtype=np.int64)
        self._w = np.zeros(max(self._sz_w, 1))
        self._args = (ctypes.addressof(self._arg), ctypes.addressof(self._res),
                      _addr(self._iw), _addr(self._w), 0)
        self._views = [self._view(b, s) for b, s in zip(self.outputs, self.out_shapes)]
        pool = slot_pool(self._lib)
        self.raw = pool.call(self._fn, self.fn_address, self._args[:4], self)
        self._raw_out = pool.call(self._fn, self.fn_address, (self._args[0], ctypes.addressof(self._res_out))
                                  + self._args[2:4], self)
        # batch: its own pointer arrays, so a batch call never disturbs the buffers of the single calls
        self._b_arg = (ctypes.c_void_p * self._sz_arg)()
        self._b_res = (ctypes.c_void_p * self._sz_res)()
        # the checked call's finiteness test, call and (one matrix output) row-major copy: one C call
        r0, c0 = self.out_shapes[0]
        self._rows = np.zeros((r0, c0)) if self.n_out == 1 and c0 > 1 else None
        self._chk = _checked_entry(self._lib)
        if self._chk is not None:
            self._chk_st = CheckedCall(f=self.fn_address, arg=self._args[0], res=self._args[1], iw=self._args[2],
                                w=self._args[3], block=_addr(self._block), n_strict=self._n_strict, n_all=sum(sizes),
                                out=_addr(self.outputs[0]), rows=None if self._rows is None else _addr(self._rows),
                                r=r0, c=c0)
            self._chk_addr = ctypes.addressof(self._chk_st)
        self._chk_call = None          # the checked call's trampoline, bound at the first checked call

    @property
    def library(self) -> ctypes.CDLL:
        """The loaded library this function lives in."""
        return self._lib

    @property
    def entry(self):
        """The generated function's own 5-argument C entry, typed for ctypes: entry(arg, res, iw, w, mem)."""
        return self._fn

    @property
    def sizes(self) -> tuple[int, int, int, int]:
        """(pointer slots of arg, of res, iw entries, w entries): what a caller with its own work arrays needs."""
        return self._sz_work

    @property
    def batch_entry(self):
        """`armguard_batch` of the library, typed (see `batch`)."""
        return self._batch

    @property
    def work(self) -> tuple[int, int, int, int]:
        """(arg, res, iw, w): the C addresses of this object's pointer arrays and work arrays, for a kernel
        that calls the generated function itself (`fn_address`) on this object's buffers."""
        return self._args[:4]

    def bind(self, *xs, out) -> "Bound":
        """A no-argument call of this function on the caller's arrays (see the module docstring)."""
        if len(xs) != self.n_in:
            raise TypeError(count_msg(self.name, self.in_names, len(xs)))
        outs = (out,) if self.n_out == 1 else tuple(out)
        if len(outs) != self.n_out:
            raise TypeError(f"{self.name}.bind(): out must be {self.n_out} arrays ({', '.join(self.out_names)})")

        def ok(a, shape, write):
            r, c = shape
            return (isinstance(a, np.ndarray) and a.dtype == np.float64 and a.size == r * c
                    and (a.flags.writeable or not write)
                    and (a.flags.f_contiguous and a.shape == (r, c) if c > 1 and a.ndim > 1 else a.flags.c_contiguous))

        for i, (x, sh) in enumerate(zip(xs, self.in_shapes)):
            if not ok(x, sh, False):
                raise ValueError(f"{self.name}.bind(): argument '{self.in_names[i]}' must be a contiguous float64 "
                                 f"array of {sh[0] * sh[1]} entries (F-ordered ({sh[0]}, {sh[1]}) for a matrix)")
        for j, (o, sh) in enumerate(zip(outs, self.out_shapes)):
            if not ok(o, sh, True):
                raise ValueError(f"{self.name}.bind(): out '{self.out_names[j]}' must be a writeable contiguous "
                                 f"float64 array of {sh[0] * sh[1]} entries (F-ordered for a matrix)")
        from armguard.runtime.model.bound_calls import Bound

        return Bound(self, xs, outs)

    @staticmethod
    def _view(buf, shape):
        r, c = shape
        return buf if c == 1 else buf.reshape(c, r).T   # column-major (r, c)

    # ------------------------------------------------------------------ unchecked fast path
    def _bind_out(self, j, o) -> bool:
        """Point output j of the out= slot at `o` when its layout is C's; False when it cannot be."""
        r, c = self.out_shapes[j]
        ok = (isinstance(o, np.ndarray) and o.dtype == np.float64 and o.size == r * c and o.flags.writeable
              and (o.flags.f_contiguous if c > 1 and o.ndim > 1 else o.flags.c_contiguous))
        if ok and c > 1 and o.ndim > 1:
            ok = o.shape == (r, c)
        if not ok:
            return False
        self._res_out[j] = _addr(o)
        self._out_bound[j] = o
        return True

    def fast(self, *xs, out=None):
        if len(xs) != self.n_in:
            raise TypeError(count_msg(self.name, self.in_names, len(xs)))
        mv = self._mv
        for i, x in enumerate(xs):
            try:
                mv[i][:] = x
            except (TypeError, ValueError, NotImplementedError):
                self.inputs[i][:] = np.reshape(x, -1) if np.ndim(x) > 1 else x
        if out is None:
            self._status(self.raw())
            return self._views[0] if self.n_out == 1 else self._views
        outs = (out,) if self.n_out == 1 else out
        bound = self._out_bound
        for j in range(self.n_out):
            if outs[j] is not bound[j] and not self._bind_out(j, outs[j]):
                break
        else:
            if self._raw_out():
                self._status(1)
            return out
        # an out array C cannot write into directly (e.g. C-ordered matrix): compute, then copy
        self._status(self.raw())
        for o, v in zip(outs, self._views):
            o[...] = v.reshape(o.shape)
        return out
