"""Every notebook, run by papermill in fast mode (one shared build), and what it exported.

For each notebook: the executed copy exists, its figures exist as non-empty PNG, SVG and CSV
with every CSV column documented, its results JSON exists, and its key numbers agree with an
independent value within a stated tolerance.
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import pandas as pd
import pytest
from conftest import ROOT
from pygasflow.solvers import conical_shockwave_solver

from trailblazer.note import bodies
from trailblazer.note.data import load_values

NOTEBOOK_STEMS = sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb"))

def sphere_cone_length_over_diameter(half_angle_deg: float, bluntness: float) -> float:
    """Closed form: nose cap depth rn (1 - sin t) plus the frustum (R - rn cos t) / tan t."""
    t = math.radians(half_angle_deg)
    return (bluntness * (1 - math.sin(t)) + (1 - bluntness * math.cos(t)) / math.tan(t)) / 2


def inverse_square_altitude_ft(g_ft_s2: float) -> float:
    """Altitude where g0 (r0 / (r0 + h))^2 = g, with g0 = 9.80665 m/s^2, r0 = 6 356 766 m."""
    g0, r0 = 9.80665 / 0.3048, 6356766.0 / 0.3048
    return r0 * (math.sqrt(g0 / g_ft_s2) - 1)


def sphere_cone_volume_area(bluntness: float, half_angle_deg: float = 9.0):
    """Volume (ft^3) and closed-surface area (ft^2) of the full-scale body, by hand."""
    radius = load_values("models")["full_scale_base_diameter_in"] / 24.0
    t = math.radians(half_angle_deg)
    rn = bluntness * radius
    cap_depth = rn * (1 - math.sin(t))
    r_t = rn * math.cos(t)
    frustum = (radius - r_t) / math.tan(t)
    volume = (math.pi * cap_depth**2 * (3 * rn - cap_depth) / 3
              + math.pi * frustum * (r_t**2 + r_t * radius + radius**2) / 3)
    area = (2 * math.pi * rn * cap_depth + math.pi * (r_t + radius) * frustum / math.cos(t)
            + math.pi * radius**2)
    return volume, area


def prandtl_meyer_rad(mach: float, g: float) -> float:
    """nu(M) of NACA 1135 eq. 171a."""
    a = math.sqrt((g + 1) / (g - 1))
    return a * math.atan(math.sqrt(mach**2 - 1) / a) - math.atan(math.sqrt(mach**2 - 1))


def mach_from_total_pressure_ratio(p0_over_p: float, g: float) -> float:
    """Invert the isentropic p0/p = (1 + (g-1)/2 M^2)^(g/(g-1))."""
    return math.sqrt(2 / (g - 1) * (p0_over_p ** ((g - 1) / g) - 1))


def base_turn_normal_shock_gas_deg(mach: float, half_angle_deg: float, g: float) -> float:
    """Frozen base turn of the normal-shock gas (the headline method of notebook 05)."""
    pitot = rayleigh_cp_max(mach, g) * g * mach**2 / 2 + 1          # p02 / p_inf
    p_edge = 1 + rayleigh_cp_max(mach, g) * math.sin(math.radians(half_angle_deg)) ** 2 * (
        g * mach**2 / 2)                                            # Newtonian cone p / p_inf
    m_edge = mach_from_total_pressure_ratio(pitot / p_edge, g)
    m_base = mach_from_total_pressure_ratio(pitot / ((1 - g / 2) * p_edge), g)
    return math.degrees(prandtl_meyer_rad(m_base, g) - prandtl_meyer_rad(m_edge, g))


def lip_shadow_boundary_deg() -> float:
    """Free-stream ray past the base shoulder to the skirt lip of the primary antenna."""
    rho = bodies.ANTENNA.lip_radius_over_base_radius
    lam = bodies.ANTENNA.length_over_base_diameter
    return math.degrees(math.atan2(0.5 * (1 - rho), lam))


def precession_half_angle_deg(model: str) -> float:
    """Torque-free cone half angle atan(It r / (Ix p)) from the decoded Table I rates."""
    t = load_values("table1")
    spin = t[f"{model}.roll_inertia_slug_ft2"] * t[f"{model}.roll_rate_rad_s"]
    transverse = t[f"{model}.pitch_yaw_inertia_slug_ft2"] * t[f"{model}.yawing_velocity_rad_s"]
    return math.degrees(math.atan2(abs(transverse), abs(spin)))


def body_alone_ca_alpha0(bluntness: float, half_angle_deg: float, cp_max: float) -> float:
    """CA at alpha = 0 of the note's theory, by hand (cap: Cp,max cos^2, cone: 2 sin^2)."""
    t = math.radians(half_angle_deg)
    b = bluntness
    return (cp_max * b**2 * (1 - math.sin(t) ** 4) / 2
            + 2 * math.sin(t) ** 2 * (1 - b**2 * math.cos(t) ** 2))


def body_alone_cn_slope(bluntness: float, half_angle_deg: float, cp_max: float) -> float:
    """dCN/dalpha at alpha = 0 per rad, same laws, by hand."""
    t = math.radians(half_angle_deg)
    b = bluntness
    cos2 = math.cos(t) ** 2
    return cp_max * b**2 * cos2**2 / 2 + 2 * cos2 * (1 - b**2 * cos2)


def allen_eggers_peak_q() -> float:
    """Peak dynamic pressure beta V_E^2 sin(gamma) / (2 e H) of scenarios/allen_eggers_entry,
    lb/ft^2 (Allen and Eggers, NACA Report 1381, 1958), from the scenario file's inputs."""
    spec = tomllib.loads((ROOT / "scenarios" / "allen_eggers_entry.toml").read_text())
    beta = spec["vehicle"]["mass_slug"] / (spec["aero"]["cd"] * spec["aero"]["reference_area_ft2"])
    speed = math.hypot(*spec["initial"]["velocity_body_ft_s"])
    sin_path = math.cos(spec["initial"]["flight_path_from_vertical_rad"])  # below the horizontal
    return beta * speed**2 * sin_path / (2 * math.e * spec["atmosphere"]["scale_height_ft"])


def rayleigh_cp_max(mach: float, gamma: float) -> float:
    """Cp,max from the Rayleigh pitot formula, written out here independently of the package."""
    g, m2 = gamma, mach * mach
    ratio = ((g + 1) ** 2 * m2 / (4 * g * m2 - 2 * (g - 1))) ** (g / (g - 1)) * (
        1 - g + 2 * g * m2) / (g + 1)
    return (ratio - 1) / (g * m2 / 2)


CP_AIR = rayleigh_cp_max(6.8, 1.4)

# stem -> figures it must export and results it must hold: key -> (value, abs tol, why).
EXPECTED = {
    "01_cpmax": {
        "figures": ["cpmax"],
        "results": {
            # Independent: NACA 1135 hypersonic limit bounds and the closed form at M = 6.8.
            "air.cp_max": (1.8228, 5e-4, "Rayleigh pitot, M 6.8, gamma 1.4 (NACA 1135 eq. 100)"),
            "helium.cp_max": (1.7611, 5e-4, "Rayleigh pitot, M 21.2, gamma 5/3"),
        },
    },
    "02_models_fig01_02": {
        "figures": ["fig01", "fig02"],
        "results": {
            "model1.length_over_base_diameter": (
                sphere_cone_length_over_diameter(9.0, 0.660), 1e-6, "closed form"),
            "model2.length_over_base_diameter": (
                sphere_cone_length_over_diameter(9.0, 0.324), 1e-6, "closed form"),
            "model1.cg_over_length": (
                0.662 / sphere_cone_length_over_diameter(9.0, 0.660), 1e-6,
                "Table I c.g. 0.662 diameters over the closed-form length"),
        },
    },
    "03_configurations_fig03": {
        "figures": ["fig03"],
        "results": {
            # Closed-form sphere-cone volume and closed-surface area at the data/models.csv
            # diameter. The inscribed mesh is smaller, second order in facet size: 0.33 % on
            # the fast build's coarser mesh, so 0.5 % (tests/test_mesh.py holds the default
            # mesh to 0.1 %).
            "model1.body.volume_ft3": (sphere_cone_volume_area(0.660)[0],
                                       0.005 * sphere_cone_volume_area(0.660)[0],
                                       "cap plus frustum volume"),
            "model1.body.area_ft2": (sphere_cone_volume_area(0.660)[1],
                                     0.005 * sphere_cone_volume_area(0.660)[1],
                                     "cap, frustum and base areas"),
            "model2.body.volume_ft3": (sphere_cone_volume_area(0.324)[0],
                                       0.005 * sphere_cone_volume_area(0.324)[0],
                                       "cap plus frustum volume"),
        },
    },
    "04_table1": {
        "figures": ["table1"],
        "results": {
            "initial_total_alpha_deg": (
                math.degrees(math.atan2(5435.0, 20285.0)), 1e-6, "Table I tokens 5435.0, 20 285.0"),
            "initial_speed_ft_s": (math.hypot(5435.0, 20285.0), 1e-3, "same tokens"),
            "gravity_altitude_ft": (
                inverse_square_altitude_ft(31.869), 1.0, "inverse-square gravity, ARDC radius"),
        },
    },
    "06_flowfield_fig04": {
        "figures": ["fig04a", "fig04b"],
        "results": {
            "billig_standoff_ratio": (0.143 * math.exp(3.24 / 6.8**2), 1e-9,
                                      "Billig 1967 sphere standoff correlation"),
            "cone_shock_angle_deg": (
                conical_shockwave_solver(6.8, "theta_c", 9.0, gamma=1.4, to_dict=True)["beta"],
                0.01, "pygasflow Taylor-Maccoll, 9 deg cone, M 6.8"),
            "shielded_antenna_fraction_alpha0": (1.0, 0.0, "boundary angle > cone half angle"),
        },
    },
    "07_aerodynamics_fig05_08": {
        "figures": ["fig05", "fig06", "fig07", "fig08"],
        "results": {
            "model1.air.ca_alpha0": (body_alone_ca_alpha0(0.660, 9.0, CP_AIR), 1e-6,
                                     "closed form at alpha = 0"),
            "model2.air.ca_alpha0": (body_alone_ca_alpha0(0.324, 9.0, CP_AIR), 1e-6,
                                     "closed form at alpha = 0"),
            "model1.air.ca_alpha180": (-CP_AIR, 1e-9, "flat base face-on: -Cp,max"),
            "model1.air.cn_slope_per_rad": (body_alone_cn_slope(0.660, 9.0, CP_AIR), 1e-4,
                                            "closed-form slope at alpha = 0"),
        },
    },
    "07c_pressure_laws": {
        "figures": ["laws_cn_slope", "laws_cm_slope", "laws_pitch_up", "laws_spread"],
        "results": {
            "model1.note.cn_slope_per_rad": (body_alone_cn_slope(0.660, 9.0, CP_AIR), 1e-4,
                                             "closed-form slope at alpha = 0"),
            "model1.prandtl_meyer.cn_slope_change_percent": (
                0.0, 1e-8, "nothing faces away from the flow near alpha = 0"),
            "flow.cone_cp_taylor_maccoll": (
                (conical_shockwave_solver(6.8, "theta_c", 9.0, gamma=1.4,
                                          to_dict=True)["pc_pu"] - 1) / (0.7 * 6.8**2),
                1e-6, "pygasflow Taylor-Maccoll, 9 deg cone, M 6.8"),
        },
    },
    "08b_allen_eggers": {
        "figures": ["allen_eggers"],
        "results": {
            # Allen and Eggers (1958): q_max = beta V_E^2 sin(gamma) / (2 e H), written out
            # here from the scenario file's inputs
            "peak_q_closed_lbf_ft2": (allen_eggers_peak_q(), 1e-6,
                                      "closed-form peak dynamic pressure, lb/ft^2"),
            "peak_q_lbf_ft2": (allen_eggers_peak_q(), 0.5,
                               "the engine's peak against the closed form (3e-5 relative)"),
            "speed_max_rel_error": (0.0, 1e-3, "the 0.1 % asked of the check"),
        },
    },
    "09_explorer": {
        "figures": ["explorer_aero", "explorer_motion"],
        "results": {
            "aero.ca_at_180": (-CP_AIR, 5e-6, "-Cp,max at M 6.8, gamma 1.4"),
            "aero.ca_at_0": (body_alone_ca_alpha0(0.660, 9.0, CP_AIR), 1e-6, "closed form"),
            "motion.initial_total_alpha_deg": (
                math.degrees(math.atan2(5435.0, 20285.0)), 1e-6, "Table I velocity tokens"),
        },
    },
    "07b_panel_convergence": {
        "figures": ["panel_convergence", "panel_antenna_onset"],
        "results": {
            "convergence.max_rel_error_figure_mesh": (
                1 - 72 / (2 * math.pi) * math.sin(2 * math.pi / 72), 1e-6,
                "base-disk area deficit of a 72-gon inscribed in the base circle (CA at 180 deg)"),
            # The centroid rule's onset, extrapolated to zero facet size, must land on the
            # straight free-stream ray from the shoulder to the lip. On the 0.278 D skirt of the
            # primary reading the fast build's 48x24 and 96x48 meshes are not yet in the
            # first-order range: first-order Richardson lands 0.89 and 0.49 deg off (the full
            # build's 144x72 / 192x96 pair 0.36 and 0.08 deg; it was 0.3 with the 0.524 D skirt
            # of the cone reading), so 1 deg; the fraction rule the figures use gives the ray
            # itself on every mesh (tests/test_panel.py).
            "model1.panel.antenna_onset_alpha_deg_extrapolated": (
                lip_shadow_boundary_deg(), 1.0, "free-stream ray past the shoulder to the lip"),
            "model2.panel.antenna_onset_alpha_deg_extrapolated": (
                lip_shadow_boundary_deg(), 1.0, "same, model 2"),
        },
    },
    "08_motion_fig09_11": {
        "figures": ["fig09", "fig10", "fig11a", "fig11b", "motion_sensitivity"],
        "results": {
            "model1.initial_cone_half_angle_deg": (
                precession_half_angle_deg("model1"), 0.02,
                "torque-free precession cone from Table I inertias and rates"),
            "model2.initial_cone_half_angle_deg": (
                precession_half_angle_deg("model2"), 0.02, "same, model 2"),
            "model1.speed_ft_s_100kft": (
                15900.0, 0.03 * 15900.0, "note p. 5, 'about 15 900 ft/s' (claim C22 tolerance)"),
        },
    },
    "05_test_conditions": {
        "figures": ["helium_reynolds_vs_t0", "atmosphere_comparison", "base_turn_angle"],
        "results": {
            "flow_turn.frozen_deg": (
                base_turn_normal_shock_gas_deg(16.0, 9.0, 1.4), 1e-6,
                "pitot state expanded to the Newtonian cone pressure, then Prandtl-Meyer to "
                "p_b = (1 - gamma/2) p_e, written out in this file"),
            "air.static_temperature_K": (
                (550.0 + 459.67) / 1.8 / (1 + 0.2 * 6.8**2), 1e-3,
                "isentropic T0/T at M 6.8 from T0 = 550 F (p. 4)"),
            "air.reynolds_per_ft": (
                1.68e6, 0.05 * 1.68e6,
                "note p. 4; 5 %: the 1965 viscosity correlation is unknown and M +/- 0.05 alone "
                "moves Re by 1.7 %"),
        },
    },
}


def lookup(results: dict, dotted: str):
    value = results
    for part in dotted.split("."):
        value = value[part]
    return value


@pytest.mark.parametrize("stem", NOTEBOOK_STEMS)
def test_notebook_executed_and_exported_results(fast_build, stem):
    assert (fast_build / "notebooks" / f"{stem}.ipynb").is_file()
    results_path = fast_build / "results" / f"{stem}.json"
    assert results_path.is_file(), f"{stem} wrote no results JSON"
    results = json.loads(results_path.read_text())
    assert results, f"{stem} results are empty"
    for key, (value, tol, why) in EXPECTED.get(stem, {}).get("results", {}).items():
        got = lookup(results, key)
        assert got == pytest.approx(value, abs=tol), (
            f"{stem}:{key} = {got}, expected {value} +/- {tol} ({why})")


@pytest.mark.parametrize("stem", [s for s in NOTEBOOK_STEMS if EXPECTED.get(s, {}).get("figures")])
def test_notebook_figures_exported(fast_build, stem):
    figures = fast_build / "figures"
    for figure_id in EXPECTED[stem]["figures"]:
        for suffix in (".png", ".svg", ".csv"):
            path = figures / f"{figure_id}{suffix}"
            assert path.is_file() and path.stat().st_size > 0, f"{stem}: missing {path.name}"


def test_every_csv_column_is_documented(fast_build):
    csvs = sorted((fast_build / "figures").glob("*.csv"))
    assert csvs
    for csv in csvs:
        columns_file = csv.with_suffix(".columns.json")
        assert columns_file.is_file(), f"{csv.name} has no .columns.json"
        documented = json.loads(columns_file.read_text())
        frame = pd.read_csv(csv)
        assert len(frame) > 0, f"{csv.name} is empty"
        missing = set(frame.columns) - set(documented)
        assert not missing, f"{csv.name}: undocumented columns {sorted(missing)}"


def test_figure_captions_name_notebook_and_commit(fast_build):
    executed = fast_build / "notebooks" / "01_cpmax.ipynb"
    text = executed.read_text()
    assert "Made by `notebooks/01_cpmax.ipynb` at commit" in text


def test_no_machine_paths_in_results_or_book(fast_build):
    pages = list(Path(fast_build / "html").rglob("*.html"))
    assert pages
    for path in [*Path(fast_build / "results").glob("*.json"), *pages]:
        text = path.read_text(errors="replace")
        assert str(fast_build) not in text, f"{path.name} shows the build path"
        assert str(ROOT) not in text, f"{path.name} shows the checkout path"


def test_assumptions_table_counts_every_value_not_read_legibly(fast_build):
    from collections import Counter

    from trailblazer.note.data import load_value_rows, value_files

    counted = Counter(row["confidence"] for path in value_files()
                      for row in load_value_rows(path) if row["confidence"] != "read")
    results = json.loads((fast_build / "results" / "10_assumptions_table.json").read_text())
    assert results["count"] == dict(counted)
