"""The whole book as one PDF: jupyter-book's single-page HTML, printed by Chromium.

``python tests/support/pdf.py BUILD_DIR OUT.pdf`` (``python3 tasks.py pdf`` runs it) builds
``BUILD_DIR/book_src`` (the sources of the last ``python -m trailblazer build``, with its
executed notebooks) with the ``singlehtml`` builder into ``BUILD_DIR/singlehtml``, serves it
on 127.0.0.1, adds the print style ``book/_print/trailblazer-print.css``, waits for the
images and the math, and prints it through Playwright with Debian's Chromium: Letter pages,
page numbers in the footer. Every wait is on the page's own readiness (images decoded,
MathJax done, no network activity), with limits scaled by ``TRAILBLAZER_TIMEOUT_SCALE``
(see ``support.browser.timeout_ms``). Nothing leaves the machine (the page's requests are checked as
in the browser test). Prints the page count.

The PDF is the book to read: its table of contents leaves out the part "API reference"
(:data:`PDF_LEFT_OUT`, two hundred pages of signatures), which stays in the HTML book.

Chromium's print was kept over Sphinx's LaTeX builder: the LaTeX build drops the pasted
HTML tables (Table I, the assumptions) and the raw-HTML links, and needs a TeX installation
of several hundred megabytes.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from support.browser import (  # noqa: E402  (the script sets its own import path)
    StaticServer,
    _Watcher,
    find_chromium,
    launch_chromium,
    timeout_ms,
)

ROOT = HERE.parent.parent
#: Parts of the HTML book's table of contents the PDF leaves out, by caption.
PDF_LEFT_OUT = ("API reference",)
PRINT_CSS = ROOT / "book" / "_print" / "trailblazer-print.css"

_READY = """
async () => {
  for (const img of Array.from(document.images)) { img.loading = "eager"; }
  await Promise.all(Array.from(document.images).map(img => img.complete ? null :
    new Promise(done => { img.addEventListener("load", done, {once: true});
                          img.addEventListener("error", done, {once: true}); })));
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
  }
  return document.images.length;
}
"""

FOOTER = ('<div style="width:100%; font-size:8pt; font-family:serif; text-align:center;">'
          '<span class="pageNumber"></span></div>')
HEADER = ('<div style="width:100%; font-size:7pt; font-family:serif; color:#444; '
          'padding:0 0.8in; text-align:right;">NASA TN D-2786, reproduced</div>')


def build_single_html(build_dir: Path) -> Path:
    """Build ``build_dir/book_src`` as one HTML page; return the page's path."""
    src = build_dir / "book_src"
    if not (src / "_toc.yml").is_file():
        raise SystemExit(f"no book sources in {src}: run `python -m trailblazer build` first")
    out = build_dir / "jb_single"
    if out.exists():
        shutil.rmtree(out)
    toc = pdf_toc(src / "_toc.yml", build_dir / "pdf_toc.yml")
    command = [sys.executable, "-c", "import sys; from jupyter_book.cli.main import main;"
               " sys.argv[0] = 'jupyter-book'; sys.exit(main())", "build", str(src),
               "--builder", "singlehtml", "--path-output", str(out), "--toc", str(toc),
               "-n", "--keep-going", "--quiet"]
    result = subprocess.run(command, capture_output=True, text=True)
    (build_dir / "singlehtml.log").write_text(result.stdout + result.stderr)
    if result.returncode != 0:
        raise SystemExit(f"singlehtml build failed (log: {build_dir / 'singlehtml.log'})")
    html = build_dir / "singlehtml"
    if html.exists():
        shutil.rmtree(html)
    shutil.copytree(out / "_build" / "singlehtml", html)
    root_doc = next(line.split(":", 1)[1].strip() for line in
                    (src / "_toc.yml").read_text().splitlines() if line.startswith("root:"))
    return html / f"{root_doc}.html"


def pdf_toc(toc_path: Path, out_path: Path) -> Path:
    """Write the book's table of contents without the :data:`PDF_LEFT_OUT` parts."""
    import yaml

    toc = yaml.safe_load(toc_path.read_text())
    toc["parts"] = [p for p in toc.get("parts", []) if p.get("caption") not in PDF_LEFT_OUT]
    out_path.write_text(yaml.safe_dump(toc, sort_keys=False))
    return out_path


def print_pdf(page_path: Path, pdf_path: Path) -> list[str]:
    """Print one HTML page to ``pdf_path``; return the problems seen while loading it."""
    from playwright.sync_api import sync_playwright

    executable = find_chromium()
    if executable is None:
        raise SystemExit("no Chromium at /usr/bin/chromium: install Debian's chromium package")
    with sync_playwright() as playwright:
        browser = launch_chromium(playwright, executable)
        try:
            with StaticServer(page_path.parent) as server:
                page = browser.new_page()
                watcher = _Watcher(page, server.origin)
                page.set_default_timeout(timeout_ms(240.0))
                page.goto(server.url(page_path.name), wait_until="load",
                          timeout=timeout_ms(240.0))
                page.add_style_tag(content=PRINT_CSS.read_text())
                page.evaluate(_READY)
                page.wait_for_load_state("networkidle", timeout=timeout_ms())
                page.emulate_media(media="print")
                pdf_path.parent.mkdir(parents=True, exist_ok=True)
                page.pdf(path=str(pdf_path), format="Letter", print_background=True,
                         display_header_footer=True, header_template=HEADER,
                         footer_template=FOOTER, prefer_css_page_size=True,
                         margin={"top": "0.8in", "bottom": "0.85in", "left": "0.8in",
                                 "right": "0.8in"})
                # the single-page build has no search index; its search box is not printed
                return [p for p in watcher.problems if "searchindex.js" not in p]
        finally:
            browser.close()


def page_count(pdf_path: Path) -> int:
    """Number of pages of a PDF (pypdf)."""
    from pypdf import PdfReader

    return len(PdfReader(str(pdf_path)).pages)


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__)
        return 2
    build_dir, pdf_path = Path(argv[0]).resolve(), Path(argv[1]).resolve()
    page = build_single_html(build_dir)
    problems = print_pdf(page, pdf_path)
    for problem in problems:
        print(f"warning: {problem}", file=sys.stderr)
    print(f"{pdf_path}: {page_count(pdf_path)} pages")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
