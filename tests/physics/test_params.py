"""Physics parameter file: defaults, overrides, validation, contact models."""

from __future__ import annotations

import math

import pytest

from reachgrasp.errors import InputError
from reachgrasp.physics.params import ContactModel, contact_models, load_params


def test_defaults_come_from_the_shipped_file(params):
    import yaml

    from reachgrasp.physics.params import DEFAULT_PARAMS

    raw = yaml.safe_load(DEFAULT_PARAMS.read_text())
    assert params.timestep == raw["timestep"]
    assert params.protocol.lift_height_m == raw["protocol"]["lift_height_m"]
    assert params.hand.prismatic.force_limit == raw["hand"]["prismatic"]["force_limit"]
    assert params.hand.link_mass("barrett")["palm"] == pytest.approx(0.506)


def test_user_file_overrides_key_by_key(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("timestep: 0.001\nprotocol: {hold_s: 1.5}\nhand: {revolute: {kp: 5.0}}\n")
    p = load_params(f)
    assert p.timestep == 0.001 and p.protocol.hold_s == 1.5 and p.hand.revolute.kp == 5.0
    base = load_params()
    assert p.protocol.lift_s == base.protocol.lift_s  # untouched keys keep their defaults
    assert p.hand.revolute.force_limit == base.hand.revolute.force_limit
    assert p.source == str(f)


def test_the_proof_lift_is_set_in_the_file(params):
    assert params.proof_contact() == ContactModel("soft", 0.5)
    assert params.proof.max_drop_m < params.protocol.success_drop_m  # a margin
    p = load_params(proof={"model": "rigid", "friction": 0.8, "max_drop_m": 0.005})
    assert p.proof_contact() == ContactModel("rigid", 0.8) and p.proof.max_drop_m == 0.005


def test_per_hand_overrides_apply_only_to_that_hand(params):
    p = load_params(hand={"per_hand": {"barrett": {"revolute": {"force_limit": 9.0}}}})
    assert p.hand.for_hand("barrett").revolute.force_limit == 9.0
    assert p.hand.for_hand("fetch_gripper").revolute.force_limit == params.hand.revolute.force_limit


@pytest.mark.parametrize("override, needle", [
    ({"timestep": -1}, "timestep"),
    ({"protocl": {}}, "protocl"),
    ({"protocol": {"hold": 1}}, "protocol.hold"),
    ({"contact": {"soft_condim": 5}}, "soft_condim"),
    ({"contact": {"solref": [0.01]}}, "solref"),
    ({"solver": {"multiccd": "yes"}}, "multiccd"),
    ({"hand": {"coupling": "loose"}}, "coupling"),
    ({"proof": {"model": "sticky"}}, "proof.model"),
    ({"proof": {"friction": 0}}, "proof.friction"),
    ({"proof": {"max_drop_m": -0.01}}, "proof.max_drop_m"),
])
def test_bad_parameters_give_one_line_errors(override, needle):
    with pytest.raises(InputError) as e:
        load_params(**override)
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="not found"):
        load_params(tmp_path / "nope.yaml")


def test_contact_models_and_their_mujoco_parameters(params):
    models = contact_models()
    assert [(m.name, m.friction) for m in models] == [
        ("rigid", 1.0), ("rigid", 0.5), ("soft", 1.0), ("soft", 0.5)]
    c = params.contact
    rigid, soft = ContactModel("rigid", 0.5), ContactModel("soft", 0.5)
    assert rigid.condim(c) == 3 and rigid.friction_triple(c) == (0.5, 0.0, 0.0)
    assert soft.condim(c) == c.soft_condim
    mu, tors, _ = soft.friction_triple(c)
    assert mu == 0.5 and tors == pytest.approx(3 * math.pi / 16 * 0.5 * c.patch_radius)
    with pytest.raises(InputError):
        ContactModel("sticky", 1.0)
    with pytest.raises(InputError):
        ContactModel("soft", float("nan"))
