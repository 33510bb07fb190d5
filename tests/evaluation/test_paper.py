"""The paper study's configuration and scene choice (no planning)."""

from __future__ import annotations

import pytest

from reachgrasp.errors import InputError
from reachgrasp.evaluation.paper import PaperConfig, study_scenes
from reachgrasp.workspace.scene import bundled_scenes


@pytest.mark.parametrize("robot", ["fetch", "staubli_barrett"])
def test_study_scenes_spread_over_the_objects(robot):
    every = [s for s in bundled_scenes() if s.startswith(robot + "/")
             and not s.endswith("/crowded")]
    four = study_scenes(robot, 4)
    assert len(set(four)) == 4 and set(four) <= set(every)
    assert {s.split("/")[1].split("_")[0] for s in four} == {"bleach", "mustard", "pringles",
                                                             "shaving"}
    assert study_scenes(robot, 100) == every and study_scenes(robot, 0) == []


def test_config_defaults_follow_the_paper():
    cfg = PaperConfig()
    assert cfg.trials("fetch") == 3 and cfg.trials("staubli_barrett") == 5
    assert ("SA-Ours+obstacles", 10000) in cfg.crowded_runs
    assert {("SA-C&P", 10000), ("SA-C&P", 40000)} <= set(cfg.crowded_runs)
    assert cfg.fig4_scenes == cfg.vb_scenes == 36
    q = PaperConfig.quick_config(robots=("fetch",))
    assert q.quick and q.robots == ("fetch",) and q.fig4_scenes < cfg.fig4_scenes


@pytest.mark.parametrize("over, msg", [({"robots": ("ur5",)}, "unknown robot 'ur5'"),
                                       ({"vb_methods": ("SA-X",)}, "unknown method 'SA-X'"),
                                       ({"fig4_steps": (0,)}, "at least 1"),
                                       ({"vb_scenes": -1}, "not be negative")])
def test_bad_configs_are_refused(over, msg):
    with pytest.raises(InputError, match=msg):
        PaperConfig(**over)
