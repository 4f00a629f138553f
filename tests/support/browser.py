"""Check the built HTML book in a real (headless) browser, offline.

The book must work when opened from a plain static server with no network: every page of
the table of contents loads without console errors or failed requests, asks for nothing
outside the local server, shows every image, shows as many figures as its notebook made,
gives every image a meaningful alt text, shows no unrendered Markdown (table pipes, ``:::``
fences) and no placeholder text, is no wider than the window and has no code block or table
wider than its column,
shows no pandas or Python dump (``dtype:``, a Series' ``Name:`` line, an object repr, a
tuple, list or dict literal, a raw ``DataFrame`` table), shows every figure at a legible size
(90 % of its pixel width or more, or at least 900 px wide), and the search page finds words
from the text. Each report also gives the page's height. :func:`check_book` does these checks on any
HTML directory and returns the problems it found as plain sentences (an empty list when
the book is fine), so a test can assert on it and a broken copy can be checked too.

The browser is Debian's ``chromium`` driven by Playwright for Python (no browser download:
:func:`launch_chromium` points Playwright at the system executable). Playwright is
imported only inside the functions that need it, so the package imports without it.

Under load every wait is longer: the page's own readiness is awaited (the ``load`` event,
every image decoded, the fonts, MathJax's typesetting, no network activity), never a fixed
sleep, and each wait's limit is :data:`PAGE_TIMEOUT_S` times the factor in the environment
variable ``TRAILBLAZER_TIMEOUT_SCALE`` (default 1; :func:`timeout_ms`).
"""

from __future__ import annotations

import functools
import http.server
import json
import os
import re
import tempfile
import threading
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import urlsplit

from trailblazer.publish.export import repo_root

__all__ = [
    "CHROMIUM_ARGS",
    "CHROMIUM_PATH",
    "MACHINE_PATHS",
    "PageReport",
    "TIMEOUT_SCALE_VARIABLE",
    "timeout_scale",
    "timeout_ms",
    "dump_problems",
    "figure_problems",
    "StaticServer",
    "check_book",
    "check_page",
    "check_search",
    "find_chromium",
    "expected_image_counts",
    "launch_chromium",
    "toc_pages",
]

#: Debian's Chromium, installed by ``apt-get install -y chromium``.
CHROMIUM_PATH = "/usr/bin/chromium"

#: Flags for a quiet, offline, headless Chromium that runs as root in a container.
CHROMIUM_ARGS = (
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
)

#: Seconds to wait for a page's ``load`` event, its images, or the search results, before
#: scaling by :func:`timeout_scale` (generous: a page under a load of 10 takes a few seconds).
PAGE_TIMEOUT_S = 60.0

#: Environment variable that multiplies every wait (``TRAILBLAZER_TIMEOUT_SCALE=3``).
TIMEOUT_SCALE_VARIABLE = "TRAILBLAZER_TIMEOUT_SCALE"

#: A figure is legible when shown at this fraction of its pixel width or more ...
FIGURE_MIN_FRACTION = 0.9
#: ... or at least this wide, px (at a 1280-px window).
FIGURE_MIN_WIDTH_PX = 900

#: What a pandas or Python dump leaves in a page's text (case-sensitive regexes): a Series'
#: footer, an object repr, numpy scalar reprs, and tuple, list or dict literals of strings.
DUMP_PATTERNS = (
    (r"\bdtype: ?\w+", "a pandas dtype line"),
    (r"(?m)^Name: [^\n]*", "a pandas Series name line"),
    (r"<[A-Za-z_][\w.]* object at 0x[0-9a-fA-F]+>", "an object repr"),
    (r"\bnp\.(?:float|int|bool|str)_?\d*\(", "a NumPy scalar repr"),
    (r"\(\s*'[^'\n]{0,80}'\s*,\s*(?:'|-?\d|\))", "a Python tuple"),
    (r"\(\s*\"[^\"\n]{0,80}\"\s*,\s*(?:\"|-?\d|\))", "a Python tuple"),
    (r"\[\s*'[^'\n]{0,80}'\s*(?:,\s*'|\])", "a Python list"),
    (r"\{\s*'[^'\n]{0,80}'\s*:", "a Python dict"),
)


def timeout_scale() -> float:
    """The factor of every wait, from ``$TRAILBLAZER_TIMEOUT_SCALE`` (default 1).

    Raises
    ------
    ValueError
        When the variable is not a number in (0, 100].
    """
    text = os.environ.get(TIMEOUT_SCALE_VARIABLE, "").strip()
    if not text:
        return 1.0
    try:
        scale = float(text)
    except ValueError:
        raise ValueError(f"{TIMEOUT_SCALE_VARIABLE}={text!r} must be a number in (0, 100]") \
            from None
    if not 0.0 < scale <= 100.0:
        raise ValueError(f"{TIMEOUT_SCALE_VARIABLE}={text!r} must be a number in (0, 100]")
    return scale


def timeout_ms(seconds: float | None = None) -> float:
    """A wait limit for Playwright, ms: ``seconds`` (default :data:`PAGE_TIMEOUT_S`) scaled."""
    return (PAGE_TIMEOUT_S if seconds is None else seconds) * timeout_scale() * 1000.0

#: Text that must not appear in a page: paths of the machine that built it (the temporary
#: directory, the home directory and the checkout), found at import, not typed in.
#: Pages of the API reference (``book/api/``): autodoc shows each module constant's Python
#: value and each signature's defaults, which the dump rules would take for pandas or Python
#: dumps; every other rule applies to them.
API_PREFIX = "api/"

MACHINE_PATHS = tuple(dict.fromkeys(
    str(p).rstrip("/") + "/" for p in (Path(tempfile.gettempdir()), Path.home(), repo_root())))

# Inside an article: the images a reader sees in the page body (not the navbar logo).
_MAIN_IMAGES = "article.bd-article img, main[role=main] article img"

#: Text that marks unfinished writing; no page may show it (case-insensitive regexes).
PLACEHOLDER_PATTERNS = (r"\(to be written", r"\bto be written by\b", r"\bTODO\b", r"\bTBD\b",
                        r"\bFIXME\b", r"\blorem ipsum\b", r"\bplaceholder\b")

#: Unrendered Markdown in the visible text (outside code): a table's delimiter row (also
#: with the dashes turned into em dashes by smart quotes), a row of three or more cells, or
#: a MyST ``:::`` fence.
RAW_MARKDOWN_PATTERNS = (r"\|\s*:?[-\u2013\u2014]{3,}:?\s*\|", r"^\s*\|(?:[^|\n]*\|){3,}\s*$",
                         r"^\s*:::", r"^\s*```")

#: An alt text that only names a file, or is shorter than this many words, says nothing.
MIN_ALT_WORDS = 3

# Visible prose of the article, outside code, scripts and math: one string, lines kept.
_VISIBLE_PROSE = """
() => {
  const root = document.querySelector("article.bd-article") ||
               document.querySelector("main[role=main]") || document.body;
  const skip = "PRE, CODE, SCRIPT, STYLE, MJX-CONTAINER, .MathJax, .math, .highlight";
  const walker = document.createTreeWalker(root, NodeFilter.SHOW_TEXT | NodeFilter.SHOW_ELEMENT);
  const lines = [];
  let line = "";
  let lastBlock = null;
  for (let node = walker.nextNode(); node; node = walker.nextNode()) {
    if (node.nodeType === Node.ELEMENT_NODE) {
      if (node.tagName === "BR") { lines.push(line); line = ""; }
      continue;
    }
    const el = node.parentElement;
    if (!el || el.closest(skip)) continue;
    if (el.checkVisibility && !el.checkVisibility()) continue;
    const block = el.closest(
      "p, li, td, th, dd, dt, h1, h2, h3, h4, h5, h6, div, caption, figcaption");
    if (block !== lastBlock) { lines.push(line); line = ""; lastBlock = block; }
    line += node.textContent;
  }
  lines.push(line);
  return lines.join("\\n");
}
"""

# Everything notebook outputs show (the text of output cells, <pre> included), the number of
# raw pandas tables, the page height, and each figure's shown and pixel widths.
_MEASURES = """
() => {
  const root = document.querySelector("article.bd-article") ||
               document.querySelector("main[role=main]") || document.body;
  const outputs = Array.from(root.querySelectorAll(".cell_output, .output"))
    .filter(el => !el.closest("details:not([open])"))
    .map(el => el.innerText).join("\\n");
  const figures = [];
  for (const img of root.querySelectorAll("figure img, .cell_output img")) {
    if (img.classList.contains("tb-thumb")) continue;
    if (img.checkVisibility && !img.checkVisibility()) continue;
    figures.push({src: img.getAttribute("src") || "",
                  shown: Math.round(img.getBoundingClientRect().width),
                  natural: img.naturalWidth});
  }
  return {outputs: outputs, dataframes: root.querySelectorAll("table.dataframe").length,
          height: Math.max(document.documentElement.scrollHeight, document.body.scrollHeight),
          figures: figures};
}
"""

# Readiness of a page: every image decoded, the fonts loaded and MathJax done typesetting.
_READY = """
async () => {
  if (document.fonts && document.fonts.ready) { await document.fonts.ready; }
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
  }
  return true;
}
"""

# Width problems: the page wider than the window; code blocks, tables and figures wider than
# the box they sit in (they would need sideways scrolling).
_WIDTHS = """
() => {
  const out = {page: document.documentElement.scrollWidth, window: window.innerWidth,
               wide: []};
  const root = document.querySelector("article.bd-article") || document.body;
  for (const el of root.querySelectorAll("pre, table, .tb-table-wrap, img, figure")) {
    if (el.checkVisibility && !el.checkVisibility()) continue;
    const box = el.getBoundingClientRect();
    const limit = root.getBoundingClientRect().right;
    const scrolls = el.scrollWidth > el.clientWidth + 1 && el.clientWidth > 0;
    if (scrolls || box.right > limit + 1) {
      const text = (el.innerText || el.getAttribute("alt") || el.getAttribute("src") || "");
      out.wide.push({tag: el.tagName.toLowerCase(), scroll: el.scrollWidth,
                     client: el.clientWidth, right: Math.round(box.right),
                     limit: Math.round(limit), text: text.slice(0, 60)});
    }
  }
  return out;
}
"""


# --------------------------------------------------------------------------- the toc


def _toc_entries(node) -> Iterable[str]:
    """Yield every ``file:`` of a jupyter-book toc node, depth first, in reading order."""
    if isinstance(node, Mapping):
        if "file" in node:
            yield str(node["file"])
        for key in ("parts", "chapters", "sections"):
            for child in node.get(key, []) or []:
                yield from _toc_entries(child)
    elif isinstance(node, list):
        for child in node:
            yield from _toc_entries(child)


def toc_pages(toc_path: Path) -> list[str]:
    """Return the document names of a jupyter-book ``_toc.yml``, root first.

    Parameters
    ----------
    toc_path : pathlib.Path
        The ``_toc.yml`` (format ``jb-book``: ``root``, then ``parts``/``chapters``/
        ``sections`` with ``file`` entries; Jupyter Book 1.x).

    Returns
    -------
    list of str
        Document names without suffix, e.g. ``["intro", "summary", "notebooks/01_cpmax"]``;
        the page of each is ``<name>.html`` in the built book.

    Raises
    ------
    ValueError
        When the file has no ``root``.
    """
    import yaml

    toc = yaml.safe_load(Path(toc_path).read_text())
    if not isinstance(toc, Mapping) or "root" not in toc:
        raise ValueError(f"toc {toc_path} must be a mapping with a 'root' entry")
    names = [str(toc["root"])]
    names += list(_toc_entries({key: toc[key] for key in ("parts", "chapters") if key in toc}))
    stripped = []
    for name in names:
        for suffix in (".md", ".ipynb", ".rst"):
            if name.endswith(suffix):
                name = name[: -len(suffix)]
        if name not in stripped:
            stripped.append(name)
    return stripped


def expected_image_counts(executed_notebook_dir: Path) -> dict[str, int]:
    """Count the PNG outputs of each executed notebook: the figures its page must show.

    Parameters
    ----------
    executed_notebook_dir : pathlib.Path
        A build's ``notebooks/`` (the papermill outputs).

    Returns
    -------
    dict
        ``"notebooks/<stem>"`` -> number of cell outputs holding ``image/png``; myst-nb
        renders each as one ``<img>`` in the page.
    """
    counts = {}
    for path in sorted(Path(executed_notebook_dir).glob("*.ipynb")):
        notebook = json.loads(path.read_text())
        count = 0
        for cell in notebook.get("cells", []):
            for output in cell.get("outputs", []) or []:
                if "image/png" in (output.get("data") or {}):
                    count += 1
        counts[f"notebooks/{path.stem}"] = count
    return counts


# --------------------------------------------------------------------------- serving


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    """Serve files without logging; answer the browser's own favicon probe with 204.

    Chromium asks for ``/favicon.ico`` by itself on every site; the book does not link
    one, so a 404 there is not the book's failure.
    """

    def log_message(self, format, *args):  # noqa: A002 - the base class's signature
        pass

    def do_GET(self):
        if urlsplit(self.path).path == "/favicon.ico" and not (
                Path(self.directory) / "favicon.ico").is_file():
            self.send_response(204)
            self.end_headers()
            return
        super().do_GET()


class StaticServer:
    """Serve a directory on ``127.0.0.1`` at a free port from a background thread.

    Use as a context manager: ``with StaticServer(html_dir) as server: server.url("a.html")``.
    """

    def __init__(self, directory: Path):
        self.directory = Path(directory).resolve()
        if not self.directory.is_dir():
            raise ValueError(f"directory {self.directory} to serve does not exist")
        handler = functools.partial(_QuietHandler, directory=str(self.directory))
        self._server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
        self._thread = threading.Thread(target=self._server.serve_forever, daemon=True)

    @property
    def port(self) -> int:
        """The TCP port the server listens on."""
        return self._server.server_address[1]

    @property
    def origin(self) -> str:
        """``http://127.0.0.1:<port>``."""
        return f"http://127.0.0.1:{self.port}"

    def url(self, path: str = "") -> str:
        """The URL of ``path`` (relative to the served directory)."""
        return f"{self.origin}/{path.lstrip('/')}"

    def __enter__(self) -> StaticServer:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._server.shutdown()
        self._server.server_close()
        self._thread.join(timeout=5)


# --------------------------------------------------------------------------- the browser


def find_chromium(path: str = CHROMIUM_PATH) -> str | None:
    """Return the Chromium executable, or ``None`` when it is not installed.

    Installing it is the job of ``python3 tasks.py test`` (Debian's ``chromium`` package),
    not of the tests.
    """
    return path if Path(path).is_file() else None


def launch_chromium(playwright, executable_path: str = CHROMIUM_PATH):
    """Launch the system Chromium headless through a started Playwright instance."""
    return playwright.chromium.launch(executable_path=executable_path, args=list(CHROMIUM_ARGS))


@dataclass(frozen=True)
class PageReport:
    """What the browser saw on one page.

    Attributes
    ----------
    name : str
        Document name (``notebooks/01_cpmax``).
    problems : tuple of str
        One sentence per problem; empty when the page is fine.
    images : int
        ``<img>`` elements in the page's main content.
    screenshot : pathlib.Path or None
        Full-page PNG, when one was asked for.
    height : int
        Height of the whole page at the checker's 1280-px window, px.
    figures : tuple of dict
        Each figure image: ``src``, ``shown`` (displayed width, px) and ``natural`` (pixel
        width of the file).
    """

    name: str
    problems: tuple[str, ...]
    images: int
    screenshot: Path | None = None
    height: int = 0
    figures: tuple = ()


class _Watcher:
    """Collect a page's console errors, uncaught exceptions and failed or foreign requests."""

    def __init__(self, page, origin: str):
        self.origin = origin
        self.problems: list[str] = []
        self._reported_urls: set[str] = set()
        page.route("**/*", self._route)
        page.on("console", self._console)
        page.on("pageerror", lambda error: self.problems.append(f"uncaught error: {error}"))
        page.on("requestfailed", self._failed)
        page.on("response", self._response)

    def _local(self, url: str) -> bool:
        parts = urlsplit(url)
        return parts.scheme in ("data", "blob", "about") or (
            parts.scheme == "http" and parts.hostname == "127.0.0.1")

    def _route(self, route):
        url = route.request.url
        if self._local(url):
            route.continue_()
        else:
            # The book must be complete offline: a request elsewhere is a defect, and
            # aborting it keeps the check fast and free of network traffic.
            self._report(url, f"request outside the local server: {url}")
            route.abort("blockedbyclient")

    def _report(self, url: str, message: str):
        if url not in self._reported_urls:
            self._reported_urls.add(url)
            self.problems.append(message)

    def _console(self, message):
        if message.type != "error":
            return
        url = (message.location or {}).get("url", "")
        if message.text.startswith("Failed to load resource") and url in self._reported_urls:
            return  # already reported as a failed or foreign request
        where = f" ({url})" if url else ""
        self.problems.append(f"console error: {message.text}{where}")

    def _failed(self, request):
        self._report(request.url, f"request failed: {request.url} ({request.failure})")

    def _response(self, response):
        if response.status >= 400:
            self._report(response.url, f"HTTP {response.status}: {response.url}")


_WAIT_FOR_IMAGES = """
async () => {
  const images = Array.from(document.images);
  for (const img of images) { img.loading = "eager"; }
  await Promise.all(images.map(img => img.complete ? null : new Promise(done => {
    img.addEventListener("load", done, {once: true});
    img.addEventListener("error", done, {once: true});
  })));
  return images.map(img => ({src: img.getAttribute("src"), width: img.naturalWidth,
                             alt: img.getAttribute("alt"),
                             main: !!img.closest("article.bd-article, main[role=main] article")}));
}
"""


def check_page(page, url: str, name: str, *, expected_images: int | None = None,
               screenshot: Path | None = None, origin: str,
               forbidden_text: Iterable[str] = MACHINE_PATHS) -> PageReport:
    """Load one page and report what is wrong with it.

    Parameters
    ----------
    page : playwright.sync_api.Page
        A fresh page (the watchers are attached here, once per page).
    url, name : str
        The page URL and its document name for the messages.
    expected_images : int, optional
        The number of ``<img>`` the page's main content must hold.
    screenshot : pathlib.Path, optional
        Where to write a full-page screenshot.
    origin : str
        The local server's origin; requests elsewhere are problems.
    forbidden_text : iterable of str
        Strings that must not appear in the page's visible text (machine paths by default:
        a built book shows no path of the machine that built it).
    """
    from playwright.sync_api import Error as PlaywrightError

    watcher = _Watcher(page, origin)
    problems = watcher.problems
    try:
        response = page.goto(url, wait_until="load", timeout=timeout_ms())
    except PlaywrightError as exc:  # timeouts and navigation errors
        first_line = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        return PageReport(name, (f"{name}: page did not load ({first_line})",), 0)
    if response is None or response.status >= 400:
        status = "no response" if response is None else f"HTTP {response.status}"
        return PageReport(name, (f"{name}: page did not load ({status})",), 0)
    page.set_default_timeout(timeout_ms())
    images = page.evaluate(_WAIT_FOR_IMAGES)
    page.evaluate(_READY)
    for image in images:
        if not image["width"]:
            problems.append(f"image not shown: {image['src']}")
        if image.get("main"):
            reason = alt_text_problem(image.get("alt"), image["src"])
            if reason:
                problems.append(f"image without meaningful alt text ({reason}): {image['src']}")
    problems.extend(text_problems(page.evaluate(_VISIBLE_PROSE)))
    problems.extend(width_problems(page.evaluate(_WIDTHS)))
    measures = page.evaluate(_MEASURES)
    if not name.startswith(API_PREFIX):   # API pages show Python values and signatures
        problems.extend(dump_problems(page.evaluate(_VISIBLE_PROSE) + "\n"
                                      + measures["outputs"], measures["dataframes"]))
    problems.extend(figure_problems(measures["figures"]))
    main_images = page.locator(_MAIN_IMAGES).count()
    if expected_images is not None and main_images != expected_images:
        problems.append(f"{main_images} images in the page, but its notebook made "
                        f"{expected_images} figures")
    text = page.locator("body").inner_text()
    for forbidden in forbidden_text:
        at = text.find(forbidden)
        if at >= 0:
            snippet = text[max(0, at - 40): at + 60].replace("\n", " ")
            problems.append(f"shows a machine path {forbidden!r}: ...{snippet}...")
    page.wait_for_load_state("networkidle", timeout=timeout_ms())
    if screenshot is not None:
        screenshot.parent.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(screenshot), full_page=True, timeout=timeout_ms())
    return PageReport(name, tuple(f"{name}: {p}" for p in problems), main_images, screenshot,
                      int(measures["height"]), tuple(measures["figures"]))


def alt_text_problem(alt: str | None, src: str = "") -> str | None:
    """Why an image's alt text says nothing (``None`` when it is meaningful).

    Missing or empty alt, an alt that is a file name or the image's own address (Sphinx's
    default for notebook outputs), and an alt of fewer than :data:`MIN_ALT_WORDS` words.
    """
    if alt is None or not alt.strip():
        return "no alt text"
    text = alt.strip()
    if text == src or re.search(r"\.(png|svg|jpe?g|gif|webp)$", text, re.IGNORECASE):
        return f"alt is a file name: {text[:60]!r}"
    if len(text.split()) < MIN_ALT_WORDS:
        return f"alt of fewer than {MIN_ALT_WORDS} words: {text!r}"
    return None


def text_problems(text: str) -> list[str]:
    """Unrendered Markdown and placeholder text in a page's visible prose, one sentence each."""
    problems = []
    for pattern in RAW_MARKDOWN_PATTERNS:
        match = re.search(pattern, text, re.MULTILINE)
        if match:
            problems.append(f"shows unrendered Markdown: {_snippet(text, match.start())}")
    for pattern in PLACEHOLDER_PATTERNS:
        match = re.search(pattern, text, re.IGNORECASE)
        if match:
            problems.append(f"shows placeholder text: {_snippet(text, match.start())}")
    return problems


def dump_problems(text: str, dataframes: int = 0) -> list[str]:
    """Pandas and Python dumps in a page's text (see :data:`DUMP_PATTERNS`), one sentence
    each, and raw pandas tables (``<table class="dataframe">``) when ``dataframes`` > 0."""
    problems = []
    for pattern, what in DUMP_PATTERNS:
        match = re.search(pattern, text)
        if match:
            problems.append(f"shows {what}: {_snippet(text, match.start())}")
    if dataframes:
        problems.append(f"shows {dataframes} raw pandas table(s) (table.dataframe): show it "
                        "through trailblazer.publish.frames.show_frame")
    return problems


def figure_problems(figures: Iterable[Mapping]) -> list[str]:
    """Figures shown too small to read: below :data:`FIGURE_MIN_FRACTION` of their pixel
    width and narrower than :data:`FIGURE_MIN_WIDTH_PX`."""
    problems = []
    for fig in figures:
        natural, shown = fig.get("natural") or 0, fig.get("shown") or 0
        if natural and shown < FIGURE_MIN_FRACTION * natural and shown < FIGURE_MIN_WIDTH_PX:
            problems.append(f"figure shown {shown} px wide, {shown / natural:.0%} of its "
                            f"{natural} px: {fig.get('src', '')[:80]}")
    return problems


def width_problems(widths: Mapping) -> list[str]:
    """Horizontal overflow of the page and of code blocks, tables and figures in it."""
    problems = []
    if widths["page"] > widths["window"] + 1:
        problems.append(f"page is {widths['page']} px wide in a {widths['window']} px window "
                        "(horizontal overflow)")
    for el in widths.get("wide", []):
        if el["scroll"] > el["client"] + 1 and el["client"] > 0:
            how = f"scrolls sideways ({el['scroll']} px of content in {el['client']} px)"
        else:
            how = f"ends at {el['right']} px, beyond the column's {el['limit']} px"
        problems.append(f"{el['tag']} {how}: {el['text'][:60]!r}")
    return problems


def _snippet(text: str, at: int) -> str:
    return "..." + text[max(0, at - 30): at + 70].replace("\n", " / ") + "..."


def check_search(page, server: StaticServer, term: str) -> list[str]:
    """Search the book for ``term`` on its own search page; return problems (none if found).

    Sphinx's search runs in the page from ``searchindex.js``, so this works offline.
    """
    watcher = _Watcher(page, server.origin)
    page.goto(server.url(f"search.html?q={term}"), wait_until="load", timeout=timeout_ms())
    hits = page.locator("#search-results ul.search li")
    try:
        hits.first.wait_for(state="attached", timeout=timeout_ms())
    except Exception:  # Playwright's TimeoutError; the message below says what failed
        status = page.locator("#search-results").inner_text(timeout=1000) \
            if page.locator("#search-results").count() else "no #search-results element"
        watcher.problems.append(f"no results for {term!r}: {status.strip()[:200]}")
    page.wait_for_load_state("networkidle", timeout=timeout_ms())
    return [f"search: {p}" for p in watcher.problems]


def check_book(html_dir: Path, pages: Iterable[str], *,
               expected_images: Mapping[str, int] | None = None,
               screenshot_dir: Path | None = None, search_term: str | None = "Newtonian",
               forbidden_text: Iterable[str] = MACHINE_PATHS,
               browser=None) -> tuple[list[str], list[PageReport]]:
    """Open every page of a built book in headless Chromium and list what is wrong.

    Parameters
    ----------
    html_dir : pathlib.Path
        The built HTML (``index.html``, ``search.html``, ``searchindex.js``, ...).
    pages : iterable of str
        Document names to open (see :func:`toc_pages`); ``<name>.html`` each.
    expected_images : mapping, optional
        Document name -> the number of images its main content must show (see
        :func:`expected_image_counts`); pages not in the mapping are not counted.
    screenshot_dir : pathlib.Path, optional
        Write a full-page screenshot ``<name>.png`` (``/`` becomes ``__``) of every page here.
    search_term : str or None
        Word the search page must find; ``None`` skips the search check.
    forbidden_text : iterable of str
        Strings no page may show (see :func:`check_page`).
    browser : playwright.sync_api.Browser, optional
        A launched browser to reuse; by default Chromium is started and stopped here.

    Returns
    -------
    problems : list of str
        One sentence per problem, each starting with the page's name; empty when fine.
    reports : list of PageReport
        One per page, in the order given.
    """
    html_dir = Path(html_dir)
    pages = list(pages)
    expected_images = dict(expected_images or {})
    forbidden_text = tuple(forbidden_text)
    problems: list[str] = []
    reports: list[PageReport] = []
    missing = [name for name in pages if not (html_dir / f"{name}.html").is_file()]
    problems += [f"{name}: {name}.html is not in the build" for name in missing]

    def run(browser_):
        context = browser_.new_context(viewport={"width": 1280, "height": 900})
        try:
            with StaticServer(html_dir) as server:
                for name in pages:
                    if name in missing:
                        continue
                    expected = expected_images.get(name)
                    shot = None
                    if screenshot_dir is not None:
                        shot = Path(screenshot_dir) / f"{name.replace('/', '__')}.png"
                    page = context.new_page()
                    try:
                        report = check_page(page, server.url(f"{name}.html"), name,
                                            expected_images=expected, screenshot=shot,
                                            origin=server.origin,
                                            forbidden_text=forbidden_text)
                    finally:
                        page.close()
                    reports.append(report)
                    problems.extend(report.problems)
                if search_term:
                    page = context.new_page()
                    try:
                        problems.extend(check_search(page, server, search_term))
                    finally:
                        page.close()
        finally:
            context.close()

    if browser is not None:
        run(browser)
    else:
        from playwright.sync_api import sync_playwright

        with sync_playwright() as playwright:
            launched = launch_chromium(playwright)
            try:
                run(launched)
            finally:
                launched.close()
    return problems, reports
