"""`armguard bench ...` / `make bench`: benchmarks written atomically to JSON (medians, same-run ratios)."""

from __future__ import annotations

import json
import os
import platform
import tempfile
import time
from pathlib import Path

from armguard.derive.spec import SHIPPED
from armguard.fileio import atomic_write_text


def write_json(path: Path, obj) -> None:
    """Atomic JSON write: temp file in the same folder, then rename."""
    atomic_write_text(path, json.dumps(obj, indent=1) + "\n")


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


def run_bench(what: str, out: str, quick: bool = False, dask: str | None = None, workers: int | None = None) -> int:
    out = Path(out)
    folder = out if out.suffix != ".json" else out.parent
    robots = list(SHIPPED)
    todo = ["derive", "kernels", "loop", "compile", "replay", "detection"] if what == "all" else [what]
    for item in todo:
        path = out if (out.suffix == ".json" and what != "all") else folder / f"{item}.json"
        if item == "derive":
            rows = bench_derive(robots)
        elif item == "kernels":
            from armguard.runtime.bench.kernels import run

            rows = run(robots, quick=quick)
        elif item == "loop":
            from armguard.runtime.bench.loop import ratios, run

            rows = run(quick=quick)
            write_json(path, {"machine": _machine(), "rows": rows, "ratios": ratios(rows)})
            print(f"wrote {path} ({len(rows)} rows)")
            continue
        elif item == "compile":
            from armguard.runtime.bench.compiletime import bench_compile

            rows = bench_compile(chains=(4, 8) if quick else (4, 6, 8, 10, 12), kernels=not quick,
                                 robots=("arm3",) if quick else ("arm3", "panda"))
        elif item == "replay":
            from armguard.runtime.bench.replay import run

            rows = run(quick=quick)
        else:
            from armguard.runtime.bench.detection import main as detection

            detection(folder / "detection", quick=quick, dask=dask, workers=workers)
            continue
        write_json(path, {"machine": _machine(), "rows": rows})
        print(f"wrote {path} ({len(rows)} rows)")
    return 0
