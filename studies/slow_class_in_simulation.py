"""What the simulated calibration would choose if it offered sigma's slow class (it does not; docs/calibration.md,
"Sigma's slow class"): the default calibration's runs (`experiments.runs.calibration_segments`, 6 x 20 s of the
identify motion from the estimate of a thresholds file), each segment given the slow weight of its measured
velocity (`detectors.SlowClass.weights`), then `thresholds.choose_rule`. Prints per detector k, sigma, rho and
the rule's `origin` (the band and slow-class decisions with their mean thresholds).

    nice -n 5 .venv/bin/python studies/slow_class_in_simulation.py ROBOT THRESHOLDS.json
"""

from __future__ import annotations

import sys

import numpy as np


def main(argv=None) -> int:
    import armguard.runtime.experiments.runs as RU
    from armguard.runtime.control import thresholds as TH
    from armguard.runtime.control.calibration import load_calibration
    from armguard.runtime.control.detectors import SlowClass
    from armguard.runtime.experiments.adaptive_identification import identification_scenario
    from armguard.runtime.model import load_model

    robot, path = (argv if argv is not None else sys.argv[1:])[:2]
    m = load_model(robot)
    runs, simulate = [], RU.simulate

    def keep_run(*a, **k):          # the runs calibration_segments makes, for their measured velocity
        r = simulate(*a, **k)
        runs.append(r)
        return r

    RU.simulate = keep_run
    try:
        cal = load_calibration(path, m)
        sc = identification_scenario(m.name, duration=20.0, seed=100)
        segs, _, _, dt = RU.calibration_segments(sc, m, np.array(cal.a_hat), ("residual", "momentum"), 6)
    finally:
        RU.simulate = simulate
    st = TH.STRUCTURE
    for d in ("residual", "momentum"):
        s3 = []
        for (r, b), run in zip(segs[d], runs):
            keep = run.t > 0.2                     # calibration_segments' skip
            w = SlowClass.weights(run.t[keep], np.asarray(run.log["qd_meas"])[keep], st["slow_velocity"],
                                  st["slow_hold_s"])
            s3.append((r, b, w))
        out = TH.choose_rule(s3, dt)
        ru = out["rule"]
        print(f"{robot} {d}: k {np.round(ru['k'], 2).tolist()}, sigma {np.round(out['sigma'], 3).tolist()}, "
              f"slow class {None if ru['slow_scale'] is None else np.round(ru['slow_scale'], 2).tolist()}")
        print("   ", ru["origin"].split("; ", 1)[-1])
    return 0


if __name__ == "__main__":
    sys.exit(main())
