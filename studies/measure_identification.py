"""Identification from the nominal model on shipped robots: error against the plant at 60 s, time to 2 %, and the
observable criteria the method itself uses (held-out residual, drift, saturation).

Usage: python studies/measure_identification.py OUT.json ROBOT[:PLANT.toml] ...  (60 s each, default sensors)
Prints one JSON line per robot, then the table of docs/identification.md.
"""
import json
import sys
import time
from pathlib import Path

from armguard.fileio import atomic_write_text
from armguard.runtime import load_model
from armguard.runtime.experiments.adaptive_identification import identify_robot


def table(rows) -> str:
    out = ["| robot | plant | error vs plant at 60 s | time to 2 % | held-out residual | drift | saturation "
           "| converged |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['robot']} | {r['plant']} | {100 * r['error_at_60s']:.2f} % | {r['time_to_2pct_s']:.2f} s | "
                   f"{100 * r['heldout_residual']:.2f} % | {r['drift_per_s']:.1e} /s | {r['saturation']:.2g} | "
                   f"{'yes' if r['converged'] else 'no'} |")
    return "\n".join(out)


def main(out, items):
    rows = []
    for it in items:
        robot, _, plant = it.partition(":")
        m = load_model(robot)
        t0 = time.time()
        res, ident, setup = identify_robot(m, duration=60.0, plant_spec=plant or None)
        ident.pop("a_hat")
        row = {"robot": robot, "plant": plant or "perturbed (default)",
               "error_at_60s": ident["relative_error_vs_plant"],
               "time_to_2pct_s": ident["time_to_2pct_s"], "converged": ident["converged"],
               "heldout_residual": ident["heldout_prediction_residual"], "drift_per_s": ident["drift_rate_per_s"],
               "saturation": ident["saturation_fraction"], "wall_s": time.time() - t0}
        print(json.dumps(row), flush=True)
        rows.append(row)
        atomic_write_text(Path(out), json.dumps(rows, indent=1) + "\n")
    print(table(rows))


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
