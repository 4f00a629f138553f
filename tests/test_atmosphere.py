"""ARDC 1959 atmosphere against published table values, US 1976 and its own definition."""

import math

import numpy as np
import pytest

from trailblazer.atmosphere.layered import (
    ARDC_1959,
    US_1976,
    altitude_range_m,
    ardc1959,
    ardc1959_ft,
    geometric_altitude,
    geopotential_altitude,
    layer_base_values,
    model_atmosphere,
)
from trailblazer.note.data import load_value_rows
from trailblazer.units import FT

FIELDS = {"temperature": "temperature_K", "pressure": "pressure_Pa", "density": "density_kg_m3"}


def _half_unit_last_digit(value, significant=5):
    """Half a unit in the last printed place of a value printed to ``significant`` digits."""
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(value))) - significant + 1)


def _reference_rows():
    return load_value_rows("atmosphere_reference")


@pytest.mark.parametrize("row", _reference_rows(), ids=lambda r: r["key"])
def test_published_ardc1959_table_values_to_printed_precision(row):
    # data/atmosphere_reference.csv: ARDC 1959 tables, five significant digits.
    _, altitude, quantity = row["key"].split(".")
    z_m = float(altitude.removeprefix("z").removesuffix("km")) * 1000.0
    state = ardc1959(z_m)
    ours = getattr(state, FIELDS[quantity])
    assert abs(ours - row["value"]) <= _half_unit_last_digit(row["value"]) * (1 + 1e-9)


def test_sea_level_values_of_ardc1959():
    # Anderson, Introduction to Flight, App. D, first row: 288.16 K, 1.01325e5 Pa, 1.2250 kg/m^3.
    s = ardc1959(0.0)
    assert s.temperature_K == pytest.approx(288.16, abs=1e-12)
    assert s.pressure_Pa == pytest.approx(101325.0, abs=1e-9)
    assert abs(s.density_kg_m3 - 1.2250) <= 0.00005
    # Sutherland viscosity at 288.16 K vs the U.S. Standard Atmosphere value 1.7894e-5 at 288.15 K.
    assert s.dynamic_viscosity_Pa_s == pytest.approx(1.7894e-5, rel=2e-4)


def test_agrees_with_us1976_below_20_km():
    # The two definitions share the layers below 20 km; they differ only by T0 (288.16 vs
    # 288.15 K) and R*/M0, so T differs by 0.01 K and p by less than 0.01 %.
    ambiance = pytest.importorskip("ambiance")
    z = np.linspace(0.0, 20000.0, 81)
    ours = ardc1959(z)
    ref = ambiance.Atmosphere(z)
    assert np.max(np.abs(ours.temperature_K - ref.temperature)) <= 0.0101
    assert np.max(np.abs(ours.pressure_Pa / ref.pressure - 1.0)) < 1e-4
    assert np.max(np.abs(ours.density_kg_m3 / ref.density - 1.0)) < 1.5e-4


def test_us1976_definition_matches_ambiance_to_81_km():
    # Same layer machinery with the US 1976 constants vs the independent package ambiance.
    ambiance = pytest.importorskip("ambiance")
    z = np.linspace(0.0, 81000.0, 163)
    ours = model_atmosphere(z, US_1976)
    ref = ambiance.Atmosphere(z)
    assert np.max(np.abs(ours.temperature_K - ref.temperature)) < 1e-6
    assert np.max(np.abs(ours.pressure_Pa / ref.pressure - 1.0)) < 1e-5


@pytest.mark.parametrize("definition", [ARDC_1959, US_1976], ids=lambda d: d.name[:9])
def test_temperature_and_pressure_continuous_at_every_layer_boundary(definition):
    bases, _, _ = layer_base_values(definition)
    for h in bases[1:-1]:
        z = geometric_altitude(np.array([h - 1e-3, h + 1e-3]), definition.earth_radius_m)
        s = model_atmosphere(z, definition)
        assert abs(s.temperature_K[1] - s.temperature_K[0]) < 1e-5
        assert abs(s.pressure_Pa[1] / s.pressure_Pa[0] - 1.0) < 1e-6


def test_layer_temperatures_of_ardc1959():
    # Molecular-scale temperatures at the layer bases implied by the gradients.
    _, temps, _ = layer_base_values(ARDC_1959)
    assert temps[:6] == pytest.approx([288.16, 216.66, 216.66, 282.66, 282.66, 165.66], abs=1e-9)


def test_hydrostatic_equation_holds():
    # dp/dH = -rho g0 (central difference in geopotential altitude).
    h = np.array([3000.0, 15000.0, 30000.0, 50000.0, 60000.0, 85000.0])
    dh = 0.5
    lo = ardc1959(geometric_altitude(h - dh))
    hi = ardc1959(geometric_altitude(h + dh))
    mid = ardc1959(geometric_altitude(h))
    dpdh = (hi.pressure_Pa - lo.pressure_Pa) / (2 * dh)
    assert dpdh == pytest.approx(-mid.density_kg_m3 * ARDC_1959.g0_m_s2, rel=1e-6)


def test_geopotential_round_trip_and_closed_form():
    z = np.array([0.0, 30480.0, 91440.0])
    h = geopotential_altitude(z)
    assert h[1] == pytest.approx(6356766.0 * 30480.0 / (6356766.0 + 30480.0))
    assert geometric_altitude(h) == pytest.approx(z, abs=1e-6)


def test_feet_wrapper_equals_metres():
    a = ardc1959_ft(np.array([0.0, 100000.0, 250000.0]))
    b = ardc1959(np.array([0.0, 100000.0, 250000.0]) * FT)
    assert a.pressure_Pa == pytest.approx(b.pressure_Pa, rel=1e-14)


def test_reaches_300000_ft():
    low, high = altitude_range_m()
    assert low == 0.0 and high / FT > 300000.0
    s = ardc1959_ft(300000.0)
    assert 160.0 < s.temperature_K < 170.0  # 90.15 km', end of the 165.66 K layer


@pytest.mark.parametrize("bad", [-1.0, 1.2e5, float("nan")])
def test_out_of_range_altitude_raises_naming_the_range(bad):
    with pytest.raises(ValueError, match=r"altitude_m must"):
        ardc1959(bad)
    with pytest.raises(ValueError, match=r"altitude_m must"):
        ardc1959(np.array([1000.0, bad]))


def test_range_message_names_both_units():
    with pytest.raises(ValueError, match=r"\[0, 106763\.5\] m \(\[0, 350274\] ft\)"):
        ardc1959(-1.0)


def test_out_of_range_feet_raises_naming_the_range():
    with pytest.raises(ValueError, match=r"altitude_ft must be in \[0, 350274\] ft"):
        ardc1959_ft(400000.0)


def test_geopotential_altitude_requires_altitude_above_earth_centre():
    r0 = 6356766.0
    with pytest.raises(ValueError, match="altitude_m must be > "):
        geopotential_altitude(-7e6, earth_radius_m=r0)
    with pytest.raises(ValueError, match="altitude_m must be > "):
        geopotential_altitude(-r0, earth_radius_m=r0)
    with pytest.raises(ValueError, match="geopotential_m must be < earth_radius_m"):
        geometric_altitude(r0, earth_radius_m=r0)
    # Closed form: z = r0 gives H = r0 / 2.
    assert geopotential_altitude(r0, earth_radius_m=r0) == pytest.approx(0.5 * r0, rel=1e-15)


def test_shipped_us1976_table_equals_ambiance_on_its_grid():
    # The engine's default US 1976 grid is read from a file written from ambiance, so that a
    # run need not import it; the file must still be ambiance's values, to the bit.
    import ambiance

    from trailblazer.atmosphere.tabulated import US1976, US1976_TABLE

    table = np.load(US1976_TABLE)
    h = np.linspace(-1000.0, 81000.0, 8201)
    ref = ambiance.Atmosphere(h)
    assert table.shape == (5, h.size)
    np.testing.assert_array_equal(table[0], h)
    for row, column in zip(table[1:], (ref.temperature, ref.pressure, ref.density,
                                       ref.speed_of_sound), strict=True):
        np.testing.assert_array_equal(row, column)
    # the atmosphere built from the file is the one built from ambiance (another grid)
    shipped, computed = US1976(), US1976(step_m=10.0, top_m=80990.0)
    for altitude_m in (-1000.0, 0.0, 12345.6, 80990.0):
        assert shipped(altitude_m) == computed(altitude_m)
