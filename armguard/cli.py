"""`armguard` command line. Subcommands import their stage lazily (the runtime never needs SymPy).

Bad input (a spec, a scenario, a thresholds file, a manifest, an output path) prints one line naming the
file, the field and the problem, and exits with status 2; compiler and cache problems (including a `CC`
that does not parse and an unusable `ARMGUARD_CACHE`) exit 3; a fault stop exits 4. Any other error prints
one line too (exit 1; set ARMGUARD_DEBUG=1 for the traceback).
"""

from __future__ import annotations

import argparse
import sys
import time


def _cmd_derive(args) -> int:
    from armguard.derive.pipeline import derive_robot
    from armguard.derive.spec import SHIPPED

    robots = args.robots or list(SHIPPED)
    if args.out and len(robots) != 1:
        from armguard.errors import InputError

        raise InputError(args.out, "--out", f"needs exactly one robot, got {len(robots)}")
    from armguard.console import LOG

    for r in robots:
        LOG.info(f"derive {r}: SymPy regressors -> base parameters -> CasADi -> C ...")
        derive_robot(r, out_dir=args.out if len(robots) == 1 else None, verbose=True)
    return 0


def _cmd_summary(args) -> int:
    from armguard.console import LOG, grid_table
    from armguard.runtime import load_model

    m = load_model(args.robot)
    LOG.info(f"{m.name}: n = {m.n}, {m.p} full -> {m.p_b} base parameters ({m.spec.convention} DH); values of "
             "the nominal spec (SI units: kg m, kg m^2, N m s/rad, N m)")
    rows = [[nm, f"{val:+.5f}", expr] for nm, expr, val in zip(m.base_param_names, m.manifest["base_expressions"],
                                                                m.nominal_base_params)]
    LOG.info(grid_table(["param", "value", "expression (full parameters)"], rows))
    return 0


def _cmd_urdf(args) -> int:
    from armguard.sim.urdf import cli as urdf_cli

    return urdf_cli(args.robot, args.out)


def _cmd_import(args) -> int:
    from armguard.derive.urdf.to_spec import cmd_import

    return cmd_import(args)


def _cmd_bench(args) -> int:
    if args.what == "report":
        from armguard.console import LOG
        from armguard.runtime.bench.pages import write_page

        page = write_page(args.out, args.page)
        LOG.info(f"bench report: wrote {page} from {args.out}")
        return 0
    from armguard.runtime.bench.run import run_bench

    return run_bench(args.what, args.out, quick=args.quick, dask=args.dask, workers=args.workers)


def version() -> str:
    """The installed package's version (package metadata), or 'unknown' when armguard is not installed."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as _v

    try:
        return _v("armguard")
    except PackageNotFoundError:
        return "unknown (not installed)"


def _verbosity(p: argparse.ArgumentParser, top: bool) -> None:
    """-q/--quiet and -v/--verbose, on the main parser and on every subcommand (`armguard -q run` and
    `armguard run -q` both work: the subcommand's copies default to SUPPRESS so they never reset the main one)."""
    d = {} if top else {"default": argparse.SUPPRESS}
    g = p.add_mutually_exclusive_group()
    g.add_argument("-q", "--quiet", action="store_true", help="warnings and errors only (no tables, no progress)",
                   **d)
    g.add_argument("-v", "--verbose", action="store_true", help="also debug lines", **d)


class _SubParsers(argparse._SubParsersAction):
    def add_parser(self, name, **kw):
        p = super().add_parser(name, **kw)
        _verbosity(p, top=False)
        return p


class _Version(argparse.Action):
    """--version, read from the package metadata only when asked (importlib.metadata costs ~30 ms at import,
    measured, on every command otherwise)."""

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"armguard {version()}")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="armguard", description=__doc__.splitlines()[0])
    ap.add_argument("--version", action=_Version, nargs=0, help="show the version and exit")
    _verbosity(ap, top=True)
    ap.register("action", "parsers", _SubParsers)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("derive", help="derive the model and write generated/<robot>/ (SymPy -> CasADi -> C)")
    p.add_argument("robots", nargs="*", help="shipped robot names or spec TOML paths (default: all shipped)")
    p.add_argument("--out", help="output folder (one robot only; default generated/<robot>)")
    p.set_defaults(func=_cmd_derive)
    p = sub.add_parser("summary", help="print a robot's base parameters with their true values")
    p.add_argument("robot", nargs="?", default="arm3")
    p.set_defaults(func=_cmd_summary)
    p = sub.add_parser("urdf", help="write the URDF of a robot spec")
    p.add_argument("robot")
    p.add_argument("-o", "--out", help="output file (default: stdout)")
    p.set_defaults(func=_cmd_urdf)
    p = sub.add_parser("import", help="convert a URDF (serial chain of revolute joints) into a robot spec TOML")
    p.add_argument("urdf", help="the URDF file")
    p.add_argument("--out", required=True, help="spec TOML to write")
    p.add_argument("--base", help="first link of the chain (default: the URDF's root)")
    p.add_argument("--tip", help="last link of the chain (default: where the single chain ends; joints below the "
                                 "tip are locked at q = 0 and merged)")
    p.add_argument("--snap", action="store_true", help="set angles within 1e-3 rad of a multiple of pi/2 to it")
    p.set_defaults(func=_cmd_import)
    p = sub.add_parser("bench", help="benchmarks, written to JSON")
    p.add_argument("what", choices=["kernels", "derive", "loop", "compile", "replay", "detection", "isolation", "ros2",
                                    "all", "report"],
                   help="a benchmark, `all` (every one but ros2), or `report` (the results page from --out)")
    p.add_argument("--out", default="bench/results", help="output file (.json) or folder (default bench/results, "
                                                         "ignored by git)")
    p.add_argument("--page", default="docs/results.md", help="`report`: the page to write (default docs/results.md)")
    p.add_argument("--quick", action="store_true", help="small subset (tests and CI)")
    p.add_argument("--dask", metavar="ADDRESS", help="run the detection benchmark on a dask.distributed cluster")
    p.add_argument("--workers", type=int, help="local worker processes (default: the cores)")
    p.set_defaults(func=_cmd_bench)
    try:
        from armguard.runtime.run_commands import add_run_commands
    except ImportError:
        add_run_commands = None
    if add_run_commands is not None:
        add_run_commands(sub)
    from armguard.runtime.ros2.commands import add_ros2_commands

    add_ros2_commands(sub)
    return ap


COMPILING = {"run", "calibrate", "summary", "demo", "bench"}    # commands that compile generated C


def _one_line(e: BaseException) -> str:
    text = str(e).strip() or type(e).__name__
    first, _, rest = text.partition("\n")
    return first + (" (...)" if rest.strip() else "")


def main(argv=None) -> int:
    import os

    from armguard.console import setup_logging
    from armguard.errors import InputError

    args = build_parser().parse_args(argv)
    setup_logging(quiet=args.quiet, verbose=args.verbose)
    try:
        if args.cmd in COMPILING:
            from armguard.validate import check_environment

            check_environment()
        return int(args.func(args) or 0)
    except InputError as e:
        print(f"armguard: error: {_one_line(e)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("armguard: interrupted", file=sys.stderr)
        return 130
    except Exception as e:   # stale generated code (2), compiler and cache problems (3), faults (4)
        code = getattr(e, "exit_code", None)
        if code is not None:
            # compiler diagnostics are multi-line on purpose: keep them
            print(f"armguard: error: {e if code == 3 else _one_line(e)}", file=sys.stderr)
            return code
        if os.environ.get("ARMGUARD_DEBUG"):
            raise
        if isinstance(e, OSError):
            where = f"{e.filename}: " if e.filename else ""
            print(f"armguard: error: {where}{e.strerror or e}", file=sys.stderr)
            return 2
        print(f"armguard: internal error: {type(e).__name__}: {_one_line(e)} (ARMGUARD_DEBUG=1 for the "
              "traceback; please report it)", file=sys.stderr)
        return 1


if __name__ == "__main__":
    t0 = time.perf_counter()
    sys.exit(main())
