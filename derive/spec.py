"""Robot specs: TOML files loaded into frozen, typed, validated dataclasses.

Stage 0 of the pipeline (spec -> kinematics -> dynamics -> regressor -> base -> emit). Pure standard
library + numpy, so the runtime and the simulator can read specs without SymPy.

Units are SI throughout: m, rad, kg, kg m^2, N m, N m s/rad, m/s^2.

A spec file looks like::

    name = "arm3"
    convention = "standard"          # "standard" (Spong/Corke) or "modified" (Craig)
    gravity = [0.0, 0.0, -9.81]      # m/s^2, in the base frame
    description = "..."
    [sources]                        # where each group of numbers comes from
    dh = "..."; inertial = "..."; friction = "..."; limits = "..."
    [[link]]                         # one table per joint/link, base to tip
    name = "waist"; joint = "revolute"
    alpha = 1.5707963267948966; a = 0.0; d = 0.317; theta = 0.0     # DH row: rad, m, m, rad (offset)
    q_min = -2.9; q_max = 2.9; qd_max = 2.0; tau_max = 150.0         # rad, rad, rad/s, N m
    mass = 8.0                                                       # kg
    com = [0.0, 0.0, 0.0]            # m, centre of mass in the DH link frame
    inertia = [xx, yy, zz, xy, xz, yz]  # kg m^2, about the centre of mass, DH link-frame axes
    Fv = 1.0; Fc = 1.0               # N m s/rad, N m
    source = "..."                   # optional per-link override of [sources]

Optional top-level ``base_pose = [x, y, z, roll, pitch, yaw]`` (m, rad; URDF rpy order, R = Rz(yaw) Ry(pitch)
Rx(roll)) places DH frame 0 in the robot's mounting frame (e.g. the URDF base link a spec was imported from).
It is kinematics only: the dynamics live in DH frame 0, where ``gravity`` is given.

Physical checks on every link (a spec that no body can have is refused): mass > 0; the inertia about the COM
positive definite, its principal moments obeying the triangle inequality (a + b >= c, relative tolerance
TRIANGLE_TOL) and the smallest at least INERTIA_FLOOR * mass * (1 m)^2, i.e. a radius of gyration of at
least 1 mm about every axis (an inertia of 1e-300 kg m^2 is a placeholder, not a link).

For the standard convention the row of link i is (alpha_i, a_i, d_i, theta_i) and
T_{i-1,i} = Rz(q_i + theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i); joint i turns about z_{i-1}.
For the modified convention the row of link i is (alpha_{i-1}, a_{i-1}, d_i, theta_i) and
T_{i-1,i} = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(q_i + theta_i) Tz(d_i); joint i turns about z_i.
Either way link i's inertial values are given in DH frame i.
"""

from __future__ import annotations

import hashlib
import math
import os
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from armguard import validate as V
from armguard.errors import InputError
from armguard.paths import cache_dir

CONVENTIONS = ("standard", "modified")
JOINT_TYPES = ("revolute",)
PARAMS_PER_LINK = ("m", "mx", "my", "mz", "XX", "XY", "XZ", "YY", "YZ", "ZZ", "Fv", "Fc")
ROBOTS_DIR = Path(__file__).resolve().parent.parent / "robots"
SHIPPED = ("planar2", "arm3", "puma560", "ur5", "panda")
GENERATED_DIR = Path(__file__).resolve().parent.parent / "generated"
MAX_JOINTS = 20
INERTIA_FLOOR = 1e-6      # kg m^2 per kg: smallest principal moment about the COM >= this * mass (r_gyr >= 1 mm)
TRIANGLE_TOL = 1e-6       # relative: principal moments a + b >= c (1 - TRIANGLE_TOL); rounded CAD values pass
JOINT_LIMIT_TOL = 1e-3    # rad: a joint limit may pass 2 pi by this (+-6.2832 is +-2 pi rounded)
# Beyond these a value is a typo or a unit mistake, not a robot (SI units).
LIMITS = {"length": 100.0, "mass": 1e4, "inertia": 1e4, "qd_max": 1e3, "tau_max": 1e6, "Fv": 1e5,
          "gravity": 100.0}

_TOP_REQUIRED = {"name": str, "convention": str, "gravity": list, "link": list, "sources": dict}
_TOP_OPTIONAL = {"description": str, "base_pose": list}
_SOURCE_KEYS = {"dh", "inertial", "friction", "limits"}
_LINK_REQUIRED = {
    "name": str, "joint": str, "alpha": float, "a": float, "d": float, "theta": float,
    "q_min": float, "q_max": float, "qd_max": float, "tau_max": float,
    "mass": float, "com": list, "inertia": list, "Fv": float, "Fc": float,
}
_LINK_OPTIONAL = {"source": str}


class SpecError(InputError):
    """A spec is invalid. Carries the file and the dotted field so the CLI can name both (exit 2)."""


@dataclass(frozen=True)
class Link:
    """One joint and the link it moves. Lengths m, angles rad, mass kg, inertia kg m^2."""

    name: str
    joint: str
    alpha: float
    a: float
    d: float
    theta: float
    q_min: float
    q_max: float
    qd_max: float
    tau_max: float
    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]  # xx yy zz xy xz yz about the COM
    Fv: float
    Fc: float
    source: str = ""

    def inertia_matrix(self) -> np.ndarray:
        """(3, 3) inertia about the centre of mass, DH link-frame axes, kg m^2."""
        xx, yy, zz, xy, xz, yz = self.inertia
        return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])

    def params(self) -> np.ndarray:
        """(12,) full parameters [m, mx, my, mz, XX, XY, XZ, YY, YZ, ZZ, Fv, Fc].

        First moments m*c (kg m) and inertia about the DH frame origin (parallel-axis theorem,
        kg m^2), which is what makes the dynamics linear in the parameters.
        """
        m = self.mass
        c = np.asarray(self.com)
        io = self.inertia_matrix() + m * (c @ c * np.eye(3) - np.outer(c, c))
        return np.array([m, *(m * c), io[0, 0], io[0, 1], io[0, 2], io[1, 1], io[1, 2], io[2, 2],
                         self.Fv, self.Fc])


@dataclass(frozen=True)
class RobotSpec:
    """A robot: DH chain, limits, true inertial and friction values (the simulator's plant)."""

    name: str
    convention: str
    gravity: tuple[float, float, float]
    links: tuple[Link, ...]
    sources: dict
    description: str
    path: str
    sha256: str
    base_pose: tuple = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)   # DH frame 0 in the mounting frame: x y z (m) r p y (rad)

    @property
    def n(self) -> int:
        return len(self.links)

    def param_names(self) -> list[str]:
        """Full parameter names, per joint i (1-based) the block m{i} mx{i} ... ZZ{i} Fv{i} Fc{i}."""
        return [f"{p}{i}" for i in range(1, self.n + 1) for p in PARAMS_PER_LINK]

    def params(self) -> np.ndarray:
        """(12 n,) the spec's parameter vector ordered as param_names(): the nominal model for a robot spec, the
        plant's own values for a plant spec (sim/perturb.py)."""
        return np.concatenate([lk.params() for lk in self.links])

    def limits(self) -> dict[str, np.ndarray]:
        """Joint limits as arrays: q_min, q_max (rad), qd_max (rad/s), tau_max (N m)."""
        return {k: np.array([getattr(lk, k) for lk in self.links])
                for k in ("q_min", "q_max", "qd_max", "tau_max")}


def resolve(robot: str | Path) -> Path:
    """A shipped robot name (e.g. 'panda'), a path to a spec TOML, or a URDF (imported into the user cache)
    -> the TOML path."""
    p = Path(robot)
    if str(robot) == "":
        raise SpecError(p, "name", "empty robot name")
    if p.suffix.lower() == ".urdf":        # imported once into the user cache (derive/urdf/to_spec.py)
        from armguard.derive.urdf.to_spec import cached_spec

        return cached_spec(p)
    if p.suffix == ".toml" or p.exists():
        return p
    if not V.IDENTIFIER.fullmatch(str(robot)):
        raise SpecError(p, "name", f"no such spec file, and {str(robot)!r} is not a robot name "
                                   f"(shipped: {', '.join(SHIPPED)})")
    cand = ROBOTS_DIR / f"{robot}.toml"
    if not cand.exists():
        raise SpecError(p, "name", f"no shipped robot '{robot}' (shipped: {', '.join(SHIPPED)}) "
                                   "and no such file")
    return cand


def load_spec(robot: str | Path) -> RobotSpec:
    """Load and validate a spec; raises SpecError naming the file and the field."""
    path = resolve(robot)
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise SpecError(path, "<file>", f"cannot read: {e.strerror}") from None
    if len(raw) > 1 << 20:
        raise SpecError(path, "<file>", f"{len(raw)} bytes: too large for a robot spec (> 1 MiB)")
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise SpecError(path, "<file>", f"not valid TOML: {e}") from None
    return _build(path, data, hashlib.sha256(raw).hexdigest())


def _check_fields(path, where, table, required, optional):
    for key in required:
        if key not in table:
            raise SpecError(path, f"{where}{key}", "missing")
    for key in table:
        if key not in required and key not in optional:
            raise SpecError(path, f"{where}{key}",
                            f"unknown field (allowed: {', '.join(sorted({**required, **optional}))})")
    for key, typ in {**required, **optional}.items():
        if key not in table:
            continue
        val = table[key]
        if typ is float:
            if isinstance(val, bool) or not isinstance(val, (int, float)):
                raise SpecError(path, f"{where}{key}", f"must be a number, got {val!r}")
            if not math.isfinite(val):
                raise SpecError(path, f"{where}{key}", f"must be finite, got {val!r}")
        elif not isinstance(val, typ):
            raise SpecError(path, f"{where}{key}", f"must be a {typ.__name__}, got {val!r}")


def _vector(path, field, val, length):
    if len(val) != length:
        raise SpecError(path, field, f"must have {length} entries, got {len(val)}")
    for k, x in enumerate(val):
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            raise SpecError(path, f"{field}[{k}]", f"must be a number, got {x!r}")
        if not math.isfinite(x):
            raise SpecError(path, f"{field}[{k}]", f"must be finite, got {x!r}")
    return tuple(float(x) for x in val)


def _build(path: Path, data: dict, sha: str) -> RobotSpec:
    _check_fields(path, "", data, _TOP_REQUIRED, _TOP_OPTIONAL)
    V.identifier(path, "name", data["name"])
    if data["convention"] not in CONVENTIONS:
        raise SpecError(path, "convention",
                        f"unknown convention {data['convention']!r} (use one of {', '.join(CONVENTIONS)})")
    gravity = _vector(path, "gravity", data["gravity"], 3)
    base_pose = _vector(path, "base_pose", data.get("base_pose", [0.0] * 6), 6)
    for k in range(3):
        V.number(path, f"base_pose[{k}]", base_pose[k], -LIMITS["length"], LIMITS["length"], unit="m")
    for k in range(3, 6):
        V.angle(path, f"base_pose[{k}]", base_pose[k])
    if math.hypot(*gravity) > LIMITS["gravity"]:
        raise SpecError(path, "gravity", f"|g| = {math.hypot(*gravity):.4g} m/s^2 is beyond physical sense "
                                         f"(> {LIMITS['gravity']:g})")
    for key, val in data["sources"].items():
        if key not in _SOURCE_KEYS:
            raise SpecError(path, f"sources.{key}", f"unknown field (allowed: {', '.join(sorted(_SOURCE_KEYS))})")
        if not isinstance(val, str) or not val.strip():
            raise SpecError(path, f"sources.{key}", "must be a non-empty string")
    for key in _SOURCE_KEYS:
        if key not in data["sources"]:
            raise SpecError(path, f"sources.{key}", "missing (every published number needs a source)")
    if not data["link"]:
        raise SpecError(path, "link", "at least one [[link]] is required")
    if len(data["link"]) > MAX_JOINTS:
        raise SpecError(path, "link", f"{len(data['link'])} links: at most {MAX_JOINTS} joints are supported "
                                      "(derivation and compiled code grow fast with n)")
    links = []
    for i, tab in enumerate(data["link"], start=1):
        where = f"link[{i}]."
        if not isinstance(tab, dict):
            raise SpecError(path, f"link[{i}]", "must be a table")
        _check_fields(path, where, tab, _LINK_REQUIRED, _LINK_OPTIONAL)
        if tab["joint"] not in JOINT_TYPES:
            raise SpecError(path, where + "joint",
                            f"unsupported joint type {tab['joint']!r} (supported: {', '.join(JOINT_TYPES)})")
        com = _vector(path, where + "com", tab["com"], 3)
        inertia = _vector(path, where + "inertia", tab["inertia"], 6)
        vals = {k: float(tab[k]) for k, t in _LINK_REQUIRED.items() if t is float}
        _check_link_ranges(path, where, tab, vals, com)
        _check_inertia(path, where + "inertia", inertia, vals["mass"])
        links.append(Link(name=tab["name"], joint=tab["joint"], com=com, inertia=inertia,
                          source=tab.get("source", ""), **vals))
    return RobotSpec(name=data["name"], convention=data["convention"], gravity=gravity,
                     links=tuple(links), sources=dict(data["sources"]),
                     description=data.get("description", ""), path=str(path), sha256=sha, base_pose=base_pose)


def _check_link_ranges(path, where, tab, vals, com):
    """Ranges, in SI units: what no real arm has is refused (DH angles beyond +-2 pi, joint limits beyond
    +-(2 pi + JOINT_LIMIT_TOL): +-6.2832 is +-2 pi rounded and accepted; far beyond is degrees by mistake)."""
    if not isinstance(tab["name"], str) or not tab["name"].strip():
        raise SpecError(path, where + "name", "must be a non-empty string")
    for key in ("alpha", "theta"):
        V.angle(path, where + key, vals[key])
    for key in ("q_min", "q_max"):
        _joint_limit(path, where + key, vals[key])
    for key in ("a", "d"):
        V.number(path, where + key, vals[key], -LIMITS["length"], LIMITS["length"], unit="m")
    if vals["mass"] <= 0:
        raise SpecError(path, where + "mass", f"must be positive, got {vals['mass']!r} kg")
    V.number(path, where + "mass", vals["mass"], hi=LIMITS["mass"], unit="kg (beyond physical sense)")
    if not vals["q_min"] < vals["q_max"]:
        raise SpecError(path, where + "q_max", f"must exceed q_min ({vals['q_min']} rad)")
    for key in ("qd_max", "tau_max"):
        if vals[key] <= 0:
            raise SpecError(path, where + key, f"must be positive, got {vals[key]!r}")
        V.number(path, where + key, vals[key], hi=LIMITS[key], unit="(beyond physical sense)")
    for key in ("Fv", "Fc"):
        if vals[key] < 0:
            raise SpecError(path, where + key, f"friction must be >= 0, got {vals[key]!r}")
    V.number(path, where + "Fv", vals["Fv"], hi=LIMITS["Fv"], unit="N m s/rad")
    if vals["Fc"] >= vals["tau_max"]:
        raise SpecError(path, where + "Fc", f"Coulomb friction {vals['Fc']:g} N m >= tau_max {vals['tau_max']:g}: "
                                            "the joint could never move")
    for k, c in enumerate(com):
        V.number(path, f"{where}com[{k}]", c, -LIMITS["length"], LIMITS["length"], unit="m")


def source_tree() -> bool:
    """True when armguard runs from its source tree (a clone, or an editable install) and generated/ is writable
    there; False in a normal (non-editable) install, where generated/ lies in site-packages."""
    root = GENERATED_DIR.parent
    return (root / "pyproject.toml").is_file() and GENERATED_DIR.is_dir() and os.access(GENERATED_DIR, os.W_OK)


def user_generated_dir(name: str) -> Path:
    """generated/<name>/ in the user cache ($ARMGUARD_CACHE, else ~/.cache/armguard): where `armguard derive`
    writes a shipped robot when the package is installed (never into site-packages)."""
    return cache_dir() / "generated" / name


def generated_dir_for(spec: RobotSpec, for_write: bool = False) -> Path:
    """Where a spec's generated code lives: generated/<name>/ for a shipped spec (robots/<name>.toml);
    `<spec folder>/<spec stem>.generated/` for any other spec, so a user spec never writes into (or is
    mistaken for) the shipped generated/ -- not even one that reuses a shipped robot's name.

    A shipped spec outside the source tree (a non-editable install, `source_tree()` False): derive writes
    (`for_write`) into the user cache (`user_generated_dir`); loading reads the installed generated/<name>/
    when it holds the files, else the user cache."""
    sp = Path(spec.path).resolve()
    shipped = ROBOTS_DIR / f"{spec.name}.toml"
    if spec.name in SHIPPED and shipped.exists() and sp == shipped.resolve():
        pkg = GENERATED_DIR / spec.name
        if source_tree():
            return pkg
        if not for_write and (pkg / "model.c").is_file() and (pkg / "manifest.json").is_file():
            return pkg
        return user_generated_dir(spec.name)
    return sp.parent / f"{sp.stem}.generated"


def _joint_limit(path, field, x):
    """A joint limit (rad) within +-2 pi (rounding up to JOINT_LIMIT_TOL allowed); the "degrees by mistake?" hint
    only for values far beyond (over two turns), which are degrees, not a rounded 2 pi."""
    if abs(x) > V.TWO_PI + JOINT_LIMIT_TOL:
        far = 2 * V.TWO_PI < abs(x) <= 720
        hint = f" (degrees by mistake? {x:g} deg = {math.radians(x):.6g} rad)" if far else ""
        raise SpecError(path, field, f"must be within +-2 pi rad (+-6.2832 accepted), got {x!r}{hint}")


def _check_inertia(path, field, inertia, mass=None):
    """PD, triangle inequality, and with `mass` (kg) the floor INERTIA_FLOOR * mass (module docstring)."""
    big = max(abs(x) for x in inertia)
    if big > LIMITS["inertia"]:
        raise SpecError(path, field, f"entry {big:.4g} kg m^2 is beyond physical sense (> {LIMITS['inertia']:g})")
    xx, yy, zz, xy, xz, yz = inertia
    mat = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    eig = np.linalg.eigvalsh(mat)
    if eig.min() <= 0:
        raise SpecError(path, field, f"not positive definite (eigenvalues {eig.round(9).tolist()} kg m^2)")
    a, b, c = sorted(eig)
    if c > LIMITS["inertia"]:
        raise SpecError(path, field, f"principal moment {c:.4g} kg m^2 is beyond physical sense "
                                     f"(> {LIMITS['inertia']:g})")
    if a + b < c * (1.0 - TRIANGLE_TOL):
        raise SpecError(path, field, f"principal moments {[a, b, c]} kg m^2 break the triangle inequality "
                                     f"a + b >= c (relative tolerance {TRIANGLE_TOL:g}; no physical body has them)")
    floor = INERTIA_FLOOR * mass if mass is not None else 0.0
    if a < floor:
        raise SpecError(path, field, f"smallest principal moment {a:.4g} kg m^2 is below the floor {floor:.4g} "
                                     f"= {INERTIA_FLOOR:g} m^2 x mass {mass:g} kg (radius of gyration < 1 mm: "
                                     "a placeholder, not a physical link)")
