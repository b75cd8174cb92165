"""The layer contract (tests/importgraph.py): the installed armguard.* modules import only their own layer and the
layers below, counting imports inside functions, and no two packages import each other (directly or round a
cycle). Both checkers (the ast counter and import-linter on a materialised tree) fail on a planted upward import.
"""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import importgraph as IG
import pytest


def test_the_tree_keeps_the_layers():
    g = IG.build()
    assert len(g.mods) > 90
    assert sum(e.where == "function" for e in g.edges) > 100      # imports inside functions are counted
    assert g.upward() == [], IG.report(g)
    assert g.package_cycles() == [], IG.report(g)


def test_module_map_is_what_python_imports():
    """Every file the map names is found by the import system under that name, at that file."""
    for name, f in IG.modules().items():
        spec = importlib.util.find_spec(name)
        assert spec is not None and Path(spec.origin).resolve() == f.resolve(), name


def _copy(tmp: Path) -> Path:
    root = tmp / "repo"
    root.mkdir()
    shutil.copy(IG.ROOT / "pyproject.toml", root / "pyproject.toml")
    for d in IG.package_dirs().values():
        shutil.copytree(d, root / d.name, ignore=shutil.ignore_patterns("__pycache__", "*.c", "*.json", "*.so"))
    return root


def _plant(root: Path, rel: str, line: str) -> None:
    p = root / rel
    p.write_text(p.read_text() + f"\n\ndef _planted():\n    {line}\n")


@pytest.mark.parametrize("rel, line, cycle", [   # an upward import closes a cycle here (the target imports down)
    ("runtime/model/compiled.py", "from armguard.runtime.simulation import loop  # noqa", True),
    ("derive/spec.py", "import armguard.runtime.control.monitor  # noqa", True),
])
def test_a_planted_upward_import_fails(tmp_path, rel, line, cycle):
    root = _copy(tmp_path)
    assert IG.build(root).upward() == []
    _plant(root, rel, line)
    g = IG.build(root)
    up = g.upward()
    assert len(up) == 1 and up[0].where == "function", IG.report(g)
    assert bool(g.package_cycles()) == cycle
    if shutil.which("lint-imports") is None and not Path(IG.sys.executable).with_name("lint-imports").exists():
        pytest.skip("import-linter not installed")
    assert IG.lint_imports(root) != 0


def test_import_linter_keeps_the_real_tree():
    if not Path(IG.sys.executable).with_name("lint-imports").exists():
        pytest.skip("import-linter not installed")
    assert IG.lint_imports() == 0
