"""The bucket load of the section LOAD ON THE BUCKET against the paper's own numbers."""

import json

import pytest

import excavator
from excavator.cli import main


def test_sae_j296_heaped_load_is_the_papers(params):
    load = excavator.bucket_load(params, "sae")
    assert load.heaped_volume == pytest.approx(0.0723, abs=5e-5)  # paper: V_h = 0.072 m^3
    assert load.mass == pytest.approx(86.78, abs=5e-3)  # paper: m_C = 86.78 kg


def test_cece_heaped_load(params):
    load = excavator.bucket_load(params, "cece")
    assert load.heaped_volume == pytest.approx(0.0617, abs=5e-5)  # the conventions page: 0.0617 m^3
    assert load.mass == pytest.approx(74.08, abs=5e-3)  # the conventions page: 74.08 kg


def test_volumes_add_up_and_scale_with_density(params):
    load = excavator.bucket_load(params, "sae", soil_density=1800.0)
    assert load.heaped_volume == pytest.approx(load.struck_volume + load.excess_volume)
    # eq. 30 by hand: P_area (W_f + W_r) / 2
    assert load.struck_volume == pytest.approx(0.11 * (0.47 + 0.46) / 2)
    assert load.mass == pytest.approx(1800.0 * load.heaped_volume)


def test_model_payload_choices(params):
    assert excavator.machine.resolve_payload(params, "none") == 0.0
    assert excavator.machine.resolve_payload(params, 120.0) == 120.0
    assert excavator.machine.resolve_payload(params, "cece") == pytest.approx(74.08, abs=5e-3)
    for bad in ("gravel", -1.0, float("nan")):
        with pytest.raises(excavator.ExcavatorError):
            excavator.machine.resolve_payload(params, bad)


@pytest.mark.parametrize("mass", [0.0, 1.0, 86.78, 400.0])
def test_with_payload_is_the_xacro_built_loaded_model(params, rng, mass):
    """``with_payload`` adds the payload by Pinocchio's inertia algebra; the URDF of the
    loaded machine, built by xacro and parsed by Pinocchio, folds it into the bucket: RNEA,
    CRBA and ABA agree at random states to 1e-12 relative."""
    import numpy as np
    import pinocchio as pin

    from excavator.machine.description import urdf_text

    model = excavator.load_model(params, 250.0).with_payload(mass)
    built = pin.buildModelFromXML(urdf_text(params, mass))
    built.gravity.linear = np.array([0.0, 0.0, -params.gravity])
    data = built.createData()
    for _ in range(20):
        q = rng.uniform(params.lower_limits, params.upper_limits)
        v, a, tau = rng.normal(size=(3, 4)) * [[1], [3], [1e4]]
        pairs = (
            (pin.rnea(model.model, model.data, q, v, a), pin.rnea(built, data, q, v, a)),
            (pin.crba(model.model, model.data, q), pin.crba(built, data, q)),
            (pin.aba(model.model, model.data, q, v, tau), pin.aba(built, data, q, v, tau)),
        )
        for ours, theirs in pairs:
            assert np.abs(ours - theirs).max() <= 1e-12 * np.abs(theirs).max()
    assert model.payload_mass == mass


def test_the_payload_alone_is_the_difference_of_two_machines(params, rng):
    """The payload on massless links gives the torques a loaded machine adds to the empty
    one: linear in the mass (eq. 32)."""
    import numpy as np

    from excavator.dynamics.algorithms import inverse_dynamics

    empty = excavator.load_model(params, "none")
    q = rng.uniform(params.lower_limits, params.upper_limits, (30, 4))
    qd, qdd = rng.normal(size=(2, 30, 4))
    difference = inverse_dynamics(empty.with_payload(50.0), q, qd, qdd) - inverse_dynamics(
        empty, q, qd, qdd
    )
    alone = inverse_dynamics(empty.payload_alone(50.0), q, qd, qdd)
    assert np.abs(alone - difference).max() <= 1e-9 * np.abs(difference).max()
    unit = inverse_dynamics(empty.payload_alone(1.0), q, qd, qdd)
    assert np.abs(50.0 * unit - alone).max() <= 1e-12 * np.abs(alone).max()


def _without(edited_params, *sections):
    return edited_params(lambda raw: [raw.pop(section) for section in sections])


def test_a_file_without_a_bucket_defaults_to_no_payload_and_takes_a_mass(capsys, edited_params):
    path = _without(edited_params, "bucket")
    assert main(["forces", "--params", str(path), "--samples", "3"]) == 0
    assert "payload 0.00 kg" in capsys.readouterr().out
    assert main(["forces", "--params", str(path), "--samples", "3", "--payload-mass", "50"]) == 0
    assert "payload 50.00 kg" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("sections", "argv", "message"),
    [
        (
            ("bucket",),
            ["forces", "--payload", "sae"],
            "a rated load (sae) needs the bucket section",
        ),
        (("bucket",), ["payload"], "needs the bucket section (P_area, W_f, W_r, L_b)"),
        (
            ("bucket",),
            ["cycle"],
            "the cycle (the cut's width, the bucket's capacity) needs the bucket",
        ),
        (
            ("soil",),
            ["forces"],
            "a rated load needs the soil's density: the file has no soil section",
        ),
    ],
)
def test_a_missing_optional_section_is_named_in_one_line(
    capsys, edited_params, sections, argv, message
):
    path = _without(edited_params, *sections)
    assert main([*argv, "--params", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err


def test_without_soil_a_given_density_makes_the_rated_load(capsys, edited_params, params):
    path = _without(edited_params, "soil")
    argv = ["payload", "--params", str(path), "--soil-density", str(params.soil_density)]
    assert main([*argv, "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["mass"] == pytest.approx(86.78, abs=5e-3)  # paper
