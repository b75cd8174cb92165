"""Runs and derives write a staging folder swapped in whole; a folder has one writer at a time."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from valid_inputs import SCENARIO, deep, toml_dumps

from armguard.errors import InputError
from armguard.fileio import DirLock, Locked, clean_staging, replace_dir, staged_dir

RUN_FILES = {"summary.json", "log.npz", "armlog.npz"}   # figures only with --plots


def _holder(lock_target: Path) -> subprocess.Popen:
    """Another process that takes the DirLock on lock_target and holds it until killed."""
    code = ("import sys, time; from armguard.fileio import DirLock; DirLock(sys.argv[1]).acquire(); "
            "print('locked', flush=True); time.sleep(120)")
    proc = subprocess.Popen([sys.executable, "-c", code, str(lock_target)], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "locked"
    return proc


def test_staged_dir_replaces_whole_folder(tmp_path):
    out = tmp_path / "out"
    with staged_dir(out) as tmp:
        (tmp / "a.txt").write_text("old")
        (tmp / "old_only.txt").write_text("old")
    with staged_dir(out) as tmp:
        assert tmp.parent == out.parent and tmp != out
        (tmp / "a.txt").write_text("new")
    assert sorted(p.name for p in out.iterdir()) == ["a.txt"]       # no file of the old run survives
    assert (out / "a.txt").read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]    # no staging folder, no lock left


def test_staged_dir_failure_keeps_old(tmp_path):
    out = tmp_path / "out"
    with staged_dir(out) as tmp:
        (tmp / "a.txt").write_text("old")
    with pytest.raises(RuntimeError), staged_dir(out) as tmp:
        (tmp / "a.txt").write_text("half")
        raise RuntimeError("simulated failure")
    assert (out / "a.txt").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_orphaned_staging_is_cleaned(tmp_path):
    out = tmp_path / "out"
    (tmp_path / ".out.staging-dead").mkdir()
    (tmp_path / ".out.staging-dead" / "x").write_text("left by a killed writer")
    (tmp_path / ".other.staging-x").mkdir()            # someone else's: left alone
    with staged_dir(out) as tmp:
        (tmp / "a").write_text("1")
    assert not (tmp_path / ".out.staging-dead").exists() and (tmp_path / ".other.staging-x").exists()
    assert clean_staging(out) == []


def test_replace_dir_into_missing_target(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    (src / "f").write_text("x")
    replace_dir(src, tmp_path / "dst")
    assert (tmp_path / "dst" / "f").read_text() == "x" and not src.exists()


def test_lock_refuses_live_holder_and_breaks_stale(tmp_path):
    target = tmp_path / "out"
    holder = _holder(target)
    try:
        with pytest.raises(Locked) as err:
            DirLock(target).acquire()
        assert err.value.pid == holder.pid
    finally:
        holder.kill()
        holder.wait()
    # the holder died without releasing: its lock file is still there, and stale
    assert (tmp_path / ".out.lock").exists()
    lock = DirLock(target).acquire()
    assert (tmp_path / ".out.lock").read_text().split()[0] == str(os.getpid())
    lock.release()
    assert not (tmp_path / ".out.lock").exists()


def test_lock_with_reused_pid_is_stale(tmp_path):
    """A lock naming a live pid whose start time differs (the pid was reused) is taken over (Linux)."""
    if not Path("/proc/self/stat").exists():
        pytest.skip("needs /proc")
    (tmp_path / ".out.lock").write_text(f"{os.getppid()} 1\n")       # live pid, wrong start time
    DirLock(tmp_path / "out").acquire().release()
    (tmp_path / ".out.lock").write_text("garbage")                    # unreadable lock: stale
    DirLock(tmp_path / "out").acquire().release()


def _scenario(tmp_path, name, duration):
    d = deep(SCENARIO)
    d.update(name=name, duration=duration)
    p = tmp_path / f"{name}.toml"
    p.write_text(toml_dumps(d))
    return p


def _run_cmd(scenario, out):
    return [sys.executable, "-m", "armguard.cli", "run", "--scenario", str(scenario), "--out", str(out)]


def _check_complete_run(out: Path, durations: dict) -> str:
    """out holds one complete run: every file, and summary and log from the same run. Returns its scenario."""
    assert {p.name for p in out.iterdir()} == RUN_FILES
    s = json.loads((out / "summary.json").read_text())
    t = np.load(out / "log.npz")["t"]
    assert s["duration_s"] == pytest.approx(durations[s["scenario"]], abs=1e-9)
    assert t[-1] == pytest.approx(s["duration_s"], abs=1e-9)
    return s["scenario"]


def test_concurrent_runs_into_one_folder(tmp_path, capsys):
    """(1) While a live process holds --out, a second run is refused before simulating (exit 2, one line naming
    the holder); once the holder is gone its stale lock is taken over. (2) Two `armguard run` processes
    started together into that folder (which holds an older complete run): each finishes or is refused, and
    the folder ends as one complete run, never a mix of files from two runs."""
    from armguard.cli import main

    out = tmp_path / "run"
    durations = {"runa": 0.3, "runb": 0.4, "runc": 0.5}
    scs = {nm: _scenario(tmp_path, nm, d) for nm, d in durations.items()}
    holder = _holder(out)
    try:
        assert main(["run", "--scenario", str(scs["runc"]), "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert f"pid {holder.pid}" in err and "--out" in err and "\n" not in err.strip()
        assert not out.exists()
    finally:
        holder.kill()
        holder.wait()
    assert main(["run", "--scenario", str(scs["runc"]), "--out", str(out)]) == 0     # stale lock taken over
    assert _check_complete_run(out, durations) == "runc"
    procs = [subprocess.Popen(_run_cmd(scs[nm], out), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for nm in ("runa", "runb")]
    results = [(p.wait(timeout=300), p.stderr.read()) for p in procs]
    for code, err in results:
        assert code in (0, 2), err
        if code == 2:
            assert "another run" in err and "Traceback" not in err
    assert any(code == 0 for code, _ in results)
    assert _check_complete_run(out, durations) in ("runa", "runb")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run", "runa.toml", "runb.toml", "runc.toml"]


def test_bad_out_fails_before_simulating(tmp_path, monkeypatch, capsys):
    from armguard.cli import main
    from armguard.runtime.simulation import loop

    called = []
    monkeypatch.setattr(loop, "simulate", lambda *a, **k: called.append(1))
    (tmp_path / "file").write_text("x")
    sc = _scenario(tmp_path, "runa", 0.3)
    assert main(["run", "--scenario", str(sc), "--out", str(tmp_path / "file")]) == 2
    assert not called and "exists and is not a folder" in capsys.readouterr().err


def test_write_run_refuses_when_locked(tmp_path):
    from armguard.runtime.run_commands import write_run

    out = tmp_path / "r"
    holder = _holder(out)
    try:
        with pytest.raises(InputError, match="another run"):
            write_run(None, None, out)
    finally:
        holder.kill()
        holder.wait()


def test_user_spec_named_like_shipped_never_touches_generated(tmp_path):
    """A user spec called arm3 at another path derives beside itself; the shipped generated/arm3 is untouched,
    and loading it finds its own code, not the shipped one."""
    from armguard.derive.pipeline import derive_robot
    from armguard.derive.spec import generated_dir_for, load_spec
    from armguard.runtime import load_model
    from support import ROOT

    shipped = ROOT / "generated" / "planar2"
    before = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in shipped.iterdir()}
    text = (ROOT / "robots" / "planar2.toml").read_text().replace("mass = 2.0 ", "mass = 2.5 ")
    spec_path = tmp_path / "planar2.toml"
    spec_path.write_text(text)
    spec = load_spec(spec_path)
    assert generated_dir_for(spec) == tmp_path / "planar2.generated"
    assert generated_dir_for(load_spec("planar2")) == shipped
    derive_robot(spec_path)
    assert {p.name for p in (tmp_path / "planar2.generated").iterdir()} == {"model.c", "manifest.json"}
    assert {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in shipped.iterdir()} == before
    m = load_model(spec_path)
    assert m.nominal_params[0] == pytest.approx(2.5) and load_model("planar2").nominal_params[0] == pytest.approx(2.0)
