"""Input validation shared by every stage (standard library only, safe at runtime import).

Every check raises `armguard.errors.InputError(path, field, problem)` (CLI: one line, exit 2) or, for the
environment (compiler, cache folder), `EnvironmentProblem` (exit 3). Nothing here imports numpy.

- `number`, `integer`, `vector`: typed, finite, ranged scalars and fixed-length vectors.
- `identifier`: robot names are identifiers (they become folder and library names).
- `load_manifest`: a generated `manifest.json` read and checked against its robot spec before use.
- `check_environment`: `$CC` parses, the compile cache folder exists (or can be made) and is writable.
- `check_out_dir`: an output folder the CLI may write (checked before any simulation runs).
- `check_out_file`, `is_thresholds_file`: an output file; calibrate replaces only a previous thresholds file.
"""

from __future__ import annotations

import json
import math
import numbers
import os
import re
import shlex
from pathlib import Path

from armguard.errors import InputError

IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,63}")
TWO_PI = 2.0 * math.pi
ANGLE_TOL = 1e-9          # rad: 2 pi written with 16 digits must pass


class EnvironmentProblem(RuntimeError):
    """The environment cannot support the command: a compiler or cache folder problem (CLI exit 3)."""

    exit_code = 3

    def __init__(self, variable: str, problem: str):
        self.variable, self.problem = variable, problem
        super().__init__(f"environment: {variable}: {problem}")


def _is_number(x) -> bool:
    """A real number (Python or numpy scalar), not a boolean."""
    return isinstance(x, numbers.Real) and not isinstance(x, bool) and type(x).__name__ != "bool_"


def number(path, field: str, x, lo: float | None = None, hi: float | None = None, *, lo_open=False,
           hi_open=False, unit: str = "") -> float:
    """A finite real number in [lo, hi] (open ends with lo_open / hi_open); returns it as float."""
    if not _is_number(x):
        raise InputError(path, field, f"must be a number, got {x!r}")
    if not math.isfinite(x):
        raise InputError(path, field, f"must be finite, got {x!r}")
    u = f" {unit}" if unit else ""
    if lo is not None and (x < lo or (lo_open and x == lo)):
        raise InputError(path, field, f"must be {'>' if lo_open else '>='} {lo:g}{u}, got {x!r}")
    if hi is not None and (x > hi or (hi_open and x == hi)):
        raise InputError(path, field, f"must be {'<' if hi_open else '<='} {hi:g}{u}, got {x!r}")
    return float(x)


def integer(path, field: str, x, lo: int | None = None, hi: int | None = None) -> int:
    """An int (not a bool, not a float) in [lo, hi]."""
    if isinstance(x, bool) or not isinstance(x, numbers.Integral) or type(x).__name__ == "bool_":
        raise InputError(path, field, f"must be an integer, got {x!r}")
    if lo is not None and x < lo:
        raise InputError(path, field, f"must be >= {lo}, got {x}")
    if hi is not None and x > hi:
        raise InputError(path, field, f"must be <= {hi}, got {x}")
    return x


def vector(path, field: str, v, length: int | None = None, lo=None, hi=None, unit: str = "") -> tuple:
    """A list/tuple of finite numbers (optionally of `length`, each in [lo, hi]) -> tuple of floats."""
    if type(v).__name__ == "ndarray" and getattr(v, "ndim", 0) == 1:
        v = v.tolist()
    if not isinstance(v, (list, tuple)):
        raise InputError(path, field, f"must be a list of numbers, got {v!r}")
    if length is not None and len(v) != length:
        raise InputError(path, field, f"must have {length} entries, got {len(v)}")
    return tuple(number(path, f"{field}[{k}]", x, lo, hi, unit=unit) for k, x in enumerate(v))


def angle(path, field: str, x) -> float:
    """An angle in rad within +-2 pi; a value beyond (e.g. 90) is almost certainly degrees by mistake."""
    x = number(path, field, x, unit="rad")
    if abs(x) > TWO_PI + ANGLE_TOL:
        hint = f" (degrees by mistake? {x:g} deg = {math.radians(x):.6g} rad)" if abs(x) <= 720 else ""
        raise InputError(path, field, f"must be within +-2 pi rad, got {x!r}{hint}")
    return x


def identifier(path, field: str, name) -> str:
    """A robot/scenario name usable as a folder and library name: [A-Za-z][A-Za-z0-9_]{0,63}."""
    if not isinstance(name, str):
        raise InputError(path, field, f"must be a string, got {name!r}")
    if not IDENTIFIER.fullmatch(name):
        raise InputError(path, field, f"must be an identifier (a letter, then up to 63 letters, digits or _), "
                                      f"got {name!r}")
    return name


# --- generated manifests ---------------------------------------------------------------------------

_MANIFEST_KEYS = {"format": int, "robot": str, "n": int, "convention": str, "hashes": dict, "param_names": list,
                  "base_param_names": list, "base_index": list, "dependent_index": list, "K_d": list,
                  "base_expressions": list, "functions": list}


def check_manifest(path, m, spec=None) -> dict:
    """Check a parsed manifest's structure (and, with `spec`, that it belongs to that robot); returns it."""
    if not isinstance(m, dict):
        raise InputError(path, "<file>", "must be a JSON object")
    for key, typ in _MANIFEST_KEYS.items():
        if key not in m:
            raise InputError(path, key, "missing (truncated or not an armguard manifest; re-run `armguard derive`)")
        if not isinstance(m[key], typ) or (typ is int and isinstance(m[key], bool)):
            raise InputError(path, key, f"must be a {typ.__name__}, got {type(m[key]).__name__}")
    for key in ("input", "spec_sha256"):
        if not isinstance(m["hashes"].get(key), str):
            raise InputError(path, f"hashes.{key}", "missing or not a string")
    n = integer(path, "n", m["n"], 1, 20)
    p = len(m["param_names"])
    if p != 12 * n or not all(isinstance(s, str) for s in m["param_names"]):
        raise InputError(path, "param_names", f"must be {12 * n} names for n = {n}, got {p} entries")
    pb = len(m["base_param_names"])
    if pb == 0 or not all(isinstance(s, str) for s in m["base_param_names"]):
        raise InputError(path, "base_param_names", "must be a non-empty list of names")
    for key, length in (("base_index", pb), ("dependent_index", None)):
        idx = m[key]
        if length is not None and len(idx) != length:
            raise InputError(path, key, f"must have {length} entries, got {len(idx)}")
        if not all(isinstance(i, int) and not isinstance(i, bool) and 0 <= i < p for i in idx):
            raise InputError(path, key, f"must be indices in 0..{p - 1}")
    nd = len(m["dependent_index"])
    kd = m["K_d"]
    if nd and (len(kd) != pb or not all(isinstance(r, list) and len(r) == nd and all(_is_number(x) and
                                                                                        math.isfinite(x) for x in r)
                                        for r in kd)):
        raise InputError(path, "K_d", f"must be a {pb} x {nd} matrix of finite numbers")
    for k, f in enumerate(m["functions"]):
        where = f"functions[{k}]"
        if not isinstance(f, dict) or not isinstance(f.get("name"), str) or not IDENTIFIER.fullmatch(f["name"]):
            raise InputError(path, f"{where}.name", "missing or not an identifier")
        for io in ("inputs", "outputs"):
            args = f.get(io)
            if not isinstance(args, list) or not all(
                    isinstance(a, dict) and isinstance(a.get("shape"), list) and len(a["shape"]) == 2
                    and all(isinstance(s, int) and not isinstance(s, bool) and 0 <= s <= 10**6 for s in a["shape"])
                    for a in args):
                raise InputError(path, f"{where}.{io}", "must be a list of {name, shape: [rows, cols]}")
    if spec is not None:
        if m["robot"] != spec.name:
            raise InputError(path, "robot", f"is {m['robot']!r}, but the spec {spec.path} names {spec.name!r}")
        if n != spec.n:
            raise InputError(path, "n", f"is {n}, but {spec.name} has {spec.n} joints")
    return m


def load_manifest(path, spec=None) -> dict:
    """Read and check `manifest.json` (truncated, garbage, or another robot's -> InputError, exit 2)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise InputError(path, "<file>", f"cannot read: {e.strerror}") from None
    except UnicodeDecodeError:
        raise InputError(path, "<file>", "not UTF-8 text (corrupt; re-run `armguard derive`)") from None
    try:
        m = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(path, "<file>", f"not valid JSON ({e.msg} at line {e.lineno}; truncated? "
                                         "re-run `armguard derive`)") from None
    return check_manifest(path, m, spec)


# --- environment -----------------------------------------------------------------------------------

def check_compiler_env(env=None) -> None:
    """$CC, when set, must parse as a shell command line (an unclosed quote does not)."""
    env = os.environ if env is None else env
    cc = env.get("CC")
    if cc is None or cc == "":
        return
    try:
        words = shlex.split(cc)
    except ValueError as e:
        raise EnvironmentProblem("CC", f"cannot parse {cc!r} as a command ({e})") from None
    if not words:
        raise EnvironmentProblem("CC", f"is set to {cc!r}, which names no command")


def check_cache_env(env=None) -> None:
    """$ARMGUARD_CACHE (when set) must be a folder we can create and write."""
    env = os.environ if env is None else env
    raw = env.get("ARMGUARD_CACHE")
    if not raw:
        return
    d = Path(raw)
    if d.exists() and not d.is_dir():
        raise EnvironmentProblem("ARMGUARD_CACHE", f"{d} exists but is not a folder")
    if not d.exists():
        try:
            d.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise EnvironmentProblem("ARMGUARD_CACHE", f"cache folder {d} is missing and cannot be created "
                                                       f"({e.strerror})") from None
    if not os.access(d, os.W_OK | os.X_OK):
        raise EnvironmentProblem("ARMGUARD_CACHE", f"cache folder {d} is not writable")


def check_environment(env=None) -> None:
    """Everything a command that compiles generated code needs from the environment (exit 3 if not)."""
    check_compiler_env(env)
    check_cache_env(env)


# --- output paths ----------------------------------------------------------------------------------

def _writable_parent(p: Path) -> Path | None:
    """The nearest existing ancestor of p, or None."""
    for a in [p, *p.parents]:
        if a.exists():
            return a
    return None


def check_out_dir(out, field: str = "--out", marker: str | None = None, allowed: set[str] | None = None) -> Path:
    """An output folder we may (re)write as a whole.

    It must not be an existing file, nor the current folder or one of its ancestors, nor under a file, and
    its nearest existing ancestor must be writable. An existing non-empty folder is only replaced when it
    holds `marker` (e.g. summary.json: a previous run) or only names in `allowed` (a previous derive).
    """
    out = Path(out)
    if str(out) == "":
        raise InputError(out, field, "empty path")
    res = out.resolve()
    cwd = Path.cwd().resolve()
    if res == cwd or res in cwd.parents or res == Path(res.anchor):
        raise InputError(out, field, "is the current folder or one of its parents; name a folder of its own")
    if out.is_symlink():
        raise InputError(out, field, "is a symbolic link; name the folder itself (it is replaced as a whole)")
    if out.exists() and not out.is_dir():
        raise InputError(out, field, "exists and is not a folder")
    anc = _writable_parent(res.parent)
    if anc is None or not anc.is_dir():
        raise InputError(out, field, f"cannot be created: {anc} is not a folder")
    if not os.access(anc, os.W_OK | os.X_OK):
        raise InputError(out, field, f"cannot be written: {anc} is not writable")
    if out.is_dir():
        if not os.access(out, os.W_OK | os.X_OK):
            raise InputError(out, field, "folder is not writable")
        names = {c.name for c in out.iterdir()}
        ok = (not names or (marker is not None and marker in names)
              or (allowed is not None and names <= allowed))
        if not ok:
            want = f"holds {marker}" if marker else f"holds only {', '.join(sorted(allowed or ()))}"
            raise InputError(out, field, f"folder exists and is not an armguard output (nothing it {want}); "
                                         "refusing to replace it")
    return out


def check_out_file(out, field: str = "--out", replaces=None, what: str = "") -> Path:
    """An output file we may write (atomically, beside itself): not a folder, in a writable folder.

    replaces: when given, a predicate on an existing file's path; an existing file it does not recognise (e.g.
    a user's text file where a thresholds file goes) is not replaced: InputError naming `what` it should be.
    """
    out = Path(out)
    if str(out) == "" or out.name in ("", ".", ".."):
        raise InputError(out, field, "must name a file")
    if out.is_dir():
        raise InputError(out, field, "is a folder; name a file")
    anc = _writable_parent(out.resolve().parent)
    if anc is None or not anc.is_dir():
        raise InputError(out, field, f"cannot be created: {anc} is not a folder")
    if not os.access(anc, os.W_OK | os.X_OK):
        raise InputError(out, field, f"cannot be written: {anc} is not writable")
    if out.exists() and not os.access(out, os.W_OK):
        raise InputError(out, field, "exists and is not writable")
    if replaces is not None and (out.exists() or out.is_symlink()) and not replaces(out):
        raise InputError(out, field, f"exists and is not {what or 'a file this command writes'}; refusing to "
                                     "replace it (remove it or choose another file)")
    return out


THRESHOLDS_KEYS = ("robot", "detector", "mu", "sigma")
MAX_THRESHOLDS_BYTES = 64 << 20


def is_thresholds_file(path) -> bool:
    """True if `path` is a regular file holding a JSON object with a thresholds file's keys (robot, detector,
    mu, sigma: what `armguard calibrate` writes), i.e. one that calibrate may replace."""
    p = Path(path)
    try:
        if p.is_symlink() or not p.is_file() or p.stat().st_size > MAX_THRESHOLDS_BYTES:
            return False
        data = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError):
        return False
    return isinstance(data, dict) and all(k in data for k in THRESHOLDS_KEYS)


# --- command-line numbers (argparse `type=`: a bad value is argparse's one-line error, exit 2) ------------

MAX_ARG_SECONDS = 36000.0       # 10 h of simulated time per run


def arg_seconds(text: str, lo: float = 0.0) -> float:
    """A duration argument: a finite number of seconds in (lo, MAX_ARG_SECONDS] ([lo, ...] for lo > 0)."""
    import argparse

    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of seconds, got {text!r}") from None
    if not math.isfinite(x) or not (x >= lo if lo > 0 else x > 0.0) or x > MAX_ARG_SECONDS:
        raise argparse.ArgumentTypeError(f"must be in {'[' if lo > 0 else '('}{lo:g}, {MAX_ARG_SECONDS:g}] s, "
                                         f"got {text!r}")
    return x


def arg_run_seconds(text: str) -> float:
    """A calibration run's length: at least 1 s (the first 0.2 s of a run are skipped as transient)."""
    return arg_seconds(text, lo=1.0)


def arg_count(text: str, hi: int = 1000) -> int:
    """A count argument: an integer in 1..hi."""
    import argparse

    try:
        k = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if not 1 <= k <= hi:
        raise argparse.ArgumentTypeError(f"must be in 1..{hi}, got {k}")
    return k
