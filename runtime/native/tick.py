"""Mirror of tick.c's armguard_tk: the simulated loop's calm step (runtime/simulation/calm_steps.py binds it to
a run's controller, monitor, plant and recorder through their native() handles)."""

import ctypes

C_FILE = "tick.c"
_D = ctypes.c_void_p
_I = ctypes.c_int
_L = ctypes.c_long
MAXD = 16   # armguard.h ARMGUARD_MAXD: the delay line's longest length


class TickStruct(ctypes.Structure):
    """armguard_tk (pointers as addresses), the struct of `armguard_tick`."""
    C_NAME = "armguard_tk"
    _fields_ = ([("n", _I), ("pb", _I), ("nd", _I), ("L", _I), ("dt", ctypes.c_double),
                 ("sens", _D), ("sk", _L), ("zi", _L), ("sens_q", _D),
                 ("dq", _D * MAXD), ("dqd", _D * MAXD), ("dhead", _I),
                 ("ctrl", _D), ("ctrl_head", _D), ("adapt", _I),
                 ("mon", _D), ("mon_st", _D), ("br", _D),
                 ("fc_buf", _D)] + [(k, _I) for k in ("has_ref", "rule_on", "track_ng", "gain_every", "antimasking")]
                + [("samples", _L), ("t_prev", ctypes.c_double), ("freeze_lim", ctypes.c_double),
                   ("q_prev", _D), ("mask", _D), ("held", _D), ("tq", _D), ("tqd", _D), ("tqdd", _D)]
                + [(k, _D) for k in ("tau_a", "tau_d", "eps", "tau_cmd", "a_hat", "r", "r_mom", "ng", "thr")]
                + [("fr", _D), ("fr_in", _D), ("implicit", _L), ("x", _D),
                   ("rec", _D), ("rec_w", _I), ("has_mom", _I), ("has_ng", _I), ("t_meas", _D), ("rec_adapt", _D),
                   ("alog", _D), ("a_every", _L), ("meas", _D), ("pending", _I), ("k_pending", _L), ("code", _I)])


MIRRORS = (TickStruct,)
