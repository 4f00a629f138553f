"""Planet and atmosphere models of the motion engine against closed forms and other libraries."""

import math

import numpy as np
import pytest

from trailblazer.atmosphere.tabulated import ARDC1959, US1976, Vacuum, atmosphere_by_name
from trailblazer.motion import planet as pl


def test_geodetic_round_trip_wgs84():
    rng = np.random.default_rng(7)
    lat = rng.uniform(-1.5, 1.5, 200)
    lon = rng.uniform(-3.1, 3.1, 200)
    h = rng.uniform(-1e3, 2e6, 200)
    r = pl.ecef_from_geodetic(pl.WGS84_J2, lat, lon, h)
    lat2, lon2, h2 = pl.geodetic_from_ecef(pl.WGS84_J2, r)
    np.testing.assert_allclose(lat2, lat, atol=1e-11)
    np.testing.assert_allclose(lon2, lon, atol=1e-12)
    np.testing.assert_allclose(h2, h, atol=1e-5)


def test_polar_radius_and_equatorial_point():
    b = pl.WGS84_J2.polar_radius_m
    assert b == pytest.approx(6356752.314245, abs=1e-5)   # WGS-84 semi-minor axis
    lat, _, h = pl.geodetic_from_ecef(pl.WGS84_J2, np.array([0.0, 0.0, b + 100.0]))
    assert float(lat) == pytest.approx(math.pi / 2)
    assert float(h) == pytest.approx(100.0, abs=1e-6)


def test_j2_gravity_closed_form_at_equator_and_pole():
    p = pl.WGS84_J2
    a, gm, j2 = p.equatorial_radius_m, p.gm_m3_s2, p.j2
    g_eq = pl.gravity_acceleration(p, np.array([a, 0.0, 0.0]))
    assert -g_eq[0] == pytest.approx(gm / a**2 * (1 + 1.5 * j2), rel=1e-14)
    b = p.polar_radius_m
    g_pole = pl.gravity_acceleration(p, np.array([0.0, 0.0, b]))
    assert -g_pole[2] == pytest.approx(gm / b**2 * (1 - 3.0 * j2 * (a / b) ** 2), rel=1e-14)


def test_nesc_initial_gravity():
    """localGravity_ft_s2 of the NESC tools at 30 000 ft, latitude 0: 32.1065364 (sim 01)."""
    p = pl.WGS84_J2
    r = pl.ecef_from_geodetic(p, 0.0, 0.0, 30000 * 0.3048)
    g = np.linalg.norm(pl.gravity_acceleration(p, r)) / 0.3048
    assert g == pytest.approx(32.1065364, abs=5e-7)


def test_spherical_planet_inverse_square():
    p = pl.SPHERICAL_TN_D641
    r = np.array([0.0, p.equatorial_radius_m + 30480.0, 0.0])
    g = pl.gravity_acceleration(p, r)
    assert np.linalg.norm(g) == pytest.approx(p.gm_m3_s2 / r[1] ** 2, rel=1e-15)
    _, _, h = pl.geodetic_from_ecef(p, r)
    assert float(h) == pytest.approx(30480.0)


def test_us1976_table_matches_ambiance():
    from ambiance import Atmosphere

    model = US1976()
    for h in (0.0, 1234.5, 9144.0, 25000.3, 47350.0, 71001.0, 80000.0):
        ours = model(h)
        ref = Atmosphere(h)
        assert ours.density_kg_m3 == pytest.approx(float(ref.density[0]), rel=2e-6)
        assert ours.pressure_Pa == pytest.approx(float(ref.pressure[0]), rel=2e-6)
        assert ours.temperature_K == pytest.approx(float(ref.temperature[0]), rel=1e-6)
        assert ours.speed_of_sound_m_s == pytest.approx(float(ref.speed_of_sound[0]), rel=1e-6)


def test_ardc1959_table_matches_trailblazer_atmosphere():
    from trailblazer.atmosphere.layered import ardc1959

    model = ARDC1959()
    for h in (0.0, 15000.0, 45000.7, 76200.0):
        ref = ardc1959(h)
        assert model(h).density_kg_m3 == pytest.approx(float(ref.density_kg_m3), rel=2e-6)
        assert model(h).speed_of_sound_m_s == pytest.approx(float(ref.speed_of_sound_m_s),
                                                            rel=1e-6)


def test_atmosphere_errors_name_the_value():
    with pytest.raises(ValueError, match="altitude_m"):
        US1976()(90000.0)
    with pytest.raises(ValueError, match="atmosphere model"):
        atmosphere_by_name("mars")
    assert Vacuum()(1e5).density_kg_m3 == 0.0


def test_height_from_ecef_is_geodetic_height_bit_for_bit():
    """The equations of motion's altitude (no latitude or longitude on a sphere) is the
    third output of geodetic_from_ecef, the same double, on a sphere and on WGS-84."""
    from trailblazer.motion.planet import (
        SPHERICAL_TN_D641,
        WGS84_J2,
        geodetic_from_ecef,
        height_from_ecef,
    )

    rng = np.random.default_rng(3)
    for planet in (SPHERICAL_TN_D641, WGS84_J2):
        a = planet.equatorial_radius_m
        for r in rng.normal(size=(200, 3)) * a * rng.uniform(0.99, 1.2, size=(200, 1)):
            point = (float(r[0]), float(r[1]), float(r[2]))
            assert height_from_ecef(planet, point) == float(geodetic_from_ecef(planet, point)[2])
        assert height_from_ecef(planet, (0.0, 0.0, a + 1.0)) == pytest.approx(
            1.0 if planet.flattening == 0.0 else a + 1.0 - planet.polar_radius_m, abs=1e-6)
