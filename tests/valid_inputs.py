"""Valid base inputs shared by the bad-input table, the fuzz tests and the CLI tests: the planar2 spec, a short
scenario and a thresholds file for them, and a tiny TOML writer (`toml_dumps`) to write mutated copies."""

from __future__ import annotations

import copy
import json
import math
import tomllib

from support import ROOT

SPEC = tomllib.loads((ROOT / "robots" / "planar2.toml").read_text())

SCENARIO = {
    "name": "short", "robot": "planar2", "duration": 0.3, "control_dt": 0.001, "seed": 0,
    "trajectory": {"kind": "waypoints", "points": [[0.0, 0.0], [0.3, -0.2]], "segment_time": 0.25},
    "controller": {"kind": "adaptive", "initial": "true"},
    "detector": {"kind": "residual"},
}


def calibration_data() -> dict:
    m = json.loads((ROOT / "generated" / "planar2" / "manifest.json").read_text())
    return {"format": 1, "robot": "planar2", "detector": "residual", "controller": "adaptive",
            "mu": [0.01, -0.02], "sigma": [0.5, 0.4], "a_hat": [1.0] * len(m["base_param_names"]),
            "base_param_names": m["base_param_names"], "samples": 1000, "skip_s": 0.2, "scenario": "short",
            "noise_gain": [3.0, 2.0]}


def deep(d):
    return copy.deepcopy(d)


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def toml_dumps(d: dict) -> str:
    """Scalars first, then tables ([a], [a.b]) and arrays of tables ([[a]]); enough for specs and scenarios."""
    out, tables = [], []

    def emit(prefix, table):
        subs = []
        for k, v in table.items():
            key = json.dumps(k)
            if isinstance(v, dict):
                subs.append((f"{prefix}{key}", v, False))
            elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
                subs.append((f"{prefix}{key}", v, True))
            else:
                out.append(f"{key} = {_value(v)}")
        for name, v, arr in subs:
            if arr:
                for item in v:
                    out.append(f"\n[[{name}]]")
                    emit(f"{name}.", item)
            else:
                out.append(f"\n[{name}]")
                emit(f"{name}.", v)

    emit("", d)
    del tables
    return "\n".join(out) + "\n"
