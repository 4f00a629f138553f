"""The whole-book PDF (``python3 tasks.py pdf``): enough pages, every figure, searchable text.

Built from the session's fast build (or from the build directory in
``TRAILBLAZER_PDF_BUILD``) with ``tests/support/pdf.py``, the script ``tasks.py pdf`` runs,
and read back with pypdf, independently of the code that wrote it:

- every page of the table of contents starts on a new sheet, so the PDF has at least as
  many pages as the toc has pages, and a book of this length fits in a few hundred;
- every image the book shows (each PNG output of the executed notebooks and each figure a
  chapter embeds) is in the PDF at its own pixel size (Chromium embeds the PNG unscaled);
- the text is text, not pictures of it: words of the chapters, a Table I value at the
  note's printed precision and a glued number can be found in the extracted text.

Needs Debian's chromium (``python3 tasks.py test`` installs it); skipped, saying why,
without it.
"""

from __future__ import annotations

import base64
import io
import os
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from conftest import ROOT
from PIL import Image
from support import browser as tb


@pytest.fixture(scope="session")
def pdf_build(request) -> Path:
    override = os.environ.get("TRAILBLAZER_PDF_BUILD")
    if override:
        return Path(override)
    return request.getfixturevalue("fast_build")


@pytest.fixture(scope="session")
def book_pdf(pdf_build, tmp_path_factory):
    pytest.importorskip("playwright")
    pytest.importorskip("pypdf")
    if tb.find_chromium() is None:
        pytest.skip(f"no Chromium at {tb.CHROMIUM_PATH}; `python3 tasks.py test` installs it")
    # The script `python3 tasks.py pdf` runs, in its own process (the browser test's
    # Playwright session may be running in this one).
    out = tmp_path_factory.mktemp("pdf") / "trailblazer.pdf"
    result = subprocess.run([sys.executable, str(ROOT / "tests" / "support" / "pdf.py"),
                             str(pdf_build), str(out)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "warning" not in result.stderr, result.stderr
    assert f"{out}: " in result.stdout
    from pypdf import PdfReader

    return PdfReader(str(out))


def image_sizes(reader) -> set[tuple[int, int]]:
    """Pixel sizes of every image XObject of the PDF (also inside form XObjects)."""
    sizes = set()

    def walk(resources):
        xobjects = (resources or {}).get("/XObject")
        if not xobjects:
            return
        for obj in xobjects.get_object().values():
            obj = obj.get_object()
            if obj.get("/Subtype") == "/Image":
                sizes.add((int(obj["/Width"]), int(obj["/Height"])))
            elif obj.get("/Subtype") == "/Form":
                walk(obj.get("/Resources"))

    for page in reader.pages:
        walk(page.get("/Resources"))
    return sizes


def shown_images(build: Path) -> dict[str, tuple[int, int]]:
    """Every image the book shows: notebook PNG outputs and figures the chapters embed."""
    shown = {}
    for path in sorted((build / "notebooks").glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        for i, cell in enumerate(nb.cells):
            for j, output in enumerate(cell.get("outputs", [])):
                data = output.get("data", {})
                if "image/png" in data:
                    image = Image.open(io.BytesIO(base64.b64decode(data["image/png"])))
                    shown[f"{path.stem} cell {i} output {j}"] = image.size
    for page in sorted((build / "book_src").glob("*.md")):
        for name in re.findall(r"_extra/figures/([a-z0-9_]+\.png)", page.read_text()):
            shown[f"{page.name}: {name}"] = Image.open(build / "figures" / name).size
    return shown


def test_pdf_has_a_page_for_every_toc_page(book_pdf, pdf_build):
    pages = tb.toc_pages(pdf_build / "book_src" / "_toc.yml")
    assert len(pages) <= len(book_pdf.pages) <= 400, len(book_pdf.pages)


def test_every_figure_of_the_book_is_in_the_pdf(book_pdf, pdf_build):
    shown = shown_images(pdf_build)
    assert len(shown) >= 25
    sizes = image_sizes(book_pdf)
    missing = {name: size for name, size in shown.items() if size not in sizes}
    assert not missing, f"images of the book missing from the PDF: {missing}"


def test_pdf_text_is_searchable(book_pdf):
    text = " ".join(page.extract_text() or "" for page in book_pdf.pages)
    text = " ".join(text.split())
    for phrase in ("Newtonian", "Table I. Computer input data", "31.60", "Apparatus and tests",
                   "References", "Fisher"):
        assert phrase in text, f"{phrase!r} not found in the PDF's text"


def page_images(page) -> int:
    """Number of image XObjects a page draws (also inside its form XObjects)."""
    count = 0

    def walk(resources):
        nonlocal count
        xobjects = (resources or {}).get("/XObject")
        if not xobjects:
            return
        for obj in xobjects.get_object().values():
            obj = obj.get_object()
            if obj.get("/Subtype") == "/Image":
                count += 1
            elif obj.get("/Subtype") == "/Form":
                walk(obj.get("/Resources"))

    walk(page.get("/Resources"))
    return count


#: The start of a figure caption of the note's figures as the book prints them.
CAPTION = re.compile(r"(?m)^(?:Fig\.|Figure) (\d{1,2})(?:\([a-c]\))?\. ")


def test_every_note_figure_caption_shares_its_page_with_an_image(book_pdf):
    """A caption is never alone on a sheet: the page that holds "Fig. 5." (or "Figure 5.")
    at the start of a line also draws an image, the figure it belongs to."""
    alone = []
    for number, page in enumerate(book_pdf.pages, start=1):
        text = page.extract_text() or ""
        for match in CAPTION.finditer(text):
            if page_images(page) == 0:
                alone.append(f"p. {number}: {text[match.start():match.start() + 60]!r}")
    assert not alone, "captions printed on a page without their figure:\n" + "\n".join(alone)
