"""Compile generated C into a verified shared library in a cache keyed by the source hash (stdlib only).

Cache: $ARMGUARD_CACHE, else $XDG_CACHE_HOME/armguard, else ~/.cache/armguard; when that folder cannot be
created or written, a per-user folder under the system temp dir (with a warning), else CompileError.

Layout: ``<tag>-<key>.so`` and beside it ``<tag>-<key>.so.sha256`` = "<sha256 of the .so> <key> <tag>".
`compile_library` returns the library only when the sidecar exists and matches the file's content; a
truncated, garbage or swapped library (another robot's .so under this name) fails that check and is
rebuilt. The library also exports its key (`armguard_build_key`), which `load_library` compares after
dlopen; a library that fails to load or carries the wrong key is rebuilt once.

Cold compile: CasADi's single file is split into one translation unit per generated function
(`split_units`), the units are compiled in parallel (one job per core) and linked, so the cold compile
takes about the time of the largest function instead of the sum. A file that cannot be split is compiled
as one unit. Each unit is built in a private `.build-<tag>-<pid>-*` folder and the library and sidecar
are renamed into place (atomic), so a killed compile leaves the old complete state or the new one; build
folders of dead processes (or older than a day) are removed by the next compile.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from armguard.paths import cache_dir
from armguard.runtime.model.cflags import (  # noqa: F401  (re-exported: the build's flags)
    CFLAGS,
    HOT,
    LAZY,
    LDFLAGS,
    NATIVE,
    OPT,
    OPT_HOT,
    SHIM_OPT,
    SHIM_OPT_NATIVE,
    accepts,
    cpu_id,
    hot_opts,
    native_target,
    shim_opts,
)
from armguard.runtime.native import digest as native_digest
from armguard.runtime.native import sources as native_sources
from armguard.runtime.native.layout import check as check_layout

SPLIT_FORMAT = 1   # bump when split_units changes (part of the cache key)


class CompilerNotFound(RuntimeError):
    exit_code = 3


class CompileError(RuntimeError):
    exit_code = 3


ORPHAN_AGE_S = 24 * 3600.0


def _writable_dir(d: Path) -> str | None:
    """None when `d` exists (created if needed) and a file can be created in it, else the reason."""
    try:
        d.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=d, prefix=".probe-")
        os.close(fd)
        os.unlink(probe)
        return None
    except OSError as e:
        return f"{e.strerror or e} ({e.__class__.__name__})"


def usable_cache_dir() -> Path:
    """The cache folder, or the temp-dir fallback (warning on stderr) when it is not writable."""
    d = cache_dir()
    why = _writable_dir(d)
    if why is None:
        return d
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    fb = Path(tempfile.gettempdir()) / f"armguard-cache-{uid}"
    why_fb = _writable_dir(fb)
    if why_fb is None:
        print(f"armguard: warning: cache folder {d} is not writable ({why}); using {fb}", file=sys.stderr)
        return fb
    raise CompileError(f"cache folder {d} is not writable ({why}) and neither is {fb} ({why_fb}); "
                       "set ARMGUARD_CACHE to a writable folder")


def find_compiler() -> list[str]:
    """The C compiler command: $CC if set, else the first of cc, gcc, clang on PATH."""
    env = os.environ.get("CC")
    if env is not None and env.strip():
        try:
            cmd = shlex.split(env)
        except ValueError as e:
            raise CompilerNotFound(f"$CC is set to {env!r}, which cannot be parsed as a command ({e}). "
                                   "Fix the quoting or unset CC.") from None
        if shutil.which(cmd[0]) is None:
            raise CompilerNotFound(f"$CC is set to {env!r}, but {cmd[0]!r} is not on PATH. "
                                   "Install a C compiler or unset CC.")
        return cmd
    for name in ("cc", "gcc", "clang"):
        if shutil.which(name):
            return [name]
    raise CompilerNotFound(
        "no C compiler found (looked for $CC, cc, gcc, clang). armguard compiles its generated "
        "dynamics on first use; install one, e.g. `apt-get install gcc` (Debian/Ubuntu), "
        "`dnf install gcc` (Fedora), or `xcode-select --install` (macOS).")


# --- splitting CasADi's file into one translation unit per function -------------------------------

_FN_COMMENT = re.compile(r"^/\* [A-Za-z_]\w*:\(.*\)->\(.*\) \*/$", re.M)
_GLOBAL_HELPER = re.compile(r"^casadi_real (casadi_\w+)\(", re.M)
_CONFIG = re.compile(r"^/\* Configuration this file was compiled with \*/\n.*?(?=^static const casadi_int)",
                     re.M | re.S)


def split_units(text: str) -> list[tuple[str, str]] | None:
    """CasADi's generated file -> (function name, C source) per generated function (None: not in the
    expected layout).

    Each unit is the file's preamble (macros, helpers, sparsity tables) plus one function section (the
    `/* name:(...)->(...) */` comment up to the next one). The helpers CasADi defines non-static
    (casadi_sq, casadi_fmin, ...) are made static, and the exported version queries stay in unit 0 only,
    so the units link without duplicate symbols.
    """
    marks = [m.start() for m in _FN_COMMENT.finditer(text)]
    if len(marks) < 2:
        return None
    pre = text[:marks[0]]
    if not _CONFIG.search(pre):
        return None
    pre = _GLOBAL_HELPER.sub(r"static casadi_real \1(", pre)
    pre_rest = _CONFIG.sub("", pre)
    bounds = marks + [len(text)]
    units = []
    for i in range(len(marks)):
        body = text[bounds[i]:bounds[i + 1]]
        if "static int casadi_f" not in body:
            return None
        name = body[3:body.index(":(")]
        units.append((name, (pre if i == 0 else pre_rest) + body))
    return units


# --- the verified cache ----------------------------------------------------------------------------

def _sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def sidecar(lib: Path) -> Path:
    return lib.with_name(lib.name + ".sha256")


def verify_library(lib: Path, key: str, tag: str) -> bool:
    """True when `lib` exists and its sidecar names this content hash, key and tag."""
    try:
        words = sidecar(lib).read_text().split()
    except (OSError, UnicodeDecodeError):
        return False
    if len(words) != 3 or words[1:] != [key, tag] or not lib.is_file():
        return False
    try:
        return _sha256_file(lib) == words[0]
    except OSError:
        return False


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True
    return True


def clean_orphans(out_dir: Path, max_age_s: float = ORPHAN_AGE_S) -> list[Path]:
    """Remove build folders left by killed compiles (their process is gone, or older than max_age_s)."""
    removed = []
    now = time.time()
    for d in out_dir.glob(".build-*"):
        m = re.match(r"\.build-.*?-(\d+)-", d.name)
        try:
            old = now - d.stat().st_mtime > max_age_s
        except OSError:
            continue
        dead = m is not None and not _pid_alive(int(m.group(1)))
        if old or dead or m is None:
            shutil.rmtree(d, ignore_errors=True)
            removed.append(d)
    return removed


def cache_key(src: bytes, cc: list[str]) -> str:
    hot = hot_opts(cc)
    flags = " ".join(cc + list(OPT) + list(hot) + sorted(HOT) + list(CFLAGS) + list(LDFLAGS))
    if NATIVE[0] in hot:
        flags += f" cpu{cpu_id()} native{hashlib.sha256(native_target(tuple(cc)).encode()).hexdigest()[:16]}"
    flags += f" split{SPLIT_FORMAT}"
    flags += " " + " ".join(shim_opts(cc))
    return hashlib.sha256(src + native_digest() + flags.encode()).hexdigest()[:24]


def _run_parallel(cmds: list[list[str]], label: str, jobs: int, cwd: Path | None = None) -> None:
    """Run compiler commands, at most `jobs` at a time, starting the next one as soon as *any* running one
    ends (not the oldest: a small unit that ends early frees its core at once); CompileError with the
    compiler's own output of the first failure, and the other running compilers killed."""
    running: list[tuple[list[str], subprocess.Popen, object]] = []
    pending = list(cmds)
    failure = None
    try:
        while pending or running:
            while pending and len(running) < jobs and failure is None:
                cmd = pending.pop(0)
                log = tempfile.TemporaryFile(mode="w+")      # a file, not a pipe: no compiler blocks on output
                try:
                    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, text=True, cwd=cwd)
                except OSError as e:
                    log.close()
                    raise CompilerNotFound(f"cannot run the C compiler {cmd[0]!r}: {e}") from None
                running.append((cmd, proc, log))
            if failure is not None and not running:
                break
            done = [r for r in running if r[1].poll() is not None]
            if not done:
                time.sleep(0.002)
                continue
            for r in done:
                running.remove(r)
                cmd, proc, log = r
                if proc.returncode != 0 and failure is None:
                    log.seek(0)
                    failure = (cmd, proc.returncode, log.read())
                    pending.clear()
                log.close()
            if failure is not None:
                break
    finally:
        for _, proc, log in running:
            proc.kill()
            proc.wait()
            log.close()
    if failure is not None:
        cmd, rc, out = failure
        raise CompileError(f"compiling {label} failed (exit {rc}):\n$ {shlex.join(cmd)}\n{out}")


def compile_library(c_source: Path, tag: str, force: bool = False, jobs: int | None = None,
                    part: str = "main") -> Path:
    """Path to the verified shared library for `c_source`, building it on first use (or when `force`).

    part "main": every generated function but the LAZY ones (all of them when the file cannot be split);
    "lazy": the LAZY ones, in a library of their own (key suffix "-lazy"; CompileError when the file cannot be
    split, since main then holds them). Both carry the hand-written shim. Raises CompilerNotFound /
    CompileError (exit status 3).
    """
    if part not in ("main", "lazy"):
        raise ValueError(f"part must be 'main' or 'lazy', got {part!r}")
    src = Path(c_source).read_bytes()
    cc = find_compiler()
    key = cache_key(src, cc) + ("-lazy" if part == "lazy" else "")
    out_dir = usable_cache_dir()
    lib = out_dir / f"{tag}-{key}.so"
    if not force and verify_library(lib, key, tag):
        return lib
    clean_orphans(out_dir)
    units = split_units(src.decode("utf-8", errors="replace"))
    if units is not None:
        # unit 0 carries the exported helpers: it stays in main; a lazy library needs at least one function
        keep = [(nm, u) for i, (nm, u) in enumerate(units) if (nm in LAZY and i > 0) == (part == "lazy")]
        units = keep
    if part == "lazy" and not units:
        raise CompileError(f"{c_source}: no lazily compiled function in this file")
    with tempfile.TemporaryDirectory(dir=out_dir, prefix=f".build-{tag}-{os.getpid()}-") as tmp:
        tmp = Path(tmp)
        # relative names, run in the build folder: the library's bytes do not depend on the folder's
        # name, so concurrent builds of one key are identical
        # the hand-written C (runtime/native/csrc/): its files, and one unit including them (unity.c) with the key
        native = native_sources()
        for name, text in native.items():
            (tmp / name).write_text(text)
        (tmp / "armguard_shim.c").write_text(f'#include "unity.c"\nconst char armguard_build_key[] = "{key}";\n')
        shim_size = sum(len(t) for t in native.values())
        sources = [str(Path(c_source).resolve())] if units is None else []
        hot = hot_opts(cc)
        opts = [hot] if units is None else []
        for i, (name, u) in enumerate(units or []):
            (tmp / f"unit{i}.c").write_text(u)
            sources.append(f"unit{i}.c")
            opts.append(hot if name in HOT else OPT)
        sources.append("armguard_shim.c")
        opts.append(shim_opts(cc))
        objs = [f"obj{i}.o" for i in range(len(sources))]
        cmds = [cc + list(o) + list(CFLAGS) + ["-c", "-o", ob, s] for ob, s, o in zip(objs, sources, opts)]
        # longest job first (size, x1.7 at -O2 against -O1, measured on the Panda's units): the last to start
        # is short
        size = [shim_size if s == "armguard_shim.c" else (tmp / s).stat().st_size for s in sources]
        order = sorted(range(len(cmds)), key=lambda i: -size[i] * (1.7 if opts[i][0] == "-O2" else 1.0))
        _run_parallel([cmds[i] for i in order], str(c_source), jobs or max(os.cpu_count() or 1, 1), cwd=tmp)
        tmp_lib = tmp / "lib.so"
        _run_parallel([cc + list(LDFLAGS) + ["-o", "lib.so"] + objs + ["-lm"]], str(c_source), 1, cwd=tmp)
        tmp_side = tmp / "lib.so.sha256"
        tmp_side.write_text(f"{_sha256_file(tmp_lib)} {key} {tag}\n")
        os.chmod(tmp_lib, 0o755)
        os.replace(tmp_lib, lib)
        os.replace(tmp_side, sidecar(lib))
    return lib


def _open(lib: Path, key: str) -> ctypes.CDLL | str:
    try:
        dll = ctypes.CDLL(str(lib))
    except OSError as e:
        return f"cannot load {lib}: {e}"
    try:
        got = (ctypes.c_char * (len(key) + 1)).in_dll(dll, "armguard_build_key").value
    except ValueError:
        return f"{lib} has no build key"
    if got.decode(errors="replace") != key:
        return f"{lib} carries build key {got!r}, expected {key!r}"
    return dll


def load_library(c_source: Path, tag: str, part: str = "main") -> tuple[ctypes.CDLL, Path]:
    """Compile (or find) and dlopen the library of `c_source` (`part` as in compile_library); a library that
    fails to load or is another build (wrong key) is rebuilt once. Raises CompileError when the rebuilt one
    fails as well."""
    lib = compile_library(c_source, tag, part=part)
    key = lib.name[len(tag) + 1:-3]
    dll = _open(lib, key)
    if isinstance(dll, str):
        print(f"armguard: warning: {dll}; rebuilding", file=sys.stderr)
        lib = compile_library(c_source, tag, force=True, part=part)
        # the dynamic loader returns an already loaded object by name: open the rebuilt one by a fresh name
        fresh = lib.with_name(f".load-{os.getpid()}-{lib.name}")
        shutil.copyfile(lib, fresh)
        try:
            dll = _open(fresh, key)
        finally:
            fresh.unlink(missing_ok=True)
        if isinstance(dll, str):
            raise CompileError(f"the rebuilt library does not load: {dll}")
    check_layout(dll, where=str(lib))         # the ctypes mirrors against the C's own layout table
    return dll, lib
