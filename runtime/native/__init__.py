"""armguard's hand-written C and its ctypes mirrors, one module per C file (stdlib only).

`csrc/` holds the C: `armguard.h` (the shared declarations) and one `.c` per concept, compiled as one
translation unit (`unity.c`, the order of `C_FILES`) into every model library beside the generated code
(runtime/model/compile.py; the cache key includes the content of every file here). Each Python module of this
package owns one C file and the ctypes mirrors of its structs:

  calls.py       calls.c       the generated functions' timing, batch, bound and checked calls (armguard_chk)
  rule.c                       the threshold rule's persistence step, shared by band.c and observer.c
  observer.py    observer.c    De Luca's observer recursion and the replay's momentum kernel
  faults.py      faults.c      one sample's fault checks (armguard_fc)
  adaptation.py  adaptation.c  composite adaptation's filtered sample and RLS step (armguard_cp)
  band.py        band.c        the monitor's threshold step with the reversal band (armguard_br)
  monitor.py     monitor.c     the monitor's fused samples (armguard_mon, _monm, _ma, _monx)
  controller.py  controller.c  the adaptive controller's C step and the projection (armguard_ctrl, armguard_pl)
  plant.py       plant.c       the simulated plant's sensor sample and friction (armguard_sensor, _friction)
  tick.py        tick.c        the simulated loop's calm step (armguard_tk)
  layout.py      layout.c      sizeof / offsetof of every mirrored struct, compared with the mirrors at load
"""

from __future__ import annotations

import hashlib
from importlib import resources

# the unity build's order: a file may use what the files before it define
C_FILES = ("calls.c", "rule.c", "observer.c", "faults.c", "adaptation.c", "band.c", "monitor.c", "controller.c",
           "plant.c", "tick.c", "layout.c")
HEADERS = ("armguard.h",)


def read(name: str) -> str:
    """The text of one file of csrc/ (installed as package data)."""
    return resources.files(__package__).joinpath("csrc", name).read_text(encoding="utf-8")


def unity() -> str:
    """unity.c: every C file included in `C_FILES` order (compiled beside armguard.h and the files)."""
    return "".join(f'#include "{f}"\n' for f in C_FILES)


def sources() -> dict[str, str]:
    """file name -> text of every file the build writes into its folder (the headers, the C files, unity.c)."""
    out = {f: read(f) for f in HEADERS + C_FILES}
    out["unity.c"] = unity()
    return out


def digest() -> bytes:
    """The content of every file of the build, names included: part of the library cache's key."""
    h = hashlib.sha256()
    for name, text in sources().items():
        h.update(name.encode() + b"\0" + text.encode() + b"\0")
    return h.digest()


def calls_source() -> str:
    """armguard.h and calls.c as one file: the call paths alone (the timing loop a reference build needs)."""
    return read("armguard.h") + read("calls.c").replace('#include "armguard.h"', "")
