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
import functools
import math
import os
import weakref
from typing import TYPE_CHECKING

import numpy as np

from armguard.runtime.native.calls import SLOTS, CheckedCall

if TYPE_CHECKING:
    from armguard.runtime.model.cbound import BatchPlan, Bound

_F64 = np.dtype(np.float64)
ALLOW_INF = frozenset({"a_min", "tau_max"})   # bound arguments: +-inf means "no bound"; NaN is still refused


def _count_msg(name, names, got):
    missing = names[got:] if got < len(names) else []
    tail = f"; missing {', '.join(repr(m) for m in missing)}" if missing else f"; {got - len(names)} too many"
    return f"{name}() takes {len(names)} arguments ({', '.join(names)}), got {got}{tail}"


# Threads are opt-in (`threads=` or $ARMGUARD_THREADS). Measured on a 2-core host: two threads
# ran the Panda's momentum terms 1.4-1.6x faster from 3000 states on, and 0.6-0.8x as fast at 1000 states
# (starting and joining a thread costs 56-72 us here); at 10,000 states (`bench kernels`, rows batch_large /
# batch_threads, three runs) they gave 0.76-1.80x on the Panda, puma560 and ur5 and 0.42-1.59x on arm3 and
# planar2, whose kernels are too short to pay for a thread.
def _threads_arg(threads) -> int:
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ValueError(f"threads must be a positive integer, got {threads!r}")
    return int(threads)


def batch_threads() -> int:
    """The batch's default thread count: $ARMGUARD_THREADS when set (a positive integer), else 1."""
    env = os.environ.get("ARMGUARD_THREADS")
    if env is None or not env.strip():
        return 1
    try:
        return _threads_arg(int(env))
    except ValueError:
        msg = f"environment variable ARMGUARD_THREADS: must be a positive integer, got {env!r}"
        raise ValueError(msg) from None


def _addr(a: np.ndarray) -> int:
    return a.__array_interface__["data"][0]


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




class SlotPool:
    """The fast call slots of one loaded library (`armguard_bind` / `armguard_call<k>`): a no-argument
    trampoline per slot, ~4x cheaper to call from ctypes than the 5-argument CasADi entry. A slot is taken by a
    CFunction or Bound and given back when its owner is garbage-collected; with every slot taken, the call
    falls back to the 5-argument entry (same result, slower)."""

    def __init__(self, lib):
        self._lib, self._free = lib, list(range(SLOTS - 1, -1, -1))
        bind = lib.armguard_bind
        bind.argtypes = [ctypes.c_int] + [ctypes.c_void_p] * 5
        bind.restype = ctypes.c_int
        self._bind = bind

    @property
    def free(self) -> int:
        return len(self._free)

    def _give(self, k: int) -> None:
        self._free.append(k)

    def call(self, fn, fn_address: int, work, owner, fallback=None):
        """A no-argument callable running fn(arg, res, iw, w, 0) for work = (arg, res, iw, w) (addresses),
        returning the generated code's status; valid while `owner` lives. Without a free slot: `fallback`, or
        the 5-argument call."""
        while self._free:
            k = self._free.pop()
            if self._bind(k, fn_address, *work) == 0:
                call = self._lib[f"armguard_call{k}"]        # a new function object (not the CDLL's cached one)
                call.argtypes, call.restype = [], ctypes.c_int
                weakref.finalize(owner, self._give, k)
                return call
        if fallback is not None:
            return fallback
        arg, res, iw, w = work
        return functools.partial(fn, arg, res, iw, w, 0)


_POOLS: dict = {}    # id(library) -> SlotPool (a pool holds its library: loaded libraries stay loaded)


def slot_pool(lib) -> SlotPool:
    """The fast call slots of a loaded library (one pool per library in the process)."""
    pool = _POOLS.get(id(lib))
    if pool is None:
        pool = _POOLS[id(lib)] = SlotPool(lib)
    return pool


def address(a: np.ndarray) -> int:
    """The address of an array's first element (for a C struct or call that reads or writes it)."""
    return a.__array_interface__["data"][0]


class CFunction:
    """A generated function bound to preallocated buffers; see the module docstring for the three paths.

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
            raise TypeError(_count_msg(self.name, self.in_names, len(xs)))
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
        from armguard.runtime.model.cbound import Bound

        return Bound(self, xs, outs)

    @staticmethod
    def _view(buf, shape):
        r, c = shape
        return buf if c == 1 else buf.reshape(c, r).T   # column-major (r, c)

    # ------------------------------------------------------------------ checked path
    def _as_array(self, i, x) -> np.ndarray:
        nm = self.in_names[i]
        if type(x) is np.ndarray and x.dtype is _F64:
            return x
        if x is None:
            raise TypeError(f"{self.name}(): argument '{nm}' is None")
        try:
            a = np.asarray(x, dtype=float)
        except (TypeError, ValueError) as e:
            raise TypeError(f"{self.name}(): argument '{nm}' is not numeric ({e})") from None
        return a

    def leading_inputs(self, k: int) -> np.ndarray | None:
        """One writeable view over the buffers of inputs 0..k-1 when they lie back to back in the input block
        (None otherwise): a hot loop that fills them every call copies once (the controllers' state)."""
        base = self.inputs[0].__array_interface__["data"][0]
        off = 0
        for b in self.inputs[:k]:
            if b.__array_interface__["data"][0] != base + 8 * off:
                return None
            off += b.size
        start = (base - self._block.__array_interface__["data"][0]) // 8
        return self._block[start:start + off]

    def _shape_error(self, i, got, batch=False):
        r, c = self.in_shapes[i]
        want = f"({r},)" if c == 1 else f"({r}, {c})"
        if batch:
            want = f"{want} or (N, {want[1:]}"
        return ValueError(f"{self.name}(): argument '{self.in_names[i]}' must have shape {want}, got {got}")

    def _put(self, i, x) -> None:
        a = self._as_array(i, x)
        r, c = self.in_shapes[i]
        buf = self.inputs[i]
        if c == 1:
            sh = a.shape
            if sh == (r,):
                buf[:] = a
                return
            if sh == (r, 1) or (r == 1 and sh == ()):
                buf[:] = a.reshape(r)
                return
        elif a.shape == (r, c):
            buf.reshape(c, r)[:] = a.T
            return
        raise self._shape_error(i, a.shape)

    def _check_finite(self) -> None:
        if not math.isfinite(float(self._strict.sum())):
            for i, nm in enumerate(self.in_names):
                if nm not in ALLOW_INF and not np.isfinite(self.inputs[i]).all():
                    bad = np.flatnonzero(~np.isfinite(self.inputs[i]))
                    raise ValueError(f"{self.name}(): argument '{nm}' has non-finite entries at {bad.tolist()} "
                                     f"({self.inputs[i][bad[0]]}); use .fast() for the unchecked path")
        for i in self._loose:
            if np.isnan(self.inputs[i]).any():
                raise ValueError(f"{self.name}(): argument '{self.in_names[i]}' has NaN entries at "
                                 f"{np.flatnonzero(np.isnan(self.inputs[i])).tolist()}")

    def _checked_call(self):
        """The no-argument checked call (`armguard_checked` through a call slot), bound once."""
        chk = self._chk
        if chk is None:                   # a library without it: the test in Python, then the call
            def call():
                self._check_finite()
                return self.raw()
        else:
            adapter = ctypes.cast(self._lib.armguard_checked_slot, ctypes.c_void_p).value
            call = slot_pool(self._lib).call(None, adapter, (self._chk_addr, None, None, None), self,
                                             fallback=functools.partial(chk, self._chk_addr))
        self._chk_call = call
        return call

    def _status(self, rc):
        if rc:
            raise RuntimeError(f"{self.name}: the generated code returned status {rc}")

    def __call__(self, *xs, out=None):
        if len(xs) != self.n_in:
            raise TypeError(_count_msg(self.name, self.in_names, len(xs)))
        if self._vectors_only:
            # memoryview assignment takes exactly a float64 vector of the buffer's length (format "d", one
            # dimension; strided is fine) and raises on anything else, which then goes through _put
            try:
                for m, x in zip(self._mv, xs):
                    m[:] = x
            except (TypeError, ValueError, NotImplementedError):
                for i, x in enumerate(xs):
                    self._put(i, x)
        else:
            for i, x in enumerate(xs):
                self._put(i, x)
        rc = (self._chk_call or self._checked_call())()      # the finiteness test and the call, in C
        if rc:
            if rc < 0:
                self._check_finite()       # names the argument and the entries
                raise ValueError(f"{self.name}(): a non-finite argument")
            self._status(rc)
        if out is None:
            if self._rows is not None:
                return self._rows.copy()
            if self.n_out == 1:
                return self._views[0].copy()
            return tuple(v.copy() for v in self._views)
        outs = (out,) if self.n_out == 1 else out
        if not isinstance(outs, (tuple, list)) or len(outs) != self.n_out:
            raise TypeError(f"{self.name}(): out must be a tuple of {self.n_out} arrays ({', '.join(self.out_names)})")
        for j, (o, v) in enumerate(zip(outs, self._views)):
            if o is None:
                continue
            if not isinstance(o, np.ndarray) or o.dtype != np.float64 or o.size != v.size or not o.flags.writeable:
                raise ValueError(f"{self.name}(): out '{self.out_names[j]}' must be a writeable float64 array "
                                 f"of shape {v.shape}")
            if o.shape == v.shape:
                o[...] = v
            elif o.ndim == 1 or o.shape == v.shape + (1,):
                o[...] = v.reshape(o.shape)
            else:
                raise ValueError(f"{self.name}(): out '{self.out_names[j]}' must have shape {v.shape}, got {o.shape}")
        return out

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
            raise TypeError(_count_msg(self.name, self.in_names, len(xs)))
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

    # ------------------------------------------------------------------ batch path
    def plan(self, N: int) -> "BatchPlan":
        """The batch path bound once to fixed buffers of N states (see BatchPlan)."""
        from armguard.runtime.model.cbound import BatchPlan

        return BatchPlan(self, N)

    def batch(self, *xs, out=None, check=True, threads=None):
        """N states in one C loop: each argument (N, *shape) or one state's shape; returns (N, *out shape).

        threads: the loop split over this many threads, contiguous chunks of states (the same results bit for
        bit); None: `batch_threads()` ($ARMGUARD_THREADS, else 1)."""
        if len(xs) != self.n_in:
            raise TypeError(_count_msg(self.name, self.in_names, len(xs)))
        nt = batch_threads() if threads is None else _threads_arg(threads)
        arrs, steps, N = [], [], None
        for i, x in enumerate(xs):
            a = self._as_array(i, x)
            r, c = self.in_shapes[i]
            one = (r,) if c == 1 else (r, c)
            single = {one} | ({(r, 1)} if c == 1 else set()) | ({()} if r * c == 1 else set())
            if a.shape in single:
                a = np.ascontiguousarray(a.reshape(one).T if c > 1 else a.reshape(r))
                steps.append(0)
            elif a.ndim >= 1 and a.shape[1:] in single:
                if N is not None and a.shape[0] != N:
                    raise ValueError(f"{self.name}(): argument '{self.in_names[i]}' has {a.shape[0]} states, "
                                     f"the others {N}")
                N = a.shape[0]
                a = np.ascontiguousarray(a.reshape(N, r, c).transpose(0, 2, 1) if c > 1 else a.reshape(N, r))
                steps.append(r * c)
            else:
                raise self._shape_error(i, a.shape, batch=True)
            if check:
                bad = np.isnan(a) if self.in_names[i] in ALLOW_INF else ~np.isfinite(a)
                if bad.any():
                    raise ValueError(f"{self.name}(): argument '{self.in_names[i]}' has non-finite entries "
                                     f"(first at flat index {int(np.flatnonzero(bad)[0])})")
            arrs.append(a)
        N = 1 if N is None else N
        if out is None:
            outs = [np.empty((N, c, r)) for r, c in self.out_shapes]
            views = [o.transpose(0, 2, 1) if c > 1 else o.reshape(N, r) for o, (r, c) in zip(outs, self.out_shapes)]
        else:
            views = [out] if self.n_out == 1 else list(out)
            outs = []
            for j, (v, (r, c)) in enumerate(zip(views, self.out_shapes)):
                want = (N, r) if c == 1 else (N, r, c)
                raw = v if c == 1 else (v.transpose(0, 2, 1) if isinstance(v, np.ndarray) and v.ndim == 3 else None)
                if (not isinstance(v, np.ndarray) or v.shape != want or v.dtype != np.float64 or raw is None
                        or not raw.flags.c_contiguous or not v.flags.writeable):
                    raise ValueError(f"{self.name}.batch(): out '{self.out_names[j]}' must be a writeable float64 "
                                     f"array of shape {want}" + ("" if c == 1 else ", column-major per state "
                                                                 "(np.empty((N, c, r)).transpose(0, 2, 1))"))
                outs.append(raw)
        in_base = (ctypes.c_void_p * self.n_in)(*[_addr(a) for a in arrs])
        in_step = (ctypes.c_longlong * self.n_in)(*steps)
        out_base = (ctypes.c_void_p * self.n_out)(*[_addr(o) for o in outs])
        out_step = (ctypes.c_longlong * self.n_out)(*[r * c for r, c in self.out_shapes])
        if nt > 1 and N > 1:
            rc = self._batch_mt(self.fn_address, self.n_in, self.n_out, in_base, in_step, out_base, out_step,
                                *self._sz_work, N, nt)
            if rc < 0:
                raise MemoryError(f"{self.name}.batch(): no memory for the work arrays of {nt} threads")
        else:
            rc = self._batch(self.fn_address, self.n_in, self.n_out, in_base, in_step, out_base, out_step,
                             self._b_arg, self._b_res, self._args[2], self._args[3], N)
        if rc:
            raise RuntimeError(f"{self.name}: the generated code failed on state {rc - 1}")
        if out is not None:
            return out
        return views[0] if self.n_out == 1 else tuple(views)
