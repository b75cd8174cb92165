"""A URDF read into a serial chain of revolute joints with rigid bodies (stage before the DH conversion).

Parsing is urdf_parser_py's (the ROS URDF parser, the optional extra `armguard[urdf]`, imported only here when
a URDF is read). Everything below works on plain numpy in the URDF root frame at the zero configuration:

- `read_urdf(path, snap)`: parse; report every angle (joint and inertial origin rpy) within SNAP_TOL of a
  multiple of pi/2 but not on it, and with `snap` replace it by the multiple.
- `serial_chain(tree, base, tip)`: the path of moving joints base -> tip. Joints must be revolute or
  continuous; fixed joints merge their child into the parent link; moving joints that hang below the tip are
  locked at q = 0 and merged (a tool or gripper) with a warning; a moving joint branching off a moving link of
  the chain is refused (not a serial chain). Without --tip the chain runs down while exactly one child subtree
  holds a moving joint.
- `Body`: mass (kg), COM (m) and inertia about the COM (kg m^2), all in the root frame; `merge` combines
  bodies (masses add, COM the mass-weighted mean, inertias by the parallel-axis theorem about the new COM).

URDF conventions: a joint's origin (xyz, rpy, R = Rz(y) Ry(p) Rx(r)) places the joint frame, which is the
child link's frame, in the parent link's frame; the joint turns about `axis` (joint frame, default x) through
that origin, so T_parent_child(q) = T_origin Rot(axis, q).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from armguard.errors import InputError

SNAP_TOL = 1e-3          # rad: an angle this close to k pi/2 (and not on it) is reported, snapped with --snap
EXACT_TOL = 1e-13        # rad: closer than this is the multiple itself written in floating point
PRINT_TOL = 1e-9         # rad: closer than this is the multiple written to ~11 digits (one summary line)
MOVING = ("revolute", "continuous", "prismatic", "floating", "planar")
SUPPORTED = ("revolute", "continuous")


class URDFError(InputError):
    """A URDF the importer cannot turn into a spec: names the file and the element (CLI exit 2)."""


def rpy_matrix(rpy) -> np.ndarray:
    """(3, 3) rotation of URDF roll-pitch-yaw (rad): R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def matrix_rpy(R) -> tuple[float, float, float]:
    """Inverse of rpy_matrix (pitch in [-pi/2, pi/2])."""
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if math.hypot(R[0, 0], R[1, 0]) < 1e-12:          # gimbal lock: put the whole yaw into roll
        return math.atan2(-R[1, 2], R[1, 1]), pitch, 0.0
    return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])


def transform(xyz, rpy) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(rpy)
    T[:3, 3] = xyz
    return T


@dataclass
class Body:
    """A rigid body in the root frame: mass (kg), COM c (3,) m, inertia I (3, 3) kg m^2 about the COM."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray
    names: list = field(default_factory=list)

    @staticmethod
    def merge(bodies: list[Body]) -> Body:
        """One body: m = sum m_k, c = sum m_k c_k / m, I = sum I_k + m_k (|r_k|^2 E - r_k r_k^T), r_k = c_k - c."""
        m = sum(b.mass for b in bodies)
        names = [n for b in bodies for n in b.names]
        if m <= 0:
            return Body(0.0, np.zeros(3), np.zeros((3, 3)), names)
        c = sum(b.mass * b.com for b in bodies) / m
        inertia = np.zeros((3, 3))
        for b in bodies:
            r = b.com - c
            inertia += b.inertia + b.mass * (r @ r * np.eye(3) - np.outer(r, r))
        return Body(m, c, inertia, names)


@dataclass
class Chain:
    """The serial chain: joints base -> tip, per joint its axis line and the rigid body it moves (root frame)."""

    base: str
    tip: str
    joints: list            # urdf_parser_py Joint objects, base to tip (revolute/continuous only)
    axes: list              # per joint (point (3,), unit direction (3,)) in the root frame at q = 0
    bodies: list            # per joint the merged Body it moves
    T_base: np.ndarray      # (4, 4) the base link's pose in the root frame at q = 0
    warnings: list


def _parse(path: Path, text: str):
    try:
        import urdf_parser_py.xml_reflection.core as xr
        from urdf_parser_py.urdf import URDF
    except ImportError:
        raise InputError(path, "<file>", "reading a URDF needs urdf_parser_py: pip install 'armguard[urdf]'") from None
    notes = []
    old = xr.on_error
    xr.on_error = notes.append            # unknown tags (gazebo, transmission extras) are not our business
    try:
        robot = URDF.from_xml_string(_without_geometry(text))
    except Exception as e:                # lxml syntax errors, missing required attributes, bad numbers
        raise URDFError(path, "<file>", f"not a readable URDF: {type(e).__name__}: {e}") from None
    finally:
        xr.on_error = old
    return robot


def _without_geometry(text: str) -> bytes:
    """The URDF without its <visual> and <collision> elements: the dynamics need joints and inertials only, and
    geometry tags the parser does not know (PyBullet's capsule, a vendor's mesh options) must not refuse an arm."""
    from lxml import etree

    root = etree.fromstring(text.encode("utf-8"))
    for el in [e for e in root.iter("visual", "collision")]:
        el.getparent().remove(el)
    return etree.tostring(root)


def _near_quarter(x: float) -> tuple[float, float]:
    """(nearest multiple of pi/2, x minus it)."""
    k = round(x / (math.pi / 2))
    return k * math.pi / 2, x - k * math.pi / 2


def _quarter_name(q: float) -> str:
    k = round(q / (math.pi / 2))
    return {0: "0", 1: "pi/2", -1: "-pi/2", 2: "pi", -2: "-pi"}.get(k, f"{k} pi/2")


def read_urdf(path, snap: bool = False):
    """Parse `path`; returns (robot, warnings). Angles near k pi/2 are reported (and with `snap` set to it)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise URDFError(path, "<file>", f"cannot read: {e.strerror}") from None
    except UnicodeDecodeError:
        raise URDFError(path, "<file>", "not UTF-8 text") from None
    robot = _parse(path, text)
    warnings, tiny = [], []
    poses = [(f"joint '{j.name}' origin rpy", j.origin) for j in robot.joints]
    poses += [(f"link '{lk.name}' inertial origin rpy", lk.inertial.origin) for lk in robot.links
              if lk.inertial is not None]
    for where, pose in poses:
        if pose is None:
            continue
        for key in ("xyz", "rpy"):
            v = getattr(pose, key)
            if v is not None and not (len(v) == 3 and all(math.isfinite(float(x)) for x in v)):
                raise URDFError(path, where.replace("rpy", key), f"must be 3 finite numbers, got {list(v)}")
        if pose.rpy is None:
            continue
        for k, x in enumerate(pose.rpy):
            q, err = _near_quarter(float(x))
            if not EXACT_TOL < abs(err) <= SNAP_TOL:
                continue
            if abs(err) <= PRINT_TOL:
                tiny.append(abs(err))
            else:
                fix = f"snapped to {q:.17g}" if snap else "kept as written (--snap makes it exact)"
                warnings.append(f"{where}[{k}] = {x!r} rad is {_quarter_name(q)} {err:+.2e} rad (error "
                                f"{abs(err):.1e} m per m of reach if {_quarter_name(q)} was meant): {fix}")
            if snap:
                pose.rpy[k] = q
    if tiny:
        fix = "snapped" if snap else "kept as written (--snap makes them exact)"
        warnings.append(f"{len(tiny)} angles are multiples of pi/2 written to 11-12 digits (at most {max(tiny):.1e} "
                        f"rad off): {fix}")
    return robot, warnings


def _pose(p) -> np.ndarray:
    if p is None:
        return np.eye(4)
    return transform(p.xyz if p.xyz is not None else [0, 0, 0], p.rpy if p.rpy is not None else [0, 0, 0])


def _axis(path, joint) -> np.ndarray:
    a = np.array(joint.axis if joint.axis is not None else [1.0, 0.0, 0.0], dtype=float)
    nrm = np.linalg.norm(a)
    if not np.isfinite(nrm) or nrm < 1e-9:
        raise URDFError(path, f"joint '{joint.name}' axis", f"must be a non-zero vector, got {joint.axis}")
    return a / nrm


def _link_body(path, link, T_link) -> Body:
    """The link's own inertial in the root frame (none: zero mass)."""
    inl = link.inertial
    if inl is None or inl.mass is None:
        return Body(0.0, np.zeros(3), np.zeros((3, 3)), [link.name])
    m = float(inl.mass)
    if not math.isfinite(m) or m < 0:
        raise URDFError(path, f"link '{link.name}' inertial mass", f"must be >= 0 kg, got {inl.mass!r}")
    T = T_link @ _pose(inl.origin)
    i = inl.inertia
    vals = [0.0] * 6 if i is None else [i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz]
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in vals):
        raise URDFError(path, f"link '{link.name}' inertial inertia", f"must be finite numbers, got {vals}")
    xx, yy, zz, xy, xz, yz = vals
    local = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)
    R = T[:3, :3]
    return Body(m, T[:3, 3].copy(), R @ local @ R.T, [link.name])


def serial_chain(path, robot, base: str | None = None, tip: str | None = None) -> Chain:
    """The chain base -> tip of `robot` (see the module docstring); raises URDFError naming the element."""
    path = Path(path)
    links = {lk.name: lk for lk in robot.links}
    children: dict[str, list] = {name: [] for name in links}
    parent_joint = {}
    for j in robot.joints:
        if j.parent not in links or j.child not in links:
            raise URDFError(path, f"joint '{j.name}'", f"names a link that does not exist ({j.parent} -> {j.child})")
        if j.child in parent_joint:
            raise URDFError(path, f"link '{j.child}'", "has two parent joints (not a tree)")
        children[j.parent].append(j)
        parent_joint[j.child] = j
    roots = [n for n in links if n not in parent_joint]
    if len(roots) != 1:
        raise URDFError(path, "<robot>", f"must have exactly one root link, found {roots or 'none (a cycle)'}")
    root = roots[0]
    for name, arg in (("--base", base), ("--tip", tip)):
        if arg is not None and arg not in links:
            raise URDFError(path, name, f"no link '{arg}' (links: {', '.join(sorted(links))})")
    T = {root: np.eye(4)}                  # every link's pose in the root frame at q = 0
    order = [root]
    for name in order:
        for j in children[name]:
            T[j.child] = T[name] @ _pose(j.origin)
            order.append(j.child)
    base = base or root
    warnings = []

    def moving_below(j) -> list:
        out = [j] if j.type in MOVING else []
        for c in children[j.child]:
            out += moving_below(c)
        return out

    if tip is None:                         # walk down while exactly one child subtree holds a moving joint
        tip = base
        while True:
            subs = [(c, moving_below(c)) for c in children[tip]]
            subs = [(c, m) for c, m in subs if m]
            if not subs:
                break
            if len(subs) > 1:
                what = "; ".join(f"{c.child}: " + ", ".join(f"{m.name} ({m.type})" for m in ms[:3]) for c, ms in subs)
                raise URDFError(path, f"link '{tip}'", f"the tree branches here ({what}): not a serial chain; name "
                                                       "the arm's last link with --tip (what hangs below it is "
                                                       "merged, locked at q = 0)")
            tip = subs[0][0].child
    path_joints = []                        # joints base -> tip
    at = tip
    while at != base:
        if at not in parent_joint:
            raise URDFError(path, "--tip", f"link '{tip}' is not below the base link '{base}'")
        path_joints.append(parent_joint[at])
        at = parent_joint[at].parent
    path_joints.reverse()
    moving = [j for j in path_joints if j.type in MOVING]
    if not moving:
        raise URDFError(path, "--tip", f"no moving joint between '{base}' and '{tip}'")
    for j in moving:
        if j.type not in SUPPORTED:
            raise URDFError(path, f"joint '{j.name}'", f"is {j.type}: only revolute and continuous joints are "
                                                       "supported (a serial chain of rotary joints)")
        if getattr(j, "mimic", None) is not None:
            raise URDFError(path, f"joint '{j.name}'", "is a mimic joint: not supported on the chain")
    above, at = [], base
    while at in parent_joint:
        above += [parent_joint[at]] if parent_joint[at].type in MOVING else []
        at = parent_joint[at].parent
    if above:
        warnings.append(f"moving joints above the base link '{base}' are taken at q = 0: "
                        + ", ".join(j.name for j in above))
    index = {j.name: k for k, j in enumerate(moving)}
    owner = {base: None}                    # link -> chain joint index of its body; None: fixed to the base
    for name in order:
        pj = parent_joint.get(name)
        if pj is None or pj.parent not in owner or name in owner:
            continue                        # above the base, or below a moving joint off the chain at the base
        o = owner[pj.parent]
        if pj.name in index:
            owner[name] = index[pj.name]
        elif pj.type not in MOVING:
            owner[name] = o                 # fixed joint: merged into its parent's body (or the base)
        elif o is None:
            continue                        # moves on the fixed base: it does not load the chain
        elif o == len(moving) - 1 and _below(pj.parent, tip, parent_joint):
            warnings.append(f"joint '{pj.name}' ({pj.type}) below the tip '{tip}' is locked at q = 0; its link "
                            f"'{name}' is merged into the last link")
            owner[name] = o
        else:
            raise URDFError(path, f"joint '{pj.name}'", f"({pj.type}) branches off the moving link '{pj.parent}': "
                                                       "not a serial chain")
    bodies = []
    for k, j in enumerate(moving):
        parts = [_link_body(path, links[n], T[n]) for n in order if owner.get(n) == k]
        b = Body.merge(parts)
        if b.mass <= 0:
            raise URDFError(path, f"link '{j.child}' inertial", f"joint '{j.name}' moves no mass (links "
                                                                f"{', '.join(b.names)} have no <inertial>)")
        bodies.append(b)
    axes = []
    for j in moving:
        Tj = T[j.child]
        axes.append((Tj[:3, 3].copy(), Tj[:3, :3] @ _axis(path, j)))
    return Chain(base=base, tip=tip, joints=moving, axes=axes, bodies=bodies, T_base=T[base], warnings=warnings)


def _below(name, tip, parent_joint) -> bool:
    """True when link `name` is the tip or lies below it."""
    while True:
        if name == tip:
            return True
        if name not in parent_joint:
            return False
        name = parent_joint[name].parent
