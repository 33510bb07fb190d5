"""Energies: GraspIt formulas, memoised terms and the plug-in registry."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import InputError
from reachgrasp.grasping.contacts import VirtualContactGeometry
from reachgrasp.grasping.energies import available_energies, get_energy
from reachgrasp.grasping.energies.base import Energy, register_energy
from reachgrasp.grasping.energies.contact import contact_energy
from reachgrasp.grasping.energies.potential import potential_energy
from reachgrasp.grasping.search_state import SearchState


def state(d, cos, normals, mu=0.5):
    d = np.asarray(d, float)
    vc = VirtualContactGeometry(d, np.asarray(cos, float), np.zeros((len(d), 3)),
                                np.asarray(normals, float), np.full(len(d), mu))
    return SearchState(np.zeros(8), np.eye(4), np.zeros(4), np.zeros(8), vc, context=None)


def test_contact_energy_is_graspit_formula_in_mm():
    s = state([0.010, 0.002], [1.0, 0.5], [[1, 0, 0], [0, 1, 0]])
    expected = 0.5 * ((10 + 0) + (2 + 50 * 0.5))
    assert contact_energy(s) == pytest.approx(expected)
    assert s.terms["contact"] == pytest.approx(expected)


def tetra_normals():
    n = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float)
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def test_potential_energy_negative_for_surrounding_close_contacts():
    s = state([0.0] * 4, [1.0] * 4, tetra_normals())
    p = potential_energy(s)
    assert -2.5 < p < 0


def test_potential_energy_needs_three_active_contacts():
    # far (> 38.5 mm gives s <= 0.25) or misaligned contacts are inactive -> +1
    s = state([0.0, 0.0, 0.045, 0.0], [1.0, 1.0, 1.0, 0.5], tetra_normals())
    assert potential_energy(s) == 1.0


def test_potential_scales_with_distance():
    near = potential_energy(state([0.0] * 4, [1.0] * 4, tetra_normals()))
    far = potential_energy(state([0.02] * 4, [1.0] * 4, tetra_normals()))
    assert near < far < 0


def test_contacts_and_potential_picks_potential_when_closure():
    e = get_energy("contact_potential")
    closure = state([0.0] * 4, [1.0] * 4, tetra_normals())
    assert e.evaluate(closure) == pytest.approx(closure.terms["potential"])
    one_sided = state([0.01] * 4, [1.0] * 4, [[0, 0, 1.0]] * 4)
    v = e.evaluate(one_sided)
    assert one_sided.terms["potential"] == 1.0
    assert v == pytest.approx(one_sided.terms["contact"]) and v == pytest.approx(10.0)
    assert set(one_sided.terms) == {"potential", "contact"}


def test_registry_and_plugins():
    names = available_energies()
    # the reachability energy lives in the workspace layer and is found by its entry point
    assert {"contact", "potential", "contact_potential", "reachability"} <= set(names)
    with pytest.raises(InputError):
        get_energy("nope")
    with pytest.raises(InputError, match="energy .contact.: .*takes no arguments"):
        get_energy("contact", weight=2.0)

    @register_energy("test_half_contact")
    class Half(Energy):
        def evaluate(self, st):
            return 0.5 * contact_energy(st)

    s = state([0.01], [1.0], [[1, 0, 0]])
    assert get_energy("test_half_contact").evaluate(s) == pytest.approx(5.0)
    with pytest.raises(TypeError):
        register_energy("x")(object)


def reference_gq(d_m, cos, normals, mu):
    from reachgrasp.grasping.quality import friction_edges, hull_epsilon_volume

    d = d_m * 1000
    s = np.where((d <= 50) & (cos >= 0.7), np.cos(3.14 * d / 50) + 1, 0.0)
    if (s > 0.25).sum() < 3:
        return -1.0
    use = s > 0
    F = (friction_edges(normals[use], mu) * s[use, None, None]).reshape(-1, 3)
    return hull_epsilon_volume(F, check_rank=False).epsilon


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(3, 19))
def test_potential_shortcuts_never_change_the_result(seed, n):
    from reachgrasp.grasping.energies.potential import potential_quality

    rng = np.random.default_rng(seed)
    normals = rng.normal(size=(n, 3)) + rng.normal(size=3) * rng.uniform(0, 2)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    d = rng.uniform(0, 0.06, n)
    cos = rng.uniform(0.5, 1.0, n)
    s = state(d, cos, normals, mu=0.4)
    assert potential_quality(s) == pytest.approx(reference_gq(d, cos, normals, 0.4),
                                                 rel=1e-7, abs=1e-9)


def run_kernel(energy, s):
    """Evaluate ``energy``'s compiled kernel on state ``s``: (energy, {term: value})."""
    k = energy.kernel()
    terms = np.full(len(k.terms), np.nan)
    vc = s.vc
    e = k.fn(k.fp, k.tab, k.ip, np.ascontiguousarray(s.pose_object), s.dofs, vc.distance,
             vc.cos, np.ascontiguousarray(vc.points), np.ascontiguousarray(vc.normals), vc.mu,
             terms)
    return e, {n: float(v) for n, v in zip(k.terms, terms, strict=True) if np.isfinite(v)}


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(2, 19),
       name=st.sampled_from(["contact", "potential", "contact_potential"]))
def test_compiled_kernels_equal_evaluate(seed, n, name):
    rng = np.random.default_rng(seed)
    normals = rng.normal(size=(n, 3)) + rng.normal(size=3) * rng.uniform(0, 2)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    s = state(rng.uniform(0, 0.06, n), rng.uniform(0.5, 1.0, n), normals, mu=0.4)
    energy = get_energy(name)
    e, terms = run_kernel(energy, s)
    assert e == pytest.approx(energy.evaluate(s), rel=1e-12, abs=1e-15)
    assert terms == pytest.approx(s.terms, rel=1e-12, abs=1e-15)


def test_energies_without_kernel_fall_back():
    class Plain(Energy):
        def evaluate(self, st):
            return 0.0

    assert Plain().kernel() is None


@pytest.mark.parametrize("alias, name", [("SA-CP", "contact_potential"),
                                         ("sa_cp", "contact_potential"),
                                         ("contact-potential", "contact_potential"),
                                         ("guided_potential", "contact_potential"),
                                         ("SA-Ours", "reachability"),
                                         ("potential_quality", "potential")])
def test_one_alias_table(alias, name):
    from reachgrasp.grasping.energies import canonical_name

    assert canonical_name(alias) == name
    assert get_energy(alias).name == name


def test_the_reachability_energy_needs_a_scene():
    """Built by name without a field, it takes one from the planning context's scene."""
    from reachgrasp.grasping.search_state import PlanningContext

    e = get_energy("reachability")
    with pytest.raises(InputError, match="needs a scene"):
        e.bind(PlanningContext(None, None, None))
    with pytest.raises(InputError, match="no field"):
        e.kernel()
