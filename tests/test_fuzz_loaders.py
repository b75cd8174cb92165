"""Issue 10: property-based fuzzing of the spec, scenario and thresholds loaders (hypothesis, derandomized).

Every generated input must end as a valid object or as armguard's InputError, never as another exception.
Inputs are valid files (planar2 spec, a short planar2 scenario, a planar2 thresholds file) with 1-4 entries
replaced by hostile values (NaN, inf, huge, negative, wrong types, deleted, whole tables swapped), unknown
keys added, or the file text truncated / corrupted.
"""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path

import pytest
from badinputs import SCENARIO, SPEC, calibration_data, deep, toml_dumps

from armguard.errors import InputError

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

FUZZ = settings(max_examples=200, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
WORK = Path(tempfile.mkdtemp(prefix="armguard-fuzz-"))
DELETE = "<delete>"

nasty_float = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                        st.sampled_from([0.0, -0.0, -1.0, 1e-300, 1e300, 90.0, 360.0, 1e20, -1e9, 2e7, 6.3]))
scalar = st.one_of(nasty_float, st.integers(-(2**70), 2**70), st.booleans(),
                   st.text(max_size=12), st.sampled_from(["", "../../evil", "arm3", "planar2", "nan", "fd"]))
benign = st.one_of(st.floats(0.05, 1.5), st.integers(1, 3))     # in range for most fields: reach valid objects
value = st.one_of(benign, scalar, st.lists(st.one_of(nasty_float, st.integers(-5, 5)), max_size=8),
                  st.lists(st.lists(nasty_float, max_size=3), max_size=3),
                  st.dictionaries(st.text(max_size=6), scalar, max_size=3), st.just(DELETE))


def _paths(d, prefix=()):
    """Every key / index path of a nested dict-and-list structure (tables, lists and leaves)."""
    out = []
    items = d.items() if isinstance(d, dict) else enumerate(d) if isinstance(d, list) else ()
    for k, v in items:
        out.append(prefix + (k,))
        out += _paths(v, prefix + (k,))
    return out


def _mutate(base, changes, extra):
    d = deep(base)
    for path, v in changes:
        try:
            cur = d
            for k in path[:-1]:
                cur = cur[k]
            if v == DELETE:
                del cur[path[-1]]
            else:
                cur[path[-1]] = v
        except (KeyError, IndexError, TypeError):
            pass                      # an earlier change removed this path
    for k, v in extra:
        if v != DELETE:
            d[k] = v
    return d


def _changes(base):
    return st.lists(st.tuples(st.sampled_from(_paths(base)), value), min_size=1, max_size=4)


extra_keys = st.lists(st.tuples(st.text(min_size=1, max_size=8), scalar), max_size=1)
_n = [0]


def _file(text: str | bytes, suffix: str) -> Path:
    _n[0] += 1
    p = WORK / f"f{_n[0]}{suffix}"
    p.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass"))
    return p


def _must_be_input_error_or_valid(load, path):
    try:
        return load(path)
    except InputError as e:
        assert "\n" not in str(e) and e.field, str(e)
        return None


def _toml(d):
    try:
        return toml_dumps(d)
    except TypeError:             # a value the writer cannot express (e.g. None): not a TOML input
        return None


@FUZZ
@given(changes=_changes(SPEC), extra=extra_keys)
def test_fuzz_spec_loader(changes, extra):
    from armguard.derive.spec import RobotSpec, load_spec

    text = _toml(_mutate(SPEC, changes, extra))
    if text is None:
        return
    out = _must_be_input_error_or_valid(load_spec, _file(text, ".toml"))
    if out is not None:
        assert isinstance(out, RobotSpec) and 1 <= out.n <= 20
        assert all(math.isfinite(x) for x in out.true_params())
        assert all(lk.mass > 0 and abs(lk.alpha) <= 2 * math.pi + 1e-9 for lk in out.links)


@FUZZ
@given(changes=_changes(SCENARIO), extra=extra_keys,
       tables=st.sampled_from([{}, {"event": [{"shape": "pulse", "link": 1, "magnitude": 5.0, "start": 0.1}]},
                               {"plant": {"payload": {"mass": 0.5}, "sensors": {"q_noise": 1e-4}}},
                               {"obstacle": [{"kind": "wall", "center": [1.0, 0, 0], "half_extents": [0.1] * 3}]}]))
def test_fuzz_scenario_loader(changes, extra, tables):
    from armguard.runtime.scenarios.scenario import Scenario, load_scenario

    base = {**deep(SCENARIO), **deep(tables)}
    text = _toml(_mutate(base, [(p, v) for p, v in changes], extra))
    if text is None:
        return
    out = _must_be_input_error_or_valid(load_scenario, _file(text, ".toml"))
    if out is not None:
        assert isinstance(out, Scenario) and 0 < out.control_dt <= 0.01 and 1 <= out.steps <= 2e7
        assert all(ev["start"] < out.duration for ev in out.events)


@pytest.fixture(scope="module")
def planar2():
    from armguard.runtime import load_model

    return load_model("planar2")


@FUZZ
@given(changes=_changes(calibration_data()), extra=extra_keys)
def test_fuzz_thresholds_loader(planar2, changes, extra):
    from armguard.runtime.control.calibration import Calibration, load_calibration

    d = _mutate(calibration_data(), changes, extra)
    path = _file(json.dumps(d), ".json")
    out = _must_be_input_error_or_valid(
        lambda p: load_calibration(p, planar2, detector="residual", controller="adaptive"), path)
    if out is not None:
        assert isinstance(out, Calibration) and len(out.sigma) == planar2.n
        assert all(math.isfinite(s) and s > 0 for s in out.sigma) and all(math.isfinite(m) for m in out.mu)
        assert out.noise_gain is None or all(math.isfinite(g) and g > 0 for g in out.noise_gain)


@FUZZ
@given(which=st.sampled_from(["spec", "scenario", "thresholds"]), cut=st.floats(0.0, 1.0),
       junk=st.binary(max_size=40))
def test_fuzz_corrupted_files(planar2, which, cut, junk):
    """The valid file truncated at a random point and/or followed by random bytes."""
    from armguard.derive.spec import load_spec
    from armguard.runtime.control.calibration import load_calibration
    from armguard.runtime.scenarios.scenario import load_scenario

    text = {"spec": toml_dumps(SPEC), "scenario": toml_dumps(SCENARIO),
            "thresholds": json.dumps(calibration_data())}[which].encode()
    data = text[: int(len(text) * cut)] + junk
    load = {"spec": load_spec, "scenario": load_scenario,
            "thresholds": lambda p: load_calibration(p, planar2, detector="residual", controller="adaptive")}[which]
    _must_be_input_error_or_valid(load, _file(data, ".json" if which == "thresholds" else ".toml"))
