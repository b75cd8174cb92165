"""The simulated plant's fast path: the per-step numerics of `sim.plant.Plant` in the hand-written C of a model
library (runtime/native/csrc/plant.c), bit-identical to the numpy / math code in friction_step.py and sensors.py,
which stays the reference (tests/test_plant_kernels.py) and takes every case the C does not cover: sensor
faults, Stribeck friction, a slow viscously stiff joint (the implicit viscous step), substeps, obstacles, and
the periods in which an event acts (between an event's pulses its plant takes the fast path).
`Plant.use_kernels(lib)` turns it on; the simulator does (`simulation.loop.simulate`).
Owned by the Plant (`Plant.native()`); the plant's state it reads and writes goes through the Plant's public
interface (`stiffness`, `motor`, `qd_now`, `advance`).
"""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pybullet as p


class NativeFriction:
    """The plant's C friction (`armguard_friction_cmd`, plant.c), bound to one Plant: its struct, its input
    (tau | qd), its outputs (the torques, the velocity motors' forces) and the motors' forces the C last saw.
    `Plant.native()` hands it to the simulator's calm steps (runtime/simulation/calm_steps.py)."""

    @classmethod
    def bind(cls, plant, lib) -> "NativeFriction | None":
        """The C friction for `plant` from `lib` (None: the library lacks it, or the friction has Stribeck)."""
        fn = getattr(lib, "armguard_friction_cmd", None) if lib is not None else None
        if fn is None or plant.friction.Fs is not None:
            return None
        return cls(plant, fn)

    def __init__(self, plant, fn):
        from armguard.runtime.native.plant import FrictionStruct

        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p]
        fr, n = plant.friction, plant.n
        v_implicit, viscous_stiff, stiff_possible = plant.stiffness()
        keep = [np.ascontiguousarray(x, float).copy() for x in (fr.Fv, fr.Fc, v_implicit)]
        keep.append(viscous_stiff.astype(np.uint8))
        self.inputs, self.out, self.motor, self.motor_cur = np.zeros(2 * n), np.zeros(n), np.zeros(n), np.zeros(n)
        self.struct = FrictionStruct(n=n, stiff_possible=stiff_possible, inv_eps=1.0 / fr.v_eps,
                                     fv=keep[0].ctypes.data, fc=keep[1].ctypes.data, v_implicit=keep[2].ctypes.data,
                                     viscous_stiff=keep[3].ctypes.data, in_=self.inputs.ctypes.data,
                                     out=self.out.ctypes.data, motor=self.motor.ctypes.data,
                                     motor_cur=self.motor_cur.ctypes.data)
        self.fn, self.address, self._keep = fn, ctypes.addressof(self.struct), keep
        self.synced = None          # the plant.motor list that motor_cur mirrors (None: resync)

    def sync_motors(self, plant) -> None:
        """motor_cur = the plant's velocity motors' forces when they were set elsewhere (brake, reload, Python)."""
        if plant.motor is not self.synced:
            self.motor_cur[:] = plant.motor
            self.synced = plant.motor

    def set_motors(self, plant, motor: list) -> None:
        """The motors' forces the C changed, on the plant's record (PyBullet already set)."""
        plant.motor = self.synced = motor

    def step(self, plant, tau, t0) -> bool:
        """Plant.step's body through the C friction for a quiet period (`Plant._quiet`: one substep, no obstacle,
        no event acting; the caller checked) (tau (n,) float array, t0 the period's start, s); False when the step
        is not one the kernel covers (the caller then runs its own path, from the start)."""
        if plant.motor is not self.synced:             # the motors were set elsewhere (brake, reload, Python path)
            self.motor_cur[:] = plant.motor
            self.synced = plant.motor
        np.concatenate((tau, plant.qd_now), out=self.inputs)
        rc = self.fn(self.address)
        if rc == 4:                                    # a slow viscously stiff joint: the implicit path (Python)
            return False
        if rc & 2:                                     # the explicit law; slow joints' Coulomb part on their motors
            motor = self.motor.tolist()
            p.setJointMotorControlArray(plant.body, plant.joints, p.VELOCITY_CONTROL, targetVelocities=plant.zeros,
                                        forces=motor, **plant.client_kw)
            self.set_motors(plant, motor)
        if rc & 1:
            plant.implicit_steps += 1
        plant.advance(t0, self.out.tolist, True)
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
