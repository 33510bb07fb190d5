import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import InputError
from reachgrasp.reachability.field import ReachabilityField, query_kernel, query_value
from reachgrasp.reachability.grid import GridSpec, preset
from reachgrasp.reachability.sdf import compute_sdf
from reachgrasp.transforms import matrix_to_quat, pose_from_xyz_rpy

SPEC = preset("test-coarse")
RNG = np.random.default_rng(7)
RANDOM_SDF = RNG.normal(size=SPEC.shape).astype(np.float32)
FIELD = ReachabilityField(SPEC, RANDOM_SDF)


def interior_pose(u):
    """Map u in [0,1)^6 to a pose inside the node box (angles anywhere)."""
    u = np.asarray(u, float)
    lo, st = SPEC.mins, SPEC.steps
    hi = lo + (np.array(SPEC.shape) - 1) * st
    p = lo + u * (hi - lo)
    p[3:] = -np.pi + u[3:] * 2 * np.pi
    return p


@settings(max_examples=50, deadline=None)
@given(st.integers(0, SPEC.n_cells - 1))
def test_exact_at_nodes(flat):
    p = SPEC.poses_of([flat])
    v, g = FIELD.value_and_gradient(p)
    assert v[0] == pytest.approx(float(RANDOM_SDF.ravel()[flat]), abs=1e-6)
    assert g.shape == (1, 6) and np.all(np.isfinite(g))


def test_sign_matches_map_at_every_node(spec, shell):
    sdf, _ = compute_sdf(shell, spec)
    f = ReachabilityField(spec, sdf)
    v = f.value(spec.poses_of(np.arange(spec.n_cells)))
    assert np.array_equal(v > 0, shell.ravel())


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0, 1, exclude_max=True), min_size=6, max_size=6),
       st.integers(3, 5), st.floats(1e-9, 1e-6))
def test_continuous_across_seam(u, axis, eps):
    p = interior_pose(u)
    a, b = p.copy(), p.copy()
    a[axis] = np.pi - eps
    b[axis] = -np.pi + eps
    va, vb = FIELD.value(np.stack([a, b]))
    assert abs(va - vb) < 1e-4
    c = p.copy()
    c[axis] += 2 * np.pi
    assert FIELD.value(c) == pytest.approx(FIELD.value(p), abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.05, 0.95), min_size=6, max_size=6),
       st.lists(st.integers(0, 3), min_size=6, max_size=6))
def test_gradient_matches_finite_differences(frac, cell):
    # a pose inside a cell, at least 5% of a step from any face
    idx = np.minimum(np.array(cell), np.array(SPEC.shape) - 2)
    p = SPEC.mins + (idx + np.array(frac)) * SPEC.steps
    v, g = FIELD.value_and_gradient(p)
    h = 1e-6 * SPEC.steps
    for k in range(6):
        dp = np.zeros(6)
        dp[k] = h[k]
        fd = (FIELD.value(p + dp) - FIELD.value(p - dp)) / (2 * h[k])
        assert g[k] == pytest.approx(fd, rel=1e-4, abs=1e-4)


def test_linear_field_is_reproduced_with_exact_gradient():
    ax = SPEC.axes()
    X, Y, Z = np.meshgrid(*ax[:3], indexing="ij")
    lin = (2.0 * X - 3.0 * Y + 0.5 * Z)[..., None, None, None] * np.ones(SPEC.shape[3:])
    f = ReachabilityField(SPEC, lin.astype(np.float32))
    P = np.array([interior_pose(RNG.random(6)) for _ in range(50)])
    v, g = f.value_and_gradient(P)
    np.testing.assert_allclose(v, 2 * P[:, 0] - 3 * P[:, 1] + 0.5 * P[:, 2], atol=1e-5)
    np.testing.assert_allclose(g, np.tile([2.0, -3.0, 0.5, 0, 0, 0], (50, 1)), atol=1e-4)


def test_outside_box_is_negative_and_falls_monotonically():
    sdf = np.full(SPEC.shape, 3.0, dtype=np.float32)  # everything reachable
    f = ReachabilityField(SPEC, sdf, outside_cap=0.5)
    hi = SPEC.mins + (np.array(SPEC.shape) - 1) * SPEC.steps
    base = np.array([hi[0], 0.0, 0.4, 0.1, 0.2, 0.3])
    # rays leaving the box through a face, an edge and a corner of the node box
    for direction in ([1, 0, 0], [0, 1, 1], [1, -1, 1]):
        n = np.asarray(direction, float)
        t = np.linspace(1e-4, 2.0, 40)
        start = base.copy()
        start[1] = {1: hi[1], -1: SPEC.mins[1], 0: 0.0}[int(n[1])]
        start[2] = hi[2] if n[2] > 0 else 0.4
        if n[0] == 0:
            start[0] = 0.5
        P = np.tile(start, (len(t), 1))
        P[:, :3] += t[:, None] * n
        v, g = f.value_and_gradient(P)
        assert np.all(v <= -0.5) and np.all(np.diff(v) < 0)
        # gradient points back towards the box
        assert np.all(g[:, :3] @ n < 0)
    below = f.value(np.array([0.5, 0.0, -1.0, 0, 0, 0]))
    assert below == pytest.approx(-0.5 - 1.0 / SPEC.z_step)


def test_pose_layouts_agree():
    P = np.array([interior_pose(RNG.random(6)) for _ in range(20)])
    P[:, 4] = RNG.uniform(-1.4, 1.4, 20)  # keep pitch in (-pi/2, pi/2): unique rpy
    T = pose_from_xyz_rpy(P[:, :3], P[:, 3:])
    Q = np.concatenate([P[:, :3], matrix_to_quat(T[:, :3, :3])], axis=1)
    v6 = FIELD.value(P)
    np.testing.assert_allclose(FIELD.value(T), v6, atol=1e-9)
    np.testing.assert_allclose(FIELD.value(Q), v6, atol=1e-9)
    single = FIELD.value(T[0])
    assert np.ndim(single) == 0 and single == pytest.approx(v6[0])


def test_large_batches_use_the_parallel_path_identically():
    P = np.array([interior_pose(u) for u in RNG.random((20000, 6))])
    v, g = FIELD.value_and_gradient(P)
    v2, g2 = FIELD.value_and_gradient(P[:1000])
    np.testing.assert_array_equal(v[:1000], v2)
    np.testing.assert_array_equal(g[:1000], g2)


def test_bad_inputs():
    with pytest.raises(InputError, match="NaN"):
        FIELD.value(np.array([[0.1, 0, 0, np.nan, 0, 0]]))
    with pytest.raises(InputError, match="poses must be"):
        FIELD.value(np.zeros((3, 5)))
    with pytest.raises(InputError, match="shape"):
        ReachabilityField(SPEC, np.zeros((2, 2)))


def test_public_kernel_matches_batched_queries():
    P = np.array([interior_pose(u) for u in RNG.random((30, 6))])
    v_ref, g_ref = FIELD.value_and_gradient(P)
    vals, grads = np.empty(30), np.empty((30, 6))
    query_kernel(P, 0, 30, FIELD.arrays, True, vals, grads)
    np.testing.assert_array_equal(vals, v_ref)
    np.testing.assert_array_equal(grads, g_ref)


# angle axes that are not periodic: roll a single node, pitch four nodes over [-1, 0.5] rad
PARTIAL = GridSpec(0.0, 1.2, 0.2, -0.6, 0.6, 0.2, 0.0, 1.0, 0.2, 0.0, 0.5, 0.5, -1.0, 1.0, 0.5,
                   -np.pi, np.pi, np.pi / 2)
PARTIAL_FIELD = ReachabilityField(PARTIAL, RNG.normal(size=PARTIAL.shape).astype(np.float32))


@settings(max_examples=120, deadline=None)
@given(st.lists(st.floats(-0.5, 1.5), min_size=6, max_size=6),
       st.lists(st.integers(-2, 2), min_size=3, max_size=3), st.booleans())
def test_scalar_query_equals_batched_value(u, turns, partial):
    """The allocation-free one-pose query (used by the annealing energy) gives the batched
    value inside and outside the node box, with periodic angles any number of turns away,
    and on non-periodic and single-node angle axes."""
    f = PARTIAL_FIELD if partial else FIELD
    spec = f.spec
    u = np.asarray(u)
    p = spec.mins + u * (np.array(spec.shape) - 1) * spec.steps
    p[3] += u[3] - 0.5  # the single-node roll axis of PARTIAL is left on both sides
    per = np.array(spec.periodic[3:])
    p[3:] += np.where(per, 2 * np.pi * np.asarray(turns), 0.0)
    v = query_value(*p, f.arrays)
    assert v == pytest.approx(float(f.value(p)), abs=1e-12)
    if np.any(np.abs(u[:3] - 0.5) > 0.5 + 1e-6):  # outside the node box
        assert v < -f.outside_cap


def test_matches_scipy_multilinear_with_wrapped_angles():
    """Independent reference: scipy's linear RegularGridInterpolator on the SDF padded by one
    node along each periodic axis (the wrap), gradients by central differences of it."""
    from scipy.interpolate import RegularGridInterpolator

    sdf = RANDOM_SDF.astype(float)
    axes = []
    for k in range(6):
        n = SPEC.shape[k]
        a = SPEC.mins[k] + SPEC.steps[k] * np.arange(n + (1 if SPEC.periodic[k] else 0))
        axes.append(a)
        if SPEC.periodic[k]:
            sdf = np.concatenate([sdf, np.take(sdf, [0], axis=k)], axis=k)
    ref = RegularGridInterpolator(axes, sdf, method="linear")
    rng = np.random.default_rng(11)
    P = np.array([interior_pose(u) for u in rng.uniform(0, 1, (400, 6))])
    Q = P.copy()
    for k in range(6):  # angles into [min, min + period) for scipy
        if SPEC.periodic[k]:
            per = SPEC.steps[k] * SPEC.shape[k]
            Q[:, k] = SPEC.mins[k] + np.mod(Q[:, k] - SPEC.mins[k], per)
    v, g = FIELD.value_and_gradient(P)
    np.testing.assert_allclose(v, ref(Q), atol=1e-9)
    h = 1e-6
    for k in range(6):
        lo_k, hi_k = Q.copy(), Q.copy()
        lo_k[:, k] -= h
        hi_k[:, k] += h
        if SPEC.periodic[k]:
            per = SPEC.steps[k] * SPEC.shape[k]
            lo_k[:, k] = SPEC.mins[k] + np.mod(lo_k[:, k] - SPEC.mins[k], per)
            hi_k[:, k] = SPEC.mins[k] + np.mod(hi_k[:, k] - SPEC.mins[k], per)
        inside = np.all((lo_k >= [a[0] for a in axes]) & (hi_k <= [a[-1] for a in axes]),
                        axis=1)
        fd = (ref(hi_k[inside]) - ref(lo_k[inside])) / (2 * h)
        np.testing.assert_allclose(g[inside, k], fd, atol=1e-4 * np.abs(fd).max() + 1e-6)
