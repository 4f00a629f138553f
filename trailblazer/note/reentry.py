"""The note's motion study set up for the engine: Table I inputs and theory-based aerodynamics.

The note (pp. 8-9) ran a six-degree-of-freedom program (James, NASA TN D-641, its ref. 16)
from 250 000 ft with the inputs of Table I, the ARDC 1959 atmosphere (ref. 14) and
straight-line fits of the measured CA, CN and centre of pressure for 0-30 deg (Fig. 10):
model 1 with nozzle and antenna, model 2 with nozzle. The measured curves are lost, so the
aerodynamic table here is built from our own Newtonian panel theory
(:mod:`trailblazer.aero.panel`) of the same configurations, sampled at straight-line
breakpoints, with the normal force reduced by the slope deficit the note measured at
alpha = 0 (about 50 % for model 1 and 60 % for model 2 below theory, p. 7). The centre of
pressure is kept at its theoretical position, so the restoring moment is reduced by the
same factor. Both choices are assumptions; every admissible alternative is in the register
``data/reconstruction.csv`` and the reconstruction study (:mod:`trailblazer.note.study`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from trailblazer.aero import panel
from trailblazer.atmosphere.tabulated import ARDC1959
from trailblazer.flow.gasdynamics import cp_max
from trailblazer.geometry.mesh import revolve
from trailblazer.geometry.shapes import Configuration
from trailblazer.motion import rigidbody
from trailblazer.motion.aero import AxisymmetricTableAero
from trailblazer.motion.envelope import (
    dense_envelope,
    non_oscillating_tail,
    summary,
    yaw_envelope,
)
from trailblazer.motion.integrate import (
    InitialState,
    IntegratorSettings,
    Simulation,
    SimulationError,
    euler_for_flight_path,
    initial_state_vector,
    simulate,
)
from trailblazer.motion.outputs import time_history
from trailblazer.motion.planet import SPHERICAL_TN_D641
from trailblazer.motion.rigidbody import MassProperties
from trailblazer.note import bodies
from trailblazer.note.conditions import cn_slope_factor, medium
from trailblazer.note.data import load_values
from trailblazer.note.study.register import primary_readings
from trailblazer.units import FT, SLUG, SLUG_FT2, STANDARD_GRAVITY_FT_S2
from trailblazer.validate import check_range

__all__ = [
    "MODELS",
    "GROUND_FLOOR_FT",
    "CONFIGURATION_OF_MODEL",
    "TableIInputs",
    "table1_inputs",
    "theory_aero_table",
    "line_aero_table",
    "motion_aero",
    "reentry_simulation",
    "precession_cone",
    "run_case",
    "fly",
    "engine_settings",
    "scenario_toml",
    "scenario_files",
    "with_initial_state",
    "quick_envelope",
    "envelope_figure_rows",
    "gyroscopic_balance",
    "envelope_ends",
    "engine_stop",
    "sensitivity_row",
    "run_results",
]

MODELS = ("model1", "model2")
#: Lowest altitude of a run to the ground, ft: the engine stops with an atmosphere error when
#: its last step probes a hair below 0 m (being fixed in the engine); a floor of a few feet
#: keeps the runs on the note's Fig. 11 axis (0-240 000 ft). Set to 0 after the engine fix.
GROUND_FLOOR_FT = 10.0
CONFIGURATION_OF_MODEL = {"model1": "nozzle_antenna", "model2": "nozzle"}   # p. 9, Fig. 10
#: The fast build's engine runs stop here, ft: below every altitude a claim reads.
FAST_FLOOR_FT = 40000.0


def engine_settings(fast: bool = False) -> tuple[float, float]:
    """``(rtol, floor_ft)`` of the build's main engine runs (notebook 08, and the study's
    primary runs that must repeat them): 1e-8 to the ground, or in the fast build 1e-6 to
    :data:`FAST_FLOOR_FT`."""
    return (1e-6, FAST_FLOOR_FT) if fast else (1e-8, GROUND_FLOOR_FT)


@dataclass(frozen=True)
class TableIInputs:
    """The motion-program inputs of Table I for one body, in the note's units."""

    model: str
    cg_body_diameters: float
    weight_lb: float
    roll_inertia_slug_ft2: float
    pitch_yaw_inertia_slug_ft2: float
    gravity_ft_s2: float
    reference_area_ft2: float
    reference_length_ft: float
    longitudinal_velocity_ft_s: float
    yaw_plane_velocity_ft_s: float
    pitch_plane_velocity_ft_s: float
    horizontal_range_ft: float
    altitude_ft: float
    flight_path_angle_rad: float
    roll_rate_rad_s: float
    yawing_velocity_rad_s: float
    cmq_per_rad: float

    @property
    def speed_ft_s(self) -> float:
        """Initial speed, ft/s."""
        return math.sqrt(self.longitudinal_velocity_ft_s ** 2 + self.yaw_plane_velocity_ft_s ** 2
                         + self.pitch_plane_velocity_ft_s ** 2)

    @property
    def total_alpha_deg(self) -> float:
        """Initial total angle of attack, deg (15.00 for both bodies)."""
        cross = math.hypot(self.yaw_plane_velocity_ft_s, self.pitch_plane_velocity_ft_s)
        return math.degrees(math.atan2(cross, self.longitudinal_velocity_ft_s))

    @property
    def cone_half_angle_deg(self) -> float:
        """Angle between the body axis and the angular momentum, deg.

        ``tan(theta) = I_t |omega_t| / (I_x |p|)``: the half angle of the torque-free cone the
        axis describes about the angular momentum (about 4.99 deg for both bodies).
        """
        return math.degrees(math.atan2(self.pitch_yaw_inertia_slug_ft2
                                       * abs(self.yawing_velocity_rad_s),
                                       self.roll_inertia_slug_ft2 * abs(self.roll_rate_rad_s)))


def table1_inputs(model: str) -> TableIInputs:
    """Table I of the note for ``model`` ("model1" or "model2") from ``data/table1.csv``."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    values = load_values("table1")
    fields = [f for f in TableIInputs.__dataclass_fields__ if f != "model"]
    return TableIInputs(model=model, **{f: values[f"{model}.{f}"] for f in fields})


def theory_aero_table(model: str, alpha_deg=None, *, configuration: str | None = None,
                      geometry: Configuration | None = None, mach: float | None = None,
                      gamma: float | None = None, n_around: int = 96,
                      n_along: int = 48) -> dict:
    """CA, CN, Cm and centre of pressure of our Newtonian panel theory, 0-30 deg.

    Parameters
    ----------
    model : {"model1", "model2"}
    alpha_deg : array_like, optional
        Breakpoints in deg (default every 2.5 deg from 0 to 30, the range of Fig. 10).
    configuration : str, optional
        "body", "nozzle" or "nozzle_antenna"; default the one of Fig. 10 for the model.
    geometry : trailblazer.geometry.shapes.Configuration, optional
        A configuration built elsewhere (e.g. another reading of the antenna,
        :mod:`trailblazer.note.study.afterbody`); overrides ``configuration``. Its body must
        be ``model``'s at full scale.
    mach, gamma : float, optional
        Cp,max of the modified Newtonian law; default the note's theory, the air tunnel's
        Mach number and gamma (p. 5, :func:`trailblazer.note.conditions.medium`).

    Returns
    -------
    dict
        ``alpha_deg``, ``CA``, ``CN``, ``Cm`` (about the Table I c.g., reference base area
        and base diameter), ``xcp_over_diameter`` (aft of the nose; at alpha = 0 from the
        ratio of the slopes), ``base_diameter_ft``, ``base_area_ft2``, ``configuration``.
    """
    air = medium("air")
    mach = air.mach if mach is None else mach
    gamma = air.gamma if gamma is None else gamma
    config = geometry.name if geometry is not None else (
        configuration or CONFIGURATION_OF_MODEL[model])
    alpha = np.arange(0.0, 30.01, 2.5) if alpha_deg is None else np.asarray(alpha_deg, float)
    check_range("alpha_deg", alpha, 0.0, 180.0, unit="deg")
    body = bodies.body(model)
    xm = bodies.moment_center_x(model)
    grid = np.concatenate([[0.01], alpha]) if alpha[0] == 0.0 else alpha
    mesh = (revolve(geometry, n_around, n_along) if geometry is not None
            else bodies.configuration_mesh(model, config, n_around, n_along))
    result = panel.coefficients(mesh, grid, float(cp_max(mach, gamma)), xm, body.base_area,
                                body.base_diameter)
    cn, ca, cm = (np.asarray(result[k], float) for k in ("CN", "CA", "Cm"))
    xm_d = xm / body.base_diameter
    with np.errstate(divide="ignore", invalid="ignore"):
        xcp = xm_d - cm / cn
    if alpha[0] == 0.0:        # alpha = 0: the limit Cm/CN -> Cm_alpha/CN_alpha from 0.01 deg
        xcp, cn, ca, cm = xcp[1:], cn[1:], ca[1:], cm[1:]
        xcp[0] = xm_d - result["Cm"][0] / result["CN"][0]
        cn[0], cm[0] = 0.0, 0.0
    return {"alpha_deg": alpha, "CA": ca, "CN": cn, "Cm": cm, "xcp_over_diameter": xcp,
            "base_diameter_ft": float(body.base_diameter),
            "base_area_ft2": float(body.base_area), "configuration": config}


def line_aero_table(theory: dict, cn_factor: float = 1.0) -> dict:
    """The straight-line model fed to the engine: CN scaled by ``cn_factor``, c.p. kept.

    ``cn_factor`` = 1 - (slope deficit); :func:`trailblazer.note.conditions.cn_slope_factor`
    gives the note's (p. 7). Returns ``alpha_deg``, ``CA``, ``CN``, ``xcp_over_diameter``
    and ``Cm`` about the theory's moment centre (``Cm`` scaled with ``CN``).
    """
    factor = check_range("cn_factor", cn_factor, 0.0, 2.0)
    return {"alpha_deg": np.asarray(theory["alpha_deg"]), "CA": np.asarray(theory["CA"]),
            "CN": factor * np.asarray(theory["CN"]),
            "Cm": factor * np.asarray(theory["Cm"]),
            "xcp_over_diameter": np.asarray(theory["xcp_over_diameter"])}


def motion_aero(inputs: TableIInputs, table: dict, diameter_ft: float,
                cmq_per_rad: float | None = None) -> AxisymmetricTableAero:
    """Engine aerodynamics from a line table, Table I's reference area, length and Cmq.

    Coefficients are applied with Table I's reference area (2.0 ft^2) unchanged, as the
    note's program would have; ``diameter_ft`` converts the c.p. and c.g. (in body
    diameters) to lengths.
    """
    return AxisymmetricTableAero(
        alpha_deg=tuple(table["alpha_deg"]), ca=tuple(table["CA"]), cn=tuple(table["CN"]),
        xcp_over_diameter=tuple(table["xcp_over_diameter"]),
        xcg_over_diameter=inputs.cg_body_diameters, diameter_m=diameter_ft * FT,
        reference_area_m2=inputs.reference_area_ft2 * FT * FT,
        reference_length_m=inputs.reference_length_ft * FT,
        cmq_per_rad=inputs.cmq_per_rad if cmq_per_rad is None else cmq_per_rad)


def reentry_simulation(inputs: TableIInputs, aero: AxisymmetricTableAero, *,
                       altitude_floor_ft: float = 20000.0, duration_s: float = 200.0,
                       rtol: float = 1e-8, output_step_s: float = 0.005,
                       yawing_velocity_rad_s: float | None = None,
                       atmosphere=None, name: str | None = None) -> Simulation:
    """A :class:`~trailblazer.motion.integrate.Simulation` of the note's reentry (pp. 8-9).

    Initial state from Table I: altitude, flight path ``flight_path_angle_rad`` from the
    local vertical (descending, heading north), body velocity components (longitudinal,
    yaw plane, pitch plane; the pitch-plane component puts the nose above the velocity),
    roll rate p and yawing velocity as the body yaw rate r (q = 0). Planet: spherical,
    non-rotating, inverse-square gravity (TN D-641); atmosphere ARDC 1959 (ref. 14).
    Mass = weight / standard gravity.
    """
    u, v, w = (inputs.longitudinal_velocity_ft_s, inputs.yaw_plane_velocity_ft_s,
               inputs.pitch_plane_velocity_ft_s)
    speed = inputs.speed_ft_s
    euler, direction = euler_for_flight_path(inputs.flight_path_angle_rad, 0.0,
                                             math.atan2(w, u), math.asin(v / speed))
    r = inputs.yawing_velocity_rad_s if yawing_velocity_rad_s is None else yawing_velocity_rad_s
    initial = InitialState(latitude_rad=0.0, longitude_rad=0.0,
                           altitude_m=inputs.altitude_ft * FT, euler_rad=euler,
                           velocity_ned_m_s=tuple(direction * speed * FT),
                           body_rate_wrt_inertial_rad_s=(inputs.roll_rate_rad_s, 0.0, r))
    mass = MassProperties(inputs.weight_lb / STANDARD_GRAVITY_FT_S2 * SLUG,
                          (inputs.roll_inertia_slug_ft2 * SLUG_FT2,
                           inputs.pitch_yaw_inertia_slug_ft2 * SLUG_FT2,
                           inputs.pitch_yaw_inertia_slug_ft2 * SLUG_FT2))
    settings = IntegratorSettings(rtol=rtol, atol_position_m=1e-3, atol_velocity_m_s=1e-6,
                                  atol_attitude=1e-9, atol_rate_rad_s=1e-8)
    return Simulation(mass=mass, initial=initial, duration_s=duration_s,
                      output_step_s=output_step_s, planet=SPHERICAL_TN_D641,
                      atmosphere=atmosphere if atmosphere is not None else ARDC1959(),
                      aero=aero, integrator=settings,
                      altitude_floor_m=altitude_floor_ft * FT,
                      name=name or f"{inputs.model} reentry")


def precession_cone(simulation: Simulation) -> dict:
    """Geometry of the initial state for Fig. 9, from the initial state vector.

    Returns angles in deg: ``total_alpha_deg`` (body axis to velocity), ``cone_half_angle_deg``
    (body axis to the spin-side angular momentum), ``momentum_to_velocity_deg``,
    ``flight_path_from_vertical_deg``, the precession rate ``|H| / I_t`` in rad/s
    (``precession_rate_rad_s``) and the min/max total angle the axis sweeps on that cone
    (``alpha_min_deg``, ``alpha_max_deg``), plus unit vectors (ECI) ``body_axis``,
    ``velocity``, ``momentum`` (oriented along the spin side) and ``up``.
    """

    y = initial_state_vector(simulation.planet, simulation.initial)
    c = rigidbody.dcm_from_quaternion(y[6:10])
    inertia = np.asarray(simulation.mass.inertia_kg_m2)
    h = c @ (inertia * y[10:13])
    spin_sign = 1.0 if y[10] >= 0 else -1.0
    h_hat = spin_sign * h / np.linalg.norm(h)
    axis = c[:, 0]
    v_hat = y[3:6] / np.linalg.norm(y[3:6])
    up = y[0:3] / np.linalg.norm(y[0:3])

    def angle(a, b):
        return math.degrees(math.acos(max(-1.0, min(1.0, float(a @ b)))))

    cone = angle(axis, h_hat)
    offset = angle(h_hat, v_hat)
    return {"total_alpha_deg": angle(axis, v_hat), "cone_half_angle_deg": cone,
            "momentum_to_velocity_deg": offset,
            "flight_path_from_vertical_deg": angle(v_hat, -up),
            "precession_rate_rad_s": float(np.linalg.norm(h) / inertia[1]),
            "alpha_min_deg": abs(offset - cone), "alpha_max_deg": offset + cone,
            "body_axis": axis, "velocity": v_hat, "momentum": h_hat, "up": up}




def run_case(model: str, theory: dict, *, cn_factor: float | None = None,
             cmq_per_rad: float | None = None, yawing_velocity_rad_s: float | None = None,
             diameter_ft: float | None = None, altitude_floor_ft: float = GROUND_FLOOR_FT,
             rtol: float = 1e-8, output_step_s: float = 0.005, inputs: TableIInputs | None = None,
             dense: bool = False):
    """Run one reentry of ``model`` and return its NESC-named time history (DataFrame).

    Defaults: Table I inputs, the note's CN reduction
    (:func:`trailblazer.note.conditions.cn_slope_factor`), Table I's Cmq and yawing
    velocity, the theory's base diameter, and a run to the ground (:data:`GROUND_FLOOR_FT`,
    the bottom of the note's Fig. 11 axis). With ``dense``, ``history.attrs["envelope"]``
    holds the total-yaw envelope from the integrator's continuous solution
    (:func:`trailblazer.motion.envelope.dense_envelope`: turning points located in time), so
    the envelope does not depend on the output step.
    """

    inputs = inputs or table1_inputs(model)
    factor = cn_slope_factor(model) if cn_factor is None else cn_factor
    aero = motion_aero(inputs, line_aero_table(theory, factor),
                       theory["base_diameter_ft"] if diameter_ft is None else diameter_ft,
                       cmq_per_rad=cmq_per_rad)
    sim = reentry_simulation(inputs, aero, altitude_floor_ft=altitude_floor_ft, rtol=rtol,
                             output_step_s=output_step_s,
                             yawing_velocity_rad_s=yawing_velocity_rad_s)
    return fly(sim, dense=dense)


def fly(sim: Simulation, *, dense: bool = False):
    """Fly ``sim`` with the adaptive engine; return its NESC-named time history (DataFrame).

    With ``dense``, ``history.attrs["envelope"]`` holds the total-yaw envelope from the
    integrator's continuous solution (:func:`trailblazer.motion.envelope.dense_envelope`).
    The reconstruction study flies its primary runs through here too
    (:mod:`trailblazer.note.study.engine_task`), so both give the same numbers.
    """
    result = simulate(sim, dense=dense)
    history = time_history(result)
    if dense:
        history.attrs["envelope"] = dense_envelope(result)
    return history


def scenario_toml(model: str, theory: dict, *, cn_factor: float | None = None,
                  altitude_floor_ft: float = 80000.0, rtol: float = 1e-8) -> str:
    """TOML text of a scenario file for ``model``: Table I inputs and the line aero table.

    The numbers are those :func:`run_case` uses (same table, same initial state), written
    so that ``python -m trailblazer simulate`` can fly the note's case without Python code.
    """
    inputs = table1_inputs(model)
    factor = cn_slope_factor(model) if cn_factor is None else cn_factor
    line = line_aero_table(theory, factor)

    def vec(values):
        return "[" + ", ".join(f"{float(v):.6g}" for v in values) + "]"

    inertia = vec([inputs.roll_inertia_slug_ft2] + [inputs.pitch_yaw_inertia_slug_ft2] * 2)
    velocity = vec([inputs.longitudinal_velocity_ft_s, inputs.yaw_plane_velocity_ft_s,
                    inputs.pitch_plane_velocity_ft_s])
    air = medium("air")
    bluntness = load_values("models")[f"{model}.bluntness"]
    label = (f"model {model[-1]} (bluntness {bluntness:.3f}) "
             + bodies.CONFIGURATION_WORDS[CONFIGURATION_OF_MODEL[model]])
    readings = "\n".join(f"#   {name} = {reading}: {words}"
                         for name, reading, words in primary_readings(model))
    return f"""# Reentry of the Trailblazer II {label}, NASA TN D-2786 pp. 8-9.
# Generated by trailblazer.note.reentry.scenario_toml from data/table1.csv (Table I) and
# our Newtonian panel theory ({theory['configuration']}, Cp,max at M = {air.mach:g},
# gamma = {air.gamma:g}) with CN x {factor} (the note's measured slope deficit, p. 7).
# The primary readings of data/reconstruction.csv it flies (the others are sensitivities):
{readings}
# Regenerate with `python -m trailblazer.note.reentry` (tests/test_layout.py checks it).
[scenario]
name = "trailblazer_{model}"
description = "Table I reentry of {label} from 250 000 ft"
source = "NASA TN D-2786 (1965), Table I and pp. 8-9; aerodynamics: trailblazer panel theory"

[run]
duration_s = 200.0
output_step_s = 0.005
altitude_floor_ft = {altitude_floor_ft:.1f}

[integrator]
method = "DOP853"
rtol = {rtol:g}

[planet]
model = "spherical_tn_d641"

[atmosphere]
model = "ardc1959"

[vehicle]
weight_lb = {inputs.weight_lb}
inertia_slug_ft2 = {inertia}

[aero]
model = "axisymmetric_table"
alpha_deg = {vec(line['alpha_deg'])}
ca = {vec(line['CA'])}
cn = {vec(line['CN'])}
xcp_over_diameter = {vec(line['xcp_over_diameter'])}
xcg_over_diameter = {inputs.cg_body_diameters}
diameter_ft = {theory['base_diameter_ft']:.6g}
reference_area_ft2 = {inputs.reference_area_ft2}
reference_length_ft = {inputs.reference_length_ft}
cmq_per_rad = {inputs.cmq_per_rad}

[initial]
latitude_deg = 0.0
longitude_deg = 0.0
altitude_ft = {inputs.altitude_ft:.1f}
flight_path_from_vertical_rad = {inputs.flight_path_angle_rad}
heading_deg = 0.0
velocity_body_ft_s = {velocity}
body_rate_wrt_inertial_rad_s = [{inputs.roll_rate_rad_s}, 0.0, {inputs.yawing_velocity_rad_s}]
"""


def with_initial_state(inputs: TableIInputs, *, roll_rate_rad_s: float | None = None,
                       cmq_per_rad: float | None = None,
                       total_alpha_deg: float | None = None) -> TableIInputs:
    """Table I inputs with another spin rate, pitch damping or initial total angle of attack.

    The initial speed is kept; a new total angle puts the whole cross flow in the pitch plane
    (as Table I does: its yaw-plane component is 0), w = V sin(eta), u = V cos(eta).
    """
    changes = {}
    if roll_rate_rad_s is not None:
        changes["roll_rate_rad_s"] = float(roll_rate_rad_s)
    if cmq_per_rad is not None:
        changes["cmq_per_rad"] = float(cmq_per_rad)
    if total_alpha_deg is not None:
        eta = math.radians(check_range("total_alpha_deg", total_alpha_deg, 0.0, 30.0, unit="deg"))
        speed = inputs.speed_ft_s
        changes |= {"longitudinal_velocity_ft_s": speed * math.cos(eta),
                    "yaw_plane_velocity_ft_s": 0.0,
                    "pitch_plane_velocity_ft_s": speed * math.sin(eta)}
    return replace(inputs, **changes)


def quick_envelope(model: str, *, roll_rate_rad_s: float | None = None,
                   cmq_per_rad: float | None = None, total_alpha_deg: float | None = None,
                   rtol: float = 1e-6, altitude_floor_ft: float = 80000.0,
                   n_around: int = 48, n_along: int = 24) -> dict:
    """A quick total-yaw envelope of ``model`` for interactive use (the explorer notebook).

    Table I inputs changed by :func:`with_initial_state`, the note's CN reduction, a coarse
    panel-theory table (``n_around`` x ``n_along``) and a loose tolerance; the 250 000 ft
    start and the ARDC 1959 atmosphere as in :func:`run_case`.

    Returns
    -------
    dict
        ``altitude_ft`` and ``total_alpha_deg`` (arrays of the time history) and ``envelope``
        (:func:`trailblazer.motion.envelope.yaw_envelope`).
    """

    inputs = with_initial_state(table1_inputs(model), roll_rate_rad_s=roll_rate_rad_s,
                                cmq_per_rad=cmq_per_rad, total_alpha_deg=total_alpha_deg)
    theory = theory_aero_table(model, n_around=n_around, n_along=n_along)
    history = run_case(model, theory, rtol=rtol, altitude_floor_ft=altitude_floor_ft,
                       output_step_s=0.01, inputs=inputs, cmq_per_rad=inputs.cmq_per_rad)
    altitude = history["altitudeMsl_ft"].to_numpy()
    total_alpha = history["totalAngleOfAttack_deg"].to_numpy()
    return {"altitude_ft": altitude, "total_alpha_deg": total_alpha,
            "envelope": yaw_envelope(altitude, total_alpha)}


def envelope_figure_rows(histories: dict, q_case: str, max_points: int = 400) -> list[dict]:
    """The plotted data of a Fig. 11 panel: envelopes, their non-oscillating tails and q.

    Parameters
    ----------
    histories : dict
        case name (``"damped"``, ``"undamped"``) -> NESC-named time history of one run.
    q_case : str
        The case whose dynamic pressure is drawn (one of ``histories``).
    max_points : int
        About this many samples of the dynamic pressure are kept (every n-th sample).

    Returns
    -------
    list of dict
        Rows ``case``, ``quantity``, ``altitude_ft``, ``value``; quantities, per case in
        order: ``max_total_yaw_deg`` and ``min_total_yaw_deg``
        (:func:`~trailblazer.motion.envelope.yaw_envelope`), then
        ``dynamic_pressure_lbf_ft2`` (lb/ft^2, case ``q_case``), then per case
        ``total_yaw_no_oscillation_deg``: the total angle after its last extremum
        (:func:`~trailblazer.motion.envelope.non_oscillating_tail`), where maximum and
        minimum coincide, thinned like q.
    """
    if q_case not in histories:
        raise ValueError(f"q_case must be one of {sorted(histories)}, got {q_case!r}")
    rows = []
    for case, h in histories.items():
        env = yaw_envelope(h["altitudeMsl_ft"], h["totalAngleOfAttack_deg"])
        for side in ("max", "min"):
            rows += [{"case": case, "quantity": f"{side}_total_yaw_deg", "altitude_ft": a,
                      "value": v}
                     for a, v in zip(env[f"{side}_altitude_ft"], env[f"{side}_deg"], strict=True)]
    h = histories[q_case]
    step = max(1, len(h) // max_points)
    rows += [{"case": q_case, "quantity": "dynamic_pressure_lbf_ft2", "altitude_ft": a,
              "value": v} for a, v in zip(h["altitudeMsl_ft"][::step],
                                          h["dynamicPressure_lbf_ft2"][::step], strict=True)]
    for case, h in histories.items():
        tail = non_oscillating_tail(h["altitudeMsl_ft"], h["totalAngleOfAttack_deg"])
        keep = np.r_[np.arange(0, tail["altitude_ft"].size, step), tail["altitude_ft"].size - 1]
        keep = np.unique(keep)
        rows += [{"case": case, "quantity": "total_yaw_no_oscillation_deg", "altitude_ft": a,
                  "value": v} for a, v in zip(tail["altitude_ft"][keep],
                                              tail["total_alpha_deg"][keep], strict=True)]
    return rows


def gyroscopic_balance(history, roll_inertia_slug_ft2: float) -> dict:
    """The aerodynamic moment of a run against the moment that turns its spin with the path.

    A body spinning at p whose velocity direction turns at the rate Omega (gravity bends
    the path) keeps its axis near the velocity only if a transverse moment I_x p Omega
    precesses its angular momentum; an axisymmetric body gets that moment from a small
    steady angle of attack, the yaw of repose of spin-stabilised projectiles (R. L. McCoy,
    Modern Exterior Ballistics, 1999). Where the two moments agree, the total angle is that
    steady yaw, not an oscillation.

    Parameters
    ----------
    history : pandas.DataFrame
        NESC-named time history (``time``, ``eiVelocity_ft_s_X/Y/Z``,
        ``bodyAngularRateWrtEi_deg_s_Roll``, ``aero_bodyMoment_ftlbf_M/N``,
        ``altitudeMsl_ft``).
    roll_inertia_slug_ft2 : float
        Roll moment of inertia I_x, slug ft^2 (> 0).

    Returns
    -------
    dict
        Arrays over the samples: ``altitude_ft``; ``aero_moment_ftlbf``, the transverse
        aerodynamic moment sqrt(M^2 + N^2); ``spin_turning_moment_ftlbf``,
        ``I_x |p| Omega`` with ``Omega = |d(v/|v|)/dt|`` (central differences in time).
    """
    ix = check_range("roll_inertia_slug_ft2", roll_inertia_slug_ft2, 1e-12, np.inf,
                     unit="slug ft^2")
    t = history["time"].to_numpy(dtype=float)
    v = history[["eiVelocity_ft_s_X", "eiVelocity_ft_s_Y", "eiVelocity_ft_s_Z"]].to_numpy(
        dtype=float)
    direction = v / np.linalg.norm(v, axis=1)[:, None]
    turning = np.linalg.norm(np.gradient(direction, t, axis=0), axis=1)
    p = np.radians(history["bodyAngularRateWrtEi_deg_s_Roll"].to_numpy(dtype=float))
    moment = np.hypot(history["aero_bodyMoment_ftlbf_M"].to_numpy(dtype=float),
                      history["aero_bodyMoment_ftlbf_N"].to_numpy(dtype=float))
    return {"altitude_ft": history["altitudeMsl_ft"].to_numpy(dtype=float),
            "aero_moment_ftlbf": moment, "spin_turning_moment_ftlbf": ix * np.abs(p) * turning}


def envelope_ends(history, roll_inertia_slug_ft2: float, min_alpha_deg: float = 0.05) -> dict:
    """Where and why the total-yaw envelope of a run ends (Fig. 11).

    Parameters
    ----------
    history : pandas.DataFrame
        NESC-named time history (see :func:`gyroscopic_balance`).
    roll_inertia_slug_ft2 : float
        Roll moment of inertia, slug ft^2.
    min_alpha_deg : float
        The moment ratio is taken over the tail samples whose total angle exceeds this, deg
        (both moments vanish with the angle).

    Returns
    -------
    dict
        ``last_max_altitude_ft``, ``last_min_altitude_ft``: the last envelope points;
        ``width_at_end_deg``: last maximum minus last minimum; ``tail_start_altitude_ft``
        (:func:`~trailblazer.motion.envelope.non_oscillating_tail`); ``tail_peak_deg`` and
        ``tail_peak_altitude_ft``: the largest angle of the tail; ``repose_ratio_min`` and
        ``repose_ratio_max``: the range over the tail of the aerodynamic moment over
        I_x p Omega (:func:`gyroscopic_balance`; 1 for a steady yaw of repose), None when no
        tail sample exceeds ``min_alpha_deg``; ``final_altitude_ft``.
    """
    check_range("min_alpha_deg", min_alpha_deg, 0.0, 90.0, unit="deg")
    h = history["altitudeMsl_ft"].to_numpy(dtype=float)
    alpha = history["totalAngleOfAttack_deg"].to_numpy(dtype=float)
    env = yaw_envelope(h, alpha)
    if env["max_deg"].size == 0 or env["min_deg"].size == 0:
        raise ValueError("the run has no envelope: its total angle never turns")
    tail = non_oscillating_tail(h, alpha)
    i0 = tail["start_index"]
    balance = gyroscopic_balance(history.iloc[i0:], roll_inertia_slug_ft2)
    sel = tail["total_alpha_deg"] > min_alpha_deg
    ratio = (balance["aero_moment_ftlbf"][sel] / balance["spin_turning_moment_ftlbf"][sel]
             if np.count_nonzero(sel) >= 3 else None)
    k = int(np.argmax(tail["total_alpha_deg"]))
    return {"last_max_altitude_ft": float(env["max_altitude_ft"][-1]),
            "last_min_altitude_ft": float(env["min_altitude_ft"][-1]),
            "width_at_end_deg": float(env["max_deg"][-1] - env["min_deg"][-1]),
            "tail_start_altitude_ft": float(tail["altitude_ft"][0]),
            "tail_peak_deg": float(tail["total_alpha_deg"][k]),
            "tail_peak_altitude_ft": float(tail["altitude_ft"][k]),
            "repose_ratio_min": None if ratio is None else float(ratio.min()),
            "repose_ratio_max": None if ratio is None else float(ratio.max()),
            "final_altitude_ft": float(h[-1])}


def scenario_files() -> dict[str, str]:
    """``{file name: TOML text}`` of the two shipped Trailblazer scenarios (``scenarios/``),
    at the register's primary readings."""
    return {f"trailblazer_{model}.toml": scenario_toml(model, theory_aero_table(model))
            for model in MODELS}


if __name__ == "__main__":  # python -m trailblazer.note.reentry [DIRECTORY]: regenerate
    import pathlib
    import sys

    folder = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "scenarios")
    for name, text in scenario_files().items():
        (folder / name).write_text(text)
        print(f"wrote {folder / name}")


def engine_stop(exc: BaseException) -> bool:
    """True for the engine's own stops: a :class:`~trailblazer.motion.integrate.SimulationError`
    guard, or a total angle beyond the aerodynamic table (a ``ValueError`` saying so)."""
    return isinstance(exc, SimulationError) or (
        isinstance(exc, ValueError) and "above the aerodynamic table" in str(exc))


def sensitivity_row(model: str, variant: str, fly) -> dict:
    """One row of the sensitivity table of notebook 08: the envelope at 80 000 ft of one run.

    Parameters
    ----------
    model : {"model1", "model2"}
    variant : str
        What the run changes (the row's label).
    fly : callable
        ``fly()`` -> the run's time history (:func:`run_case`, or a run already flown).

    Returns
    -------
    dict
        ``model``, ``variant``, ``envelope_max_deg_80kft`` and ``envelope_min_deg_80kft``
        (deg), ``max_total_alpha_deg`` (deg) and ``status``: ``"ok"``, or for a run the engine
        stopped (:func:`engine_stop`: a guard, or the 30 deg table limit) NaN values and
        ``"stopped: <reason>"`` cut to 120 characters. Any other error is raised.
    """
    try:
        s = summary(fly())
    except (SimulationError, ValueError) as exc:
        if not engine_stop(exc):
            raise
        return {"model": model, "variant": variant, "envelope_max_deg_80kft": np.nan,
                "envelope_min_deg_80kft": np.nan, "max_total_alpha_deg": np.nan,
                "status": f"stopped: {exc}"[:120]}
    return {"model": model, "variant": variant,
            "envelope_max_deg_80kft": s["envelope_max_deg_at"],
            "envelope_min_deg_80kft": s["envelope_min_deg_at"],
            "max_total_alpha_deg": s["max_total_alpha_deg"], "status": "ok"}


#: Result names of notebook 08 that read a summary key of another name (the envelope at the
#: altitude of :func:`trailblazer.motion.envelope.summary`, 80 000 ft).
RESULT_SOURCES = {"envelope_max_deg_80kft": "envelope_max_deg_at",
                  "envelope_min_deg_80kft": "envelope_min_deg_at"}


def run_results(run_summary: dict, names) -> dict:
    """The named results of one run from its summary, in the order given.

    Parameters
    ----------
    run_summary : dict
        The run's :func:`trailblazer.motion.envelope.summary`, with the neck keys of notebook
        08 (:func:`trailblazer.note.flight.envelope_neck`).
    names : sequence of str
        Result names; ``envelope_max_deg_80kft`` and ``envelope_min_deg_80kft`` read
        ``envelope_max_deg_at`` and ``envelope_min_deg_at`` (:data:`RESULT_SOURCES`), every
        other name the summary key of that name.

    Returns
    -------
    dict
    """
    return {name: run_summary[RESULT_SOURCES.get(name, name)] for name in names}

