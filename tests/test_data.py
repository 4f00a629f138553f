"""Value files: validation errors name file, line and column; Table I decode checks.

The ``D`` cases are the data-file corruptions of the reliability review (D01-D22, each
applied to a copy of the shipped ``data/models.csv``): the expected outcome is either a
:class:`DataFileError` whose message holds the named words, or the value the corrupted file
actually states.
"""

from __future__ import annotations

import math
import re

import pytest

from trailblazer import units
from trailblazer.note import bodies, data, schema, table1

HEADER = "key,value,unit,source,ocr_tokens,method,confidence,note\n"
GOOD = 'a.b,1.5,ft,"p. 4","1.5",printed,read,\n'
MODELS = (data.DATA_DIR / "models.csv").read_bytes()


def write(tmp_path, text, name="bad.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_good_file_loads(tmp_path):
    assert data.load_values(write(tmp_path, HEADER + GOOD, "good.csv")) == {"a.b": 1.5}


def test_missing_column_names_file_line_column(tmp_path):
    path = write(tmp_path, HEADER.replace(",ocr_tokens", "") + 'a.b,1.5,ft,"p. 4",x,read,\n')
    with pytest.raises(data.DataFileError, match=r"bad\.csv: line 1 \(header\).*'ocr_tokens'"):
        data.load_values(path)


def test_non_numeric_cell_names_file_line_column(tmp_path):
    path = write(tmp_path, HEADER + GOOD + 'c.d,l.5,ft,"p. 4","l.5",printed,read,\n')
    with pytest.raises(data.DataFileError, match=r"bad\.csv: line 3, column 'value'.*'l\.5'"):
        data.load_values(path)


def test_line_numbers_count_comment_lines_and_multiline_cells(tmp_path):
    text = ("# comment 1\n# comment 2\n" + HEADER + GOOD
            + 'c.d,2.5,ft,"p. 4","two\nlines",printed,read,\n'
            + "# a comment between rows\n"
            + 'e.f,x,ft,"p. 4","x",printed,read,\n')
    with pytest.raises(data.DataFileError, match=r"bad\.csv: line 8, column 'value'"):
        data.load_values(write(tmp_path, text))
    rows = data.load_value_rows(write(tmp_path, text.replace("e.f,x", "e.f,3"), "ok.csv"))
    assert [r["_line"] for r in rows] == [4, 5, 8]
    assert [r["_row"] for r in rows] == [2, 3, 4]


def test_missing_cell_and_bad_confidence(tmp_path):
    with pytest.raises(data.DataFileError, match=r"line 2, column 'value'"):
        data.load_values(write(tmp_path, HEADER + "a.b\n"))
    with pytest.raises(data.DataFileError, match=r"line 2, column 'confidence'"):
        data.load_values(write(tmp_path, HEADER + GOOD.replace("read", "guessed")))
    with pytest.raises(data.DataFileError, match=r"line 2, column 'ocr_tokens'"):
        data.load_values(write(tmp_path, HEADER + 'a.b,1.5,ft,"p. 4",,m,decoded,\n'))


def test_every_value_file_loads_with_provenance():
    names = {p.stem for p in data.value_files()}
    assert {"models", "afterbodies", "table1", "figure_callouts"} <= names
    for path in data.value_files():
        rows = data.load_value_rows(path)
        assert rows and all(r["source"].strip() for r in rows)


def test_every_shipped_key_has_an_expected_unit_equal_to_its_unit_column():
    """The schema covers every key, and the shipped files are read without conversion."""
    for path in data.value_files():
        for row in data.load_value_rows(path):
            expected = schema.expectation(path.stem, row["key"])
            assert expected is not None, f"{path.name}: {row['key']} has no expected unit"
            assert "unit_as_written" not in row, f"{path.name}: {row['key']} was converted"
            assert row["unit"] == expected.unit, (path.name, row["key"])
            assert row["unit"] in units.UNITS


def test_assumption_rows_list_every_non_read_value():
    rows = data.assumption_rows()
    keys = {(r["file"], r["key"]) for r in rows}
    assert ("models.csv", "full_scale_base_diameter_in") in keys
    assert ("afterbodies.csv", "antenna.root_radius_over_base_radius") in keys
    assert ("reconstruction.csv", "lip_radius.r0p8") in keys
    assert all(r["confidence"] != "read" for r in rows)
    assert ("models.csv", "model1.bluntness") not in keys
    first = next(r for r in rows if r["key"] == "full_scale_base_diameter_in")
    assert (first["row"], first["line"]) == (8, 10)  # 2 comment lines before the header
    with pytest.raises(ValueError, match="guess"):
        data.assumption_rows(("guess",))


def test_table1_velocity_decode():
    t = data.load_values("table1")
    for m in ("model1", "model2"):
        alpha = math.degrees(math.atan2(t[f"{m}.pitch_plane_velocity_ft_s"],
                                        t[f"{m}.longitudinal_velocity_ft_s"]))
        assert alpha == pytest.approx(15.0, abs=0.01)  # tan 15 deg = 0.26795, token 5435.0
        speed = math.hypot(t[f"{m}.pitch_plane_velocity_ft_s"],
                           t[f"{m}.longitudinal_velocity_ft_s"])
        assert speed == pytest.approx(21000.0, abs=1.0)


def test_gravity_altitude_against_ambiance():
    ambiance = pytest.importorskip("ambiance")
    h_ft = table1.gravity_altitude_ft(31.869)
    assert h_ft == pytest.approx(100_000, rel=0.01)  # READING-NOTES: about 100 000 ft
    g_si = float(ambiance.Atmosphere(h_ft * 0.3048).grav_accel[0])
    assert g_si / 0.3048 == pytest.approx(31.869, rel=1e-6)
    assert table1.inverse_square_gravity_ft_s2(h_ft) == pytest.approx(31.869, rel=1e-12)
    with pytest.raises(ValueError, match="gravity_ft_s2"):
        table1.gravity_altitude_ft(40.0)


def test_unit_conversion_against_the_exact_definitions():
    assert units.convert(1.625, "ft", "in") == pytest.approx(19.5, rel=1e-15)
    assert units.convert(550.0, "F", "K") == pytest.approx((550.0 - 32.0) / 1.8 + 273.15)
    assert units.convert(1.0, "atm", "Pa") == 101325.0
    assert units.convert(180.0, "deg", "rad") == pytest.approx(math.pi, rel=1e-15)
    with pytest.raises(ValueError, match=r"cannot convert 'ft' \(length\) to 'deg' \(angle\)"):
        units.convert(1.0, "ft", "deg")
    with pytest.raises(ValueError, match=r"unit 'furlong' is not one of the known units"):
        units.convert(1.0, "furlong", "ft")


# --- the review's D cases -------------------------------------------------------------------

def _edit_models(text: str, case: str) -> bytes:
    """Apply review case ``case`` to the text of data/models.csv."""
    def sub(pattern, repl):
        new, count = re.subn(pattern, repl, text, count=1, flags=re.M)
        assert count == 1, (case, pattern)
        return new

    edits = {
        "D01": lambda: text.replace(",unit,", ",", 1),
        "D02": lambda: sub(r"^model1\.bluntness,0\.660,", "model1.bluntness,0.66O,"),
        "D03": lambda: sub(r"^(model2\.bluntness),0\.324,", r"model1.bluntness,0.324,"),
        "D04": lambda: sub(r"^model1\.half_angle_deg,9\.0,deg,", "model1.half_angle_deg,9.0,rad,"),
        "D05": lambda: sub(r"^full_scale_base_diameter_in,19\.5,in,",
                           "full_scale_base_diameter_in,1.625,ft,"),
        "D06": lambda: sub(r"^model2\.bluntness,.*\n", ""),
        "D07": lambda: "\ufeff" + text,
        "D08": lambda: text.replace("\n", "\r\n"),
        "D09": lambda: sub(r"^model1\.bluntness,0\.660,", " model1.bluntness , 0.660 ,"),
        "D10": lambda: sub(r"^model1\.bluntness,0\.660,", "model1.bluntness,nan,"),
        "D11": lambda: text.replace("key,value,unit,", "key, value, unit, ", 1),
        "D12": lambda: sub(r"^model1\.bluntness,0\.660,", "model1.bluntness,1.5,"),
        "D13": lambda: sub(r"^model1\.bluntness,.*$", "model1.bluntness,0.660"),
        "D14": lambda: sub(r"^(model1\.bluntness,.*)$", r"\1,extra"),
        "D15": lambda: sub(r"^model1\.bluntness,0\.660,", 'model1.bluntness,"0,660",'),
        "D16": lambda: "",
        "D17": lambda: sub(r"^model1\.bluntness,0\.660,", "model1.bluntness,0.660 in,"),
        "D18": lambda: sub(r"^model1\.bluntness,", "Model1.Bluntness,"),
        "D20": lambda: sub(r"^model1\.half_angle_deg,9\.0,", "model1.half_angle_deg,-9,"),
        "D21": lambda: sub(r"^(model1\.bluntness,.*),read,", r"\1,Read,"),
        "D22": lambda: sub(r"^model1\.bluntness,0\.660,", "model1.bluntness,6.6e-1,"),
    }
    if case == "D19":  # one Latin-1 byte (e acute) in the note of model1.bluntness
        return MODELS.replace(b"nose radius / base radius; Trailblazer IIa",
                              b"nose radius / base radius; Trailblazer IIa \xe9", 1)
    return edits[case]().encode("utf-8")


def _models_line(key: str) -> int:
    lines = MODELS.decode().split("\n")
    return next(i for i, line in enumerate(lines, start=1) if line.startswith(key + ","))


B1 = _models_line("model1.bluntness")
H1 = _models_line("model1.half_angle_deg")
B2 = _models_line("model2.bluntness")

# case -> (error words) or None for a file that must load; the probe then checks the value.
D_CASES = {
    "D01": ["models.csv", "line 3 (header)", "missing column 'unit'"],
    "D02": ["models.csv", f"line {B1}", "column 'value'", "'0.66O' is not a number",
            "key 'model1.bluntness'"],
    "D03": ["models.csv", f"line {B2}", "column 'key'", f"duplicate of line {B1}",
            "'model1.bluntness'"],
    "D04": ["models.csv", f"line {H1}", "column 'value'", "515.662 deg",
            "written as 9 rad", "allowed range (0, 90) deg", "key 'model1.half_angle_deg'"],
    "D05": None,
    "D06": ["models.csv", "no row with key 'model2.bluntness'"],
    "D07": None,
    "D08": None,
    "D09": None,
    "D10": ["models.csv", f"line {B1}", "column 'value'", "nan is not finite"],
    "D11": None,
    "D12": ["models.csv", f"line {B1}", "column 'value'", "1.5", "allowed range (0, 1)",
            "key 'model1.bluntness'"],
    "D13": ["models.csv", f"line {B1}", "column 'unit'", "empty", "key 'model1.bluntness'"],
    "D14": ["models.csv", f"line {B1}", "more cells (9) than header columns (8)"],
    "D15": ["models.csv", f"line {B1}", "column 'value'", "'0,660' is not a number"],
    "D16": ["models.csv", "no header line", "expected columns"],
    "D17": ["models.csv", f"line {B1}", "column 'value'", "'0.660 in' is not a number"],
    "D18": ["models.csv", "no row with key 'model1.bluntness'",
            "close keys: 'Model1.Bluntness'"],
    "D19": ["models.csv", f"line {B1}", "not valid UTF-8", "0xe9"],
    "D20": ["models.csv", f"line {H1}", "column 'value'", "-9 deg", "allowed range (0, 90) deg",
            "key 'model1.half_angle_deg'"],
    "D21": ["models.csv", f"line {B1}", "column 'confidence'", "'Read' is not one of"],
    "D22": None,
}


@pytest.fixture
def corrupt_models(tmp_path, monkeypatch):
    """Point the loaders at a copy of data/ whose models.csv has a review case applied."""

    def apply(case):
        for path in data.DATA_DIR.glob("*.csv"):
            (tmp_path / path.name).write_bytes(path.read_bytes())
        if case is not None:
            (tmp_path / "models.csv").write_bytes(_edit_models(MODELS.decode("utf-8"), case))
        monkeypatch.setattr(data, "DATA_DIR", tmp_path)
        for cached in (bodies._models, bodies._table1, bodies._instances):
            cached.cache_clear()
        return tmp_path / "models.csv"

    yield apply
    for cached in (bodies._models, bodies._table1, bodies._instances):
        cached.cache_clear()


def _probe():
    """What the package reads from models.csv (the review probed ``import geometry``)."""
    return {
        "diameter_ft": bodies.FULL_SCALE_BASE_DIAMETER_FT,
        "bluntness": (bodies.MODEL1.bluntness, bodies.MODEL2.bluntness),
        "half_angle_deg": bodies.MODEL1.half_angle_deg,
        "length_ft": bodies.body("model2").length,
    }


@pytest.mark.parametrize("case", sorted(D_CASES))
def test_review_data_file_corruption(corrupt_models, case):
    words = D_CASES[case]
    corrupt_models(None)
    clean = _probe()
    corrupt_models(case)
    if words is None and case == "D05":  # 1.625 ft is read as 19.5 in (review: 0.135 ft)
        assert bodies.FULL_SCALE_BASE_DIAMETER_FT == pytest.approx(1.625, rel=1e-15)
        assert data.load_values("models")["full_scale_base_diameter_in"] == pytest.approx(
            19.5, rel=1e-15)
        return
    if words is None:  # the same numbers, spelt or encoded otherwise
        assert _probe() == clean
        return
    with pytest.raises(data.DataFileError) as info:
        _probe()
    message = str(info.value)
    for word in words:
        assert word in message, f"{case}: {word!r} not in {message!r}"


def test_missing_key_is_also_a_key_error_and_names_the_file(corrupt_models):
    corrupt_models("D06")
    values = data.load_values("models")
    assert "model2.bluntness" not in values and values.get("model2.bluntness") is None
    with pytest.raises(KeyError, match=r"models\.csv: no row with key 'model2\.bluntness'"):
        values["model2.bluntness"]  # noqa: B018
    assert values.where("model1.bluntness") == (
        f"models.csv: line {B1}, column 'value' (key 'model1.bluntness')")


@pytest.mark.parametrize(("unit", "words"), [
    ("furlong", ["line 2", "column 'unit'", "'furlong' is not a known unit", "key 'a_ft'"]),
    ("deg", ["line 2", "column 'unit'", "key 'a_ft' is read in 'ft'",
             "'deg' is not a unit of the same quantity"]),
])
def test_unit_column_unknown_or_of_another_quantity(tmp_path, unit, words):
    path = write(tmp_path, HEADER + f'a_ft,1.5,{unit},"p. 4","1.5",printed,read,\n')
    with pytest.raises(data.DataFileError) as info:
        data.load_values(path)
    for word in words:
        assert word in str(info.value)
    converted = write(tmp_path, HEADER + 'a_ft,18,in,"p. 4","18",printed,read,\n', "ok.csv")
    assert data.load_values(converted)["a_ft"] == pytest.approx(1.5, rel=1e-15)


def test_malformed_quoting_names_the_line(tmp_path):
    path = write(tmp_path, HEADER + GOOD + 'c.d,"2.5"x,ft,"p. 4","2.5",printed,read,\n')
    with pytest.raises(data.DataFileError, match=r"bad\.csv: line 3: malformed CSV"):
        data.load_values(path)
    path = write(tmp_path, HEADER + GOOD + 'c.d,2.5,ft,"p. 4,"2.5",printed,read,\n')
    with pytest.raises(data.DataFileError, match=r"bad\.csv: line 3: malformed CSV"):
        data.load_values(path)


def test_directory_and_missing_file_are_named(tmp_path):
    (tmp_path / "dir.csv").mkdir()
    with pytest.raises(data.DataFileError, match=r"dir\.csv: is a directory"):
        data.load_values(tmp_path / "dir.csv")
    with pytest.raises(data.DataFileError, match=r"none\.csv: file not found"):
        data.load_values(tmp_path / "none.csv")
