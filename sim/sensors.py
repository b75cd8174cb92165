"""Joint sensor model: encoder quantization, Gaussian noise, velocity estimate, delay. Numpy; the fault-free
finite-difference sample can run through a C kernel of a model library instead (`Sensors.use_kernels`,
bit-identical; the simulator does that).

The plant samples the true state once per control period; ``measure`` returns the sample of
``delay_steps`` periods ago. Per sample:

    q_meas  = quantize(q + N(0, q_noise^2))           quantize(x) = step * round(x / step),
                                                       step = 2 pi / counts_per_rev (None = no quantization)
    qd_meas = qd + N(0, qd_noise^2)                    velocity = "true"
            = (q_meas[k] - q_meas[k-1]) / dt           velocity = "fd"  (finite difference, backward)

All off by default (q_meas = q, qd_meas = qd, no delay). The RNG is seeded (numpy default_rng(seed)).

Sensor faults (``SensorFault``, scenario ``[[fault]]``), applied to joint j's sample taken at t in
[start, start + duration), before the velocity estimate and the delay line (so a finite-difference
velocity sees them as a real driver would):
  nan      q_j and qd_j read NaN
  stuck    q_j frozen at its value when the fault began (velocity "fd": qd_j then reads 0; "true": a
           separate velocity sensor, qd_j keeps reading)
  dropout  q_j and qd_j hold the last sample delivered before the fault (a lost-frame zero-order hold)
  spike    q_j + magnitude (rad) while active (duration 0: one sample)
  delay    joint j's sample is the one of magnitude s earlier (rounded to periods)
Units: rad, rad/s, s.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np


@dataclass(frozen=True)
class SensorModel:
    """Settings of the joint sensors; see the module docstring."""

    counts_per_rev: int | None = None
    q_noise: float = 0.0         # rad, std of the position noise (before quantization)
    qd_noise: float = 0.0        # rad/s, std of the velocity noise (velocity = "true")
    velocity: str = "true"       # "true" (true velocity + noise) or "fd" (finite difference of q_meas)
    delay_steps: int = 0         # control periods of measurement delay (1 = one-step delay)
    seed: int = 0

    def __post_init__(self):
        """Validate (InputError naming the field, path 'SensorModel')."""
        from armguard import validate as V
        from armguard.errors import InputError

        if self.velocity not in ("true", "fd"):
            raise InputError("SensorModel", "velocity", f"must be 'true' or 'fd', got {self.velocity!r}")
        V.integer("SensorModel", "delay_steps", self.delay_steps, 0)
        if self.counts_per_rev is not None:
            V.integer("SensorModel", "counts_per_rev", self.counts_per_rev, 1)
        V.number("SensorModel", "q_noise", self.q_noise, 0.0, unit="rad")
        V.number("SensorModel", "qd_noise", self.qd_noise, 0.0, unit="rad/s")
        V.integer("SensorModel", "seed", self.seed, 0)

    @property
    def q_step(self) -> float:
        """Encoder resolution, rad (0 = none)."""
        return 0.0 if self.counts_per_rev is None else 2 * math.pi / self.counts_per_rev

    @classmethod
    def realistic(cls, seed: int = 0) -> SensorModel:
        """A typical harmonic-drive arm's sensing: 2^17 counts/rev on the output side, 2 x the
        quantum of white noise, velocity by finite difference, one-step delay."""
        counts = 2 ** 17
        return cls(counts_per_rev=counts, q_noise=2 * 2 * math.pi / counts, velocity="fd", delay_steps=1,
                   seed=seed)


FAULT_KINDS = ("nan", "stuck", "dropout", "spike", "delay")


@dataclass(frozen=True)
class SensorFault:
    """One injected sensor fault on joint `joint` (1-based) from `start` s for `duration` s; see the module
    docstring for `kind` and the meaning of `magnitude` (spike: rad; delay: s; else unused)."""

    kind: str
    joint: int
    start: float
    duration: float = 0.0
    magnitude: float = 0.0

    def __post_init__(self):
        if self.kind not in FAULT_KINDS:
            raise ValueError(f"fault kind must be one of {', '.join(FAULT_KINDS)}, got {self.kind!r}")
        if self.joint < 1:
            raise ValueError("fault joint is 1-based")
        if not (math.isfinite(self.start) and math.isfinite(self.duration) and math.isfinite(self.magnitude)):
            raise ValueError("fault start, duration and magnitude must be finite")
        if self.start < 0 or self.duration < 0:
            raise ValueError("fault start and duration must be >= 0")
        if self.kind == "delay" and self.magnitude < 0:
            raise ValueError("a delay fault's magnitude (s) must be >= 0")

    def active(self, t: float, dt: float) -> bool:
        """Active on the sample at t (s); a zero duration covers one sample."""
        return self.start - 1e-9 <= t < self.start + max(self.duration, dt) - 1e-9


class NativeSample(NamedTuple):
    """The sensors' C sample as the simulator's calm steps use it (`Sensors.native()`)."""
    address: int          # the armguard_sensor struct
    q_in: np.ndarray      # (n,) its input: the true q
    views: list           # (L,) (q_meas, qd_meas) views of its ring rows
    ring_len: int         # L
    delay_len: int        # the delay line's length (delay steps + 1)


class Sensors:
    """Stateful sampler of a SensorModel for an n-joint arm at control period dt (s)."""

    def __init__(self, model: SensorModel, n: int, dt: float):
        self.model, self.n, self.dt = model, n, dt
        self.rng = np.random.default_rng(model.seed)
        # standard normals drawn NOISE_BLOCK rows of n at a time and handed out row by row: the same stream,
        # bit for bit, as one rng.normal(0, s, n) per sample (numpy's generator fills arrays in order), at
        # a fraction of the per-call cost
        self._z = np.empty((0, n))
        self._zi = 0
        self._buf: deque = deque(maxlen=model.delay_steps + 1)
        self._q_prev: np.ndarray | None = None
        self.faults: list[SensorFault] = []
        self._k = 0                      # index of the sample being taken (t = k dt)
        self._hist: deque | None = None  # past faulted samples, for delay faults
        self._fault_state: dict = {}
        self._c = None                   # the C sample (use_kernels), and whether its q_prev is the live one
        self._c_live = False

    def use_kernels(self, lib) -> bool:
        """Take the fault-free finite-difference samples through `armguard_sensor_fd` of a model library
        (runtime/native/csrc/plant.c; bit-identical to the numpy path, which stays the reference). Returns
        whether it is on: it needs velocity "fd" and the kernel in `lib`. Faults still take the numpy path."""
        fn = getattr(lib, "armguard_sensor_fd", None) if lib is not None else None
        if fn is None or self.model.velocity != "fd":
            self._c = None
            return False
        import ctypes

        from armguard.runtime.native.plant import SensorStruct

        n, m = self.n, self.model
        fn.restype = None
        fn.argtypes = [ctypes.c_void_p, ctypes.c_long, ctypes.c_long]
        L = self._buf.maxlen + 1                 # a slot is rewritten only after the delay line dropped it
        ring = np.zeros((L, 2 * n))
        qin, qprev = np.zeros(n), np.zeros(n)
        st = SensorStruct(n=n, has_noise=m.q_noise > 0, has_step=m.q_step != 0.0, q_noise=m.q_noise, step=m.q_step,
                          dt=self.dt, q=qin.ctypes.data, z=0, q_prev=qprev.ctypes.data, ring=ring.ctypes.data)
        views = [(ring[i, :n], ring[i, n:]) for i in range(L)]
        self._c = (fn, st, ctypes.addressof(st), qin, qprev, ring, views, L)
        self._c_z = None
        self._c_live = False
        return True

    def add_fault(self, fault: SensorFault) -> None:
        """Inject a SensorFault (kept across reset)."""
        if fault.joint > self.n:
            raise ValueError(f"fault joint {fault.joint} beyond the arm's {self.n} joints")
        self.faults.append(fault)
        longest = max((int(round(f.magnitude / self.dt)) for f in self.faults if f.kind == "delay"), default=0)
        self._hist = deque(maxlen=longest + 1) if longest else None

    def _quantize(self, q: np.ndarray) -> np.ndarray:
        step = self.model.q_step
        return q if step == 0.0 else step * np.round(q / step)

    NOISE_BLOCK = 1024

    def _normal(self, scale: float) -> np.ndarray:
        """scale * N(0, 1) (n,): the next n standard normals of the sensor's stream."""
        if self._zi >= len(self._z):
            self._z = self.rng.standard_normal((self.NOISE_BLOCK, self.n))
            self._zi = 0
        z = self._z[self._zi]
        self._zi += 1
        return scale * z

    def _q_meas(self, q: np.ndarray) -> np.ndarray:
        if self.model.q_noise > 0:
            q = q + self._normal(self.model.q_noise)
        return self._quantize(q)

    def reset(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Start at the true state (q, qd): the delay line is filled with this state's measurement."""
        q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
        self._buf.clear()
        self._k = 0
        self._c_live = False
        self._fault_state = {}
        if self._hist is not None:
            self._hist.clear()
        # finite differences start as if the arm had been moving at qd for one period
        self._q_prev = self._q_meas(q - qd * self.dt)
        qm, qdm = self._sample(q, qd)
        for _ in range(self._buf.maxlen):
            self._buf.append((qm, qdm))

    def _sample(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        qm = self._q_meas(q)
        fd = self.model.velocity == "fd"
        act = [f for f in self.faults if f.active(self._k * self.dt, self.dt)] if self.faults else ()
        last = self._buf[-1] if (act and self._buf) else None
        for f in act:
            j = f.joint - 1
            if f.kind == "nan":
                qm[j] = np.nan
            elif f.kind == "stuck":
                qm[j] = self._fault_state.setdefault(id(f), qm[j] if last is None else last[0][j])
            elif f.kind == "dropout" and last is not None:
                qm[j] = last[0][j]
            elif f.kind == "spike":
                qm[j] += f.magnitude
        if fd:
            qdm = (qm - self._q_prev) / self.dt
        else:
            qdm = qd + self._normal(self.model.qd_noise) if self.model.qd_noise > 0 else qd.copy()
        for f in act:
            j = f.joint - 1
            if f.kind == "nan":
                qdm[j] = np.nan
            elif f.kind == "dropout" and last is not None:
                qdm[j] = last[1][j]
        self._q_prev = qm.copy()
        if self._hist is not None:
            self._hist.append((qm.copy(), qdm.copy()))
            for f in act:
                if f.kind == "delay":
                    d = min(int(round(f.magnitude / self.dt)), len(self._hist) - 1)
                    old = self._hist[-1 - d]
                    qm[f.joint - 1], qdm[f.joint - 1] = old[0][f.joint - 1], old[1][f.joint - 1]
        return qm, qdm

    # ------------------------------------------------------------------ the C twin's interface
    def native(self) -> NativeSample | None:
        """The C sample when it takes every sample (on, no fault, no delay history); else None."""
        if self._c is None or self.faults or self._hist is not None:
            return None
        _, _, addr, qin, _, _, views, L = self._c
        return NativeSample(addr, qin, views, L, self._buf.maxlen)

    def delay_line(self) -> list:
        """The delay line's samples (q_meas, qd_meas), oldest first, and the counts (sample k, noise row)."""
        return list(self._buf), self._k, self._zi

    def resume(self, k: int, zi: int, m: int) -> None:
        """After m C samples taken elsewhere (the calm steps), the last of them sample k with the noise row zi
        next: the delay line and the counts as Sensors.sample's C branch leaves them."""
        views, L = self._c[6], self._c[7]
        for j in range(k - min(m, self._buf.maxlen) + 1, k + 1):
            self._buf.append(views[j % L])
        self._k, self._zi = k, zi

    def c_ready(self) -> int:
        """Before a C sample: the C state is the live one (taken over from the numpy path's), and the noise block
        has a row left (refilled when used up) whose block the kernel points at. Returns the rows left in it
        (0 without noise)."""
        fn, st, addr, qin, qprev, ring, views, L = self._c
        if not self._c_live:                     # the numpy path's state is the live one: take it over
            qprev[:] = self._q_prev
            self._c_live = True
        if self.model.q_noise <= 0:
            return 0
        if self._zi >= len(self._z):
            self._z = self.rng.standard_normal((self.NOISE_BLOCK, self.n))
            self._zi = 0
        if self._c_z is not self._z:
            st.z = self._z.ctypes.data
            self._c_z = self._z
        return len(self._z) - self._zi

    def sample(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Take this period's sample of the true state (q, qd) (n,) rad, rad/s."""
        self._k += 1
        c = self._c
        if c is not None and not self.faults:
            fn, st, addr, qin, qprev, ring, views, L = c
            self.c_ready()
            qin[:] = q
            slot = self._k % L
            fn(addr, self._zi, slot)
            self._zi += 1
            self._buf.append(views[slot])
            return
        if self._c_live:                         # hand the C sample's state back to the numpy path
            self._q_prev = self._c[4].copy()
            self._c_live = False
        if self.faults or self.model.velocity != "fd":
            self._buf.append(self._sample(np.asarray(q, dtype=float), np.asarray(qd, dtype=float)))
            return
        # the common case (no fault injected, finite-difference velocity): the same operations as _sample,
        # in order, with ufuncs into fresh arrays (bit-identical; measured 4.7 -> 1.9 us per sample on arm3)
        m = self.model
        if m.q_noise > 0:
            if self._zi >= len(self._z):
                self._z = self.rng.standard_normal((self.NOISE_BLOCK, self.n))
                self._zi = 0
            qm = np.multiply(m.q_noise, self._z[self._zi])
            self._zi += 1
            np.add(q, qm, out=qm)
        else:
            qm = np.array(q, dtype=float)
        step = m.q_step
        if step != 0.0:
            np.divide(qm, step, out=qm)
            np.rint(qm, out=qm)
            np.multiply(step, qm, out=qm)
        qdm = np.subtract(qm, self._q_prev)
        np.divide(qdm, self.dt, out=qdm)
        self._q_prev = qm          # never written after this (measure() hands out copies)
        if self._hist is not None:
            self._hist.append((qm.copy(), qdm.copy()))
        self._buf.append((qm, qdm))

    def measure(self) -> tuple[np.ndarray, np.ndarray]:
        """(q_meas, qd_meas) (n,) each: the sample of delay_steps periods ago (copies)."""
        qm, qdm = self._buf[0]
        return qm.copy(), qdm.copy()
