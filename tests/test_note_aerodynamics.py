"""The note's aerodynamic results (notebook 07's builder) against independent values."""

from __future__ import annotations

import numpy as np
import pytest

from trailblazer.aero import panel
from trailblazer.aero.newtonian import PressureLaw, sphere_cone_coefficients
from trailblazer.note import bodies, conditions
from trailblazer.note.aerodynamics import (
    PanelSweep,
    air_extras,
    body_alone_summary,
    ca_order_angles_deg,
    model_results,
    ordering_in_words,
    panel_summary,
    prose_values,
)

AIR_TEST = conditions.medium("air")
AIR = PressureLaw.note(AIR_TEST.mach, AIR_TEST.gamma)


def _sweep(model, n_around=24, n_along=12):
    faces = {c: panel.face_geometry(bodies.configuration_mesh(model, c, n_around=n_around,
                                                              n_along=n_along))
             for c in bodies.CONFIGURATIONS}
    return PanelSweep(model, faces, AIR.nose)


def test_sweep_equals_the_panel_method_and_caches():
    sweep = _sweep("model1")
    body = bodies.body("model1")
    direct = panel.coefficients(sweep.faces["nozzle"], 40.0, AIR.nose,
                                bodies.moment_center_x("model1"), body.base_area,
                                body.base_diameter)
    assert sweep.at("nozzle", 40.0) == (direct["CN"], direct["CA"], direct["Cm"])
    assert sweep.at("nozzle", 40.0) is sweep.at("nozzle", 40.0)


@pytest.mark.parametrize("model", bodies.MODELS)
def test_body_alone_slope_and_maximum_against_the_exact_tables(model):
    alpha = np.linspace(0.0, 180.0, 361)
    body, xm = bodies.body(model), bodies.moment_center_x(model)
    table = sphere_cone_coefficients(body, alpha, law=AIR, moment_center_x=xm)
    near = sphere_cone_coefficients(body, [0.0, 0.01, 0.02], law=AIR, moment_center_x=xm)
    s = body_alone_summary(model, AIR, table, near, search=True, scan_step_deg=2.0)
    # Independent: a central difference of the exact theory at 0.5 deg, and the table's own
    # maximum on its 0.5-deg grid.
    d = sphere_cone_coefficients(body, [0.0, 0.5], law=AIR, moment_center_x=xm)
    assert s["cn_slope_per_rad"] == pytest.approx(float(d.CN[1]) / np.radians(0.5), rel=2e-3)
    assert s["alpha_cn_max_deg"] == pytest.approx(float(alpha[np.argmax(table.CN)]), abs=0.5)
    assert s["cn_max"] >= float(table.CN.max()) - 1e-12
    # Both bodies are statically stable about alpha = 0 in the theory (p. 6).
    assert s["cm_slope_per_rad"] < 0.0 and 0.0 in s["stable_trim_angles_deg"]
    extras = air_extras(model, table)
    assert extras["ca_alpha180"] == pytest.approx(float(table.CA[-1]))


def test_helium_grid_has_no_interior_maximum():
    alpha = np.linspace(0.0, 56.0, 113)
    body, xm = bodies.body("model1"), bodies.moment_center_x("model1")
    law = PressureLaw.note(conditions.medium("helium").mach, conditions.medium("helium").gamma)
    table = sphere_cone_coefficients(body, alpha, law=law, moment_center_x=xm)
    near = sphere_cone_coefficients(body, [0.0, 0.01, 0.02], law=law, moment_center_x=xm)
    s = body_alone_summary("model1", law, table, near, search=False, scan_step_deg=2.0)
    assert s["alpha_cn_max_deg"] is None and s["cn_max"] is None


def test_panel_summary_body_is_close_to_the_exact_theory():
    sweep = _sweep("model2")
    pan = panel_summary(sweep, AIR, onset_limit_deg=20.0, onset_mesh_deg=21.0,
                        mesh_label="24x12", n_alpha_plotted=37, scan_step_deg=5.0,
                        effect_threshold=0.02, ca_tie_rtol=0.05)
    # A coarse mesh stays within a few hundredths of the exact body-alone theory.
    assert max(pan["body_minus_exact_max_abs"].values()) < 0.06
    exact = sphere_cone_coefficients(bodies.body("model2"), np.linspace(30, 130, 401),
                                     law=AIR, moment_center_x=bodies.moment_center_x("model2"))
    assert pan["body"]["alpha_cn_max_deg"] == pytest.approx(
        float(exact.alpha_deg[np.argmax(exact.CN)]), abs=3.0)
    assert pan["cn_max_increase_percent_nozzle_antenna"] == pytest.approx(
        100 * (pan["nozzle_antenna"]["cn_max"] / pan["body"]["cn_max"] - 1))


def test_ordering_in_words_keeps_ties_and_order():
    assert ordering_in_words("body=nozzle>nozzle_antenna") == (
        "body alone = with nozzle > with nozzle and antenna")
    assert ordering_in_words("nozzle_antenna>body>nozzle") == (
        "with nozzle and antenna > body alone > with nozzle")


def test_model_results_quote_the_slope_and_share_the_onset_between_gases():
    model = "model2"
    body, xm = bodies.body(model), bodies.moment_center_x(model)
    helium_test = conditions.medium("helium")
    laws = {"air": AIR, "helium": PressureLaw.note(helium_test.mach, helium_test.gamma)}
    grids = {"air": np.linspace(0.0, 180.0, 361), "helium": np.linspace(0.0, 56.0, 113)}
    tables = {k: sphere_cone_coefficients(body, grids[k], law=laws[k], moment_center_x=xm)
              for k in laws}
    near = {k: sphere_cone_coefficients(body, [0.0, 0.01, 0.02], law=laws[k],
                                        moment_center_x=xm) for k in laws}
    entry = model_results(model, laws, tables, near, _sweep(model), onset_limit_deg=20.0,
                          onset_mesh_deg=21.0, mesh_label="24x12", n_alpha_plotted=37)
    # Newtonian shadowing is geometric: helium gets the air onset, on the mesh and in the limit
    assert entry["helium"]["panel"]["antenna_onset_alpha_deg"] == 20.0
    assert entry["helium"]["panel"]["antenna_onset_alpha_deg_mesh"] == 21.0
    # Independent: the CN slope at 0 deg by a one-sided difference of the exact theory
    d = sphere_cone_coefficients(body, [0.0, 0.5], law=AIR, moment_center_x=xm)
    values = prose_values(entry)
    assert values["cn_slope"] == pytest.approx(float(d.CN[1]) / np.radians(0.5), rel=2e-3)
    # the helium grid stops at 56 deg: no interior maximum there, one in air
    assert entry["helium"]["alpha_cn_max_deg"] is None and values["alpha_cn_max"] > 56.0
    step = float(np.diff(tables["air"].alpha_deg).max())
    assert values["alpha_cn_max"] == pytest.approx(
        float(tables["air"].alpha_deg[np.argmax(tables["air"].CN)]), abs=step)
    assert values["antenna_onset"] == 20.0 and values["antenna_onset_mesh"] == 21.0
    # the |CA| ordering near 180 deg, in the words of the notebook's text
    for a_end in ca_order_angles_deg():
        order = entry["panel"][f"abs_ca_order_at_{a_end:g}"]
        assert values[f"ca_order_{a_end:g}"] == ordering_in_words(order)
    # from the start of the neutral range to 180 deg only the flat base is wetted: Cm = 0
    beyond = tables["air"].alpha_deg >= values["neutral_start"]
    assert 150.0 < values["neutral_start"] < 180.0
    # closed form: cone and nose cap are both in Newtonian shadow from 180 deg - theta_c on
    assert values["neutral_start"] == pytest.approx(180.0 - body.half_angle_deg, abs=step)
    assert np.abs(tables["air"].Cm[beyond]).max() < 1e-9
