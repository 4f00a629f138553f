"""The example body files of bodies/, each against something independent of the aero command.

The note's two bodies against the package's own Figs. 5-8 computation (notebook 07: the
panel method on the 72 x 36 mesh, the exact shadow of the configuration); a sphere and a
flat-faced cylinder against closed forms; a sharp cone against pygasflow; an Apollo-like
capsule and a flared cone, panel against exact shadow at every degree; a box mesh at
sideslip against the face-by-face closed form.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from trailblazer.aero import exact_shadow, panel
from trailblazer.aero.pressure_laws import LawSet
from trailblazer.aerotable.bodyfile import load_body_file, parse_body
from trailblazer.aerotable.table import coefficient_table
from trailblazer.flow.gasdynamics import cp_max

BODIES = Path(__file__).resolve().parents[1] / "bodies"


def _spec(name, **angles):
    """The body file ``name``, with its [angles] table replaced when ``angles`` are given."""
    path = BODIES / f"{name}.toml"
    if not angles:
        return load_body_file(path)
    data = tomllib.loads(path.read_text())
    data["angles"] = angles
    return parse_body(data, source=path.name, directory=BODIES)


def _within(panel_value, exact_value, rel=0.005, floor=0.005):
    """|panel - exact| <= max(rel |exact|, floor) at every angle."""
    diff = np.abs(np.asarray(panel_value) - np.asarray(exact_value))
    return bool(np.all(diff <= np.maximum(rel * np.abs(exact_value), floor)))


@pytest.mark.parametrize("model,configuration", [("model1", "nozzle_antenna"),
                                                 ("model2", "nozzle")])
def test_note_bodies_are_the_note_configurations(model, configuration):
    from trailblazer.note import bodies

    spec = _spec(f"trailblazer_{model}")
    ours = spec.body.segments()
    theirs = bodies.configuration(model, configuration).segments()
    assert [(s.kind, s.law, s.component) for s in ours] == \
        [(s.kind, s.law, s.component) for s in theirs]
    for a, b in zip(ours, theirs, strict=True):
        np.testing.assert_allclose([*a.start, *a.end], [*b.start, *b.end], rtol=1e-12,
                                   atol=1e-12)
    body = bodies.body(model)
    assert spec.moment_center[0] == pytest.approx(bodies.moment_center_x(model), rel=1e-12)
    assert spec.ref_area == pytest.approx(body.base_area, rel=1e-12)
    assert spec.ref_length == pytest.approx(body.base_diameter, rel=1e-12)


@pytest.mark.parametrize("model,configuration", [("model1", "nozzle_antenna"),
                                                 ("model2", "nozzle")])
def test_note_body_table_equals_figs_5_to_8(model, configuration):
    """The table's panel columns are notebook 07's panel curves (PANEL_MESH, the note's law
    in air), its exact columns the exact shadow of the note's configuration."""
    from trailblazer.geometry.mesh import PANEL_MESH
    from trailblazer.note import bodies, conditions

    spec = _spec(f"trailblazer_{model}", alpha_step_deg=15.0)
    table, _ = coefficient_table(spec)
    air = conditions.medium("air")
    body = bodies.body(model)
    args = (bodies.moment_center_x(model), body.base_area, body.base_diameter)
    alpha = table["alpha_deg"].to_numpy()
    mesh = bodies.configuration_mesh(model, configuration, *PANEL_MESH)
    figure = panel.coefficients(mesh, alpha, cp_max(air.mach, air.gamma), *args)
    exact = exact_shadow.coefficients(bodies.configuration(model, configuration), alpha,
                                      cp_max(air.mach, air.gamma), *args)
    for key in ("CN", "CA", "Cm"):
        np.testing.assert_allclose(table[f"{key}_panel"], figure[key], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(table[f"{key}_exact"], exact[key], rtol=1e-9, atol=1e-12)


def test_sphere_drag_is_half_cp_max_at_every_angle():
    spec = _spec("sphere")
    table, _ = coefficient_table(spec)
    a = np.radians(table["alpha_deg"])
    half = 0.5 * cp_max(10.0, 1.4)
    for kind, tol in (("exact", 1e-6), ("panel", 0.005 * half)):
        ca, cn = table[f"CA_{kind}"], table[f"CN_{kind}"]
        drag = ca * np.cos(a) + cn * np.sin(a)          # along the free stream
        lift = cn * np.cos(a) - ca * np.sin(a)
        np.testing.assert_allclose(drag, half, atol=tol)
        np.testing.assert_allclose(lift, 0.0, atol=tol)
        np.testing.assert_allclose(table[f"Cm_{kind}"], 0.0, atol=tol)
    assert table["CA_exact"][0] == pytest.approx(half, abs=1e-6)


def test_flat_faced_cylinder_base_first_has_ca_minus_cp_max():
    spec = _spec("flat_cylinder")
    table, _ = coefficient_table(spec)
    row = table[table["alpha_deg"] == 180.0].iloc[0]
    peak = cp_max(8.0, 1.4)
    assert row["CA_exact"] == pytest.approx(-peak, abs=1e-6)
    # the 72-gon base has (72 / 2 pi) sin(2 pi / 72) of the disk's area
    assert row["CA_panel"] == pytest.approx(-peak * 36 / math.pi * math.sin(math.pi / 36),
                                            rel=1e-9)
    assert abs(row["CN_exact"]) < 1e-9 and abs(row["Cm_exact"]) < 1e-9


def test_sharp_cone_matches_pygasflow():
    """Impact theory on a 10-deg sharp cone (Wells and Armstrong 1962 through pygasflow),
    0-90 deg, where the flat base faces away from the flow."""
    from pygasflow.atd.newton import sharp_cone_solver

    spec = _spec("sharp_cone", alpha_step_deg=5.0, alpha_stop_deg=90.0)
    table, _ = coefficient_table(spec)
    with np.errstate(all="ignore"):
        ref = sharp_cone_solver(1.0, math.radians(10.0), np.radians(table["alpha_deg"]),
                                to_dict=True)
    for key in ("CN", "CA"):
        np.testing.assert_allclose(table[f"{key}_exact"], ref[key], atol=1e-6)
        np.testing.assert_allclose(table[f"{key}_panel"], ref[key], atol=5e-3)


@pytest.mark.parametrize("name", ["capsule", "flared_cone"])
def test_panel_within_half_percent_of_exact_from_0_to_180_deg(name):
    spec = _spec(name)
    assert spec.alpha_deg == tuple(float(a) for a in range(181))
    table, _ = coefficient_table(spec)
    for key in ("CN", "CA", "Cm"):
        assert _within(table[f"{key}_panel"], table[f"{key}_exact"]), key
        # the estimated discretisation error bounds the actual one within a factor of 3
        diff = np.abs(table[f"{key}_panel"] - table[f"{key}_exact"])
        assert np.all(diff <= 3.0 * table[f"{key}_panel_error"] + 2e-4), key


def _box_closed_form(alpha_deg, beta_deg, peak, centre, area, length):
    """Face by face: Cp = Cp,max (n . v)^2 where the face meets the flow, no shadow."""
    faces = [((-1, 0, 0), (0.0, 0, 0), 0.5), ((1, 0, 0), (2.0, 0, 0), 0.5),
             ((0, -1, 0), (1.0, -0.5, 0), 1.0), ((0, 1, 0), (1.0, 0.5, 0), 1.0),
             ((0, 0, -1), (1.0, 0, -0.25), 2.0), ((0, 0, 1), (1.0, 0, 0.25), 2.0)]
    a, b = math.radians(alpha_deg), math.radians(beta_deg)
    v = np.array([math.cos(a) * math.cos(b), -math.sin(b), math.sin(a) * math.cos(b)])
    force = np.zeros(3)
    moment = np.zeros(3)
    for n, c, face_area in faces:
        n = np.array(n, dtype=float)
        s = -n @ v
        if s > 0:
            f = -peak * s * s * face_area * n / area
            force += f
            moment += np.cross(np.array(c) - centre, f) / length
    return {"CA": force[0], "CY": force[1], "CN": force[2], "Cl": -moment[0],
            "Cm": moment[1], "Cn": -moment[2]}


def test_box_mesh_at_sideslip_matches_face_closed_form():
    spec = _spec("box")
    assert spec.is_mesh and len(spec.mesh.faces) == 12
    table, _ = coefficient_table(spec)
    assert len(table) == 15
    peak = LawSet.preset("modified", 10.0, 1.4).cp_max
    centre = np.array(spec.moment_center)
    for _, row in table.iterrows():
        ref = _box_closed_form(row["alpha_deg"], row["beta_deg"], peak, centre, 0.5, 2.0)
        for key, value in ref.items():
            assert row[key] == pytest.approx(value, abs=1e-12), (key, row["alpha_deg"],
                                                                  row["beta_deg"])
