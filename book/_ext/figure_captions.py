"""Notebook figures as real figures: alt text and a caption from the caption that follows.

Every figure a notebook exports with ``trailblazer.publish.export.save_figure`` is shown as
an image output followed by its caption paragraph (``**fig05.** Normal-force coefficient
... *Made by ...*``). This extension turns each such pair into one figure: the image gets
the caption's first sentence group as alt text ("Fig. 5. Normal-force coefficient ..."),
links to the figure's SVG (open it to enlarge), and the paragraph becomes the figure's
caption. Images without such a caption are left as they are (the browser test reports
images without meaningful alt text).
"""

from __future__ import annotations

import re

from docutils import nodes

_FIGURE_ID = re.compile(r"^(?P<id>[a-z0-9_]+)\.$")
_NOTE_FIGURE = re.compile(r"^fig(?P<number>\d\d)(?P<panel>[a-z]?)$")


def figure_label(figure_id: str) -> str:
    """``fig05`` -> ``Fig. 5``, ``fig04a`` -> ``Fig. 4(a)``, ``table1`` -> ``Table I``; other
    ids unchanged."""
    if figure_id == "table1":
        return "Table I"
    match = _NOTE_FIGURE.match(figure_id)
    if not match:
        return figure_id
    panel = f"({match['panel']})" if match["panel"] else ""
    return f"Fig. {int(match['number'])}{panel}"


def _caption_of(paragraph) -> tuple[str, str] | None:
    """(figure id, caption text without the provenance line) of a save_figure caption."""
    if not isinstance(paragraph, nodes.paragraph):
        return None
    first = next((c for c in paragraph.children
                  if not (isinstance(c, nodes.Text) and not c.astext().strip())), None)
    if not isinstance(first, nodes.strong):
        return None
    match = _FIGURE_ID.match(first.astext().strip())
    if not match:
        return None
    parts = []
    for child in paragraph.children[paragraph.index(first) + 1:]:
        if isinstance(child, nodes.raw):
            continue  # the line break before the provenance line
        text = child.astext()
        if "Made by" in text:
            parts.append(text.split("Made by", 1)[0])
            break
        parts.append(text)
    text = "".join(parts).replace("\\", " ")
    return match["id"], " ".join(text.split())


def _figures_from_captions(app, doctree, docname=None) -> None:
    for image in list(doctree.findall(nodes.image)):
        parent = image.parent
        if parent is None or isinstance(parent, (nodes.figure, nodes.reference)):
            continue
        index = parent.index(image)
        if index + 1 >= len(parent.children):
            continue
        paragraph = parent.children[index + 1]
        found = _caption_of(paragraph)
        if found is None:
            continue
        figure_id, text = found
        label = figure_label(figure_id)
        image["alt"] = f"{label}. {text}" if label != figure_id else f"{figure_id}: {text}"
        link = nodes.reference("", "", refuri=f"../figures/{figure_id}.svg",
                               classes=["tb-figure-link"])
        figure = nodes.figure("", classes=["tb-figure"], ids=[f"figure-{figure_id}"])
        parent.replace(image, figure)
        parent.remove(paragraph)
        link += image
        figure += link
        children = list(paragraph.children)
        if label != figure_id:
            first = next(i for i, c in enumerate(children) if isinstance(c, nodes.strong))
            children[first] = nodes.strong("", f"{label}.")
        figure += nodes.caption("", "", *children)


def _no_sphinx_figure_numbers(app, config) -> None:
    """Keep ``numfig`` off: the captions carry the note's own numbers ("Figure 5.").

    sphinx-jupyterbook-latex switches ``numfig`` on for every builder at ``config-inited``;
    this runs after it.
    """
    config.numfig = False


def setup(app):
    app.connect("config-inited", _no_sphinx_figure_numbers, priority=900)
    # after myst-nb has chosen the output representation (a post-transform)
    app.connect("doctree-resolved", _figures_from_captions)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

