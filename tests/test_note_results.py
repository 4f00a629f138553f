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
