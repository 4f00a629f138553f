"""The reconstruction register against the project's data files and closed forms."""

import math

import pytest

from trailblazer.geometry.shapes import skirt_length_for_boundary_angle
from trailblazer.note import bodies, reentry
from trailblazer.note.conditions import cn_slope_below_theory, physical_boundary_angle_deg
from trailblazer.note.data import DataFileError, load_values
from trailblazer.note.study import afterbody, trajectories
from trailblazer.note.study.register import (
    parameters,
    point_from_unit,
    point_label,
    primary_point,
    reading_value,
    validate_point,
)


def test_cn_readings_are_the_two_meanings_of_percent_below():
    """literal: 1 - deficit; ratio: 1 / (1 + deficit), deficits from note_statements.csv."""
    for model in ("model1", "model2"):
        deficit = cn_slope_below_theory(model)
        assert reading_value("cn_reading", "literal", model) == pytest.approx(1 - deficit)
        assert reading_value("cn_reading", "ratio", model) == pytest.approx(1 / (1 + deficit),
                                                                           abs=1e-6)
        point = primary_point()
        assert trajectories.cn_factor(point, model) == pytest.approx(1 - deficit)
        point.update({"cn_reading": "ratio", f"cn_deficit_offset.{model}": 5.0})
        assert trajectories.cn_factor(point, model) == pytest.approx(1 / (1.05 + deficit))


def test_primary_reading_repeats_the_project_data():
    table1 = load_values("table1")
    models = load_values("models")
    assert reading_value("table1_rates.model1", "in_order") == table1[
        "model1.yawing_velocity_rad_s"]
    assert reading_value("table1_rates.model2", "in_order") == table1[
        "model2.yawing_velocity_rad_s"]
    assert reading_value("table1_rates.model1", "swapped") == table1["model1.cmq_per_rad"]
    assert reading_value("table1_weight.model1", "model1_41") == table1["model1.weight_lb"]
    assert reading_value("base_diameter", "callouts_model2") == models[
        "full_scale_base_diameter_in"]
    assert reading_value("base_diameter", "callout_model1_length") == models[
        "alternative_full_scale_base_diameter_in"]
    # the antenna of every figure is the register's primary one (one reading everywhere)
    primary = primary_point()
    assert bodies.ANTENNA.lip_radius_over_base_radius == reading_value(
        "lip_radius", primary["lip_radius"])
    assert bodies.ANTENNA == afterbody.antenna(primary["boundary_reading"],
                                               reading_value("lip_radius",
                                                             primary["lip_radius"]))


def test_boundary_readings_give_the_onsets_of_their_geometry():
    """axis: the free stream reaches the lip at 19.8 deg; cone: at 19.8 - 9 deg; each skirt
    has (R - r) / l = tan of that angle (closed form)."""
    beta = physical_boundary_angle_deg()
    half = bodies.body("model1").half_angle_deg
    cone = afterbody.configuration("model1", "cone", 0.8)
    axis = afterbody.configuration("model1", "axis", 0.8)
    assert cone.physical_boundary_angle_deg("axis") == pytest.approx(beta - half, abs=1e-9)
    assert cone.physical_boundary_angle_deg("axis") == pytest.approx(
        reading_value("boundary_reading", "cone"), abs=1e-9)
    assert axis.physical_boundary_angle_deg("axis") == pytest.approx(
        reading_value("boundary_reading", "axis"), abs=1e-9)
    assert cone.antenna.length_over_base_diameter == pytest.approx(
        0.1 / math.tan(math.radians(beta - half)), rel=1e-12)
    assert axis.antenna.length_over_base_diameter == pytest.approx(
        0.1 / math.tan(math.radians(beta)), rel=1e-12)
    assert skirt_length_for_boundary_angle(beta, 0.0, 0.6) == pytest.approx(
        afterbody.antenna("axis", 0.6).length_over_base_diameter)


def test_swapped_rates_tilt_the_initial_cone():
    """tan(theta) = I_t |r| / (I_x |p|) with the swapped tokens: 8.23 and 28.9 deg."""
    point = primary_point()
    point.update({"table1_rates.model1": "swapped", "table1_rates.model2": "swapped"})
    m1 = trajectories.run_inputs(point, "model1")
    m2 = trajectories.run_inputs(point, "model2")
    assert m1.cone_half_angle_deg == pytest.approx(
        math.degrees(math.atan(0.863 * 3.148 / (0.215 * 87.4))), abs=1e-9)
    assert m2.cone_half_angle_deg == pytest.approx(28.9, abs=0.05)
    assert m2.cmq_per_rad == reentry.table1_inputs("model2").yawing_velocity_rad_s


def test_every_parameter_has_one_primary_and_unit_mapping_covers_the_readings():
    names = [p.name for p in parameters()]
    assert len(names) == len(set(names)) == 16
    for p in parameters():
        if p.kind == "choice":
            assert {p.from_unit((i + 0.5) / len(p.readings))
                    for i in range(len(p.readings))} == set(p.readings)
            assert p.primary in p.readings
        else:
            assert p.from_unit(0.0) == p.low and p.from_unit(1.0) == p.high
    assert point_label(point_from_unit([0.0] * len(names))) != "primary"
    assert point_label(primary_point()) == "primary"


def test_bad_points_name_the_value_and_the_allowed_readings():
    point = primary_point()
    point["cn_reading"] = "half"
    with pytest.raises(ValueError, match="'half' is not one of"):
        validate_point(point)
    point = primary_point()
    point["xcp_mach_shift.model1"] = 0.5
    with pytest.raises(ValueError, match=r"outside its range \[-0.05, 0.05\]"):
        validate_point(point)
    with pytest.raises(DataFileError, match="0 rows"):
        reading_value("lip_radius", "r0p5")


def test_chapter_tables_follow_the_register():
    from trailblazer.note.study import tables
    from trailblazer.note.study.register import register_rows

    reg = tables.register_table()
    assert len(reg) == len(register_rows())
    assert set(reg.loc[reg["primary"] == "yes", "parameter"]) >= {p.name for p in parameters()}
    ant = tables.antenna_table()
    assert len(ant) == 2 * 4
    beta = math.radians(physical_boundary_angle_deg())
    for _, row in ant.iterrows():
        shift = 0.0 if row["reading of the boundary angle"] == "axis" else math.radians(
            bodies.body("model1").half_angle_deg)
        assert row["skirt length / D"] == pytest.approx(
            (1 - row["lip radius / R"]) / (2 * math.tan(beta - shift)), rel=1e-12)
