"""Build a few MyST pages with the book's autodoc settings, without the notebooks.

The book's API pages (``book/api/*.md``) are built by jupyter-book with warnings as errors
and nitpicky references (``-W -n``, ``trailblazer.publish.pipeline.build_book``). Checking
them that way needs a whole book build; this builds just the given pages with plain
``sphinx-build -W -n`` and the autodoc, napoleon and MyST settings read from
``book/_config.yml``, in seconds, so a test can show a stale reference failing.

Usage: ``python tests/support/sphinx_pages.py OUT_DIR PAGE.md [PAGE.md ...]`` builds the pages
into ``OUT_DIR`` and exits with sphinx-build's status (its warnings on stderr).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "book" / "_config.yml"

#: Prefixes of the book's Sphinx settings that concern the API pages.
_API_SETTINGS = ("autodoc_", "napoleon_", "nitpick_")


def sphinx_conf() -> str:
    """The text of a ``conf.py`` with the book's API-page settings (from ``_config.yml``)."""
    book = yaml.safe_load(CONFIG.read_text())
    sphinx = book["sphinx"]
    extensions = ["myst_parser"] + [e for e in sphinx["extra_extensions"]
                                    if e.startswith("sphinx.ext.")]
    settings = {k: v for k, v in sphinx["config"].items() if k.startswith(_API_SETTINGS)}
    myst = book["parse"]["myst_enable_extensions"]
    lines = [f"extensions = {extensions!r}", f"myst_enable_extensions = {myst!r}",
             "nitpicky = True", "project = 'trailblazer API pages'"]
    lines += [f"{k} = {v!r}" for k, v in sorted(settings.items())]
    return "\n".join(lines) + "\n"


def build_pages(pages: dict[str, str], out_dir: Path) -> subprocess.CompletedProcess:
    """Build ``{name: MyST text}`` pages with ``sphinx-build -W -n``; return the process.

    An ``index`` page listing the others in a hidden toctree is added unless given.
    """
    src = Path(out_dir) / "src"
    if src.exists():
        shutil.rmtree(src)
    src.mkdir(parents=True)
    (src / "conf.py").write_text(sphinx_conf())
    if "index" not in pages:
        toc = "\n".join(sorted(pages))
        pages = {**pages, "index": f"# Pages\n\n```{{toctree}}\n:hidden:\n\n{toc}\n```\n"}
    for name, text in pages.items():
        path = src / f"{name}.md"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    command = [sys.executable, "-m", "sphinx", "-W", "-n", "--keep-going", "-q", "-b", "html",
               str(src), str(Path(out_dir) / "html")]
    return subprocess.run(command, cwd=ROOT, capture_output=True, text=True)


def main(argv: list[str]) -> int:
    out_dir, *names = argv
    pages = {Path(n).stem: Path(n).read_text() for n in names}
    result = build_pages(pages, Path(out_dir))
    sys.stderr.write(result.stderr)
    return result.returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
