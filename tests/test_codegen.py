"""The compiled C equals the SymPy expressions; generated/ is fresh; the loader's cache and errors.

The oracle is SymPy's own NumPy printer (lambdify) on the derivation program; the C comes from the
independent CasADi conversion, CSE and code generator, compiled by the system compiler.
"""

import json
import os
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from armguard.derive.emit import input_hash
from armguard.derive.spec import load_spec
from armguard.runtime import CompileError, CompilerNotFound, StaleModelError, load_model
from armguard.runtime.model.compile import compile_library
from support import ROOT, derivation, rel_close, states, sympy_functions

RTOL = 1e-10


def _oracle(robot):
    d, bp = derivation(robot)
    f = sympy_functions(robot)
    cols = list(bp.base_idx)

    def mats(x):
        return np.array(x, float)

    def Y(q, qd, qdd):
        return mats(f["Y"](q, qd, qdd))[:, cols]

    def Ysl(q, qd, v, w):
        return mats(f["Y_SL"](q, qd, v, w))[:, cols]

    def H(q, a):
        return np.array([mats(c)[:, cols] @ a for c in f["H"](q)]).T

    def C(q, qd, a):
        return np.array([mats(c)[:, cols] @ a for c in f["C"](q, qd)]).T

    def G(q, a):
        return mats(f["G"](q))[:, cols] @ a

    return Y, Ysl, H, C, G


@pytest.mark.slow
def test_compiled_equals_sympy(robot):
    m = load_model(robot)
    Y, Ysl, H, C, G = _oracle(robot)
    rng = np.random.default_rng(11)
    fn = m.functions
    for q, qd, qdd, v, w in states(m.spec, seed=11):
        a = m.nominal_base_params * rng.uniform(0.5, 1.5, m.p_b)
        rel_close(fn["regressor"](q, qd, qdd), Y(q, qd, qdd), RTOL)
        rel_close(fn["regressor_sl"](q, qd, v, w), Ysl(q, qd, v, w), RTOL)
        rel_close(fn["H"](q, a), H(q, a), RTOL)
        rel_close(fn["C"](q, qd, a), C(q, qd, a), RTOL)
        rel_close(fn["G"](q, a), G(q, a), RTOL)
        rel_close(fn["inverse_dynamics"](q, qd, qdd, a), Y(q, qd, qdd) @ a, RTOL)
        # fused controller step (eq. 3, 4, 15) against its definition from the SymPy pieces
        q_des, qd_des, qdd_des = q + 0.01 * v, qd - 0.02 * w, w
        lam, kd = rng.uniform(1, 20, m.n), rng.uniform(1, 50, m.n)
        gi, dt = rng.uniform(0.1, 2, m.p_b), 1e-3
        qr_d = qd_des - lam * (q - q_des)
        qr_dd = qdd_des - lam * (qd - qd_des)
        s = qd - qr_d
        Ys = Ysl(q, qd, qr_d, qr_dd)
        a_min = np.where(np.arange(m.p_b) % 2 == 0, -np.inf, a)          # half the entries bounded at a
        tau_max = np.abs(Ys @ a - kd * s) * rng.uniform(0.5, 1.5, m.n)
        tau_a, tau_d, s_c, a_next, eps, tau_cmd = fn["adaptive_step"](
            q, qd, q_des, qd_des, qdd_des, a, lam, kd, gi, dt, 1.0, a_min, tau_max)
        rel_close(tau_a, Ys @ a - kd * s, RTOL)
        rel_close(tau_d, Y(q_des, qd_des, qdd_des) @ a, RTOL)
        rel_close(s_c, s, RTOL)
        rel_close(eps, tau_a - tau_d, RTOL)
        rel_close(tau_cmd, np.clip(Ys @ a - kd * s, -tau_max, tau_max), RTOL)
        rel_close(a_next - a, np.maximum(a - dt * gi * (Ys.T @ s), a_min) - a, 1e-8)
        kp = rng.uniform(10, 100, m.n)
        tau_a, tau_d = fn["pdff_step"](q, qd, q_des, qd_des, qdd_des, a, kp, kd)
        rel_close(tau_a, Y(q_des, qd_des, qdd_des - kp * (q - q_des) - kd * (qd - qd_des)) @ a, RTOL)
        rel_close(tau_d, Y(q_des, qd_des, qdd_des) @ a, RTOL)
        p, beta = fn["momentum"](q, qd, a)
        Cm = C(q, qd, a)
        rel_close(p, H(q, a) @ qd, RTOL)
        rel_close(beta, Y(q, qd, np.zeros(m.n)) @ a - (Cm + Cm.T) @ qd, RTOL)


def test_generated_is_fresh(robot):
    """Fails when a spec or the derivation source changed without `make derive`."""
    spec = load_spec(robot)
    gen = ROOT / "generated" / robot
    manifest = json.loads((gen / "manifest.json").read_text())
    want = input_hash(spec)
    assert manifest["hashes"]["input"] == want, f"generated/{robot} is stale: run `make derive`"
    assert want in (gen / "model.c").read_text()[:800]
    assert manifest["param_names"] == spec.param_names()


@pytest.mark.parametrize("robot_name", ["planar2", "arm3", pytest.param("panda", marks=pytest.mark.slow)])
def test_derive_is_reproducible(robot_name, tmp_path):
    """A fresh derive equals the checked-in files byte for byte, on any host and BLAS kernel (`make test` runs this
    under several OpenBLAS kernels). Exact comparison is the guarantee under test, not luck: W is correctly
    rounded, the rank decision has a 1e3 gap, K_d sits on a 1e-10 grid >= 1e4 times its round-off away from a
    rounding boundary (test_base_params), and the noisy fit residual is not written."""
    from armguard.derive.pipeline import derive_robot

    derive_robot(robot_name, out_dir=tmp_path)
    gen = ROOT / "generated" / robot_name
    assert (tmp_path / "model.c").read_text() == (gen / "model.c").read_text()
    new, old = (json.loads(p.read_text()) for p in (tmp_path / "manifest.json", gen / "manifest.json"))
    for key in ("base_param_names", "base_index", "K_d", "hashes", "functions"):
        assert new[key] == old[key], key
    assert new == old
    assert (tmp_path / "manifest.json").read_bytes() == (gen / "manifest.json").read_bytes()


def test_manifest_contents(robot):
    mf = json.loads((ROOT / "generated" / robot / "manifest.json").read_text())
    n, pb = mf["n"], len(mf["base_param_names"])
    assert len(mf["param_names"]) == 12 * n
    assert np.array(mf["K_d"]).shape in ((pb, len(mf["dependent_index"])), (pb,)) or not mf["dependent_index"]
    sigs = {f["name"]: f for f in mf["functions"]}
    for name in ("regressor", "regressor_sl", "H", "C", "G", "inverse_dynamics",
                 "adaptive_step", "pdff_step", "momentum"):
        assert name in sigs
    assert sigs["regressor_sl"]["outputs"] == [{"name": "Y", "shape": [n, pb]}]
    assert [a["name"] for a in sigs["regressor_sl"]["inputs"]] == ["q", "qd", "qr_d", "qr_dd"]


# --- the loader ----------------------------------------------------------------------------------

def _copy_generated(tmp_path, robot="planar2"):
    dst = tmp_path / "gen"
    shutil.copytree(ROOT / "generated" / robot, dst)
    return dst


def test_cache_is_reused(tmp_path, monkeypatch):
    monkeypatch.setenv("ARMGUARD_CACHE", str(tmp_path / "cache"))
    src = ROOT / "generated" / "planar2" / "model.c"
    lib = compile_library(src, "planar2")
    stat = lib.stat()
    import armguard.runtime.model.compile as comp

    def no_compiler(*a, **k):
        raise AssertionError("recompiled although the cache holds the library")

    monkeypatch.setattr(comp.subprocess, "run", no_compiler)
    assert compile_library(src, "planar2") == lib
    assert lib.stat().st_mtime_ns == stat.st_mtime_ns


@pytest.mark.slow
def test_two_processes_cold_cache(tmp_path):
    env = dict(os.environ, ARMGUARD_CACHE=str(tmp_path / "cold"))
    code = textwrap.dedent("""
        import numpy as np
        from armguard.runtime import load_model
        m = load_model("arm3")
        print(float(m.inverse_dynamics(np.zeros(3), np.zeros(3), np.zeros(3))[1]))
    """)
    procs = [subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=120) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode == 0, err
    assert outs[0][0] == outs[1][0]
    libs = list((tmp_path / "cold").glob("arm3-*.so"))
    assert len(libs) == 1 and not list((tmp_path / "cold").glob(".build-*"))


def test_runtime_imports_no_sympy_or_casadi():
    code = ("import sys; import armguard.runtime as r; r.load_model('arm3'); "
            "print(sorted(m for m in ('sympy', 'casadi', 'pybullet') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_error_no_compiler(tmp_path, monkeypatch):
    monkeypatch.setenv("ARMGUARD_CACHE", str(tmp_path / "c1"))
    monkeypatch.setenv("CC", "/nonexistent/cc")
    with pytest.raises(CompilerNotFound, match="not on PATH"):
        compile_library(ROOT / "generated" / "planar2" / "model.c", "planar2")
    monkeypatch.delenv("CC")
    monkeypatch.setenv("PATH", str(tmp_path))   # no cc, gcc or clang here
    with pytest.raises(CompilerNotFound, match="install one"):
        compile_library(ROOT / "generated" / "planar2" / "model.c", "planar2")


def test_error_compile_failure_shows_compiler_output(tmp_path, monkeypatch):
    monkeypatch.setenv("ARMGUARD_CACHE", str(tmp_path / "c2"))
    gen = _copy_generated(tmp_path)
    c = gen / "model.c"
    c.write_text(c.read_text() + "\nthis is not C;\n")
    with pytest.raises(CompileError) as err:
        load_model("planar2", generated_dir=gen)
    msg = str(err.value)
    assert "model.c" in msg and "error" in msg.lower()     # the compiler's own diagnostic
    assert not list((tmp_path / "c2").glob("*.so"))


def test_error_stale_and_missing(tmp_path):
    spec_text = (ROOT / "robots" / "planar2.toml").read_text()
    changed = tmp_path / "planar2.toml"
    changed.write_text(spec_text.replace("mass = 2.0 ", "mass = 2.5 "))
    gen = _copy_generated(tmp_path)
    with pytest.raises(StaleModelError, match=r"robot 'planar2'.*stale.*make derive"):
        load_model(changed, generated_dir=gen)
    with pytest.raises(StaleModelError, match=r"robot 'planar2'.*no generated code.*make derive"):
        load_model(changed, generated_dir=tmp_path / "nothing-here")


# --- NaN safety of the fused steps ------------------------------------------------------

def _adaptive_args(m, q):
    n, pb = m.n, m.p_b
    z = np.zeros(n)
    tau_max = np.full(n, 1e-3)                      # tiny limits: a finite torque is always clipped
    return [q, z, z, z, z, m.nominal_base_params, np.ones(n), np.ones(n), np.ones(pb), 1e-3, 1.0,
            np.where(m.friction_mask, 0.0, -np.inf), tau_max]


@pytest.mark.parametrize("robot_name", ["planar2", "arm3"])
def test_nan_input_gives_nan_torque_not_the_bound(robot_name):
    """One NaN encoder sample: the old fmin/fmax clip commanded -tau_max; now every output is NaN."""
    m = load_model(robot_name)
    f = m.functions["adaptive_step"]
    args = _adaptive_args(m, np.full(m.n, 0.3))
    tau_a, tau_d, s, a_next, eps, tau_cmd = (x.copy() for x in f.fast(*args))
    assert np.all(np.abs(tau_cmd) == 1e-3) and np.isfinite(a_next).all()     # finite input: clipped, bounded
    for where in range(m.n):
        q = np.full(m.n, 0.3)
        q[where] = np.nan
        args[0] = q
        outs = f.fast(*args)
        for name, o in zip(f.out_names, outs):
            assert np.isnan(o).all(), f"{name} not all NaN with NaN in q[{where}]: {o}"
    # NaN in the estimate, the desired state or a gain
    for i in (1, 3, 5, 6, 9):
        args = _adaptive_args(m, np.full(m.n, 0.3))
        x = np.array(args[i], float, copy=True)
        x.reshape(-1)[0] = np.nan
        args[i] = x
        assert all(np.isnan(o).all() for o in f.fast(*args)), f.in_names[i]
    # the projection keeps NaN instead of returning a_min; a +-inf bound still means "no bound"
    pd = m.functions["pdff_step"]
    q = np.full(m.n, 0.3)
    q[-1] = np.nan
    z = np.zeros(m.n)
    assert all(np.isnan(o).all() for o in pd.fast(q, z, z, z, z, m.nominal_base_params, z + 1, z + 1))
    assert "fmax(" not in (ROOT / "generated" / robot_name / "model.c").read_text()
