"""The simulated plant's fast path: the per-step numerics of `sim.plant.Plant` in the hand-written C of a model
library (runtime/native/csrc/plant.c), bit-identical to the numpy / math code in plant.py and sensors.py,
which stays the reference (tests/test_plant_kernels.py) and takes every case the C does not cover: sensor
faults, Stribeck friction, a slow viscously stiff joint (the implicit viscous step), substeps, obstacles, and
the periods in which an event acts (between an event's pulses its plant takes the fast path).
`Plant.use_kernels(lib)` turns it on; the simulator does (`simulation.loop.simulate`).
"""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pybullet as p


def use_kernels(plant, lib) -> dict:
    """Bind the sensors' sample and the friction to `lib`'s kernels (None: both off); returns which are on."""
    on = {"sensors": plant.sensors.use_kernels(lib), "friction": False}
    fn = getattr(lib, "armguard_friction_cmd", None) if lib is not None else None
    plant._cf = None
    if fn is not None and plant.friction.Fs is None:
        from armguard.runtime.native.plant import FrictionStruct

        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p]
        fr, n = plant.friction, plant.n
        keep = [np.ascontiguousarray(x, float).copy() for x in (fr.Fv, fr.Fc, plant._v_implicit)]
        keep.append(plant._viscous_stiff.astype(np.uint8))
        buf_in, out, motor, cur = np.zeros(2 * n), np.zeros(n), np.zeros(n), np.zeros(n)
        st = FrictionStruct(n=n, stiff_possible=plant._stiff_possible, inv_eps=1.0 / fr.v_eps,
                            fv=keep[0].ctypes.data, fc=keep[1].ctypes.data, v_implicit=keep[2].ctypes.data,
                            viscous_stiff=keep[3].ctypes.data, in_=buf_in.ctypes.data, out=out.ctypes.data,
                            motor=motor.ctypes.data, motor_cur=cur.ctypes.data)
        plant._cf = (fn, st, ctypes.addressof(st), buf_in, out, motor, cur, keep)
        plant._cf_motor = None          # the plant._motor list that motor_cur mirrors (None: resync)
        plant._cf_step = step
        on["friction"] = True
    return on


def step(plant, tau, t0) -> bool:
    """Plant.step's body through the C friction for a quiet period (`Plant._quiet`: one substep, no obstacle, no
    event acting; the caller checked) (tau (n,) float array, t0 the period's start, s); False when the step is
    not one the kernel covers (the caller then runs its own path, from the start)."""
    cf = plant._cf
    if plant._motor is not plant._cf_motor:        # the motors were set elsewhere (brake, reload, Python path)
        cf[6][:] = plant._motor
        plant._cf_motor = plant._motor
    np.concatenate((tau, plant._qd), out=cf[3])
    rc = cf[0](cf[2])
    if rc == 4:                                    # a slow viscously stiff joint: the implicit path (Python)
        return False
    if rc & 2:                                     # the explicit law; slow joints' Coulomb part on their motors
        motor = cf[5].tolist()
        p.setJointMotorControlArray(plant.body, plant.joints, p.VELOCITY_CONTROL, targetVelocities=plant._zeros,
                                    forces=motor, **plant._cid)
        plant._motor = plant._cf_motor = motor
    if rc & 1:
        plant.implicit_steps += 1
    plant._advance(t0, cf[4].tolist, True)
    return True


def loud_steps(plant, steps: int) -> np.ndarray | None:
    """The control steps k < steps (from the plant's reset) that are not quiet (`Plant._quiet` at t0 = k dt is
    False because an event acts), sorted (int64); None when some event has no force profile (then no step is
    known quiet). Each event is evaluated exactly as `_quiet` does, at the steps around its [start, end]
    window; outside it its profile is 0 by construction (sim.events.ForceEvent.profile)."""
    loud = set()
    cdt, half = plant.control_dt, 0.5 * plant.physics_dt
    for ev in plant.events:
        if not (hasattr(ev, "profile") and hasattr(ev, "start") and hasattr(ev, "end")):
            return None
        lo = max(0, int(math.floor((ev.start - half) / cdt)) - 2)
        hi = steps if not math.isfinite(ev.end) else min(steps, int(math.ceil((ev.end - half) / cdt)) + 3)
        for k in range(lo, hi):
            if ev.profile(k * cdt + half) != 0.0:
                loud.add(k)
    return np.array(sorted(loud), dtype=np.int64)
