"""Stuck encoder or still joint: the fail-safe's stuck-encoder check (runtime/control/faultcheck.py) on runs
where a joint is physically still (held by stiction, pinned against a wall) and on runs with a truly stuck
encoder (sim/sensors.py fault injection). Prints one row per case: the fault the monitor declared (kind,
joint, time) or none, and for the injected faults the latency after the injection.

Usage: python scripts/stuck_vs_still.py [--cases still,stuck] [--thresholds PUMA.json]
  still   puma560, the `identify` motion for 10 s (estimate from `armguard calibrate puma560`, residual
          detector with the reversal band, default reaction `stop`), noise-free and default encoders; the
          same motion on a plant whose friction rose 30 % with Stribeck (Fs = 1.5 Fc), detector none; arm3
          pressing its forearm on a rigid wall (the clamp scenario with a wall), residual detector with
          reaction none, and detector none. PUMA.json is made with `armguard calibrate puma560` if not given.
  stuck   arm3 (each joint) and puma560 (joints 2, 3, 5, 6): the encoder frozen at 0.8 s for 0.7 s in a 1.5 s
          run (tests/test_faults.py's set-up), finite-difference velocity, detector none.
"""
import argparse
import os
import subprocess
import sys
import tempfile

from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate

NOISE_FREE = {"sensors": {"q_noise_quanta": 0.0}}
CHANGED = {"friction_scale_v": 1.3, "friction_scale_c": 1.3, "stribeck": 1.5}


def _fault(r):
    f = r.fault
    return "none" if f is None else f"{f['kind']} j{f['joint']} at {f['t_s']:.3f} s"


def _identify(robot, detector, plant=None, initial="calibrated", reversal_band=False):
    sc = load_scenario("identify", robot).replace(duration=10.0, controller={"initial": initial},
                                                  detector={"kind": detector, "reversal_band": reversal_band})
    return sc if plant is None else sc.replace(plant=plant)


def _wall(detector, reaction, plant=None):
    sc = load_scenario("clamp")
    ob = {**sc.obstacles[0], "kind": "wall"}
    ob.pop("region", None)
    sc = sc.replace(obstacles=(ob,), detector={"kind": detector}, reaction={"kind": reaction})
    return sc if plant is None else sc.replace(plant=plant)


def still_cases(thr):
    from armguard.runtime.control.calibration import load_calibration

    cal = load_calibration(thr)
    for enc, pl in (("noise-free", NOISE_FREE), ("default", None)):
        r = simulate(_identify("puma560", "residual", pl, reversal_band=True), calibration=cal)
        yield f"puma560 identify, calibrated, residual + band, stop, {enc} encoders", r, None
    for enc, pl in (("noise-free", {**CHANGED, **NOISE_FREE}), ("default", CHANGED)):
        r = simulate(_identify("puma560", "none", pl, initial="nominal"))
        yield f"puma560 identify, friction +30 % + Stribeck 1.5, detector none, {enc} encoders", r, None
    for enc, pl in (("noise-free", NOISE_FREE), ("default", None)):
        for det, react in (("residual", "none"), ("none", "none")):
            r = simulate(_wall(det, react, pl))
            yield f"arm3 forearm on a rigid wall, detector {det}, reaction {react}, {enc} encoders", r, None


def stuck_cases():
    for robot, joints in (("arm3", (1, 2, 3)), ("puma560", (2, 3, 5, 6))):
        base = load_scenario("identify", robot)
        for j in joints:
            f = {"kind": "stuck", "joint": j, "start": 0.8, "duration": 0.7}
            sc = base.replace(robot=robot, duration=1.5, obstacles=(), seed=4, controller={"initial": "true"},
                              trajectory={"kind": "fourier", "period": 4.0, "amplitude": 0.4, "candidates": 1},
                              detector={"kind": "none"}, faults=(f,),
                              plant={"sensors": {"counts_per_rev": 131072, "velocity": "fd", "delay_steps": 1}})
            yield f"{robot} encoder {j} stuck at 0.8 s", simulate(sc), 0.8


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="still,stuck")
    ap.add_argument("--thresholds")
    a = ap.parse_args(argv)
    cases = a.cases.split(",")
    gens = []
    if "still" in cases:
        thr = a.thresholds
        if thr is None:
            thr = os.path.join(tempfile.mkdtemp(prefix="stuck-vs-still-"), "puma560.json")
            subprocess.run([sys.executable, "-m", "armguard.cli", "calibrate", "puma560", "--out", thr, "-q"],
                           check=True)
        gens.append(still_cases(thr))
    if "stuck" in cases:
        gens.append(stuck_cases())
    for g in gens:
        for name, r, t0 in g:
            lat = "" if t0 is None or r.fault is None else f"  latency {(r.fault['t_s'] - t0) * 1e3:.0f} ms"
            print(f"{name:<90} fault: {_fault(r)}{lat}", flush=True)


if __name__ == "__main__":
    main()
