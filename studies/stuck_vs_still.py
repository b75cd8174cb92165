"""Stuck encoder or still joint: the fail-safe's stuck-encoder check (runtime/control/faultcheck.py) on runs
where a joint is physically still (held by stiction, pinned against a wall) and on runs with a truly stuck
encoder (sim/sensors.py fault injection). Prints one row per case: the fault the monitor declared (kind,
joint, time) or none, and for the injected faults the latency after the injection.

Usage: python studies/stuck_vs_still.py [--cases still,stuck,torque] [--thresholds PUMA.json]
  still   puma560, the `identify` motion for 10 s (estimate from `armguard calibrate puma560`, residual
          detector with the reversal band, default reaction `stop`), noise-free and default encoders; the
          same motion on a plant whose friction rose 30 % with Stribeck (Fs = 1.5 Fc), detector none; arm3
          pressing its forearm on a rigid wall (the clamp scenario with a wall), residual detector with
          reaction none, and detector none. PUMA.json is made with `armguard calibrate puma560` if not given.
  stuck   arm3 (each joint) and puma560 (joints 2, 3, 5, 6): the encoder frozen at 0.8 s for 0.7 s in a 1.5 s
          run (tests/test_faults.py's set-up), finite-difference velocity, detector none.
  torque  could the commanded torque tell them apart? The stuck cases and the friction-changed puma560 run
          again with the stuck check off; wherever the check's other conditions hold (frozen >= stuck_s, the
          desired moved on and away, velocity derived from q), the largest |tau_j - G^_j(q)| / Fc^_j: the torque
          beyond gravity the joint would have to hold still, in multiples of the estimated Coulomb level.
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
    for name, sc, t0 in _stuck_scenarios():
        yield name, simulate(sc), t0


def _stuck_scenarios():
    for robot, joints in (("arm3", (1, 2, 3)), ("puma560", (2, 3, 5, 6))):
        base = load_scenario("identify", robot)
        for j in joints:
            f = {"kind": "stuck", "joint": j, "start": 0.8, "duration": 0.7}
            sc = base.replace(robot=robot, duration=1.5, obstacles=(), seed=4, controller={"initial": "true"},
                              trajectory={"kind": "fourier", "period": 4.0, "amplitude": 0.4, "candidates": 1},
                              detector={"kind": "none"}, faults=(f,),
                              plant={"sensors": {"counts_per_rev": 131072, "velocity": "fd", "delay_steps": 1}})
            yield f"{robot} encoder {j} stuck at 0.8 s", sc, 0.8


def _no_stuck_check():
    from armguard.runtime.simulation import loop

    orig = loop.monitor_for

    def monitor_for(*args, **kw):
        m = orig(*args, **kw)
        m.opt.stuck_s = 1e9
        m.faults = type(m.faults)(m.model, m.opt)      # the check reads its options at construction
        m._fused = None
        return m

    loop.monitor_for = monitor_for
    return orig


def net_torque(name, sc, travel=0.05, stuck_s=0.03):
    """Per joint: when the stuck check's other conditions first hold, and the largest |tau - G^(q)| / Fc^ then."""
    import numpy as np

    from armguard.runtime.model import load_model

    model = load_model(sc.robot)
    r = simulate(sc, model=model)
    L, t, n = r.log, r.t, model.n
    qm, qd, tau, qdes = L["q_meas"], L["qd_meas"], L["tau_mon"], L["q_des"]
    fc_idx = [model.base_param_names.index(f"Fc{i + 1}") for i in range(n)]
    ai = np.searchsorted(r.a_log_t, t, side="right") - 1
    changed_at, qdes_at, seen = np.zeros(n), qdes[0].copy(), {}
    for k in range(1, len(t)):
        same = qm[k] == qm[k - 1]
        changed_at[~same], qdes_at[~same] = t[k], qdes[k][~same]
        cand = (same & (t[k] - changed_at >= stuck_s - 1e-9) & (np.abs(qdes[k] - qdes_at) > travel)
                & (np.abs(qdes[k] - qm[k]) > travel) & (qd[k] == 0.0))
        if cand.any():
            a = r.a_log[max(ai[k], 0)]
            g = model.G(qm[k], a)
            for j in np.flatnonzero(cand):
                x = abs(tau[k, j] - g[j]) / max(a[fc_idx[j]], 1e-12)
                first, mx = seen.get(j, (t[k], 0.0))
                seen[j] = (first, max(mx, x))
    rows = [f"j{j + 1} from {f:.3f} s: max {m:.2f} Fc^" for j, (f, m) in sorted(seen.items())]
    return f"{name:<70} " + ("; ".join(rows) or "never")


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
    if "torque" in cases:
        _no_stuck_check()
        print("the torque beyond gravity on a joint where the stuck check's other conditions hold:")
        print(net_torque("puma560 identify, friction +30 % + Stribeck 1.5, noise-free (still)",
                         _identify("puma560", "none", {**CHANGED, **NOISE_FREE}, initial="nominal")))
        for name, sc, _ in _stuck_scenarios():
            print(net_torque(name + " (stuck)", sc))
    for g in gens:
        for name, r, t0 in g:
            lat = "" if t0 is None or r.fault is None else f"  latency {(r.fault['t_s'] - t0) * 1e3:.0f} ms"
            print(f"{name:<90} fault: {_fault(r)}{lat}", flush=True)


if __name__ == "__main__":
    main()
