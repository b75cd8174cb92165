"""An imported URDF against Pinocchio on the same file: kinematics, bodies and dynamics (a check, not a runtime part).

`python -m armguard.runtime.bench.urdf_check [ARM ...]` imports example-robot-data's arms (table ARMS), derives and
compiles each in a fresh cache (timed), and prints the largest differences from Pinocchio over random states:
H (crba), C qd (computeCoriolisMatrix), G (computeGeneralizedGravity), inverse dynamics (rnea), all N m or
kg m^2; per joint the axis direction, a point of the axis and the COM position (m) and the mass (kg). Needs the
compare extra (pin, example-robot-data); Pinocchio is imported only here.

Pinocchio's model is built from the URDF (pin.buildModelFromUrdf); joints the spec lacks (a gripper below the
tip) are locked at q = 0 with pin.buildReducedModel, which merges their bodies as the import does. Continuous
joints are (cos q, sin q) in Pinocchio's configuration.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from armguard.derive.kinematics import fk_numeric
from armguard.derive.urdf.tree import transform

# name: (file under example-robot-data's robots/, --tip)
ARMS = {
    "panda": ("panda_description/urdf/panda.urdf", "panda_hand"),       # fingers (prismatic) locked below the tip
    "ur5": ("ur_description/urdf/ur5_robot.urdf", None),
    "kinova": ("kinova_description/robots/kinova.urdf", None),           # continuous joints, rpy of pi and pi/2
    "xarm7": ("xarm_description/urdf/xarm7.urdf", None),                 # 7 DoF, rpy written 1.5708
    "ur10": ("ur_description/urdf/ur10_robot.urdf", None),
    "z1": ("z1_description/urdf/z1.urdf", "link06"),                     # gripper joint locked below the tip
    "talos_arm": ("talos_data/robots/talos_left_arm.urdf", "arm_left_7_link"),   # first axis along x, offset
}


def robots_dir() -> Path | None:
    """example-robot-data's robots/ folder from its pip install (None when not installed)."""
    from importlib.metadata import PackageNotFoundError, distribution

    try:
        d = Path(distribution("example-robot-data").locate_file("cmeel.prefix/share/example-robot-data/robots"))
    except PackageNotFoundError:
        return None
    return d if d.is_dir() else None


def pin_model(urdf, spec):
    """Pinocchio's model of `urdf` with every joint the spec lacks locked at q = 0 (bodies merged)."""
    import pinocchio as pin

    full = pin.buildModelFromUrdf(str(urdf))
    names = [lk.name for lk in spec.links]
    lock = [j for j in range(1, full.njoints) if full.names[j] not in names]
    pm = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    if [pm.names[j] for j in range(1, pm.njoints)] != names:
        raise ValueError(f"Pinocchio's joints {list(pm.names)[1:]} are not the spec's {names}")
    return pm


def pin_q(pm, q) -> np.ndarray:
    """Pinocchio's configuration (nq,) for joint angles q (n,) rad."""
    import pinocchio as pin

    qp = pin.neutral(pm)
    for i in range(len(q)):
        jm = pm.joints[i + 1]
        if jm.nq == 2:
            qp[jm.idx_q:jm.idx_q + 2] = [math.cos(q[i]), math.sin(q[i])]
        else:
            qp[jm.idx_q] = q[i]
    return qp


def world_frames(spec, q, T_base=None) -> list[np.ndarray]:
    """DH frames 1..n (4, 4) in the URDF root frame: T_root_base @ base_pose @ T_0i(q)."""
    T0 = (np.eye(4) if T_base is None else T_base) @ transform(spec.base_pose[:3], spec.base_pose[3:])
    return [T0 @ np.array(T) for T in fk_numeric(spec, q)]


def kinematics_errors(urdf, spec, states: int = 10, seed: int = 7, T_base=None) -> dict:
    """Largest |spec - Pinocchio| over random q: joint axis (unit), point on the axis (m), COM (m), mass (kg)."""
    import pinocchio as pin

    pm = pin_model(urdf, spec)
    pd = pm.createData()
    rng = np.random.default_rng(seed)
    worst = dict(axis=0.0, on_axis=0.0, com=0.0, mass=0.0)
    for _ in range(states):
        q = rng.uniform(-math.pi, math.pi, spec.n)
        qp = pin_q(pm, q)
        pin.computeJointJacobians(pm, pd, qp)
        pin.forwardKinematics(pm, pd, qp)
        J = pin.getJointJacobian(pm, pd, pm.njoints - 1, pin.ReferenceFrame.WORLD)
        for i, (T, lk) in enumerate(zip(world_frames(spec, q, T_base), spec.links)):
            w, v0 = J[3:, i], J[:3, i]        # joint axis (world) and the velocity of the point at the world origin
            z, o = T[:3, 2], T[:3, 3]
            worst["axis"] = max(worst["axis"], float(abs(z - w).max()))
            worst["on_axis"] = max(worst["on_axis"], float(abs(np.cross(o, w) - v0).max()))   # o on the axis
            inert = pm.inertias[i + 1]
            c = T[:3, :3] @ np.array(lk.com) + o
            worst["com"] = max(worst["com"], float(abs(c - pd.oMi[i + 1].act(inert.lever)).max()))
            worst["mass"] = max(worst["mass"], abs(lk.mass - inert.mass))
    return worst


def dynamics_errors(urdf, model, states: int = 25, seed: int = 3) -> dict:
    """Largest |armguard - Pinocchio| over random (q, qd, qdd): H, C qd, G, inverse dynamics (friction off)."""
    import pinocchio as pin

    pm = pin_model(urdf, model.spec)
    pd = pm.createData()
    rng = np.random.default_rng(seed)
    worst = dict(H=0.0, Cqd=0.0, G=0.0, tau=0.0)
    for _ in range(states):
        q = rng.uniform(-math.pi, math.pi, model.n)
        qd, qdd = rng.uniform(-2, 2, (2, model.n))
        qp = pin_q(pm, q)
        H = pin.crba(pm, pd, qp)
        H = np.triu(H) + np.triu(H, 1).T
        Cqd = pin.computeCoriolisMatrix(pm, pd, qp, qd) @ qd
        worst["H"] = max(worst["H"], float(abs(model.H(q) - H).max()))
        worst["Cqd"] = max(worst["Cqd"], float(abs(model.C(q, qd) @ qd - Cqd).max()))
        worst["G"] = max(worst["G"], float(abs(model.G(q) - pin.computeGeneralizedGravity(pm, pd, qp)).max()))
        worst["tau"] = max(worst["tau"], float(abs(model.inverse_dynamics(q, qd, qdd, friction=False)
                                                   - pin.rnea(pm, pd, qp, qd, qdd)).max()))
    return worst


def main(argv=None) -> int:
    """Print, per arm: joints, import / derive / compile wall time (s, a fresh cache), largest errors."""
    import argparse
    import os
    import tempfile
    import time

    ap = argparse.ArgumentParser(prog="python -m armguard.runtime.bench.urdf_check", description=main.__doc__)
    ap.add_argument("arms", nargs="*", metavar="ARM", help=f"of {', '.join(ARMS)} (default: all)")
    arms = ap.parse_args(argv).arms or list(ARMS)
    if set(arms) - set(ARMS):
        ap.error(f"unknown arm(s) {sorted(set(arms) - set(ARMS))} (known: {', '.join(ARMS)})")
    root = robots_dir()
    if root is None:
        print("example-robot-data is not installed (pip install 'armguard[compare]')", file=sys.stderr)
        return 3
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["ARMGUARD_CACHE"] = tmp        # cold: nothing derived or compiled before
        from armguard.derive.pipeline import derive_robot
        from armguard.derive.spec import load_spec
        from armguard.derive.urdf.to_spec import import_urdf
        from armguard.runtime import load_model

        print(f"{'arm':10s} {'n':>2s} {'import':>7s} {'derive':>7s} {'compile':>8s}   max |armguard - Pinocchio|")
        for arm in arms:
            f, tip = ARMS[arm]
            t0 = time.perf_counter()
            imp = import_urdf(root / f, tip=tip)
            spec_path = Path(tmp) / f"{arm}.toml"
            spec_path.write_text(imp.text)
            t1 = time.perf_counter()
            derive_robot(spec_path)
            t2 = time.perf_counter()
            model = load_model(spec_path)
            model.C(np.zeros(model.n), np.zeros(model.n))      # the lazily compiled part too
            model.inverse_dynamics(np.zeros(model.n), np.zeros(model.n), np.zeros(model.n))
            t3 = time.perf_counter()
            kin = kinematics_errors(root / f, load_spec(spec_path))
            dyn = dynamics_errors(root / f, model, states=100)
            figs = " ".join(f"{k} {v:.1e}" for k, v in {**dyn, **kin}.items())
            print(f"{arm:10s} {model.n:2d} {t1 - t0:6.2f}s {t2 - t1:6.1f}s {t3 - t2:7.1f}s   {figs}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
