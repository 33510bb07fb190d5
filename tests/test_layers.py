"""The package's layers: data flows one way, lower layers never import higher ones.

The order is written once, here (and in the README's layer table)::

    core (errors, transforms) <- geometry <- robots <- reachability <- grasping <- workspace
      <- {motion, physics} <- picking <- evaluation <- {service, viewers} <- cli

Packages on one level do not import each other. ``grasping`` is GraspIt's scope (hand,
object, obstacles, energies): it imports neither ``robots`` nor ``reachability``.

The one exception is the facade, ``reachgrasp/__init__.py``: its re-exports of the public
entry points are loaded lazily (a module ``__getattr__`` over a name table) and imported for
type checkers only under ``if TYPE_CHECKING:``, so those imports are not counted here;
``tests/test_api.py`` checks that the facade imports nothing else at run time.
"""

from __future__ import annotations

import ast
from pathlib import Path

import reachgrasp

ROOT = Path(reachgrasp.__file__).parent
LAYERS: list[tuple[str, ...]] = [
    ("core",), ("geometry",), ("robots",), ("reachability",), ("grasping",), ("workspace",),
    ("motion", "physics"), ("picking",), ("evaluation",), ("service", "viewers"), ("cli",)]
FORBIDDEN = {"grasping": {"robots", "reachability"}}


def _level(pkg: str) -> int:
    for i, names in enumerate(LAYERS):
        if pkg in names:
            return i
    raise AssertionError(f"package '{pkg}' is not in the layer list of tests/test_layers.py")


def _package(module_path: Path) -> str:
    rel = module_path.relative_to(ROOT)
    if rel.parts == ("__main__.py",):
        return "cli"  # ``python -m reachgrasp`` is the command line
    return rel.parts[0] if len(rel.parts) > 1 else "core"


def _type_checking_only(tree: ast.Module) -> set[int]:
    """ids of the import nodes under a module-level ``if TYPE_CHECKING:``."""
    out = set()
    for stmt in tree.body:
        if isinstance(stmt, ast.If) and isinstance(stmt.test, ast.Name) \
                and stmt.test.id == "TYPE_CHECKING":
            out |= {id(n) for s in stmt.body for n in ast.walk(s)}
    return out


def _imports(path: Path) -> set[str]:
    """The reachgrasp packages a module imports (anywhere in it, lazily or not; in the
    facade ``reachgrasp/__init__.py``, its type-checking-only re-exports aside)."""
    out = set()
    tree = ast.parse(path.read_text(), str(path))
    skip = _type_checking_only(tree) if path == ROOT / "__init__.py" else set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        for n in names:
            parts = n.split(".")
            if parts[0] == "reachgrasp" and len(parts) > 1:
                sub = parts[1]
                out.add(sub if (ROOT / sub).is_dir() else "core")
    return out


def test_every_package_has_a_layer():
    for d in ROOT.iterdir():
        if d.is_dir() and (d / "__init__.py").exists():
            _level(d.name)


def test_lower_layers_never_import_higher_ones():
    bad = []
    for path in sorted(ROOT.rglob("*.py")):
        pkg = _package(path)
        for dep in _imports(path):
            if dep == pkg:
                continue
            if _level(dep) > _level(pkg) or (_level(dep) == _level(pkg)) \
                    or dep in FORBIDDEN.get(pkg, set()):
                bad.append(f"{path.relative_to(ROOT)} imports reachgrasp.{dep}")
    assert not bad, "layer violations:\n" + "\n".join(bad)


def test_the_rule_catches_an_upward_import(tmp_path):
    """The checker itself: an upward import is reported."""
    f = tmp_path / "x.py"
    f.write_text("def f():\n    from reachgrasp.workspace.scene import load_scene\n")
    assert _imports(f) == {"workspace"}
    assert _level("workspace") > _level("grasping")


def test_only_the_facade_may_import_for_type_checking_alone(tmp_path):
    """A ``TYPE_CHECKING`` import anywhere but in ``reachgrasp/__init__.py`` still counts."""
    f = tmp_path / "x.py"
    f.write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                 "    from reachgrasp.workspace.scene import Scene\n")
    assert _imports(f) == {"workspace"}
    assert "workspace" not in _imports(ROOT / "__init__.py")
