"""Pluggable atmospheres for the motion engine: altitude in m -> T, p, rho, a.

Every model is an object with ``name``, ``altitude_range_m`` and ``__call__(altitude_m)``
returning an :class:`AmbientState` (SI). To keep the equations of motion fast the
models are tabulated once on a fine uniform grid and interpolated: linearly in
temperature and speed of sound, log-linearly in pressure and density (exact for an
isothermal layer; the grid error is checked in the tests against the source model).

- :class:`US1976`: U.S. Standard Atmosphere 1976 from the ``ambiance`` package
  (0-81 020 m), as in the NESC check-cases (NASA/TM-2015-218675). The default grid is
  shipped with the package (:data:`US1976_TABLE`, written by :func:`save_us1976_table`), so
  that a run does not import ``ambiance`` and, through it, ``scipy.optimize`` (0.4 s);
  ``tests/test_atmosphere.py`` holds it equal to ``ambiance``'s values.
- :class:`ARDC1959`: the ARDC model atmosphere 1959 (Minzner, Champion and Pond 1959; the
  note's ref. 14, p. 9), from :mod:`trailblazer.atmosphere`.
- :class:`Exponential`: an isothermal exponential atmosphere, rho = rho0 exp(-h / H), the
  atmosphere of the Allen-Eggers ballistic-entry solution (NACA Report 1381, 1958), with
  its parameters chosen by the user.
- :class:`Vacuum`: zero density, for torque-free and drag-free checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from trailblazer.atmosphere import layered
from trailblazer.validate import check_finite, check_greater, check_range

__all__ = [
    "AmbientState",
    "TabulatedAtmosphere",
    "US1976",
    "ARDC1959",
    "Vacuum",
    "Exponential",
    "EXPONENTIAL_RANGES",
    "ambient",
    "ambient_density_and_sound",
    "is_plain_tabulated",
    "atmosphere_by_name",
    "US1976_TABLE",
    "save_us1976_table",
]

#: The file, beside this module, of the US 1976 columns of :class:`US1976`'s default grid
#: (10 m from -1 000 to 81 000 m): ``ambiance`` 1.3.1's ``Atmosphere(h)`` temperature,
#: pressure, density and speed of sound, rows altitude, T, p, rho, a (SI), saved by
#: :func:`save_us1976_table`.
#:
#: :meta hide-value:
US1976_TABLE = Path(__file__).with_name("us1976_ambiance_10m.npy")
_US1976_DEFAULT = (10.0, 81000.0)


@dataclass(frozen=True)
class AmbientState:
    """Ambient state at one altitude (SI): K, Pa, kg/m^3, m/s."""

    temperature_K: float
    pressure_Pa: float
    density_kg_m3: float
    speed_of_sound_m_s: float


class TabulatedAtmosphere:
    """An atmosphere interpolated from columns on a uniform altitude grid.

    Parameters
    ----------
    name : str
    altitude_m, temperature_K, pressure_Pa, density_kg_m3, speed_of_sound_m_s : array_like
        Columns on a uniform, increasing altitude grid (m); every value > 0.
    """

    def __init__(self, name, altitude_m, temperature_K, pressure_Pa, density_kg_m3,
                 speed_of_sound_m_s):
        h = _column("altitude_m", altitude_m)
        if h.ndim != 1 or h.size < 2 or np.any(np.diff(h) <= 0):
            raise ValueError("altitude_m must be a 1-D increasing grid with >= 2 points")
        step = np.diff(h)
        if np.ptp(step) > 1e-6 * step.mean():
            raise ValueError("altitude_m must be uniformly spaced")
        cols = {"temperature_K": temperature_K, "pressure_Pa": pressure_Pa,
                "density_kg_m3": density_kg_m3, "speed_of_sound_m_s": speed_of_sound_m_s}
        for key, col in cols.items():
            col = _column(key, col)
            if col.shape != h.shape:
                raise ValueError(f"{key} must have one value per grid altitude, shape "
                                 f"{h.shape}, got shape {col.shape}")
            if not np.all(np.isfinite(col)) or np.any(col <= 0):
                raise ValueError(f"{key} must be finite and > 0 on every grid altitude")
        self.name = name
        self.altitude_range_m = (float(h[0]), float(h[-1]))
        self._h0 = float(h[0])
        self._dh = float(step.mean())
        self._n = h.size
        self._t = np.asarray(temperature_K, dtype=float).tolist()
        self._a = np.asarray(speed_of_sound_m_s, dtype=float).tolist()
        self._lnp = np.log(np.asarray(pressure_Pa, dtype=float)).tolist()
        self._lnr = np.log(np.asarray(density_kg_m3, dtype=float)).tolist()

    def _cell(self, altitude_m):
        """Grid interval i and weight w of ``altitude_m``; ValueError outside the range."""
        h = float(altitude_m)
        lo, hi = self.altitude_range_m
        if not (lo <= h <= hi):
            raise ValueError(
                f"altitude_m must be in [{lo:.0f}, {hi:.0f}] m for atmosphere {self.name!r}, "
                f"got {h:.1f} m"
            )
        x = (h - self._h0) / self._dh
        i = min(int(x), self._n - 2)
        return i, x - i

    def __call__(self, altitude_m) -> AmbientState:
        """State at ``altitude_m`` (m); raises ValueError outside ``altitude_range_m``."""
        i, w = self._cell(altitude_m)
        t, a, lnp, lnr = self._t, self._a, self._lnp, self._lnr
        return AmbientState(
            t[i] + w * (t[i + 1] - t[i]),
            math.exp(lnp[i] + w * (lnp[i + 1] - lnp[i])),
            math.exp(lnr[i] + w * (lnr[i + 1] - lnr[i])),
            a[i] + w * (a[i + 1] - a[i]),
        )

    def density_and_sound(self, altitude_m):
        """Density (kg/m^3) and speed of sound (m/s) of ``self(altitude_m)``, the same floats.

        What the equations of motion need, without the temperature, the pressure and the
        :class:`AmbientState`.
        """
        i, w = self._cell(altitude_m)
        lnr, a = self._lnr, self._a
        return math.exp(lnr[i] + w * (lnr[i + 1] - lnr[i])), a[i] + w * (a[i + 1] - a[i])


def _column(name, values):
    """``values`` as a float array; ValueError naming ``name`` when they are not numbers."""
    try:
        return np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers, got {values!r:.80}") from None


def _grid(step_m, bottom_m, top_m):
    """Uniform altitude grid from ``bottom_m`` to ``top_m`` at about ``step_m``, m."""
    check_range("step_m", step_m, 1e-3, top_m - bottom_m, unit="m")
    return np.linspace(bottom_m, top_m, int(round((top_m - bottom_m) / step_m)) + 1)


class US1976(TabulatedAtmosphere):
    """U.S. Standard Atmosphere 1976 (geometric altitude), tabulated from ``ambiance``.

    Parameters
    ----------
    step_m : float
        Grid spacing, m (default 10 m; the log-linear interpolation error is then below
        1e-6 relative in density).
    top_m : float
        Highest altitude, m, at most 81 020 m (the range of ``ambiance``).
    """

    def __init__(self, step_m: float = 10.0, top_m: float = 81000.0):
        top_m = check_finite("top_m", top_m)
        if not (0 < top_m <= 81020.0):
            raise ValueError(f"top_m must be in (0, 81020] m, got {top_m}")
        if (step_m, top_m) == _US1976_DEFAULT and US1976_TABLE.is_file():
            columns = np.load(US1976_TABLE)
        else:
            columns = _us1976_from_ambiance(step_m, top_m)
        super().__init__("us1976", *columns)


def _us1976_from_ambiance(step_m, top_m):
    """Rows altitude, T, p, rho, a (SI) of ``ambiance`` on the grid of :class:`US1976`."""
    from ambiance import Atmosphere

    h = _grid(step_m, -1000.0, top_m)
    atm = Atmosphere(h)
    return np.array([h, atm.temperature, atm.pressure, atm.density, atm.speed_of_sound])


def save_us1976_table(path=None) -> Path:
    """Write :data:`US1976_TABLE` (or ``path``) from ``ambiance``; return the path.

    Run again after an upgrade of ``ambiance`` changes its values (the test comparing the
    table with ``ambiance`` then fails)::

        python -c "from trailblazer.atmosphere.tabulated import save_us1976_table as s; s()"
    """
    path = US1976_TABLE if path is None else Path(path)
    np.save(path, _us1976_from_ambiance(*_US1976_DEFAULT), allow_pickle=False)
    return path


class ARDC1959(TabulatedAtmosphere):
    """ARDC model atmosphere 1959 (note's ref. 14, p. 9), from :mod:`trailblazer.atmosphere`.

    Parameters
    ----------
    step_m : float
        Grid spacing, m.
    top_m : float
        Highest altitude, m.
    """

    def __init__(self, step_m: float = 10.0, top_m: float = 90000.0):
        highest = float(layered.altitude_range_m()[1])
        top_m = min(check_greater("top_m", top_m, 0.0), highest)
        h = _grid(step_m, 0.0, top_m)
        state = layered.ardc1959(h)
        super().__init__("ardc1959", h, *_columns(state))


def _columns(state):
    """Temperature, pressure, density, speed of sound (SI) from an atmosphere result."""
    names = (("temperature_K", "temperature"), ("pressure_Pa", "pressure"),
             ("density_kg_m3", "density"), ("speed_of_sound_m_s", "speed_of_sound"))
    out = []
    for candidates in names:
        for name in candidates:
            value = state.get(name) if isinstance(state, dict) else getattr(state, name, None)
            if value is not None:
                out.append(np.asarray(value, dtype=float))
                break
        else:
            raise ValueError(f"atmosphere result lacks {candidates[0]!r}")
    return out


#: Allowed ranges of the :class:`Exponential` parameters (SI); scenario files use them,
#: converted to their units.
EXPONENTIAL_RANGES = {"surface_density_kg_m3": (1e-30, 1e4), "scale_height_m": (1.0, 1e12),
                      "temperature_K": (1e-6, 1e4), "top_m": (1e-6, 1e7)}


class Exponential:
    """Isothermal exponential atmosphere: rho = rho0 exp(-h / H), p = rho R T, a = sqrt(gamma R T).

    Evaluated in closed form (not tabulated), so closed-form solutions that assume it (the
    Allen-Eggers entry) can be checked to round-off.

    Parameters
    ----------
    surface_density_kg_m3 : float
        rho0 at h = 0, kg/m^3, in (0, 1e4].
    scale_height_m : float
        H, m, in [1, 1e12] (a very large H gives an almost constant density).
    temperature_K : float
        The constant temperature, K, in (0, 1e4].
    top_m : float
        Highest altitude of the model, m, in (0, 1e7].
    gas_constant_J_kg_K, gamma : float
        Specific gas constant (287.05287 J/(kg K), the US 1976 value for air) and ratio of
        specific heats (1.4).
    """

    name = "exponential"

    def __init__(self, surface_density_kg_m3: float = 1.225, scale_height_m: float = 7200.0,
                 temperature_K: float = 288.15, top_m: float = 1.0e6,
                 gas_constant_J_kg_K: float = 287.05287, gamma: float = 1.4):
        r = EXPONENTIAL_RANGES
        check_range("surface_density_kg_m3", surface_density_kg_m3,
                    *r["surface_density_kg_m3"], unit="kg/m^3")
        check_range("scale_height_m", scale_height_m, *r["scale_height_m"], unit="m")
        check_range("temperature_K", temperature_K, *r["temperature_K"], unit="K")
        check_range("top_m", top_m, *r["top_m"], unit="m")
        check_range("gas_constant_J_kg_K", gas_constant_J_kg_K, 1.0, 1e5)
        check_range("gamma", gamma, 1.0 + 1e-9, 3.0)
        self.surface_density_kg_m3 = float(surface_density_kg_m3)
        self.scale_height_m = float(scale_height_m)
        self.temperature_K = float(temperature_K)
        self.altitude_range_m = (0.0, float(top_m))
        self._rt = float(gas_constant_J_kg_K) * self.temperature_K
        self._a = math.sqrt(float(gamma) * self._rt)

    def density(self, altitude_m):
        """rho0 exp(-h / H), kg/m^3 (vectorised).

        Raises ValueError when an altitude is outside ``altitude_range_m`` or not finite,
        as the call does (below the ground the formula grows without bound).
        """
        h = np.asarray(altitude_m, dtype=float)
        lo, hi = self.altitude_range_m
        bad = ~((h >= lo) & (h <= hi))
        if np.any(bad):
            worst = h[bad].flat[0] if h.ndim else float(h)
            raise ValueError(f"altitude_m must be in [{lo:.0f}, {hi:.0f}] m for atmosphere "
                             f"{self.name!r}, got {worst} m")
        return self.surface_density_kg_m3 * np.exp(-h / self.scale_height_m)

    def __call__(self, altitude_m) -> AmbientState:
        """State at ``altitude_m`` (m); raises ValueError outside ``altitude_range_m``."""
        h = float(altitude_m)
        lo, hi = self.altitude_range_m
        if not (lo <= h <= hi):
            raise ValueError(f"altitude_m must be in [{lo:.0f}, {hi:.0f}] m for atmosphere "
                             f"{self.name!r}, got {h:.1f} m")
        rho = self.surface_density_kg_m3 * math.exp(-h / self.scale_height_m)
        return AmbientState(self.temperature_K, rho * self._rt, rho, self._a)


class Vacuum:
    """No atmosphere: zero pressure and density (speed of sound 1 m/s to keep Mach finite)."""

    name = "vacuum"
    altitude_range_m = (-math.inf, math.inf)

    def __call__(self, altitude_m) -> AmbientState:
        return AmbientState(0.0, 0.0, 0.0, 1.0)


def ambient(atmosphere, altitude_m) -> AmbientState:
    """State of ``atmosphere`` at ``altitude_m``, held at the ends of its range past an event.

    The equations of motion meet altitudes below the ground, or above the top of the
    atmosphere model, only in the trial stages of the integrator step that crosses the
    ground (or the top) and at the located event itself (a hair beyond it): the ground
    event ends the run, the top event stops it with an error
    (:func:`~trailblazer.motion.integrate.simulate`), and runs must start inside both
    limits (:func:`~trailblazer.motion.integrate.start_problems`). For those states the
    model is evaluated at the end of its range instead of raising: below 0 m when its range
    starts at or below 0 m, and above its top. Everywhere else this is
    ``atmosphere(altitude_m)`` with its own range check.
    """
    return atmosphere(_held_altitude(atmosphere, altitude_m))


def _held_altitude(atmosphere, altitude_m):
    """The altitude :func:`ambient` evaluates ``atmosphere`` at (held at the range's ends)."""
    low, high = getattr(atmosphere, "altitude_range_m", (-math.inf, math.inf))
    if altitude_m < low and altitude_m < 0.0 and low <= 0.0:
        altitude_m = low
    elif altitude_m > high:
        altitude_m = high
    return altitude_m


def is_plain_tabulated(atmosphere) -> bool:
    """Whether ``atmosphere`` is a :class:`TabulatedAtmosphere` whose call is not overridden.

    Such an atmosphere is its tables alone, which the fast paths of the equations of motion
    (:meth:`TabulatedAtmosphere.density_and_sound`, the compiled right-hand side) read.
    """
    return type(atmosphere).__call__ is TabulatedAtmosphere.__call__


def ambient_density_and_sound(atmosphere, altitude_m):
    """Density (kg/m^3) and speed of sound (m/s) of :func:`ambient`, as two floats.

    The same numbers and the same errors; a :class:`TabulatedAtmosphere` (whose call is not
    overridden) gives them without building the whole state
    (:meth:`TabulatedAtmosphere.density_and_sound`).
    """
    altitude_m = _held_altitude(atmosphere, altitude_m)
    if is_plain_tabulated(atmosphere):
        return atmosphere.density_and_sound(altitude_m)
    air = atmosphere(altitude_m)
    return air.density_kg_m3, air.speed_of_sound_m_s


def atmosphere_by_name(name: str):
    """Return a new atmosphere object for ``name`` in {'us1976', 'ardc1959', 'vacuum'}."""
    makers = {"us1976": US1976, "ardc1959": ARDC1959, "vacuum": Vacuum}
    if name not in makers:
        raise ValueError(f"atmosphere model must be one of {sorted(makers)}, got {name!r}")
    return makers[name]()
