"""Bad body files give one-line errors naming the file and the key; the two commands chain.

Each bad file is a good example of bodies/ with one thing broken: a mesh with a hole, a
face turned inside out, every face turned inside out, a piece that does not join the
previous one, a nose wider than the base, a NaN, an unknown key, a value out of range, two
length units. The worked example flies the capsule's table: body -> table -> flight.
"""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from trailblazer.aerotable.bodyfile import BodyFileError, load_body_file
from trailblazer.aerotable.command import aero_command

BODIES = Path(__file__).resolve().parents[1] / "bodies"


def _write_mesh(path, faces_edit):
    import trimesh

    box = trimesh.creation.box(extents=[2.0, 1.0, 0.5])
    box.apply_translation([1.0, 0.0, 0.0])
    faces = faces_edit(np.array(box.faces))
    kind = "stl_ascii" if path.suffix == ".stl" else path.suffix[1:]
    trimesh.Trimesh(box.vertices, faces, process=False).export(path, file_type=kind)


def _mesh_body(tmp_path, faces_edit, suffix=".stl"):
    mesh = tmp_path / f"broken{suffix}"
    _write_mesh(mesh, faces_edit)
    text = (BODIES / "box.toml").read_text().replace('"box.stl"', f'"{mesh.name}"')
    body = tmp_path / "broken_box.toml"
    body.write_text(text)
    return body


def _error(path):
    with pytest.raises(BodyFileError) as info:
        load_body_file(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{Path(path).name}: ")
    return message


def _edited(tmp_path, name, old, new):
    text = (BODIES / f"{name}.toml").read_text()
    assert old in text
    path = tmp_path / f"bad_{name}.toml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_mesh_with_a_hole_is_refused(tmp_path):
    message = _error(_mesh_body(tmp_path, lambda f: f[1:]))
    assert "key 'body.mesh'" in message and "not watertight" in message
    assert "3 edges belong to one face only" in message


def test_mesh_with_an_inverted_face_is_refused(tmp_path):
    def flip_one(faces):
        faces[4] = faces[4][::-1]
        return faces

    message = _error(_mesh_body(tmp_path, flip_one, ".ply"))
    assert "key 'body.mesh'" in message and "not consistently oriented" in message


def test_mesh_turned_inside_out_is_refused(tmp_path):
    message = _error(_mesh_body(tmp_path, lambda f: f[:, ::-1], ".obj"))
    assert "key 'body.mesh'" in message and "pointing inward" in message


def test_piece_that_does_not_join_the_previous_is_refused(tmp_path):
    path = _edited(tmp_path, "flared_cone", "start_radius_ft = 0.4 ", "start_radius_ft = 0.45")
    message = _error(path)
    assert "key 'body.piece[2].start_radius_ft'" in message and "does not join" in message


def test_nose_radius_larger_than_the_base_is_refused(tmp_path):
    path = _edited(tmp_path, "trailblazer_model1", "radius_ft = 0.53625", "radius_ft = 0.9")
    message = _error(path)
    assert "key 'body.piece[1].end_radius_ft'" in message
    assert "the nose is larger than the base" in message


def test_nan_value_is_refused(tmp_path):
    path = _edited(tmp_path, "sphere", "radius_m = 1.0\n", "radius_m = nan\n")
    message = _error(path)
    assert "key 'body.piece[0].radius_m'" in message and "finite" in message


def test_unknown_key_out_of_range_and_mixed_units_are_refused(tmp_path):
    message = _error(_edited(tmp_path, "capsule", "gas = ", "gass = 1\ngas = "))
    assert "key 'flow.gass'" in message and "unknown key" in message
    message = _error(_edited(tmp_path, "capsule", "mach = 25.0", "mach = 0.8"))
    assert "key 'flow.mach'" in message and "(1.0, 100.0]" in message
    message = _error(_edited(tmp_path, "capsule", "moment_center_x_m", "moment_center_x_ft"))
    assert "key 'reference.moment_center_x_ft'" in message and "one length unit" in message
    message = _error(_edited(tmp_path, "capsule", "laws = \"modified\"", "laws = \"newton\""))
    assert "key 'flow.laws'" in message and "modified_pm_base" in message


def test_command_prints_one_line_and_exits_2_on_a_bad_file(tmp_path, capsys):
    path = _edited(tmp_path, "sphere", "radius_m = 1.0\n", "radius_m = nan\n")
    out = tmp_path / "table.csv"
    assert aero_command(path, out) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "bad_sphere.toml" in err
    assert not out.exists()


def test_capsule_body_to_table_to_flight(tmp_path, capsys):
    """The README's worked example: the [aero] table written into the scenario holds the
    table's exact-shadow CA and CN, and the engine's axial force at the start is
    -q S CA of the table at the start's angle of attack."""
    from trailblazer.motion.scenario import simulate_command

    body = tmp_path / "capsule.toml"
    shutil.copy(BODIES / "capsule.toml", body)
    scenario = tmp_path / "capsule_flight.toml"
    shutil.copy(BODIES / "capsule_flight.toml", scenario)
    table_path = tmp_path / "capsule.csv"
    assert aero_command(body, table_path, scenario) == 0
    header = [line for line in table_path.read_text().splitlines() if line.startswith("#")]
    assert any("sha256" in line for line in header)
    assert any(line.startswith("# package: trailblazer") for line in header)
    table = pd.read_csv(table_path, comment="#")
    aero = tomllib.loads(scenario.read_text())["aero"]
    np.testing.assert_allclose(aero["ca"], table["CA_exact"], rtol=1e-9)
    np.testing.assert_allclose(aero["cn"], table["CN_exact"], rtol=1e-9, atol=1e-12)
    assert aero["cmq_per_rad"] == -0.1
    # the committed example holds the table this command writes
    committed = tomllib.loads((BODIES / "capsule_flight.toml").read_text())["aero"]
    np.testing.assert_allclose(committed["ca"], aero["ca"], rtol=1e-9)

    flight = tmp_path / "flight.csv"
    assert simulate_command(scenario, flight, progress=False) == 0
    first = pd.read_csv(flight).iloc[0]
    ca = np.interp(first["totalAngleOfAttack_deg"], table["alpha_deg"], table["CA_exact"])
    expected = -first["dynamicPressure_lbf_ft2"] * aero["reference_area_ft2"] * ca
    assert first["aero_bodyForce_lbf_X"] == pytest.approx(expected, rel=1e-6)
    capsys.readouterr()


def test_readme_body_example_is_the_capsule_body_file():
    """The README's body-file example parses and describes bodies/capsule.toml's body."""
    from trailblazer.aerotable.bodyfile import parse_body

    text = (BODIES.parent / "README.md").read_text()
    block = next(b.split("```", 1)[0] for b in text.split("```toml\n")[1:] if "[body]" in b)
    example = parse_body(tomllib.loads(block), source="README.md")
    capsule = load_body_file(BODIES / "capsule.toml")
    assert example.body.segments() == capsule.body.segments()
    assert example.laws == capsule.laws and example.alpha_deg == capsule.alpha_deg
    assert example.moment_center == capsule.moment_center
    assert example.ref_area == capsule.ref_area and example.ref_length == capsule.ref_length


def test_command_refuses_to_write_over_its_inputs(tmp_path, capsys):
    body = tmp_path / "box.toml"
    shutil.copy(BODIES / "box.toml", body)
    shutil.copy(BODIES / "box.stl", tmp_path / "box.stl")
    scenario = tmp_path / "flight.toml"
    shutil.copy(BODIES / "capsule_flight.toml", scenario)
    before = scenario.read_text()
    assert aero_command(body, body) == 2
    assert "is the body file itself" in capsys.readouterr().err
    assert aero_command(body, scenario, scenario) == 2
    assert "is the scenario file itself" in capsys.readouterr().err
    assert scenario.read_text() == before
    assert aero_command(body, tmp_path / "t.csv", tmp_path / "missing.toml") == 2
    assert "scenario file not found" in capsys.readouterr().err
