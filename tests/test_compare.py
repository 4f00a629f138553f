"""`python -m trailblazer compare`: numbers beyond a tolerance, changed verdicts."""

import json

import pytest

from trailblazer.cli import main
from trailblazer.publish.compare import compare_builds


def _build(root, results, figure_rows, verdicts):
    (root / "results").mkdir(parents=True)
    (root / "figures").mkdir()
    for name, values in results.items():
        (root / "results" / f"{name}.json").write_text(json.dumps(values))
    card = {"claims": [{"id": claim, "verdict": verdict} for claim, verdict in verdicts.items()],
            "headline": "ignored"}
    (root / "results" / "scorecard.json").write_text(json.dumps(card))
    text = "\n".join(",".join(str(v) for v in row) for row in figure_rows) + "\n"
    (root / "figures" / "fig.csv").write_text(text)
    return root


BASE_RESULTS = {"07": {"cn_slope_per_rad": 2.5, "ok": True, "label": "a",
                       "nested": {"values": [1.0, 2.0, 3.0]}}}
BASE_ROWS = [("alpha_deg", "cn"), (0.0, 0.0), (10.0, 0.25)]
BASE_VERDICTS = {"C1": "reproduced", "C2": "not_reproduced"}


def test_identical_builds_compare_equal_and_exit_zero(tmp_path, capsys):
    a = _build(tmp_path / "a", BASE_RESULTS, BASE_ROWS, BASE_VERDICTS)
    b = _build(tmp_path / "b", BASE_RESULTS, BASE_ROWS, BASE_VERDICTS)
    result = compare_builds(a, b)
    assert result.same
    # 4 JSON numbers (2.5 and the list; the bool and the string are not numbers) and the
    # 6 CSV cells, of which 4 are numbers
    assert result.compared == 8
    assert main(["compare", str(a), str(b)]) == 0
    assert "0 beyond rtol" in capsys.readouterr().out


def test_number_within_rtol_is_equal_and_beyond_is_named(tmp_path, capsys):
    a = _build(tmp_path / "a", BASE_RESULTS, BASE_ROWS, BASE_VERDICTS)
    moved = json.loads(json.dumps(BASE_RESULTS))
    moved["07"]["cn_slope_per_rad"] = 2.5 * (1 + 5e-10)       # within 1e-9
    moved["07"]["nested"]["values"][2] = 3.0 * (1 + 2e-9)     # beyond 1e-9
    b = _build(tmp_path / "b", moved, BASE_ROWS, BASE_VERDICTS)
    result = compare_builds(a, b, rtol=1e-9)
    assert [d.where for d in result.numbers] == ["results/07.json.nested.values[2]"]
    assert result.numbers[0].relative == pytest.approx(2e-9, rel=1e-6)
    assert compare_builds(a, b, rtol=1e-8).same
    assert main(["compare", str(a), str(b), "--rtol", "1e-9"]) == 1
    assert "nested.values[2]" in capsys.readouterr().out


def test_figure_csv_cell_and_row_count_differences_are_found(tmp_path):
    a = _build(tmp_path / "a", BASE_RESULTS, BASE_ROWS, BASE_VERDICTS)
    b = _build(tmp_path / "b", BASE_RESULTS, [BASE_ROWS[0], (0.0, 0.0), (10.0, 0.2501)],
               BASE_VERDICTS)
    result = compare_builds(a, b)
    assert [d.where for d in result.numbers] == ["figures/fig.csv row 2 [cn]"]
    assert result.numbers[0].relative == pytest.approx(1e-4 / 0.2501, rel=1e-9)
    c = _build(tmp_path / "c", BASE_RESULTS, BASE_ROWS[:2], BASE_VERDICTS)
    assert [d.where for d in compare_builds(a, c).numbers] == ["figures/fig.csv (rows)"]


def test_changed_verdict_text_and_missing_file_are_reported(tmp_path, capsys):
    a = _build(tmp_path / "a", BASE_RESULTS, BASE_ROWS, BASE_VERDICTS)
    results = dict(BASE_RESULTS, extra={"x": 1.0})
    results["07"] = dict(BASE_RESULTS["07"], label="b")
    b = _build(tmp_path / "b", results, BASE_ROWS, {"C1": "reproduced", "C2": "reproduced"})
    result = compare_builds(a, b)
    assert [(d.where, d.before, d.after) for d in result.verdicts] == [
        ("C2", "not_reproduced", "reproduced")]
    assert sorted(d.where for d in result.numbers) == ["results/07.json.label",
                                                       "results/extra.json (file)"]
    assert main(["compare", str(a), str(b)]) == 1
    assert "verdict C2: not_reproduced -> reproduced" in capsys.readouterr().out


def test_bad_tolerance_or_directory_exits_two(tmp_path, capsys):
    a = _build(tmp_path / "a", BASE_RESULTS, BASE_ROWS, BASE_VERDICTS)
    assert main(["compare", str(a), str(tmp_path / "nowhere")]) == 2
    assert "no results/ folder" in capsys.readouterr().out
    assert main(["compare", str(a), str(a), "--rtol", "-1"]) == 2
    assert "rtol must be in [0.0, 1.0]" in capsys.readouterr().out
    with pytest.raises(ValueError, match="atol"):
        compare_builds(a, a, atol=float("nan"))
