"""Mirrors of plant.c's armguard_sensor (sim.sensors.Sensors's C sample) and armguard_friction
(sim.plant_native's C friction command); the simulator owns the arrays they point into."""

import ctypes

C_FILE = "plant.c"
_D = ctypes.c_void_p


class SensorStruct(ctypes.Structure):
    """armguard_sensor (pointers as addresses)."""
    C_NAME = "armguard_sensor"
    _fields_ = [("n", ctypes.c_int), ("has_noise", ctypes.c_int), ("has_step", ctypes.c_int),
                ("q_noise", ctypes.c_double), ("step", ctypes.c_double), ("dt", ctypes.c_double),
                ("q", _D), ("z", _D), ("q_prev", _D), ("ring", _D)]


class FrictionStruct(ctypes.Structure):
    """armguard_friction (pointers as addresses; C's field `in` is `in_` here, a Python keyword)."""
    C_NAME = "armguard_friction"
    C_FIELDS = {"in_": "in"}
    _fields_ = [("n", ctypes.c_int), ("stiff_possible", ctypes.c_int), ("inv_eps", ctypes.c_double),
                ("fv", _D), ("fc", _D), ("v_implicit", _D), ("viscous_stiff", _D), ("in_", _D), ("out", _D),
                ("motor", _D), ("motor_cur", _D)]


MIRRORS = (SensorStruct, FrictionStruct)
