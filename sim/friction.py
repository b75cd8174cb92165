"""Joint friction of the simulated plant, applied by the plant as a torque (PyBullet joints have none).

    tau_f(qd) = Fv qd + [Fc + (Fs - Fc) exp(-(qd / vs)^2)] tanh(qd / v_eps)

Fv N m s/rad, Fc and Fs N m, vs and v_eps rad/s; all (n,). Without Stribeck (Fs = None) the bracket is
Fc. tanh(qd / v_eps) is a smooth sign (v_eps = 0.01 rad/s by default): it reaches 0.9999 at 0.05 rad/s.
Scale factors model friction mismatch between the plant and the controller's model (e.g. 1.3 = the
real joint has 30 % more friction than the spec says).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class Friction:
    """Viscous + Coulomb (+ optional Stribeck) joint friction, (n,) arrays in SI units."""

    Fv: np.ndarray
    Fc: np.ndarray
    v_eps: float = 0.01
    Fs: np.ndarray | None = None
    vs: np.ndarray | None = None

    @classmethod
    def from_spec(cls, spec, *, scale_v: float | np.ndarray = 1.0, scale_c: float | np.ndarray = 1.0,
                  v_eps: float = 0.01, stribeck: float | None = None, vs: float = 0.05) -> Friction:
        """Friction from the spec's Fv, Fc, each scaled; stribeck = Fs / Fc ratio (e.g. 1.5) or None.

        vs: Stribeck velocity, rad/s.
        """
        fv = np.array([lk.Fv for lk in spec.links]) * np.asarray(scale_v, dtype=float)
        fc = np.array([lk.Fc for lk in spec.links]) * np.asarray(scale_c, dtype=float)
        fs = None if stribeck is None else fc * float(stribeck)
        vsa = None if stribeck is None else np.full(spec.n, float(vs))
        return cls(Fv=fv, Fc=fc, v_eps=v_eps, Fs=fs, vs=vsa)

    @classmethod
    def none(cls, n: int) -> Friction:
        """No friction at all."""
        return cls(Fv=np.zeros(n), Fc=np.zeros(n))

    def _pick(self, idx):
        if idx is None:
            return self.Fv, self.Fc, self.Fs, self.vs
        return self.Fv[idx], self.Fc[idx], None if self.Fs is None else self.Fs[idx], \
            None if self.vs is None else self.vs[idx]

    def _level(self, qd, fc, fs, vs):
        return fc if fs is None else fc + (fs - fc) * np.exp(-(qd / vs) ** 2)

    def torque(self, qd: np.ndarray, idx=None) -> np.ndarray:
        """Friction torque N m opposing the motion at joint velocity qd rad/s: (n,), or (k,) for the
        joints idx (then qd is (k,))."""
        fv, fc, fs, vs = self._pick(idx)
        return fv * qd + self._level(qd, fc, fs, vs) * np.tanh(qd / self.v_eps)

    def slope(self, qd: np.ndarray, idx=None) -> np.ndarray:
        """d tau_f / d qd at qd, N m s/rad, shaped like torque() (the Stribeck term's own slope left out)."""
        fv, fc, fs, vs = self._pick(idx)
        x = np.minimum(np.abs(qd) / self.v_eps, 300.0)
        return fv + self._level(qd, fc, fs, vs) / self.v_eps / np.cosh(x) ** 2

    def scalar(self, i: int, qd: float) -> tuple[float, float]:
        """(torque N m, slope N m s/rad) of joint i at velocity qd rad/s, in plain floats (fast path)."""
        fv, fc = float(self.Fv[i]), float(self.Fc[i])
        level = fc if self.Fs is None else fc + (float(self.Fs[i]) - fc) * math.exp(-(qd / float(self.vs[i])) ** 2)
        x = qd / self.v_eps
        th = math.tanh(x)
        return fv * qd + level * th, fv + level / self.v_eps * (1.0 - th * th)

    def level(self, qd: np.ndarray) -> np.ndarray:
        """(n,) the Coulomb level at qd, N m (Fc, or the Stribeck curve: Fs at rest)."""
        return self._level(qd, self.Fc, self.Fs, self.vs)

    def max_slope(self) -> np.ndarray:
        """(n,) the largest slope over all qd (at qd = 0), N m s/rad."""
        top = self.Fc if self.Fs is None else np.maximum(self.Fc, self.Fs)
        return self.Fv + top / self.v_eps

    def params(self) -> np.ndarray:
        """(n, 2) the [Fv, Fc] of each joint, the friction part of the 12-per-link parameter vector."""
        return np.column_stack([self.Fv, self.Fc])


def stiff_speeds(fr: Friction, h_min, physics_dt: float, ratio: float) -> np.ndarray:
    """(n,) |qd| below which joint i's friction is stiff for an explicit step of physics_dt (s), i.e.
    dt x slope > ratio x h_min (h_min (n,) kg m^2: the smallest effective joint inertia): 0 = never,
    inf = always (viscously stiff). Slope = Fv + Fc / v_eps sech^2(qd / v_eps) (Stribeck: its peak level).
    Also wherever the saturated Coulomb level could reverse the joint within one step (2-cycles)."""
    h_min = np.asarray(h_min, float)
    thr = ratio * h_min / physics_dt
    level = fr.Fc if fr.Fs is None else np.maximum(fr.Fc, fr.Fs)
    out = np.zeros(len(h_min))
    for i in range(len(h_min)):
        if fr.Fv[i] >= thr[i]:
            out[i] = np.inf
        elif fr.Fv[i] + level[i] / fr.v_eps > thr[i]:
            c = (thr[i] - fr.Fv[i]) * fr.v_eps / level[i]  # sech^2(x) = c
            out[i] = fr.v_eps * np.arccosh(1.0 / np.sqrt(c))
    reverse = physics_dt * level / (ratio * h_min)
    return np.maximum(out, np.where(level > 0, reverse, 0.0))
