"""The claims register of TN D-2786 and the reproduction scorecard.

- :mod:`~trailblazer.note.claims.register`: the register's columns, verdict taxonomy, loading
- :mod:`~trailblazer.note.claims.evaluate`: a build's results against the register
- :mod:`~trailblazer.note.claims.freshness`: whether a build is fit to be scored
- :mod:`~trailblazer.note.claims.report`: the scorecard as text, CSV, JSON and Markdown
- :mod:`~trailblazer.note.claims.glance`: the scorecard on one screen (the book's first page)
"""

from trailblazer.note.claims.evaluate import (
    evaluate_claim,
    expected_headline,
    headline,
    headline_from_groups,
    load_results,
    lookup,
    page_link,
    scorecard,
)
from trailblazer.note.claims.freshness import BUILD_INFO, BUILD_INFO_FORMAT, build_problems
from trailblazer.note.claims.register import (
    ALLOWED,
    BASES,
    GROUPS,
    REGISTER,
    REGISTER_COLUMNS,
    SECTIONS,
    VERDICTS,
    Claim,
    ClaimResult,
    Reading,
    Tolerance,
    group_of,
    load_claims,
    parse_expression,
    parse_readings,
    parse_tolerance,
)
from trailblazer.note.claims.report import (
    BADGE_COLOURS,
    GROUP_TITLES,
    badge,
    format_table,
    markdown_counts,
    markdown_details,
    markdown_headline,
    markdown_table,
    write_scorecard,
    write_scorecard_csv,
)

__all__ = [
    "REGISTER", "BADGE_COLOURS", "REGISTER_COLUMNS", "SECTIONS", "VERDICTS", "BASES",
    "ALLOWED", "GROUPS", "GROUP_TITLES", "BUILD_INFO", "BUILD_INFO_FORMAT",
    "Tolerance", "Reading", "Claim", "ClaimResult", "group_of",
    "parse_tolerance", "parse_expression", "parse_readings", "load_claims", "load_results",
    "lookup", "evaluate_claim", "scorecard", "headline", "headline_from_groups",
    "expected_headline", "build_problems", "format_table",
    "page_link", "write_scorecard", "write_scorecard_csv", "badge", "markdown_headline",
    "markdown_counts", "markdown_table", "markdown_details",
]
