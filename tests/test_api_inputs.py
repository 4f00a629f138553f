"""The library API under bad inputs: strings, NaN, out-of-range and empty arguments.

Each case (labelled A01-A66) is a call of a public function and either the error
it must raise with the words its message must hold (the argument, the allowed range and
the value), or, for inputs that are valid, a value checked against something independent.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trailblazer.aero import newtonian as nw
from trailblazer.atmosphere import layered as atm
from trailblazer.flow import baseflow as bf
from trailblazer.flow import gasdynamics as gd
from trailblazer.geometry import shapes
from trailblazer.note import bodies

NAN = float("nan")
LAW = nw.PressureLaw(1.8, 2.0, 1.8)


def _body_alone(**overrides):
    arguments = dict(alpha_deg=10.0, half_angle_deg=9.0, nose_radius=0.5, base_radius=1.0,
                     moment_center_x=1.0, law=LAW)
    arguments.update(overrides)
    return nw.body_alone(**arguments)


# id -> (call, words of the ValueError's message)
ERRORS = {
    "A01": (lambda: gd.cp_max(-3), ["mach must be > 1.0", "got -3.0"]),
    "A02": (lambda: gd.cp_max(0.5), ["mach must be > 1.0", "got 0.5"]),
    "A03": (lambda: gd.cp_max(6.8, gamma=1.0), ["gamma must be > 1.0", "got 1.0"]),
    "A04": (lambda: gd.cp_max(6.8, gamma=0.9), ["gamma must be > 1.0", "got 0.9"]),
    "A05": (lambda: gd.cp_max([6.8, NAN]), ["mach must be finite", "got nan"]),
    "A08": (lambda: gd.normal_shock_mach(0.5), ["mach must be > 1.0", "got 0.5"]),
    "A09": (lambda: gd.normal_shock_pressure_ratio(-2), ["mach must be > 1.0", "got -2.0"]),
    "A10": (lambda: gd.normal_shock_total_pressure_ratio(1.0), ["mach must be > 1.0",
                                                                "got 1.0"]),
    "A11": (lambda: gd.oblique_shock_angle(3, 0.9),
            ["deflection_rad must be <= 0.594694", "attached shock at M = 3.0", "got 0.9"]),
    "A12": (lambda: gd.oblique_shock_angle(0.8, 0.1), ["mach must be > 1.0", "got 0.8"]),
    "A13": (lambda: gd.oblique_shock_angle(3, -0.1), ["deflection_rad must be >= 0",
                                                      "got -0.1"]),
    "A14": (lambda: gd.oblique_shock_deflection(3, 0.1),
            ["shock_angle_rad must be in [asin(1/mach), pi/2]", "0.339837", "got 0.1"]),
    "A15": (lambda: gd.prandtl_meyer_angle(0.9), ["mach must be >= 1.0", "got 0.9"]),
    "A16": (lambda: gd.inverse_prandtl_meyer(3.0), ["nu_rad must be in [0, 2.276853)",
                                                    "got 3.0"]),
    "A17": (lambda: gd.inverse_prandtl_meyer(-0.1), ["nu_rad must be in [0, 2.276853)",
                                                     "got -0.1"]),
    "A18": (lambda: gd.stagnation_temperature_ratio(-1), ["mach must be >= 0.0", "got -1.0"]),
    "A19": (lambda: gd.area_ratio(0), ["mach must be > 0.0", "got 0.0"]),
    "A20": (lambda: gd.cone_flow(6.8, math.radians(80)), ["cone_half_angle_rad",
                                                          "detached shock at M = 6.8"]),
    "A21": (lambda: gd.cone_flow(6.8, -0.1), ["cone_half_angle_rad must be in [1e-06",
                                              "got -0.1"]),
    "A22": (lambda: gd.cone_flow(1.0, 0.1), ["mach must be > 1.0", "got 1.0"]),
    "A23": (lambda: gd.cone_flow(6.8, 9), ["cone_half_angle_rad must be in [1e-06",
                                           "got 9.0"]),
    # A25, A26 tried the superseded gasdynamics base-turn path (deleted, issue 12); the same
    # inputs now go to its replacement in flow.baseflow.
    "A25": (lambda: bf.shoulder_turn_angle(bf.sharp_cone_shoulder_state(6.8, 0.157), 100.0),
            ["base_pressure_ratio must be in [0.0, 2.876", "got 100.0"]),
    "A26": (lambda: bf.shoulder_turn_angle(bf.sharp_cone_shoulder_state(6.8, 0.157), -1.0),
            ["base_pressure_ratio must be > 0.0", "got -1.0"]),
    "A27": (lambda: gd.max_oblique_deflection(np.array([2, 0.5])), ["mach must be > 1.0",
                                                                     "got 0.5"]),
    "A28": (lambda: atm.ardc1959(-500), ["altitude_m must be in [0, 106763.5] m",
                                         "got -500.0 m"]),
    "A29": (lambda: atm.ardc1959(2e5), ["altitude_m must be in [0, 106763.5] m",
                                        "got 200000.0 m"]),
    "A30": (lambda: atm.ardc1959(NAN), ["altitude_m must be finite", "got nan"]),
    "A31": (lambda: atm.ardc1959([1000, NAN]), ["altitude_m must be finite", "got nan"]),
    "A32": (lambda: atm.ardc1959_ft(1e6), ["altitude_ft must be in [0, 350274] ft",
                                           "got 1000000.0 ft"]),
    "A33": (lambda: atm.ardc1959(None), ["altitude_m must be finite", "got nan"]),
    "A34": (lambda: atm.geopotential_altitude(-7e6), ["altitude_m must be > -6356766.0",
                                                      "got -7000000.0"]),
    "A35": (lambda: atm.geometric_altitude(7e6), ["geopotential_m must be <",
                                                  "6356766.0", "got 7000000.0"]),
    "A36": (lambda: shapes.SphereCone(9, 1.2, 1.0), ["bluntness must be in (0.0, 1.0)",
                                                     "got 1.2"]),
    "A37": (lambda: shapes.SphereCone(9, 1.0, 1.0), ["bluntness must be in (0.0, 1.0)",
                                                     "got 1.0"]),
    "A38": (lambda: shapes.SphereCone(9, 0.0, 1.0), ["bluntness must be in (0.0, 1.0)",
                                                     "got 0.0"]),
    "A39": (lambda: shapes.SphereCone(190, 0.5, 1.0), ["half_angle_deg must be in (0.0, 90.0)",
                                                       "got 190.0 deg"]),
    "A40": (lambda: shapes.SphereCone(9, 0.5, -1), ["base_diameter must be > 0.0",
                                                    "got -1.0"]),
    "A41": (lambda: shapes.SphereCone(9, NAN, 1), ["bluntness must be finite", "got nan"]),
    "A43": (lambda: shapes.SphereCone(9, True, 1), ["bluntness must be in (0.0, 1.0)",
                                                    "got 1.0"]),
    "A44": (lambda: bodies.body("model3"), ["model must be one of ('model1', 'model2')",
                                            "got 'model3'"]),
    "A45": (lambda: bodies.body("model1", scale="0.5"), ["scale must be one of", "got '0.5'"]),
    "A46": (lambda: bodies.body("model1", base_diameter_in=-3), ["base_diameter_in must be > 0",
                                                                 "got -3.0"]),
    "A47": (lambda: bodies.configuration("model1", "wings"), ["configuration must be one of",
                                                              "got 'wings'"]),
    "A48": (lambda: shapes.boundary_angle_deg(9, 1.5, 0.1),
            ["lip_radius_over_base_radius must be in (0, 1)", "got 1.5"]),
    "A49": (lambda: shapes.length_over_diameter(9, 2), ["bluntness must be in (0.0, 1.0)",
                                                        "got 2.0"]),
    "A50": (lambda: bodies.implied_full_scale_diameter_in(-2, "model1", "0.102", "x"),
            ["what must be one of ('length', 'base_diameter', 'cg')", "got 'x'"]),
    "A51": (lambda: nw.check_alpha_deg(190), ["alpha_deg must be in [0.0, 180.0] deg",
                                              "got 190.0 deg"]),
    "A52": (lambda: nw.check_alpha_deg(-5), ["alpha_deg must be in [0.0, 180.0] deg",
                                             "got -5.0 deg"]),
    "A53": (lambda: nw.check_alpha_deg([0, NAN]), ["alpha_deg must be finite", "got nan"]),
    "A54": (lambda: nw.impact_cp(0.5, cp_max=3), ["cp_max must be in [1e-12, 2.0]", "got 3.0"]),
    "A55": (lambda: nw.impact_cp([0.5, NAN]), ["sin_delta must be finite", "got nan"]),
    "A56": (lambda: nw.impact_cp(5.0), ["sin_delta must be in [-1, 1]", "got 5.0"]),
    "A57": (lambda: _body_alone(alpha_deg=-10), ["alpha_deg must be in [0.0, 180.0]",
                                                 "got -10.0"]),
    "A57b": (lambda: _body_alone(nose_radius=2.0), ["nose_radius must be in [0.0, 1.0]",
                                                    "got 2.0"]),
    "A58": (lambda: _body_alone(nose_radius=-0.5), ["nose_radius must be in [0.0, 1.0]",
                                                    "got -0.5"]),
    "A59": (lambda: _body_alone(half_angle_deg=0.0), ["half_angle_deg must be in [1e-09",
                                                      "got 0.0 deg"]),
    "A60": (lambda: _body_alone(moment_center_x=NAN), ["moment_center_x must be finite",
                                                       "got nan"]),
    "A61": (lambda: _body_alone(n_nodes=0), ["n_nodes must be an integer >= 1", "got 0"]),
    "A61b": (lambda: _body_alone(n_nodes=2.5), ["n_nodes must be an integer", "got 2.5"]),
    "A62": (lambda: _body_alone(alpha_deg=np.array([[0.0, 10.0]])),
            ["alpha_deg must be a scalar or 1-D array", "got shape (1, 2)"]),
    "A64": (lambda: nw.sphere_cone_coefficients(bodies.body("model1"), 200, law=LAW,
                                                moment_center_x=1.0),
            ["alpha_deg must be in [0.0, 180.0] deg", "got 200.0 deg"]),
    "A65": (lambda: gd.cp_max([6.8, 21.2], gamma=[1.4, 1.67, 1.2]),
            ["shapes do not broadcast together", "mach (2,)", "gamma (3,)"]),
    "A66": (lambda: gd.normal_shock_mach(math.inf), ["mach must be finite", "got inf"]),
}


@pytest.mark.parametrize("case", sorted(ERRORS))
def test_api_errors_name_argument_range_and_value(case):
    call, words = ERRORS[case]
    with pytest.raises(ValueError) as info:
        call()
    for word in words:
        assert word in str(info.value), f"{case}: {word!r} not in {str(info.value)!r}"


def _cp_max_limit(gamma):
    """Cp,max as M -> infinity, from the Rayleigh pitot formula: an independent closed form."""
    return (2.0 / gamma) * ((gamma + 1.0) ** 2 / (4.0 * gamma)) ** (gamma / (gamma - 1.0)) * (
        2.0 * gamma / (gamma + 1.0))


def test_string_mach_is_the_number():
    assert gd.cp_max("6.8") == gd.cp_max(6.8)


@pytest.mark.parametrize("mach", [1e160, 1e200, 1e300])
def test_huge_mach_gives_the_limit_not_nan(mach):
    with np.errstate(all="raise"):  # no overflow warning either
        value = gd.cp_max(mach)
    assert value == pytest.approx(_cp_max_limit(1.4), rel=1e-14)
    assert gd.cp_max([6.8, mach])[1] == pytest.approx(_cp_max_limit(1.4), rel=1e-14)


def test_shoulder_expansion_to_half_the_pressure_turns_the_flow():
    # (A24 tried the deleted gasdynamics.expansion_turn_angle; its replacement:) expanding the
    # shoulder gas to half its pressure turns the flow by a finite positive angle.
    state = bf.sharp_cone_shoulder_state(6.8, 0.157)
    nu = bf.shoulder_turn_angle(state, 0.5 * state.pressure_ratio)
    assert math.isfinite(nu) and nu > 0.0


def test_string_dimension_is_stored_as_the_checked_float():
    body = shapes.SphereCone(9, "0.5", 1)
    assert body.bluntness == 0.5 and isinstance(body.bluntness, float)
    assert body.nose_radius == 0.25  # (review: TypeError here)
    with pytest.raises(ValueError, match=r"bluntness must be a single number"):
        shapes.SphereCone(9, [0.5, 0.6], 1)


def test_empty_alpha_gives_empty_coefficients():
    result = _body_alone(alpha_deg=np.array([]))
    assert result.CN.shape == (0,) and result.CA.shape == (0,) and result.Cm.shape == (0,)


def test_impact_cp_allows_the_rounding_of_a_unit_sine():
    assert nw.impact_cp(1.0 + 1e-12, cp_max=2.0) == pytest.approx(2.0, rel=1e-11)
