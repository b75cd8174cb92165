"""The compile cache is verified: corrupted, swapped or half-written libraries are rebuilt.

Every test uses its own cache folder and the smallest shipped robot (planar2) unless it needs two robots.
Libraries that fail the check are never dlopened in this process (a truncated one would SIGBUS).
"""

import os
import signal
import subprocess
import sys
import tempfile
import textwrap
import time

import numpy as np
import pytest

from armguard.runtime.model import compile as comp
from armguard.runtime.model.compile import (
    CompileError,
    CompilerNotFound,
    compile_library,
    load_library,
    sidecar,
    split_units,
    verify_library,
)
from support import ROOT

SRC = ROOT / "generated" / "planar2" / "model.c"
SRC3 = ROOT / "generated" / "arm3" / "model.c"


@pytest.fixture
def cache(tmp_path, monkeypatch):
    d = tmp_path / "cache"
    monkeypatch.setenv("ARMGUARD_CACHE", str(d))
    return d


def _key(lib, tag):
    return lib.name[len(tag) + 1:-3]


def _check_in_subprocess(env_cache):
    code = textwrap.dedent("""
        import numpy as np
        from armguard.runtime import load_model
        m = load_model("planar2")
        print(float(m.G(np.array([0.3, 0.2]))[0]))
    """)
    env = dict(os.environ, ARMGUARD_CACHE=str(env_cache))
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("damage", ["truncated",
                                    pytest.param("garbage", marks=pytest.mark.slow),
                                    pytest.param("empty", marks=pytest.mark.slow),
                                    pytest.param("no_sidecar", marks=pytest.mark.slow),
                                    pytest.param("bad_sidecar", marks=pytest.mark.slow)])
def test_damaged_library_is_rebuilt(cache, damage):
    lib = compile_library(SRC, "planar2")
    good = lib.read_bytes()
    assert verify_library(lib, _key(lib, "planar2"), "planar2")
    if damage == "truncated":
        lib.write_bytes(good[: len(good) // 3])
    elif damage == "garbage":
        lib.write_bytes(np.random.default_rng(0).bytes(len(good)))
    elif damage == "empty":
        lib.write_bytes(b"")
    elif damage == "no_sidecar":
        sidecar(lib).unlink()
    else:
        sidecar(lib).write_text("not a hash\n")
    assert not verify_library(lib, _key(lib, "planar2"), "planar2")
    again = compile_library(SRC, "planar2")
    assert again == lib and verify_library(lib, _key(lib, "planar2"), "planar2")
    assert lib.read_bytes() == good            # the build is reproducible (relative names in the build folder)
    r = _check_in_subprocess(cache)
    assert r.returncode == 0, r.stderr


@pytest.mark.slow
def test_swapped_library_is_rebuilt(cache):
    """Another robot's library under this name: the sidecar names the other tag; with a forged sidecar too,
    the build key inside the library gives it away after dlopen."""
    lib2 = compile_library(SRC, "planar2")
    lib3 = compile_library(SRC3, "arm3")
    key2 = _key(lib2, "planar2")
    lib2.write_bytes(lib3.read_bytes())
    sidecar(lib2).write_text(sidecar(lib3).read_text())
    assert not verify_library(lib2, key2, "planar2")
    # forged: the sidecar matches the swapped content and names this key and tag
    lib2.write_bytes(lib3.read_bytes())
    sidecar(lib2).write_text(f"{comp._sha256_file(lib2)} {key2} planar2\n")
    assert verify_library(lib2, key2, "planar2")
    dll, path = load_library(SRC, "planar2")
    assert path == lib2
    assert dll.armguard_bind is not None
    assert key2.encode() in lib2.read_bytes() and verify_library(lib2, key2, "planar2")
    assert lib2.read_bytes() != lib3.read_bytes()
    r = _check_in_subprocess(cache)
    assert r.returncode == 0, r.stderr


def test_cc_with_unclosed_quote(cache, monkeypatch):
    monkeypatch.setenv("CC", "gcc '-O2")
    with pytest.raises(CompilerNotFound, match="cannot be parsed") as err:
        compile_library(SRC, "planar2")
    assert err.value.exit_code == 3
    r = subprocess.run([sys.executable, "-m", "armguard.cli", "summary", "planar2"], capture_output=True, text=True,
                       env=dict(os.environ, CC="gcc '-O2", ARMGUARD_CACHE=str(cache / "x")), timeout=120)
    assert r.returncode == 3 and "Traceback" not in r.stderr and "CC" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_unwritable_cache_falls_back_then_errors(tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    monkeypatch.setenv("ARMGUARD_CACHE", str(blocker / "cache"))     # cannot be created (parent is a file)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    lib = compile_library(SRC, "planar2")
    assert lib.parent == tmp_path / "tmp" / f"armguard-cache-{os.getuid()}"
    monkeypatch.setattr(tempfile, "tempdir", str(blocker))
    with pytest.raises(CompileError, match="not writable.*ARMGUARD_CACHE") as err:
        compile_library(SRC, "planar2")
    assert err.value.exit_code == 3


def test_orphaned_build_folders_are_removed(cache):
    cache.mkdir(parents=True)
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    orphan = cache / f".build-planar2-{dead.pid}-abc"
    orphan.mkdir()
    (orphan / "unit0.c").write_text("half")
    live = cache / f".build-planar2-{os.getpid()}-def"
    live.mkdir()
    old = cache / ".build-planar2-1-old"
    old.mkdir()
    os.utime(old, (time.time() - 2 * comp.ORPHAN_AGE_S,) * 2)
    compile_library(SRC, "planar2", force=True)
    assert not orphan.exists() and not old.exists()
    assert live.exists()                   # a build of a running process is left alone


@pytest.mark.slow
def test_sigkill_during_compile_leaves_old_or_new(cache):
    """Kill a cold compile at several points: the cache holds either no verified library (the old state)
    or the complete new one; the next load works and leaves no build folder behind."""
    code = "from armguard.runtime.model.compile import compile_library as c; import sys; c(sys.argv[1], 'arm3')"
    env = dict(os.environ, ARMGUARD_CACHE=str(cache))
    states = set()
    for delay in (0.05, 0.4, 1.5, 4.0):
        for f in cache.glob("*"):
            if f.is_file():
                f.unlink()
        proc = subprocess.Popen([sys.executable, "-c", code, str(SRC3)], env=env, start_new_session=True)
        time.sleep(delay)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        libs = list(cache.glob("arm3-*.so"))
        assert len(libs) <= 1
        ok = bool(libs) and verify_library(libs[0], _key(libs[0], "arm3"), "arm3")
        states.add(ok)
        lib = compile_library(SRC3, "arm3")
        assert verify_library(lib, _key(lib, "arm3"), "arm3")
        assert not list(cache.glob(".build-*"))
    r = subprocess.run([sys.executable, "-c", "from armguard.runtime import load_model; load_model('arm3')"],
                       env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert False in states                  # at least one kill hit before the library was complete


def test_split_units_cover_every_function():
    text = SRC3.read_text()
    units = split_units(text)
    assert units is not None and len(units) == text.count("static int casadi_f")
    names = [nm for nm, _ in units]
    assert names == ["regressor", "regressor_sl", "H", "C", "G", "inverse_dynamics", "adaptive_step", "pdff_step",
                     "momentum"]
    for name in names:
        assert sum(f"CASADI_SYMBOL_EXPORT int {name}(" in u for _, u in units) == 1
    assert sum("model_casadi_version" in u for _, u in units) == 1
    assert split_units("int main(void) { return 0; }\n") is None


def test_lazy_functions_compile_into_their_own_library_on_first_use(cache):
    """compile.LAZY (the Coriolis matrix C) is not in the main library; the first access of
    model.functions["C"] compiles the "-lazy" library, whose C equals the same function built in one unit.
    A process with an empty cache: load_model builds the main library only."""
    import ctypes

    from armguard.runtime.model.compiled import Functions

    main = ctypes.CDLL(str(compile_library(SRC, "planar2")))
    lazy_path = compile_library(SRC, "planar2", part="lazy")
    assert lazy_path.name.endswith("-lazy.so") and verify_library(lazy_path, _key(lazy_path, "planar2"), "planar2")
    lazy = ctypes.CDLL(str(lazy_path))
    assert hasattr(main, "regressor") and not hasattr(main, "C")
    assert hasattr(lazy, "C") and not hasattr(lazy, "regressor") and hasattr(lazy, "armguard_bind")
    import json
    sigs = json.loads((SRC.parent / "manifest.json").read_text())["functions"]
    calls = []
    fs = Functions(main, sigs, lambda: calls.append(1) or lazy)
    assert fs.pending == ["C"] and not calls
    q, qd = np.array([0.3, -0.7]), np.array([1.1, -0.4])
    a = np.linspace(0.1, 1.0, dict((s["name"], s) for s in sigs)["C"]["inputs"][2]["shape"][0])
    got = fs["C"](q, qd, a)
    assert calls == [1] and fs.pending == []
    one = tempfile.mkdtemp(dir=cache)           # the same source as one -O2 unit (the reference build)
    ref_lib = os.path.join(one, "ref.so")
    shim = os.path.join(one, "shim.c")
    with open(shim, "w") as fh:
        from armguard.runtime.native import calls_source
        fh.write(calls_source())
    subprocess.run(comp.find_compiler() + ["-O2", "-fPIC", "-shared", "-o", ref_lib, str(SRC), shim, "-lm"], check=True)
    from armguard.runtime.model.cfunction import CFunction
    ref = CFunction(ctypes.CDLL(ref_lib), dict((s["name"], s) for s in sigs)["C"], 0)(q, qd, a)
    np.testing.assert_allclose(got, ref, rtol=1e-13, atol=1e-15)
    r = _check_in_subprocess(cache / "fresh")
    assert r.returncode == 0, r.stderr
    assert [p.name for p in (cache / "fresh").glob("*.so")] and not list((cache / "fresh").glob("*-lazy.so"))


def test_native_flags_are_in_the_key_and_can_be_turned_off(monkeypatch):
    """-march=native goes to the hot units only when the compiler takes it; ARMGUARD_NATIVE=0 drops it, and
    the cache key tells the two builds apart (a library built for one CPU is never loaded as the other)."""
    from armguard.runtime.model import compile as CO

    cc = CO.find_compiler()
    monkeypatch.delenv("ARMGUARD_NATIVE", raising=False)
    on = CO.hot_opts(cc)
    assert on[:len(CO.OPT_HOT)] == CO.OPT_HOT
    assert (CO.NATIVE[0] in on) == CO.accepts(tuple(cc), CO.NATIVE)
    k_on = CO.cache_key(b"int x;", cc)
    monkeypatch.setenv("ARMGUARD_NATIVE", "0")
    assert CO.hot_opts(cc) == CO.OPT_HOT
    assert (CO.cache_key(b"int x;", cc) != k_on) == (CO.NATIVE[0] in on)
    assert not CO.accepts(tuple(cc), ("-fthis-flag-does-not-exist",))


def test_what_native_resolves_to_is_in_the_key(monkeypatch):
    """Two hosts with one /proc/cpuinfo can resolve -march=native to another -march/-mtune (a VM that reports
    another CPU family): the key follows the compiler's own expansion, so such hosts never share a library."""
    from armguard.runtime.model import compile as CO

    cc = CO.find_compiler()
    monkeypatch.delenv("ARMGUARD_NATIVE", raising=False)
    if CO.NATIVE[0] not in CO.hot_opts(cc):
        pytest.skip("this compiler does not take -march=native")
    here = CO.native_target(tuple(cc))
    assert "cc1" in here                       # GCC's cc1 or clang's -cc1 line, as the driver prints it
    k = CO.cache_key(b"int x;", cc)
    monkeypatch.setattr(CO, "native_target", lambda cc: here + " -mtune=haswell")
    assert CO.cache_key(b"int x;", cc) != k
    monkeypatch.setattr(CO, "native_target", lambda cc: here)
    assert CO.cache_key(b"int x;", cc) == k
