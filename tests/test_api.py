"""The flat public API: ``import reachgrasp as rg`` gives the entry points, lazily."""

from __future__ import annotations

import ast
import importlib
import inspect
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import reachgrasp as rg

FACADE = Path(rg.__file__)
#: the entry points whose docstring carries a runnable ``Example::``
ENTRY_POINTS = ["load_robot", "load_scene", "prepare", "plan_scene", "plan_grasps", "load_hand",
                "load_object", "load_map", "Picker", "PlannerConfig"]


def _example(obj) -> str:
    """The indented block after ``Example::`` in ``obj``'s docstring."""
    doc = inspect.getdoc(obj) or ""
    assert "Example::" in doc, f"{obj.__qualname__}'s docstring has no 'Example::'"
    lines = doc.split("Example::", 1)[1].splitlines()[1:]
    block = []
    for line in lines:
        if line.strip() and not line.startswith(" "):
            break
        block.append(line)
    return textwrap.dedent("\n".join(block)).strip()


def test_import_is_cheap_and_lazy():
    """``import reachgrasp`` loads none of the heavy dependencies beyond numba, whose kernel
    cache it configures (the CLI's fast start and ``plan --server`` rely on it); the first
    use of a name loads its module. Run as a user would, without a NUMBA_CACHE_DIR."""
    code = ("import sys, reachgrasp as rg\n"
            "heavy = [m for m in ('trimesh', 'mujoco', 'ompl', 'viser', 'uvicorn', 'lxml')\n"
            "         if m in sys.modules]\n"
            "assert not heavy, heavy\n"
            "assert 'reachgrasp.workspace' not in sys.modules\n"
            "assert not [m for m in sys.modules if m.startswith('reachgrasp.') and\n"
            "            m.split('.')[1] in ('geometry', 'robots', 'grasping')]\n"
            "rg.load_scene\n"
            "assert 'reachgrasp.workspace.scene' in sys.modules\n")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60, env=env)


def test_every_name_is_its_home_modules_object():
    for name, module in rg._EXPORTS.items():
        assert getattr(rg, name) is getattr(importlib.import_module(module), name), name
    assert set(rg.__all__) == {"__version__", *rg._EXPORTS}
    assert set(rg._EXPORTS) <= set(dir(rg))


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'plan_scenes'"):
        rg.plan_scenes  # noqa: B018


def test_the_type_checking_imports_are_the_name_table():
    """Type checkers see the same names, from the same modules, as the lazy table gives."""
    tree = ast.parse(FACADE.read_text())
    seen = {}
    runtime = []
    for stmt in tree.body:
        if isinstance(stmt, ast.If) and getattr(stmt.test, "id", None) == "TYPE_CHECKING":
            for imp in stmt.body:
                assert isinstance(imp, ast.ImportFrom) and imp.module
                seen.update({a.name: imp.module for a in imp.names})
        elif isinstance(stmt, (ast.Import, ast.ImportFrom)):
            runtime.append(stmt)
    assert seen == rg._EXPORTS
    # at run time the facade imports only the standard library and the core's jit cache
    mods = {m.module if isinstance(m, ast.ImportFrom) else m.names[0].name for m in runtime}
    assert {m for m in mods if m and m.startswith("reachgrasp")} == {"reachgrasp._jit_cache"}


@pytest.mark.parametrize("name", sorted(rg._EXPORTS))
def test_every_name_has_a_docstring(name):
    assert len((inspect.getdoc(getattr(rg, name)) or "").strip()) > 20, name


@pytest.mark.parametrize("name", ENTRY_POINTS)
def test_every_entry_point_has_an_example_that_uses_the_facade(name):
    code = _example(getattr(rg, name))
    assert "import reachgrasp as rg" in code and f"rg.{name}" in code, code


@pytest.mark.parametrize("name", ENTRY_POINTS)
def test_the_examples_run(name, tmp_path, monkeypatch):
    """Each docstring example runs as written (in a temporary folder)."""
    monkeypatch.chdir(tmp_path)
    exec(compile(_example(getattr(rg, name)), f"<{name} example>", "exec"), {})


def test_load_map_refuses_a_grid_with_a_file_and_a_missing_file(tmp_path):
    from reachgrasp.errors import FileFormatError, InputError

    with pytest.raises(InputError, match="a grid is given with a robot, not with a .reach"):
        rg.load_map(tmp_path / "m.reach", grid="test-coarse")
    with pytest.raises(FileFormatError, match="not found"):
        rg.load_map(tmp_path / "m.reach")
