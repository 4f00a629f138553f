"""The answer at a glance: the scorecard reduced to one screen for the book's first page.

:func:`glance_rows` turns a scorecard (:func:`~trailblazer.note.claims.evaluate.scorecard`)
into one row per kind of check (numeric agreements first), then the consistency checks of our
own inputs and the statements that cannot be checked, each with the claims that reproduce,
fail or depend on a reading, and the book sections where they are shown.
:func:`reproduced_numbers` lists the numeric agreements that reproduce, with the note's and
our value. Both read only the scorecard, so the first page repeats ``scorecard.json``.
"""

from __future__ import annotations

from trailblazer.note.claims.register import KIND_TITLES, KINDS

__all__ = ["glance_rows", "glance_markdown", "reproduced_numbers", "SECTION_PAGES",
           "SECTION_TITLES"]

#: The book chapter of each register section (the note's own sections), for the links.
SECTION_PAGES = {"summary": "summary", "introduction": "introduction", "symbols": "symbols",
                 "apparatus": "apparatus", "theory": "theory", "results": "results",
                 "dynamics": "dynamics", "concluding": "concluding"}


def _ids(rows, verdicts) -> str:
    ids = [r["id"] for r in rows if r["verdict"] in verdicts]
    return f"{len(ids)}" + (f" ({', '.join(ids)})" if ids and len(ids) <= 6 else "")


def _sections(rows) -> list[str]:
    return sorted({r["section"] for r in rows}, key=list(SECTION_PAGES).index)


def glance_rows(card: dict) -> list[dict]:
    """One row per kind of checked claim, then consistency checks and lost statements.

    Returns
    -------
    list of dict
        ``what``, ``reproduced`` (a count "n of m" and, when few, the ids),
        ``not reproduced``, ``reading-dependent``, ``sections`` (register sections, in the
        note's order), ``kind`` (the register kind, or ``consistency`` / ``lost``).
    """
    claims = card["claims"]
    out = []
    for kind in KINDS:
        rows = [r for r in claims if r["group"] == "checked" and r.get("kind") == kind]
        if not rows:
            continue
        good = [r for r in rows if r["verdict"] == "reproduced"]
        out.append({"kind": kind, "what": KIND_TITLES[kind],
                    "reproduced": f"{len(good)} of {len(rows)}"
                                  + (f" ({', '.join(r['id'] for r in good)})"
                                     if good and len(good) <= 6 else ""),
                    "not reproduced": _ids(rows, ("not_reproduced", "not_attempted")),
                    "reading-dependent": _ids(rows, ("reading_dependent",)),
                    "sections": _sections(rows)})
    rows = [r for r in claims if r["group"] == "consistency"]
    out.append({"kind": "consistency", "what": "checks of our own inputs (not counted)",
                "reproduced": f"{sum(r['verdict'] == 'consistent' for r in rows)} of "
                              f"{len(rows)} consistent",
                "not reproduced": _ids(rows, ("inconsistent",)),
                "reading-dependent": _ids(rows, ("reading_dependent",)),
                "sections": _sections(rows)})
    rows = [r for r in claims if r["group"] == "unreproducible"]
    out.append({"kind": "lost", "what": "cannot be checked (lost figures)",
                "reproduced": f"{len(rows)} statements", "not reproduced": "",
                "reading-dependent": "", "sections": _sections(rows)})
    return out


def reproduced_numbers(card: dict) -> list[dict]:
    """The reproduced numeric agreements: id, quantity, page, the note's value and ours."""
    return [{"id": r["id"], "quantity": r["quantity"], "page": r["page"], "note": r["note"],
             "ours": r["ours_display"], "unit": r["unit"]}
            for r in card["claims"] if r["group"] == "checked" and r.get("kind") == "numeric"
            and r["verdict"] == "reproduced"]


#: The chapters in words, for the links of the first page.
SECTION_TITLES = {"summary": "Summary", "introduction": "Introduction", "symbols": "Symbols",
                  "apparatus": "Apparatus and tests", "theory": "Theoretical methods",
                  "results": "Results and discussion", "dynamics": "Dynamic analysis",
                  "concluding": "Concluding remarks"}


def glance_markdown(card: dict) -> str:
    """:func:`glance_rows` as a Markdown table whose last column links each row to the book
    chapters where its claims are discussed (links relative to the book's root page)."""
    head = ["what is checked", "reproduced", "not reproduced", "reading-dependent", "where"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in glance_rows(card):
        where = ", ".join(f"[{SECTION_TITLES[s]}]({SECTION_PAGES[s]}.md)"
                          for s in row["sections"])
        cells = [row["what"], row["reproduced"], row["not reproduced"] or "-",
                 row["reading-dependent"] or "-", where]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
