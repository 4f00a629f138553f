"""Aerodynamic force and moment models for the motion engine (SI, body axes, about the c.g.).

Each model has ``forces_and_moments(velocity_air_body_m_s, omega_air_body_rad_s, air)``
returning ``(force_N, moment_N_m)`` as arrays of shape (3,) in body axes (x out of the
nose, y right, z down), ``air`` being an
:class:`~trailblazer.atmosphere.tabulated.AmbientState`.

- :class:`NoAero`: no aerodynamics (NESC cases 1 and 2).
- :class:`RateDamping`: the NESC brick's rate damping, Cl = Clp p b/2V, Cm = Cmq q c/2V,
  Cn = Cnr r b/2V (brick_aero.dml, NASA/TM-2015-218675 case 3).
- :class:`Drag`: a drag coefficient (constant or a table in Mach number) acting along the
  air-relative velocity, no lift and no moment except optional :class:`RateDamping` (the
  NESC dropped spheres and cannonballs, check-cases 4-10).
- :class:`AxisymmetricTableAero`: a spinning body of revolution described, as in the note's
  motion program (p. 9, Fig. 10), by axial force CA, normal force CN and the centre of
  pressure as functions of the total angle of attack (and optionally Mach number), plus a
  constant pitch-damping derivative Cmq (Table I).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from trailblazer.validate import check_finite, check_greater, check_range

__all__ = ["NoAero", "RateDamping", "Drag", "AxisymmetricTableAero", "total_angle_of_attack"]


def total_angle_of_attack(velocity_air_body):
    """Total angle of attack (total yaw angle) in rad: angle between body x and the air velocity.

    ``velocity_air_body`` has shape (..., 3); zero airspeed gives 0.
    """
    v = np.asarray(velocity_air_body, dtype=float)
    cross = np.hypot(v[..., 1], v[..., 2])
    return np.arctan2(cross, v[..., 0])


@dataclass(frozen=True)
class NoAero:
    """No aerodynamic forces or moments."""

    needs_atmosphere: bool = field(default=False, init=False)

    def forces_and_moments(self, velocity_air_body, omega_air_body, air):
        return np.zeros(3), np.zeros(3)


@dataclass(frozen=True)
class RateDamping:
    """Rate-damping moments of the NESC tumbling brick (check-case 3), no forces.

    Moments = q S (b Cl, c Cm, b Cn) with Cl = Clp p b/(2V), Cm = Cmq q c/(2V),
    Cn = Cnr r b/(2V), q = rho V^2/2 and (p, q, r) the body rates relative to the air. The
    factor V cancels, so the moments are written as rho V S l^2 C (rate) / 4, finite at V = 0.

    Parameters
    ----------
    reference_area_m2, span_m, chord_m : float
        S, b, c (SI), > 0.
    clp_per_rad, cmq_per_rad, cnr_per_rad : float
        Damping derivatives, per radian.
    """

    reference_area_m2: float
    span_m: float
    chord_m: float
    clp_per_rad: float = -1.0
    cmq_per_rad: float = -1.0
    cnr_per_rad: float = -1.0
    needs_atmosphere: bool = field(default=True, init=False)

    def __post_init__(self):
        for name in ("reference_area_m2", "span_m", "chord_m"):
            check_greater(name, getattr(self, name), 0.0)
        for name in ("clp_per_rad", "cmq_per_rad", "cnr_per_rad"):
            check_finite(name, getattr(self, name))

    def forces_and_moments(self, velocity_air_body, omega_air_body, air):
        p, q, r = omega_air_body
        k = 0.25 * air.density_kg_m3 * np.linalg.norm(velocity_air_body) \
            * self.reference_area_m2
        b2, c2 = self.span_m ** 2, self.chord_m ** 2
        return np.zeros(3), np.array([k * b2 * self.clp_per_rad * p,
                                      k * c2 * self.cmq_per_rad * q,
                                      k * b2 * self.cnr_per_rad * r])


@dataclass(frozen=True)
class Drag:
    """Drag along the air-relative velocity, F = -q S CD v / |v| with q = rho |v|^2 / 2.

    No lift and no side force; no moment unless ``damping`` adds the rate-damping moments
    of :class:`RateDamping` (its forces are zero). This is the aerodynamic model of the
    NESC dropped spheres and cannonballs (check-cases 4-10 of NASA/TM-2015-218675:
    CD = 0.1, S = 0.1963495 ft^2).

    Parameters
    ----------
    reference_area_m2 : float
        S, m^2, > 0.
    cd : float, optional
        Constant drag coefficient, in [0, 100].
    mach, cd_mach : tuple of float, optional
        Instead of ``cd``: CD on an increasing Mach grid (>= 2 points, Mach >= 0), linear
        in between, the end values held outside the grid.
    damping : RateDamping, optional
        Rate-damping moments added to the drag (Clp, Cmq, Cnr).
    """

    reference_area_m2: float
    cd: float | None = None
    mach: tuple | None = None
    cd_mach: tuple | None = None
    damping: RateDamping | None = None
    needs_atmosphere: bool = field(default=True, init=False)

    def __post_init__(self):
        check_greater("reference_area_m2", self.reference_area_m2, 0.0)
        if (self.cd is None) == (self.cd_mach is None):
            raise ValueError("give either cd (a constant) or mach and cd_mach (a table)")
        if self.cd is not None:
            check_range("cd", self.cd, 0.0, 100.0)
            if self.mach is not None:
                raise ValueError("mach is only used with cd_mach")
        else:
            mach = np.asarray(self.mach if self.mach is not None else (), dtype=float)
            if mach.ndim != 1 or mach.size < 2 or np.any(np.diff(mach) <= 0):
                raise ValueError("mach must be a 1-D increasing grid with >= 2 points")
            check_range("mach", mach, 0.0, 1e3)
            table = np.asarray(self.cd_mach, dtype=float)
            if table.shape != mach.shape:
                raise ValueError(f"cd_mach must have {mach.size} values (one per mach), "
                                 f"got shape {table.shape}")
            check_range("cd_mach", table, 0.0, 100.0)
            object.__setattr__(self, "_mach", mach)
            object.__setattr__(self, "_cd", table)

    def drag_coefficient(self, mach):
        """CD at Mach number ``mach``."""
        if self.cd is not None:
            return float(self.cd)
        return float(np.interp(mach, self._mach, self._cd))

    def forces_and_moments(self, velocity_air_body, omega_air_body, air):
        u, v, w = velocity_air_body
        speed = math.sqrt(u * u + v * v + w * w)
        if self.damping is None:
            moment = np.zeros(3)
        else:
            moment = self.damping.forces_and_moments(velocity_air_body, omega_air_body, air)[1]
        if speed == 0.0:
            return np.zeros(3), moment
        cd = self.drag_coefficient(speed / air.speed_of_sound_m_s)
        k = -0.5 * air.density_kg_m3 * speed * self.reference_area_m2 * cd
        return k * np.asarray(velocity_air_body, dtype=float), moment


@dataclass(frozen=True)
class AxisymmetricTableAero:
    """Body of revolution: CA, CN, centre of pressure vs total angle of attack; constant Cmq.

    Force: axial -q S CA along body x; normal q S CN in the plane of body x and the air
    velocity, away from the cross-flow (for alpha > 0 in the pitch plane it points to -z).
    Moment about the c.g.: the normal force acting at the centre of pressure,
    (x_cg - x_cp) d from the c.g. along x for x measured aft of the nose, plus pitch damping
    q S l Cmq (omega_t l / 2V) on the transverse rates (q, r) relative to the air. Roll is free
    (no roll damping), as in the note's Table I.

    Parameters
    ----------
    alpha_deg : tuple of float
        Total angle of attack grid, deg, increasing, within [0, 180].
    ca, cn, xcp_over_diameter : tuple of float, or tuple of tuples
        Coefficients on the grid: 1-D (Mach-independent) or 2-D with shape
        (len(mach), len(alpha_deg)). ``xcp_over_diameter`` is the distance of the centre of
        pressure aft of the nose in body (base) diameters, the note's x_cp (p. 3).
    xcg_over_diameter : float
        Centre of gravity aft of the nose, body diameters (Table I).
    diameter_m : float
        Body (base) diameter d, m, that scales x_cp and x_cg.
    reference_area_m2 : float
        S, m^2 (Table I).
    reference_length_m : float
        l for Cmq, m (Table I).
    cmq_per_rad : float
        Pitch-damping derivative dCm / d(q l / 2V), per radian (Table I), <= 0 for damping.
    mach : tuple of float, optional
        Mach grid for 2-D tables, increasing. Outside the grids the end values are held
        (no extrapolation), except that a total angle above the alpha grid raises.
    """

    alpha_deg: tuple
    ca: tuple
    cn: tuple
    xcp_over_diameter: tuple
    xcg_over_diameter: float
    diameter_m: float
    reference_area_m2: float
    reference_length_m: float
    cmq_per_rad: float = 0.0
    mach: tuple | None = None
    needs_atmosphere: bool = field(default=True, init=False)

    def __post_init__(self):
        alpha = np.asarray(self.alpha_deg, dtype=float)
        if alpha.ndim != 1 or alpha.size < 2 or np.any(np.diff(alpha) <= 0):
            raise ValueError("alpha_deg must be a 1-D increasing grid with >= 2 points")
        check_range("alpha_deg", alpha, 0.0, 180.0, unit="deg")
        shape = (alpha.size,) if self.mach is None else (len(self.mach), alpha.size)
        if self.mach is not None:
            mach = np.asarray(self.mach, dtype=float)
            if mach.ndim != 1 or mach.size < 2 or np.any(np.diff(mach) <= 0):
                raise ValueError("mach must be a 1-D increasing grid with >= 2 points")
        for name in ("ca", "cn", "xcp_over_diameter"):
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.shape != shape:
                raise ValueError(f"{name} must have shape {shape}, got {arr.shape}")
            check_finite(name, arr)
        check_greater("diameter_m", self.diameter_m, 0.0)
        check_greater("reference_area_m2", self.reference_area_m2, 0.0)
        check_greater("reference_length_m", self.reference_length_m, 0.0)
        check_range("xcg_over_diameter", self.xcg_over_diameter, 0.0, 10.0)
        check_range("cmq_per_rad", self.cmq_per_rad, -1e3, 0.0)
        # the tables as arrays (frozen dataclass: set via object.__setattr__)
        object.__setattr__(self, "_alpha", alpha)
        object.__setattr__(self, "_tables", tuple(
            np.asarray(getattr(self, n), dtype=float) for n in ("ca", "cn", "xcp_over_diameter")))

    def coefficients(self, alpha_deg, mach=None):
        """CA, CN, x_cp/d at total angle ``alpha_deg`` (deg) and ``mach`` (2-D tables only)."""
        a = float(alpha_deg)
        if not a <= self._alpha[-1] + 1e-9:
            raise ValueError(
                f"total angle of attack {a:.3f} deg is above the aerodynamic table "
                f"(max {self._alpha[-1]:.1f} deg)"
            )
        if self.mach is None:
            return tuple(float(np.interp(a, self._alpha, t)) for t in self._tables)
        m = min(max(float(mach), self.mach[0]), self.mach[-1])
        j = int(np.searchsorted(self.mach, m, side="right")) - 1
        j = min(max(j, 0), len(self.mach) - 2)
        w = (m - self.mach[j]) / (self.mach[j + 1] - self.mach[j])
        out = []
        for t in self._tables:
            lo = np.interp(a, self._alpha, t[j])
            hi = np.interp(a, self._alpha, t[j + 1])
            out.append(float(lo + w * (hi - lo)))
        return tuple(out)

    def forces_and_moments(self, velocity_air_body, omega_air_body, air):
        u, v, w = velocity_air_body
        p, q, r = omega_air_body
        cross = math.hypot(v, w)
        speed = math.sqrt(u * u + v * v + w * w)
        if speed == 0.0:
            return np.zeros(3), np.zeros(3)
        ca, cn, xcp = self.coefficients(math.degrees(math.atan2(cross, u)),
                                        speed / air.speed_of_sound_m_s)
        qs = 0.5 * air.density_kg_m3 * speed * speed * self.reference_area_m2
        fy, fz = (-qs * cn * v / cross, -qs * cn * w / cross) if cross > 0.0 else (0.0, 0.0)
        arm = (self.xcg_over_diameter - xcp) * self.diameter_m   # c.p. along +x from the c.g.
        length = self.reference_length_m
        damping = qs * length * self.cmq_per_rad * length / (2.0 * speed)
        # moment of a force (fx, fy, fz) at (arm, 0, 0): (0, -arm fz, arm fy)
        return (np.array([-qs * ca, fy, fz]),
                np.array([0.0, -arm * fz + damping * q, arm * fy + damping * r]))
