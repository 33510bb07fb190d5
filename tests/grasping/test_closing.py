"""Closing a candidate: where annealing left it, and the approach and open-hand retries."""

import numpy as np
import pytest

from reachgrasp.grasping.closing import close_candidate, open_dofs
from reachgrasp.grasping.hands import load_hand
from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig
from reachgrasp.grasping.world import is_legal


@pytest.fixture(scope="module")
def planner():
    return GraspPlanner("barrett", "cylinder:0.03:0.3", config=PlannerConfig())


def palm_facing_cylinder(x):
    """Barrett palm (+z) toward -x at height 0.15 m, ``x`` m from the cylinder's axis."""
    T = np.eye(4)
    T[:3, :3] = np.column_stack([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])
    T[:3, 3] = [x, 0, 0.15]
    return T


def test_open_dofs_opens_closing_dofs_and_keeps_held_ones():
    barrett = load_hand("barrett")
    np.testing.assert_allclose(open_dofs(barrett, np.array([0.7, 1.0, 2.0, 0.3])),
                               [0.7, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(open_dofs(load_hand("fetch_gripper"), np.array([0.01])), [0.05])


def test_curled_fingers_at_a_standoff_close_after_opening_and_moving_in(planner):
    """Fingers curled (2 rad) with the palm 8 cm off the cylinder: closed where they are they
    miss; moved in with the posture held the fingertips hit first; opened, moved in until
    contact and closed, the hand wraps the cylinder in force closure."""
    hand, world = planner.hand, planner.world
    T = palm_facing_cylinder(0.11)
    d = np.array([0.0, 2.0, 2.0, 2.0])
    q = hand.joint_values(d)
    plain = close_candidate(hand, world, T, d, q, planner._epsilon, retry=False)
    assert not plain.force_closure and plain.closing == "annealed"
    c = close_candidate(hand, world, T, d, q, planner._epsilon, retry=True)
    assert c.closing == "open-approach" and c.force_closure
    assert 0 < c.approach_m <= 0.08 + 1e-12
    np.testing.assert_allclose(c.pose[:3, 3], T[:3, 3] + [-c.approach_m, 0, 0], atol=1e-12)
    np.testing.assert_allclose(c.pose[:3, :3], T[:3, :3])
    assert is_legal(hand, world, c.pose, c.joints)
    assert np.all(c.dofs[1:] < 2.0)  # closed from open, stopped by the object


def test_a_rejected_retry_keeps_the_plain_closing(planner):
    hand, world = planner.hand, planner.world
    T = palm_facing_cylinder(0.11)
    d = np.array([0.0, 2.0, 2.0, 2.0])
    seen = []

    def keep(pose):
        seen.append(pose.copy())
        return False

    c = close_candidate(hand, world, T, d, hand.joint_values(d), planner._epsilon, retry=True,
                        keep=keep)
    assert seen and c.closing == "annealed" and not c.force_closure
    np.testing.assert_array_equal(c.pose, T)
