"""The whole derivation chain for one robot: spec -> regressors -> base parameters -> C + manifest.

`derive_robot("panda")` writes generated/panda/model.c and generated/panda/manifest.json (or into
`out_dir`). A user spec (any spec that is not robots/<name>.toml) goes beside its file, to
`<spec stem>.generated/` (spec.generated_dir_for), never into the shipped generated/.

Both files are written into a staging folder beside the target, which then replaces the target folder in
one atomic exchange (fileio.staged_dir), so a derive killed at any point leaves the old pair or the new pair,
never a new model.c beside an old manifest. The target folder is checked (a folder holding nothing but a
previous derive's files, or new) before any SymPy work starts.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import casadi as ca
import sympy as sp

from armguard.derive.base import FIT_BOUND, K_DECIMALS, base_parameters
from armguard.derive.emit import (
    FORMAT,
    derive_source_hash,
    input_hash,
    sx_functions,
)
from armguard.derive.regressor import COULOMB_VELOCITY, derive
from armguard.derive.spec import RobotSpec, generated_dir_for, load_spec
from armguard.fileio import Locked, staged_dir
from armguard.validate import check_out_dir

DERIVE_FILES = {"model.c", "manifest.json"}


def _shape(f: ca.Function, i: int, out: bool):
    sp_ = f.sparsity_out(i) if out else f.sparsity_in(i)
    return [sp_.size1(), sp_.size2()]


def _signature(f: ca.Function) -> dict:
    return {
        "name": f.name(),
        "inputs": [{"name": f.name_in(i), "shape": _shape(f, i, False)} for i in range(f.n_in())],
        "outputs": [{"name": f.name_out(i), "shape": _shape(f, i, True)} for i in range(f.n_out())],
        "n_instructions": int(f.n_instructions()),
        "n_nodes": int(f.n_nodes()),
    }


def _header(spec: RobotSpec, h: str, sigs: list[dict]) -> str:
    lines = [
        f"/* armguard generated model for robot '{spec.name}' (n = {spec.n}) -- DO NOT EDIT.",
        f" * Made by `armguard derive {spec.name}` (make derive) from {Path(spec.path).name}.",
        f" * input hash (sha256 of spec + derivation source): {h}",
        f" * spec sha256: {spec.sha256}",
        " * Convention: CasADi calling convention, f(const double** arg, double** res, long long* iw,",
        " * double* w, int mem); matrices dense column-major; units SI (rad, rad/s, N m).",
        " * Argument order:",
    ]
    for s in sigs:
        ins = ", ".join(f"{a['name']}[{a['shape'][0]}x{a['shape'][1]}]" for a in s["inputs"])
        outs = ", ".join(f"{a['name']}[{a['shape'][0]}x{a['shape'][1]}]" for a in s["outputs"])
        lines.append(f" *   {s['name']}({ins}) -> ({outs})")
    lines.append(" */")
    return "\n".join(lines) + "\n"


def write_derived(out: Path, files: dict[str, str]) -> Path:
    """Write {name: text} as the folder `out`: staged beside it, then swapped in whole (old or new, never mixed).

    A second derive writing the same folder at the same time is refused (InputError, exit 2)."""
    from armguard.errors import InputError

    try:
        with staged_dir(out) as tmp:
            for name, text in files.items():
                (tmp / name).write_text(text, encoding="utf-8")
                (tmp / name).chmod(0o644)
    except Locked as e:
        raise InputError(out, "--out", f"another derive (pid {e.pid}) is writing this folder") from None
    return out


def derive_robot(robot, out_dir: Path | None = None, verbose: bool = False, timings: dict | None = None) -> dict:
    """Run the chain for `robot` (name or spec path); returns the manifest dict it wrote.

    The manifest holds nothing that changes from one derive, or one host, to the next (a clean re-derive is
    byte-identical, no git diff; docs/derivation.md): K_d is on a 1e-10 grid, and the fit of the base
    parameters is written as the bound it was checked against (`base_fit_bound`), not as the round-off-dependent
    residual. The stage times (s) go into `timings` when given (`armguard bench derive` writes them to
    bench/derive.json). verbose: one info line on the "armguard" logger."""
    t0 = time.perf_counter()
    spec = load_spec(robot)
    out = Path(out_dir) if out_dir else generated_dir_for(spec, for_write=True)
    check_out_dir(out, "--out", allowed=DERIVE_FILES)
    d = derive(spec)
    t1 = time.perf_counter()
    bp = base_parameters(d)
    t2 = time.perf_counter()
    funcs = sx_functions(d, bp)
    t3 = time.perf_counter()
    sigs = [_signature(f) for f in funcs]
    cg = ca.CodeGenerator("model.c", {"with_header": False, "verbose": False})
    for f in funcs:
        cg.add(f)
    h = input_hash(spec)
    source = _header(spec, h, sigs) + cg.dump()
    t4 = time.perf_counter()
    manifest = {
        "format": FORMAT,
        "robot": spec.name,
        "n": spec.n,
        "convention": spec.convention,
        "spec_file": Path(spec.path).name,
        "hashes": {"input": h, "spec_sha256": spec.sha256, "derive_source_sha256": derive_source_hash()},
        "param_names": spec.param_names(),
        "base_param_names": list(bp.names),
        "base_index": list(bp.base_idx),
        "dependent_index": list(bp.dep_idx),
        "dependent_names": [spec.param_names()[i] for i in bp.dep_idx],
        "K_d": bp.K_d.tolist(),
        "base_expressions": list(bp.expressions),
        "K_d_decimals": K_DECIMALS,
        "base_fit_bound": FIT_BOUND,
        "coulomb_velocity": COULOMB_VELOCITY,
        "functions": sigs,
        "versions": {"sympy": sp.__version__, "casadi": ca.__version__},
    }
    if timings is not None:
        timings.update({"regressors": t1 - t0, "base_params": t2 - t1, "casadi": t3 - t2, "codegen": t4 - t3,
                        "total": t4 - t0, **{f"sympy_{k}": v for k, v in d.timings.items()}})
    write_derived(out, {"model.c": source, "manifest.json": json.dumps(manifest, indent=1) + "\n"})
    if verbose:
        from armguard.console import LOG

        LOG.info(f"{spec.name}: n={spec.n}, {len(spec.param_names())} full -> {len(bp.names)} base parameters, "
              f"{len(d.prog.assigns)} SymPy assignments, derive {t4 - t0:.2f} s -> {out}")
    return manifest
