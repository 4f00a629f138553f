"""Tests of trailblazer.note.digitised: the documented format, validation and the table layout.

The points written here are synthetic test fixtures (values chosen by the test), not
measurements; the project ships no digitised points.
"""

import math

import pytest

from trailblazer.note.data import DataFileError
from trailblazer.note.digitised import (
    DIGITISED_COLUMNS,
    DIGITISED_DIR,
    as_coefficient_table,
    load_all_digitised,
    load_digitised,
)

HEADER = ",".join(DIGITISED_COLUMNS)
PROV = "test scan p. 1,synthetic fixture,pytest"


def write(tmp_path, rows, name="points.csv"):
    path = tmp_path / name
    path.write_text("# synthetic fixture\n" + HEADER + "\n" + "\n".join(rows) + "\n")
    return path


def test_loads_figures_5_to_8(tmp_path):
    path = write(tmp_path, [
        f"5,a,body,air,10,,0.25,{PROV},0.01",
        f"6,b,nozzle,helium,20,,0.30,{PROV},",
        f"8,a,nozzle_antenna,air,,0.4,-0.05,{PROV},",
    ])
    df = load_digitised(path)
    assert list(df["model"]) == ["model1", "model2", "model1"]
    assert list(df["quantity"]) == ["CN", "CA", "Cm"]
    assert df["value"].tolist() == [0.25, 0.30, -0.05]
    assert math.isnan(df["alpha_deg"][2]) and df["abscissa"][2] == 0.4
    table = as_coefficient_table(df)
    assert table["CN"][0] == 0.25 and math.isnan(table["CA"][0])
    assert table["CA"][1] == 0.30
    assert table["CN"][2] == 0.4 and table["Cm"][2] == -0.05
    assert table["source"][0].startswith("digitised")


def test_load_all_concatenates_and_empty_dir(tmp_path):
    assert load_all_digitised(tmp_path).empty
    write(tmp_path, [f"7,a,body,air,30,,-0.1,{PROV},"], "a.csv")
    write(tmp_path, [f"7,b,body,air,30,,-0.2,{PROV},"], "b.csv")
    assert len(load_all_digitised(tmp_path)) == 2


def test_project_ships_no_points():
    assert not list(DIGITISED_DIR.glob("*.csv"))


@pytest.mark.parametrize("row,column", [
    (f"9,a,body,air,10,,0.2,{PROV},", "figure"),
    (f"5,c,body,air,10,,0.2,{PROV},", "panel"),
    (f"5,a,flare,air,10,,0.2,{PROV},", "series"),
    (f"5,a,body,water,10,,0.2,{PROV},", "medium"),
    (f"5,a,body,air,190,,0.2,{PROV},", "alpha_deg"),
    (f"5,a,body,air,,,0.2,{PROV},", "alpha_deg"),
    (f"8,a,body,air,,,0.2,{PROV},", "abscissa"),
    (f"5,a,body,air,10,,abc,{PROV},", "value"),
    ("5,a,body,air,10,,0.2,,synthetic,pytest,", "scan"),
    ("5,a,body,air,10,,0.2,scan,,pytest,", "method"),
])
def test_bad_rows_name_file_row_and_column(tmp_path, row, column):
    path = write(tmp_path, [f"5,a,body,air,10,,0.2,{PROV},", row])
    with pytest.raises(DataFileError, match=rf"points.csv: line 4, column '{column}'"):
        load_digitised(path)


def test_missing_column_named(tmp_path):
    path = tmp_path / "x.csv"
    path.write_text("figure,panel\n5,a\n")
    with pytest.raises(ValueError, match="missing column 'series'"):
        load_digitised(path)
