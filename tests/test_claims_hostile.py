"""``claims`` on tampered builds: records K06, K07, K09 and K10 of the second reliability
review. A JSON bomb or a duplicate key in a results file is named, not scored; a scorecard
that cannot be written is one line with the path and the errno's name, never a traceback.
"""

from __future__ import annotations

import errno
import json
import os

import pytest
from test_claims import fake_values, write_build

from trailblazer import cli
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

    monkeypatch.setattr(cli, "write_scorecard", refuse)
    assert claims_command(build_dir=build) == 1
    err = capsys.readouterr().err
    assert f": {name} " in err.strip().splitlines()[-1], err
