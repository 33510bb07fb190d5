"""End-to-end planning: force closure, world poses, parallel chains, restarts, selection."""


import numpy as np
import pytest

from reachgrasp.errors import InputError
from reachgrasp.grasping.hands import HANDS_DIR, load_hand
from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig, plan_grasps


def test_fetch_box_plan_finds_force_closure():
    res = plan_grasps("fetch_gripper", "box:0.06:0.05:0.12", steps=2500, seed=1, candidates=20)
    assert 10 <= len(res.grasps) <= 20  # distinct states only (duplicates merged)
    assert res.force_closure_fraction >= 0.5
    g = res.grasps[0]
    assert g.pose_object.shape == (4, 4) and np.allclose(g.pose_world, g.pose_object)
    assert g.epsilon > 0 and g.contacts and all(c.mu == 1.0 for c in g.contacts)
    assert res.steps == 2500 and res.attempts >= 2500
    assert "contact" in g.terms or "potential" in g.terms
    energies = [x.energy for x in res.grasps if x.force_closure]
    assert energies == sorted(energies)


def test_volume_only_when_asked_and_epsilon_the_same_either_way():
    """The same plan with and without the hull volume: identical grasps and epsilons (the
    nearest-facet epsilon equals qhull's), volume NaN (null in JSON) unless asked for."""
    kw = {"steps": 1500, "seed": 3, "candidates": 20}
    fast = plan_grasps("fetch_gripper", "box:0.06:0.05:0.12", **kw)
    full = plan_grasps("fetch_gripper", "box:0.06:0.05:0.12", volume=True, **kw)
    assert [g.force_closure for g in fast.grasps] == [g.force_closure for g in full.grasps]
    assert np.allclose([g.epsilon for g in fast.grasps], [g.epsilon for g in full.grasps],
                       rtol=1e-9, atol=1e-9)
    fc = [g for g in full.grasps if g.force_closure]
    assert fc and all(g.volume > 0 for g in fc)
    assert all(np.isnan(g.volume) and g.to_dict()["volume"] is None
               for g in fast.grasps if g.force_closure)


def test_world_pose_and_table():
    Tw = np.eye(4)
    Tw[:3, 3] = [0.8, 0.1, 0.7]
    p = GraspPlanner("fetch_gripper", "box:0.06:0.05:0.12", table=True, object_pose_world=Tw,
                     config=PlannerConfig(steps=800, candidates=20))
    res = p.plan()
    for g in res.grasps:
        assert np.allclose(g.pose_world, Tw @ g.pose_object)
        # nothing of the hand below the table top (z = 0 in the object frame)
        poses = p.hand.fk(g.pose_object, g.dofs)
        for lk, T in zip(p.hand.links, poses, strict=True):
            if len(lk.points):
                assert (lk.points @ T[:3, :3].T + T[:3, 3])[:, 2].min() > -1e-3


def test_parallel_chains_merge():
    p = GraspPlanner("fetch_gripper", "sphere:0.04",
                     config=PlannerConfig(steps=400, chains=2, processes=2, candidates=20,
                                          restarts=0))
    res = p.plan()
    assert res.chains == 2 and res.attempts >= 800
    assert 0 < len(res.grasps) <= 20


def _summary(res):
    return [(g.energy, g.epsilon, tuple(np.round(g.pose_object.ravel(), 12))) for g in res.grasps]


@pytest.mark.parametrize("obj", ["sphere:0.08", "box:0.06:0.05:0.12"])
def test_threaded_and_speculative_chains_equal_sequential(obj):
    """Threads (parallel chains, the speculative restart, finalising) change no result."""
    cfg = dict(steps=500, candidates=20, restarts=1, chains=2)
    seq = GraspPlanner("fetch_gripper", obj, config=PlannerConfig(
        **cfg, processes=1, finalize_threads=1)).plan()
    par = GraspPlanner("fetch_gripper", obj, config=PlannerConfig(
        **cfg, processes=4, finalize_threads=2)).plan()
    assert _summary(seq) == _summary(par)
    assert seq.chains == par.chains and seq.attempts == par.attempts
    assert par.stats.chains_run == 4  # the restart round ran alongside the first


def test_restart_rounds_run_in_pairs_with_the_same_result():
    """With three restarts, rounds 2 and 3 run together as rounds 0 and 1 do; the grasps are
    those of running every round one after the other."""
    cfg = dict(steps=300, candidates=20, restarts=3)
    seq = GraspPlanner("fetch_gripper", "sphere:0.08", config=PlannerConfig(
        **cfg, processes=1, finalize_threads=1)).plan()
    par = GraspPlanner("fetch_gripper", "sphere:0.08", config=PlannerConfig(
        **cfg, processes=2, finalize_threads=2)).plan()
    assert seq.stats.restarts_used == par.stats.restarts_used == 3  # never closure
    assert _summary(seq) == _summary(par)
    assert seq.stats.chains_run == 4 and par.stats.chains_run == 4


def test_restart_runs_only_while_force_closure_is_short():
    # a sphere too big for the Fetch gripper: never force closure, so the restart runs
    big = GraspPlanner("fetch_gripper", "sphere:0.08",
                       config=PlannerConfig(steps=300, candidates=20, restarts=1))
    res = big.plan()
    assert res.stats.restarts_used == 1 and res.chains == 2
    assert res.force_closure_fraction == 0.0


def test_admissible_grasps_come_first():
    """An energy's ``admissible`` rule orders the returned grasps before closure and energy."""
    from reachgrasp.grasping.energies.contact_potential import ContactPotentialEnergy

    class EvenContact(ContactPotentialEnergy):
        """Admissible when the contact term is present (the state showed no closure)."""

        def admissible(self, terms):
            return "contact" in terms

    p = GraspPlanner("fetch_gripper", "box:0.06:0.05:0.12", EvenContact(),
                     config=PlannerConfig(steps=800, candidates=30, restarts=0))
    res = p.plan()
    keys = [("contact" not in g.terms, not g.force_closure, g.energy) for g in res.grasps]
    assert keys == sorted(keys)
    assert not keys[0][0]  # some admissible grasp exists and leads


def test_approach_retry_closes_a_standoff_grasp():
    """A Barrett pre-grasp 10 cm off a cylinder's surface is not in force closure when closed
    where it is; with the approach retry the hand first moves in along its approach
    direction (4 cm, the limit), then closes, and the grasp is in closure. Without the retry
    the grasp is GraspIt's."""
    from reachgrasp.grasping.search_state import SearchState

    T = np.eye(4)
    T[:3, :3] = np.column_stack([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])
    T[:3, 3] = [0.13, 0, 0.15]  # object frame: the cylinder (r 0.03) spans z 0..0.3 m
    grasps = {}
    for retry in (False, True):
        planner = GraspPlanner("barrett", "cylinder:0.03:0.3",
                               config=PlannerConfig(approach_retry=retry))
        hand = planner.hand
        d = np.zeros(hand.n_dofs)
        state = SearchState(np.zeros(6), T.copy(), d, hand.joint_values(d), None,
                            planner.context)
        grasps[retry] = planner.finalize(0.0, state)
    plain, retried = grasps[False], grasps[True]
    assert not plain.force_closure and np.array_equal(plain.pose_object, T)
    assert "approach_m" not in plain.terms
    assert retried.force_closure
    moved = retried.terms["approach_m"]
    assert moved == pytest.approx(0.04)
    np.testing.assert_allclose(retried.pose_object[:3, 3], T[:3, 3] + [-moved, 0, 0],
                               atol=1e-12)


def test_a_verifier_decides_which_grasps_are_good():
    """With a verifier a grasp is good when in force closure and accepted: the verifier sees
    force-closure grasps only, each once, and the good grasps lead the returned list."""
    seen: list[int] = []

    def hand_on_plus_x(grasps):
        assert all(g.force_closure for g in grasps)
        seen.extend(id(g) for g in grasps)
        return [g.pose_object[0, 3] > 0 for g in grasps]

    planner = GraspPlanner("fetch_gripper", "box:0.06:0.05:0.12", verifier=hand_on_plus_x,
                           config=PlannerConfig(steps=1500, seed=3, candidates=40, restarts=0))
    res = planner.plan()
    good = [g.force_closure and bool(planner.verified(g)) for g in res.grasps]
    assert any(good) and not all(good)
    assert good == sorted(good, reverse=True)
    assert len(seen) == len(set(seen))
    for g in res.grasps:
        asked = planner.verified(g)
        assert (asked is not None) == g.force_closure
        if asked:
            assert g.pose_object[0, 3] > 0


@pytest.mark.parametrize("value", [-0.01, 1.0, float("nan"), "0.1", True])
def test_min_epsilon_is_checked(value):
    with pytest.raises(InputError, match="min_epsilon"):
        PlannerConfig(min_epsilon=value)


def test_min_epsilon_decides_which_grasps_are_good():
    """A grasp below ``min_epsilon`` is not good: the good ones lead the list and all reach
    it, the verifier never sees the weak ones, and None takes the hand's own floor."""
    kw = dict(steps=1500, seed=3, candidates=40, restarts=0)
    obj = "box:0.06:0.05:0.12"
    free = GraspPlanner("fetch_gripper", obj, config=PlannerConfig(**kw, min_epsilon=0.0))
    eps = sorted(g.epsilon for g in free.plan().grasps if g.force_closure)
    floor = eps[len(eps) // 2]  # about half of the force-closure grasps fall below it
    seen: list[float] = []

    def accept_all(grasps):
        seen.extend(g.epsilon for g in grasps)
        return [True] * len(grasps)

    strict = GraspPlanner("fetch_gripper", obj, verifier=accept_all,
                          config=PlannerConfig(**kw, min_epsilon=floor))
    res = strict.plan()
    good = [g.force_closure and g.epsilon >= floor for g in res.grasps]
    assert any(good) and good == sorted(good, reverse=True)
    assert any(g.force_closure and g.epsilon < floor for g in res.grasps)
    assert seen and min(seen) >= floor
    shipped = GraspPlanner("fetch_gripper", obj, config=PlannerConfig(**kw, min_epsilon=None))
    assert shipped.min_epsilon == shipped.hand.min_epsilon == 0.0


def test_min_epsilon_none_takes_the_hand_files_floor(tmp_path):
    src = (HANDS_DIR / "fetch_gripper.yaml").read_text()
    path = tmp_path / "strict_gripper.yaml"
    path.write_text(src.replace("name: fetch_gripper", "name: strict_gripper\nmin_epsilon: 0.04"))
    hand = load_hand(path)
    p = GraspPlanner(hand, "box:0.06:0.05:0.12",
                     config=PlannerConfig(steps=800, candidates=20, restarts=0, min_epsilon=None))
    assert p.min_epsilon == pytest.approx(0.04)
    res = p.plan()
    good = [g.force_closure and g.epsilon >= 0.04 for g in res.grasps]
    assert good == sorted(good, reverse=True)
