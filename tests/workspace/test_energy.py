"""The reachability-aware energy (SA-Ours): the paper's rule, compiled and Python."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.grasping.contacts import VirtualContactGeometry
from reachgrasp.grasping.search_state import PlanningContext, SearchState
from reachgrasp.transforms import pose_from_xyz_rpy
from reachgrasp.workspace.energy import ReachabilityEnergy, SceneBinding


def _state(pose_world, P, C):
    ctx = PlanningContext(hand=None, obj=None, world=None, object_pose_world=pose_world)
    return SearchState(np.zeros(7), np.eye(4), np.zeros(1), np.zeros(1), None, ctx,
                       terms={"potential": P, "contact": C})


@settings(max_examples=40, deadline=None)
@given(st.floats(0.1, 1.1), st.floats(-0.6, 0.6), st.floats(0.1, 1.0),
       st.floats(-1.5, 0.5), st.floats(10, 200))
def test_energy_is_the_papers_piecewise_rule(prepared, x, y, z, P, C):
    e = ReachabilityEnergy(prepared.field(), prepared.hand_to_link, offset=0.0)
    T = pose_from_xyz_rpy(np.array([x, y, z]), np.array([0.3, 0.2, -0.4]))
    R = float(prepared.field().value((T @ prepared.hand_to_link)[None])[0])
    shifted = ReachabilityEnergy(prepared.field(), prepared.hand_to_link, offset=0.5)
    assert shifted.reachability(T @ prepared.hand_to_link) == pytest.approx(R - 0.5)
    E = e.evaluate(_state(T, P, C))
    if R > 0 and P < 0:
        expected = P - 0.1 * R
    else:
        expected = C - 10 * R
    assert E == pytest.approx(expected, rel=1e-9, abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.1, 1.1), st.floats(-0.6, 0.6), st.floats(0.1, 1.0), st.floats(-3, 3),
       st.integers(0, 10**6))
def test_compiled_reachability_energy_equals_evaluate(prepared, x, y, z, yaw, seed):
    rng = np.random.default_rng(seed)
    n = 6
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    vc = VirtualContactGeometry(rng.uniform(0, 0.03, n), rng.uniform(0.6, 1.0, n),
                                rng.uniform(-0.1, 0.1, (n, 3)), normals, np.full(n, 0.5))
    Tw = pose_from_xyz_rpy(np.array([x, y, z]), np.array([0.0, 0.0, yaw]))
    ctx = PlanningContext(hand=None, obj=None, world=None, object_pose_world=Tw)
    T = pose_from_xyz_rpy(rng.uniform(-0.1, 0.1, 3), rng.uniform(-3, 3, 3))
    s = SearchState(np.zeros(7), T, np.zeros(1), np.zeros(1), vc, ctx)
    e = ReachabilityEnergy(prepared.field(), prepared.hand_to_link)
    e.bind(ctx)
    k = e.kernel()
    terms = np.full(len(k.terms), np.nan)
    k_e = k.fn(k.fp, k.tab, k.ip, T, s.dofs, vc.distance, vc.cos, vc.points, vc.normals,
               vc.mu, terms)
    k_terms = {n: float(v) for n, v in zip(k.terms, terms, strict=True) if np.isfinite(v)}
    assert k_e == pytest.approx(e.evaluate(s), rel=1e-9, abs=1e-9)
    assert k_terms.keys() == s.terms.keys()
    for name, v in k_terms.items():
        assert v == pytest.approx(s.terms[name], rel=1e-9, abs=1e-9)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.1, 1.1), st.floats(-0.6, 0.6), st.floats(0.1, 1.0), st.floats(-3, 3),
       st.floats(-0.05, 0.05))
def test_rescore_recomputes_reachability_at_the_moved_pose(prepared, x, y, z, yaw, dz):
    """The approach retry moves the hand; ``rescore`` gives the moved pose's SDF term and
    keeps the other terms."""
    Tw = pose_from_xyz_rpy(np.array([x, y, z]), np.array([0.0, 0.0, yaw]))
    e = ReachabilityEnergy(prepared.field(), prepared.hand_to_link)
    e.bind(PlanningContext(hand=None, obj=None, world=None, object_pose_world=Tw))
    T = pose_from_xyz_rpy(np.array([0.0, 0.0, 0.1 + dz]), np.array([0.2, -0.3, 0.5]))
    out = e.rescore({"reachability": 123.0, "potential": -0.5}, T)
    assert out["potential"] == -0.5
    assert out["reachability"] == pytest.approx(
        e.reachability(Tw @ T @ prepared.hand_to_link), abs=1e-9)


def test_energy_built_by_name_takes_the_scene_field(prepared):
    """``get_energy("reachability")`` has no field; binding it to a context whose scene is a
    :class:`SceneBinding` gives the same values as an energy built with the field."""
    from reachgrasp.grasping.energies import get_energy

    Tw = pose_from_xyz_rpy(np.array([0.6, 0.1, 0.6]), np.zeros(3))
    byname = get_energy("sa-ours", offset=0.25)
    byname.bind(PlanningContext(None, None, None, object_pose_world=Tw,
                                scene=SceneBinding(prepared.field(), prepared.hand_to_link)))
    direct = ReachabilityEnergy(prepared.field(), prepared.hand_to_link, offset=0.25)
    direct.bind(PlanningContext(None, None, None, object_pose_world=Tw))
    for dz in (-0.1, 0.0, 0.1):
        T = pose_from_xyz_rpy(np.array([0.0, 0.0, dz]), np.array([0.1, 0.2, 0.3]))
        assert byname.reachability(T) == direct.reachability(T)
    np.testing.assert_array_equal(byname.kernel().fp, direct.kernel().fp)
