"""Description apart from state: two controllers and two monitors of one robot in one process are independent.

`load_model` returns one cached Model per compiled library (its description). Every controller and monitor
owns its own workspace (the generated functions' buffers), so two of them on one Model, stepped in turn
sample by sample, give what each gives when it runs alone. The same code runs on the same inputs in one
process on one host, so the comparison is exact.
"""

from __future__ import annotations

import numpy as np
import pytest

from armguard.runtime.control.controllers import AdaptiveController, PDFFController, friction_bounds
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.model import load_model
from armguard.runtime.scenarios.build import controller_for, trajectory_for
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import monitor_for

STEPS = 1500
DT = 1e-3


def _stream(model, traj, seed):
    """Measured q, qd (STEPS, n): the desired path plus a smooth deterministic tracking error."""
    rng = np.random.default_rng(seed)
    k = np.arange(STEPS)[:, None]
    err = 0.01 * np.sin(2 * np.pi * k / 700.0 + rng.uniform(0, 6, model.n))
    return traj.q[:STEPS] + err, traj.qd[:STEPS] + 0.3 * np.cos(2 * np.pi * k / 700.0 + rng.uniform(0, 6, model.n))


def _controller(i, sc, model, traj):
    """Four builds on one Model: two default controllers (composite least squares, the product) from different
    initial estimates, a plain gradient law with a Gamma matrix and other gains, a PD + feed-forward."""
    a, n = model.nominal_base_params, model.n
    if i == 0:
        return controller_for(sc, model, traj)
    if i == 1:
        return controller_for(sc, model, traj, a0=1.3 * a)
    if i == 2:
        return AdaptiveController(model, 0.8 * a, np.full(n, 7.0), np.full(n, 3.0), 0.02 * np.eye(model.p_b), DT,
                                  bounds=friction_bounds(model), tau_max=model.spec.limits()["tau_max"])
    return PDFFController(model, 1.1 * a, np.full(n, 90.0), np.full(n, 12.0), DT)


def _monitor(j, sc, model, ctrl):
    """A residual monitor on controller 0's live estimate (the simulator's), a momentum monitor on 1's."""
    if j == 0:
        return monitor_for(sc, model, ctrl, "residual")
    opts = MonitorOptions(detector="momentum", dt0=DT, observer_gain=40.0, arm_after_s=0.2)
    return Monitor(model, None, opts, a_hat=ctrl.a_hat)


def _step_all(ctrls, mons, k, q, qd, traj, out):
    for i, c in enumerate(ctrls):
        tau_a, tau_d, s = c.step(q[k], qd[k], traj.q[k], traj.qd[k], traj.qdd[k], adapt=True)
        out[f"c{i}"].append(np.concatenate([tau_a, tau_d, s, c.a_hat]))
    for j, (m, c) in enumerate(zip(mons, ctrls)):
        st = m.update(k * DT, q[k], qd[k], c.tau_cmd if hasattr(c, "tau_cmd") else c.tau_a, traj.q[k], traj.qd[k],
                      traj.qdd[k], tau_ref=c.tau_d)
        out[f"m{j}"].append(np.concatenate([st.residual, st.threshold, [st.alarm, st.active, st.fault is not None]]))


@pytest.mark.parametrize("robot", ["arm3", "panda"])
def test_two_controllers_two_monitors_independent(robot):
    sc = load_scenario("converge", robot_override=robot)
    model = load_model(robot)
    traj = trajectory_for(sc, model.spec, model=model)
    q, qd = _stream(model, traj, 0)

    # together: all built first, then stepped in turn, sample by sample
    ctrls = [_controller(i, sc, model, traj) for i in range(4)]
    mons = [_monitor(j, sc, model, ctrls[j]) for j in range(2)]
    together = {k: [] for k in ("c0", "c1", "c2", "c3", "m0", "m1")}
    for k in range(STEPS):
        _step_all(ctrls, mons, k, q, qd, traj, together)

    # alone: each controller (and its monitor) built and run with no other controller or monitor built
    alone = {}
    for i in range(4):
        c = _controller(i, sc, model, traj)
        m = [_monitor(i, sc, model, c)] if i < 2 else []
        res = {"c0": [], "m0": []}
        for k in range(STEPS):
            _step_all([c], m, k, q, qd, traj, res)
        alone[f"c{i}"] = res["c0"]
        if m:
            alone[f"m{i}"] = res["m0"]

    for key in together:
        a, b = np.array(together[key]), np.array(alone[key])
        assert a.shape == b.shape, key
        assert np.isfinite(a).all(), key
        assert np.array_equal(a, b), f"{key}: first difference at step {int(np.argwhere(a != b)[0][0])}"
    # the runs are not trivially equal to each other: the two default controllers differ
    assert not np.array_equal(np.array(together["c0"]), np.array(together["c1"]))


def test_model_description_is_read_only():
    model = load_model("arm3")
    with pytest.raises((ValueError, AttributeError)):
        model.nominal_base_params[0] = 1.0
    with pytest.raises(AttributeError):
        model.n = 4


def test_workspace_slots_go_back():
    """A workspace's fast call slots return to the library when it is collected (a benchmark builds hundreds
    of controllers), and the call works the same without a slot (the 5-argument entry)."""
    import gc

    from armguard.runtime.model.cfunction import slot_pool

    model = load_model("arm3")
    f = model.functions["H"]
    pool = slot_pool(model.lib)
    gc.collect()
    free0 = pool.free
    q = np.array([0.1, -0.4, 0.7])
    want = f(q, model.nominal_base_params)
    kept = []
    for _ in range(3 * free0):               # more than the slots: the last ones run without a slot
        ws = f.workspace()
        ws.inputs.q[:] = q
        ws.inputs.a_b[:] = model.nominal_base_params
        assert ws.raw() == 0
        assert np.array_equal(ws.outputs.H.reshape(3, 3).T, want)
        kept.append(ws)
    assert pool.free == 0
    del kept, ws
    gc.collect()
    assert pool.free == free0
