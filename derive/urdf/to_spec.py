"""URDF -> robot spec: a serial chain converted exactly to modified (Craig) DH, with its inertials, limits and friction.

`armguard import ROBOT.urdf --out ROBOT.toml [--base LINK] [--tip LINK] [--snap]`, and any robot argument ending
in .urdf (`load_spec`, `load_model`, `--robot`, `armguard run arm.urdf`), which imports into the user cache
(`cached_spec`); `armguard.runtime.model.urdf_model.ensure_derived` derives its model there for `load_model`.

The conversion. armguard.derive.urdf.tree gives, in the base link's frame at q = 0, every joint's axis line (point
p_i, unit direction z_i, sign kept) and the rigid body it moves. The modified-DH frame i has z_i on axis i and x_i
on the common normal from axis i to axis i+1 (intersecting axes: x_i = +-z_i x z_{i+1}, the sign closer to x_{i-1};
parallel axes: the perpendicular through the previous normal's foot, so d_i = 0); frame 0 has z_0 on the base z axis
through the base origin, frame n takes x_n = x_{n-1} (theta_n = 0, d_n = 0). Then, row by row, alpha_{i-1} =
atan2((z_{i-1} x z_i).x_{i-1}, z_{i-1}.z_i), a_{i-1} = (o_i - o_{i-1}).x_{i-1}, theta_i = atan2((x_{i-1} x x_i).z_i,
x_{i-1}.x_i), d_i = (o_i - o_{i-1}).z_i. The DH joint angle is the URDF joint angle (the offset is in theta_i). Any
chain of lines has such rows, so the conversion is exact: the composed rows are checked against the frames (1e-12)
before anything is written. Frame 0 relative to the base link is the spec's `base_pose`; gravity (-9.81 m/s^2 along
the URDF root's z) is expressed in frame 0.

Bodies: each joint's link plus every link fixed to it (and, below the tip, every link on a locked joint) merged
(tree.Body.merge), then expressed in its DH frame: COM R_i^T (c - o_i), inertia R_i^T I R_i.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from armguard.derive.urdf.tree import URDFError, matrix_rpy, read_urdf, serial_chain
from armguard.errors import one_line

GRAVITY = 9.81           # m/s^2, along -z of the URDF root link (URDF has no gravity; this is ROS's and Pinocchio's)
CHECK_TOL = 1e-12        # m and rad: the DH rows must reproduce the frames to this
_ZERO = 1e-13            # m, rad: conversion round-off below this is zero (exact zeros keep the derivation small)


def _clean(x: float, quarter: bool = False) -> float:
    """Round-off of the conversion removed: |x| < _ZERO -> 0; angles within _ZERO of k pi/2 -> k pi/2."""
    if abs(x) < _ZERO:
        return 0.0
    if quarter:
        k = round(x / (math.pi / 2))
        if abs(x - k * math.pi / 2) < _ZERO:
            return k * math.pi / 2
    return float(x)


def _closest(a, z, p, w):
    """Closest points of the non-parallel lines a + t z and p + u w: returns (on the first, on the second)."""
    b = z @ w
    r = a - p
    d, e = z @ r, w @ r
    den = 1.0 - b * b
    t, u = (b * e - d) / den, (e - b * d) / den
    return a + t * z, p + u * w


def dh_frames(axes) -> list[np.ndarray]:
    """Modified-DH frames 0..n (4, 4) in the base frame for the joint axis lines [(p_i, z_i)] (module docstring)."""
    frames = []
    z_prev, anchor, x_prev = np.array([0.0, 0.0, 1.0]), np.zeros(3), np.array([1.0, 0.0, 0.0])
    lines = list(axes)
    for i in range(len(lines) + 1):
        z = z_prev
        if i < len(lines):
            p_next, z_next = lines[i]
            cross = np.cross(z, z_next)
            if np.linalg.norm(cross) > 1e-9:
                o, landing = _closest(anchor, z, p_next, z_next)
                x = cross / np.linalg.norm(cross)
                if x @ x_prev < 0:
                    x = -x
            else:
                w = p_next - anchor
                perp = w - (w @ z) * z
                o, landing = anchor, anchor + perp
                if np.linalg.norm(perp) > 1e-12:
                    x = perp / np.linalg.norm(perp)
                    if x @ x_prev < 0:
                        x = -x
                else:
                    x = x_prev - (x_prev @ z) * z
                    x /= np.linalg.norm(x)
        else:
            o, x = anchor, x_prev - (x_prev @ z) * z
            x /= np.linalg.norm(x)
        F = np.eye(4)
        F[:3, 0], F[:3, 1], F[:3, 2], F[:3, 3] = x, np.cross(z, x), z, o
        frames.append(F)
        if i < len(lines):
            z_prev, anchor, x_prev = z_next, landing, x
    return frames


def dh_rows(frames) -> list[tuple[float, float, float, float]]:
    """(alpha_{i-1}, a_{i-1}, d_i, theta_i) for i = 1..n from consecutive modified-DH frames."""
    rows = []
    for F0, F1 in zip(frames[:-1], frames[1:]):
        x0, z0, o0 = F0[:3, 0], F0[:3, 2], F0[:3, 3]
        x1, z1, o1 = F1[:3, 0], F1[:3, 2], F1[:3, 3]
        alpha = math.atan2(np.cross(z0, z1) @ x0, z0 @ z1)
        theta = math.atan2(np.cross(x0, x1) @ z1, x0 @ x1)
        rows.append((_clean(alpha, True), _clean((o1 - o0) @ x0), _clean((o1 - o0) @ z1), _clean(theta, True)))
    return rows


def _row_T(alpha, a, d, theta):
    ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
    return np.array([[ct, -st, 0, a], [ca * st, ca * ct, -sa, -sa * d], [sa * st, sa * ct, ca, ca * d], [0, 0, 0, 1]])


def check_rows(frames, rows) -> float:
    """Largest deviation (m or rad-like, entries of T) of the composed rows from the frames; raises past CHECK_TOL."""
    T, worst = frames[0].copy(), 0.0
    for k, row in enumerate(rows, 1):
        T = T @ _row_T(*row)
        worst = max(worst, float(np.abs(T - frames[k]).max()))
    if not worst <= CHECK_TOL:
        raise RuntimeError(f"URDF -> DH conversion check failed: {worst:.3g} > {CHECK_TOL:g} (a bug; please report)")
    return worst


@dataclass(frozen=True)
class Imported:
    """An import: the spec's TOML text, its robot name, the warnings, the frames (4, 4) 0..n in the base frame."""

    text: str
    name: str
    warnings: tuple
    frames: tuple
    check: float


def spec_name(urdf_name: str) -> str:
    """The URDF robot name as a spec identifier (a shipped robot's name gets '_urdf': no silent swap)."""
    from armguard.derive.spec import SHIPPED

    name = re.sub(r"[^A-Za-z0-9_]", "_", urdf_name or "robot")
    if not name[:1].isalpha():
        name = "r_" + name
    name = name[:59]
    return name + "_urdf" if name in SHIPPED else name


def _num(x) -> str:
    return repr(float(x))


def _vec(v) -> str:
    return "[" + ", ".join(_num(x) for x in v) + "]"


def import_urdf(path, base: str | None = None, tip: str | None = None, snap: bool = False) -> Imported:
    """Read `path` and convert it (module docstring); raises URDFError/SpecError naming the file and element."""
    from armguard.derive.spec import SpecError, _build

    path = Path(path)
    raw = path.read_bytes() if path.is_file() else b""
    robot, warnings = read_urdf(path, snap=snap)
    chain = serial_chain(path, robot, base=base, tip=tip)
    warnings = list(warnings) + chain.warnings
    Tb = np.linalg.inv(chain.T_base)
    Rb = Tb[:3, :3]
    axes = [(Tb[:3, :3] @ p + Tb[:3, 3], Rb @ z) for p, z in chain.axes]
    frames = dh_frames(axes)
    rows = dh_rows(frames)
    worst = check_rows(frames, rows)
    g = frames[0][:3, :3].T @ (Rb @ np.array([0.0, 0.0, -GRAVITY]))
    R0 = frames[0][:3, :3]
    pose = [*(_clean(x) for x in frames[0][:3, 3]), *(_clean(x, True) for x in matrix_rpy(R0))]
    name = spec_name(robot.name)
    sha = hashlib.sha256(raw).hexdigest()
    src = f"{path.name} (sha256 {sha[:12]})"
    inertial_src = (f"{src}: link <inertial> (mass, origin xyz rpy, inertia); links on fixed joints merged into "
                    "their parent (parallel-axis theorem), in DH link frames")
    lines = [
        f"# {name}: imported by `armguard import` from {path.name}; modified DH converted exactly from the URDF's",
        f"# joint origins and axes (checked: composed rows match the frames to {worst:.1e}). Chain {chain.base} -> "
        f"{chain.tip}.",
        *(f"# warning: {w}" for w in warnings),
        f"name = {json.dumps(name)}",
        'convention = "modified"',
        f"gravity = {_vec(_clean(x) for x in g)}  # m/s^2 in DH frame 0 (URDF root z up)",
        f"base_pose = {_vec(pose)}  # DH frame 0 in the base link '{chain.base}': x y z (m), roll pitch yaw (rad)",
        f"description = {json.dumps(f'{robot.name} imported from {path.name} ({chain.base} -> {chain.tip})')}",
        "",
        "[sources]",
        f"dh = {json.dumps(f'{src}: joint origins (xyz, rpy) and axes, converted to modified DH (exact)')}",
        f"inertial = {json.dumps(inertial_src)}",
        f"friction = {json.dumps(f'{src}: joint <dynamics damping> -> Fv, <dynamics friction> -> Fc (absent: 0)')}",
        f"limits = {json.dumps(f'{src}: joint <limit lower upper velocity effort> (continuous joints: +-2 pi)')}",
    ]
    for k, (j, body, row) in enumerate(zip(chain.joints, chain.bodies, rows)):
        R, o = frames[k + 1][:3, :3], frames[k + 1][:3, 3]
        c = R.T @ (Rb @ body.com + Tb[:3, 3] - o)
        inertia = R.T @ (Rb @ body.inertia @ Rb.T) @ R
        scale = max(abs(inertia).max(), 1e-300)
        iv = [inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]]
        iv = [0.0 if abs(v) < 1e-13 * scale else float(v) for v in iv]
        lim, dyn = j.limit, j.dynamics
        where = f"joint '{j.name}' limit"
        if j.type == "continuous":
            q_min, q_max = -2 * math.pi, 2 * math.pi
        else:
            if lim is None or lim.lower is None or lim.upper is None:
                raise URDFError(path, where, "a revolute joint needs <limit lower upper>")
            q_min, q_max = float(lim.lower), float(lim.upper)
        for key in ("velocity", "effort"):
            v = getattr(lim, key, None) if lim is not None else None
            if v is None or not v > 0:
                raise URDFError(path, f"{where} {key}", f"missing or not positive ({v!r}): the spec needs the "
                                                        "joint's speed and torque limits")
        fv = float(dyn.damping or 0.0) if dyn is not None else 0.0
        fc = float(dyn.friction or 0.0) if dyn is not None else 0.0
        merged = [n for n in body.names if n != j.child]
        link_src = f"{src}: joint {j.name!r} ({j.type}), link {j.child!r}"
        if merged:
            link_src += " with " + ", ".join(merged) + " merged"
        lines += [
            "", "[[link]]",
            f"name = {json.dumps(j.name)}",
            'joint = "revolute"',
            f"alpha = {_num(row[0])}", f"a = {_num(row[1])}", f"d = {_num(row[2])}", f"theta = {_num(row[3])}",
            f"q_min = {_num(q_min)}", f"q_max = {_num(q_max)}",
            f"qd_max = {_num(lim.velocity)}", f"tau_max = {_num(lim.effort)}",
            f"mass = {_num(body.mass)}",
            f"com = {_vec(_clean(x) for x in c)}",
            f"inertia = {_vec(iv)}",
            f"Fv = {_num(fv)}", f"Fc = {_num(fc)}",
            f"source = {json.dumps(link_src)}",
        ]
    # comments carry URDF names: one line each, whatever the file put in them
    text = "\n".join(one_line(ln) if ln.startswith("#") else ln for ln in lines) + "\n"
    import tomllib

    try:
        _build(path, tomllib.loads(text), sha)
    except SpecError as e:
        m = re.match(r"link\[(\d+)\]", e.field)
        joint = f" (URDF joint '{chain.joints[int(m.group(1)) - 1].name}')" if m else ""
        raise SpecError(path, e.field + joint, e.problem) from None
    return Imported(text=text, name=name, warnings=tuple(warnings), frames=tuple(frames), check=worst)


# --- the user cache: a URDF named as a robot ------------------------------------------------------------------

def _source_hash() -> str:
    from armguard.derive import spec

    here = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for f in (here / "to_spec.py", here / "tree.py", Path(spec.__file__)):
        h.update(f.read_bytes())
    return h.hexdigest()


def cached_spec(path, base: str | None = None, tip: str | None = None, snap: bool = False) -> Path:
    """The spec imported from the URDF `path` (as a robot argument: the defaults, root to the single chain's end,
    no snapping), written once into `<cache>/urdf/<stem>-<hash>/<stem>.toml`; the hash covers the URDF's bytes,
    the options and the importer's source."""
    from armguard.fileio import atomic_write_text
    from armguard.paths import cache_dir

    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise URDFError(path, "<file>", f"cannot read: {e.strerror}") from None
    opts = json.dumps([base, tip, bool(snap)]).encode()
    key = hashlib.sha256(raw + opts + _source_hash().encode()).hexdigest()[:16]
    stem = re.sub(r"[^A-Za-z0-9_]", "_", path.stem) or "robot"
    out = cache_dir() / "urdf" / f"{stem}-{key}" / f"{stem}.toml"
    if not out.is_file():
        imp = import_urdf(path, base=base, tip=tip, snap=snap)
        from armguard.console import LOG

        for w in imp.warnings:
            LOG.warning(f"{path.name}: {w}")
        atomic_write_text(out, imp.text)
    return out


def cmd_import(args) -> int:
    """`armguard import URDF --out TOML [--base LINK] [--tip LINK] [--snap]`: write the spec (staged, renamed)."""
    from armguard.console import LOG
    from armguard.errors import InputError
    from armguard.fileio import atomic_write_text

    out = Path(args.out)
    if out.suffix != ".toml":
        raise InputError(out, "--out", "must be a .toml file")
    if out.is_dir():
        raise InputError(out, "--out", "is a folder")
    imp = import_urdf(args.urdf, base=args.base, tip=args.tip, snap=args.snap)
    for w in imp.warnings:
        LOG.warning(f"{Path(args.urdf).name}: {w}")
    atomic_write_text(out, imp.text)
    LOG.info(f"{imp.name}: {len(imp.frames) - 1} joints, modified DH (rows reproduce the URDF frames to "
             f"{imp.check:.1e}) -> {out}")
    return 0
