"""Rendering of a scorecard: a text table, CSV and JSON files, and Markdown for the book."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from trailblazer.note.claims.register import GROUPS
from trailblazer.publish.export import formula_safe_text, record_outputs

__all__ = [
    "SCORECARD_COLUMNS",
    "BADGE_COLOURS",
    "GROUP_TITLES",
    "format_table",
    "write_scorecard",
    "write_scorecard_csv",
    "badge",
    "markdown_headline",
    "markdown_counts",
    "markdown_table",
    "markdown_details",
]

GROUP_TITLES = {
    "checked": "Checks of the note by our own computation",
    "consistency": "Consistency checks of our inputs and decode (never counted as reproduced)",
    "unreproducible": "Statements that rest on lost data",
}


def _verdict_text(row) -> str:
    verdict = row["verdict"]
    if row["status"] not in ("as_expected",):
        verdict += f" [{row['status'].upper()}]"
    return verdict


def format_table(card: dict, width: int = 40) -> str:
    """Plain-text scorecard per group: id, page, quantity, note, ours, difference, verdict."""
    header = ("id", "page", "quantity", "note", "ours", "difference", "verdict", "sensitivity")
    out = []
    for group in GROUPS:
        rows = [row for row in card["claims"] if row["group"] == group]
        if not rows:
            continue
        lines = []
        for row in rows:
            quantity = row["quantity"]
            if len(quantity) > width:
                quantity = quantity[: width - 3] + "..."
            lines.append((row["id"], row["page"][:14], quantity, row["note"][:26],
                          row["ours_display"][:26], row["difference_display"],
                          _verdict_text(row), row["sensitivity"].get("text", "")[:48]))
        widths = [max(len(str(x)) for x in column)
                  for column in zip(header, *lines, strict=False)]
        out.append(GROUP_TITLES[group])
        out.append("  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)).rstrip())
        out.append("  ".join("-" * w for w in widths))
        out += ["  ".join(str(c).ljust(w) for c, w in zip(line, widths, strict=True)).rstrip()
                for line in lines]
        out.append("")
    out.append(card["headline"]["text"])
    return "\n".join(out)


def write_scorecard(card: dict, build: Path | str) -> Path:
    """Write ``<build>/results/scorecard.json`` (sorted keys, stable bytes); return its path."""
    out = Path(build) / "results"
    out.mkdir(parents=True, exist_ok=True)
    path = out / "scorecard.json"
    record_outputs([path])  # a build notebook's output: removed if its run fails
    path.write_text(json.dumps(card, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    return path


SCORECARD_COLUMNS = {
    "id": "claim id in data/claims.csv",
    "page": "page, table or figure of TN D-2786 where the note states it",
    "section": "book chapter of that part of the note",
    "basis": "what our number is: computed, input, decode, circular, bound or lost",
    "kind": "what sort of check: numeric, bound, sign_or_existence or absence (empty when "
            "there is no result)",
    "quantity": "compared quantity",
    "unit": "unit of note, ours and difference (1 = dimensionless)",
    "note": "the note's value, range or text",
    "ours": "our value from the build (empty if not reproducible or not attempted)",
    "difference": "ours minus the note's value, or distance outside the note's range, in unit",
    "tolerance": "tolerance rule (see trailblazer.note.claims.register)",
    "tolerance_argument": "why the tolerance is fair: the note's printed precision and the "
                          "stated test accuracy",
    "verdict": "reproduced, reading_dependent, not_reproduced, not_attempted, consistent, "
               "inconsistent, not_reproducible or invalid",
    "expected_verdict": "verdict the register expects (the regression lock)",
    "status": "as_expected, regression, improvement or invalid",
    "readings": "our value and outcome under each admissible reading (first: the one used)",
    "sensitivity": "robust, '<outcome> only under: <readings>' or not studied",
    "result_key": "<notebook stem>:<dotted key> into build/results/<stem>.json (or a sum)",
}


def write_scorecard_csv(card: dict, path: Path | str) -> Path:
    """Write the scorecard table as CSV with a ``.columns.json`` describing every column."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    record_outputs([path, path.with_suffix(".columns.json")])
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(SCORECARD_COLUMNS)
        for row in card["claims"]:
            values = dict(row, ours=row["ours_display"] if row["result_key"] else "",
                          difference="" if row["difference"] is None
                          else f"{row['difference']:.10g}",
                          readings=row["readings_display"],
                          sensitivity=row["sensitivity"].get("text", ""))
            # a cell a spreadsheet would run as a formula gets a leading quote
            writer.writerow(formula_safe_text(values[c]) for c in SCORECARD_COLUMNS)
    path.with_suffix(".columns.json").write_text(
        json.dumps(SCORECARD_COLUMNS, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    return path


# ---------------------------------------------------------------------------------------
# Markdown for the book's scorecard chapter
# ---------------------------------------------------------------------------------------

BADGE_COLOURS = {
    "reproduced": "#1a7f37",
    "reading_dependent": "#8250df",
    "not_reproduced": "#cf222e",
    "not_attempted": "#bc4c00",
    "consistent": "#0969da",
    "inconsistent": "#a40e26",
    "not_reproducible": "#6e7781",
    "invalid": "#9a6700",
}


def badge(verdict: str) -> str:
    """An inline-HTML coloured label for a verdict (renders in Jupyter and the book)."""
    colour = BADGE_COLOURS.get(verdict, "#6e7781")
    label = verdict.replace("_", " ")
    return (f'<span style="background-color:{colour};color:#ffffff;padding:0 0.35em;'
            f'border-radius:0.3em;white-space:nowrap">{label}</span>')


def _cell(text) -> str:
    text = str(text).replace("|", "\\|").replace("<=", "\u2264").replace(">=", "\u2265")
    return text.replace("\n", " ")


def _link(row) -> str:
    target = row["link"]
    label = target.removeprefix("../").split("_")[0].removesuffix(".md").removesuffix(".ipynb")
    return f"[{label}]({target})"


def markdown_headline(card: dict) -> str:
    """The headline as one bold Markdown sentence plus the rest of the counts."""
    head = card["headline"]
    first, _, rest = head["text"].partition("; ")
    return f"**{first}**; {rest}"


def markdown_counts(card: dict) -> str:
    """Markdown tables of claims per verdict, one per group, with the register's expectation."""
    lines = []
    for group, verdicts in GROUPS.items():
        counts = card["groups"][group]
        expected = card["expected_counts"][group]
        lines += [f"**{GROUP_TITLES[group]}**", "",
                  "| verdict | claims | expected by the register |", "|---|---:|---:|"]
        for verdict in (*verdicts, "invalid"):
            if verdict == "invalid" and not counts.get("invalid"):
                continue
            lines.append(f"| {badge(verdict)} | {counts.get(verdict, 0)} | "
                         f"{expected.get(verdict, 0)} |")
        lines += [f"| total | {sum(counts.values())} | {sum(expected.values())} |", ""]
    status = card["status_counts"]
    lines.append(f"Against the register's expected verdicts (a regression lock, not evidence): "
                 f"{status['as_expected']} as expected, {status['regression']} regressions, "
                 f"{status['improvement']} improvements, {status['invalid']} invalid results.")
    return "\n".join(lines)


def markdown_table(card: dict, group: str | None = None) -> str:
    """Markdown scorecard: id, verdict, quantity (unit), note, ours, difference, sensitivity
    and link (the page of the note is in :func:`markdown_details`); only the rows of ``group``
    when given.

    The verdict comes second so that it stays visible on narrow pages; "shown in" links to
    the book page that shows the claim.
    """
    lines = ["| id | verdict | quantity (unit) | note | ours | difference | sensitivity | "
             "shown in |", "|---|---|---|---|---|---|---|---|"]
    for row in card["claims"]:
        if group is not None and row["group"] != group:
            continue
        verdict = badge(row["verdict"])
        if row["status"] not in ("as_expected",):
            verdict += f" **{row['status']}**"
        quantity = f"{row['quantity']} ({row['unit']})"
        cells = (quantity, row["note"], row["ours_display"], row["difference_display"],
                 row["sensitivity"].get("text", ""))
        lines.append(f"| {row['id']} | {verdict} | "
                     + " | ".join(_cell(c).replace(">", " > ") for c in cells)
                     + f" | {_link(row)} |")
    return "\n".join(lines)


def markdown_details(card: dict) -> str:
    """Markdown list of every claim in full: statement, basis, tolerance argument, readings,
    verdict and why the register expects it."""
    lines = []
    for row in card["claims"]:
        where = f"p. {row['page']}" if row["page"][:1].isdigit() else row["page"]
        text = f"- **{row['id']}** ({where}; basis: {row['basis']}) {_cell(row['statement'])} "
        if row["result_key"]:
            text += (f"Compared: `{row['result_key']}` with tolerance `{row['tolerance']}` "
                     f"({_cell(row['tolerance_argument'])}). ")
        if row["readings_display"]:
            text += f"Readings: {_cell(row['readings_display'])}. "
        text += f"Verdict: {badge(row['verdict'])}; expected {row['expected_verdict']}"
        text += f" ({_cell(row['reason'])})." if row["reason"] else "."
        sensitivity = row["sensitivity"]
        if row["result_key"]:
            text += f" Sensitivity: {_cell(sensitivity.get('text', '') or 'not studied')}."
        if row["detail"] and row["result_key"]:
            text += f" *{_cell(row['detail'])}*"
        lines.append(text)
    return "\n".join(lines)
