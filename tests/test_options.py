"""The run's options (runtime/control/options.py): one home for every default of the [controller], [detector] and
[reaction] tables. The scenario loader, the Monitor and the CLIs resolve to the dataclass defaults, and a default
changed in the dataclass source changes what `armguard run` and `armguard replay` use."""

import dataclasses
import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from armguard.errors import InputError
from armguard.runtime.control import options as O
from armguard.runtime.control.options import (
    ControllerOptions,
    DetectorOptions,
    MonitorOptions,
    ReactionOptions,
    paper_k,
)
from armguard.runtime.control.tables import as_table
from armguard.runtime.scenarios.scenario import SCHEMA, Scenario, ScenarioError, load_scenario
from support import ROOT

D = DetectorOptions()

# MonitorOptions field -> (DetectorOptions field, factor from the table's unit to the Monitor's)
SHARED = {"persistence_s": ("persistence_ms", 1e-3), "arm_after_s": ("arm_after_s", 1.0),
          "arm_settle_rate": ("arm_settle_rate", 1.0), "arm_settle_max_s": ("arm_settle_max_s", 1.0),
          "antimasking": ("antimasking", 1), "freeze_hold_s": ("freeze_hold_ms", 1e-3),
          "reversal_band": ("reversal_band", 1), "reversal_velocity": ("reversal_velocity", 1.0),
          "stick_band": ("stick_band", 1.0), "stick_velocity": ("stick_velocity", 1.0),
          "stick_width": ("stick_width", 1.0), "friction_margin": ("friction_margin", 1.0),
          "reference_lag_s": ("reference_lag_s", 1.0), "inertia_scaling": ("inertia_scaling", 1),
          "noise_adapt_s": ("noise_adapt_s", 1.0), "noise_max_scale": ("noise_max_scale", 1.0),
          "observer_gain": ("observer_gain", 1.0), "observer_model": ("momentum_model", None),
          "prefilter_s": ("prefilter_ms", 1e-3)}


def _scaled(v, f):
    return v if v is None or f is None or isinstance(v, (bool, str)) else v * f


SCENARIO = """
name = "opts"
robot = "arm3"
duration = 1.3
seed = 2
[trajectory]
kind = "waypoints"
points = [[0.0, 0.3, -0.4], [0.4, 0.6, -0.2]]
segment_time = 1.2
start_delay = 0.1
[controller]
initial = "nominal"
[detector]
kind = "residual"
k = 12.0
[reaction]
kind = "none"
[[event]]
shape = "step"
link = 3
magnitude = 60.0
start = 1.0
"""


def _write(tmp_path, text=SCENARIO, name="opts.toml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def test_the_loader_resolves_absent_fields_to_the_dataclass_defaults(tmp_path):
    sc = load_scenario(_write(tmp_path))
    assert sc.controller == ControllerOptions(initial="nominal")
    assert sc.detector == DetectorOptions(kind="residual", k=12.0)
    assert sc.reaction == ReactionOptions(kind="none")
    assert SCHEMA["detector"].keys() == {f.name for f in dataclasses.fields(DetectorOptions)}


def test_the_monitor_defaults_are_the_detector_defaults():
    """Every MonitorOptions field a [detector] table also sets defaults to DetectorOptions' value (in s), and the
    conversion of DetectorOptions() at a 1 ms period gives those same values (k: the paper's 4, 3, 3)."""
    m, conv = MonitorOptions(), D.monitor_options(1e-3, 3)
    for mf, (df, f) in SHARED.items():
        want = _scaled(getattr(D, df), f)
        assert getattr(m, mf) == pytest.approx(want) if isinstance(want, float) else getattr(m, mf) == want, mf
        assert getattr(conv, mf) == (pytest.approx(want) if isinstance(want, float) else want), mf
    assert conv.detector == D.kind and np.array_equal(conv.k, paper_k(3)) and conv.dt0 == 1e-3
    assert conv.k_suspect is None and conv.suspect_s == pytest.approx(conv.persistence_s)   # off by default
    on = DetectorOptions(antimasking=True).monitor_options(1e-3, 3)
    assert on.k_suspect == D.k_suspect


def test_the_cli_defaults_are_the_detector_defaults():
    from armguard.cli import build_parser

    a = build_parser().parse_args(["replay", "x.csv", "--robot", "arm3", "--out", "o"])
    assert (a.persistence_ms, a.observer_gain, a.arm_after, a.prefilter_ms) == (
        D.persistence_ms, D.observer_gain, D.arm_after_s, D.prefilter_ms)


def test_step_rounding_of_the_conversion():
    o = DetectorOptions(persistence_ms=2.4, freeze_hold_ms=10.0, arm_after_s=0.0104, suspect_ms=0.1)
    m = o.monitor_options(2e-3, 2, kind="momentum", kd=[1.0, 2.0])
    assert m.persistence_s == pytest.approx(2e-3) and m.freeze_hold_s == pytest.approx(10e-3)
    assert m.arm_after_s == pytest.approx(10e-3) and m.suspect_s == pytest.approx(2e-3)   # at least one step
    assert m.detector == "momentum" and m.kd == [1.0, 2.0]
    assert DetectorOptions(persistence_ms=0.1).monitor_options(1e-3, 2).persistence_s == pytest.approx(1e-3)


@pytest.mark.parametrize("table, field, value, says", [
    ("detector", "persistance_ms", 5.0, "unknown field"),
    ("detector", "observer_gain", "fast", "wrong type"),
    ("detector", "momentum_model", "magic", "must be one of"),
    ("controller", "gamma_mode", "diagonal", "must be one of"),
    ("controller", "adapt", 1, "wrong type"),
    ("reaction", "damping", [0.1, "x", 0.1], "must be a finite number"),
    ("reaction", "gain", True, "must not be a boolean"),
])
def test_bad_option_tables_are_refused_with_file_and_field(tmp_path, table, field, value, says):
    v = json.dumps(value) if not isinstance(value, bool) else str(value).lower()
    p = _write(tmp_path, SCENARIO.replace(f"[{table}]\n", f"[{table}]\n{field} = {v}\n"))
    with pytest.raises(ScenarioError) as e:
        load_scenario(p)
    assert str(e.value.path) == str(p) and e.value.field.startswith(f"{table}.{field}") and says in e.value.problem
    assert isinstance(e.value, InputError)


def test_a_bad_option_is_exit_status_2_on_the_cli(tmp_path, capsys):
    from armguard.cli import main

    p = _write(tmp_path, SCENARIO.replace("[reaction]\n", "[reaction]\ndelay_ms = -3.0\n"))
    assert main(["run", "--scenario", str(p), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert str(p) in err and "reaction.delay_ms" in err
    assert not (tmp_path / "out").exists()


def test_replace_and_construction_take_dicts(tmp_path):
    sc = load_scenario(_write(tmp_path))
    s2 = sc.replace(detector={"persistence_ms": 8.0, "observer_gain": [40.0, 40.0, 30.0]}, reaction={"kind": "none"})
    assert s2.detector == dataclasses.replace(sc.detector, persistence_ms=8.0, observer_gain=(40.0, 40.0, 30.0))
    assert s2.reaction.kind == "none" and sc.detector.persistence_ms == D.persistence_ms
    assert as_table(s2.detector) == {"k": 12.0, "persistence_ms": 8.0, "observer_gain": [40.0, 40.0, 30.0]}
    with pytest.raises(ScenarioError, match="unknown field"):
        sc.replace(controller={"gain": 1.0})
    with pytest.raises(ScenarioError, match="must be >= 0"):
        sc.replace(detector={"persistence_ms": -1.0})
    fresh = dataclasses.replace(sc, controller={"kind": "pdff"})       # a whole table: the others default
    assert fresh.controller == ControllerOptions(kind="pdff")
    direct = Scenario(name="d", robot="arm3", duration=1.0, control_dt=1e-3, seed=0, trajectory={"kind": "fourier"},
                      controller={}, detector={"kind": "momentum"}, reaction={}, plant={})
    assert direct.detector == DetectorOptions(kind="momentum") and direct.controller == ControllerOptions()
    with pytest.raises(TypeError):
        dataclasses.replace(sc, reaction="stop")


def test_docs_page_lists_every_field_with_its_default():
    """docs/scenarios.md holds the tables `tables.markdown` makes from the dataclasses (fields, defaults, units)."""
    from armguard.runtime.control.tables import markdown

    text = (ROOT / "docs" / "scenarios.md").read_text()
    for name, cls in O.TABLES.items():
        assert markdown(cls, name) in text, f"docs/scenarios.md: the [{name}] table is out of date"


_PATCHED_RUN = """
import json, sys, importlib.util, pathlib
path, out = sys.argv[1], sys.argv[2]
name = "armguard.runtime.control.options"
src = pathlib.Path(path).read_text()
new = src.replace('persistence_ms: float = option(5.0,', 'persistence_ms: float = option(25.0,')
new = new.replace('delay_ms: float = option(0.0,', 'delay_ms: float = option(7.0,')
assert new.count('option(25.0,') == 1 and new.count('option(7.0,') == 1
mod = importlib.util.module_from_spec(importlib.util.spec_from_loader(name, loader=None, origin=path))
mod.__file__ = path
sys.modules[name] = mod
exec(compile(new, path, "exec"), mod.__dict__)
from armguard.cli import build_parser, main
from armguard.runtime.control.options import MonitorOptions
a = build_parser().parse_args(["replay", "x.csv", "--robot", "arm3", "--out", "o"])
rc = main(["run", "--scenario", sys.argv[3], "--out", out])
print(json.dumps({"rc": rc, "replay_persistence_ms": a.persistence_ms, "monitor_persistence_s":
                  MonitorOptions().persistence_s}))
"""


def _run_cli(tmp_path, scenario, out, patched):
    if patched:
        cmd = [sys.executable, "-c", _PATCHED_RUN, O.__file__, str(out), str(scenario)]
    else:
        cmd = [sys.executable, "-m", "armguard", "run", "--scenario", str(scenario), "--out", str(out)]
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    return json.loads((out / "summary.json").read_text()), p.stdout


def test_a_default_changed_in_the_dataclass_changes_the_cli_run(tmp_path):
    """The literal defaults of persistence_ms (5 ms) and delay_ms (0 ms) are edited in the dataclass source only:
    the run's detection comes 20 ms later, its reaction reports the 7 ms delay, replay's flag and the Monitor's
    own default follow."""
    sc = _write(tmp_path)
    base, _ = _run_cli(tmp_path, sc, tmp_path / "base", patched=False)
    new, stdout = _run_cli(tmp_path, sc, tmp_path / "new", patched=True)
    info = json.loads(stdout.strip().splitlines()[-1])
    assert info["rc"] == 0 and info["replay_persistence_ms"] == 25.0
    assert info["monitor_persistence_s"] == pytest.approx(25e-3)
    assert base["detected"] and new["detected"] and not base["false_alarm"]
    assert new["t_detect_s"] - base["t_detect_s"] == pytest.approx(20e-3, abs=1.5e-3)
    assert base["reaction"]["delay_ms"] == 0.0 and new["reaction"]["delay_ms"] == pytest.approx(7.0)
