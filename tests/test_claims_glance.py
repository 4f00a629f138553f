"""The first page's table repeats the scorecard: counts per kind and every claim once."""

import json

from trailblazer.note.claims.glance import glance_rows, reproduced_numbers


def test_glance_rows_repeat_the_scorecard_counts(fast_build):
    card = json.loads((fast_build / "results" / "scorecard.json").read_text())
    rows = {r["kind"]: r for r in glance_rows(card)}
    for kind, counts in card["headline"]["by_kind"].items():
        if counts["checkable"]:
            assert rows[kind]["reproduced"].startswith(
                f"{counts['reproduced']} of {counts['checkable']}")
    groups = card["groups"]
    assert rows["consistency"]["reproduced"].startswith(
        f"{groups['consistency'].get('consistent', 0)} of "
        f"{sum(groups['consistency'].values())}")
    assert rows["lost"]["reproduced"] == f"{sum(groups['unreproducible'].values())} statements"
    numbers = reproduced_numbers(card)
    assert len(numbers) == card["headline"]["by_kind"]["numeric"]["reproduced"]
    assert all(n["ours"] for n in numbers)
