"""The built book in headless Chromium: every toc page loads cleanly and offline.

Against the session's fast build (``fast_build`` in conftest; set ``TRAILBLAZER_BROWSER_BUILD``
to a finished build directory to check that one instead, e.g. the full build in ``build``):
every page of the table of contents, and the index page, loads with no console error, no
failed request and no request off the local server; every image shows and has a meaningful
alt text; each notebook page shows as many images as its executed notebook has PNG outputs;
no page shows unrendered Markdown (table pipes, ``:::`` fences) or placeholder text, and
none is wider than the window or has a code block, table or figure wider than its column;
no page shows a pandas or Python dump (``dtype:``, ``Name:``, an object repr, a tuple) or a
raw pandas table; every figure is shown at 90 % of its pixel width or more, or at least
900 px wide; the scorecard page is at most 10 000 px tall at 1280 px;
the search page finds "Newtonian" offline. Full-page screenshots of every page go to
``screenshots/`` inside the build directory (``build/screenshots`` for the real build).

The checker itself is tested on broken copies: a book with one image link broken, and small
hand-written sites with one defect of each kind (among them a Table I printed as raw
Markdown pipes, as ``display(Markdown(df.to_markdown()))`` rendered it), must be reported.

Needs Debian's ``chromium`` (``python3 tasks.py test`` installs it with apt-get when missing;
run directly, the tests are skipped, saying why, when it is not there) and ``playwright``
(Python package; its own browser download is never used).
"""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import matplotlib.image
import nbformat
import numpy as np
import pytest
from conftest import ROOT
from support import browser as tb

SEARCH_TERM = "Newtonian"

#: The scorecard page's height limit at a 1280-px window, px (one summary table, the details
#: closed): a reader scans it in a few screens.
SCORECARD_MAX_HEIGHT_PX = 10_000


@pytest.fixture(scope="session")
def chromium():
    """A launched headless Chromium (one for the session)."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("playwright is not installed (requirements.txt pins it)")
    executable = tb.find_chromium()
    if executable is None:
        pytest.skip(f"no Chromium at {tb.CHROMIUM_PATH}; `python3 tasks.py test` installs "
                    "Debian's chromium package")
    with sync_playwright() as playwright:
        browser = tb.launch_chromium(playwright, executable)
        yield browser
        browser.close()


@pytest.fixture(scope="session")
def built_book(request) -> Path:
    """A build directory with html/, notebooks/ and book_src/ (the fast build by default)."""
    override = os.environ.get("TRAILBLAZER_BROWSER_BUILD")
    if override:
        return Path(override)
    return request.getfixturevalue("fast_build")


def toc_of(build: Path) -> Path:
    """The toc the build used (its assembled sources), else the repository's."""
    built = build / "book_src" / "_toc.yml"
    return built if built.is_file() else ROOT / "book" / "_toc.yml"


# --------------------------------------------------------------------------- helpers


def test_toc_pages_reads_parts_chapters_and_sections_in_order(tmp_path):
    toc = tmp_path / "_toc.yml"
    toc.write_text(
        "format: jb-book\nroot: intro\nparts:\n"
        "  - caption: A\n    chapters:\n      - file: summary.md\n"
        "      - file: theory\n        sections:\n          - file: notebooks/01_cpmax\n"
        "  - caption: B\n    chapters:\n      - file: notebooks/09_explorer.ipynb\n")
    assert tb.toc_pages(toc) == ["intro", "summary", "theory", "notebooks/01_cpmax",
                                 "notebooks/09_explorer"]


def test_toc_without_root_is_rejected(tmp_path):
    toc = tmp_path / "_toc.yml"
    toc.write_text("format: jb-book\nchapters:\n  - file: a\n")
    with pytest.raises(ValueError, match="root"):
        tb.toc_pages(toc)


def test_expected_image_counts_counts_png_outputs(tmp_path):
    nb = nbformat.v4.new_notebook()
    png = {"image/png": "iVBORw0KGgo=", "text/plain": "<Figure>"}
    nb.cells = [
        nbformat.v4.new_markdown_cell("# t"),
        nbformat.v4.new_code_cell("a", outputs=[
            nbformat.v4.new_output("display_data", data=png),
            nbformat.v4.new_output("display_data", data={"text/markdown": "caption"}),
            nbformat.v4.new_output("display_data", data=png)]),
        nbformat.v4.new_code_cell("b", outputs=[
            nbformat.v4.new_output("execute_result", data={"text/plain": "1"},
                                   execution_count=1)]),
    ]
    nbformat.write(nb, tmp_path / "05_x.ipynb")
    assert tb.expected_image_counts(tmp_path) == {"notebooks/05_x": 2}


def test_static_server_listens_on_loopback_only(tmp_path):
    (tmp_path / "a.html").write_text("<p>a</p>")
    with tb.StaticServer(tmp_path) as server:
        assert server.origin.startswith("http://127.0.0.1:")
        assert server.port > 0
    with pytest.raises(ValueError, match="does not exist"):
        tb.StaticServer(tmp_path / "missing")


# --------------------------------------------------------------------------- the real book


def test_every_toc_page_loads_cleanly_offline(built_book, chromium):
    html = built_book / "html"
    pages = tb.toc_pages(toc_of(built_book)) + ["genindex"]
    expected = tb.expected_image_counts(built_book / "notebooks")
    screenshots = built_book / "screenshots"
    problems, reports = tb.check_book(html, pages, expected_images=expected,
                                      screenshot_dir=screenshots, search_term=SEARCH_TERM,
                                      browser=chromium)
    assert problems == [], "the built book has problems:\n" + "\n".join(problems)
    assert [r.name for r in reports] == pages
    assert len(pages) >= 20
    figure_pages = [name for name in pages if expected.get(name)]
    assert figure_pages, "no notebook page with figures in the toc"
    heights = {r.name: r.height for r in reports}
    scorecard = next(name for name in pages if name.endswith("99_scorecard"))
    assert 0 < heights[scorecard] <= SCORECARD_MAX_HEIGHT_PX, heights
    shown = [f for r in reports for f in r.figures]
    assert shown, "no figure measured"
    for report in reports:
        if report.name in figure_pages:
            assert report.images == expected[report.name]
        # every page is photographed, for the reader who checks the book by eye
        assert report.screenshot is not None and report.screenshot.stat().st_size > 0


def test_checker_reports_a_broken_image_link(built_book, chromium, tmp_path):
    html = tmp_path / "html"
    shutil.copytree(built_book / "html", html)
    expected = tb.expected_image_counts(built_book / "notebooks")
    name = next(n for n in tb.toc_pages(toc_of(built_book)) if expected.get(n))
    page = html / f"{name}.html"
    text, count = re.subn(r'(<img[^>]*?src=")[^"]+(")', r"\1../_images/missing.png\2",
                          page.read_text(), count=1)
    assert count == 1, f"no <img> to break in {page.name}"
    page.write_text(text)
    problems, _ = tb.check_book(html, [name], expected_images=expected, search_term=None,
                                browser=chromium)
    assert any(p.startswith(f"{name}: image not shown: ../_images/missing.png")
               for p in problems), problems
    assert any("HTTP 404" in p and "missing.png" in p for p in problems), problems


# --------------------------------------------------------------------------- the checker

GOOD_PAGE = """<!doctype html><html><head><title>ok</title></head><body>
<main role="main"><article class="bd-article"><img src="dot.png" alt="a black dot, two pixels">
<table><tr><td>a</td><td>b</td><td>c</td></tr></table><pre>x | y | z | w</pre>
<p>Markdown tables use pipes, like a | b.</p></article></main>
</body></html>"""

# What the previous Table I page showed: display(Markdown(df.to_markdown())) left as text,
# its dashes turned into em dashes by the smart-quotes pass.
RAW_TABLE = ("<p>| quantity | model1 | model2 |<br>|:\u2014\u2014\u2014\u2014|\u2014\u2014:|"
             "\u2014\u2014:|<br>| Gravity, ft/sec^2 | 31.6 | 31.869 |</p>")


def page(body: str, title: str = "t") -> str:
    return (f'<!doctype html><html><head><meta charset="utf-8"><title>{title}</title></head>'
            "<body>"
            f'<main role="main"><article class="bd-article">{body}</article></main>'
            "</body></html>")


def write_site(root: Path) -> Path:
    """A tiny site: one clean page, and one page with one defect of each kind."""
    root.mkdir()
    matplotlib.image.imsave(root / "dot.png", np.zeros((2, 2, 3)))
    (root / "good.html").write_text(GOOD_PAGE)
    (root / "bad.html").write_text(
        "<!doctype html><html><head><title>bad</title>"
        '<link rel="stylesheet" href="missing.css">'
        '<script src="https://cdn.example.invalid/lib.js"></script>'
        "<script>console.error('boom');</script></head><body>"
        '<main role="main"><article class="bd-article"><p>built in '
        f"{tb.MACHINE_PATHS[0]}build/x</p>"
        '<img src="dot.png"><img src="gone.png"></article></main></body></html>')
    return root


def test_checker_passes_a_clean_page(chromium, tmp_path):
    site = write_site(tmp_path / "site")
    problems, reports = tb.check_book(site, ["good"], expected_images={"good": 1},
                                      search_term=None, browser=chromium)
    assert problems == []
    assert reports[0].images == 1


def test_checker_reports_what_the_book_review_found(chromium, tmp_path):
    site = write_site(tmp_path / "site")
    pages = {
        "raw_table": RAW_TABLE,
        "raw_pipes": "<p>| a | b | c |</p>",
        "fence": "<p>:::{figure} x.png</p>",
        "placeholder": "<p><em>(to be written by the motion work)</em></p>",
        "alt_hash": '<img src="dot.png" alt="../_images/0101640caf.png">',
        "alt_missing": '<img src="dot.png">',
        "alt_short": '<img src="dot.png" alt="figure">',
        "wide_page": '<div style="width: 2400px">wide</div>',
        "wide_code": '<pre style="width: 300px; overflow-x: auto">' + "x" * 400 + "</pre>",
    }
    for name, body in pages.items():
        (site / f"{name}.html").write_text(page(body))
    problems, _ = tb.check_book(site, list(pages), search_term=None, browser=chromium)
    by_page = {name: [p for p in problems if p.startswith(f"{name}: ")] for name in pages}
    assert any("unrendered Markdown" in p and "31.6" in p for p in by_page["raw_table"])
    assert any("unrendered Markdown" in p for p in by_page["raw_pipes"])
    assert any("unrendered Markdown" in p for p in by_page["fence"])
    assert any("placeholder text" in p and "to be written" in p for p in by_page["placeholder"])
    assert any("alt is a file name" in p for p in by_page["alt_hash"])
    assert any("no alt text" in p for p in by_page["alt_missing"])
    assert any("fewer than 3 words" in p for p in by_page["alt_short"])
    assert any("horizontal overflow" in p for p in by_page["wide_page"])
    assert any("pre scrolls sideways" in p for p in by_page["wide_code"])
    assert all(by_page.values()), by_page


def test_checker_reports_dumps_and_small_figures(chromium, tmp_path):
    site = write_site(tmp_path / "site")
    matplotlib.image.imsave(site / "wide.png", np.zeros((10, 1200, 3)))
    pages = {
        "series": "<div class='cell_output'><pre>a    1\nName: x, dtype: object</pre></div>",
        "frame": "<div class='cell_output'><table class='dataframe'><tr><td>1</td></tr>"
                 "</table></div>",
        "repr": "<p>result <code>x</code> &lt;trailblazer.Foo object at 0x7f00aa&gt;</p>",
        "tuple": "<div class='cell_output'><pre>('model1', 'damped')</pre></div>",
        "small": '<figure><img src="wide.png" style="width: 600px" '
                 'alt="a wide black strip"></figure>',
        "fine": '<figure><img src="wide.png" style="width: 1100px" '
                'alt="a wide black strip"></figure><p>Fig. 5 (p. 5), CN = 0.5</p>',
    }
    for name, body in pages.items():
        (site / f"{name}.html").write_text(page(body))
    problems, reports = tb.check_book(site, list(pages), search_term=None, browser=chromium)
    by_page = {name: [p for p in problems if p.startswith(f"{name}: ")] for name in pages}
    assert any("pandas dtype line" in p for p in by_page["series"]), by_page
    assert any("pandas Series name line" in p for p in by_page["series"]), by_page
    assert any("raw pandas table" in p for p in by_page["frame"]), by_page
    assert any("object repr" in p for p in by_page["repr"]), by_page
    assert any("Python tuple" in p for p in by_page["tuple"]), by_page
    assert any("figure shown 600 px wide, 50% of its 1200 px" in p for p in by_page["small"])
    assert by_page["fine"] == []
    assert all(r.height > 0 for r in reports)


def test_dump_and_figure_rules_leave_prose_alone():
    assert tb.dump_problems("At alpha = 0 (p. 7) the slope is (0.5, 0.6) of theory.") == []
    assert tb.dump_problems("the two tokens exchanged ('swap with Cmq', data/table1.csv)") == []
    assert tb.dump_problems("best: ['atmosphere=us1976', 'cn_reading=ratio']")
    assert tb.dump_problems("dtype: float64")[0].startswith("shows a pandas dtype line")
    assert tb.figure_problems([{"src": "a.png", "shown": 950, "natural": 2000}]) == []
    assert tb.figure_problems([{"src": "a.png", "shown": 540, "natural": 600}]) == []
    assert tb.figure_problems([{"src": "a.png", "shown": 500, "natural": 600}])


def test_timeouts_scale_with_the_environment(monkeypatch):
    monkeypatch.delenv(tb.TIMEOUT_SCALE_VARIABLE, raising=False)
    assert tb.timeout_ms(2.0) == 2000.0
    monkeypatch.setenv(tb.TIMEOUT_SCALE_VARIABLE, "3")
    assert tb.timeout_ms(2.0) == 6000.0
    assert tb.timeout_ms() == tb.PAGE_TIMEOUT_S * 3000.0
    for bad in ("zero", "0", "-1", "1000"):
        monkeypatch.setenv(tb.TIMEOUT_SCALE_VARIABLE, bad)
        with pytest.raises(ValueError, match=r"TRAILBLAZER_TIMEOUT_SCALE=.*\(0, 100\]"):
            tb.timeout_scale()


def test_alt_text_and_width_rules():
    assert tb.alt_text_problem("Fig. 5. Normal-force coefficient against angle") is None
    assert tb.alt_text_problem("", "a.png") == "no alt text"
    assert tb.alt_text_problem("a.png", "a.png").startswith("alt is a file name")
    assert tb.width_problems({"page": 1280, "window": 1280, "wide": []}) == []
    assert tb.width_problems({"page": 1827, "window": 1400, "wide": []}) == [
        "page is 1827 px wide in a 1400 px window (horizontal overflow)"]
    assert tb.text_problems("Values at 31.60 | 31.869 in prose") == []


def test_checker_reports_each_kind_of_defect(chromium, tmp_path):
    site = write_site(tmp_path / "site")
    problems, reports = tb.check_book(site, ["bad", "absent"], expected_images={"bad": 3},
                                      search_term=None, browser=chromium)
    joined = "\n".join(problems)
    assert "absent: absent.html is not in the build" in joined
    assert "bad: request outside the local server: https://cdn.example.invalid/lib.js" in joined
    assert re.search(r"bad: HTTP 404: http://127\.0\.0\.1:\d+/missing\.css", joined)
    assert "bad: console error: boom" in joined
    assert "bad: image not shown: gone.png" in joined
    assert "bad: 2 images in the page, but its notebook made 3 figures" in joined
    assert f"bad: shows a machine path '{tb.MACHINE_PATHS[0]}'" in joined
    assert [r.name for r in reports] == ["bad"]


def test_checker_reports_a_search_that_finds_nothing(chromium, tmp_path, monkeypatch):
    site = write_site(tmp_path / "site")
    (site / "search.html").write_text(
        '<!doctype html><html><body><div id="search-results"><p>Searching</p></div>'
        "</body></html>")
    monkeypatch.setattr(tb, "PAGE_TIMEOUT_S", 2.0)
    problems, _ = tb.check_book(site, [], search_term=SEARCH_TERM, browser=chromium)
    assert problems and problems[0].startswith("search: no results for 'Newtonian'")


def test_first_page_shows_the_scorecards_headline(built_book, chromium):
    # The book opens on the answer: the headline by kind, numeric agreements first, with the
    # numbers of this build's scorecard.json, and the at-a-glance table.
    import json

    card = json.loads((built_book / "results" / "scorecard.json").read_text())
    head = card["headline"]
    numeric = head["by_kind"]["numeric"]
    context = chromium.new_context(viewport={"width": 1280, "height": 900})
    try:
        with tb.StaticServer(built_book / "html") as server:
            page = context.new_page()
            page.goto(server.url("intro.html"), wait_until="load", timeout=tb.timeout_ms())
            text = " ".join(page.locator("main, body").first.inner_text().split())
    finally:
        context.close()
    first = head["text"].partition("; ")[0]
    assert " ".join(first.split()) in text
    assert text.index(f"{numeric['reproduced']} of {numeric['checkable']} numeric agreements") \
        < text.index(f"({head['reproduced']} of {head['checkable']} checkable claims)")
    for row in ("numeric agreements", "checks of our own inputs (not counted)",
                "cannot be checked (lost figures)"):
        assert row in text
