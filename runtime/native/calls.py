"""Mirror of calls.c's armguard_chk: one CFunction's checked call (the finiteness test, the call and the
row-major copy of a matrix output), read by `armguard_checked`."""

import ctypes

C_FILE = "calls.c"
SLOTS = 64   # armguard_call0 .. armguard_call63 (calls.c ARMGUARD_SLOTS)


class CheckedCall(ctypes.Structure):
    """armguard_chk."""
    C_NAME = "armguard_chk"
    _fields_ = ([(k, ctypes.c_void_p) for k in ("f", "arg", "res", "iw", "w", "block")]
                + [("n_strict", ctypes.c_long), ("n_all", ctypes.c_long), ("out", ctypes.c_void_p),
                   ("rows", ctypes.c_void_p), ("r", ctypes.c_long), ("c", ctypes.c_long)])


MIRRORS = (CheckedCall,)
