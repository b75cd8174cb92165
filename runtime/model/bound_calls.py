"""The zero-copy forms of a generated function's call (split from cfunction.py): `Bound`, what
`CFunction.bind` returns (C reads and writes the caller's own arrays), and `BatchPlan`, what `CFunction.plan`
returns (N states in one C loop on buffers allocated once)."""

from __future__ import annotations

import ctypes
from typing import TYPE_CHECKING

import numpy as np

from armguard.runtime.model.call_slots import address as _addr
from armguard.runtime.model.call_slots import slot_pool

if TYPE_CHECKING:
    from armguard.runtime.model.cfunction import CFunction


class Bound:
    """`CFunction.bind`'s result: call it (no arguments) to run C on the bound arrays; RuntimeError when the
    generated code reports a failure. Holds references to the arrays (their memory must stay put).

    `raw` is the C entry itself, without the Python method around it: `raw()` returns the generated code's
    status (0 = success) and the caller checks it. It is the cheapest call from Python (bench kernels row
    python_bound_raw)."""

    def __init__(self, f: "CFunction", xs, outs):
        self.f, self.inputs, self.outputs = f, xs, outs
        sz_arg, sz_res, sz_iw, sz_w = f.sizes
        self._arg = (ctypes.c_void_p * sz_arg)(*[_addr(x) for x in xs])
        self._res = (ctypes.c_void_p * sz_res)(*[_addr(o) for o in outs])
        self._iw, self._w = np.zeros(sz_iw, dtype=np.int64), np.zeros(sz_w)
        self._call = slot_pool(f.library).call(f.entry, f.fn_address,
                                            (ctypes.addressof(self._arg), ctypes.addressof(self._res),
                                             _addr(self._iw), _addr(self._w)), self)
        self.raw = self._call

    def __call__(self) -> None:
        if self._call():
            raise RuntimeError(f"{self.f.name}: the generated code returned a failure status")


class BatchPlan:
    """N states of one generated function in one C loop, on buffers allocated once (no per-call checks or
    allocations: the hot-loop form of ``CFunction.batch``).

    inputs[i]: (N, rows) for vectors, (N, rows, cols) for matrices (written by the caller, float64);
    outputs[j]: (N, rows) or (N, rows, cols) views of C-written column-major buffers; run() -> None, raises
    RuntimeError if the generated code reports a failure. NaN passes through (unchecked path).
    """

    def __init__(self, f: "CFunction", N: int):
        self.f, self.N = f, int(N)
        N = self.N
        # raw_inputs / raw_outputs: the C-side buffers, (N, cols, rows) = column-major per state
        self.raw_inputs = [np.zeros((N, c, r)) for r, c in f.in_shapes]
        self.inputs = [a.reshape(N, r) if c == 1 else a.transpose(0, 2, 1)
                       for a, (r, c) in zip(self.raw_inputs, f.in_shapes)]
        self.raw_outputs = [np.zeros((N, c, r)) for r, c in f.out_shapes]
        self.outputs = [o.reshape(N, r) if c == 1 else o.transpose(0, 2, 1)
                        for o, (r, c) in zip(self.raw_outputs, f.out_shapes)]
        self._in_base = (ctypes.c_void_p * f.n_in)(*[_addr(a) for a in self.raw_inputs])
        self._in_step = (ctypes.c_longlong * f.n_in)(*[r * c for r, c in f.in_shapes])
        self._out_base = (ctypes.c_void_p * f.n_out)(*[_addr(o) for o in self.raw_outputs])
        self._out_step = (ctypes.c_longlong * f.n_out)(*[r * c for r, c in f.out_shapes])
        sz_arg, sz_res, sz_iw, sz_w = f.sizes
        self._b_arg = (ctypes.c_void_p * sz_arg)()
        self._b_res = (ctypes.c_void_p * sz_res)()
        self._iw = np.zeros(sz_iw, dtype=np.int64)
        self._w = np.zeros(sz_w)
        self._call = f.batch_entry
        self._args = (f.fn_address, f.n_in, f.n_out, self._in_base, self._in_step, self._out_base, self._out_step,
                      self._b_arg, self._b_res, _addr(self._iw), _addr(self._w), N)

    def run(self) -> None:
        rc = self._call(*self._args)
        if rc:
            raise RuntimeError(f"{self.f.name}: the generated code failed on state {rc - 1}")
