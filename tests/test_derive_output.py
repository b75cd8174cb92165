"""`armguard derive` output is deterministic (no timings in the manifest: a clean re-derive shows no git diff)
and never lands in site-packages: outside the source tree a shipped robot is derived into the user cache."""

from pathlib import Path

import pytest

pytest.importorskip("sympy")
pytest.importorskip("casadi")

from armguard.derive import spec as S  # noqa: E402
from armguard.derive.pipeline import derive_robot  # noqa: E402

SHIPPED_GEN = Path(S.GENERATED_DIR)


def test_derive_is_byte_identical_and_goes_to_the_user_cache_when_installed(tmp_path, monkeypatch):
    # 1. source tree: an explicit --out, twice -> the same bytes, and the same bytes as the checked-in files
    stages = {}
    a = derive_robot("planar2", out_dir=tmp_path / "a", timings=stages)
    assert "timings_s" not in a and stages["total"] > 0           # the times are handed back, not written
    b = derive_robot("planar2", out_dir=tmp_path / "b")
    for f in ("manifest.json", "model.c"):
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f
        assert (tmp_path / "a" / f).read_bytes() == (SHIPPED_GEN / "planar2" / f).read_bytes(), \
            f"generated/planar2/{f} differs from a fresh derive: run `make derive`"
    assert a == b

    # 2. an installed package: generated/ without a pyproject.toml beside it (site-packages layout)
    site = tmp_path / "site" / "armguard" / "generated"
    site.mkdir(parents=True)
    monkeypatch.setattr(S, "GENERATED_DIR", site)
    monkeypatch.setenv("ARMGUARD_CACHE", str(tmp_path / "cache"))
    assert not S.source_tree()
    spec = S.load_spec("planar2")
    user = tmp_path / "cache" / "generated" / "planar2"
    assert S.generated_dir_for(spec, for_write=True) == user
    assert S.generated_dir_for(spec) == user                      # nothing installed: read the user cache
    derive_robot("planar2")                                       # the default target, as `armguard derive`
    assert (user / "manifest.json").read_bytes() == (tmp_path / "a" / "manifest.json").read_bytes()
    assert list(site.iterdir()) == []                             # nothing written into "site-packages"
    (site / "planar2").mkdir()
    for f in ("manifest.json", "model.c"):
        (site / "planar2" / f).write_bytes((tmp_path / "a" / f).read_bytes())
    assert S.generated_dir_for(spec) == site / "planar2"          # installed files are read when present
    assert S.generated_dir_for(spec, for_write=True) == user      # ... but never written


def test_source_tree_is_recognised():
    assert S.source_tree() == (SHIPPED_GEN.parent / "pyproject.toml").is_file()


def _available_dispatched_simd() -> list[str]:
    """NumPy's dispatched SIMD targets this CPU has (NPY_DISABLE_CPU_FEATURES accepts these names)."""
    import numpy as np

    mu = getattr(np, "_core", None) or np.core
    mu = mu._multiarray_umath
    feats = getattr(mu, "__cpu_features__", {})
    return [f for f in getattr(mu, "__cpu_dispatch__", []) if feats.get(f)]


def test_derive_is_byte_identical_with_other_simd_loops_and_blas_kernel(tmp_path):
    """arm3 derived in a process with NumPy's dispatched SIMD loops switched off (baseline loops: np.tanh differs in
    the last bit on an AVX2 host) and OpenBLAS's Prescott kernel (other QR/least-squares bits) gives the same
    bytes as generated/arm3."""
    import os
    import subprocess
    import sys

    env = dict(os.environ, OPENBLAS_CORETYPE="Prescott", OPENBLAS_NUM_THREADS="1")
    simd = _available_dispatched_simd()
    if simd:
        env["NPY_DISABLE_CPU_FEATURES"] = " ".join(simd)
    code = ("import sys; from armguard.derive.pipeline import derive_robot; "
            "derive_robot('arm3', out_dir=sys.argv[1])")
    r = subprocess.run([sys.executable, "-c", code, str(tmp_path / "o")], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for f in ("manifest.json", "model.c"):
        assert (tmp_path / "o" / f).read_bytes() == (SHIPPED_GEN / "arm3" / f).read_bytes(), f


# names OpenBLAS reports for a requested OPENBLAS_CORETYPE (0.3.31 of the numpy wheel runs Prescott as "Katmai")
CORE_NAMES = {"haswell": {"haswell"}, "sandybridge": {"sandybridge"}, "prescott": {"prescott", "katmai"}}


def test_openblas_runs_the_kernel_and_threads_asked_for():
    """`make test-kernels` sets OPENBLAS_CORETYPE and OPENBLAS_NUM_THREADS: the loaded OpenBLAS honours both (else
    those runs would test nothing). Without the variables: checks the library answers at all."""
    import ctypes
    import glob
    import os

    import numpy as np

    libs = glob.glob(os.path.join(os.path.dirname(np.__file__) + ".libs", "*openblas*.so*"))
    lib = ctypes.CDLL(libs[0]) if libs else None
    get_core = getattr(lib, "scipy_openblas_get_corename64_", None)
    get_threads = getattr(lib, "scipy_openblas_get_num_threads64_", None)
    if get_core is None or get_threads is None:
        pytest.skip("numpy is not linked to the scipy-openblas64 of the wheel")
    get_core.restype, get_threads.restype = ctypes.c_char_p, ctypes.c_int
    # the environment the process started with, which OpenBLAS read when it loaded (a dask cluster started by
    # another test in this worker sets OPENBLAS_NUM_THREADS in os.environ later, for the processes it spawns)
    try:
        start = dict(kv.split("=", 1) for kv in Path("/proc/self/environ").read_text().split("\0") if "=" in kv)
    except OSError:
        start = dict(os.environ)
    core = get_core().decode().lower()
    want = start.get("OPENBLAS_CORETYPE", "").lower()
    assert core and (not want or core in CORE_NAMES.get(want, {want})), (want, core)
    if start.get("OPENBLAS_NUM_THREADS"):
        assert get_threads() == int(start["OPENBLAS_NUM_THREADS"])
