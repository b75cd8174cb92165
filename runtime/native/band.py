"""Mirror of band.c's armguard_br: the monitor's threshold step with the reversal band
(control.detectors.BandRuleC owns the arrays it points into)."""

import ctypes

C_FILE = "band.c"
MAXN = 64   # armguard.h ARMGUARD_MAXN: the joints band.c's scratch holds


class BandRuleStruct(ctypes.Structure):
    """armguard_br (pointers as addresses)."""
    C_NAME = "armguard_br"
    _fields_ = ([(k, ctypes.c_int) for k in ("n", "has_band", "has_scale", "has_suspect")]
                + [(k, ctypes.c_void_p) for k in ("mu", "thr0", "suspect0", "a_hat", "fc_idx")]
                + [(k, ctypes.c_double) for k in ("v_w", "stick", "v_stick", "w_stick", "margin", "pers",
                                                   "suspect_s", "tol")]
                + [(k, ctypes.c_void_p) for k in ("held", "held_s", "dev", "thr", "over")]
                + [("hmax", ctypes.c_double), ("detected", ctypes.c_int), ("suspicious", ctypes.c_int)])


MIRRORS = (BandRuleStruct,)
