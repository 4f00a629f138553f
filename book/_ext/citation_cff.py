"""The ``citation-cff`` directive: the "How to cite" section, made from ``CITATION.cff``.

The file is found at the repository root (:func:`trailblazer.publish.export.repo_root` of the
book's source folder, which the build places under ``build/``); the text comes from
:mod:`trailblazer.publish.citation`. A missing or broken file fails the build (warnings are
errors), so the page never shows a citation typed by hand.
"""

from __future__ import annotations

from pathlib import Path

from docutils import nodes
from sphinx.util.docutils import SphinxDirective


class CitationCff(SphinxDirective):
    """Render the work's citation, a BibTeX entry and the citation of the note."""

    has_content = False

    def run(self):
        from trailblazer.publish import citation
        from trailblazer.publish.export import repo_root

        path = repo_root(Path(self.env.srcdir)) / "CITATION.cff"
        self.env.note_dependency(str(path))
        try:
            cff = citation.read_citation(path)
        except (OSError, ValueError) as exc:
            raise self.error(f"citation-cff: {exc}") from exc
        out = []
        if cff.get("message"):
            out.append(nodes.paragraph(text=" ".join(str(cff["message"]).split())))
        out.append(nodes.rubric(text="This book"))
        out.append(nodes.paragraph(text=citation.citation_text(cff)))
        block = nodes.literal_block(text=citation.bibtex(cff))
        block["language"] = "bibtex"
        out.append(block)
        note = citation.note_citation_text(cff)
        if note:
            out.append(nodes.rubric(text="The note it reproduces"))
            out.append(nodes.paragraph(text=note))
        return out


def setup(app):
    app.add_directive("citation-cff", CitationCff)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
