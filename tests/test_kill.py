"""SIGKILL at several points of `derive` and `run` leaves the old complete or the new complete folder.

Each case runs the real command in a subprocess whose `armguard.fileio` (or pathlib write) is wrapped to
SIGKILL the process at one point: after the k-th file written into the staging folder, just before the
atomic exchange, just after it (before the old folder is removed). Then the target folder is checked to be
a consistent old or new state, and the next writer cleans what the killed one left.
"""

from __future__ import annotations

import json
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from valid_inputs import SCENARIO, deep, toml_dumps

from support import ROOT

CHEAP_PLOTS = r'''
def cheap_plots():
    """The run's figures as tiny files written the same way (atomic_write into the staging folder):
    matplotlib rendering is 90 % of a short run and irrelevant to what a kill leaves behind."""
    import armguard.runtime.experiments.plots as P
    from armguard.fileio import atomic_write_bytes

    def fake(name):
        def f(*a, **k):
            path = [x for x in a if hasattr(x, "suffix") and str(x).endswith(".png")][0]
            atomic_write_bytes(path, name.encode())
        return f
    for name in ("fig_histograms", "fig_torques", "fig_params", "fig_collision"):
        setattr(P, name, fake(name))
'''


def _cheap_plots(monkeypatch):
    """CHEAP_PLOTS in this process, undone after the test."""
    import armguard.runtime.experiments.plots as P

    ns = {}
    exec(CHEAP_PLOTS, ns)
    for name in ("fig_histograms", "fig_torques", "fig_params", "fig_collision"):
        monkeypatch.setattr(P, name, getattr(P, name))      # restored after the test
    ns["cheap_plots"]()


CHEAP_TABLE = r'''
def cheap_table():
    """The demo's Tables I-II analogue (80 s of simulation) as a stand-in of the same shape: what a kill or an
    interrupt leaves behind does not depend on it."""
    import numpy as np
    import armguard.runtime.experiments.runs as R

    def table(sc, model, a_hat, samples=None, **kw):
        e = np.random.default_rng(0).standard_normal((200, model.n))
        if samples is not None:
            samples.update(adaptive=e, pdff=e + 1.0)
        row = {"mean_Nm": [0.0] * model.n, "sigma_Nm": [1.0] * model.n, "abs_mean_over_sigma": [0.0] * model.n}
        return {"adaptive": row, "pdff": row}
    R.residual_table = table
'''


def _cheap_table(monkeypatch):
    import armguard.runtime.experiments.runs as R

    ns = {}
    exec(CHEAP_TABLE, ns)
    monkeypatch.setattr(R, "residual_table", R.residual_table)        # restored after the test
    ns["cheap_table"]()


WRAPPER = CHEAP_PLOTS + CHEAP_TABLE + r'''
import os, signal, sys, pathlib
import armguard.fileio as F

# Ctrl-C as in a terminal, even when the test runner was started in the background (which ignores SIGINT,
# inherited by every child): the demo and its spawned workers (they import this file) get the default handler
signal.signal(signal.SIGINT, signal.default_int_handler)

point, count = sys.argv[1].split(":")
count = int(count)
seen = [0]

def die():
    os.kill(os.getpid(), signal.SIGKILL)

def hit():
    seen[0] += 1
    if seen[0] == count:
        die()

if point == "write":                     # the k-th file written into a staging folder (then killed)
    real_wt, real_rep = pathlib.Path.write_text, os.replace
    def write_text(self, *a, **k):
        r = real_wt(self, *a, **k)
        if ".staging-" in str(self):
            hit()
        return r
    def replace(src, dst, *a, **k):
        r = real_rep(src, dst, *a, **k)
        if ".staging-" in str(dst):
            hit()
        return r
    pathlib.Path.write_text, os.replace = write_text, replace
elif point in ("before_swap", "after_swap"):
    real_x = F._exchange
    def exchange(a, b):
        if point == "before_swap":
            die()
        r = real_x(a, b)
        die()
        return r
    F._exchange = exchange
if os.environ.get("ARMGUARD_TEST_CHEAP_PLOTS"):
    cheap_plots()
if os.environ.get("ARMGUARD_TEST_CHEAP_TABLE"):
    cheap_table()
if __name__ == "__main__":               # not in the demo's spawned workers, which import this file
    from armguard.cli import main
    sys.exit(main(sys.argv[2:]))
'''


def _killed(tmp_path, point, argv):
    w = tmp_path / "wrapper.py"
    w.write_text(WRAPPER)
    proc = subprocess.run([sys.executable, str(w), point, *argv], capture_output=True, text=True, timeout=300)
    return proc


def _derive_state(d: Path) -> str | None:
    """'old'/'new' if d holds a consistent derive pair (model.c stamped with the manifest's input hash)."""
    if not d.exists():
        return None
    assert {p.name for p in d.iterdir()} == {"model.c", "manifest.json"}
    m = json.loads((d / "manifest.json").read_text())
    head = (d / "model.c").read_text()[:600]
    assert m["hashes"]["input"] in head, "model.c and manifest.json from different derivations"
    return m["hashes"]["input"]


@pytest.mark.parametrize("point", [pytest.param("write:1", marks=pytest.mark.slow),
                                   "write:2",
                                   pytest.param("before_swap:1", marks=pytest.mark.slow),
                                   pytest.param("after_swap:1", marks=pytest.mark.slow)])
def test_sigkill_during_derive(tmp_path, point):
    from armguard.derive.emit import input_hash
    from armguard.derive.spec import load_spec

    out = tmp_path / "gen"
    shutil.copytree(ROOT / "generated" / "planar2", out)
    # make the old pair recognisable (and different from what derive writes now)
    old = json.loads((out / "manifest.json").read_text())["hashes"]["input"]
    new = input_hash(load_spec("planar2"))
    if old == new:
        c = (out / "model.c").read_text().replace(old, "0" * 64, 1)
        (out / "model.c").write_text(c)
        m = json.loads((out / "manifest.json").read_text())
        m["hashes"]["input"] = old = "0" * 64
        (out / "manifest.json").write_text(json.dumps(m))
    proc = _killed(tmp_path, point, ["derive", "planar2", "--out", str(out)])
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    state = _derive_state(out)
    assert state == (new if point == "after_swap:1" else old)
    # the next derive succeeds, removes the killed one's staging folder and writes the new pair
    from armguard.derive.pipeline import derive_robot

    derive_robot("planar2", out_dir=out)
    assert _derive_state(out) == new
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gen", "wrapper.py"]


def test_sigkill_during_first_derive_leaves_nothing(tmp_path):
    out = tmp_path / "gen"
    proc = _killed(tmp_path, "write:2", ["derive", "planar2", "--out", str(out)])
    assert proc.returncode == -signal.SIGKILL
    assert not out.exists()          # no half-written folder where a model is looked for


RUN_FILES = {"summary.json", "log.npz", "armlog.npz"}   # figures only with --plots


def _run_state(out: Path):
    """The scenario of the complete run in out (all files, summary and log agree), or None if out is absent."""
    if not out.exists():
        return None
    assert {p.name for p in out.iterdir()} == RUN_FILES
    s = json.loads((out / "summary.json").read_text())
    t = np.load(out / "log.npz")["t"]
    assert t[-1] == pytest.approx(s["duration_s"], abs=1e-9)
    return s["scenario"]


def test_sigkill_during_run(tmp_path, monkeypatch):
    """One old complete run; then a new run killed after its 2nd file, before the exchange, after it."""
    from armguard.cli import main

    monkeypatch.setenv("ARMGUARD_TEST_CHEAP_PLOTS", "1")
    _cheap_plots(monkeypatch)
    out = tmp_path / "run"
    scs = {}
    for nm, dur in (("old", 0.3), ("new", 0.4)):
        d = deep(SCENARIO)
        d.update(name=nm, duration=dur)
        scs[nm] = tmp_path / f"{nm}.toml"
        scs[nm].write_text(toml_dumps(d))
    assert main(["run", "--scenario", str(scs["old"]), "--out", str(out)]) == 0
    mine = {"run", "old.toml", "new.toml", "wrapper.py"}
    for point, want in (("write:2", "old"), ("before_swap:1", "old"), ("after_swap:1", "new")):
        proc = _killed(tmp_path, point, ["run", "--scenario", str(scs["new"]), "--out", str(out)])
        assert proc.returncode == -signal.SIGKILL, proc.stderr
        assert _run_state(out) == want, point
        leftovers = {p.name for p in tmp_path.iterdir()} - mine
        assert leftovers and all(n.startswith(".run.") for n in leftovers)   # the killed run's staging / lock
    assert main(["run", "--scenario", str(scs["old"]), "--out", str(out)]) == 0   # stale lock: taken over
    assert _run_state(out) == "old"
    assert {p.name for p in tmp_path.iterdir()} == mine                          # orphans cleaned


DEMO_FILES = {"summary.json", "thresholds.json", "fig4_eps_hist_adaptive.png", "fig5_tau_a_vs_tau_d.png",
              "table1_eps_hist_adaptive.png", "fig6_eps_hist_pdff.png", "fig7_collision_with_detection.png",
              "fig7_collision_without_detection.png", "params_convergence.png", "with_before_contact.png",
              "with_after.png", "without_before_contact.png", "without_after.png"}


def _demo_state(out: Path):
    """The identification time (s) of the complete demo in out, or None if out is absent."""
    if not out.exists():
        return None
    assert {p.name for p in out.iterdir()} == DEMO_FILES
    s = json.loads((out / "summary.json").read_text())
    assert len(s["plant_seeds"]["rows"]) == 1
    return s["identification"]["duration_s"]


def test_sigkill_during_demo(tmp_path, monkeypatch):
    """One old complete demo; then a new one killed after its 2nd file, before the exchange, after it: the folder
    is the old or the new complete demo, never a mix; the next demo cleans up what the killed ones left."""
    from armguard.cli import main

    monkeypatch.setenv("ARMGUARD_TEST_CHEAP_PLOTS", "1")
    monkeypatch.setenv("ARMGUARD_TEST_CHEAP_TABLE", "1")
    _cheap_plots(monkeypatch)
    _cheap_table(monkeypatch)
    out = tmp_path / "demo"
    cheap = ["--seeds", "1", "--jobs", "1", "--out", str(out)]
    assert main(["demo", "--identify", "1", *cheap]) == 0
    assert _demo_state(out) == 1.0
    for point, want in (("write:2", 1.0), ("before_swap:1", 1.0), ("after_swap:1", 1.5)):
        proc = _killed(tmp_path, point, ["demo", "--identify", "1.5", *cheap])
        assert proc.returncode == -signal.SIGKILL, proc.stderr
        assert _demo_state(out) == want, point
        leftovers = {p.name for p in tmp_path.iterdir()} - {"demo", "wrapper.py"}
        assert leftovers and all(n.startswith(".demo.") for n in leftovers)   # the killed demo's staging / lock
    assert main(["demo", "--identify", "1", *cheap]) == 0                     # stale lock taken over
    assert _demo_state(out) == 1.0
    assert {p.name for p in tmp_path.iterdir()} == {"demo", "wrapper.py"}     # orphans cleaned


def _children(pid: int) -> list[int]:
    """The child processes of pid (Linux /proc)."""
    out = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            out += [int(c) for c in (task / "children").read_text().split()]
        except OSError:
            pass
    return out


def _interrupted_demo(tmp_path, out: Path):
    """`armguard demo` with 2 worker processes, sent SIGINT (Ctrl-C: to its whole process group) while it runs.
    Returns (exit status, stderr, whether any process of its group outlived it)."""
    import os
    import time

    w = tmp_path / "wrapper.py"
    w.write_text(WRAPPER)
    env = {**os.environ, "ARMGUARD_TEST_CHEAP_PLOTS": "1", "ARMGUARD_TEST_CHEAP_TABLE": "1"}
    proc = subprocess.Popen([sys.executable, str(w), "none:0", "demo", "--identify", "2", "--seeds", "3", "--jobs",
                             "2", "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, start_new_session=True)
    t0 = time.monotonic()
    while not list(tmp_path.glob(f".{out.name}.staging-*")) and time.monotonic() - t0 < 120:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    t0 = time.monotonic()                    # until the worker processes run (the demo's pool of 2)
    while len(_children(proc.pid)) < 2 and time.monotonic() - t0 < 120:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    time.sleep(0.3)
    assert proc.poll() is None
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    alive = True
    for _ in range(50):                      # nothing of the process group is left (workers terminated)
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            alive = False
            break
        time.sleep(0.1)
    if alive:
        os.killpg(proc.pid, signal.SIGKILL)
    return proc.returncode, err, alive


def test_ctrl_c_during_demo_keeps_the_old_folder(tmp_path):
    out = tmp_path / "demo"
    out.mkdir()
    (out / "summary.json").write_text('{"old": true}')
    (out / "fig4_eps_hist_adaptive.png").write_text("old figure")
    code, err, alive = _interrupted_demo(tmp_path, out)
    assert code == 130 and "interrupted" in err, err
    assert not alive
    assert {p.name: p.read_text() for p in out.iterdir()} == {"summary.json": '{"old": true}',
                                                              "fig4_eps_hist_adaptive.png": "old figure"}
    assert {p.name for p in tmp_path.iterdir()} == {"demo", "wrapper.py"}     # no staging folder, no lock


def test_ctrl_c_during_first_demo_leaves_no_folder(tmp_path):
    out = tmp_path / "demo"
    code, err, alive = _interrupted_demo(tmp_path, out)
    assert code == 130 and not alive, err
    assert {p.name for p in tmp_path.iterdir()} == {"wrapper.py"}            # no empty folder, nothing beside
