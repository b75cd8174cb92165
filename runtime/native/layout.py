"""The layout check: every ctypes mirror of this package against the C library's own layout table
(layout.c `armguard_layout`: each mirrored struct's sizeof and each field's offsetof and sizeof).

`check(lib)` runs when a model library is loaded (runtime/model/compiled.py) and raises `LayoutError` naming the
struct and the field when a mirror differs from its C (a field added, moved, retyped or renamed on one side
only), so a stale mirror never writes a pointer into the wrong field. A library without the table (built
elsewhere, without the hand-written C) has no mirrored kernels to check.
"""

from __future__ import annotations

import ctypes

from armguard.runtime.native import adaptation, band, calls, controller, faults, monitor, plant, tick

MODULES = (calls, faults, adaptation, band, monitor, controller, plant, tick)


class LayoutError(RuntimeError):
    """A ctypes mirror whose layout differs from the C struct it mirrors."""
    exit_code = 3


class _Entry(ctypes.Structure):
    _fields_ = [("type", ctypes.c_char_p), ("field", ctypes.c_char_p), ("offset", ctypes.c_long),
                ("size", ctypes.c_long)]


def mirrors() -> tuple:
    """Every ctypes struct of the package that mirrors a C struct."""
    return tuple(s for m in MODULES for s in m.MIRRORS)


def c_layout(lib) -> dict[str, dict[str, tuple[int, int]]] | None:
    """struct -> {field: (offset, size)} ("" -> (0, sizeof)) from the library's table; None without one."""
    try:
        n = ctypes.c_long.in_dll(lib, "armguard_layout_n").value
        table = (_Entry * n).in_dll(lib, "armguard_layout")
    except ValueError:
        return None
    out: dict[str, dict[str, tuple[int, int]]] = {}
    for e in table:
        out.setdefault(e.type.decode(), {})[e.field.decode()] = (int(e.offset), int(e.size))
    return out


def py_layout(s) -> dict[str, tuple[int, int]]:
    """{C field name: (offset, size)} ("" -> (0, sizeof)) of one ctypes mirror."""
    ren = getattr(s, "C_FIELDS", {})
    out = {"": (0, ctypes.sizeof(s))}
    for f in s._fields_:
        d = getattr(s, f[0])
        out[ren.get(f[0], f[0])] = (d.offset, d.size)
    return out


def differences(c: dict, structs) -> list[str]:
    """What differs between the C table `c` and the mirrors `structs` (empty: every layout matches)."""
    bad = []
    for s in structs:
        name, want = s.C_NAME, py_layout(s)
        got = c.get(name)
        if got is None:
            bad.append(f"{name}: not in the library's layout table (mirror {s.__module__}.{s.__name__})")
            continue
        for fld in sorted(set(want) | set(got), key=lambda k: (k != "", k)):
            what = "sizeof" if fld == "" else f"field {fld!r}"
            if fld not in got:
                bad.append(f"{name}: {what} is in the mirror {s.__name__} but not in the C layout table")
            elif fld not in want:
                bad.append(f"{name}: {what} is in the C struct but not in the mirror {s.__name__}")
            elif got[fld] != want[fld]:
                (co, cs), (po, ps) = got[fld], want[fld]
                bad.append(f"{name}: {what}: C has offset {co}, size {cs}; the mirror {s.__name__} has offset {po}, "
                           f"size {ps}" if fld else f"{name}: sizeof is {cs} in C, {ps} in the mirror {s.__name__}")
    return bad


def check(lib, structs=None, where: str = "") -> None:
    """Raise LayoutError when a mirror (default: all of them) differs from the library's C layout."""
    c = c_layout(lib)
    if c is None:
        return
    bad = differences(c, mirrors() if structs is None else structs)
    if bad:
        raise LayoutError(f"{where or 'model library'}: the C structs and their ctypes mirrors (runtime/native/) "
                          "differ; rebuild after changing both sides:\n  " + "\n  ".join(bad))
