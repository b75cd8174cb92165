"""Mirrors of controller.c's armguard_ctrl (the adaptive controller's C step) and armguard_pl (the projection
onto the friction bounds); control.controllers owns the arrays they point into."""

import ctypes

C_FILE = "controller.c"


class CtrlStepStruct(ctypes.Structure):
    """armguard_ctrl (pointers as addresses)."""
    C_NAME = "armguard_ctrl"
    _fields_ = ([(k, ctypes.c_int) for k in ("n", "has_pr", "ls_hold")]
                + [(k, ctypes.c_void_p) for k in ("f", "arg", "res", "iw", "w", "q", "adapt", "a_hat", "a_next",
                                                  "tau_cmd", "qbuf", "tbuf")]
                + [(k, ctypes.c_int) for k in ("E", "Lq", "Lt", "pb")] + [("tick", ctypes.c_long)])


class ProjectStruct(ctypes.Structure):
    """armguard_pl (pointers as addresses)."""
    C_NAME = "armguard_pl"
    _fields_ = [("pb", ctypes.c_int), ("max_iter", ctypes.c_int)] + [
        (k, ctypes.c_void_p) for k in ("a", "lower", "P", "a0")]


MIRRORS = (CtrlStepStruct, ProjectStruct)
