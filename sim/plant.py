"""The PyBullet plant: a torque-controlled arm built from a RobotSpec, one physics client per plant.

Set-up (each item says why it matters):

- URDF from ``armguard.sim.urdf`` loaded with ``URDF_USE_INERTIA_FROM_FILE`` and a fixed base;
- ``changeDynamics`` linearDamping = angularDamping = jointDamping = 0, sleeping disabled
  (a still multibody would otherwise be put to sleep), maxJointVelocity raised from 100 rad/s;
- the default velocity motors disabled (VELOCITY_CONTROL with force 0), torques by TORQUE_CONTROL;
- gravity from the spec; physics step = control_dt / physics_substeps, semi-implicit Euler
  (PyBullet: qd += qdd h, then q += qd h).

Each substep applies tau (held over the control period) minus the plant's joint friction
(``armguard.sim.friction``, evaluated at the substep's start velocity), the external-force events and
the compliant obstacles' penalty forces (all from the substep's start state); after it, the rigid
obstacles read their contacts. The ground truth lands in ``plant.log``
(``armguard.sim.truth``). Obstacles and events are added with ``plant.add(...)``
(``armguard.sim.world``, ``armguard.sim.events``).

Payload: attaching it *reloads* the arm from a URDF whose last link carries the payload (state kept,
obstacles re-bound; ``armguard.sim.plant_body``, which says why), so ``plant.body`` changes then.

Stiff friction: on joints too stiff for explicit friction at the physics step, the Coulomb part goes to
PyBullet's velocity motor (solved implicitly) and stiff viscous friction is taken by backward Euler;
elsewhere friction is the explicit smooth law and the step matches tau = ID(q, qd, qdd) exactly
(``armguard.sim.friction_step``, which gives the criteria and the measurements).

Speed: `use_kernels(model._lib)` (the simulator calls it) moves the friction and the sensor sample of the common
step into hand-written C, bit-identical to the Python here (sim/plant_native.py, runtime/native/csrc/plant.c).

Units: rad, rad/s, N m, s; arrays are (n,).
"""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np
import pybullet as p

from armguard.derive.spec import RobotSpec, load_spec
from armguard.sim.friction import Friction
from armguard.sim.friction_step import FrictionStep
from armguard.sim.kinematics import forward_kinematics, joint_axes
from armguard.sim.plant_body import ArmBody
from armguard.sim.sensors import SensorModel, Sensors
from armguard.sim.truth import GroundTruth
from armguard.sim.urdf import DEFAULT_RADIUS, Payload, urdf_string


class Plant(ArmBody, FrictionStep):
    """A simulated arm. ``reset(q, qd)``, ``step(tau)``, ``state()``, ``measure()``; ``t`` s, ``steps``.

    spec: RobotSpec or shipped robot name / spec path. control_dt: control period, s.
    physics_substeps: physics steps per control period. friction: a Friction, None (the spec's
    values) or "none". sensors: a SensorModel (default: perfect sensors). payload: a Payload fixed to
    the last link from its attach_time on. radius: capsule radius of the links, m. gui: open a
    PyBullet GUI window (falls back to DIRECT, with a warning, when there is no display).
    """

    def __init__(self, spec: RobotSpec | str | Path, control_dt: float = 1e-3, physics_substeps: int = 1,
                 friction: Friction | str | None = None, sensors: SensorModel | None = None,
                 payload: Payload | None = None, radius: float = DEFAULT_RADIUS, gui: bool = False,
                 joint_limits: bool = False):
        self.spec = spec if isinstance(spec, RobotSpec) else load_spec(spec)
        self.n = self.spec.n
        self.control_dt = float(control_dt)
        self.substeps = int(physics_substeps)
        self.physics_dt = self.control_dt / self.substeps
        if friction is None:
            friction = Friction.from_spec(self.spec)
        elif isinstance(friction, str):
            if friction != "none":
                raise ValueError(f"friction must be a Friction, None or 'none', got {friction!r}")
            friction = Friction.none(self.n)
        self.friction = friction
        self.sensor_model = sensors or SensorModel()
        self.sensors = Sensors(self.sensor_model, self.n, self.control_dt)
        self.payload = payload
        self.gui = gui and self._display_available()
        self.client = p.connect(p.GUI if self.gui else p.DIRECT)
        self._cid = {"physicsClientId": self.client}
        p.resetSimulation(**self._cid)
        p.setGravity(*self.spec.gravity, **self._cid)
        p.setTimeStep(self.physics_dt, **self._cid)
        self._urdf_kw = {"radius": radius, "joint_limits": joint_limits}
        self.urdf_text = urdf_string(self.spec, **self._urdf_kw)
        self.joints = list(range(self.n))
        self._zeros = [0.0] * self.n
        self.obstacles: list = []
        self.events: list = []
        self._penalty: list = []
        self.payload_link = None
        self._payload_attached = False
        self.body = None
        self._load_arm(payload is not None and payload.attach_time <= 0.0)
        self._h_min = self._sample_inertia_diagonal()
        self._setup_friction()
        self.implicit_steps = 0  # substeps that used the implicit friction (diagnostics)
        self._cf = None          # the C friction (use_kernels)
        self.log = GroundTruth(self.n)
        self.steps = 0
        self.reset(np.zeros(self.n), np.zeros(self.n))

    # ------------------------------------------------------------------ set-up (the body: sim.plant_body)
    def add(self, thing):
        """Add an obstacle (sim.world) or an external-force event (sim.events); returns it."""
        thing.attach(self)
        self.log.register(thing.name)
        (self.events if getattr(thing, "is_event", False) else self.obstacles).append(thing)
        self._penalty = [ob for ob in self.obstacles if hasattr(ob, "before_substep")]
        return thing

    # ------------------------------------------------------------------ state
    @property
    def t(self) -> float:
        """Simulated time since the last reset, s."""
        return self.steps * self.control_dt

    def reset(self, q, qd=None) -> None:
        """Put the arm at (q, qd) (n,) rad, rad/s; time, log, sensors and payload state restart."""
        q = np.asarray(q, dtype=float).reshape(self.n)
        qd = np.zeros(self.n) if qd is None else np.asarray(qd, dtype=float).reshape(self.n)
        self._q, self._qd = q.copy(), qd.copy()
        self._qdl = self._qd.tolist()
        if self.payload is not None and self._payload_attached != (self.payload.attach_time <= 0.0):
            self._load_arm(self.payload.attach_time <= 0.0)
        for j in self.joints:
            p.resetJointState(self.body, j, float(q[j]), float(qd[j]), **self._cid)
        self.steps = 0
        for thing in self.obstacles + self.events:
            thing.reset(self)
        self.log.clear()
        self.sensors.reset(q, qd)

    def _read(self) -> None:
        states = p.getJointStates(self.body, self.joints, **self._cid)
        self._qdl = [s[1] for s in states]          # plain floats: the next substep's friction reads these
        self._q = np.array([s[0] for s in states])
        self._qd = np.array(self._qdl)

    @property
    def true_state(self) -> tuple[np.ndarray, np.ndarray]:
        """True (q, qd), the plant's own arrays (read-only: replaced, never written, by the next step)."""
        return self._q, self._qd

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """True (q, qd), copies, rad and rad/s."""
        return self._q.copy(), self._qd.copy()

    def measure(self) -> tuple[np.ndarray, np.ndarray]:
        """(q_meas, qd_meas) through the sensor model (quantization, noise, delay)."""
        return self.sensors.measure()

    def frames(self, q=None) -> list[np.ndarray]:
        """DH frames 0..n in the world at q (default: the true q): list of (4, 4)."""
        return forward_kinematics(self.spec, self._q if q is None else q)

    def axes(self) -> tuple[np.ndarray, np.ndarray]:
        """World joint axes at the true q: (origins (n, 3) m, directions (n, 3))."""
        return joint_axes(self.spec, self.frames())

    def use_kernels(self, lib) -> dict:
        """Run the per-step numerics through the hand-written C of a model library (`sim.plant_native.use_kernels`:
        the sensors' fault-free sample, the friction of a one-substep step; bit-identical). Returns which are on."""
        from armguard.sim.plant_native import NativeFriction

        on = {"sensors": self.sensors.use_kernels(lib)}
        self._cf = NativeFriction.bind(self, lib)
        on["friction"] = self._cf is not None
        return on

    # ------------------------------------------------------------------ the C twins' interface
    def native(self):
        """The plant's C friction (`sim.plant_native.NativeFriction`, None when off, see use_kernels)."""
        return self._cf


    @property
    def motor(self) -> list:
        """The velocity motors' forces now (N m, a list as PyBullet took it)."""
        return self._motor

    @motor.setter
    def motor(self, forces: list) -> None:
        self._motor = forces

    @property
    def q_now(self) -> np.ndarray:
        """The true joint position PyBullet returned last (the plant's own array: not a copy)."""
        return self._q

    @property
    def qd_now(self) -> np.ndarray:
        """The true joint velocity PyBullet returned last (the plant's own array: not a copy)."""
        return self._qd

    @property
    def zeros(self) -> list:
        return self._zeros

    @property
    def client_kw(self) -> dict:
        """{"physicsClientId": ...}: the keyword of every PyBullet call on this plant."""
        return self._cid

    @property
    def has_penalty(self) -> bool:
        """An obstacle acts before each substep (a penalty contact): no step is quiet."""
        return bool(self._penalty)

    def resume(self, states, m: int, implicit: int) -> None:
        """The plant after m control steps run elsewhere (the simulator's calm steps): PyBullet's last joint
        states, the truth log's quiet steps, the step counts (as Plant._read and advance's quiet branch)."""
        self._qdl = [s[1] for s in states]
        self._q = np.array([s[0] for s in states])
        self._qd = np.array(self._qdl)
        for s in range(self.steps + 1, self.steps + m + 1):
            self.log.quiet_step(s * self.control_dt)
        self.steps += m
        self.implicit_steps += implicit

    # ------------------------------------------------------------------ stepping
    def step(self, tau) -> None:
        """Advance one control period with joint torques tau (n,) N m held constant (zero-order hold)."""
        tau = np.asarray(tau, dtype=float).reshape(self.n)
        t0 = self.steps * self.control_dt
        if self.payload is not None and not self._payload_attached and t0 >= self.payload.attach_time - 1e-12:
            self._load_arm(True)
        quiet = self._quiet(t0)
        if quiet and self._cf is not None and self._cf.step(self, tau, t0):     # the C friction (sim.plant_native)
            return
        tl = tau.tolist()
        self.advance(t0, lambda: [a - b for a, b in zip(tl, self._friction_torque(tau))], quiet)

    def _quiet(self, t0) -> bool:
        """This period is one substep with no obstacle and no event acting: every event's force is 0 where its
        `apply` would evaluate it (then it returns None and touches nothing), so the period needs none of the
        general loop's work."""
        if self.substeps != 1 or self._penalty or self.obstacles:
            return False
        if not self.events:
            return True
        tm = t0 + 0.5 * self.physics_dt        # = ForceEvent.apply's t_start + 0.5 dt, t_start = t0 + 0 * dt
        # an event without a force profile (not a sim.events.ForceEvent) always takes the general loop
        return all(hasattr(ev, "profile") and ev.profile(tm) == 0.0 for ev in self.events)

    def advance(self, t0, forces, quiet=None) -> None:
        """The substeps of one control period from t0 (s): joint torques forces() (a list, N m, called once
        per substep), events, penalty obstacles, the physics step, the obstacles' contacts, the truth log;
        then the step count, the log's step end and the sensor sample. Shared by step and brake. quiet: the
        period's `_quiet` (None: worked out here)."""
        body, joints, cid = self.body, self.joints, self._cid
        events, penalty, obstacles = self.events, self._penalty, self.obstacles
        if quiet is None:
            quiet = self._quiet(t0)
        if quiet:                                              # the common case, the same calls
            p.setJointMotorControlArray(body, joints, p.TORQUE_CONTROL, forces=forces(), **cid)
            p.stepSimulation(**cid)
            self._read()
            self.steps += 1
            self.log.quiet_step(self.steps * self.control_dt)
            self.sensors.sample(self._q, self._qd)
            return
        for k in range(self.substeps):
            ts = t0 + k * self.physics_dt
            p.setJointMotorControlArray(body, joints, p.TORQUE_CONTROL, forces=forces(), **cid)
            contrib = []
            for ev in events:
                c = ev.apply(self, ts)
                if c is not None:
                    contrib.append(c)
            for ob in penalty:
                contrib.extend(ob.before_substep(self, ts))
            axes = self.axes() if contrib else None
            p.stepSimulation(**cid)
            self._read()
            for ob in obstacles:
                contrib_ob = ob.after_substep(self, ts)
                if contrib_ob:
                    axes = axes if axes is not None else self.axes()
                    contrib.extend(contrib_ob)
            self.log.add_substep(ts, contrib, axes)
        self.steps += 1
        self.log.end_step(self.steps * self.control_dt)
        self.sensors.sample(self._q, self._qd)

    def brake(self) -> None:
        """Advance one control period braking (the fault reaction): every joint's velocity motor is driven
        to zero velocity with up to tau_max (PyBullet VELOCITY_CONTROL, solved implicitly by the constraint
        solver), no torque command; the plant's friction, events and obstacles act as in ``step``.
        The motors stay engaged until ``release_brake``."""
        lim = [float(x) for x in self.spec.limits()["tau_max"]]
        if self._motor != lim:
            p.setJointMotorControlArray(self.body, self.joints, p.VELOCITY_CONTROL, targetVelocities=self._zeros,
                                        forces=lim, **self._cid)
            self._motor = lim
        self.advance(self.t, lambda: (-self.friction.torque(self._qd)).tolist())

    def release_brake(self) -> None:
        """Disengage the brake motors (torque control again from the next ``step``)."""
        zero = [0.0] * self.n
        p.setJointMotorControlArray(self.body, self.joints, p.VELOCITY_CONTROL, targetVelocities=self._zeros,
                                    forces=zero, **self._cid)
        self._motor = zero

    # ------------------------------------------------------------------ misc
    def render(self, path, **kwargs):
        """Offscreen PNG of the scene; see ``armguard.sim.render.render_png``."""
        from armguard.sim.render import render_png
        return render_png(self, path, **kwargs)

    def close(self) -> None:
        """Disconnect the physics client (idempotent)."""
        if getattr(self, "client", None) is not None:
            try:
                p.disconnect(**self._cid)
            except p.error:
                pass
            self.client = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        with contextlib.suppress(Exception):  # interpreter shutdown
            self.close()
