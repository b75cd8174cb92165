"""The batch path of a generated function (`CFunction.batch`, `CFunction.plan`, split from cfunction.py): N states
in one C loop (`armguard_batch`), optionally on several threads (`armguard_batch_threads`). A mixin of
`CFunction`."""

from __future__ import annotations

import ctypes
import os
from typing import TYPE_CHECKING

import numpy as np

from armguard.runtime.model.call_slots import address as _addr
from armguard.runtime.model.checked_call import ALLOW_INF, count_msg

if TYPE_CHECKING:
    from armguard.runtime.model.bound_calls import BatchPlan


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


class BatchPath:
    """`CFunction`'s batch path (see cfunction's module docstring)."""

    def plan(self, N: int) -> "BatchPlan":
        """The batch path bound once to fixed buffers of N states (see BatchPlan)."""
        from armguard.runtime.model.bound_calls import BatchPlan

        return BatchPlan(self, N)

    def batch(self, *xs, out=None, check=True, threads=None):
        """N states in one C loop: each argument (N, *shape) or one state's shape; returns (N, *out shape).

        threads: the loop split over this many threads, contiguous chunks of states (the same results bit for
        bit); None: `batch_threads()` ($ARMGUARD_THREADS, else 1)."""
        if len(xs) != self.n_in:
            raise TypeError(count_msg(self.name, self.in_names, len(xs)))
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
