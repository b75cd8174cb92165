"""`armguard identify` with its two noise classes per joint against one class (V_SLOW = 0), on the log study's
identification logs (runtime/logs/study.py: 40 s, last joint still for the first 55 %, degraded at 100 Hz and
1 kHz), for several seeds and held-out fractions.

    python studies/identify_noise_classes.py [--robots puma560,...] [--seeds 0,7] [--holdouts 0.5,0.25]
                                             [--v-slow 0.05]

Prints per arm, seed, rate and held-out fraction: the largest held-out RMS ratio fit / nominal spec over the
excited joints, with the default classes and with one class, the joints over 1, and the fit's RMS residual of
the moving and the slow rows per joint (default classes). About 1 min per arm and seed on one core.
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np

ROBOTS = ("planar2", "arm3", "puma560", "ur5", "panda")


def ratios(log, model, holdout):
    """(held-out / nominal RMS (n,), unexcited joints, identify's result) of one identification."""
    from armguard.runtime.logs.identify import identify_log

    r = identify_log(log, model, holdout=holdout)
    return np.array(r["validation_rms_Nm"]) / np.array(r["nominal_rms_Nm"]), r["excitation"]["unexcited_joints"], r


def over(x, exc) -> str:
    """The excited joints (1-based) whose ratio x exceeds 1."""
    return ",".join(str(i + 1) for i in range(len(x)) if exc[i] and x[i] > 1.0) or "-"


def main(argv=None) -> int:
    import armguard.runtime.logs.identify as ident
    from armguard.console import grid_table, num
    from armguard.runtime.logs.degrade import degrade_real, simulated_log
    from armguard.runtime.model import load_model

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--robots", default=",".join(ROBOTS))
    p.add_argument("--seeds", default="0,7")
    p.add_argument("--holdouts", default="0.5,0.25")
    p.add_argument("--v-slow", type=float, default=ident.V_SLOW, help="the slow class's speed, rad/s")
    a = p.parse_args(argv)
    ident.V_SLOW = a.v_slow
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    body = []
    for robot in a.robots.split(","):
        model = load_model(robot)
        for seed in map(int, a.seeds.split(",")):
            base, _ = simulated_log(robot, 40.0, seed, still_joint=model.n, still_until=0.55, model=model)
            for rate in (100.0, 1000.0):
                log = degrade_real(base, model.spec, rate, seed=seed + 10)
                for ho in map(float, a.holdouts.split(",")):
                    two, un, r = ratios(log, model, ho)
                    v_slow, ident.V_SLOW = ident.V_SLOW, 0.0
                    try:
                        one, _, _ = ratios(log, model, ho)
                    finally:
                        ident.V_SLOW = v_slow
                    exc = np.array([i + 1 not in un for i in range(model.n)])

                    sig = " ".join(f"{'-' if m is None else num(m, 2)}/{'-' if s is None else num(s, 2)}"
                                   for m, s in zip(r["noise_sigma_moving_Nm"], r["noise_sigma_slow_Nm"]))
                    body.append([robot, str(seed), str(int(rate)), str(ho), ",".join(map(str, un)) or "-",
                                 f"{two[exc].max():.3f}", over(two, exc), f"{one[exc].max():.3f}", over(one, exc), sig])
            print(grid_table(["arm", "seed", "Hz", "holdout", "unexcited", "two classes: max", "joints > 1",
                              "one class: max", "joints > 1", "residual moving/slow per joint, N m"], body[-4:]),
                  flush=True)
    print("\n" + grid_table(["arm", "seed", "Hz", "holdout", "unexcited", "two classes: max", "joints > 1",
                             "one class: max", "joints > 1", "residual moving/slow per joint, N m"], body))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
