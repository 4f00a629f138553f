"""The "How to cite" text is generated from CITATION.cff (trailblazer.publish.citation)."""

from __future__ import annotations

import pytest
from conftest import ROOT

from trailblazer.publish import citation


def test_citation_comes_from_the_repository_file():
    cff = citation.read_citation(ROOT / "CITATION.cff")
    text = citation.citation_text(cff)
    assert cff["title"] in text and str(cff["version"]) in text
    bib = citation.bibtex(cff)
    assert bib.startswith("@misc{trailblazer,") and cff["title"] in bib
    assert cff["license"] in bib


def test_the_note_is_cited_with_its_authors_and_number():
    cff = citation.read_citation(ROOT / "CITATION.cff")
    note = citation.note_citation_text(cff)
    assert note.startswith("Schippell, H. R., Neal, L., Jr. and Marcum, D. C., Jr. (1965).")
    assert "NASA TN D-2786" in note


def test_a_file_without_title_is_rejected(tmp_path):
    bad = tmp_path / "CITATION.cff"
    bad.write_text("cff-version: 1.2.0\nauthors:\n  - name: x\n")
    with pytest.raises(ValueError, match=r"lacks \['title'\]"):
        citation.read_citation(bad)
    bad.write_text("- a list\n")
    with pytest.raises(ValueError, match="YAML mapping"):
        citation.read_citation(bad)


def test_repo_root_outside_the_checkout_is_the_packages_repository(tmp_path):
    # a build directory outside the repository (the tests' fast build) still finds
    # CITATION.cff: repo_root falls back to the checkout that holds the package
    from conftest import ROOT

    from trailblazer.publish.export import repo_root

    assert repo_root(tmp_path) == ROOT
    assert (repo_root(tmp_path) / "CITATION.cff").is_file()
