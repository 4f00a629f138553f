"""Command-line flags and the claims register under the reliability review's inputs.

Areas C (CLI flags, C01-C11 and C13; C12 is in test_build_faults), K (the claims command's
paths: K10-K12) and R (corruptions of data/claims.csv, R01-R06): the exit code and the
words the message must hold.
"""

from __future__ import annotations

import re
import shutil

import pytest

from trailblazer import cli
from trailblazer.note.claims import load_claims
from trailblazer.note.data import DATA_DIR, DataFileError

REGISTER = (DATA_DIR / "claims.csv").read_text(encoding="utf-8")


def run_cli(argv, capsys):
    """``python -m trailblazer ARGV`` in process: (exit code, stdout, stderr)."""
    try:
        code = cli.main(argv)
    except SystemExit as exc:  # argparse
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture
def paths(tmp_path):
    scenario = tmp_path / "a.toml"
    scenario.write_text("")
    regular = tmp_path / "afile"
    regular.write_text("not a directory\n")
    return {"scenario": str(scenario), "regular": str(regular), "tmp": tmp_path}


# id -> (argv with {scenario}/{regular}/{tmp} placeholders, exit code, words in stderr)
C_CASES = {
    "C01": (["simulate"], 2, ["the following arguments are required: scenario, -o/--output"]),
    "C02": (["simulate", "{scenario}"], 2, ["the following arguments are required: "
                                            "-o/--output"]),
    "C03": (["simulate", "{scenario}", "-o"], 2, ["argument -o/--output: expected one "
                                                  "argument"]),
    "C04": (["simulate", "{scenario}", "-o", "x.csv", "--fast"], 2,
            ["unrecognized arguments: --fast"]),
    "C05": (["simulate", "{scenario}", "b.toml", "-o", "x.csv"], 2,
            ["unrecognized arguments: b.toml"]),
    "C06": (["bogus"], 2, ["invalid choice: 'bogus'"]),
    "C07": ([], 2, ["the following arguments are required: command"]),
    "C08": (["build", "--jobs", "abc"], 2, ["argument --jobs: invalid int value: 'abc'"]),
    "C09": (["build", "--only"], 2, ["argument --only: expected at least one argument"]),
    "C10": (["build", "--only", "zzz", "--no-book", "--build-dir", "{tmp}/b"], 1,
            ["build failed: no notebooks to run in", "matching ['zzz']"]),
    "C11a": (["build", "--jobs", "0"], 2, ["argument --jobs: must be >= 1, got 0"]),
    "C11b": (["build", "--jobs", "-3"], 2, ["argument --jobs: must be >= 1, got -3"]),
    "C13": (["build", "--build-dir", "{regular}"], 1,
            ["build failed: build directory", "afile exists and is not a directory"]),
    "C13b": (["build", "--build-dir", "{tmp}/b", "--notebook-dir", "{tmp}/none"], 1,
             ["build failed: notebook directory", "none does not exist"]),
    "K10": (["claims", "--build-dir", "{regular}"], 2,
            ["claims: build directory", "afile is not a directory"]),
    "K11": (["claims", "--build-dir", "{tmp}", "--register", "/nonexistent.csv"], 2,
            ["claims register invalid: nonexistent.csv: file not found in /"]),
    "K12": (["claims", "--build-dir", "{tmp}", "--register", str(DATA_DIR / "models.csv")], 2,
            ["claims register invalid: models.csv: line 3 (header): missing column 'id'"]),
}


@pytest.mark.parametrize("case", sorted(C_CASES))
def test_bad_command_line_paths_exit_with_the_reason(case, paths, capsys):
    argv, code, words = C_CASES[case]
    argv = [a.format(**paths) for a in argv]
    got, out, err = run_cli(argv, capsys)
    assert got == code, f"{case}: exit {got}, stderr {err[-1000:]!r}"
    assert "Traceback" not in err
    for word in words:
        assert word in err, f"{case}: {word!r} not in {err!r}"


def _register_line(claim_id: str) -> int:
    return next(i for i, line in enumerate(REGISTER.split("\n"), start=1)
                if line.startswith(claim_id + ","))


L1, L3, L22 = _register_line("C01"), _register_line("C03"), _register_line("C22")

# id -> (edit of the register text, words of the DataFileError) or None when it must load
R_CASES = {
    "R01": (lambda t: re.sub(r"^C03,", "C01,", t, count=1, flags=re.M),
            ["claims.csv", f"line {L3}", "column 'id'", f"duplicate of line {L1}", "'C01'"]),
    "R02": (lambda t: t.replace("rel:0.03,", "rel:abc,", 1),
            ["claims.csv", f"line {L1}", "column 'tolerance'", "amount 'abc' is not a number",
             "claim 'C01'"]),
    "R04": (lambda t: t.replace(",1.68e6,", ",1.68e6x,", 1),
            ["claims.csv", f"line {L1}", "column 'note_value'", "'1.68e6x' is not a number"]),
    "R05": (lambda t: "\ufeff" + t, None),
    # (C03 became reading-dependent with the verdict taxonomy; C22 is still reproduced)
    "R06": (lambda t: re.sub(r"(^C22,.*?),reproduced,", r"\1,reproducd,", t, count=1,
                             flags=re.M),
            ["claims.csv", f"line {L22}", "column 'expected_verdict'",
             "'reproducd' is not one of", "claim 'C22'"]),
}


@pytest.mark.parametrize("case", sorted(R_CASES))
def test_corrupt_claims_register_names_file_line_and_column(case, tmp_path):
    edit, words = R_CASES[case]
    path = tmp_path / "claims.csv"
    text = edit(REGISTER)
    assert text != REGISTER
    path.write_text(text, encoding="utf-8")
    if words is None:
        assert load_claims(path) == load_claims()
        return
    with pytest.raises(DataFileError) as info:
        load_claims(path)
    for word in words:
        assert word in str(info.value), f"{case}: {word!r} not in {str(info.value)!r}"


def test_misspelt_result_file_is_named(fast_build, tmp_path, capsys):
    build = tmp_path / "build"
    register = tmp_path / "claims.csv"
    register.write_text(REGISTER.replace("05_test_conditions:air.reynolds_per_ft",
                                         "05_test_condition:air.reynolds_per_ft", 1))
    # results copied after the register (new mtimes), so the build is not refused as stale
    shutil.copytree(fast_build / "results", build / "results", copy_function=shutil.copy)
    code, out, err = run_cli(["claims", "--build-dir", str(build), "--register", str(register)],
                             capsys)
    # The misspelt key no longer matches the row's readings, so the register itself is now
    # refused (rc 2) before any scoring, naming the row.
    assert code == 2
    assert "C01" in err
