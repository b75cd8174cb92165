"""The hand-written C of runtime/native/: its ctypes mirrors against the C's own layout table, the refusal of a
library whose layout differs from a mirror, and the cache key's dependence on the C files' content."""

from __future__ import annotations

import ctypes

import pytest

from armguard.runtime import native
from armguard.runtime.model import compile as CO
from armguard.runtime.model.compiled import load_model
from armguard.runtime.native import layout as LY
from armguard.runtime.native.band import BandRuleStruct
from armguard.runtime.native.plant import FrictionStruct


@pytest.fixture(scope="module")
def lib():
    return load_model("planar2").lib


def test_every_mirror_matches_its_c_struct(lib):
    c = LY.c_layout(lib)
    assert c is not None
    assert LY.differences(c, LY.mirrors()) == []
    # the table covers every mirror, every field, and nothing else
    assert set(c) == {s.C_NAME for s in LY.mirrors()}
    for s in LY.mirrors():
        assert set(c[s.C_NAME]) == set(LY.py_layout(s))
    assert c["armguard_friction"]["in"] == LY.py_layout(FrictionStruct)["in"]


def _mirror(name, fields, c_name):
    return type(name, (ctypes.Structure,), {"C_NAME": c_name, "_fields_": fields})


def test_a_planted_mismatch_is_refused(lib):
    f = list(BandRuleStruct._fields_)
    i, j = [k for k, (nm, _) in enumerate(f) if nm in ("v_w", "stick")]
    f[i], f[j] = f[j], f[i]                        # two doubles swapped: same size, wrong offsets
    swapped = _mirror("SwappedBR", f, "armguard_br")
    with pytest.raises(LY.LayoutError, match=r"armguard_br: field 'stick': C has offset \d+, size 8; the mirror "
                                             r"SwappedBR has offset \d+"):
        LY.check(lib, [swapped])
    retyped = _mirror("RetypedBR", [(nm, ctypes.c_float if nm == "pers" else t) for nm, t in BandRuleStruct._fields_],
                      "armguard_br")
    with pytest.raises(LY.LayoutError, match=r"field 'pers'.*size 8.*size 4"):
        LY.check(lib, [retyped])
    short = _mirror("ShortBR", BandRuleStruct._fields_[:-1], "armguard_br")
    with pytest.raises(LY.LayoutError, match=r"field 'suspicious' is in the C struct but not in the mirror ShortBR"):
        LY.check(lib, [short])
    extra = _mirror("ExtraBR", BandRuleStruct._fields_ + [("per_joint", ctypes.c_void_p)], "armguard_br")
    with pytest.raises(LY.LayoutError, match=r"field 'per_joint' is in the mirror ExtraBR but not in the C"):
        LY.check(lib, [extra])
    LY.check(lib, [BandRuleStruct])                 # the real mirror passes


def test_load_refuses_a_library_whose_mirror_differs(monkeypatch, lib):
    """The loader runs the check: a stale mirror stops the load with the struct and field named."""
    from armguard.runtime.native import band

    f = list(BandRuleStruct._fields_)
    f[0], f[1] = f[1], f[0]
    monkeypatch.setattr(band, "MIRRORS", (_mirror("StaleBR", [("has_band", ctypes.c_int), ("n", ctypes.c_int)]
                                                  + f[2:], "armguard_br"),))
    from armguard.runtime.model.compiled import load_spec, model_files
    src = model_files(load_spec("planar2"), None)[0]
    with pytest.raises(LY.LayoutError, match=r"armguard_br: field 'has_band'"):
        CO.load_library(src, "planar2")


def test_the_cache_key_includes_the_c_source(monkeypatch):
    cc = CO.find_compiler()
    k0 = CO.cache_key(b"generated", cc)
    real = native.read
    monkeypatch.setattr(native, "read", lambda name: real(name) + ("/* changed */\n" if name == "band.c" else ""))
    assert CO.cache_key(b"generated", cc) != k0


def test_the_threshold_rule_exists_once_in_c():
    """One persistence step (rule.c), called by the band rule and by the replay's momentum kernel."""
    rule = native.read("rule.c")
    assert "static double armguard_rule_hold(" in rule
    for f in ("band.c", "observer.c"):
        text = native.read(f)
        assert "armguard_rule_hold(" in text and "+ dt : 0.0" not in text and "held[i] + h" not in text
