"""Planet models: shape, gravity, rotation, and the frames that hang on them.

Named planets (the ``[planet] model`` of a scenario file; :data:`PLANETS`):

- :data:`WGS84_J2` - the WGS-84 ellipsoid rotating at 7.292115e-5 rad/s with J2 gravity,
  the set-up of NESC check-cases 1-3 (NASA/TM-2015-218675; GM = 1.4076443110e16 ft^3/s^2,
  J2 = 0.00108262982).
- :data:`SPHERICAL_TN_D641` - a spherical, non-rotating Earth with inverse-square gravity,
  the flat-atmosphere, round-Earth model of the trajectory program the note used (James,
  NASA TN D-641, 1961; the note's ref. 16, p. 9). Its radius is an assumption of ours:
  the IUGG mean Earth radius 6 371 008.8 m (20 902 260 ft).
- :data:`NESC_ROUND_NONROTATING` and :data:`NESC_ROUND_ROTATING` - the round Earth of NESC
  atmospheric check-cases 4 and 5 (NASA/TM-2015-218675): a sphere of radius
  20 902 255.199 ft with inverse-square gravity, GM = 1.4076443110e16 ft^3/s^2, at rest or
  rotating at 7.292115e-5 rad/s.

Any other planet is a :class:`Planet` of explicit constants (``[planet]`` with the
constants instead of a model name).

Frames: ECI (inertial, coincident with ECEF at t = 0, z along the spin axis); ECEF (rotates
about z at ``rotation_rate_rad_s``); local NED (north-east-down) at the geodetic latitude
and longitude. All lengths in metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trailblazer.units import FT
from trailblazer.validate import check_finite, check_greater, check_range

__all__ = [
    "Planet",
    "WGS84_J2",
    "SPHERICAL_TN_D641",
    "NESC_ROUND_NONROTATING",
    "NESC_ROUND_ROTATING",
    "PLANETS",
    "gravity_acceleration",
    "geodetic_from_ecef",
    "height_from_ecef",
    "ecef_from_geodetic",
    "dcm_ned_to_ecef",
    "dcm_eci_to_ecef",
]


@dataclass(frozen=True)
class Planet:
    """A rotating oblate planet with zonal J2 gravity.

    Parameters
    ----------
    name : str
        Identifier used in scenario files.
    gm_m3_s2 : float
        Gravitational parameter, m^3/s^2, >= 0 (0: no gravity, for checks of closed forms
        that assume none).
    equatorial_radius_m : float
        Semi-major axis a, m.
    flattening : float
        f = (a - b) / a; 0 for a sphere.
    j2 : float
        Second zonal harmonic; 0 for inverse-square gravity.
    rotation_rate_rad_s : float
        Sidereal rotation rate about the ECI z axis, rad/s; 0 for a non-rotating planet.
    """

    name: str
    gm_m3_s2: float
    equatorial_radius_m: float
    flattening: float = 0.0
    j2: float = 0.0
    rotation_rate_rad_s: float = 0.0

    def __post_init__(self):
        check_range("gm_m3_s2", self.gm_m3_s2, 0.0, 1e26)
        check_greater("equatorial_radius_m", self.equatorial_radius_m, 0.0)
        check_range("flattening", self.flattening, 0.0, 0.1)
        check_range("j2", self.j2, -0.1, 0.1)
        check_range("rotation_rate_rad_s", self.rotation_rate_rad_s, -1e-3, 1e-3)

    @property
    def polar_radius_m(self) -> float:
        """Semi-minor axis b = a (1 - f), m."""
        return self.equatorial_radius_m * (1.0 - self.flattening)

    @property
    def eccentricity_squared(self) -> float:
        """First eccentricity squared e^2 = f (2 - f)."""
        return self.flattening * (2.0 - self.flattening)


WGS84_J2 = Planet(
    name="wgs84_j2",
    gm_m3_s2=3.986004418e14,
    equatorial_radius_m=6378137.0,
    flattening=1.0 / 298.257223563,
    j2=0.00108262982,
    rotation_rate_rad_s=7.292115e-5,
)

SPHERICAL_TN_D641 = Planet(
    name="spherical_tn_d641",
    gm_m3_s2=1.4076443110e16 * FT**3,
    equatorial_radius_m=6371008.8,
)

#: GM and radius of the NESC round Earth, NASA/TM-2015-218675 (check-cases 4 and 5).
NESC_ROUND_GM_FT3_S2 = 1.4076443110e16
NESC_ROUND_RADIUS_FT = 20902255.199

NESC_ROUND_NONROTATING = Planet(
    name="nesc_round_nonrotating",
    gm_m3_s2=NESC_ROUND_GM_FT3_S2 * FT**3,
    equatorial_radius_m=NESC_ROUND_RADIUS_FT * FT,
)

NESC_ROUND_ROTATING = Planet(
    name="nesc_round_rotating",
    gm_m3_s2=NESC_ROUND_GM_FT3_S2 * FT**3,
    equatorial_radius_m=NESC_ROUND_RADIUS_FT * FT,
    rotation_rate_rad_s=7.292115e-5,
)

PLANETS = {p.name: p for p in (WGS84_J2, SPHERICAL_TN_D641, NESC_ROUND_NONROTATING,
                               NESC_ROUND_ROTATING)}


def gravity_acceleration(planet: Planet, r):
    """Gravitational acceleration (no centrifugal term) at position ``r``, m/s^2.

    Point mass plus the J2 zonal term, valid in ECI or ECEF since both share the z axis:

    g = -GM r / |r|^3 [1 + 3/2 J2 (a/|r|)^2 (1 - 5 z^2/|r|^2)] for x and y, and
    g_z = -GM z / |r|^3 [1 + 3/2 J2 (a/|r|)^2 (3 - 5 z^2/|r|^2)]
    (e.g. Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., eq. 8-26).

    Parameters
    ----------
    planet : Planet
    r : array_like, shape (3,)
        Position from the planet's centre, m.
    """
    r = _position("r", r)
    if r.shape != (3,):
        raise ValueError(f"r must be one position (x, y, z) in m, shape (3,), got shape "
                         f"{r.shape}")
    if not np.any(r):
        raise ValueError("r must not be the planet's centre (gravity is singular there), "
                         "got [0, 0, 0] m")
    x, y, z = r
    with np.errstate(divide="ignore", invalid="ignore"):
        r2 = x * x + y * y + z * z
        k = -planet.gm_m3_s2 / (r2 * np.sqrt(r2))
        c = 1.5 * planet.j2 * planet.equatorial_radius_m**2 / r2
        zz = 5.0 * z * z / r2
        return np.array([k * x * (1.0 + c * (1.0 - zz)), k * y * (1.0 + c * (1.0 - zz)),
                         k * z * (1.0 + c * (3.0 - zz))])


def _position(name, r):
    """``r`` as a float array; ValueError naming ``name`` when it holds no numbers."""
    try:
        return np.asarray(r, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers (m), got {r!r:.80}") from None


def height_from_ecef(planet: Planet, r) -> float:
    """Height above the ellipsoid (m) of one ECEF position ``r`` (3 numbers, m).

    The third output of :func:`geodetic_from_ecef`.
    """
    return float(geodetic_from_ecef(planet, r)[2])


def geodetic_from_ecef(planet: Planet, r):
    """Geodetic latitude (rad), longitude (rad) and height above the ellipsoid (m).

    Closed form of Heikkinen (1982) for an ellipsoid (exact to well below a millimetre for
    heights from -1e5 to 1e7 m); geocentric for a sphere. Vectorised over ``r`` of shape
    (..., 3).
    """
    r = _position("r", r)
    if r.ndim == 0 or r.shape[-1] != 3:
        raise ValueError(f"r must hold positions (x, y, z) in m, shape (..., 3), got shape "
                         f"{r.shape}")
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    lon = np.arctan2(y, x)
    p = np.hypot(x, y)
    a = planet.equatorial_radius_m
    if planet.flattening == 0.0:
        return np.arctan2(z, p), lon, np.sqrt(p * p + z * z) - a
    b = planet.polar_radius_m
    e2 = planet.eccentricity_squared
    # inside the evolute of the meridian ellipse (|r| < a e^2, 43 km for WGS 84) the nearest
    # surface point is not unique and the closed form's height is wrong: refuse it
    inner = p * p + z * z < (a * e2) ** 2
    if np.any(inner):
        bad = float(np.sqrt(p * p + z * z)[inner].ravel()[0]) if r.ndim > 1 else \
            float(np.sqrt(p * p + z * z))
        raise ValueError(f"r must be at least a e^2 = {a * e2:.6g} m from the centre of "
                         f"{planet.name!r} (geodetic coordinates are not unique nearer), "
                         f"got |r| = {bad:.6g} m")
    ep2 = (a * a - b * b) / (b * b)
    f54 = 54.0 * b * b * z * z
    g = p * p + (1.0 - e2) * z * z - e2 * (a * a - b * b)
    c = e2 * e2 * f54 * p * p / (g * g * g)
    s = np.cbrt(1.0 + c + np.sqrt(c * c + 2.0 * c))
    k = s + 1.0 / s + 1.0
    pp = f54 / (3.0 * k * k * g * g)
    qq = np.sqrt(1.0 + 2.0 * e2 * e2 * pp)
    # Near the spin axis (p -> 0) this radicand tends to 0 and round-off can make it
    # negative (NaN at latitude +-90 deg); it is held at 0 there, which gives the exact
    # polar answer (latitude +-90 deg, height |z| - b). Elsewhere it is unchanged.
    radicand = (0.5 * a * a * (1.0 + 1.0 / qq) - pp * (1.0 - e2) * z * z / (qq * (1.0 + qq))
                - 0.5 * pp * p * p)
    r0 = -pp * e2 * p / (1.0 + qq) + np.sqrt(np.maximum(radicand, 0.0))
    u = np.hypot(p - e2 * r0, z)
    v = np.sqrt((p - e2 * r0) ** 2 + (1.0 - e2) * z * z)
    z0 = b * b * z / (a * v)
    height = u * (1.0 - b * b / (a * v))
    lat = np.arctan2(z + ep2 * z0, p)
    return lat, lon, height


def ecef_from_geodetic(planet: Planet, latitude_rad, longitude_rad, height_m):
    """ECEF position (m) of a geodetic latitude, longitude (rad) and ellipsoidal height (m)."""
    check_range("latitude_rad", latitude_rad, -0.5 * np.pi * (1.0 + 1e-12),
                0.5 * np.pi * (1.0 + 1e-12), unit="rad")
    check_finite("longitude_rad", longitude_rad)
    check_finite("height_m", height_m)
    a = planet.equatorial_radius_m
    e2 = planet.eccentricity_squared
    sl, cl = np.sin(latitude_rad), np.cos(latitude_rad)
    n = a / np.sqrt(1.0 - e2 * sl * sl)
    return np.stack([
        (n + height_m) * cl * np.cos(longitude_rad),
        (n + height_m) * cl * np.sin(longitude_rad),
        (n * (1.0 - e2) + height_m) * sl,
    ], axis=-1)


def dcm_ned_to_ecef(latitude_rad, longitude_rad):
    """DCM taking local north-east-down components to ECEF components; shape (..., 3, 3)."""
    sl, cl = np.sin(latitude_rad), np.cos(latitude_rad)
    so, co = np.sin(longitude_rad), np.cos(longitude_rad)
    north = np.stack([-sl * co, -sl * so, cl], axis=-1)
    east = np.stack([-so, co, np.zeros_like(co)], axis=-1)
    down = np.stack([-cl * co, -cl * so, -sl], axis=-1)
    return np.stack([north, east, down], axis=-1)


def dcm_eci_to_ecef(planet: Planet, time_s):
    """DCM taking ECI components to ECEF components at ``time_s`` (frames aligned at t = 0)."""
    angle = planet.rotation_rate_rad_s * np.asarray(time_s, dtype=float)
    c, s = np.cos(angle), np.sin(angle)
    zero, one = np.zeros_like(c), np.ones_like(c)
    return np.stack([
        np.stack([c, s, zero], axis=-1),
        np.stack([-s, c, zero], axis=-1),
        np.stack([zero, zero, one], axis=-1),
    ], axis=-2)
