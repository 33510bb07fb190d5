import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import InputError
from reachgrasp.reachability.grid import PRESETS, GridSpec, preset
from reachgrasp.transforms import rpy_to_matrix


def test_paper_preset_sizes():
    assert preset("fetch-paper").shape == (12, 22, 20, 2, 8, 8)
    assert preset("fetch-paper").n_cells == 675_840
    assert preset("fetch-dense").shape == (24, 44, 40, 2, 16, 16)
    assert preset("fetch-dense").n_cells == 21_626_880
    s = preset("staubli-barrett-paper")
    assert s.shape == (20, 20, 16, 4, 8, 8) and not s.is_bound  # bounds and steps only
    f = preset("fetch-paper")
    assert (f.frame, f.link) == ("", "")
    assert f.bind("base_link", "wrist_roll_link").is_bound
    assert all(preset(n).periodic[3:] == (True, True, True) for n in PRESETS)
    assert preset("fetch-paper").periodic[:3] == (False, False, False)


def test_unknown_preset_lists_known():
    with pytest.raises(InputError, match="fetch-paper.*fetch-dense"):
        preset("nope")


def test_count_is_robust_to_float_drift():
    # np.arange(1.0, 1.3, 0.1) has 4 elements through float drift; the grid has 3.
    assert len(np.arange(1.0, 1.3, 0.1)) == 4
    g = GridSpec(1.0, 1.3, 0.1, 0, 1, 0.5, 0, 1, 0.5)
    assert g.shape[0] == 3
    np.testing.assert_allclose(g.axes()[0], [1.0, 1.1, 1.2])
    # a range that is not a multiple of the step keeps arange's ceil semantics
    assert GridSpec(0.0, 0.25, 0.1, 0, 1, 0.5, 0, 1, 0.5).shape[0] == 3


def test_angle_axes_exclude_endpoint(spec):
    yaw = spec.axes()[5]
    assert yaw[0] == pytest.approx(-np.pi) and yaw[-1] < np.pi - 1e-9
    assert len(yaw) == 4


def test_invalid_specs_raise():
    with pytest.raises(InputError):
        GridSpec(0, 1, 0.0, 0, 1, 0.5, 0, 1, 0.5)
    with pytest.raises(InputError):
        GridSpec(1, 0, 0.1, 0, 1, 0.5, 0, 1, 0.5)
    with pytest.raises(InputError):
        GridSpec(0, 1, 0.1, 0, 1, 0.5, 0, 1, 0.5, yaw_min=-4, yaw_max=4)
    with pytest.raises(InputError):
        GridSpec(0, 1, 0.1, 0, 1, 0.5, 0, 1, 0.5, rotation="xyz")


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 5759))
def test_pose_index_roundtrip(flat):
    spec = preset("test-coarse")
    p = spec.poses_of([flat])[0]
    assert spec.nearest_index(p) == flat
    # small perturbations (< half a step) keep the index; angles shifted by 2 pi too
    q = p + 0.3 * spec.steps * np.array([1, -1, 1, -1, 1, -1])
    q[3:] += 2 * np.pi * np.array([1, -2, 3])
    assert spec.nearest_index(q) == flat


def test_nearest_index_wraps_angles_and_clamps_positions(spec):
    near_pi = np.array([0.0, -0.6, 0.0, np.pi - 1e-3, np.pi - 1e-3, np.pi - 1e-3])
    assert spec.nearest_index(near_pi) == spec.nearest_index(
        np.array([0.0, -0.6, 0.0, -np.pi, -np.pi, -np.pi]))
    far = np.array([[10.0, 10.0, 10.0, 0, 0, 0]])
    i = spec.nearest_index(far)[0]
    ijk = spec.unravel([i])[0]
    assert tuple(ijk[:3]) == tuple(n - 1 for n in spec.shape[:3])
    with pytest.raises(InputError):
        spec.nearest_index(np.array([np.nan, 0, 0, 0, 0, 0]))


def test_matrices_of_match_rpy(spec):
    idx = np.arange(0, spec.n_cells, 97)
    T = spec.matrices_of(idx)
    p = spec.poses_of(idx)
    np.testing.assert_allclose(T[:, :3, 3], p[:, :3])
    np.testing.assert_allclose(T[:, :3, :3], rpy_to_matrix(p[:, 3:]), atol=1e-12)
    with pytest.raises(InputError):
        spec.poses_of([spec.n_cells])


def test_dict_roundtrip(spec):
    d = spec.to_dict()
    assert GridSpec.from_dict(d) == spec
    with pytest.raises(InputError, match="unknown"):
        GridSpec.from_dict({**d, "bogus": 1})
