"""Result assembly of the note's notebooks, checked against closed forms and limits."""

from __future__ import annotations

import math

import pytest

from trailblazer.note import bodies
from trailblazer.note.data import load_values


@pytest.mark.parametrize("model", bodies.MODELS)
def test_full_scale_geometry_against_the_sphere_cone_closed_form(model):
    # A sphere-cone of nose radius b R and half angle theta: the nose cap is
    # b R (1 - sin theta) long and the cone R (1 - b cos theta) / tan theta.
    models, table1 = load_values("models"), load_values("table1")
    b, theta = models[f"{model}.bluntness"], math.radians(models[f"{model}.half_angle_deg"])
    length_over_radius = b * (1 - math.sin(theta)) + (1 - b * math.cos(theta)) / math.tan(theta)
    geo = bodies.full_scale_geometry(model)
    assert geo["length_over_base_diameter"] == pytest.approx(0.5 * length_over_radius, rel=1e-12)
    assert geo["nose_radius_over_base_radius"] == pytest.approx(b, rel=1e-12)
    d_ft = models["full_scale_base_diameter_in"] / 12.0
    assert geo["full_scale_base_diameter_ft"] == pytest.approx(d_ft, rel=1e-12)
    assert geo["full_scale_base_area_ft2"] == pytest.approx(math.pi / 4 * d_ft**2, rel=1e-12)
    assert geo["cg_over_diameter"] == pytest.approx(table1[f"{model}.cg_body_diameters"],
                                                    rel=1e-12)
    assert geo["cg_over_length"] * geo["length_ft"] == pytest.approx(geo["cg_ft"], rel=1e-12)


@pytest.mark.parametrize("model", bodies.MODELS)
def test_full_scale_geometry_scales_with_the_rival_diameter(model):
    # The c.g. goes as the diameter, the base area as its square.
    models = load_values("models")
    ratio = (models["alternative_full_scale_base_diameter_in"]
             / models["full_scale_base_diameter_in"])
    geo = bodies.full_scale_geometry(model)
    assert geo["cg_ft_alternative_diameter"] / geo["cg_ft"] == pytest.approx(ratio, rel=1e-12)
    assert (geo["full_scale_base_area_ft2_alternative_diameter"]
            / geo["full_scale_base_area_ft2"]) == pytest.approx(ratio**2, rel=1e-12)


def test_flow_limits_against_closed_forms():
    # Newtonian impact 2 sin^2(theta) and its modified form Cp,max sin^2(theta) on the 9-deg
    # cone; the inclination where 2 sin^2 reaches Cp,max; base Cp -1/M^2 and vacuum
    # Cp -2/(gamma M^2); Cp,max of a perfect gas between 1.8 and 2 at hypersonic speed.
    from trailblazer.note import conditions, law_study

    air = conditions.medium("air")
    theta = math.radians(load_values("models")["model1.half_angle_deg"])
    limits = law_study.flow_limits("air")
    cp_max = limits["cp_max"]
    assert 1.8 < cp_max < 2.0
    assert limits["cone_cp_impact"] == pytest.approx(2 * math.sin(theta) ** 2, rel=1e-12)
    assert limits["cone_cp_modified"] == pytest.approx(cp_max * math.sin(theta) ** 2,
                                                       rel=1e-12)
    above = math.radians(limits["impact_exceeds_stagnation_above_deg"])
    assert 2 * math.sin(above) ** 2 == pytest.approx(cp_max, rel=1e-12)
    assert (limits["impact_exceeds_stagnation_above_deg"]
            - limits["impact_exceeds_stagnation_alpha_deg"]) == pytest.approx(
                math.degrees(theta), rel=1e-12)
    assert limits["base_cp"] == pytest.approx(-1 / air.mach**2, rel=1e-12)
    assert limits["vacuum_cp"] == pytest.approx(-2 / (air.gamma * air.mach**2), rel=1e-12)
    # a cone keeps its shock attached to larger angles than a wedge
    assert limits["max_cone_angle_deg"] > limits["max_wedge_angle_deg"] > 0


def test_effect_sentence_words_follow_the_sign_of_the_change():
    from trailblazer.note import law_study

    base = {"cn_slope_per_rad": 1.23456, "stated_cn_slope_below_theory": 0.5}
    note = law_study.effect_sentence({**base, "law": "note", "cn_slope_change_percent": 0.0,
                                      "cn_deficit_explained_fraction": 0.0})
    assert note.startswith("note: the reference, CN slope 1.2346 per rad") and "50%" in note
    lower = law_study.effect_sentence({**base, "law": "x", "cn_slope_change_percent": -10.0,
                                       "cn_deficit_explained_fraction": 0.2})
    assert lower == ("x: lowers the CN slope at alpha = 0 by 10.0 %, explaining 20% of the "
                     "stated 50%")
    higher = law_study.effect_sentence({**base, "law": "y", "cn_slope_change_percent": 5.0,
                                        "cn_deficit_explained_fraction": -0.1})
    assert "raises" in higher and "moving away from the measurement by 10%" in higher
    same = law_study.effect_sentence({**base, "law": "z", "cn_slope_change_percent": 0.0,
                                      "cn_deficit_explained_fraction": 0.0})
    assert "unchanged" in same


def test_effect_sentence_of_the_note_law_quotes_the_computed_slope():
    from trailblazer.note import law_study

    effect = law_study.law_effects("model1", "note")
    assert f"{effect['cn_slope_per_rad']:.4f}" in law_study.effect_sentence(effect)
