"""Console output of the `armguard` command: logging setup, number rounding, aligned plain-text tables.

Stdlib only (the runtime stays numpy-only at import). Info lines and result tables go through the
"armguard" logger: INFO to stdout, WARNING and above to stderr ("armguard: warning: ..."). `--quiet`
shows warnings and errors only; `--verbose` adds DEBUG lines. Progress bars (tqdm, when installed) are
drawn only on a terminal and never with `--quiet` (`progress_enabled`).
"""

from __future__ import annotations

import logging
import math
import sys

LOG = logging.getLogger("armguard")


class _StreamByLevel(logging.Handler):
    """INFO/DEBUG -> sys.stdout, WARNING+ -> sys.stderr, both looked up at emit time (pytest capture works)."""

    def emit(self, record):
        try:
            msg = self.format(record)
            if record.levelno >= logging.WARNING:
                stream = sys.stderr
                msg = f"armguard: {record.levelname.lower()}: {msg}"
            else:
                stream = sys.stdout
            stream.write(msg + "\n")
            stream.flush()
        except Exception:   # pragma: no cover - logging must never raise
            self.handleError(record)


def setup_logging(quiet: bool = False, verbose: bool = False) -> logging.Logger:
    """Configure the "armguard" logger for one command (idempotent: replaces its own handler)."""
    for h in list(LOG.handlers):
        if isinstance(h, _StreamByLevel):
            LOG.removeHandler(h)
    h = _StreamByLevel()
    h.setFormatter(logging.Formatter("%(message)s"))
    LOG.addHandler(h)
    LOG.setLevel(logging.WARNING if quiet else logging.DEBUG if verbose else logging.INFO)
    LOG.propagate = False
    return LOG


def is_quiet() -> bool:
    return LOG.getEffectiveLevel() > logging.INFO


def progress_enabled() -> bool:
    """True when a progress bar may be drawn: stderr is a terminal and --quiet is off."""
    try:
        tty = sys.stderr.isatty()
    except (AttributeError, ValueError):
        tty = False
    return tty and not is_quiet()


def progress(iterable=None, total=None, desc=None, unit="it"):
    """A tqdm bar over `iterable` on a terminal (tqdm installed, not --quiet); else the iterable itself."""
    if progress_enabled():
        try:
            from tqdm import tqdm

            return tqdm(iterable, total=total, desc=desc, unit=unit, leave=False)
        except ImportError:
            pass
    return iterable


def num(x, digits: int = 4) -> str:
    """A number rounded for reading: `digits` significant digits, no float noise (22.00000000000002 -> '22'),
    plain notation between 1e-3 and 1e6, else exponent; None -> '-', bool -> 'yes'/'no'."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    x = float(x)
    if not math.isfinite(x):
        return str(x)
    if x == 0:
        return "0"
    a = abs(x)
    if 1e-3 <= a < 1e6:
        dec = max(digits - 1 - math.floor(math.log10(a)), 0)
        s = f"{x:.{dec}f}"
        if "." in s:
            s = s.rstrip("0").rstrip(".")
        return "0" if s in ("-0", "") else s
    return f"{x:.{digits - 1}e}"


def fixed(x, decimals: int) -> str:
    """A number with a fixed count of decimals (None -> '-')."""
    return "-" if x is None else f"{float(x):.{decimals}f}"


def vector(xs, digits: int = 4) -> str:
    """A short list of numbers: '[0.012, -0.3, 1.25]'."""
    return "[" + ", ".join(num(x, digits) for x in xs) + "]"


def kv_table(rows, title: str | None = None, indent: int = 2) -> str:
    """Key / value / unit rows, aligned: [(label, value_text, unit), ...] -> text (no trailing newline).

    Numbers are right-aligned among themselves (decimal points line up when the decimals agree) with their unit
    right after; text values are left-aligned; rows whose value is None are left out.
    """
    rows = [(str(k), str(v), u or "") for k, v, u in rows if v is not None]
    if not rows:
        return title or ""
    wk = max(len(k) for k, _, _ in rows)
    wn = max([len(v) for _, v, _ in rows if _numeric(v)], default=0)    # numbers align among themselves
    pad = " " * indent
    lines = [title] if title else []
    for k, v, u in rows:
        vv = v.rjust(wn) if _numeric(v) else v
        lines.append(f"{pad}{k.ljust(wk)}  {vv}  {u}".rstrip())
    return "\n".join(lines)


def grid_table(headers, rows, indent: int = 2) -> str:
    """Columns with a header line: numbers right-aligned, text left-aligned (no trailing newline)."""
    headers = [str(h) for h in headers]
    rows = [[str(c) for c in r] for r in rows]
    ncol = len(headers)
    if any(len(r) != ncol for r in rows):
        raise ValueError(f"every row needs {ncol} cells")
    w = [max([len(headers[j])] + [len(r[j]) for r in rows]) for j in range(ncol)]
    numeric = [all(_numeric(r[j]) for r in rows) and bool(rows) for j in range(ncol)]
    pad = " " * indent

    def line(cells):
        return pad + "  ".join(c.rjust(w[j]) if numeric[j] else c.ljust(w[j]) for j, c in enumerate(cells))

    out = [line(headers), pad + "  ".join("-" * x for x in w)] + [line(r) for r in rows]
    return "\n".join(s.rstrip() for s in out)


def _numeric(s: str) -> bool:
    s = s.strip().rstrip("%")
    if s in ("-", ""):
        return s == "-"
    try:
        float(s)
        return True
    except ValueError:
        return False


def info(msg: str, *args) -> None:
    LOG.info(msg, *args)
