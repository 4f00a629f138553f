"""The API reference pages: every module has one, they build clean, a stale name fails.

The book's build runs Sphinx with warnings as errors and nitpicky references (``-W -n``), so
a ``:func:`` or ``:mod:`` in a docstring that names a module path or function that does not
exist fails it. These tests build the API pages alone (``tests/support/sphinx_pages.py``,
the book's autodoc settings, no notebooks) and show a stale reference failing such a build.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from support.sphinx_pages import build_pages

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "trailblazer"
API = ROOT / "book" / "api"


def _modules() -> set[str]:
    names = set()
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if parts[-1] == "__main__":
            continue
        names.add(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return names


def _documented() -> dict[str, list[str]]:
    found: dict[str, list[str]] = {}
    for page in sorted(API.glob("*.md")):
        for name in re.findall(r"^\.\. automodule:: (\S+)$", page.read_text(), re.M):
            found.setdefault(name, []).append(page.name)
    return found


def _pages() -> dict[str, str]:
    return {p.stem: p.read_text() for p in sorted(API.glob("*.md")) if p.stem != "index"}


def test_every_module_has_one_api_section():
    documented = _documented()
    assert set(documented) == _modules(), (
        f"missing from book/api: {sorted(_modules() - set(documented))}; "
        f"not in the package: {sorted(set(documented) - _modules())}")
    twice = {name: pages for name, pages in documented.items() if len(pages) > 1}
    assert not twice, f"modules documented twice: {twice}"


def test_api_pages_are_in_the_table_of_contents():
    toc = yaml.safe_load((ROOT / "book" / "_toc.yml").read_text())
    part = next(p for p in toc["parts"] if p["caption"] == "API reference")
    listed = {s["file"] for c in part["chapters"] for s in [c, *c.get("sections", [])]}
    assert listed == {f"api/{p.stem}" for p in API.glob("*.md")}


@pytest.mark.build
def test_api_pages_build_with_warnings_as_errors(tmp_path):
    result = build_pages({f"api/{k}": v for k, v in _pages().items()}, tmp_path)
    assert result.returncode == 0, result.stderr[-6000:]


_PAGE = """# Probe

```{{eval-rst}}
.. py:function:: trailblazer.bisection.bisect_switch(predicate, lo, hi, tol)

   Documented here as the API pages document it.

See :func:`{target}`.
```
"""


def test_a_stale_reference_fails_the_api_build(tmp_path):
    # The module path before the regrouping (trailblazer.panel) no longer exists: the build
    # must fail and name it. The same page with the current path builds.
    stale = build_pages({"probe": _PAGE.format(target="trailblazer.panel.visible_fraction")},
                        tmp_path / "stale")
    assert stale.returncode != 0
    assert "trailblazer.panel.visible_fraction" in stale.stderr
    current = build_pages({"probe": _PAGE.format(target="trailblazer.bisection.bisect_switch")},
                          tmp_path / "current")
    assert current.returncode == 0, current.stderr[-3000:]
