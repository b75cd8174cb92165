"""The compiled model: generated C loaded with ctypes and called with preallocated buffers.

Pinocchio-style separation of model and data: a `Model` holds the robot's compiled functions and
parameter bookkeeping; every method is a pure function of its arguments, e.g. tau = Y(q, qd, qdd) @ a_b.
Every method is checked (argument count, shapes, finite values; see `cfunction`), takes `out=` to write
into the caller's array, and takes N states at once ((N, n) arrays: one C loop, `CFunction.batch`).
`model.functions[name].fast(...)` is the unchecked zero-copy path. Imports numpy and the standard library.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np

from armguard.derive.spec import RobotSpec, generated_dir_for, load_spec, resolve
from armguard.runtime.model.cfunction import CFunction
from armguard.runtime.model.compile import load_library
from armguard.validate import load_manifest

GENERATED_DIR = Path(__file__).resolve().parents[2] / "generated"


class Functions(dict):
    """name -> CFunction. A function the main library lacks (`compile.LAZY`, e.g. the Coriolis matrix C) is
    compiled into its own library on first access (`load()` returns that library); iterating resolves all."""

    def __init__(self, lib, sigs, load):
        super().__init__()
        self._lazy, self._load, self._lazy_lib = {}, load, None
        for k, s in enumerate(sigs):
            if hasattr(lib, s["name"]):
                super().__setitem__(s["name"], CFunction(lib, s, k))
            else:
                self._lazy[s["name"]] = s
                super().__setitem__(s["name"], None)

    def __getitem__(self, name):
        f = super().__getitem__(name)
        if f is None:
            if self._lazy_lib is None:
                self._lazy_lib = self._load()
            f = CFunction(self._lazy_lib, self._lazy[name], list(self._lazy).index(name))
            super().__setitem__(name, f)
        return f

    def get(self, name, default=None):
        return self[name] if name in self else default

    def values(self):
        return [self[k] for k in self]

    def items(self):
        return [(k, self[k]) for k in self]

    @property
    def pending(self) -> list[str]:
        """Names not compiled yet (compiled on first access)."""
        return [k for k in self if dict.__getitem__(self, k) is None]


class StaleModelError(RuntimeError):
    """Generated code is missing or does not match the robot's spec."""

    exit_code = 2


class Model:
    """A robot's compiled dynamics on base parameters a_b (p_b,). SI units: rad, rad/s, rad/s^2, N m.

    The robot's description, immutable: its attributes cannot be rebound and its arrays are read-only.
    `load_model` returns one Model per compiled library, shared in the process; state (an estimate, gains,
    a filter) lives with the controller or monitor that owns it, in its own workspace
    (`functions[name].workspace()`).

    Attributes: n, name, spec, manifest, param_names (p,), base_param_names (p_b,), nominal_params (p,) and
    nominal_base_params (p_b,) (the spec's values: the nominal model, never the simulated plant's),
    friction_mask (p_b,) bool (True on Fv/Fc entries), functions (dict).
    """

    def __init__(self, spec: RobotSpec, manifest: dict, lib_path: Path, lib=None, load_lazy=None):
        self.spec, self.manifest, self.lib_path = spec, manifest, lib_path
        self.name, self.n = spec.name, spec.n
        self.param_names = list(manifest["param_names"])
        self.base_param_names = list(manifest["base_param_names"])
        self._base_idx = np.array(manifest["base_index"], dtype=int)
        self._dep_idx = np.array(manifest["dependent_index"], dtype=int)
        self.K_d = np.array(manifest["K_d"], float).reshape(len(self._base_idx), len(self._dep_idx))
        self._lib = lib if lib is not None else ctypes.CDLL(str(lib_path))
        self.functions = Functions(self._lib, manifest["functions"], load_lazy or self._no_lazy)
        self.nominal_params = spec.params()
        self.nominal_base_params = self.base_params(self.nominal_params)
        self.friction_mask = np.array([nm[:2] in ("Fv", "Fc") for nm in self.base_param_names])
        f = self.functions
        self._Y, self._Ysl, self._id = f["regressor"], f["regressor_sl"], f["inverse_dynamics"]
        self._H, self._G = f["H"], f["G"]
        self.time_ns = self._lib.armguard_time_ns
        self.time_ns.restype = ctypes.c_double
        self.time_ns.argtypes = [ctypes.c_void_p] * 5 + [ctypes.c_long]
        for a in (self._base_idx, self._dep_idx, self.K_d, self.nominal_params, self.nominal_base_params,
                  self.friction_mask):
            a.flags.writeable = False
        self._frozen = True

    def __setattr__(self, name, value):
        if getattr(self, "_frozen", False):
            raise AttributeError(f"Model {self.name} is immutable (its description); '{name}' cannot be set. "
                                 "State belongs to the controller or monitor (a workspace of its own)")
        object.__setattr__(self, name, value)

    @property
    def lib(self) -> ctypes.CDLL:
        """The loaded library (its hand-written kernels are looked up by name, e.g. `lib.armguard_tick`)."""
        return self._lib

    def kernel(self, name: str, restype=None, argtypes=()):
        """The library's C function `name` typed for ctypes, or None when the library lacks it."""
        fn = getattr(self._lib, name, None)
        if fn is not None:
            fn.restype, fn.argtypes = restype, list(argtypes)
        return fn

    def _no_lazy(self):
        raise RuntimeError(f"{self.name}: the library {self.lib_path.name} lacks a function and no lazy "
                           "library was given")

    @property
    def p(self) -> int:
        return len(self.param_names)

    @property
    def p_b(self) -> int:
        return len(self.base_param_names)

    def base_params(self, full) -> np.ndarray:
        """Full parameters (p,) -> base parameters a_b = a_1 + K_d a_2 (p_b,)."""
        full = np.asarray(full, float)
        if full.shape != (self.p,):
            raise ValueError(f"{self.name}: expected a full parameter vector of shape ({self.p},), got {full.shape}")
        return full[self._base_idx] + self.K_d @ full[self._dep_idx]

    def _a(self, a_b):
        return self.nominal_base_params if a_b is None else a_b

    @staticmethod
    def _call(f, xs, out):
        """Checked single call, or one C loop over N states when q is (N, n)."""
        x0 = xs[0]
        if (x0.ndim if type(x0) is np.ndarray else np.ndim(x0)) == 2:
            return f.batch(*xs, out=out)
        return f(*xs, out=out)

    def regressor(self, q, qd, qdd, out=None) -> np.ndarray:
        """eq. (2): Y (n, p_b) with tau = Y(q, qd, qdd) @ a_b. q rad, qd rad/s, qdd rad/s^2; (N, n) -> (N, n, p_b)."""
        return self._call(self._Y, (q, qd, qdd), out)

    def regressor_sl(self, q, qd, qr_d, qr_dd, out=None) -> np.ndarray:
        """eq. (3): Slotine-Li regressor (n, p_b): Y_SL a_b = H qr_dd + C(q, qd) qr_d + G + f(qr_d).

        q rad, qd, qr_d rad/s, qr_dd rad/s^2, each (n,), or (N, n) for N states -> (N, n, p_b)."""
        if out is None and type(q) is np.ndarray and q.ndim == 1:
            return self._Ysl(q, qd, qr_d, qr_dd)      # the checked call (its tests in C)
        return self._call(self._Ysl, (q, qd, qr_d, qr_dd), out)

    def inverse_dynamics(self, q, qd, qdd, a_b=None, friction=True, out=None) -> np.ndarray:
        """eq. (1)-(2): tau (n,) N m = H qdd + C qd + G (+ Fv qd + Fc sgn(qd) if friction); batch (N, n)."""
        a = self._a(a_b)
        if not friction:
            a = np.where(self.friction_mask, 0.0, a)
        return self._call(self._id, (q, qd, qdd, a), out)

    def H(self, q, a_b=None, out=None) -> np.ndarray:
        """Joint-space inertia matrix (n, n), kg m^2; batch (N, n, n)."""
        return self._call(self._H, (q, self._a(a_b)), out)

    def C(self, q, qd, a_b=None, out=None) -> np.ndarray:
        """Christoffel Coriolis/centrifugal matrix (n, n), N m s: H_dot - 2C is skew-symmetric; batch (N, n, n)."""
        return self._call(self.functions["C"], (q, qd, self._a(a_b)), out)

    def G(self, q, a_b=None, out=None) -> np.ndarray:
        """Gravity torque (n,), N m; batch (N, n)."""
        return self._call(self._G, (q, self._a(a_b)), out)

    def __repr__(self):
        return f"<armguard Model {self.name}: n={self.n}, p={self.p}, p_b={self.p_b}, lib={self.lib_path.name}>"


_CACHE: dict = {}   # (library, spec hash) -> Model
_FILES: dict = {}   # (model.c path, mtime, size, spec hash, input hash) -> Model: no re-hashing on reuse


def model_files(spec: RobotSpec, generated_dir: Path | None = None) -> tuple[Path, Path]:
    d = Path(generated_dir) if generated_dir else generated_dir_for(spec)
    return d / "model.c", d / "manifest.json"


def load_model(robot="arm3", generated_dir: Path | str | None = None) -> Model:
    """A shipped robot name, a spec TOML path or a URDF path -> its compiled Model (compiled on first use, cached).

    A URDF is imported and derived into the user cache on first use (derive/urdf/to_spec.py, needs the derive
    and urdf extras).

    Raises SpecError for a bad spec and StaleModelError when generated code is missing or stale.
    """
    if generated_dir is None and str(robot).lower().endswith(".urdf"):
        from armguard.runtime.model.urdf_model import ensure_derived  # imported and derived into the user cache

        robot = ensure_derived(robot)
    spec = load_spec(robot)
    c_file, m_file = model_files(spec, generated_dir)
    hint = f"run `make derive` (or `armguard derive {resolve(robot)}`)"
    if not c_file.exists() or not m_file.exists():
        raise StaleModelError(f"robot '{spec.name}': no generated code in {c_file.parent}; {hint}")
    manifest = load_manifest(m_file, spec)
    if manifest["hashes"]["spec_sha256"] != spec.sha256:
        raise StaleModelError(f"robot '{spec.name}': generated code in {c_file.parent} is stale "
                              f"(its spec {spec.path} changed since it was generated); {hint}")
    with open(c_file) as fh:
        head = fh.read(600)
    if manifest["hashes"]["input"] not in head:
        raise StaleModelError(f"robot '{spec.name}': {c_file} and {m_file.name} come from different "
                              f"derivations; {hint}")
    # one Model per compiled library: its call slots live in the library, which a process loads once
    st = c_file.stat()
    fast_key = (str(c_file.resolve()), st.st_mtime_ns, st.st_size, spec.sha256, manifest["hashes"]["input"])
    hit = _FILES.get(fast_key)
    if hit is not None:
        return hit
    dll, lib = load_library(c_file, spec.name)
    key = (str(lib), spec.sha256)
    if key not in _CACHE:
        _CACHE[key] = Model(spec, manifest, lib, dll, load_lazy=lambda: load_library(c_file, spec.name, "lazy")[0])
    _FILES[fast_key] = _CACHE[key]
    return _CACHE[key]
