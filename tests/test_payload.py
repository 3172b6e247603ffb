"""The bucket load of the section LOAD ON THE BUCKET against the paper's own numbers."""

import pytest

import excavator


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
