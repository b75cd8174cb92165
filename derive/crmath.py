"""Correctly rounded sin, cos and tanh for the stacked regressor: the same bits on every host.

NumPy's float64 transcendental loops are chosen at import time by the CPU (SIMD dispatch: tanh differs in
the last bit between the AVX2 loop and the baseline one, sin/cos have AVX-512 loops), and the C library's
are chosen by the CPU too (glibc's FMA variants). The arithmetic the regressor does besides them (+, -, *,
/, x**2) is IEEE-754 correctly rounded, the same bits whatever the loop. So evaluating sin, cos and tanh in
mpmath (pure integer arithmetic, 113 bits, then rounded once to the nearest double) makes the whole stacked
regressor W bit-identical on every host, for a given NumPy version (whose PCG64 stream and uniform
transform draw the states).

Cost: 10-25 us a value; W of the Panda takes 3 n N = 5 292 of them (0.05-0.13 s measured).
"""

from __future__ import annotations

import mpmath
import numpy as np

PREC_BITS = 113


def _elementwise(fn):
    def apply(x):
        arr = np.asarray(x, dtype=float)
        with mpmath.workprec(PREC_BITS):
            out = [float(fn(mpmath.mpf(float(v)))) for v in arr.ravel()]
        res = np.array(out, dtype=float).reshape(arr.shape)
        return res if res.shape else float(res)

    apply.__name__ = fn.__name__
    return apply


sin = _elementwise(mpmath.sin)
cos = _elementwise(mpmath.cos)
tanh = _elementwise(mpmath.tanh)

# the lambdify namespace: these names replace NumPy's, every other name falls through to NumPy
MODULE = {"sin": sin, "cos": cos, "tanh": tanh}
