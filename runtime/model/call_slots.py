"""The fast call slots of a loaded model library (`armguard_bind` / `armguard_call<k>`, runtime/native/csrc/calls.c):
a no-argument trampoline per slot, which ctypes calls ~4x faster than a generated function's 5-argument entry.
Split from cfunction.py; `CFunction`, `Bound` and the checked call take their slots here."""

from __future__ import annotations

import ctypes
import functools
import weakref

import numpy as np

from armguard.runtime.native.calls import SLOTS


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

