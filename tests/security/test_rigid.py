"""check_rigid: every 4x4 that enters the service (and the CLI) is a proper rigid transform."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import InputError
from reachgrasp.transforms import check_rigid, pose_from_xyz_rpy

angles = st.floats(-np.pi, np.pi, allow_nan=False)
coords = st.floats(-100, 100, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.tuples(coords, coords, coords), st.tuples(angles, angles, angles))
def test_every_rigid_pose_is_accepted_unchanged(xyz, rpy):
    T = pose_from_xyz_rpy(np.array(xyz), np.array(rpy))
    np.testing.assert_array_equal(check_rigid("pose", T.tolist()), T)


@settings(max_examples=60, deadline=None)
@given(st.tuples(angles, angles, angles), st.floats(1.01, 10) | st.floats(0.01, 0.99))
def test_a_scaled_pose_is_refused(rpy, s):
    T = pose_from_xyz_rpy(np.zeros(3), np.array(rpy))
    T[:3, :3] *= s
    with pytest.raises(InputError, match="not orthonormal"):
        check_rigid("pose", T)


@pytest.mark.parametrize("T, msg", [
    (np.diag([1.0, 1.0, -1.0, 1.0]), "mirror"),
    (np.diag([1.0, 1.0, 0.0, 1.0]), "not orthonormal"),
    (np.array([[1, 0, 0, 1e300], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]), "beyond"),
    (np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1.0]]), "bottom row"),
    (np.full((4, 4), np.nan), "NaN"),
    (np.eye(3), "4x4"),
    ("secret", "must be numbers"),
    ([[1, 2], [3]], "must be numbers"),
])
def test_bad_transforms_get_one_line_without_values(T, msg):
    with pytest.raises(InputError, match=msg) as e:
        check_rigid("pose", T)
    assert "\n" not in str(e.value) and "300" not in str(e.value)
