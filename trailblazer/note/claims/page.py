"""The scorecard as the book shows it: one summary table, then a collapsed block per claim.

Presentation only: every number and verdict comes from the scorecard (:func:`.scorecard`)
unchanged; the machine-readable detail stays in ``results/scorecard.json`` and
``figures/scorecard.csv`` (:mod:`.report`). The summary table is made by the project's table
formatter (:class:`trailblazer.publish.export.Table`) and has at most eight columns whose
cells stay short (:data:`CELL_LIMIT` characters of text); everything longer is in the claim's
detail block, a sphinx-design dropdown (``<details class="sd-dropdown">``) that is closed
until the reader opens it or follows the claim's link from the table.

The readings are named in words: a study label such as
``boundary_reading=cone, lip_radius=0.5`` is shown as "boundary reading cone, lip radius 0.5".
The table shows each claim's ``kind`` (numeric, bound, sign or existence, absence) and marks
a claim whose basis is ``circular`` (our number is the note's by construction) as such; a
reading the register marks calibrated is named "calibrated" in the sensitivity text
(:func:`trailblazer.note.study.register.label_words`).
"""

from __future__ import annotations

from html import escape

import pandas as pd

from trailblazer.note.claims.register import GROUPS
from trailblazer.note.claims.report import GROUP_TITLES, badge
from trailblazer.publish.export import Table, format_number

__all__ = ["CELL_LIMIT", "shorten", "reading_words", "sensitivity_summary", "register_kinds",
           "kind_text",
           "summary_frame", "summary_table", "claim_anchor", "details_html"]

#: Most characters of text (markup aside) in a cell of the summary table.
CELL_LIMIT = 120

#: Bases whose value is the note's own by construction: shown beside the kind.
CIRCULAR_BASES = ("circular",)


def shorten(text: str, limit: int = CELL_LIMIT) -> str:
    """``text`` on one line, cut at a word boundary to at most ``limit`` characters with "..."."""
    if limit < 4:
        raise ValueError(f"limit {limit} must be 4 or more characters")
    text = " ".join(str(text).split())
    if len(text) <= limit:
        return text
    cut = text[: limit - 3].rsplit(" ", 1)[0].rstrip(",;:")
    return (cut or text[: limit - 3]) + "..."


def reading_words(label: str) -> str:
    """A reading's label in the register's words (:func:`.label_words`): a study label such
    as ``boundary_reading=cone`` becomes the register's words for it, "(calibrated)" where the
    register marks it; a claim's own reading, already in words, is kept."""
    from trailblazer.note.study.register import label_words

    return label_words(str(label))


def sensitivity_summary(row: dict, limit: int = CELL_LIMIT) -> str:
    """The scorecard's own sensitivity text (:mod:`.evaluate`: the readings where the
    primary's outcome flips, in words), in at most ``limit`` characters."""
    if not row.get("result_key"):
        return ""
    sensitivity = row.get("sensitivity") or {}
    return shorten(sensitivity.get("text") or "not studied", limit)


def register_kinds() -> dict[str, str]:
    """Claim id -> its ``kind`` in the register, for registers that have the column (empty
    otherwise)."""
    from trailblazer.note.claims.register import load_claims

    return {c.id: str(c.kind) for c in load_claims() if getattr(c, "kind", "")}


def kind_text(row: dict, kind: str = "") -> str:
    """The claim's kind (the row's ``kind``, else ``kind`` from the register), and
    "circular" where the basis makes our number the note's own."""
    kind = row.get("kind") or kind
    parts = [str(kind).replace("_", " ")] if kind else []
    if row.get("basis") in CIRCULAR_BASES:
        parts.append("circular")
    return ", ".join(parts)


def claim_anchor(claim_id: str) -> str:
    """HTML id of a claim's detail block (``claim-c01``)."""
    return "claim-" + str(claim_id).lower()


def _page(row: dict) -> str:
    page = str(row["page"])
    return f"p. {page}" if page[:1].isdigit() else page


def summary_frame(card: dict, group: str | None = None,
                  kinds: dict[str, str] | None = None) -> pd.DataFrame:
    """The summary rows as text: claim (linked to its detail block), page, quantity, note,
    ours, verdict, kind (only when some row has one) and readings.

    ``kinds`` maps claim ids to their kind; by default the register's (:func:`register_kinds`).
    """
    rows = [r for r in card["claims"] if group is None or r["group"] == group]
    kinds = register_kinds() if kinds is None else kinds
    with_kind = any(kind_text(r, kinds.get(r["id"], "")) for r in rows)
    records = []
    for row in rows:
        verdict = badge(row["verdict"])
        if row["status"] not in ("as_expected",):
            verdict += f" <strong>{escape(row['status'])}</strong>"
        record = {
            "claim": f'<a href="#{claim_anchor(row["id"])}">{escape(row["id"])}</a>',
            "page": escape(shorten(_page(row), 24)),
            "quantity": escape(shorten(f"{row['quantity']} ({row['unit']})")),
            "the note": escape(shorten(row["note"])),
            "ours": escape(shorten(row["ours_display"])),
            "verdict": verdict,
        }
        if with_kind:
            record["kind"] = escape(kind_text(row, kinds.get(row["id"], "")))
        record["over the readings"] = escape(sensitivity_summary(row))
        records.append(record)
    columns = ["claim", "page", "quantity", "the note", "ours", "verdict"]
    columns += ["kind"] if with_kind else []
    columns += ["over the readings"]
    return pd.DataFrame(records, columns=columns)


def summary_table(card: dict, group: str | None = None, caption: str | None = None,
                  kinds: dict[str, str] | None = None) -> Table:
    """The summary as a :class:`~trailblazer.publish.export.Table` (HTML cells kept); no
    caption unless given (the page's heading names the group)."""
    frame = summary_frame(card, group, kinds)
    return Table(frame, caption, numeric=(), html=tuple(frame.columns))


def _value_text(value) -> str:
    if value is None:
        return "no value"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return format_number(float(f"{value:.4g}"))
    if isinstance(value, (list, tuple)):
        return " to ".join(_value_text(v) for v in value)
    return str(value)


def _item(label: str, text: str) -> str:
    return f"<dt>{escape(label)}</dt><dd>{text}</dd>" if text else ""


def _claim_block(row: dict) -> str:
    readings = "".join(
        f"<li>{escape(reading_words(r['label']))}: "
        f"{escape(_value_text(r['value']))} "
        f"({escape(r['outcome'].replace('_', ' '))})</li>" for r in row.get("readings", []))
    sensitivity = row.get("sensitivity") or {}
    study = sensitivity.get("study_readings") or []
    if row.get("result_key"):
        compared = (f"<code>{escape(row['result_key'])}</code>, tolerance "
                    f"<code>{escape(row['tolerance'])}</code>"
                    + (f": {escape(row['tolerance_argument'])}" if row["tolerance_argument"]
                       else ""))
    else:
        compared = ""
    fails = sensitivity.get("fails_under") or []
    holds = sensitivity.get("holds_under") or []
    over = ""
    if row.get("result_key") and (holds or fails):
        over = (f"holds under {len(holds)}: {escape('; '.join(map(reading_words, holds)))}"
                if holds else "holds under none")
        over += (f"<br>fails under {len(fails)}: {escape('; '.join(map(reading_words, fails)))}"
                 if fails else "<br>fails under none")
    body = "".join([
        _item("what the note says", escape(row["statement"])),
        _item("where", escape(f"{_page(row)} of the note; basis {row['basis']}")),
        _item("the note", escape(row["note"])),
        _item("ours", escape(row["ours_display"])),
        _item("difference", escape(row["difference_display"])),
        _item("compared", compared),
        _item("under each reading of the register", f"<ul>{readings}</ul>" if readings else ""),
        _item("over the study's readings",
              over + (f" ({len(study)} studied)" if study else "")),
        _item("verdict", badge(row["verdict"]) + escape(
            f"; the register expects {row['expected_verdict'].replace('_', ' ')}"
            + (f": {row['reason']}" if row["reason"] else ""))),
        _item("detail", escape(row["detail"]) if row.get("result_key") else ""),
        _item("shown in", f'<a href="{escape(row["link"])}">{escape(row["link"])}</a>'
              if row.get("link") else ""),
    ])
    title = escape(f"{row['id']} ({_page(row)}): {shorten(row['quantity'], 90)}")
    return (f'<details class="sd-sphinx-override sd-dropdown sd-card sd-mb-3 tb-claim" '
            f'id="{claim_anchor(row["id"])}">'
            f'<summary class="sd-summary-title sd-card-header">{title} '
            f'{badge(row["verdict"])}</summary>'
            f'<div class="sd-summary-content sd-card-body"><dl class="tb-claim-detail">'
            f"{body}</dl></div></details>")


def details_html(card: dict, group: str | None = None) -> str:
    """One closed dropdown per group holding one closed dropdown per claim.

    Following a claim's link from the summary table opens both (the browser opens the
    ``<details>`` that hold a link target).
    """
    out = []
    for name in GROUPS if group is None else (group,):
        rows = [r for r in card["claims"] if r["group"] == name]
        if not rows:
            continue
        out.append(f'<details class="sd-sphinx-override sd-dropdown sd-card sd-mb-3 '
                   f'tb-claim-group"><summary class="sd-summary-title sd-card-header">'
                   f"{escape(GROUP_TITLES[name])}: {len(rows)} claims in full</summary>"
                   f'<div class="sd-summary-content sd-card-body">'
                   + "".join(_claim_block(r) for r in rows) + "</div></details>")
    return "".join(out)
