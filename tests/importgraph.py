"""The import graph of the installed `armguard.*` names over the real files, and its layer contract.

pyproject's package-dir mapping installs derive/ as armguard.derive, runtime/ as armguard.runtime, and so on;
a tool that walks the armguard/ folder (grimp, hence import-linter) sees only armguard/*.py. This module reads
the mapping from pyproject.toml and parses every module's file with `ast`, counting every import: at module
level, inside functions, and under `if TYPE_CHECKING` (reported apart: they never run).

The layers, lowest first (a module may import its own layer and the layers below it, never above):

  0 base        armguard (the package, errors, fileio, paths, console), armguard.robots, armguard.scenarios
  1 spec        armguard.derive.spec, armguard.validate, armguard.sim.kinematics (numpy DH kinematics of a spec)
  2 derive      armguard.derive (the rest), armguard.generated
  3 model       armguard.runtime.model, armguard.runtime.native (the hand-written C), armguard.runtime (the package)
  4 control     armguard.runtime.control (controllers, the monitor and its detectors)
  5 scenario    armguard.runtime.scenarios, armguard.sim
  6 loop        armguard.runtime.simulation
  7 evaluation  armguard.runtime.bench, armguard.runtime.logs (replay of recorded runs)
  8 experiments armguard.runtime.experiments (the paper's experiments and the demo, on the benchmark's parts)
  9 cli         armguard.cli, armguard.__main__, armguard.runtime.run_commands, armguard.runtime.logs.commands

Usage:
  python tests/importgraph.py            the counts: upward edges and package cycles (exit 1 on either)
  python tests/importgraph.py lint       the counts, then import-linter's contracts (`linter_config`) on a
                                         materialised copy of the installed tree (`make lint`)
  python tests/importgraph.py tree DIR   materialise the installed armguard/ tree under DIR (copies of the .py
                                         files): what a folder-walking tool (grimp) can read
"""

from __future__ import annotations

import ast
import os
import shutil
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

LAYERS = ["base", "spec", "derive", "model", "control", "scenario", "loop", "evaluation", "experiments", "cli"]
# module-name prefix -> layer; the longest prefix that matches a module decides
PREFIX = {
    "armguard": "base", "armguard.robots": "base", "armguard.scenarios": "base",
    "armguard.derive.spec": "spec", "armguard.validate": "spec",
    "armguard.derive": "derive", "armguard.generated": "derive",
    "armguard.runtime": "model", "armguard.runtime.model": "model", "armguard.runtime.native": "model",
    "armguard.runtime.control": "control",
    "armguard.sim.kinematics": "spec",
    "armguard.runtime.scenarios": "scenario", "armguard.sim": "scenario",
    "armguard.runtime.simulation": "loop",
    "armguard.runtime.bench": "evaluation", "armguard.runtime.logs": "evaluation",
    "armguard.runtime.experiments": "experiments",
    "armguard.cli": "cli", "armguard.__main__": "cli", "armguard.runtime.run_commands": "cli",
    "armguard.runtime.calibrate_command": "cli",
    "armguard.runtime.logs.commands": "cli", "armguard.runtime.logs.study": "cli",
    "armguard.derive.urdf": "spec",
    "armguard.runtime.ros2": "evaluation", "armguard.runtime.ros2.commands": "cli",
}


def package_dirs(root: Path = ROOT) -> dict[str, Path]:
    """armguard.* package -> its folder, from pyproject's [tool.setuptools.package-dir]."""
    cfg = tomllib.loads((root / "pyproject.toml").read_text())
    return {pkg: root / d for pkg, d in cfg["tool"]["setuptools"]["package-dir"].items()}


def modules(root: Path = ROOT) -> dict[str, Path]:
    """Every installed module name -> its file (subpackages of a mapped folder included)."""
    out = {}
    for pkg, d in package_dirs(root).items():
        for f in sorted(d.rglob("*.py")):
            rel = f.relative_to(d).with_suffix("")
            parts = [p for p in rel.parts if p != "__init__"]
            if any(p.startswith(".") or p == "__pycache__" for p in rel.parts):
                continue
            name = ".".join([pkg] + parts)
            if name in out or (pkg != "armguard" and not (d / "__init__.py").exists()):
                continue
            # a folder mapped to its own package name is that package's, not armguard/'s subfolder
            out[name] = f
    # armguard/ holds only its own modules: mapped packages are not its subfolders
    return out


def layer_of(name: str) -> str:
    best = max((p for p in PREFIX if name == p or name.startswith(p + ".")), key=len)
    return PREFIX[best]


@dataclass
class Edge:
    src: str
    dst: str
    line: int
    where: str            # "module", "function" or "type-checking"


@dataclass
class Graph:
    mods: dict[str, Path]
    edges: list[Edge] = field(default_factory=list)

    def upward(self) -> list[Edge]:
        """Edges that run (not type-checking only) from a layer to a higher one."""
        return [e for e in self.edges if e.where != "type-checking"
                and LAYERS.index(layer_of(e.dst)) > LAYERS.index(layer_of(e.src))]

    def package_cycles(self) -> list[list[str]]:
        """Strongly connected sets (more than one package) of the package graph: a package is a module's
        parent package (a package's own __init__ counts as itself), edges as in `upward`."""
        pkg = {m: (m if self.mods[m].name == "__init__.py" else m.rsplit(".", 1)[0]) for m in self.mods}
        adj: dict[str, set] = {p: set() for p in pkg.values()}
        for e in self.edges:
            if e.where == "type-checking":
                continue
            a, b = pkg[e.src], pkg[e.dst]
            if a != b and not b.startswith(a + ".") and not a.startswith(b + "."):
                adj[a].add(b)
        return [sorted(c) for c in _sccs(adj) if len(c) > 1]


def _sccs(adj: dict[str, set]) -> list[list[str]]:
    """Tarjan's strongly connected components (iterative)."""
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]
    for v0 in adj:
        if v0 in index:
            continue
        work = [(v0, iter(sorted(adj[v0])))]
        index[v0] = low[v0] = counter[0]
        counter[0] += 1
        stack.append(v0)
        on.add(v0)
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(adj[w]))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    out.append(comp)
    return out


def _is_type_checking(test) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree, name: str, is_pkg: bool) -> list[tuple]:
    """(imported module, line, where, imported name or None) of every import in a module's tree; where is
    "module", "function" (inside a function or lambda body) or "type-checking" (under `if TYPE_CHECKING`)."""
    found = []

    def record(node, where):
        if isinstance(node, ast.Import):
            found.extend((a.name, node.lineno, where, None) for a in node.names)
            return
        base = node.module or ""
        if node.level:                               # relative: from the module's package upwards
            parts = name.split(".") if is_pkg else name.split(".")[:-1]
            parts = parts[:len(parts) - node.level + 1]
            base = ".".join(parts + ([base] if base else []))
        found.extend((base, node.lineno, where, a.name) for a in node.names)

    def visit(node, where):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                record(child, where)
            elif isinstance(child, ast.If) and _is_type_checking(child.test):
                for sub in child.body:
                    visit(ast.Module(body=[sub], type_ignores=[]), "type-checking")
                for sub in child.orelse:
                    visit(ast.Module(body=[sub], type_ignores=[]), where)
            elif isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                visit(child, "function" if where == "module" else where)
            else:
                visit(child, where)

    visit(tree, "module")
    return found


def build(root: Path = ROOT) -> Graph:
    mods = modules(root)
    g = Graph(mods)
    for name, f in mods.items():
        tree = ast.parse(f.read_text(encoding="utf-8"), str(f))
        for mod, line, where, attr in _imports(tree, name, f.name == "__init__.py"):
            target = f"{mod}.{attr}" if attr and f"{mod}.{attr}" in mods else mod
            while target and target not in mods:
                target = target.rpartition(".")[0]
            if target and target.startswith("armguard") and target != name:
                g.edges.append(Edge(name, target, line, where))
    return g


def materialise(dst: Path, root: Path = ROOT) -> Path:
    """Copies of the modules' files laid out as installed (dst/armguard/derive/spec.py, ...): a tree that a
    folder-walking tool (grimp) reads as the armguard package. Returns dst/armguard."""
    dst = Path(dst)
    if (dst / "armguard").exists():
        shutil.rmtree(dst / "armguard")
    for name, f in modules(root).items():
        parts = name.split(".")
        out = dst.joinpath(*parts, "__init__.py") if f.name == "__init__.py" else dst.joinpath(*parts[:-1],
                                                                                               parts[-1] + ".py")
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(f, out)
    return dst / "armguard"


def linter_config(root: Path = ROOT) -> str:
    """import-linter's contracts for LAYERS (an .importlinter file): per layer, a forbidden contract from its
    modules to every module of the layers above, each name taken as one module (as_packages: a package's
    __init__ and its submodules may sit in different layers), direct imports only (an indirect chain upward
    has a direct upward link, which its own layer's contract reports)."""
    by_layer: dict[str, list[str]] = {name: [] for name in LAYERS}
    for m in modules(root):
        by_layer[layer_of(m)].append(m)
    out = ["[importlinter]", "root_package = armguard", "include_external_packages = False", ""]
    for i, name in enumerate(LAYERS[:-1]):
        above = [m for hi in LAYERS[i + 1:] for m in sorted(by_layer[hi])]
        if not by_layer[name] or not above:
            continue
        out += [f"[importlinter:contract:{name}]", f"name = {name} imports nothing above it", "type = forbidden",
                "as_packages = False", "allow_indirect_imports = True", "source_modules ="]
        out += [f"    {m}" for m in sorted(by_layer[name])]
        out += ["forbidden_modules ="] + [f"    {m}" for m in above] + [""]
    return "\n".join(out)


def lint_imports(root: Path = ROOT) -> int:
    """import-linter on a materialised copy of the installed tree with `linter_config`; its exit status."""
    import subprocess
    import tempfile

    exe = Path(sys.executable).with_name("lint-imports")
    if not exe.exists():
        print("import-linter is not installed (pip install -e '.[dev]')", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="armguard-layers-") as tmp:
        materialise(Path(tmp), root)
        cfg = Path(tmp) / ".importlinter"
        cfg.write_text(linter_config(root))
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        env["PYTHONPATH"] = tmp
        return subprocess.run([str(exe), str(cfg), "--no-cache"], cwd=tmp, env=env).returncode


def report(g: Graph) -> str:
    up, cyc = g.upward(), g.package_cycles()
    where = {w: sum(e.where == w for e in g.edges) for w in ("module", "function", "type-checking")}
    lines = [f"{len(g.mods)} modules, {len(g.edges)} imports of armguard modules ({where['module']} at module level, "
             f"{where['function']} inside functions, {where['type-checking']} for type checking only)",
             f"upward edges: {len(up)}"]
    for e in up:
        lines.append(f"  {e.src} ({layer_of(e.src)}) -> {e.dst} ({layer_of(e.dst)})  line {e.line}, {e.where}")
    lines.append(f"package cycles: {len(cyc)}")
    for c in cyc:
        lines.append("  " + " <-> ".join(c))
    return "\n".join(lines)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["tree"]:
        print(materialise(Path(argv[1])))
        return 0
    if argv[:1] == ["lint"]:                  # `make lint`: both checkers
        g = build()
        print(report(g))
        rc = lint_imports()
        return max(rc, 1 if g.upward() or g.package_cycles() else 0)
    g = build()
    print(report(g))
    return 1 if g.upward() or g.package_cycles() else 0


if __name__ == "__main__":
    sys.exit(main())
