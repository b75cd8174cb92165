"""Property-based fuzzing of the spec, scenario and thresholds loaders (hypothesis, derandomized).

Every generated input must end as a valid object or as armguard's InputError, never as another exception.
Inputs are valid files (planar2 spec, a short planar2 scenario, a planar2 thresholds file) with 1-4 entries
replaced by hostile values (NaN, inf, huge, negative, wrong types, deleted, whole tables swapped), unknown
keys added, or the file text truncated / corrupted.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

import pytest
from valid_inputs import SCENARIO, SPEC, calibration_data, deep, toml_dumps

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
        assert all(math.isfinite(x) for x in out.params())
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


# --- the same inputs through the CLI: `run`, `summary`, `urdf` (in-process armguard.cli.main) ---------------
# An exit status of 1 is an internal error (a bug); 2 must name the file and the field; 3 (environment) and
# 4 (a fault stopped the arm) are answers too. A valid scenario runs only if short (<= MAX_RUN_STEPS steps).

CLI_FUZZ = settings(max_examples=int(os.environ.get("ARMGUARD_CLI_FUZZ_EXAMPLES", "150")), deadline=None,
                    derandomize=not os.environ.get("ARMGUARD_CLI_FUZZ_RANDOM"), database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
MAX_RUN_STEPS = 600
# TOML-expressible values (no lone surrogates), weighted towards in-range ones so that more files get through
# the loader into the simulation; per-joint lists of planar2's length 2 and of arm3's 3
cli_chars = st.characters(max_codepoint=0xFFFF, blacklist_categories=("Cs",))     # JSON escapes of others: no TOML
cli_text = st.text(alphabet=cli_chars, max_size=10)
cli_scalar = st.one_of(nasty_float, st.integers(-(2**70), 2**70), st.booleans(), cli_text,
                       st.sampled_from(["", "arm3", "planar2", "nan", "fd", "stop", "cup", "none", "pulse"]))
cli_value = st.one_of(benign, benign, st.floats(0.0, 3.0), cli_scalar,
                      st.lists(st.one_of(benign, nasty_float), min_size=2, max_size=3),
                      st.lists(st.one_of(nasty_float, st.integers(-5, 5)), max_size=8),
                      st.lists(st.lists(nasty_float, max_size=3), max_size=3),
                      st.dictionaries(cli_text, cli_scalar, max_size=3), st.just(DELETE))
cli_extra = st.lists(st.tuples(st.text(alphabet=cli_chars, min_size=1, max_size=8), cli_scalar), max_size=1)


def _cli_changes(base):
    return st.lists(st.tuples(st.sampled_from(_paths(base)), cli_value), min_size=1, max_size=3)


def _leaf(d, path):
    for k in path:
        d = d[k]
    return d


def _scaled_changes(base):
    """Numbers of the valid file scaled (x 0, -1, 0.01, 3, 1e3, 1e9) or lists cut / grown: same types, values
    out of range or of the wrong length, so more of them reach the simulation."""
    nums = [p for p in _paths(base) if isinstance(_leaf(base, p), (int, float)) and not isinstance(_leaf(base, p),
                                                                                                   bool)]
    lists = [p for p in _paths(base) if isinstance(_leaf(base, p), list) and _leaf(base, p)
             and not isinstance(_leaf(base, p)[0], dict)]
    scale = st.tuples(st.sampled_from(nums), st.sampled_from([0.0, -1.0, 0.01, 3.0, 1e3, 1e9]))
    length = st.tuples(st.sampled_from(lists), st.sampled_from([0, 1, 3, 4]))

    def as_change(kind_item):
        kind, (path, x) = kind_item
        old = _leaf(base, path)
        if kind == "scale":
            return path, type(old)(old * x) if isinstance(old, int) and abs(old * x) < 2**62 else float(old) * x
        return path, (list(old) * 4)[:x]
    return st.lists(st.one_of(scale.map(lambda c: ("scale", c)), length.map(lambda c: ("len", c))).map(as_change),
                    min_size=1, max_size=2)

CUP = {"kind": "cup", "position": [0.4, 0.0], "stand_top": 0.3, "crush_force": 20.0, "stiffness": 2500.0}
EXTRA_TABLES = [{}, {"event": [{"shape": "pulse", "link": 2, "magnitude": 5.0, "start": 0.1}]},
                {"plant": {"payload": {"mass": 0.5, "com": [0.0, 0.0, 0.0]}, "sensors": {"q_noise": 1e-4},
                           "friction_scale_v": [1.2, 1.1], "seed": 3}},
                {"obstacle": [CUP]},
                {"obstacle": [{"kind": "soft", "center": [0.5, 0.0, 0.2], "region": "hand"},
                              {"kind": "free", "center": [0.5, 0.3, 0.0], "mass": 0.6}]},
                {"obstacle": [{"kind": "wall", "center": [1.0, 0, 0], "half_extents": [0.1] * 3}]},
                {"fault": [{"kind": "spike", "joint": 1, "start": 0.1, "magnitude": 0.01}]},
                {"reaction": {"kind": "reflex", "gain": [1.0, 1.0], "damping": 0.5}},
                {"calibration": {"skip": 0.1}, "controller": {"kind": "pdff", "initial": "nominal"}}]
ARM3_CUP = {"name": "cupfuzz", "robot": "arm3", "duration": 0.3, "control_dt": 0.001, "seed": 0,   # a whole base
            "trajectory": {"kind": "cup_path", "segment_time": 1.0, "start_delay": 0.1},
            "controller": {"kind": "adaptive", "initial": "nominal"}, "detector": {"kind": "residual"},
            "reaction": {"kind": "stop"},
            "obstacle": [{"kind": "cup", "crush_force": 20.0, "stiffness": 2500.0, "collapse": False},
                         {"kind": "cup", "position": [0.3, 0.2], "stand_top": 0.5}]}


def _cli(argv) -> tuple[int, str]:
    """(exit status, stderr) of armguard.cli.main(argv) in this process; an escaped exception is status 1."""
    import contextlib
    import io

    from armguard.cli import main

    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            code = main(argv)
        except SystemExit as e:         # argparse
            code = e.code if isinstance(e.code, int) else 2
        except BaseException as e:      # noqa: BLE001 - anything escaping main is an internal error here
            code = 1
            err.write(f"escaped: {type(e).__name__}: {e}")
    return code, err.getvalue()


def _check_cli(argv, files) -> int:
    code, err = _cli(argv)
    assert code in (0, 2, 3, 4), f"armguard {' '.join(argv)} -> {code}: {err}"
    if code == 2:
        last = [ln for ln in err.splitlines() if ln.startswith("armguard: error:")][-1]
        if "generated code" in last and "derive" in last:
            return code                 # a spec that was never derived: the message says which and what to run
        assert "field '" in last and any(str(f) in last for f in files), f"armguard {' '.join(argv)}: {last}"
    return code


def _short_enough(path) -> bool:
    """Is the scenario at `path` valid and short enough to simulate here? (invalid: the CLI says so, fast)."""
    from armguard.runtime.scenarios.scenario import load_scenario

    try:
        sc = load_scenario(path)
    except Exception:                   # noqa: BLE001 - the CLI call then reports it (2, or 1 = a bug)
        return True
    return sc.steps <= MAX_RUN_STEPS


@CLI_FUZZ
@given(data=st.data(), extra=cli_extra, tables=st.sampled_from(EXTRA_TABLES + ["arm3 cup"]))
def test_fuzz_cli_run_scenario(data, extra, tables):
    """A mutated short planar2 scenario (with one of EXTRA_TABLES: events, plant, obstacles, faults, reactions)
    or arm3 with cups (ARM3_CUP) through `armguard run`."""
    base = deep(ARM3_CUP) if tables == "arm3 cup" else {**deep(SCENARIO), **deep(tables)}
    how = data.draw(st.sampled_from(["any", "scaled"]))
    changes = data.draw(_cli_changes(base) if how == "any" else _scaled_changes(base))
    text = _toml(_mutate(base, changes, extra if how == "any" else []))
    if text is None:
        return
    path = _file(text, ".toml")
    if not _short_enough(path):
        return
    _check_cli(["run", "--scenario", str(path), "--out", str(WORK / f"run{_n[0]}")], [path])


@CLI_FUZZ
@given(data=st.data(), extra=cli_extra)
def test_fuzz_cli_spec(data, extra):
    """A mutated planar2 spec as the robot of `urdf` and `summary`, and as the plant of a short `run`."""
    how = data.draw(st.sampled_from(["any", "scaled"]))
    changes = data.draw(_cli_changes(SPEC) if how == "any" else _scaled_changes(SPEC))
    text = _toml(_mutate(SPEC, changes, extra if how == "any" else []))
    if text is None:
        return
    spec = _file(text, ".toml")
    _check_cli(["urdf", str(spec), "-o", str(WORK / f"u{_n[0]}.urdf")], [spec])
    _check_cli(["summary", str(spec)], [spec])
    sc = WORK / "short.toml"
    if not sc.exists():
        sc.write_text(toml_dumps(SCENARIO))
    _check_cli(["run", "planar2", "--scenario", str(sc), "--plant", str(spec), "--out", str(WORK / f"p{_n[0]}")],
               [spec, sc])
