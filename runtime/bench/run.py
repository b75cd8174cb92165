"""`armguard bench ...` / `make bench`: benchmarks written atomically to JSON (medians, same-run ratios)."""

from __future__ import annotations

import os
import platform
import tempfile
import time
from pathlib import Path

from armguard.derive.spec import SHIPPED
from armguard.fileio import write_json  # noqa: F401  (re-exported: the bench's writer)


def _machine() -> dict:
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next((ln.split(":", 1)[1].strip() for ln in fh if ln.startswith("model name")), cpu)
    except OSError:
        pass
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    return {"python": platform.python_version(), "machine": platform.machine(), "cpu": cpu,
            "cpus": os.cpu_count(), "load_average_1_5_15": load, "date": time.strftime("%Y-%m-%d %H:%M:%S")}


def bench_derive(robots) -> list[dict]:
    """Wall time of the whole chain (`derive_robot`: SymPy -> base params -> CasADi -> C) per robot."""
    from armguard.derive.pipeline import derive_robot

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for r in robots:
            t, stages = time.perf_counter(), {}
            mf = derive_robot(r, out_dir=Path(tmp) / r, timings=stages)
            rows.append({"robot": r, "derive_s": time.perf_counter() - t, "n": mf["n"],
                         "base_params": len(mf["base_param_names"]),
                         "stages_s": {k: round(v, 4) for k, v in stages.items()}})
    return rows


WHAT = {   # what each benchmark does, said before it starts (some take minutes)
    "derive": "wall time of the derivation chain (SymPy -> base parameters -> CasADi -> C) per robot",
    "kernels": "microseconds per call of every generated function (C, checked/fast Python API, batch, CasADi) "
               "per robot",
    "loop": "closed-loop speed (controller + monitor + plant) per step",
    "compile": "cold derive and cold compile time against joint count",
    "replay": "the monitor over recorded logs, microseconds per sample",
    "detection": "the detection benchmark (calibrate, then push / free / payload cases, every detector)",
    "isolation": "isolation accuracy per link from exact joint torques plus calibrated noise, per rule",
    "ros2": "the ROS 2 monitor node's cost per JointState at 1 kHz over localhost DDS (the ros2 extra)",
}


def run_bench(what: str, out: str, quick: bool = False, dask: str | None = None, workers: int | None = None) -> int:
    from armguard.console import LOG

    out = Path(out)
    folder = out if out.suffix != ".json" else out.parent
    robots = list(SHIPPED)
    todo = ["derive", "kernels", "loop", "compile", "replay", "detection", "isolation"] if what == "all" else [what]
    for item in todo:
        path = out if (out.suffix == ".json" and what != "all") else folder / f"{item}.json"
        t_item = time.perf_counter()
        LOG.info(f"bench {item}{' (quick)' if quick else ''}: {WHAT[item]} ...")
        if item == "derive":
            rows = bench_derive(robots)
        elif item == "kernels":
            from armguard.runtime.bench.kernels import ratios, run

            rows = run(robots, quick=quick)
            write_json(path, {"machine": _machine(), "rows": rows, "ratios": ratios(rows)})
            LOG.info(f"bench {item}: wrote {path} ({len(rows)} rows, {time.perf_counter() - t_item:.0f} s)")
            continue
        elif item == "loop":
            from armguard.runtime.bench.loop import ratios, run

            rows = run(quick=quick)
            write_json(path, {"machine": _machine(), "rows": rows, "ratios": ratios(rows)})
            LOG.info(f"bench {item}: wrote {path} ({len(rows)} rows, {time.perf_counter() - t_item:.0f} s)")
            continue
        elif item == "compile":
            from armguard.runtime.bench.compiletime import bench_compile

            rows = bench_compile(chains=(4, 8) if quick else (4, 6, 8, 10, 12), kernels=not quick,
                                 robots=("arm3",) if quick else ("arm3", "panda"))
        elif item == "replay":
            from armguard.runtime.bench.replay import run

            rows = run(quick=quick)
        elif item == "ros2":
            from armguard.runtime.bench.ros2 import run

            rows = run(quick=quick)
        elif item == "isolation":
            from armguard.runtime.bench.isolation_accuracy import run

            rows = run(quick=quick, detection_results=folder / "detection" / "results.json")
        else:
            from armguard.runtime.bench.detection import main as detection

            res = detection(folder / "detection", quick=quick, dask=dask, workers=workers)
            LOG.info(f"bench {item}: wrote {folder / 'detection'}/ (results.json, report.md, figures): "
                     f"{res['summary']['records']} records in {time.perf_counter() - t_item:.0f} s")
            continue
        write_json(path, {"machine": _machine(), "rows": rows})
        LOG.info(f"bench {item}: wrote {path} ({len(rows)} rows, {time.perf_counter() - t_item:.0f} s)")
    return 0
