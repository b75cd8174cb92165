"""Compile generated C into a shared library in a cache keyed by the source hash (stdlib only).

Cache: $ARMGUARD_CACHE, else $XDG_CACHE_HOME/armguard, else ~/.cache/armguard. The library is built
under a temporary name and renamed into place, so concurrent first uses are safe: each process either
finds the finished library or builds its own copy and atomically renames it over the same name.
"""

from __future__ import annotations

import hashlib
import os
import shlex
import shutil
import subprocess
import tempfile
from pathlib import Path

CFLAGS = ("-O2", "-fPIC", "-shared")

# A tight timing loop in C, compiled into every library: raw cost of one generated call.
BENCH_SHIM = r"""
#include <time.h>
typedef int (*armguard_fn)(const double**, double**, long long*, double*, int);
double armguard_time_ns(armguard_fn f, const double** arg, double** res, long long* iw, double* w,
                        long iters) {
  struct timespec a, b;
  clock_gettime(CLOCK_MONOTONIC, &a);
  for (long i = 0; i < iters; ++i) f(arg, res, iw, w, 0);
  clock_gettime(CLOCK_MONOTONIC, &b);
  return ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) / (double)iters;
}
/* Bound calls: ctypes calls a no-argument trampoline ~4x faster than the 5-argument CasADi entry. */
typedef struct { armguard_fn f; const double** arg; double** res; long long* iw; double* w; } armguard_slot;
#define ARMGUARD_SLOTS 32
static armguard_slot armguard_slots[ARMGUARD_SLOTS];
int armguard_bind(int k, armguard_fn f, const double** arg, double** res, long long* iw, double* w) {
  if (k < 0 || k >= ARMGUARD_SLOTS) return -1;
  armguard_slot s = {f, arg, res, iw, w};
  armguard_slots[k] = s;
  return 0;
}
#define ARMGUARD_TRAMPOLINE(k) int armguard_call##k(void) { armguard_slot* s = &armguard_slots[k]; \
  return s->f(s->arg, s->res, s->iw, s->w, 0); }
ARMGUARD_TRAMPOLINE(0) ARMGUARD_TRAMPOLINE(1) ARMGUARD_TRAMPOLINE(2) ARMGUARD_TRAMPOLINE(3)
ARMGUARD_TRAMPOLINE(4) ARMGUARD_TRAMPOLINE(5) ARMGUARD_TRAMPOLINE(6) ARMGUARD_TRAMPOLINE(7)
ARMGUARD_TRAMPOLINE(8) ARMGUARD_TRAMPOLINE(9) ARMGUARD_TRAMPOLINE(10) ARMGUARD_TRAMPOLINE(11)
ARMGUARD_TRAMPOLINE(12) ARMGUARD_TRAMPOLINE(13) ARMGUARD_TRAMPOLINE(14) ARMGUARD_TRAMPOLINE(15)
ARMGUARD_TRAMPOLINE(16) ARMGUARD_TRAMPOLINE(17) ARMGUARD_TRAMPOLINE(18) ARMGUARD_TRAMPOLINE(19)
ARMGUARD_TRAMPOLINE(20) ARMGUARD_TRAMPOLINE(21) ARMGUARD_TRAMPOLINE(22) ARMGUARD_TRAMPOLINE(23)
ARMGUARD_TRAMPOLINE(24) ARMGUARD_TRAMPOLINE(25) ARMGUARD_TRAMPOLINE(26) ARMGUARD_TRAMPOLINE(27)
ARMGUARD_TRAMPOLINE(28) ARMGUARD_TRAMPOLINE(29) ARMGUARD_TRAMPOLINE(30) ARMGUARD_TRAMPOLINE(31)
"""


class CompilerNotFound(RuntimeError):
    exit_code = 3


class CompileError(RuntimeError):
    exit_code = 3


def cache_dir() -> Path:
    if os.environ.get("ARMGUARD_CACHE"):
        return Path(os.environ["ARMGUARD_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "armguard"


def find_compiler() -> list[str]:
    """The C compiler command: $CC if set, else the first of cc, gcc, clang on PATH."""
    env = os.environ.get("CC")
    if env:
        cmd = shlex.split(env)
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


def compile_library(c_source: Path, tag: str) -> Path:
    """Path to the compiled shared library for `c_source`, building it on first use."""
    src = Path(c_source).read_bytes()
    cc = find_compiler()
    key = hashlib.sha256(src + BENCH_SHIM.encode() + " ".join(cc + list(CFLAGS)).encode()).hexdigest()[:24]
    out_dir = cache_dir()
    lib = out_dir / f"{tag}-{key}.so"
    if lib.exists():
        return lib
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=out_dir, prefix=f".build-{tag}-") as tmp:
        shim = Path(tmp) / "armguard_bench.c"
        shim.write_text(BENCH_SHIM)
        tmp_lib = Path(tmp) / "lib.so"
        cmd = cc + list(CFLAGS) + ["-o", str(tmp_lib), str(c_source), str(shim), "-lm"]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as e:
            raise CompilerNotFound(f"cannot run the C compiler {cmd[0]!r}: {e}") from None
        if proc.returncode != 0:
            raise CompileError(f"compiling {c_source} failed (exit {proc.returncode}):\n$ {shlex.join(cmd)}\n"
                               f"{proc.stdout}{proc.stderr}")
        os.replace(tmp_lib, lib)
    return lib
