"""The checked call of a generated function (`CFunction.__call__`, split from cfunction.py): the argument count,
shapes and finiteness checked (the finiteness test and the call in one C call, `armguard_checked`), new arrays
or the caller's `out` returned. A mixin of `CFunction`, on its buffers."""

from __future__ import annotations

import ctypes
import functools
import math

import numpy as np

from armguard.runtime.model.call_slots import slot_pool

_F64 = np.dtype(np.float64)
ALLOW_INF = frozenset({"a_min", "tau_max"})   # bound arguments: +-inf means "no bound"; NaN is still refused


def count_msg(name, names, got):
    """The error of a call with the wrong argument count, naming the missing ones."""
    missing = names[got:] if got < len(names) else []
    tail = f"; missing {', '.join(repr(m) for m in missing)}" if missing else f"; {got - len(names)} too many"
    return f"{name}() takes {len(names)} arguments ({', '.join(names)}), got {got}{tail}"


class CheckedPath:
    """`CFunction`'s checked path (see cfunction's module docstring): ``f(*xs, out=None)``."""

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
            raise TypeError(count_msg(self.name, self.in_names, len(xs)))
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
