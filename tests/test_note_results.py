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
    # Rayleigh's pitot formula: stagnation pressure behind a normal shock over p_inf
    g, m = air.gamma, air.mach
    pitot = (((g + 1) ** 2 * m * m / (4 * g * m * m - 2 * (g - 1))) ** (g / (g - 1))
             * (1 - g + 2 * g * m * m) / (g + 1))
    assert cp_max == pytest.approx(2 / (g * m * m) * (pitot - 1), rel=1e-12)
    # Prandtl-Meyer: the largest turn from M to vacuum is nu_max - nu(M)
    k = math.sqrt((g + 1) / (g - 1))
    nu = k * math.atan(math.sqrt(m * m - 1) / k) - math.atan(math.sqrt(m * m - 1))
    assert limits["max_expansion_turn_deg"] == pytest.approx(
        math.degrees(math.pi / 2 * (k - 1) - nu), rel=1e-12)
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
    # the largest attached wedge angle: the maximum over the shock angle of the theta-beta-M
    # relation; a cone keeps its shock attached to larger angles than a wedge
    from scipy.optimize import minimize_scalar

    def deflection(beta):
        return math.atan(2 / math.tan(beta) * (m * m * math.sin(beta) ** 2 - 1)
                         / (m * m * (g + math.cos(2 * beta)) + 2))

    best = minimize_scalar(lambda b: -deflection(b), bounds=(math.asin(1 / m), math.pi / 2),
                           method="bounded", options={"xatol": 1e-12})
    assert limits["max_wedge_angle_deg"] == pytest.approx(math.degrees(-best.fun), rel=1e-8)
    assert limits["max_cone_angle_deg"] > limits["max_wedge_angle_deg"]
    # the tangent-wedge Cp of the 9-deg generator: the oblique shock of that deflection,
    # Cp = 4 (M^2 sin^2(beta) - 1) / ((gamma + 1) M^2) on the weak branch
    from scipy.optimize import brentq

    beta = brentq(lambda b: deflection(b) - theta, math.asin(1 / m), best.x, xtol=1e-15)
    assert limits["cone_cp_wedge"] == pytest.approx(
        4 * (m * m * math.sin(beta) ** 2 - 1) / ((g + 1) * m * m), rel=1e-9)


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
    import numpy as np

    from trailblazer.aero.newtonian import PressureLaw, sphere_cone_coefficients
    from trailblazer.note import bodies, conditions, law_study

    effect = law_study.law_effects("model1", "note")
    assert f"{effect['cn_slope_per_rad']:.4f}" in law_study.effect_sentence(effect)
    # Independent: a one-sided difference of the exact sphere-cone theory at 0.5 deg
    air = conditions.medium("air")
    d = sphere_cone_coefficients(bodies.body("model1"), [0.0, 0.5],
                                 law=PressureLaw.note(air.mach, air.gamma),
                                 moment_center_x=bodies.moment_center_x("model1"))
    assert effect["cn_slope_per_rad"] == pytest.approx(float(d.CN[1]) / np.radians(0.5),
                                                       rel=2e-3)
    # the note's law against itself changes nothing; the note's stated deficit (p. 7): 50 %
    assert effect["cn_slope_change_percent"] == 0.0
    assert effect["cn_deficit_explained_fraction"] == 0.0
    assert effect["stated_cn_slope_below_theory"] == 0.50


def _tunnel(name):
    from trailblazer.flow import tunnel

    note = load_values("test_conditions")
    gas = tunnel.AIR if name == "air" else tunnel.HELIUM
    return gas, tunnel.TunnelCondition.from_note_units(
        gas, note[f"{name}.mach"], note[f"{name}.stagnation_pressure"],
        note[f"{name}.stagnation_temperature"])


@pytest.mark.parametrize("name", ["air", "helium"])
def test_tunnel_results_against_the_isentropic_closed_forms(name):
    # T = T0 / (1 + (g - 1) M^2 / 2), V = M sqrt(g R T); a higher Mach number at the same
    # stagnation state gives a colder, thinner stream and a lower Reynolds number.
    from trailblazer.note.conditions import tunnel_results
    from trailblazer.units import FT

    gas, cond = _tunnel(name)
    out = tunnel_results(name, cond)
    g, m = gas.gamma, cond.mach
    t = cond.stagnation_temperature_K / (1 + 0.5 * (g - 1) * m * m)
    assert out["static_temperature_K"] == pytest.approx(t, rel=1e-12)
    assert out["velocity_ft_s"] == pytest.approx(
        m * math.sqrt(g * gas.gas_constant_J_kg_K * t) / FT, rel=1e-12)
    # p = p0 (T / T0)^(g / (g - 1)); Re/ft = rho V / mu(T) with the medium's default law
    from trailblazer.flow.transport import viscosity

    p = cond.stagnation_pressure_Pa * (t / cond.stagnation_temperature_K) ** (g / (g - 1))
    assert out["static_pressure_Pa"] == pytest.approx(p, rel=1e-12)
    rho = p / (gas.gas_constant_J_kg_K * t)
    re_per_ft = rho * out["velocity_ft_s"] * FT / float(viscosity(gas.name, t)) * FT
    assert out["reynolds_per_ft"] == pytest.approx(re_per_ft, rel=1e-12)
    low, high = out["reynolds_per_ft_mach_band"]
    assert low > out["reynolds_per_ft"] > high
    note_re = load_values("test_conditions")[f"{name}.reynolds_per_ft"]
    assert out["reynolds_difference_percent_vs_note"] == pytest.approx(
        100 * (out["reynolds_per_ft"] / note_re - 1), rel=1e-12)
    # against the note's stated Reynolds number (p. 4): within 5 % (air -4.2 %, helium +1.0 %
    # with the default viscosity laws)
    assert abs(out["reynolds_difference_percent_vs_note"]) < 5.0
    if name == "air":     # Sutherland's law and R of air typed here, not read from the package
        mu = 1.458e-6 * t ** 1.5 / (t + 110.4)
        rho_air = p / (287.05 * t)
        assert out["reynolds_per_ft"] == pytest.approx(
            rho_air * out["velocity_ft_s"] * FT / mu * FT, rel=1e-12)
    # the default viscosity law is the first of the medium's laws
    first = next(iter(out["reynolds_per_ft_by_viscosity_law"].values()))
    assert first == pytest.approx(out["reynolds_per_ft"], rel=1e-12)
    assert (out["reynolds_per_ft_mach_band_by_viscosity_law"][
        next(iter(out["reynolds_per_ft_by_viscosity_law"]))] == pytest.approx([low, high]))


def test_tunnel_results_refuses_a_condition_of_the_other_gas():
    from trailblazer.note.conditions import tunnel_results

    with pytest.raises(ValueError, match="medium 'helium' but the stagnation state is of 'air'"):
        tunnel_results("helium", _tunnel("air")[1])


def test_tunnel_results_reference_reynolds_is_rho_v_over_the_reference_viscosity():
    from trailblazer.note.conditions import tunnel_results
    from trailblazer.units import FT

    gas, cond = _tunnel("air")
    out = tunnel_results("air", cond)
    rho = out["static_pressure_Pa"] / (gas.gas_constant_J_kg_K * out["static_temperature_K"])
    v = out["velocity_ft_s"] * FT
    assert out["reynolds_per_ft_reference_viscosity"] == pytest.approx(
        rho * v / out["reference_viscosity_Pa_s"] * FT, rel=1e-9)


def _states():
    from trailblazer.note.base_turn import shoulder_states

    note = load_values("test_conditions")
    cone = math.radians(load_values("models")["model1.half_angle_deg"])
    return shoulder_states(note["flow_turn.mach"], cone)


def test_turn_curves_start_from_no_turn_at_the_shoulder_pressure():
    # At p_b = p_e the gas does not expand: no turn; the turn grows as p_b falls.
    import numpy as np

    from trailblazer.note.base_turn import TURN_CURVE_COLUMNS, turn_curves

    states = _states()
    curves = turn_curves(states, 11)
    assert list(curves.columns) == list(TURN_CURVE_COLUMNS)
    assert list(curves["shoulder_gas"].unique()) == list(states)
    for key, st in states.items():
        sub = curves[curves["shoulder_gas"] == key]
        assert len(sub) == 11
        assert sub["base_pressure_ratio"].iloc[0] == pytest.approx(0.02)
        assert sub["base_pressure_ratio"].iloc[-1] == pytest.approx(st.pressure_ratio)
        assert sub["turn_angle_deg"].iloc[-1] == pytest.approx(0.0, abs=1e-9)
        assert np.all(np.diff(sub["turn_angle_deg"]) < 0)


def test_headline_turns_are_prandtl_meyer_turns_to_the_rule_pressures():
    # Independently of the package's expansion: the turn is nu(M_b) - nu(M_e), with M_b from
    # the isentropic pressure ratio p_b / p_e.
    from trailblazer.flow import baseflow
    from trailblazer.note.base_turn import headline_turns, turn_summary

    note = load_values("test_conditions")
    g = 1.4

    def nu(m):
        k = math.sqrt((g + 1) / (g - 1))
        return k * math.atan(math.sqrt(m * m - 1) / k) - math.atan(math.sqrt(m * m - 1))

    def mach_after(m, pressure_ratio):
        total = (1 + 0.5 * (g - 1) * m * m) * pressure_ratio ** (-(g - 1) / g)
        return math.sqrt(2 * (total - 1) / (g - 1))

    states = _states()
    pb = baseflow.base_pressure_ratio_high_mach(note["flow_turn.mach"])
    summary = turn_summary(states, states, pb, 220.0, note["flow_turn.frozen"],
                           note["physical_boundary_angle"])
    out = headline_turns(summary, states)
    for key, gas in (("sharp_cone_edge", "sharp_cone_edge"),
                     ("normal_shock_gas", "normal_shock_gas")):
        st = states[key]
        expected = math.degrees(nu(mach_after(st.mach, pb / st.pressure_ratio)) - nu(st.mach))
        assert out[f"frozen_deg_{gas}"] == pytest.approx(expected, rel=1e-6)
    assert out["local_mach_sharp"] == out["cone_surface_mach"] == states["sharp_cone_edge"].mach
    assert out["local_mach_normal_shock"] == states["normal_shock_gas"].mach


def test_chapter_results_keep_the_study_and_key_claims_by_id():
    from trailblazer.note.study.tables import FEASIBLE_KEYS, chapter_results

    feasible = {k: [k] for k in FEASIBLE_KEYS} | {"best_count": 3, "extra": "dropped"}
    result = {
        "summary": {"a": {"claim_id": "C1", "description": "words", "min": 1.0},
                    "b": {"claim_id": None, "description": "more words", "min": 2.0}},
        "feasible": {"motion": feasible, "all": feasible, "other": feasible},
        "importance": {"p": 0.5}, "factorial_parameters": ["p"], "sobol_parameters": [],
        "design": [{}, {}, {}], "counts": {"points": 3, "runs_computed": 7},
        "settings": {"seed": 1}, "engine_primary": {"rtol": 1e-6}}
    out = chapter_results(result, {"C1": {"low": 1.0}}, "here", 0)
    assert out["summary"] == {"a": {"claim_id": "C1", "min": 1.0},
                              "b": {"claim_id": None, "min": 2.0}}
    assert out["claims"] == {"C1": {"claim_id": "C1", "min": 1.0, "statement_key": "a"}}
    assert set(out["feasible"]) == {"motion", "all"}
    assert set(out["feasible"]["all"]) == set(FEASIBLE_KEYS)
    assert out["counts"] == {"points": 3}          # the cache decides runs_computed
    assert out["design_points"] == 3 and out["factorial_design"] == ""
    assert out["fast"] is False and out["source"] == "here"
    assert out["sensitivity"] == {"C1": {"low": 1.0}}


def test_batch_gap_summary_takes_the_true_median_of_the_claimed_statements():
    # four claimed statements: the median of an even count is the mean of the middle two
    # (0.2 and 0.4), not the upper one; the statement without a claim (gap 9) is left out
    from trailblazer.note.study.tables import batch_gap_summary

    gaps = {"m1_damped_envelope_80kft": 0.1, "m1_undamped_envelope_80kft": 0.4,
            "m1_damped_neck": 0.2, "m1_undamped_neck": 0.8, "m1_antenna_never_exposed": 9.0}
    out = batch_gap_summary({"batch_gap_tolerances": gaps})
    assert out["median"] == pytest.approx(0.3, rel=1e-15)
    assert (out["worst"], out["worst_key"]) == (0.8, "m1_undamped_neck")
    assert out["worst_description"].startswith("model 1 undamped")
