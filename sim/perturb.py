"""The plant is not the nominal model: a seeded, physically consistent perturbation of a robot spec.

The robot spec a user gives is the *nominal* model (what an integrator believes, e.g. from CAD). The
simulated arm -- the plant -- is by default that spec perturbed per link:

- mass m -> m (1 + u_m),                         u_m ~ U(-f_m, f_m)           (f_m = 0.25)
- COM c -> c + d,                                d ~ U(-com_m, com_m)^3, m    (com_m = 0.02 m)
- inertia about the COM I_c = R diag(d) R^T: the principal moments d_k -> d_k (1 + u_k), u_k ~ U(-f_I, f_I)
  (f_I = 0.25), redrawn until they satisfy the triangle inequality (d_a + d_b >= d_c, any physical body),
  and the principal axes turned by a random rotation of at most `axis_deg` degrees (5 deg): I_c stays
  symmetric positive definite and physically realisable, i.e. the 4x4 pseudo-inertia stays positive definite;
- friction Fv, Fc -> F (1 + u), u ~ U(-f_F, f_F)                               (f_F = 0.25).

Kinematics (DH rows, limits, gravity) are left unchanged. `same_kinematics` checks that a plant spec of
its own (`[plant] spec = "FILE.toml"`, `--plant FILE.toml`) has the nominal robot's kinematics.
Units SI: kg, m, kg m^2, N m s/rad, N m.
"""

from __future__ import annotations

import dataclasses
import hashlib

import numpy as np

from armguard.derive.spec import RobotSpec
from armguard.errors import InputError

DEFAULT_PLANT_SEED = 1
MASS_FRAC = 0.25
COM_M = 0.02
INERTIA_FRAC = 0.25
FRICTION_FRAC = 0.25
AXIS_DEG = 5.0
_KIN_FIELDS = ("joint", "alpha", "a", "d", "theta", "q_min", "q_max", "qd_max", "tau_max")


def _rotation(rng: np.random.Generator, max_deg: float) -> np.ndarray:
    """A random rotation (3, 3) by at most max_deg degrees about a random axis (Rodrigues)."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    ang = np.deg2rad(rng.uniform(-max_deg, max_deg))
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(ang) * K + (1 - np.cos(ang)) * K @ K


def _moments(rng, d, frac):
    for _ in range(1000):
        new = d * (1.0 + rng.uniform(-frac, frac, 3))
        a, b, c = np.sort(new)
        if a > 0 and a + b >= c:
            return new
    return d.copy()      # pragma: no cover - a valid draw exists (u = 0 is valid)


def perturb_link(link, rng, mass_frac=MASS_FRAC, com_m=COM_M, inertia_frac=INERTIA_FRAC,
                 friction_frac=FRICTION_FRAC, axis_deg=AXIS_DEG):
    """One Link with perturbed mass, COM, inertia about the COM and friction (see module docstring)."""
    m = link.mass * (1.0 + rng.uniform(-mass_frac, mass_frac))
    com = np.asarray(link.com) + rng.uniform(-com_m, com_m, 3)
    d, R = np.linalg.eigh(link.inertia_matrix())
    d = _moments(rng, d, inertia_frac)
    R = _rotation(rng, axis_deg) @ R
    Ic = R @ np.diag(d) @ R.T
    Ic = (Ic + Ic.T) / 2
    inertia = (Ic[0, 0], Ic[1, 1], Ic[2, 2], Ic[0, 1], Ic[0, 2], Ic[1, 2])
    fv = link.Fv * (1.0 + rng.uniform(-friction_frac, friction_frac))
    fc = link.Fc * (1.0 + rng.uniform(-friction_frac, friction_frac))
    return dataclasses.replace(link, mass=float(m), com=tuple(float(x) for x in com),
                               inertia=tuple(float(x) for x in inertia), Fv=float(fv), Fc=float(fc),
                               source=f"perturbed from the nominal {link.source or 'spec'}")


def perturbed_spec(spec: RobotSpec, seed: int = DEFAULT_PLANT_SEED, **kw) -> RobotSpec:
    """The default plant: `spec` with every link perturbed (seeded; kwargs as perturb_link)."""
    rng = np.random.default_rng([int(seed), 20261215])
    links = tuple(perturb_link(lk, rng, **kw) for lk in spec.links)
    tag = hashlib.sha256(f"{spec.sha256}:perturbed:{seed}:{sorted(kw.items())}".encode()).hexdigest()
    return dataclasses.replace(spec, links=links, sha256=tag,
                               description=f"plant: {spec.name} perturbed (seed {seed})")


def kinematics_mismatch(nominal: RobotSpec, plant: RobotSpec, tol: float = 1e-9) -> str | None:
    """None if the plant has the nominal kinematics (DH rows, joint types, limits, gravity), else a reason."""
    if nominal.convention != plant.convention:
        return f"convention {plant.convention!r} differs from the nominal {nominal.convention!r}"
    if nominal.n != plant.n:
        return f"{plant.n} links, the nominal robot {nominal.name!r} has {nominal.n}"
    if np.max(np.abs(np.subtract(nominal.gravity, plant.gravity))) > tol:
        return f"gravity {list(plant.gravity)} differs from the nominal {list(nominal.gravity)}"
    for i, (a, b) in enumerate(zip(nominal.links, plant.links), 1):
        for f in _KIN_FIELDS:
            va, vb = getattr(a, f), getattr(b, f)
            if (va != vb) if isinstance(va, str) else abs(va - vb) > tol * max(1.0, abs(va)):
                return f"link[{i}].{f} = {vb!r}, the nominal robot {nominal.name!r} has {va!r}"
    return None


def check_same_kinematics(nominal: RobotSpec, plant: RobotSpec, where: str = "plant.spec") -> None:
    """Raise InputError (exit 2) when the plant spec's kinematics differ from the nominal robot's."""
    why = kinematics_mismatch(nominal, plant)
    if why is not None:
        raise InputError(plant.path, where, f"kinematics must match the nominal robot: {why}")
