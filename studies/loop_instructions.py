"""Instructions per control step of the simulated loop, counted by valgrind: a load-independent twin of `armguard
bench loop`'s closed_loop, closed_loop_general and momentum rows, for comparing two trees on a shared host.

Each figure is the difference of two runs of the row's `simulate` (the bench's own scenario and calibration,
record=False) of S1 and S2 simulated seconds, divided by the steps between them: the set-up (imports, model,
plant, trajectory) cancels, what is left is the per-step work. Counted under `valgrind --tool=cachegrind
--cache-sim=no` with OPENBLAS_NUM_THREADS=1 (OpenBLAS's idle threads spin, and their count would depend on the
host's load) and PYTHONHASHSEED=0; two runs of the same tree agree to ~0.05 %.

The tree measured is the one the interpreter imports armguard from, so the same file measures an older tree:

    .venv/bin/python studies/loop_instructions.py                     # this tree, arm3 and panda
    cd /old/tree && .venv/bin/python /path/to/studies/loop_instructions.py --robots panda

Needs valgrind on PATH; about 20 s of valgrind per row and robot.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROWS = {"closed_loop": ("residual", True), "closed_loop_general": ("residual", False), "momentum": ("momentum", True)}


def _inner(robot: str, row: str, seconds: float) -> None:
    from armguard.runtime.bench import loop as bl
    from armguard.runtime.model import load_model
    from armguard.runtime.simulation.loop import simulate

    det, fast = ROWS[row]
    model = load_model(robot)
    simulate(bl._scenario(robot, seconds), model=model, calibration=bl._fake_calibration(model), detector=det,
             record=False, fast_loop=fast)


def instructions(robot: str, row: str, seconds: float) -> int:
    """Instructions (valgrind's I refs) of one process running the row's simulate for `seconds`."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", PYTHONHASHSEED="0")
    with tempfile.TemporaryDirectory() as d:
        # --trace-children: the interpreter may exec itself at start-up (the count follows the exec, same pid);
        # its compiler probes write their own files
        proc = subprocess.Popen(["valgrind", "--tool=cachegrind", "--cache-sim=no", "--trace-children=yes",
                                 f"--cachegrind-out-file={d}/cg.%p", sys.executable, __file__, "--inner", robot,
                                 row, str(seconds)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        if proc.wait() != 0:
            raise RuntimeError(f"valgrind of {robot} {row} exited with {proc.returncode}")
        m = re.search(r"^summary:\s+(\d+)", (Path(d) / f"cg.{proc.pid}").read_text(), re.M)
        if m is None:
            raise RuntimeError(f"no summary line in valgrind's output for {robot} {row}")
        return int(m.group(1))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robots", nargs="+", default=["arm3", "panda"])
    ap.add_argument("--rows", nargs="+", default=list(ROWS), choices=list(ROWS))
    ap.add_argument("--seconds", nargs=2, type=float, default=[1.0, 3.0], metavar=("S1", "S2"))
    ap.add_argument("--inner", nargs=3, help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.inner:
        _inner(a.inner[0], a.inner[1], float(a.inner[2]))
        return 0
    if shutil.which("valgrind") is None:
        print("loop_instructions: needs valgrind on PATH", file=sys.stderr)
        return 2
    import armguard

    s1, s2 = a.seconds
    steps = round((s2 - s1) / 1e-3)
    print(f"tree: {Path(armguard.__file__).resolve().parents[1]}   instructions per control step "
          f"(runs of {s2:g} s - {s1:g} s) / {steps}")
    for robot in a.robots:
        for row in a.rows:
            per = (instructions(robot, row, s2) - instructions(robot, row, s1)) / steps
            print(f"{robot:8s} {row:22s} {per:10.0f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
