"""`armguard bench report`: the results page (docs/results.md) generated from one benchmark results folder.

The page is never edited by hand. It reads what `armguard bench ... --out DIR` wrote into DIR (default
bench/results, which git ignores) and prints every table from those files only: each section names the file
it came from and the machine and date that file records. A benchmark that has not been run is listed as
missing, never filled in from another row.

Inputs (all optional): kernels.json, loop.json, replay.json, derive.json, compile.json, isolation.json,
reactions.json, cup_speed.json, ros2.json, detection/report.md (its headline sections are copied verbatim), and
detection/results.json with detection_margin/results.json (the former rule's run: the comparison, compare.py).
"""

from __future__ import annotations

import json
from pathlib import Path

from armguard.fileio import atomic_write_text
from armguard.runtime.bench.compare import section as compare_section

DEFAULT_RESULTS = Path("bench/results")
DEFAULT_PAGE = Path("docs/results.md")


def _load(folder: Path, name: str):
    p = folder / name
    if not p.is_file():
        return None
    try:
        return json.loads(p.read_text())
    except (OSError, json.JSONDecodeError):
        return None


def _f(x, digits=3) -> str:
    if x is None:
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, float)):
        return f"{x:.{digits}g}"
    return str(x)


def _table(head: list[str], rows: list[list]) -> list[str]:
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(_f(c) for c in r) + " |" for r in rows]
    return out


def _machine(d) -> str:
    m = (d or {}).get("machine") or {}
    if not m:
        return ""
    load = m.get("load_average_1_5_15")
    load_s = f", load {load[0]:.1f}" if load else ""
    return (f" ({m.get('cpu', '?')}, {m.get('cpus', '?')} CPUs, Python {m.get('python', '?')}, "
            f"{m.get('date', '?')}{load_s})")


def kernels_section(d) -> list[str]:
    rows = {}
    for r in d["rows"]:
        rows.setdefault((r["robot"], r["function"]), {})[r["mode"]] = r.get("median_us")
    ratios = {(r["robot"], r["function"], r["ratio"]): r["value"] for r in d.get("ratios", [])}
    body = []
    for (robot, fn), modes in sorted(rows.items()):
        if fn not in ("regressor", "regressor_sl", "inverse_dynamics", "H", "momentum"):
            continue
        checked, pin = modes.get("python_checked"), modes.get("pinocchio")
        body.append([robot, fn, modes.get("c"), modes.get("python_bound"), checked, pin,
                     (pin / checked) if (pin and checked) else None,
                     ratios.get((robot, fn, "single_loop / batch"))])
    return ["## Generated kernels (µs per call, medians)", "",
            f"From `kernels.json`{_machine(d)}: `armguard bench kernels`.", "",
            *_table(["robot", "function", "C", "bound call", "checked call", "Pinocchio", "Pinocchio / checked",
                     "N checked calls / batch"], body), ""]


def loop_section(d) -> list[str]:
    by = {}
    for r in d["rows"]:
        by.setdefault(r["robot"], {})[r["mode"]] = r
    body = []
    for robot, modes in sorted(by.items()):
        def us(mode, modes=modes):
            return (modes.get(mode) or {}).get("us_per_step")
        body.append([robot, us("bare_pybullet"), us("plant"), us("closed_loop"), us("closed_loop_general"),
                     us("momentum"), us("monitor_step")])
    rat = [[r["robot"], r["ratio"], r["value"], r.get("target")] for r in d.get("ratios", [])]
    return ["## Closed loop (µs per control step, medians)", "",
            f"From `loop.json`{_machine(d)}: `armguard bench loop`.", "",
            *_table(["robot", "bare PyBullet", "plant", "closed loop", "closed loop, general path", "momentum",
                     "monitor step"], body), "",
            *_table(["robot", "ratio", "value", "target"], rat), ""]


def replay_section(d) -> list[str]:
    body = [[r["robot"], r["mode"], r.get("samples"), r.get("wall_s"), r.get("us_per_sample"),
             r.get("realtime_factor")] for r in d["rows"] if "wall_s" in r]
    return ["## Replay of a recorded log", "", f"From `replay.json`{_machine(d)}: `armguard bench replay`.", "",
            *_table(["robot", "path", "samples", "wall, s", "µs per sample", "x real time"], body), ""]


def derive_section(d, c) -> list[str]:
    out = ["## Derivation and compilation", ""]
    if d:
        out += [f"From `derive.json`{_machine(d)}: `armguard bench derive`.", "",
                *_table(["robot", "joints", "base parameters", "derive, s"],
                        [[r["robot"], r["n"], r["base_params"], r["derive_s"]] for r in d["rows"]]), ""]
    if c:
        rows = [[r["what"], r["robot"], r.get("n"), r.get("mode", ""), r.get("derive_s", r.get("compile_s"))]
                for r in c["rows"] if r["what"] in ("derive", "compile")]
        out += [f"From `compile.json`{_machine(c)}: `armguard bench compile`.", "",
                *_table(["what", "robot", "joints", "mode", "wall, s"], rows), ""]
    return out


def isolation_section(d) -> list[str]:
    body = [[r["robot"], r["rule"], r.get("noise_scale"), r.get("accuracy"), r.get("accuracy_detectable")]
            for r in d["rows"]]
    return ["## Isolation (which link was hit)", "", f"From `isolation.json`{_machine(d)}: `armguard bench isolation`.",
            "", *_table(["robot", "rule", "noise scale", "accuracy", "accuracy, detectable contacts"], body), ""]


def reactions_section(d) -> list[str]:
    body = [[r["robot"], r["case"], r["reaction"], r.get("peak_N"), r.get("delay_ms"), r.get("iso_hand_ok")]
            for r in d["rows"]]
    return ["## Reactions after detection (contact force against ISO/TS 15066)", "",
            "From `reactions.json`: `make reactions`. Hand limits: transient "
            f"{d.get('iso_ts_15066_hand', {}).get('transient_N', '–')} N.", "",
            *_table(["robot", "case", "reaction", "peak force, N", "delay, ms", "within the hand's limit"], body), ""]


def ros2_section(d) -> list[str]:
    body = []
    for r in d.get("rows", []):
        for what in ("callback_ms", "receipt_to_publish_ms"):
            x = r.get(what) or {}
            body.append([r.get("robot"), what.removesuffix("_ms").replace("_", " "), x.get("median"), x.get("p99"),
                         r.get("cpu_share"), f"{r.get('taken')}/{r.get('published')}",
                         max(r.get("load_avg_1min") or [float("nan")])])
    return ["## ROS 2 monitor node (1 kHz JointState)", "", f"From `ros2.json`{_machine(d)}: `armguard bench ros2`.",
            "", *_table(["robot", "latency", "median, ms", "p99, ms", "CPU share", "messages taken",
                         "load, 1 min (max)"], body), ""]


def detection_section(folder: Path) -> list[str]:
    p = folder / "detection" / "report.md"
    if not p.is_file():
        return []
    lines = p.read_text().splitlines()
    out = ["## Detection benchmark (headline)", "",
           "Copied from `detection/report.md` (`armguard bench detection`); the full report is beside it.", ""]
    keep = False
    for ln in lines[1:]:
        if ln.startswith("## "):
            keep = ln.startswith("## Headline")
            if keep:
                out.append("#" + ln)
            continue
        if keep:
            out.append(ln)
    if len(lines) > 2:
        out.insert(4, lines[2])
        out.insert(5, "")
    return out + [""]


SECTIONS = (("kernels.json", kernels_section), ("loop.json", loop_section), ("replay.json", replay_section),
            ("isolation.json", isolation_section), ("reactions.json", reactions_section), ("ros2.json", ros2_section))


def build_page(folder: Path) -> str:
    """Markdown text of the results page for the results folder (see the module docstring)."""
    folder = Path(folder)
    out = ["# armguard results", "",
           f"Generated by `armguard bench report` from `{folder}`; do not edit by hand. Every table comes from one "
           "file of that folder, and names it. Re-run a benchmark, then this command, to refresh the page.", ""]
    missing = []
    out += detection_section(folder)
    out += compare_section(folder)
    for name, fn in SECTIONS:
        d = _load(folder, name)
        if d is None:
            missing.append(name)
            continue
        out += fn(d)
    d, c = _load(folder, "derive.json"), _load(folder, "compile.json")
    if d or c:
        out += derive_section(d, c)
    if missing:
        out += ["## Not in this results folder", "", ", ".join(f"`{m}`" for m in missing), ""]
    return "\n".join(out).rstrip() + "\n"


def write_page(folder=DEFAULT_RESULTS, page=DEFAULT_PAGE) -> Path:
    """Write the results page for `folder` to `page` atomically; returns the page's path."""
    from armguard.errors import InputError

    folder, page = Path(folder), Path(page)
    if not folder.is_dir():
        raise InputError(folder, "<folder>", "no benchmark results here: run `armguard bench all` "
                                             f"(or one benchmark) with --out {folder} first")
    atomic_write_text(page, build_page(folder))
    return page
