"""Mirror of adaptation.c's armguard_cp: composite adaptation's filter state
(control.composite.FilteredPrediction owns the arrays it points into)."""

import ctypes

C_FILE = "adaptation.c"
_D = ctypes.c_void_p


class CompositeStruct(ctypes.Structure):
    """armguard_cp (pointers as addresses)."""
    C_NAME = "armguard_cp"
    _fields_ = [(k, ctypes.c_int) for k in ("n", "pb", "E", "m", "Lq", "Lt")] + \
               [(k, ctypes.c_double) for k in ("h", "dt", "alpha", "cv", "v_stick")] + \
               [(k, _D) for k in ("fv", "fc", "qbuf", "tbuf", "Q", "QD", "QDD", "R", "p1", "w2", "n1", "n2", "t1",
                                  "t2", "s1", "s2", "W", "valid", "tau", "vs", "Yp", "Yn")] + [("first", ctypes.c_int)]


MIRRORS = (CompositeStruct,)
