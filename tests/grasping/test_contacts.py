"""Virtual contacts: distances to the object and alignment of the contact normals."""

import numpy as np
import pytest

from reachgrasp.grasping.contacts import virtual_contacts
from reachgrasp.grasping.hands import load_hand
from reachgrasp.grasping.objects import load_object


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
