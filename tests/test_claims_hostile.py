"""``claims`` on tampered builds: records K06, K07, K09 and K10 of the second reliability
review. A JSON bomb or a duplicate key in a results file is named, not scored; a scorecard
that cannot be written is one line with the path and the errno's name, never a traceback.
"""

from __future__ import annotations

import errno
import json
import math
import os

import pytest
from test_claims import fake_values, write_build

from trailblazer.cli import claims_command
from trailblazer.note import claims


@pytest.fixture
def build(tmp_path):
    return write_build(tmp_path / "build", fake_values(claims.load_claims()))


def test_a_json_bomb_results_file_is_named_not_a_traceback(build, capsys):   # K06
    (build / "results" / "zz_bomb.json").write_text("[" * 100_000 + "]" * 100_000)
    assert claims_command(build_dir=build) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert "unreadable results file: zz_bomb.json: nested too deeply to read" in err


def test_a_duplicate_key_in_a_results_file_is_named_not_scored(build, capsys):   # K07
    path = next(p for p in sorted((build / "results").glob("*.json")))
    content = json.loads(path.read_text())
    key = sorted(content)[0]
    text = json.dumps(content, sort_keys=True)
    # the same key once more at the end of the top-level object, with another value
    path.write_text(text[:-1] + f', "{key}": 1.0}}')
    assert claims_command(build_dir=build) == 1
    err = capsys.readouterr().err
    assert f"unreadable results file: {path.name}: key '{key}' appears twice" in err


def test_duplicate_keys_are_refused_at_any_depth(tmp_path):
    folder = tmp_path / "results"
    folder.mkdir()
    (folder / "a.json").write_text('{"air": {"mach": 6.8, "mach": 1.0}}')
    results, unreadable = claims.load_results(folder)
    assert results == {}
    assert unreadable == ["a.json: key 'mach' appears twice in one object (values 6.8 and "
                          "1.0); which one to score is ambiguous"]


def test_a_scorecard_path_that_is_a_directory_is_one_line(build, capsys):   # K09
    (build / "results" / "scorecard.json").mkdir()
    assert claims_command(build_dir=build) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    line = err.strip().splitlines()[-1]
    assert line.startswith(f"claims: cannot write the scorecard "
                           f"{build / 'results' / 'scorecard.json'}: EISDIR"), err


@pytest.mark.parametrize("code, name", [(errno.EPERM, "EPERM"), (errno.ENOSPC, "ENOSPC"),
                                        (errno.EROFS, "EROFS")])
def test_a_scorecard_that_cannot_be_written_names_the_errno(build, capsys, monkeypatch,
                                                            code, name):   # K10
    def refuse(card, where):
        raise OSError(code, os.strerror(code), str(where))

    monkeypatch.setattr(claims, "write_scorecard", refuse)
    assert claims_command(build_dir=build) == 1
    err = capsys.readouterr().err
    assert f": {name} " in err.strip().splitlines()[-1], err


# --- the review's other K records: clear messages, or handled ------------------------------

def _first_result(build):
    """(path, content) of C01's results file (05_test_conditions.json)."""
    path = build / "results" / "05_test_conditions.json"
    return path, json.loads(path.read_text())


def test_a_truncated_results_file_is_named(build, capsys):   # K01
    path, _ = _first_result(build)
    text = path.read_text()
    path.write_text(text[: len(text) // 2])
    assert claims_command(build_dir=build) == 1
    assert "unreadable results file: 05_test_conditions.json: not valid JSON" in \
        capsys.readouterr().err


@pytest.mark.parametrize("record, value, words", [
    ("K02", "1609295.01038", "C01: expected a number, got str '1609295.01038'"),
    ("K04", math.inf, "C01: result is inf (not a finite number)"),
])
def test_a_result_of_the_wrong_kind_is_invalid(build, capsys, record, value, words):
    path, content = _first_result(build)
    content["air"]["reynolds_per_ft"] = value
    path.write_text(json.dumps(content))   # json writes inf as Infinity
    assert claims_command(build_dir=build) == 1
    assert f"invalid result: {words}" in capsys.readouterr().err


def test_a_results_file_that_is_not_an_object_is_named(build, capsys):   # K05
    path, _ = _first_result(build)
    path.write_text("[1, 2, 3]")
    assert claims_command(build_dir=build) == 1
    assert "unreadable results file: 05_test_conditions.json: top level is not an object" in \
        capsys.readouterr().err


def test_a_results_folder_linked_to_another_place_is_not_scored(tmp_path, capsys):   # K11
    build = tmp_path / "build"
    build.mkdir()
    other = tmp_path / "elsewhere"
    other.mkdir()
    (other / "passwd").write_text("root:x:0:0\n")
    (build / "results").symlink_to(other)
    assert claims_command(build_dir=build) == 1
    assert "holds no results" in capsys.readouterr().err


def test_an_extra_unreadable_file_is_named(build, capsys):   # K13
    (build / "results" / "zz_extra.json").write_text('{"x": ')
    assert claims_command(build_dir=build) == 1
    assert "unreadable results file: zz_extra.json: not valid JSON" in capsys.readouterr().err


def test_an_extra_claim_in_a_register_copy_is_scored(build, tmp_path, capsys):   # K08
    register = (claims.REGISTER).read_text(encoding="utf-8").splitlines()
    c01 = next(line for line in register if line.startswith("C01,"))
    copy = tmp_path / "claims.csv"
    copy.write_text("\n".join(register + ["C999" + c01[3:]]) + "\n", encoding="utf-8")
    os.utime(copy, (0, 0))
    assert claims_command(build_dir=build, register=copy) == 0
    card = json.loads((build / "results" / "scorecard.json").read_text())
    assert "C999" in [row["id"] for row in card["claims"]]
