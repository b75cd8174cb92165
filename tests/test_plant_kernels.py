"""The plant's C numerics (runtime/native/csrc/plant.c) against the numpy / math paths they replace, bit for bit:
the sensors' fault-free finite-difference sample and the explicit smooth friction of a one-substep step."""

from __future__ import annotations

import math

import numpy as np
import pytest

from armguard.runtime.model import load_model
from armguard.sim.plant import Plant
from armguard.sim.sensors import SensorFault, SensorModel, Sensors


@pytest.fixture(scope="module")
def lib():
    return load_model("arm3")._lib


def _model(noise_quanta, counts, delay):
    q_noise = noise_quanta * 2 * math.pi / counts if counts else 1e-5 * noise_quanta
    return SensorModel(counts_per_rev=counts, q_noise=q_noise, velocity="fd", delay_steps=delay, seed=5)


@pytest.mark.parametrize("noise_quanta, counts, delay", [(0.5, 2**18, 1), (0.0, 2**16, 0), (2.0, None, 2),
                                                         (0.0, None, 1)])
def test_sensor_kernel_is_the_numpy_sample(lib, noise_quanta, counts, delay):
    """3000 samples (the noise block of 1024 rows refilled twice), a reset half-way, and a fault added
    at sample 2500 (the numpy path takes over from the C sample's state): every measurement equal."""
    m = _model(noise_quanta, counts, delay)
    c, ref = Sensors(m, 3, 1e-3), Sensors(m, 3, 1e-3)
    assert c.use_kernels(lib) and not ref.use_kernels(None)
    rng = np.random.default_rng(0)
    q0, qd0 = rng.normal(size=3), rng.normal(size=3)
    for s in (c, ref):
        s.reset(q0, qd0)
    used = 0
    for k in range(3000):
        # a smooth path plus jumps: the differences then carry full mantissas (on a smooth path alone,
        # x / dt and x * (1 / dt) happened to agree on every sample, so the test missed that change)
        q, qd = q0 + 1e-3 * k * qd0 + 0.01 * np.sin(k / 50.0) + 0.3 * rng.normal(size=3), qd0
        if k == 1500:
            for s in (c, ref):
                s.reset(q, qd)
        if k == 2500:
            for s in (c, ref):
                s.add_fault(SensorFault(kind="spike", joint=2, start=2.6, magnitude=1e-3))
        c.sample(q, qd)
        used += c._c_live
        ref.sample(q, qd)
        a, b = c.measure(), ref.measure()
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]), k
    assert used >= 2400          # the kernel took the fault-free samples


def test_sensor_kernel_is_off_for_a_true_velocity(lib):
    assert not Sensors(SensorModel(velocity="true", qd_noise=0.01), 3, 1e-3).use_kernels(lib)


@pytest.mark.parametrize("robot, v0", [("arm3", 1.0), ("ur5", 0.02)])
def test_friction_kernel_is_the_python_step(robot, v0):
    """Two plants, one through the C friction, driven by the same torques for 1.5 s from qd0 = v0, braked for
    30 ms at 0.8 s (the motors set elsewhere: the kernel resyncs): the true states, the measurements and the
    motor settings equal bit for bit at every step. On arm3 the kernel carried slow joints (Coulomb on the
    motor) and fast ones; the ur5's viscously stiff wrist takes the implicit path, the fall-back."""
    lib = load_model(robot)._lib
    plants = [Plant(robot, sensors=_model(0.5, 2**18, 1)) for _ in range(2)]
    try:
        on = plants[0].use_kernels(lib)
        assert on == {"sensors": True, "friction": True}
        n = plants[0].n
        q0 = np.full(n, 0.3)
        for pl in plants:
            pl.reset(q0, np.full(n, v0))
        codes = []
        cf = plants[0].native()
        fn = cf.fn

        def recording(addr, _fn=fn):
            rc = _fn(addr)
            codes.append(rc)
            return rc

        cf.fn = recording
        for k in range(1500):
            tau = 8.0 * np.sin(np.arange(n) + k / 80.0)
            for pl in plants:
                if 800 <= k < 830:
                    pl.brake()
                else:
                    if k == 830:
                        pl.release_brake()
                    pl.step(tau)
            a, b = plants[0].state(), plants[1].state()
            assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]), k
            ma, mb = plants[0].measure(), plants[1].measure()
            assert np.array_equal(ma[0], mb[0]) and np.array_equal(ma[1], mb[1]), k
            assert plants[0]._motor == plants[1]._motor, k
        assert plants[0].implicit_steps == plants[1].implicit_steps
        codes = np.array(codes)
        if robot == "arm3":
            assert np.sum(codes == 0) > 500 and np.sum(codes & 1) > 100 and np.sum(codes & 2) > 5
        else:
            assert np.sum(codes == 4) > 0 and plants[0].implicit_steps > 0
    finally:
        for pl in plants:
            pl.close()


def test_stribeck_friction_keeps_the_numpy_path(lib):
    from armguard.sim.friction import Friction

    fr = Friction.from_spec(Plant("arm3").spec, stribeck=1.5)
    with Plant("arm3", friction=fr) as pl:
        assert pl.use_kernels(lib)["friction"] is False


def test_quiet_periods_between_events_equal_the_general_loop(monkeypatch):
    """A plant with two force pulses takes the one-substep fast path (and the C friction) in the periods where
    no pulse acts; against the same plant forced through the general substep loop every period (events
    evaluated, truth log accumulated), the true states, the measurements and the truth log's rows are equal bit
    for bit, through both pulses."""
    from armguard.sim import events as E

    lib = load_model("arm3")._lib
    fast, ref = (Plant("arm3", sensors=_model(0.5, 2**18, 1)) for _ in range(2))
    try:
        fast.use_kernels(lib)
        monkeypatch.setattr(ref, "_quiet", lambda t0: False)            # the general loop, every period
        for pl in (fast, ref):
            pl.add(E.pulse(3, 40.0, 0.30, 0.05, direction=(0.0, 0.0, 1.0), point=(0.1, 0.0, 0.0), name="a"))
            pl.add(E.step(2, 15.0, 0.60, 0.02, direction=(1.0, 0.0, 0.0), name="b"))
            pl.reset(np.full(3, 0.3), np.full(3, 1.0))
        quiet = 0
        for k in range(900):
            tau = 8.0 * np.sin(np.arange(3) + k / 80.0)
            quiet += fast._quiet(fast.steps * fast.control_dt)
            for pl in (fast, ref):
                pl.step(tau)
            assert np.array_equal(fast.state()[0], ref.state()[0]) and np.array_equal(fast.state()[1], ref.state()[1])
            assert all(np.array_equal(a, b) for a, b in zip(fast.measure(), ref.measure())), k
        for attr in ("t", "link_force", "tau_ext", "source_force"):
            assert np.array_equal(getattr(fast.log, attr), getattr(ref.log, attr)), attr
        assert fast.log.first_contact == ref.log.first_contact and fast.log.first_contact["a"] is not None
        assert 800 < quiet < 900                   # the pulses' 70 periods took the general loop
    finally:
        fast.close()
        ref.close()
