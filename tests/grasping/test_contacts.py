"""Virtual contacts (distances, alignment) and the real contacts of a closed hand."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.grasping.autograsp import autograsp
from reachgrasp.grasping.contacts import CONTACT_TOL, real_contacts, virtual_contacts
from reachgrasp.grasping.hands import load_hand
from reachgrasp.grasping.objects import load_object
from reachgrasp.grasping.world import CollisionWorld, hand_link_poses


@pytest.fixture(scope="module")
def fetch():
    return load_hand("fetch_gripper")


@pytest.fixture(scope="module")
def box():
    return load_object("box:0.06:0.05:0.12")


def fetch_pose_over_box():
    """Gripper approach (+x) pointing down (-z), fingers along object y; tests set the height."""
    T = np.eye(4)
    T[:3, :3] = np.column_stack([[0, 0, -1], [0, 1, 0], [1, 0, 0]])
    return T


def test_virtual_contact_distances_and_alignment(fetch, box):
    T = fetch_pose_over_box()
    T[2, 3] = 0.10
    vc = virtual_contacts(fetch, box, T, np.array([0.04]))
    # pad contacts (4 first) face the 5 cm wide box sides from 4 cm - 2.5 cm = 1.5 cm away
    assert np.allclose(vc.distance[:4], 0.015, atol=1.5e-3)
    assert np.all(vc.cos[:4] > 0.99)
    assert vc.mu[0] == pytest.approx(1.0)  # rubber pad on plastic


def _reference_contacts(hand, obj, poses, tol=CONTACT_TOL, kmax=4):
    """Every sample queried, farthest-point selection in NumPy (no cluster skip)."""
    out = []
    for li, lk in enumerate(hand.links):
        if not len(lk.points):
            continue
        P = lk.points @ poses[li, :3, :3].T + poses[li, :3, 3]
        dist, grad = obj.query(P)
        touch = np.flatnonzero(dist < tol)
        if touch.size == 0:
            continue
        chosen = [touch[np.argmin(dist[touch])]]
        while len(chosen) < kmax:
            dd = np.linalg.norm(P[touch][:, None] - P[chosen][None], axis=2).min(axis=1)
            if dd.max() < 0.004:
                break
            chosen.append(touch[int(np.argmax(dd))])
        out += [(lk.name, P[i] - dist[i] * grad[i], -grad[i]) for i in chosen]
    return out


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), hand_name=st.sampled_from(["barrett", "fetch_gripper"]),
       kmax=st.integers(1, 5))
def test_real_contacts_equal_a_query_of_every_sample(seed, hand_name, kmax):
    """Hands closed on a box from random directions and distances: the compiled contacts
    (cluster skip, spread selection) are exactly those of querying every sample."""
    hand = load_hand(hand_name)
    obj = _objects()[seed % 2]
    rng = np.random.default_rng(seed)
    A = np.eye(4)  # the hand's approach frame, pointing at the centre of mass
    A[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    A[:3, :3] *= np.sign(np.linalg.det(A[:3, :3]))
    A[:3, 3] = obj.center_of_mass - A[:3, 2] * rng.uniform(0.0, 0.08)
    T = A @ np.linalg.inv(hand.approach)
    opened = hand.dof_limits[:, 1 if hand_name == "fetch_gripper" else 0]  # jaw width, spread
    if hand_name == "fetch_gripper":
        T[:3, 3] -= A[:3, 2] * 0.06  # the pads reach 6 cm past the approach point
    ag = autograsp(hand, CollisionWorld(obj), T, opened)
    poses = hand_link_poses(hand, ag.pose, ag.joints)
    got = [(c.link, c.point, c.normal) for c in real_contacts(hand, CollisionWorld(obj), poses,
                                                             kmax=kmax)]
    ref = _reference_contacts(hand, obj, poses, kmax=kmax)
    assert [g[0] for g in got] == [r[0] for r in ref]
    for g, r in zip(got, ref, strict=True):
        assert np.array_equal(g[1], r[1]) and np.array_equal(g[2], r[2])


_OBJ: list = []


def _objects():
    if not _OBJ:
        _OBJ.extend([load_object("box:0.06:0.05:0.12"), load_object("cylinder:0.03:0.2")])
    return _OBJ


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_the_slope_bound_holds_between_points_of_the_lattice(seed):
    """|d(p) - d(q)| <= slope_bound |p - q| for the interpolated distance inside the lattice
    (what the contact kernel's cluster skip relies on)."""
    g = _objects()[seed % 2].distance_grid
    rng = np.random.default_rng(seed)
    p = rng.uniform(g.lo, g.hi, size=(200, 3))
    q = np.clip(p + rng.normal(0, 0.01, size=p.shape), g.lo, g.hi)
    dp, dq = g.query(p)[0], g.query(q)[0]
    assert g.slope_bound >= 1.0
    assert np.all(np.abs(dp - dq) <= g.slope_bound * np.linalg.norm(p - q, axis=1) + 1e-12)
