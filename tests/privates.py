"""Count private-attribute accesses across modules in the installed armguard.* modules (tests excluded).

An access counts when a module reads or writes `obj._name` (one leading underscore, not a dunder) with obj not
`self` or `cls`, and `_name` is not defined in that module (as `self._name = ...`, a class attribute, a method,
a function or a module global): the name belongs to another module's object. `from m import _name` from another
armguard module counts too. Usage: python tests/privates.py [--list] [--by-module]
"""

from __future__ import annotations

import ast
import sys
from collections import Counter

import importgraph as IG


def _defined(tree) -> set[str]:
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)) and node.name.startswith("_"):
            out.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign, ast.AugAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for t in targets:
                for sub in ast.walk(t):
                    if isinstance(sub, ast.Attribute) and isinstance(sub.value, ast.Name) and sub.value.id in (
                            "self", "cls"):
                        out.add(sub.attr)
                    elif isinstance(sub, ast.Name):
                        out.add(sub.id)
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "setattr":
            if len(node.args) >= 2 and isinstance(node.args[1], ast.Constant) and isinstance(node.args[1].value, str):
                out.add(node.args[1].value)
    for node in ast.walk(tree):           # __slots__ names and dataclass-style fields
        if isinstance(node, ast.ClassDef):
            for st in node.body:
                if isinstance(st, ast.AnnAssign) and isinstance(st.target, ast.Name):
                    out.add(st.target.id)
    return {n for n in out if n.startswith("_")}


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def accesses(root=IG.ROOT) -> list[tuple[str, int, str]]:
    """(module, line, 'obj._name' or 'from m import _name') of every cross-module private access."""
    found = []
    for mod, f in IG.modules(root).items():
        tree = ast.parse(f.read_text(encoding="utf-8"), str(f))
        own = _defined(tree)
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and _private(node.attr):
                base = node.value
                if isinstance(base, ast.Name) and base.id in ("self", "cls"):
                    continue
                if node.attr in own:
                    continue
                found.append((mod, node.lineno, f"{ast.unparse(base)}.{node.attr}"))
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("armguard"):
                for a in node.names:
                    if _private(a.name):
                        found.append((mod, node.lineno, f"from {node.module} import {a.name}"))
    return found


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    acc = accesses()
    print(f"cross-module private accesses outside tests: {len(acc)}")
    if "--by-module" in argv:
        for mod, k in Counter(m for m, _, _ in acc).most_common():
            print(f"  {k:4d}  {mod}")
    if "--list" in argv:
        for mod, line, what in acc:
            print(f"  {mod}:{line}  {what}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
