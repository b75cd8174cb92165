"""Mirror of faults.c's armguard_fc: one FaultCheck's state for `armguard_faultcheck`
(control.faultcheck.FaultCheck owns the arrays it points into)."""

import ctypes

C_FILE = "faults.c"
_D = ctypes.POINTER(ctypes.c_double)


class FaultCheckStruct(ctypes.Structure):
    """armguard_fc (pointers as addresses)."""
    C_NAME = "armguard_fc"
    _fields_ = ([("n", ctypes.c_int), ("pb", ctypes.c_int), ("buf", _D), ("mid", _D), ("half", _D), ("acc", _D),
                ("anchor", ctypes.c_double), ("anchored", ctypes.c_int), ("window", ctypes.c_double),
                ("cmax", ctypes.c_double), ("changed_at", _D), ("qdes_at", _D), ("stuck_lim", ctypes.c_double),
                ("stuck_travel", ctypes.c_double), ("tracking_max", ctypes.c_double), ("cand_at", _D),
                ("fc_idx", ctypes.POINTER(ctypes.c_int)), ("stuck_torque", ctypes.c_double),
                ("hold_lim", ctypes.c_double)]
                + [(k, ctypes.c_void_p) for k in ("g", "g_arg", "g_res", "g_iw", "g_w", "g_q", "g_a", "g_out")])


MIRRORS = (FaultCheckStruct,)
