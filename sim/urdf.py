"""URDF from a RobotSpec: DH link frames, true inertials, capsule geometry, fixed base.

Construction (see ``armguard.sim.kinematics``): T_{i-1,i}(q) = P_i Rz(q_i) C_i. URDF link ``link{i}``
has the frame J_i = J_{i-1} P_i Rz(q_i), so URDF joint ``joint{i}`` has origin P_i in its parent's
frame and axis z. DH frame i is J_i C_i: the constant C_i is folded into link i's inertial origin.
For the modified convention C_i = I (the URDF link frame *is* DH frame i); for the standard one
J_i sits at the origin of DH frame i-1, rotated with q_i.

Inertials: the spec's COM (m, DH frame i) and inertia about the COM (kg m^2, DH frame i axes) are
written pre-diagonalised: the inertial origin's rpy carries the principal axes and ixx, iyy, izz the
principal moments (off-diagonals 0). Loaded with ``URDF_USE_INERTIA_FROM_FILE`` PyBullet then keeps
them exactly (its own 1e-6-threshold Jacobi diagonalisation has nothing left to do).

Geometry: each link carries capsules along its DH segments, from the origin of its URDF frame to the
origin of the next joint frame (standard: 0 -> d z -> + a x_theta; modified: 0 -> a x -> + d z_next),
so contacts happen where the arm is. A link with no length gets a sphere. Joints are ``continuous``
(no PyBullet limit constraints; limits are the controller's business) unless ``joint_limits=True``.

An optional payload adds a fixed child link ``payload`` of the last link whose inertial frame is the
payload's COM and principal axes; the plant sets its mass with ``changeDynamics`` when it attaches.
"""

from __future__ import annotations

import argparse
import itertools
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from armguard.derive.spec import RobotSpec, load_spec
from armguard.fileio import atomic_write_text
from armguard.sim.kinematics import rpy_from_matrix, split_constants

DEFAULT_RADIUS = 0.04  # m, capsule radius of every link (a 0.5 m-class arm's tube)
_COLOURS = ("0.85 0.45 0.10 1", "0.75 0.75 0.78 1")


@dataclass(frozen=True)
class Payload:
    """A rigid payload fixed to the last link.

    mass kg; com (3,) m in DH frame n; inertia (xx, yy, zz, xy, xz, yz) kg m^2 about its COM in DH
    frame n axes; attach_time s (0 = from the start; the plant adds it at the first step >= it).
    """

    mass: float
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[float, float, float, float, float, float] = (1e-4, 1e-4, 1e-4, 0.0, 0.0, 0.0)
    attach_time: float = 0.0

    def inertia_matrix(self) -> np.ndarray:
        """(3, 3) inertia about the payload COM, DH frame n axes, kg m^2."""
        xx, yy, zz, xy, xz, yz = self.inertia
        return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)

    def params(self) -> np.ndarray:
        """(10,) [m, mx, my, mz, XX, XY, XZ, YY, YZ, ZZ] of the payload about DH frame n's origin."""
        m, c = self.mass, np.asarray(self.com, dtype=float)
        io = self.inertia_matrix() + m * (c @ c * np.eye(3) - np.outer(c, c))
        return np.array([m, *(m * c), io[0, 0], io[0, 1], io[0, 2], io[1, 1], io[1, 2], io[2, 2]])


def principal(inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(3,) principal moments and (3, 3) right-handed axes (columns) of a symmetric (3, 3) inertia."""
    w, v = np.linalg.eigh(inertia)
    if np.linalg.det(v) < 0:
        v[:, 2] = -v[:, 2]
    return w, v


def _f(x: float) -> str:
    return repr(float(x))


def _vec(v) -> str:
    return " ".join(_f(x) for x in v)


def _inertial_xml(mass: float, t_frame: np.ndarray, com, inertia: np.ndarray) -> str:
    """<inertial> of a body whose COM (m) and inertia (kg m^2) are given in the frame t_frame (4, 4)."""
    moments, axes = principal(np.asarray(inertia, dtype=float))
    origin = t_frame[:3, :3] @ np.asarray(com, dtype=float) + t_frame[:3, 3]
    rpy = rpy_from_matrix(t_frame[:3, :3] @ axes)
    return (f'    <inertial>\n      <origin xyz="{_vec(origin)}" rpy="{_vec(rpy)}"/>\n'
            f'      <mass value="{_f(mass)}"/>\n'
            f'      <inertia ixx="{_f(moments[0])}" ixy="0" ixz="0" iyy="{_f(moments[1])}" iyz="0" '
            f'izz="{_f(moments[2])}"/>\n    </inertial>\n')


def segments(convention: str, t_next: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """DH segments from a link frame's origin to the next joint frame's origin t_next (4, 4).

    Returns a list of (start (3,), end (3,)) in m, zero-length pieces dropped. Standard: the d part
    runs along z first, then a along the rotated x; modified: a along x first, then d along z_next.
    """
    end = t_next[:3, 3]
    if convention == "standard":
        mid = np.array([0.0, 0.0, end[2]])
    else:
        mid = np.array([end[0], 0.0, 0.0])
    pts = [np.zeros(3), mid, end]
    out = []
    for p0, p1 in itertools.pairwise(pts):
        if np.linalg.norm(p1 - p0) > 1e-9:
            out.append((p0, p1))
    return out


def _shape_xml(kind: str, p0: np.ndarray, p1: np.ndarray, radius: float, colour: str) -> str:
    """<visual> or <collision> capsule from p0 to p1 (m)."""
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    z = axis / length
    x = np.cross([0.0, 1.0, 0.0], z) if abs(z[1]) < 0.9 else np.cross([1.0, 0.0, 0.0], z)
    x /= np.linalg.norm(x)
    rot = np.column_stack([x, np.cross(z, x), z])
    mid = 0.5 * (p0 + p1)
    mat = f'\n      <material name="c{colour[:4]}"><color rgba="{colour}"/></material>' if kind == "visual" else ""
    return (f'    <{kind}>\n      <origin xyz="{_vec(mid)}" rpy="{_vec(rpy_from_matrix(rot))}"/>\n'
            f'      <geometry><capsule radius="{_f(radius)}" length="{_f(length)}"/></geometry>{mat}\n'
            f'    </{kind}>\n')


def _sphere_xml(kind: str, radius: float, colour: str) -> str:
    mat = f'\n      <material name="c{colour[:4]}"><color rgba="{colour}"/></material>' if kind == "visual" else ""
    return (f'    <{kind}>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n'
            f'      <geometry><sphere radius="{_f(radius)}"/></geometry>{mat}\n    </{kind}>\n')


def _geometry_xml(convention: str, t_next: np.ndarray | None, radius: float, colour: str) -> str:
    segs = segments(convention, t_next) if t_next is not None else []
    if not segs:
        return _sphere_xml("visual", radius, colour) + _sphere_xml("collision", radius, colour)
    return "".join(_shape_xml(k, p0, p1, radius, colour) for p0, p1 in segs for k in ("visual", "collision"))


def urdf_string(spec: RobotSpec, *, radius: float = DEFAULT_RADIUS, joint_limits: bool = False,
                payload: Payload | None = None, friction: bool = False) -> str:
    """The URDF text of spec: links base, link1..link{n} (+ payload), joints joint1..joint{n}. joint_limits:
    revolute joints with the spec's position, speed and torque limits (else continuous, none: the plant's
    PyBullet model); friction: the spec's Fv, Fc as <dynamics damping friction> (else 0: the plant applies its
    friction itself)."""
    pre, post = split_constants(spec)
    n = spec.n
    out = [(f'<?xml version="1.0"?>\n<!-- generated by armguard.sim.urdf from {Path(spec.path).name} '
            f'(sha256 {spec.sha256[:12]}); {spec.convention} DH; SI units -->\n<robot name="{spec.name}">\n')]
    # base: DH frame 0; carries the geometry up to joint 1 (modified DH: the base-to-joint-1 offset)
    out.append('  <link name="base">\n    <inertial>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n'
               '      <mass value="0"/>\n      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>\n'
               '    </inertial>\n')
    base_segs = segments(spec.convention, pre[0])
    out.append("".join(_shape_xml(k, p0, p1, radius, _COLOURS[1]) for p0, p1 in base_segs
                       for k in ("visual", "collision")))
    out.append("  </link>\n")
    for i, lk in enumerate(spec.links, start=1):
        t_next = pre[i] if i < n else (post[i - 1] if spec.convention == "standard" else None)
        colour = _COLOURS[i % 2]
        out.append(f'  <link name="link{i}">\n')
        out.append(_inertial_xml(lk.mass, post[i - 1], lk.com, lk.inertia_matrix()))
        out.append(_geometry_xml(spec.convention, t_next, radius, colour))
        out.append("  </link>\n")
        parent = "base" if i == 1 else f"link{i - 1}"
        p = pre[i - 1]
        kind = "revolute" if joint_limits else "continuous"
        limit = (f'    <limit lower="{_f(lk.q_min)}" upper="{_f(lk.q_max)}" effort="{_f(lk.tau_max)}" '
                 f'velocity="{_f(lk.qd_max)}"/>\n') if joint_limits else ""
        out.append(f'  <joint name="joint{i}" type="{kind}">\n    <parent link="{parent}"/>\n'
                   f'    <child link="link{i}"/>\n'
                   f'    <origin xyz="{_vec(p[:3, 3])}" rpy="{_vec(rpy_from_matrix(p[:3, :3]))}"/>\n'
                   f'    <axis xyz="0 0 1"/>\n{limit}    <dynamics damping="{_f(lk.Fv) if friction else 0}" '
                   f'friction="{_f(lk.Fc) if friction else 0}"/>\n  </joint>\n')
    if payload is not None:
        out.append('  <link name="payload">\n')
        out.append(_inertial_xml(max(payload.mass, 0.0), post[n - 1], payload.com, payload.inertia_matrix()))
        out.append("  </link>\n")
        out.append(f'  <joint name="payload_fix" type="fixed">\n    <parent link="link{n}"/>\n'
                   f'    <child link="payload"/>\n    <origin xyz="0 0 0" rpy="0 0 0"/>\n  </joint>\n')
    out.append("</robot>\n")
    return "".join(out)


def write_urdf(spec: RobotSpec, path: str | Path, **kwargs) -> Path:
    """Write urdf_string(spec, **kwargs) to path atomically; returns the path."""
    return atomic_write_text(path, urdf_string(spec, **kwargs))


def cli(robot: str, out: str | None = None) -> int:
    """`armguard urdf ROBOT [-o FILE]`: print the spec as a URDF (limits and friction included), or write it to
    FILE. Returns an exit code."""
    spec = load_spec(robot)
    text = urdf_string(spec, joint_limits=True, friction=True)
    if out is None or out == "-":
        sys.stdout.write(text)
    else:
        write_urdf(spec, out, joint_limits=True, friction=True)
        print(f"wrote {out}", file=sys.stderr)
    return 0


def main(argv: list[str] | None = None) -> int:
    """argv-style entry: ROBOT [-o FILE]."""
    ap = argparse.ArgumentParser(prog="armguard urdf", description="URDF of a robot spec for PyBullet")
    ap.add_argument("robot", help="shipped robot name or path to a spec TOML")
    ap.add_argument("-o", "--out", help="output file (default: stdout)")
    args = ap.parse_args(argv)
    return cli(args.robot, args.out)


if __name__ == "__main__":
    raise SystemExit(main())
