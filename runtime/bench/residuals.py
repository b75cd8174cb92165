"""Residuals of the detection benchmark re-run offline on a simulated run's log (the open-loop cases: the run
does not depend on the detector, so one adaptive run serves every residual). Units: N m, s."""

from __future__ import annotations

import numpy as np


def logged_residual(run, model, a_fix, **options) -> np.ndarray:
    """(N, n) N m the Monitor's residual (MonitorOptions(**options), fault checks off) re-run on a run's logged
    measurements (q_meas, qd_meas, tau_mon and the sample stamps), the estimate fixed at a_fix (p_b,); 0 where
    the monitor did not run (braking after a fault: no stamp), as the in-loop residual logs are."""
    from armguard.runtime.control.monitor import Monitor, MonitorOptions

    mon = Monitor(model, None, MonitorOptions(check_faults=False, dt0=run.dt, **options),
                  a_hat=np.asarray(a_fix, float).copy())
    q, qd = np.asarray(run.log["q_meas"], float), np.asarray(run.log["qd_meas"], float)
    tau, t = np.asarray(run.log["tau_mon"], float), np.asarray(run.log["t_meas"], float)
    out = np.zeros_like(q)
    for k in np.flatnonzero(np.isfinite(t)):
        out[k] = mon.update(float(t[k]), q[k], qd[k], tau[k]).residual
    return out
