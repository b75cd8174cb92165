"""Where the residuals' noise lives: the fraction of variance above 20-200 Hz, and the sigma a causal moving
average of m samples leaves, for eps, the momentum observer's residual (K_O = 50 /s) and the "id" residual
(120 rad/s), on a 30 s converge run of ROBOT (default sensors: 2^18 counts, 0.5 quanta, finite-difference
velocity) that starts from the estimate a first 30 s run identified from the nominal model (the observer and
the id residual run on that fixed estimate, as in the benchmark); statistics after 15 s.

    python studies/residual_spectrum.py [ROBOT] -> bench/results/residual_spectrum_ROBOT.json
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from armguard.fileio import write_json
from armguard.runtime.bench import jobs as J
from armguard.runtime.control.prefilter import moving_average
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate


def main(robot="arm3"):
    sc = load_scenario("converge", robot_override=robot).replace(duration=30.0, detector={"kind": "none"})
    ident = simulate(sc, record=False)
    r = simulate(sc, a0=ident.a_hat, record_momentum=True, momentum_gain=50.0)
    res = {"eps": r.log["eps"], "momentum": r.log["r_mom"],
           "id": J.id_residual(r, J._model(robot), r.a_log[0], bandwidth=120.0, prefilter_ms=0.0)}
    rows = []
    for name, x in res.items():
        e = np.asarray(x, float)[r.t > 15.0]
        e = e - e.mean(axis=0)
        F = np.abs(np.fft.rfft(e, axis=0)) ** 2
        f = np.fft.rfftfreq(len(e), r.dt)
        row = {"residual": name, "sigma_Nm": e.std(axis=0).round(4).tolist(),
               "variance_fraction_above_Hz": {str(fc): (F[f > fc].sum(axis=0) / F.sum(axis=0)).round(3).tolist()
                                              for fc in (20, 50, 100, 200)},
               "sigma_ratio_after_moving_average": {str(m): (moving_average(e, m)[m:].std(axis=0) / e.std(axis=0))
                                                    .round(3).tolist() for m in (2, 4, 8, 16)}}
        rows.append(row)
        print(name, row)
    write_json(Path(f"bench/results/residual_spectrum_{robot}.json"),
               {"robot": robot, "how": __doc__.strip().splitlines()[0], "rows": rows})


if __name__ == "__main__":
    main(*sys.argv[1:2])
