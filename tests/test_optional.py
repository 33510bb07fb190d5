"""Optional dependencies: the planning core runs without them, and their absence is a
one-line error naming the extra to install."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from reachgrasp.cli import main
from reachgrasp.optional import EXTRAS, MissingDependency, require

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"
#: the optional modules, blocked as if not installed
BLOCKED = ("mujoco", "vhacdx", "ompl", "viser", "starlette", "uvicorn", "ray")


def _requirement_names(reqs: list[str]) -> set[str]:
    return {r.split("[")[0].split(">")[0].split("<")[0].split("=")[0].strip().lower()
            for r in reqs}


def test_the_core_install_leaves_out_every_optional_package():
    meta = tomllib.loads(PYPROJECT.read_text())["project"]
    core = _requirement_names(meta["dependencies"])
    extras = meta["optional-dependencies"]
    assert not core & set(EXTRAS), core & set(EXTRAS)
    for module, extra in EXTRAS.items():
        assert module in _requirement_names(extras[extra]), (module, extra)
    everything = extras["all"][0].split("[")[1].rstrip("]").split(",")
    assert set(everything) == set(EXTRAS.values())
    assert "reachgrasp[all]" in extras["test"]


def test_a_missing_package_names_its_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ompl", None)
    with pytest.raises(MissingDependency, match=r"motion planning needs the Python package "
                       r"'ompl', which is not installed: pip install 'reachgrasp\[motion\]'"):
        require("ompl.base", "motion planning")
    assert require("json", "anything").dumps([1]) == "[1]"


def test_serve_without_uvicorn_is_a_one_line_error(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "uvicorn", None)
    assert main(["serve", "--robot", "fetch"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "pip install 'reachgrasp[service]'" in err, err


def test_planning_runs_without_the_optional_packages(tmp_path):
    """A bare plan and a scene plan in a process where every optional package is missing."""
    code = (f"import sys\nfor m in {BLOCKED!r}: sys.modules[m] = None\n"
            "from reachgrasp.cli import main\n"
            "assert main(['plan', '--hand', 'barrett', '--object', 'sphere:0.04', '--steps',"
            " '300', '--quiet', '-o', 'bare.json']) == 0\n"
            "import reachgrasp as rg\n"
            "ps = rg.prepare(rg.load_scene('fetch/crowded'),"
            " rg.load_map('fetch', grid='test-coarse', progress=False))\n"
            "assert len(rg.plan_scene(ps, steps=300).grasps) > 0\n"
            f"assert not [m for m in {BLOCKED!r} if sys.modules.get(m) is not None]\n")
    subprocess.run([sys.executable, "-c", code], cwd=tmp_path, check=True, timeout=600)
    assert (tmp_path / "bare.json").is_file()
