import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import InputError
from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.sdf import axis_spacing, compute_sdf


def brute_force(reach, spec, spacing):
    """Exact signed distance by enumerating all cell pairs (tiny grids only)."""
    shape = spec.shape
    idx = np.stack(np.unravel_index(np.arange(reach.size), shape), axis=-1)
    flat = reach.ravel()
    per = np.array(spec.periodic)
    n = np.array(shape)
    inside, outside = idx[flat], idx[~flat]

    def dmin(a, b):
        d = np.abs(a[:, None, :] - b[None, :, :]).astype(float)
        d = np.where(per, np.minimum(d, n - d), d) * spacing
        return np.sqrt((d ** 2).sum(-1)).min(axis=1)

    h = 0.5 * spacing.min()
    out = np.empty(reach.size)
    out[flat] = dmin(inside, outside) - h
    out[~flat] = -(dmin(outside, inside) - h)
    return out.reshape(shape)


@settings(max_examples=12, deadline=None)
@given(seed=st.integers(0, 2**31), frac=st.floats(0.05, 0.95),
       ratio=st.sampled_from([0.3, 1.0, 2.5]))
def test_edt_is_exact(tiny_spec, seed, frac, ratio):
    reach = np.random.default_rng(seed).random(tiny_spec.shape) < frac
    if reach.all() or not reach.any():
        return
    sdf, info = compute_sdf(reach, tiny_spec, ratio=ratio)
    assert sdf.dtype == np.float32 and info["method"] == "edt"
    ref = brute_force(reach, tiny_spec, axis_spacing(tiny_spec, ratio))
    np.testing.assert_allclose(sdf, ref, atol=1e-5)
    assert np.array_equal(sdf > 0, reach)


def test_explicit_resolutions_scale_axes(tiny_spec):
    sp = axis_spacing(tiny_spec, ratio=2.0, res_trans=0.05, res_rot=np.pi / 4)
    np.testing.assert_allclose(sp, [2, 2, 2, 2 * 4, 2 * 2, 2 * 2])
    reach = np.random.default_rng(3).random(tiny_spec.shape) < 0.5
    sdf, info = compute_sdf(reach, tiny_spec, ratio=2.0, res_trans=0.05, res_rot=np.pi / 4)
    np.testing.assert_allclose(sdf, brute_force(reach, tiny_spec, sp), atol=1e-4)
    assert info["spacing"] == pytest.approx(list(sp))


def test_non_periodic_angle_axis_does_not_wrap():
    spec = GridSpec(0, 0.3, 0.1, 0, 0.2, 0.1, 0, 0.2, 0.1, -np.pi, np.pi, np.pi,
                    -np.pi / 2, np.pi / 2, np.pi / 4, -np.pi, np.pi, np.pi / 2)
    assert spec.periodic == (False, False, False, True, False, True)
    reach = np.random.default_rng(5).random(spec.shape) < 0.4
    sdf, _ = compute_sdf(reach, spec)
    np.testing.assert_allclose(sdf, brute_force(reach, spec, axis_spacing(spec)), atol=1e-5)
    # the last (contiguous) axis non-periodic and longer than the others
    spec = GridSpec(0, 0.2, 0.1, 0, 0.2, 0.1, 0, 0.3, 0.1, -np.pi, np.pi, np.pi,
                    -np.pi, np.pi, np.pi / 2, -np.pi / 2, np.pi / 2, np.pi / 8)
    assert spec.periodic[5] is False and spec.shape[5] == 8
    reach = np.random.default_rng(6).random(spec.shape) < 0.2
    sdf, _ = compute_sdf(reach, spec, ratio=0.7)
    np.testing.assert_allclose(sdf, brute_force(reach, spec, axis_spacing(spec, 0.7)),
                               atol=1e-5)


def test_periodic_axes_are_equivariant_under_rolls(spec, shell):
    sdf, _ = compute_sdf(shell, spec)
    for axis, k in ((5, 1), (4, 3), (3, 1)):
        rolled, _ = compute_sdf(np.roll(shell, k, axis=axis), spec)
        np.testing.assert_allclose(rolled, np.roll(sdf, k, axis=axis), atol=1e-6)


def test_matches_scikit_fmm(spec, shell):
    pytest.importorskip("skfmm")
    ours, _ = compute_sdf(shell, spec)
    ref, info = compute_sdf(shell, spec, method="fmm")
    assert info["method"] == "fmm" and ref.dtype == np.float32
    assert np.array_equal(np.sign(ours), np.sign(ref))
    assert np.abs(ours - ref).max() < 1.0
    # a flat boundary: both are exact there (distance to a plane half a cell away)
    plane = np.zeros(spec.shape, bool)
    plane[:3] = True
    a, _ = compute_sdf(plane, spec)
    b, _ = compute_sdf(plane, spec, method="fmm")
    np.testing.assert_allclose(a[:, 0, 0, 0, 0, 0], [2.5, 1.5, 0.5, -0.5, -1.5, -2.5])
    np.testing.assert_allclose(a, b, atol=1e-5)


def test_degenerate_maps_are_finite(spec):
    full, info = compute_sdf(np.ones(spec.shape, bool), spec)
    empty, _ = compute_sdf(np.zeros(spec.shape, bool), spec, method="fmm")
    L = info["saturation"]
    assert np.isfinite(L) and L > 5
    assert np.all(full == np.float32(L)) and np.all(empty == np.float32(-L))


def test_bad_arguments(spec):
    good = np.zeros(spec.shape, bool)
    with pytest.raises(InputError, match="method"):
        compute_sdf(good, spec, method="magic")
    with pytest.raises(InputError, match="shape"):
        compute_sdf(np.zeros((2, 2)), spec)
    with pytest.raises(InputError, match="ratio"):
        compute_sdf(good, spec, ratio=0.0)
    with pytest.raises(InputError, match="res_rot"):
        compute_sdf(good, spec, res_rot=-1.0)


@pytest.mark.parametrize("long_axis", [4, 5])
def test_long_periodic_axis_is_exact(long_axis):
    # 20 cells on pitch (lower-envelope pass with wrap-around tiling, not brute force) or on
    # yaw (the first pass, straight from the map)
    steps = {4: (np.pi / 10, np.pi), 5: (np.pi, np.pi / 10)}[long_axis]
    # nx = 2 and nx = 6: the per-axis passes and the slab-by-slab passes
    for nx in (2, 6):
        _check_long_axis(long_axis, steps, nx)


def _check_long_axis(long_axis, steps, nx):
    spec = GridSpec(0, 0.1 * nx, 0.1, 0, 0.2, 0.1, 0, 0.2, 0.1, -np.pi, np.pi, np.pi,
                    -np.pi, np.pi, steps[0], -np.pi, np.pi, steps[1])
    assert spec.shape[long_axis] == 20 and spec.periodic[long_axis]
    for seed, frac in ((0, 0.05), (1, 0.5), (2, 0.9)):
        reach = np.random.default_rng(seed).random(spec.shape) < frac
        for ratio in (0.5, 1.0, 3.0):
            sdf, _ = compute_sdf(reach, spec, ratio=ratio)
            np.testing.assert_allclose(sdf, brute_force(reach, spec, axis_spacing(spec, ratio)),
                                       atol=1e-5)
    # a single reachable ring cell: distances wrap both ways
    one = np.zeros(spec.shape, bool)
    one[0, 0, 0, 0, 0, 0] = True
    sdf, _ = compute_sdf(one, spec)
    idx = [0, 0, 0, 0, 0, 0]
    got = []
    for k in (1, 19, 10):
        idx[long_axis] = k
        got.append(sdf[tuple(idx)])
    np.testing.assert_allclose(got, [-0.5, -0.5, -9.5])
