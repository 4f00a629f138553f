"""Tunnel free-stream conditions and viscosity laws."""

import numpy as np
import pytest

from trailblazer.flow.gasdynamics import stagnation_temperature_ratio
from trailblazer.flow.transport import (
    air_viscosity,
    helium_viscosity,
    sutherland_viscosity,
    viscosity,
)
from trailblazer.flow.tunnel import (
    AIR,
    HELIUM,
    TunnelCondition,
    atm_to_pa,
    fahrenheit_to_kelvin,
    free_stream,
    kelvin_to_fahrenheit,
    reynolds_per_ft,
    stagnation_temperature_for_reynolds,
)
from trailblazer.note.data import load_values

NOTE = load_values("test_conditions")


def air_condition():
    return TunnelCondition.from_note_units(AIR, NOTE["air.mach"], NOTE["air.stagnation_pressure"],
                                           NOTE["air.stagnation_temperature"])


def helium_condition(t0_F=None):
    return TunnelCondition.from_note_units(
        HELIUM, NOTE["helium.mach"], NOTE["helium.stagnation_pressure"],
        NOTE["helium.stagnation_temperature"] if t0_F is None else t0_F)


def test_unit_conversions():
    assert fahrenheit_to_kelvin(32.0) == pytest.approx(273.15)
    assert fahrenheit_to_kelvin(550.0) == pytest.approx(560.9278, abs=1e-4)
    assert kelvin_to_fahrenheit(fahrenheit_to_kelvin(90.0)) == pytest.approx(90.0)
    assert atm_to_pa(137.0) == pytest.approx(137 * 101325.0)


@pytest.mark.parametrize("make", [air_condition, helium_condition])
def test_free_stream_closed_form_identities(make):
    cond = make()
    fs = free_stream(cond)
    gas = cond.gas
    # Perfect gas, energy equation and q = gamma p M^2 / 2.
    assert fs.static_pressure_Pa == pytest.approx(
        fs.density_kg_m3 * gas.gas_constant_J_kg_K * fs.static_temperature_K, rel=1e-12)
    t0 = fs.static_temperature_K + fs.velocity_m_s ** 2 * (gas.gamma - 1) / (
        2 * gas.gamma * gas.gas_constant_J_kg_K)
    assert t0 == pytest.approx(cond.stagnation_temperature_K, rel=1e-12)
    assert fs.dynamic_pressure_Pa == pytest.approx(
        0.5 * gas.gamma * fs.static_pressure_Pa * cond.mach ** 2, rel=1e-12)
    assert fs.reynolds_per_ft == pytest.approx(fs.reynolds_per_m * 0.3048)


def test_air_static_temperature_and_note_reynolds_number():
    fs = free_stream(air_condition())
    assert fs.static_temperature_K == pytest.approx(560.9278 / (1 + 0.2 * 6.8 ** 2), rel=1e-6)
    # The note: "about 1.68 x 10^6" per ft (p. 4). Sutherland gives 1.61e6 (-4.2 %); the
    # note's value is not reproduced to better than 5 %, see notebook 05.
    assert fs.reynolds_per_ft == pytest.approx(NOTE["air.reynolds_per_ft"], rel=0.05)


def test_reynolds_number_band_from_mach_accuracy():
    cond = air_condition()
    band = reynolds_per_ft(cond, mach=[6.75, 6.85])
    assert band[0] > free_stream(cond).reynolds_per_ft > band[1]


def test_helium_reynolds_number_at_room_temperature():
    # Re/ft = 8.64e6 (p. 4) is reached at a room-temperature T0 with either helium law.
    for law in ("bird_vhs", "power_0647"):
        t0 = stagnation_temperature_for_reynolds(helium_condition(), NOTE["helium.reynolds_per_ft"],
                                                 law)
        assert 50.0 < kelvin_to_fahrenheit(t0) < 110.0
        assert reynolds_per_ft(helium_condition(), law, stagnation_temperature_K=t0) == (
            pytest.approx(NOTE["helium.reynolds_per_ft"], rel=1e-9))


def test_reynolds_falls_with_stagnation_temperature():
    t0 = np.array([280.0, 300.0, 320.0])
    re = reynolds_per_ft(helium_condition(), stagnation_temperature_K=t0)
    assert np.all(np.diff(re) < 0)
    # Power-law viscosity: Re ~ T0^-(1/2 + omega) at fixed p0 and M.
    assert re[2] / re[0] == pytest.approx((320.0 / 280.0) ** -(0.5 + 0.66), rel=1e-9)


def test_viscosity_laws_against_references():
    # U.S. Standard Atmosphere 1976 sea-level viscosity 1.7894e-5 Pa s at 288.15 K.
    assert sutherland_viscosity(288.15) == pytest.approx(1.7894e-5, rel=5e-5)
    # Bird (1994) table A1: helium 1.865e-5 Pa s at 273 K.
    assert helium_viscosity(273.0) == pytest.approx(1.865e-5)
    assert viscosity("helium", 273.0) == helium_viscosity(273.0)


def test_viscosity_laws_against_pygasflow():
    visc = pytest.importorskip("pygasflow.atd.viscosity")
    t = np.array([50.0, 100.0, 200.0, 300.0, 500.0])
    # Hirschel's power law, coded independently in pygasflow.
    assert air_viscosity(t, "hirschel") == pytest.approx(visc.viscosity_air_power_law(t), rel=1e-12)
    # Bird's VHS helium vs Chapman-Enskog (Lennard-Jones) helium: within 2 % over 50-500 K.
    ce = visc.viscosity_chapman_enskog(t, gas="He")
    assert np.max(np.abs(helium_viscosity(t) / ce - 1)) < 0.02


def test_bad_inputs_raise():
    with pytest.raises(ValueError, match="mach must be > 1"):
        TunnelCondition(AIR, 0.8, 1e5, 300.0)
    with pytest.raises(ValueError, match="temperature_K must be > 0"):
        air_viscosity(-1.0)
    with pytest.raises(ValueError, match="law must be one of"):
        air_viscosity(100.0, "keyes")
    with pytest.raises(ValueError, match="not reached"):
        stagnation_temperature_for_reynolds(helium_condition(), 1e3)
    assert stagnation_temperature_ratio(0.0) == 1.0


def test_nitrogen_saturation_at_triple_point_and_normal_boiling_point():
    from trailblazer.flow.tunnel import nitrogen_saturation_temperature_K

    assert nitrogen_saturation_temperature_K(12520.0) == pytest.approx(63.15, abs=1e-9)
    # NIST: normal boiling point 77.355 K. Constant latent heat gives 78.65 K, 1.68 % (1.30 K)
    # high; the tolerance is what the function achieves. That is ample for the C06 verdict
    # (05_test_conditions): at the M 6.8 static pressure (294 Pa, sublimation branch, exact at
    # the triple point where the curve is anchored) the frost point is 48.1 K against a static
    # temperature of 54.7 K, a 6.6 K margin; even a 20 % error in the sublimation enthalpy
    # moves the frost point at 294 Pa by only -2.7/+2.0 K (45.4 K / 50.1 K).
    assert nitrogen_saturation_temperature_K(101325.0) == pytest.approx(77.355, rel=0.017)
    low = nitrogen_saturation_temperature_K(np.array([10.0, 100.0, 1000.0]))
    assert np.all(np.diff(low) > 0) and np.all(low < 63.15)


def test_air_tunnel_free_stream_is_above_nitrogen_saturation():
    # p. 4: 550 F stagnation temperature "was sufficient to prevent the liquefaction of air".
    from trailblazer.flow.tunnel import nitrogen_saturation_temperature_K

    fs = free_stream(air_condition())
    assert fs.static_temperature_K > nitrogen_saturation_temperature_K(fs.static_pressure_Pa)


def test_nitrogen_saturation_rejects_non_positive_pressure():
    from trailblazer.flow.tunnel import nitrogen_saturation_temperature_K

    with pytest.raises(ValueError, match="pressure_Pa"):
        nitrogen_saturation_temperature_K(0.0)


def test_nitrogen_saturation_rejects_pressure_above_critical():
    # Critical pressure of nitrogen 3.3958 MPa (NIST): 1e9 Pa used to return -985 K.
    from trailblazer.flow.tunnel import nitrogen_saturation_temperature_K

    with pytest.raises(ValueError, match=r"pressure_Pa must be in \[0.0, 3390000.0\] Pa"):
        nitrogen_saturation_temperature_K(1e9)
    assert nitrogen_saturation_temperature_K(3.39e6) > 0.0


def test_tunnel_condition_rejects_a_gas_that_is_not_a_gas_instance():
    with pytest.raises(ValueError, match="gas must be a trailblazer.flow.tunnel.Gas"):
        TunnelCondition.from_note_units("xenon", 6.8, 10.0, 550.0)
