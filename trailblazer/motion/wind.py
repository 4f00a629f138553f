"""Wind models: the velocity of the air relative to the rotating planet, local north-east-down.

A wind is a callable ``wind(altitude_m)`` returning the (north, east, down) components of
the air's velocity relative to the planet, m/s (the direction the air moves *to*: a wind
"from due west" has a positive east component). The equations of motion and the outputs
use the air-relative velocity ``v_rel_planet - wind`` for every aerodynamic quantity (true
airspeed, Mach number, dynamic pressure, angles of attack); the planet-relative velocity
(``feVelocity_ft_s_*``) stays what it is.

- ``None`` (no wind): the air moves with the planet (the engine's default).
- :class:`ConstantWind`: the same wind at every altitude (NESC check-case 7: 20 ft/s from
  due west).
- :class:`LinearShear`: a wind varying linearly with altitude between two altitudes and
  held at the end values beyond them (NESC check-case 8: 70 ft/s east at 30 000 ft to
  -20 ft/s at 0 ft).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trailblazer.validate import check_range

__all__ = ["ConstantWind", "LinearShear", "MAX_WIND_M_S"]

#: Largest wind component accepted, m/s (about Mach 3 at sea level).
MAX_WIND_M_S = 1000.0


def _vector(name, value):
    if isinstance(value, (str, bytes)) or np.ndim(value) != 1:
        raise ValueError(f"{name} must be 3 numbers (north, east, down) in m/s, got "
                         f"{value!r:.80}")
    try:
        value = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be 3 numbers (north, east, down) in m/s, got "
                         f"{value!r:.80}") from None
    if len(value) != 3:
        raise ValueError(f"{name} must have 3 components (north, east, down), got {len(value)}")
    check_range(name, value, -MAX_WIND_M_S, MAX_WIND_M_S, unit="m/s")
    return value


@dataclass(frozen=True)
class ConstantWind:
    """The same wind at every altitude.

    Parameters
    ----------
    velocity_ned_m_s : tuple of float
        (north, east, down) velocity of the air relative to the planet, m/s, each within
        +-:data:`MAX_WIND_M_S`.
    """

    velocity_ned_m_s: tuple

    def __post_init__(self):
        object.__setattr__(self, "velocity_ned_m_s",
                           _vector("velocity_ned_m_s", self.velocity_ned_m_s))
        object.__setattr__(self, "_v", np.array(self.velocity_ned_m_s))

    def __call__(self, altitude_m):
        """Wind (north, east, down) at ``altitude_m``, m/s."""
        return self._v


@dataclass(frozen=True)
class LinearShear:
    """A wind linear in altitude between two altitudes, held constant beyond them.

    Parameters
    ----------
    lower_altitude_m, upper_altitude_m : float
        The two altitudes, m, lower < upper.
    lower_velocity_ned_m_s, upper_velocity_ned_m_s : tuple of float
        The wind (north, east, down), m/s, at each.
    """

    lower_altitude_m: float
    lower_velocity_ned_m_s: tuple
    upper_altitude_m: float
    upper_velocity_ned_m_s: tuple

    def __post_init__(self):
        check_range("lower_altitude_m", self.lower_altitude_m, -1e4, 1e7, unit="m")
        check_range("upper_altitude_m", self.upper_altitude_m, -1e4, 1e7, unit="m")
        if not self.upper_altitude_m > self.lower_altitude_m:
            raise ValueError(f"upper_altitude_m must be above lower_altitude_m = "
                             f"{self.lower_altitude_m} m, got {self.upper_altitude_m} m")
        for name in ("lower_velocity_ned_m_s", "upper_velocity_ned_m_s"):
            object.__setattr__(self, name, _vector(name, getattr(self, name)))
        object.__setattr__(self, "_lo", np.array(self.lower_velocity_ned_m_s))
        object.__setattr__(self, "_hi", np.array(self.upper_velocity_ned_m_s))

    def __call__(self, altitude_m):
        """Wind (north, east, down) at ``altitude_m``, m/s."""
        h0, h1 = self.lower_altitude_m, self.upper_altitude_m
        w = min(max((float(altitude_m) - h0) / (h1 - h0), 0.0), 1.0)
        return self._lo + w * (self._hi - self._lo)
