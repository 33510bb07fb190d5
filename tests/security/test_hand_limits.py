"""A hand whose prismatic fingers only reach negative positions is refused in one line
(it used to plan with 0% force closure and no word)."""

from __future__ import annotations

from importlib import resources

import pytest

from reachgrasp.cli import main
from reachgrasp.errors import ModelError
from reachgrasp.grasping.hands import load_hand


def _gripper(tmp_path, limits, default):
    src = (resources.files("reachgrasp.grasping") / "hands" / "fetch_gripper.yaml").read_text()
    text = src.replace("limits: [0.0, 0.05], default: 0.05",
                       f"limits: [{limits[0]}, {limits[1]}], default: {default}")
    assert text != src
    p = tmp_path / "g.yaml"
    p.write_text(text)
    return p


def test_all_negative_finger_limits_are_refused(tmp_path, capsys):
    p = _gripper(tmp_path, (-0.05, -0.01), -0.02)
    with pytest.raises(ModelError, match="only to negative positions"):
        load_hand(str(p))
    assert main(["plan", "--hand", str(p), "--object", "cylinder:0.03:0.15", "--steps", "50",
                 "-o", str(tmp_path / "g.json")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "dof 'fingers'" in err[0]
    assert not (tmp_path / "g.json").exists()


def test_finger_limits_from_zero_are_accepted(tmp_path):
    h = load_hand(str(_gripper(tmp_path, (0.0, 0.04), 0.04)))
    assert h.dof_limits.tolist() == [[0.0, 0.04]]
