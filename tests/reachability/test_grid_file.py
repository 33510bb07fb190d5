"""Grid files, command-line grids, cache names and the reach-derived default grid."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import InputError
from reachgrasp.reachability.grid import PRESETS, TWO_PI, GridSpec, preset
from reachgrasp.reachability.grid_default import reach_grid, robot_grid
from reachgrasp.reachability.grid_file import (
    grid_from_mapping,
    grid_key,
    grid_to_mapping,
    grid_with,
    load_grid,
    resolve_grid,
    save_grid,
)
from reachgrasp.robots.kinematics import forward_kinematics

_lo = st.floats(-2.0, 2.0).map(lambda v: round(v, 3))
_step = st.sampled_from([0.05, 0.1, 0.2, 0.25])
_cells = st.integers(1, 16)


@settings(max_examples=60, deadline=None)
@given(lo=st.lists(_lo, min_size=3, max_size=3), n=st.lists(st.integers(1, 12), min_size=3,
                                                            max_size=3),
       step=_step, angles=st.lists(_cells, min_size=3, max_size=3),
       yaw_partial=st.booleans())
def test_grid_file_round_trip(tmp_path_factory, lo, n, step, angles, yaw_partial):
    d = {a: {"min": lo[k], "max": lo[k] + n[k] * step, "step": step}
         for k, a in enumerate("xyz")}
    d["roll"] = {"periodic": True, "steps": angles[0]}
    d["pitch"] = {"periodic": True, "steps": angles[1]}
    d["yaw"] = {"min": -1.0, "max": 1.0, "steps": angles[2]} if yaw_partial else \
        {"periodic": True, "steps": angles[2]}
    spec = grid_from_mapping(d)
    assert spec.shape == (*n, angles[0], angles[1], angles[2])
    assert spec.periodic[3:5] == (True, True) and spec.periodic[5] is (not yaw_partial)
    p = tmp_path_factory.mktemp("g") / "grid.yaml"
    save_grid(spec, p)
    back = load_grid(p)
    assert back.shape == spec.shape and back.periodic == spec.periodic
    np.testing.assert_allclose(back.mins, spec.mins, atol=1e-12)
    np.testing.assert_allclose(back.steps, spec.steps, atol=1e-12)
    assert grid_key(back) == grid_key(spec)


def test_presets_are_unbound_and_keep_their_names():
    for name, spec in PRESETS.items():
        assert not spec.is_bound and grid_key(spec) == name
        assert grid_key(spec.bind("base_link", "tool0")) == name  # frames are not the grid
        assert resolve_grid(grid_from_mapping(grid_to_mapping(spec))) == spec
    other = grid_with(preset("fetch-paper"), step=0.2)
    assert grid_key(other).startswith("grid-") and other.shape[:3] == (6, 11, 10)


def test_command_line_overrides():
    g = grid_with(preset("test-coarse"), bounds=[-0.5, 0.5, -0.3, 0.3, 0.0, 0.4], step=0.1,
                  angles=[1, 2, 3])
    assert g.shape == (10, 6, 4, 1, 2, 3) and all(g.periodic[3:])
    np.testing.assert_allclose(g.steps[3:], TWO_PI / np.array([1, 2, 3]))
    for kw, match in (({"bounds": [0, 1]}, "--bounds needs 6"), ({"step": -1.0}, "positive"),
                      ({"angles": [2, 0, 2]}, "--angles")):
        with pytest.raises(InputError, match=match):
            grid_with(preset("test-coarse"), **kw)


_OK = {"min": 0, "max": 1, "step": 0.5}


@pytest.mark.parametrize(("d", "match"), [
    ({"x": _OK}, "needs axis 'y'"),
    ({"x": {"min": 0, "max": 1}, "y": _OK, "z": _OK}, "exactly one of 'step' and 'steps'"),
    ({"x": {"min": 1, "max": 0, "step": 0.1}, "y": _OK, "z": _OK}, "max > min"),
    ({"x": {"periodic": True, "steps": 3}, "y": _OK, "z": _OK}, "only angle axes"),
    ({"x": _OK, "y": _OK, "z": _OK, "w": _OK}, "unknown keys w"),
    ({"x": _OK, "y": _OK, "z": {"min": 0, "max": 1, "steps": 0}}, "integer >= 1"),
])
def test_bad_grid_mappings(d, match):
    with pytest.raises(InputError, match=match):
        grid_from_mapping(d)


def test_periodic_axis_must_divide_a_turn():
    d = {a: {"min": 0, "max": 1, "step": 0.5} for a in "xyz"}
    with pytest.raises(InputError, match="must divide 2 pi"):
        grid_from_mapping({**d, "yaw": {"periodic": True, "step": 1.0}})
    with pytest.raises(InputError, match="span one turn"):
        grid_from_mapping({**d, "yaw": {"periodic": True, "steps": 4, "max": 1.0}})
    with pytest.raises(InputError, match="unknown grid 'fetch-tiny'"):
        resolve_grid("fetch-tiny")


def test_reach_grid_covers_the_reach(fetch):
    g = reach_grid(fetch, samples=4000)
    assert not g.is_bound and g.x_step == 0.1 and g.shape[3:] == (2, 8, 8)
    rng = np.random.default_rng(5)
    Q = fetch.model.random_configurations(2000, rng)
    p = forward_kinematics(fetch.model, Q[~fetch.collision.in_collision(Q)])[:, :3, 3]
    inside = np.all((p >= g.mins[:3]) & (p < g.maxs[:3]), axis=1)
    assert inside.mean() > 0.999
    assert g.z_min >= -0.2  # the floor fixture removes poses below it
    assert robot_grid(fetch) == preset("fetch-paper")  # the robot file's grid
    assert robot_grid(fetch, bounds=[0, 1, 0, 1, 0, 1]).shape[:3] == (10, 10, 10)
    assert isinstance(robot_grid(fetch, "test-coarse"), GridSpec)
