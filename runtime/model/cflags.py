"""The C compiler flags of the model libraries (`compile.compile_library`), each chosen by measurement, and
the probe for -march=native. Split from compile.py; compile re-exports every name."""

from __future__ import annotations

import functools
import hashlib
import os
import subprocess

# Per-function optimisation, chosen by measurement on the Panda's units (`armguard bench compile`, rows
# "kernel_build"): the Slotine-Li step and the regressors at -O2, which they need (at -Og the
# regressor is 24 % and adaptive_step 11 % slower); everything else at -Og, which GCC compiles in about half
# the -O1 time on this straight-line code (register allocation dominates) and which ran H, C and the momentum
# terms as fast as -O1 or faster (H 1.75-1.82 against 1.90 us), and pdff_step as fast as -O2.
# -fno-math-errno lets sqrt and friends inline.
OPT = ("-Og", "-fno-math-errno")
# -fno-tree-pre -fno-gcse on the generated kernels: partial-redundancy elimination was 17 % of -O2's time on
# adaptive_step, and without the two passes the kernels ran as fast (measured, Panda, same run: compile 3.93
# against 4.16 s; regressor 0.63-0.65 against 0.64 us, adaptive_step 2.29 against 2.30 us). The hand-written
# shim keeps plain -O2 (its loops are not straight-line code).
OPT_HOT = ("-O2", "-fno-math-errno", "-fno-tree-pre", "-fno-gcse")
HOT = frozenset({"regressor", "regressor_sl", "inverse_dynamics", "adaptive_step"})
# The hot units also get -march=native when the compiler takes it: the library is built on the machine that
# loads it. The cache key carries this CPU's identity and what the compiler makes of -march=native
# (`native_target`): two hosts with the same /proc/cpuinfo can still get another -march/-mtune (a VM that
# reports another CPU family), and the code differs (arm3's regressor_sl: 3991 bytes tuned for haswell,
# 4088 for znver3, on one AMD EPYC model name), so a cache shared between them rebuilds.
# Measured on the Panda's regressor_sl alone (a C timing loop, same run): 0.65 against 0.82-0.86 us. It lets
# GCC contract a * b + c into FMA, which moves results at round-off only; the shim stays without (SHIM_OPT).
# ARMGUARD_NATIVE=0 turns it off.
NATIVE = ("-march=native",)
# Compiled on first use, into a library of their own: functions no control loop calls (the Coriolis matrix C
# of the API and tests). C is the largest unit by far (chain12: 1.3 MB, 29 s at -Og; the Panda: 1.6 s) and
# would otherwise set the cold compile's critical path (`part="lazy"` below; `Model.functions` resolves it).
LAZY = frozenset({"C"})
CFLAGS = ("-fPIC",)
LDFLAGS = ("-shared", "-pthread")   # pthread: the threaded batch (armguard_batch_threads)
SHIM_OPT = ("-O2", "-fno-math-errno", "-ffp-contract=off")   # the hand-written kernels: plain -O2, and they
#                                                              repeat numpy's operations exactly (no FMA)
# With -march=native (when taken, as for the hot units) the shim is built at -O3: its loops then run in the CPU's
# widest vectors, each lane its own element, so every result is the same bit for bit (no FMA: -ffp-contract=off;
# no reassociation and no vector libm without -ffast-math). Measured (Panda, same run): one composite
# least-squares step 38.9 -> 22.1 us, outputs and P equal bit for bit; 13 logged scenarios bit-identical.
SHIM_OPT_NATIVE = ("-O3", "-fno-math-errno", "-ffp-contract=off") + NATIVE


@functools.lru_cache(maxsize=None)
def accepts(cc: tuple[str, ...], flags: tuple[str, ...]) -> bool:
    """Whether the compiler preprocesses an empty C file with these flags (exit 0)."""
    try:
        return subprocess.run(list(cc) + list(flags) + ["-E", "-x", "c", os.devnull], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, timeout=30).returncode == 0
    except (OSError, subprocess.SubprocessError):
        return False


def cpu_id() -> str:
    """This machine's CPU identity for the cache key: its architecture and /proc/cpuinfo's model and flags."""
    import platform

    txt = platform.machine() + " " + platform.processor()
    try:
        with open("/proc/cpuinfo") as fh:
            lines = [ln for ln in fh if ln.startswith(("model name", "flags", "Features", "CPU part"))]
        txt += "".join(dict.fromkeys(lines))
    except OSError:
        pass
    return hashlib.sha256(txt.encode()).hexdigest()[:12]


@functools.lru_cache(maxsize=None)
def native_target(cc: tuple[str, ...]) -> str:
    """What the compiler expands -march=native to on this host: the compiler proper's command line from the
    driver's `-###` dry run (GCC's cc1 with its -march, -mtune, ISA switches and cache sizes; clang's -cc1
    with its -target-cpu and features), input path dropped. "" when the compiler does not say."""
    try:
        r = subprocess.run(list(cc) + list(NATIVE) + ["-###", "-E", "-x", "c", os.devnull], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, timeout=30, text=True, errors="replace")
    except (OSError, subprocess.SubprocessError):
        return ""
    lines = [ln.replace(os.devnull, "").strip() for ln in r.stdout.splitlines() if "cc1" in ln]
    return "\n".join(lines)


def shim_opts(cc: list[str]) -> tuple[str, ...]:
    """SHIM_OPT_NATIVE when the hot units get -march=native (`hot_opts`), else SHIM_OPT."""
    return SHIM_OPT_NATIVE if NATIVE[0] in hot_opts(cc) else SHIM_OPT


def hot_opts(cc: list[str]) -> tuple[str, ...]:
    """OPT_HOT plus NATIVE when ARMGUARD_NATIVE is not "0" and the compiler accepts it."""
    if os.environ.get("ARMGUARD_NATIVE", "1").strip() != "0" and accepts(tuple(cc), NATIVE):
        return OPT_HOT + NATIVE
    return OPT_HOT
