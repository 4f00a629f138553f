"""The package's shape: import layers, no facts typed into code, no data read at import.

- the import-linter contracts of ``pyproject.toml`` hold (layers; general physics and the
  engine never import ``note`` or ``publish``; ``motion`` imports neither ``aero`` nor
  ``geometry``);
- no fact of the note in ``data/`` (every number of its value files and the stated numbers of
  the claims register that is not a round number, :func:`_is_signature`) is typed as a code
  literal or quoted in a string (captions included) in ``trailblazer/`` outside the data
  loaders, nor in notebook code cells: code reads each from ``data/`` with its provenance.
  The only numbers accepted are those of ``NOT_NOTE_FACTS``, each a coincidence that says
  in words what the number is (a viscosity exponent, a grey tone); an entry no longer
  typed fails the test, so that list can only shrink;
- the study's statements (``data/study_statements.csv``) quote no fact of the note either:
  their descriptions take it from the claims register;
- every third-party import of the package is declared in ``pyproject.toml``, and
  DEVELOPING.md names every module;
- importing every module of the package opens no file in ``data/``;
- the committed Trailblazer scenario files equal what their generator writes.
"""

from __future__ import annotations

import ast
import csv
import io
import json
import math
import re
import shutil
import subprocess
import sys
from decimal import Decimal
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "trailblazer"
LOADERS = {PACKAGE / "note" / "data.py", PACKAGE / "note" / "conditions.py"}


def _lint_imports() -> Path:
    return Path(sys.executable).parent / "lint-imports"


def test_import_contracts_hold():
    exe = _lint_imports()
    if not exe.exists():
        pytest.fail(f"{exe} missing: import-linter is pinned in requirements.txt")
    result = subprocess.run([str(exe)], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-2000:]
    assert "3 kept, 0 broken" in result.stdout


#: The note's facts: the value files of what the note prints, and the stated numbers of the
#: claims register (columns read as raw text here, independently of the package's loaders).
FACT_FILES = {"test_conditions.csv": ("value",), "note_statements.csv": ("value",),
              "models.csv": ("value",), "table1.csv": ("value",),
              "figure_callouts.csv": ("value",), "fig4_panels.csv": ("alpha_deg",),
              "claims.csv": ("note_value", "note_low", "note_high")}

#: Values of data/ that are not a signature of the note although a file holds them, and why.
NOT_SIGNATURES = {
    1.4: "the ratio of specific heats of air, a physical constant: the default gamma of the "
         "perfect-gas functions in flow/ and aero/",
}


def _data_rows(name: str) -> list[dict]:
    text = (ROOT / "data" / name).read_text(encoding="utf-8")
    lines = [line for line in text.splitlines() if not line.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))


def _is_signature(value: float) -> bool:
    """A number that would hardly be typed for another reason: not an integer up to 30, not a
    multiple of 5 up to 360 (angles of a plot grid), not a number of one significant digit
    (0.05, 0.2, 100 000), and not in :data:`NOT_SIGNATURES`."""
    if value in NOT_SIGNATURES:
        return False
    if value == int(value) and (abs(value) <= 30 or (value % 5 == 0 and abs(value) <= 360)):
        return False
    return len(Decimal(repr(value)).normalize().as_tuple().digits) > 1


def note_facts() -> dict[float, list[str]]:
    """Every signature number of the note's facts in data/ -> the file:key rows holding it."""
    facts: dict[float, list[str]] = {}
    for name, columns in FACT_FILES.items():
        for row in _data_rows(name):
            for column in columns:
                try:
                    value = float(row[column])
                except (TypeError, ValueError):
                    continue
                if math.isfinite(value) and _is_signature(value):
                    label = row.get("key") or row.get("id") or row.get("model", "")
                    facts.setdefault(value, []).append(f"{name}:{label}.{column}")
    return facts


NOTE_FACTS = note_facts()


def _quotes(text: str, fact: float) -> bool:
    """True if ``text`` quotes ``fact`` as a number (not inside a longer number or a name).

    A decimal fact is found with trailing zeros too: "0.660" quotes the bluntness 0.66.
    """
    token = f"{fact:g}"
    for match in re.finditer(re.escape(token) + ("0*" if "." in token else ""), text):
        before = text[match.start() - 1] if match.start() else " "
        after = text[match.end()] if match.end() < len(text) else " "
        if not (before.isalnum() or before in "._") and not (after.isalnum() or after == "_"):
            return True
    return False


def _literal_facts(tree: ast.AST, facts=None) -> list[tuple[int, object]]:
    """Numeric constants equal to a fact of the note, and strings quoting one as a number."""
    facts = NOTE_FACTS if facts is None else facts
    docstrings = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)):
            body = getattr(node, "body", [])
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                docstrings.add(id(body[0].value))
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Constant) or id(node) in docstrings:
            continue
        value = node.value
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            if float(value) in facts:
                found.append((node.lineno, value))
        elif isinstance(value, str) and any(_quotes(value, fact) for fact in facts):
            found.append((node.lineno, value))
    return found


def _typed_facts() -> dict[tuple[str, float], list[str]]:
    """(file, fact) -> where it is typed, in the package (outside the loaders) and in the code
    cells of the notebooks (captions included)."""
    sources = [(str(path.relative_to(ROOT)), "", path.read_text())
               for path in sorted(PACKAGE.rglob("*.py")) if path not in LOADERS]
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for i, cell in enumerate(json.loads(path.read_text())["cells"]):
            if cell["cell_type"] == "code":
                sources.append((f"notebooks/{path.name}", f" cell {i}", "".join(cell["source"])))
    found: dict[tuple[str, float], list[str]] = {}
    for name, where, text in sources:
        for line, value in _literal_facts(ast.parse(text)):
            facts = ([float(value)] if not isinstance(value, str)
                     else [f for f in NOTE_FACTS if _quotes(value, f)])
            for fact in facts:
                found.setdefault((name, fact), []).append(f"{name}{where} line {line}: "
                                                          f"{value!r:.80}")
    return found


#: Numbers typed in code or a notebook that equal a fact of the note but mean something else
#: (file, value, what it is). The layout test accepts these and nothing else; an entry whose
#: number is no longer typed in its file fails the test (so the list only shrinks).
NOT_NOTE_FACTS = {
    ("trailblazer/flow/transport.py", 0.66,
     "the temperature exponent omega of Bird's VHS viscosity law of helium (Bird 1994, "
     "table A1), not model 1's bluntness 0.660"),
    ("trailblazer/note/figures.py", 0.66,
     "the blue channel of the grey tone of the base in the renderings of Fig. 3, not model "
     "1's bluntness"),
}

#: The (file, value) pairs of :data:`NOT_NOTE_FACTS`.
ACCEPTED = {(name, value) for name, value, _ in NOT_NOTE_FACTS}


def test_the_facts_are_read_from_data():
    # the note's Mach numbers, boundary angle, bands and angles are among the facts searched
    for value in (6.8, 21.2, 19.8, 56.0, 174.0, 13.5, 2.75, 0.324, 15900.0):
        assert value in NOTE_FACTS, value
    assert not any(_is_signature(v) for v in (0.0, 1.0, 2.0, 9.0, 20.0, 90.0, 180.0, 0.05))


def test_no_note_fact_typed_in_code_or_notebooks():
    typed = _typed_facts()
    new = {k: v for k, v in typed.items() if k not in ACCEPTED}
    assert not new, "facts of the note typed into code or notebooks (read them from data/; a " \
        "number that only equals a fact goes to NOT_NOTE_FACTS with its meaning):\n" \
        + "\n".join(f"{w}  [{', '.join(NOTE_FACTS[k[1]][:2])}]" for k, v in sorted(new.items())
                    for w in v)
    gone = sorted(ACCEPTED - set(typed))
    assert not gone, f"no longer typed: remove from NOT_NOTE_FACTS: {gone}"


def test_every_accepted_coincidence_says_what_it_is():
    # one entry per (file, value), each with its meaning in words, and each a fact's value
    assert len(ACCEPTED) == len(NOT_NOTE_FACTS)
    for name, value, reason in NOT_NOTE_FACTS:
        assert value in NOTE_FACTS, (name, value)
        assert (ROOT / name).is_file(), name
        assert len(reason.split()) >= 5, (name, value, reason)


def test_the_study_statements_quote_no_fact_of_the_note():
    # data/study_statements.csv describes each statement in words and takes the note's value
    # from the claim of the register on load ("{note}"): a number of the note typed into its
    # descriptions or notes would be a second copy that can drift
    rows = _data_rows("study_statements.csv")
    assert len(rows) > 20
    found = [(row["key"], column, fact) for row in rows for column in ("description", "note")
             for fact in NOTE_FACTS if _quotes(row[column], fact)]
    assert not found, f"facts of the note typed into study_statements.csv: {found}"
    assert any("{note}" in row["description"] for row in rows)


def test_the_checker_finds_a_typed_fact():
    # The literal test must not pass vacuously: a typed Mach number, an integer angle of the
    # note, a caption and a fact printed with a trailing zero are caught; a docstring, 16.8,
    # 6.85, 0.6601, a claim id and a key are not.
    tree = ast.parse('"""At M = 6.8."""\nmach = 6.8\nx = 16.8 + 6.85\ncap = "M 21.2, air"\n'
                     'a = 174\nk = "C57"\nkey = "ca_at_174"\nb = "bluntness 0.660"\n'
                     'c = "0.6601"\n')
    assert [v for _, v in _literal_facts(tree)] == [6.8, "M 21.2, air", 174, "bluntness 0.660"]


def test_a_fact_typed_into_a_module_fails_the_layout_test(tmp_path, monkeypatch):
    # the test of the test: a copy of the package with the helium alpha range typed into one
    # module is caught, and only that
    copy = tmp_path / "trailblazer"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    module = copy / "aero" / "panel.py"
    module.write_text(module.read_text() + "\nHELIUM_ALPHA_MAX_DEG = 56.0\n")
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", copy)
    monkeypatch.setattr(sys.modules[__name__], "LOADERS",
                        {copy / "note" / "data.py", copy / "note" / "conditions.py"})
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    typed = _typed_facts()
    new = {k for k in typed if k not in ACCEPTED}
    assert new == {("trailblazer/aero/panel.py", 56.0)}


def test_importing_the_package_reads_no_data_file():
    probe = (
        "import builtins, io, pkgutil, importlib, pathlib, sys\n"
        "opened = []\n"
        "real_open, real_io_open = builtins.open, io.open\n"
        "def spy(file, *a, **k):\n"
        "    if str(file).endswith('.csv'):\n"
        "        opened.append(str(file))\n"
        "    return real_open(file, *a, **k)\n"
        "builtins.open = io.open = spy\n"
        "real_path_open = pathlib.Path.open\n"
        "def path_spy(self, *a, **k):\n"
        "    if self.suffix == '.csv':\n"
        "        opened.append(str(self))\n"
        "    return real_path_open(self, *a, **k)\n"
        "pathlib.Path.open = path_spy\n"
        "import trailblazer\n"
        "for m in pkgutil.walk_packages(trailblazer.__path__, 'trailblazer.'):\n"
        "    if not m.name.endswith('__main__'):\n"
        "        importlib.import_module(m.name)\n"
        "print(len(opened)); print(*opened, sep='\\n')\n"
    )
    result = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True,
                            text=True)
    assert result.returncode == 0, result.stderr[-3000:]
    assert result.stdout.splitlines()[0] == "0", result.stdout


@pytest.mark.parametrize("model", ["model1", "model2"])
def test_committed_scenarios_equal_their_generator(model):
    from trailblazer.note import reentry

    expected = reentry.scenario_toml(model, reentry.theory_aero_table(model))
    committed = (ROOT / "scenarios" / f"trailblazer_{model}.toml").read_text()
    assert committed == expected, (f"scenarios/trailblazer_{model}.toml differs from "
                                   "trailblazer.note.reentry.scenario_toml: regenerate it")


def _third_party_imports() -> dict[str, set[str]]:
    """Top-level names the package imports (anywhere in a module), outside the stdlib."""
    found: dict[str, set[str]] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                root = name.split(".")[0]
                if root != "trailblazer" and root not in sys.stdlib_module_names:
                    found.setdefault(root, set()).add(str(path.relative_to(ROOT)))
    return found


def _declared_distributions() -> set[str]:
    import tomllib

    from packaging.requirements import Requirement
    from packaging.utils import canonicalize_name

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    return {canonicalize_name(Requirement(r).name) for r in project["dependencies"]}


def test_every_third_party_import_is_declared_in_pyproject():
    from importlib.metadata import packages_distributions

    from packaging.utils import canonicalize_name

    distributions = packages_distributions()
    declared = _declared_distributions()
    missing = {}
    for name, where in _third_party_imports().items():
        dists = {canonicalize_name(d) for d in distributions.get(name, [name])}
        if not dists & declared:
            missing[name] = sorted(where)[:3]
    assert not missing, f"imported by the package but not in pyproject dependencies: {missing}"


def test_the_import_check_sees_function_level_imports():
    # psutil is imported only inside functions (publish/worker.py, publish/pipeline.py)
    assert "psutil" in _third_party_imports()


def _developing_modules() -> set[str]:
    """Module paths named in DEVELOPING.md's module list (``trailblazer/...py`` in backticks)."""
    text = (ROOT / "DEVELOPING.md").read_text()
    section = text.split("## Modules, one line each", 1)[1].split("\n## ", 1)[0]
    return set(re.findall(r"^- `(trailblazer/[\w/]+\.py)`", section, re.M))


def test_developing_names_every_module():
    tree = {str(p.relative_to(ROOT)) for p in PACKAGE.rglob("*.py")}
    named = _developing_modules()
    assert named == tree, (f"not in DEVELOPING.md: {sorted(tree - named)}; "
                           f"not in the package: {sorted(named - tree)}")
