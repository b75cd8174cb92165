"""Every input surface refuses bad input with one line naming the file, the field and the reason.

One parametrised test per row of CASES (category, id, what to break, expected field, a word of the message),
so the count in the README table is the number of tests here. Loaders are called directly; CLI cases call
`armguard.cli.main([...])` in-process and check the exit status (2 input, 3 environment) and the one-line
message on stderr. `python tests/test_bad_inputs.py` prints the README table (cases per category).
"""

from __future__ import annotations

import json
import os
import shutil
import sys
from collections import Counter
from pathlib import Path

import pytest
from badinputs import (
    CAL_CASES,
    CAL_FILE_CASES,
    MANIFEST_CASES,
    SCENARIO_CASES,
    SCENARIO_FILE_CASES,
    SPEC_CASES,
    SPEC_FILE_CASES,
)
from valid_inputs import SCENARIO, SPEC, calibration_data, deep, toml_dumps

from armguard.errors import InputError
from support import ROOT


# --- CLI paths and commands (in-process main; exit code, field in the one-line message) ---------------
def _cli_cases():
    return [
        ("run --out is a file", "out_file", 2, "--out"),
        ("run --out is the current folder", "out_cwd", 2, "--out"),
        ("run --out is a parent of the current folder", "out_parent", 2, "--out"),
        ("run --out is a foreign non-empty folder", "out_foreign", 2, "not an armguard output"),
        ("run --out under a file", "out_under_file", 2, "--out"),
        ("run --out is a symbolic link", "out_symlink", 2, "symbolic link"),
        ("run --out locked by a live run", "out_locked", 2, "another run"),
        ("run --thresholds missing", "thr_missing", 2, "cannot read"),
        ("run --thresholds of another detector", "thr_detector", 2, "detector"),
        ("run initial=calibrated without --thresholds", "no_thr", 2, "controller.initial"),
        ("run --scenario missing", "sc_missing", 2, "no shipped scenario"),
        ("run robot path traversal", "robot_evil", 2, "not a robot name"),
        ("derive two robots with one --out", "derive_two", 2, "exactly one robot"),
        ("derive --out a foreign folder", "derive_foreign", 2, "not an armguard output"),
        ("derive robot ''", "derive_empty", 2, "empty robot name"),
        ("derive spec named ../../evil", "derive_evil", 2, "identifier"),
        ("calibrate --out is a folder", "cal_dir", 2, "is a folder"),
        ("params of a missing run", "params_missing", 2, "summary.json"),
        ("urdf of an unknown robot", "urdf_unknown", 2, "no shipped robot"),
    ]


ENV_CASES = [   # (id, env changes, exit code, word)
    ("CC with an unclosed quote", {"CC": 'gcc "-O2'}, 3, "CC"),
    ("CC only spaces", {"CC": "   "}, 3, "names no command"),
    ("CC not on PATH", {"CC": "no-such-compiler-xyz"}, 3, "not on PATH"),
    ("ARMGUARD_CACHE is a file", {"ARMGUARD_CACHE": "FILE"}, 3, "not a folder"),
    ("ARMGUARD_CACHE under a file (cannot be made)", {"ARMGUARD_CACHE": "FILE/sub"}, 3, "cannot be created"),
    ("ARMGUARD_CACHE read-only", {"ARMGUARD_CACHE": "RO"}, 3, "not writable"),
]

API_CASES = [   # (id, constructor kwargs, field)
    ("ForceEvent link 0", ("ForceEvent", {"link": 0, "magnitude": 1.0}), "link"),
    ("ForceEvent link float", ("ForceEvent", {"link": 1.5, "magnitude": 1.0}), "link"),
    ("ForceEvent magnitude nan", ("ForceEvent", {"link": 1, "magnitude": float("nan")}), "magnitude"),
    ("ForceEvent magnitude None", ("ForceEvent", {"link": 1, "magnitude": None}), "magnitude"),
    ("ForceEvent direction zero", ("ForceEvent", {"link": 1, "magnitude": 1.0, "direction": (0, 0, 0)}),
     "direction"),
    ("ForceEvent direction 2 entries", ("ForceEvent", {"link": 1, "magnitude": 1.0, "direction": (1, 0)}),
     "direction"),
    ("ForceEvent point inf", ("ForceEvent", {"link": 1, "magnitude": 1.0, "point": (0, float("inf"), 0)}),
     "point[1]"),
    ("ForceEvent start negative", ("ForceEvent", {"link": 1, "magnitude": 1.0, "start": -1.0}), "start"),
    ("ForceEvent duration 0", ("ForceEvent", {"link": 1, "magnitude": 1.0, "duration": 0.0}), "duration"),
    ("ForceEvent hold nan", ("ForceEvent", {"link": 1, "magnitude": 1.0, "hold": float("nan")}), "hold"),
    ("ForceEvent shape unknown", ("ForceEvent", {"link": 1, "magnitude": 1.0, "shape": "square"}), "shape"),
    ("SensorModel q_noise negative", ("SensorModel", {"q_noise": -1.0}), "q_noise"),
    ("SensorModel qd_noise nan", ("SensorModel", {"qd_noise": float("nan")}), "qd_noise"),
    ("SensorModel counts_per_rev 0", ("SensorModel", {"counts_per_rev": 0}), "counts_per_rev"),
    ("SensorModel delay_steps -1", ("SensorModel", {"delay_steps": -1}), "delay_steps"),
    ("SensorModel velocity unknown", ("SensorModel", {"velocity": "kalman"}), "velocity"),
    ("SensorModel seed negative", ("SensorModel", {"seed": -1}), "seed"),
]

CASES = ([("spec", *c) for c in SPEC_CASES] + [("spec file", *c) for c in SPEC_FILE_CASES]
         + [("scenario", *c) for c in SCENARIO_CASES] + [("scenario file", *c) for c in SCENARIO_FILE_CASES]
         + [("thresholds", *c) for c in CAL_CASES] + [("thresholds file", *c) for c in CAL_FILE_CASES]
         + [("manifest", *c) for c in MANIFEST_CASES])
HOW = {
    "spec": "derive/spec.py: types, ranges (angles within +-2 pi, masses, inertias, limits), <= 20 joints",
    "spec file": "derive/spec.py: unreadable, not TOML / UTF-8, > 1 MiB",
    "scenario": "runtime/scenarios/ranges.py check_ranges + scenario.py checks against the robot",
    "scenario file": "runtime/scenarios/scenario.py: unreadable, not TOML / UTF-8",
    "thresholds": "runtime/control/calibration.py: check_calibration_data + robot / detector / controller",
    "thresholds file": "runtime/control/calibration.py: unreadable, not JSON / UTF-8",
    "manifest": "armguard/validate.py load_manifest, called by the model loader",
    "cli": "armguard/validate.py check_out_dir / check_out_file, fileio.DirLock, before any simulation",
    "environment": "armguard/validate.py check_environment (exit 3)",
    "api": "sim/events.py, sim/sensors.py __post_init__ -> InputError with the field",
}


def _assert_one_line(err: InputError, path, field, word):
    msg = str(err)
    assert "\n" not in msg, msg
    assert err.field == field, f"field {err.field!r} != {field!r}: {msg}"
    assert word in msg, f"{word!r} not in {msg!r}"
    if path is not None:
        assert str(path) in msg


def _write(tmp_path, name, data: bytes | None):
    p = tmp_path / name
    if data == "dir":
        p.mkdir()
    elif data is not None:
        p.write_bytes(data)
    return p


@pytest.mark.parametrize("cat,case_id,change,field,word", CASES, ids=[f"{c[0]}: {c[1]}" for c in CASES])
def test_bad_input(tmp_path, cat, case_id, change, field, word):
    from armguard.derive.spec import load_spec
    from armguard.runtime.control.calibration import load_calibration
    from armguard.runtime.model import load_model
    from armguard.runtime.scenarios.scenario import load_scenario

    if cat == "spec":
        path = _write(tmp_path, "bad.toml", toml_dumps(change(deep(SPEC))).encode())
        load = lambda: load_spec(path)                                        # noqa: E731
    elif cat == "spec file":
        path = _write(tmp_path, "bad.toml", change)
        load = lambda: load_spec(path)                                        # noqa: E731
    elif cat == "scenario":
        path = _write(tmp_path, "bad.toml", toml_dumps(change(deep(SCENARIO))).encode())
        load = lambda: load_scenario(path)                                    # noqa: E731
    elif cat == "scenario file":
        path = _write(tmp_path, "bad.toml", change)
        load = lambda: load_scenario(path)                                    # noqa: E731
    elif cat in ("thresholds", "thresholds file"):
        model = load_model("planar2")
        if cat == "thresholds":
            data = json.dumps(change(deep(calibration_data()))).encode()
        elif change is None:
            data = json.dumps(calibration_data()).encode()[:200]
        else:
            data = None if change == "missing" else change
        path = _write(tmp_path, "thr.json", data)
        load = lambda: load_calibration(path, model, detector="residual", controller="adaptive")  # noqa: E731
    else:   # manifest
        gen = tmp_path / "gen"
        shutil.copytree(ROOT / "generated" / "planar2", gen)
        path = gen / "manifest.json"
        path.write_text(change(path.read_text()))
        load = lambda: load_model("planar2", generated_dir=gen)               # noqa: E731
    with pytest.raises(InputError) as err:
        load()
    _assert_one_line(err.value, None if field in ("name",) and cat == "scenario" else path, field, word)


# --- CLI ------------------------------------------------------------------------------------------

def _scenario_file(tmp_path, **changes):
    d = deep(SCENARIO)
    d.update(changes)
    p = tmp_path / "short.toml"
    p.write_text(toml_dumps(d))
    return p


def _cli_argv(tmp_path, what, monkeypatch):
    sc = _scenario_file(tmp_path)
    run = ["run", "--scenario", str(sc)]
    if what == "out_file":
        (tmp_path / "f").write_text("x")
        return run + ["--out", str(tmp_path / "f")]
    if what == "out_cwd":
        monkeypatch.chdir(tmp_path)
        return run + ["--out", "."]
    if what == "out_parent":
        (tmp_path / "w").mkdir()
        monkeypatch.chdir(tmp_path / "w")
        return run + ["--out", ".."]
    if what == "out_foreign":
        (tmp_path / "home").mkdir()
        (tmp_path / "home" / "thesis.tex").write_text("precious")
        return run + ["--out", str(tmp_path / "home")]
    if what == "out_under_file":
        (tmp_path / "f").write_text("x")
        return run + ["--out", str(tmp_path / "f" / "run")]
    if what == "out_symlink":
        (tmp_path / "real").mkdir()
        (tmp_path / "link").symlink_to(tmp_path / "real")
        return run + ["--out", str(tmp_path / "link")]
    if what == "out_locked":
        (tmp_path / ".r.lock").write_text(f"{os.getppid()} \n")     # a live process (our parent) holds it
        return run + ["--out", str(tmp_path / "r")]
    if what == "thr_missing":
        return run + ["--thresholds", str(tmp_path / "nope.json"), "--out", str(tmp_path / "r")]
    if what == "thr_detector":
        thr = tmp_path / "thr.json"
        thr.write_text(json.dumps({**calibration_data(), "detector": "momentum"}))
        return run + ["--thresholds", str(thr), "--out", str(tmp_path / "r")]
    if what == "no_thr":
        sc2 = _scenario_file(tmp_path, controller={"kind": "adaptive", "initial": "calibrated"})
        return ["run", "--scenario", str(sc2), "--out", str(tmp_path / "r")]
    if what == "sc_missing":
        return ["run", "--scenario", "no_such_scenario"]
    if what == "robot_evil":
        return ["run", "../../evil", "--scenario", str(sc), "--out", str(tmp_path / "r")]
    if what == "derive_two":
        return ["derive", "planar2", "arm3", "--out", str(tmp_path / "g")]
    if what == "derive_foreign":
        (tmp_path / "g").mkdir()
        (tmp_path / "g" / "notes.txt").write_text("mine")
        return ["derive", "planar2", "--out", str(tmp_path / "g")]
    if what == "derive_empty":
        return ["derive", ""]
    if what == "derive_evil":
        spec = tmp_path / "evil.toml"
        spec.write_text(toml_dumps({**deep(SPEC), "name": "../../evil"}))
        return ["derive", str(spec)]
    if what == "cal_dir":
        (tmp_path / "d").mkdir()
        return ["calibrate", "planar2", "--scenario", str(sc), "--out", str(tmp_path / "d")]
    if what == "params_missing":
        return ["params", str(tmp_path / "norun")]
    if what == "urdf_unknown":
        return ["urdf", "nosuchbot"]
    raise AssertionError(what)


@pytest.mark.parametrize("case_id,what,code,word", _cli_cases(), ids=[c[0] for c in _cli_cases()])
def test_bad_cli(tmp_path, monkeypatch, capsys, case_id, what, code, word):
    from armguard.cli import main

    argv = _cli_argv(tmp_path, what, monkeypatch)
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(argv) == code
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("armguard: error:") and word in err, err
    assert "Traceback" not in err
    if what.startswith("out_") or what.startswith("derive"):
        assert sorted(p.name for p in tmp_path.iterdir()) == before     # nothing written, nothing simulated


@pytest.mark.parametrize("case_id,env,code,word", ENV_CASES, ids=[c[0] for c in ENV_CASES])
def test_bad_environment(tmp_path, monkeypatch, capsys, case_id, env, code, word):
    from armguard import validate
    from armguard.cli import main

    (tmp_path / "FILE").write_text("x")
    for k, v in env.items():
        if v in ("FILE", "FILE/sub", "RO"):
            v = str(tmp_path / v)
        monkeypatch.setenv(k, v)
    if env.get("ARMGUARD_CACHE") == "RO":
        ro = tmp_path / "RO"
        ro.mkdir()
        ro.chmod(0o555)
        if os.geteuid() == 0:     # root writes anywhere: make access() report what a user would see
            real = os.access
            monkeypatch.setattr(validate.os, "access", lambda p, m: False if Path(p) == ro else real(p, m))
    from armguard.runtime.model import compiled

    monkeypatch.setattr(compiled, "_CACHE", {})    # a library loaded by an earlier test would need no compiler
    monkeypatch.setattr(compiled, "_FILES", {})
    assert main(["summary", "planar2"]) == code
    err = capsys.readouterr().err.strip()
    assert word in err and err.startswith("armguard: error:") and "Traceback" not in err, err


@pytest.mark.parametrize("case_id,ctor,field", API_CASES, ids=[c[0] for c in API_CASES])
def test_bad_api_dataclass(case_id, ctor, field):
    from armguard.sim.events import ForceEvent
    from armguard.sim.sensors import SensorModel

    cls = {"ForceEvent": ForceEvent, "SensorModel": SensorModel}[ctor[0]]
    with pytest.raises(InputError) as err:
        cls(**ctor[1])
    assert err.value.field == field and "\n" not in str(err.value)


def table() -> str:
    """The README table: cases per category (each one a test above)."""
    n = Counter(c[0] for c in CASES)
    n["cli"] = len(_cli_cases())
    n["environment"] = len(ENV_CASES)
    n["api"] = len(API_CASES)
    rows = ["| category | cases tried | handled | how |", "|---|---|---|---|"]
    rows += [f"| {cat} | {k} | {k} | {HOW[cat]} |" for cat, k in n.items()]
    rows.append(f"| **total** | **{sum(n.values())}** | **{sum(n.values())}** | |")
    return "\n".join(rows)


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).parent))
    print(table())
