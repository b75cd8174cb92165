"""Where armguard keeps files outside the package (stdlib only): the user cache.

cache_dir(): $ARMGUARD_CACHE, else $XDG_CACHE_HOME/armguard, else ~/.cache/armguard. The compile cache
(runtime/model/compile.py) keeps its libraries there, and `armguard derive` writes a shipped robot's generated
code under <cache>/generated/ when the package is installed (derive/spec.py).
"""

from __future__ import annotations

import os
from pathlib import Path


def cache_dir() -> Path:
    """The user cache folder (not created here)."""
    if os.environ.get("ARMGUARD_CACHE"):
        return Path(os.environ["ARMGUARD_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "armguard"
