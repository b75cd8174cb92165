"""The compiled model: generated C loaded with ctypes and called with preallocated buffers.

Pinocchio-style separation of model and data: a `Model` holds the robot's compiled functions and
parameter bookkeeping; every method is a pure function of its arguments, e.g. tau = Y(q, qd, qdd) @ a_b.
Imports numpy and the standard library only.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np

from armguard.derive.spec import RobotSpec, generated_dir_for, load_spec, resolve
from armguard.runtime.model.compile import compile_library
from armguard.validate import load_manifest

GENERATED_DIR = Path(__file__).resolve().parents[2] / "generated"


class StaleModelError(RuntimeError):
    """Generated code is missing or does not match the robot's spec."""

    exit_code = 2


class CFunction:
    """One generated CasADi function bound to preallocated input/output buffers.

    Call with numpy-compatible inputs in the manifest's argument order; returns new arrays shaped as the
    outputs ((rows,) for column vectors). `raw()` calls C on whatever is in the buffers.
    """

    def __init__(self, lib: ctypes.CDLL, sig: dict, slot: int):
        self.name = sig["name"]
        self.sig = sig
        fn = getattr(lib, self.name)
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_int]
        self._fn = fn
        work = getattr(lib, self.name + "_work")
        sz = [ctypes.c_longlong() for _ in range(4)]
        work.argtypes = [ctypes.POINTER(ctypes.c_longlong)] * 4
        work(*[ctypes.byref(s) for s in sz])
        sz_arg, sz_res, sz_iw, sz_w = (s.value for s in sz)
        self.in_shapes = [tuple(a["shape"]) for a in sig["inputs"]]
        self.out_shapes = [tuple(a["shape"]) for a in sig["outputs"]]
        self.inputs = [np.zeros(r * c) for r, c in self.in_shapes]
        self.outputs = [np.zeros(r * c) for r, c in self.out_shapes]
        self._arg = (ctypes.c_void_p * max(sz_arg, 1))(*[b.ctypes.data for b in self.inputs])
        self._res = (ctypes.c_void_p * max(sz_res, 1))(*[b.ctypes.data for b in self.outputs])
        self._iw = np.zeros(max(sz_iw, 1), dtype=np.int64)
        self._w = np.zeros(max(sz_w, 1))
        self._args = (ctypes.addressof(self._arg), ctypes.addressof(self._res),
                      self._iw.ctypes.data, self._w.ctypes.data, 0)
        self._views = [self._view(b, s) for b, s in zip(self.outputs, self.out_shapes)]
        self.fn_address = ctypes.cast(fn, ctypes.c_void_p).value
        bind = lib.armguard_bind
        bind.argtypes = [ctypes.c_int] + [ctypes.c_void_p] * 5
        if bind(slot, self.fn_address, *self._args[:4]) != 0:
            raise RuntimeError(f"no free call slot for {self.name}")
        call = getattr(lib, f"armguard_call{slot}")
        call.argtypes, call.restype = [], ctypes.c_int
        self.raw = call

    @staticmethod
    def _view(buf, shape):
        r, c = shape
        return buf if c == 1 else buf.reshape(c, r).T   # column-major (r, c)

    def __call__(self, *xs):
        for buf, x in zip(self.inputs, xs):
            buf[:] = x
        self.raw()
        if len(self._views) == 1:
            return self._views[0].copy()
        return tuple(v.copy() for v in self._views)


class Model:
    """A robot's compiled dynamics on base parameters a_b (p_b,). SI units: rad, rad/s, rad/s^2, N m.

    Attributes: n, name, spec, manifest, param_names (p,), base_param_names (p_b,), true_params (p,),
    true_base_params (p_b,), friction_mask (p_b,) bool (True on Fv/Fc entries), functions (dict).
    """

    def __init__(self, spec: RobotSpec, manifest: dict, lib_path: Path):
        self.spec, self.manifest, self.lib_path = spec, manifest, lib_path
        self.name, self.n = spec.name, spec.n
        self.param_names = list(manifest["param_names"])
        self.base_param_names = list(manifest["base_param_names"])
        self._base_idx = np.array(manifest["base_index"], dtype=int)
        self._dep_idx = np.array(manifest["dependent_index"], dtype=int)
        self.K_d = np.array(manifest["K_d"], float).reshape(len(self._base_idx), len(self._dep_idx))
        self._lib = ctypes.CDLL(str(lib_path))
        self.functions = {s["name"]: CFunction(self._lib, s, k) for k, s in enumerate(manifest["functions"])}
        self.true_params = spec.true_params()
        self.true_base_params = self.base_params(self.true_params)
        self.friction_mask = np.array([nm[:2] in ("Fv", "Fc") for nm in self.base_param_names])
        f = self.functions
        self._Y, self._Ysl, self._id = f["regressor"], f["regressor_sl"], f["inverse_dynamics"]
        self._H, self._C, self._G = f["H"], f["C"], f["G"]
        self.time_ns = self._lib.armguard_time_ns
        self.time_ns.restype = ctypes.c_double
        self.time_ns.argtypes = [ctypes.c_void_p] * 5 + [ctypes.c_long]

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
        return self.true_base_params if a_b is None else a_b

    def regressor(self, q, qd, qdd) -> np.ndarray:
        """eq. (2): Y (n, p_b) with tau = Y(q, qd, qdd) @ a_b. q rad, qd rad/s, qdd rad/s^2."""
        return self._Y(q, qd, qdd)

    def regressor_sl(self, q, qd, qr_d, qr_dd) -> np.ndarray:
        """eq. (3): Slotine-Li regressor (n, p_b): Y_SL a_b = H qr_dd + C(q, qd) qr_d + G + f(qr_d)."""
        return self._Ysl(q, qd, qr_d, qr_dd)

    def inverse_dynamics(self, q, qd, qdd, a_b=None, friction=True) -> np.ndarray:
        """eq. (1)-(2): tau (n,) N m = H qdd + C qd + G (+ Fv qd + Fc sgn(qd) if friction)."""
        a = self._a(a_b)
        if not friction:
            a = np.where(self.friction_mask, 0.0, a)
        return self._id(q, qd, qdd, a)

    def H(self, q, a_b=None) -> np.ndarray:
        """Joint-space inertia matrix (n, n), kg m^2."""
        return self._H(q, self._a(a_b))

    def C(self, q, qd, a_b=None) -> np.ndarray:
        """Christoffel Coriolis/centrifugal matrix (n, n), N m s: H_dot - 2C is skew-symmetric."""
        return self._C(q, qd, self._a(a_b))

    def G(self, q, a_b=None) -> np.ndarray:
        """Gravity torque (n,), N m."""
        return self._G(q, self._a(a_b))

    def __repr__(self):
        return f"<armguard Model {self.name}: n={self.n}, p={self.p}, p_b={self.p_b}, lib={self.lib_path.name}>"


_CACHE: dict = {}


def model_files(spec: RobotSpec, generated_dir: Path | None = None) -> tuple[Path, Path]:
    d = Path(generated_dir) if generated_dir else generated_dir_for(spec)
    return d / "model.c", d / "manifest.json"


def load_model(robot="arm3", generated_dir: Path | str | None = None) -> Model:
    """A shipped robot name or a spec TOML path -> its compiled Model (compiled on first use, cached).

    Raises SpecError for a bad spec and StaleModelError when generated code is missing or stale.
    """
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
    lib = compile_library(c_file, spec.name)
    key = (str(lib), spec.sha256)
    if key not in _CACHE:
        _CACHE[key] = Model(spec, manifest, lib)
    return _CACHE[key]
