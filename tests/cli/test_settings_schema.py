"""One settings schema: the CLI options, the service's request parser and PlannerConfig
accept exactly the ranges of ``grasping.limits.LIMITS``."""

from __future__ import annotations

import pytest

from reachgrasp.cli import main
from reachgrasp.errors import InputError
from reachgrasp.grasping.limits import LIMITS
from reachgrasp.grasping.planner import PlannerConfig
from reachgrasp.service.schema import CONFIG_FIELDS, parse_plan, plan_body

INT_FIELDS = [(k, n) for k, n in CONFIG_FIELDS.items() if n in LIMITS]
OPTION = {"best_size": "--best"}


@pytest.mark.parametrize("key, name", INT_FIELDS)
def test_the_three_places_share_the_upper_limit(key, name, capsys):
    lo, hi = LIMITS[name]
    with pytest.raises(InputError, match=f"above the limit {hi:,}"):
        PlannerConfig(**{name: hi + 1})
    with pytest.raises(InputError, match=f"'{key}' {hi + 1:,} is above the limit {hi:,}"):
        parse_plan({"scene": "x", "restarts": 0, key: hi + 1})
    opt = OPTION.get(name, "--" + name)
    assert main(["plan", "--object", "sphere:0.03", opt, str(hi + 1), "-o", "/tmp/x.json"]) == 2
    assert f"above the limit {hi:,}" in capsys.readouterr().err


@pytest.mark.parametrize("key, name", INT_FIELDS)
def test_the_lower_limit_is_shared(key, name):
    lo, _ = LIMITS[name]
    with pytest.raises(InputError, match=f"'{key}' must be at least {lo:,}"):
        parse_plan({"scene": "x", key: lo - 1})


def test_plan_body_round_trips_a_config():
    cfg = PlannerConfig(steps=1234, seed=7, best_size=5, candidates=40, restarts=2,
                        approach_retry=True, volume=True)
    req = parse_plan(plan_body("fetch/crowded", cfg, "verified", "reachability", embed=False))
    for name in CONFIG_FIELDS.values():
        assert getattr(req.config, name) == getattr(cfg, name), name
    assert (req.select, req.energy, req.embed) == ("verified", "reachability", False)
