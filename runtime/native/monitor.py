"""Mirrors of monitor.c's structs: the monitor's fused samples (control.native_monitor binds them to a
Monitor's native state, `Monitor.native()`)."""

import ctypes

C_FILE = "monitor.c"
_P = ctypes.c_void_p


class MonitorStruct(ctypes.Structure):
    """armguard_mon: the residual detector's sample."""
    C_NAME = "armguard_mon"
    _fields_ = [(k, _P) for k in ("fc", "br", "r", "q_prev", "held", "scale")] + [("rule_on", ctypes.c_int)]


class MomentumMonitorStruct(ctypes.Structure):
    """armguard_monm: the momentum observer's sample."""
    C_NAME = "armguard_monm"
    _fields_ = ([(k, _P) for k in ("fc", "br", "f", "arg", "res", "iw", "w", "f_in", "a_obs", "p", "beta", "p0",
                                   "K", "integral", "r", "q_prev", "held", "scale")]
                + [("pb", ctypes.c_int)])


class MovingAverageStruct(ctypes.Structure):
    """armguard_ma: a prefilter.MovingAverage's arrays, and its count (the C copy of MovingAverage.k)."""
    C_NAME = "armguard_ma"
    _fields_ = [("m", ctypes.c_int), ("k", ctypes.c_long)] + [(k, _P) for k in ("ring", "sum", "out")]


class ResidualXStruct(ctypes.Structure):
    """armguard_monx: the residual detector's sample with the prefilter and/or the observer alongside."""
    C_NAME = "armguard_monx"
    _fields_ = ([("base", MonitorStruct), ("pre", _P)]
                + [(k, _P) for k in ("f", "arg", "res", "iw", "w", "f_in", "a_obs", "p", "beta", "p0", "K",
                                     "integral", "r_mom", "pre_mom")])


MIRRORS = (MonitorStruct, MomentumMonitorStruct, MovingAverageStruct, ResidualXStruct)
