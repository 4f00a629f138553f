"""How to cite the book, generated from the repository's ``CITATION.cff``.

The book's "How to cite" page is made from the same file that citation tools (GitHub,
Zenodo, ``cffconvert``) read, so the two cannot drift apart. Only the keys this project's
file uses are rendered: ``title``, ``authors`` (``name`` or ``family-names`` /
``given-names`` / ``name-suffix``), ``version``, ``license``, ``message`` and the first
``references`` entry (the note itself). The format is the Citation File Format 1.2.0
(https://citation-file-format.github.io).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["read_citation", "author_names", "citation_text", "note_citation_text", "bibtex"]


def read_citation(path: Path | str) -> dict:
    """Read a ``CITATION.cff`` file (YAML) into a mapping.

    Raises
    ------
    ValueError
        When the file is not a mapping or lacks ``title`` or ``authors``.
    """
    import yaml

    path = Path(path)
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    if not isinstance(data, dict):
        raise ValueError(f"{path}: a CITATION.cff must be a YAML mapping, got "
                         f"{type(data).__name__}")
    missing = [key for key in ("title", "authors") if not data.get(key)]
    if missing:
        raise ValueError(f"{path}: CITATION.cff lacks {missing} (required: title, authors)")
    return data


def _person(author: dict) -> str:
    if author.get("name"):
        return str(author["name"])
    given = author.get("given-names", "")
    initials = " ".join(f"{part[0]}." for part in str(given).replace(".", " ").split()
                        if part and part[0].isalpha())
    name = ", ".join(p for p in (str(author.get("family-names", "")), initials) if p)
    suffix = author.get("name-suffix")
    return f"{name}, {suffix}" if suffix else name


def author_names(authors: list) -> str:
    """Authors as a citation prints them.

    ``Schippell, H. R., Neal, L., Jr. and Marcum, D. C., Jr.``; a ``name`` (an entity) as given.
    """
    names = [_person(a) for a in authors]
    if len(names) <= 1:
        return "".join(names)
    return ", ".join(names[:-1]) + " and " + names[-1]


def citation_text(cff: dict, year: int | str | None = None) -> str:
    """One-line citation of the work itself: authors (year). *Title* (version). Licence."""
    year = year or cff.get("date-released", "")
    year = str(year)[:4]
    text = author_names(cff["authors"])
    text += f" ({year}). " if year else ". "
    text += f"{cff['title']}"
    if cff.get("version"):
        text += f", version {cff['version']}"
    text += "."
    if cff.get("repository-code"):
        text += f" {cff['repository-code']}"
    return text


def note_citation_text(cff: dict) -> str:
    """Citation of the first ``references`` entry (the note this project reproduces); empty
    when the file gives none."""
    refs = cff.get("references") or []
    if not refs:
        return ""
    ref = refs[0]
    text = author_names(ref.get("authors", []))
    if ref.get("year"):
        text += f" ({ref['year']})"
    text += f". {' '.join(str(ref.get('title', '')).split())}."
    institution = (ref.get("institution") or {}).get("name")
    number = ref.get("number")
    text += "".join(f" {part}." for part in (number, institution) if part)
    return text


def bibtex(cff: dict, key: str = "trailblazer") -> str:
    """A BibTeX ``@misc`` entry for the work (author, title, version, note on the licence)."""
    fields = {"author": " and ".join("{" + _person(a) + "}" if a.get("name") else _person(a)
                                     for a in cff["authors"]),
              "title": "{" + str(cff["title"]) + "}"}
    if cff.get("version"):
        fields["version"] = str(cff["version"])
    if cff.get("date-released"):
        fields["year"] = str(cff["date-released"])[:4]
    if cff.get("repository-code"):
        fields["url"] = str(cff["repository-code"])
    if cff.get("license"):
        fields["note"] = f"Code {cff['license']}; text and figures CC BY 4.0"
    body = ",\n".join(f"  {name} = {{{value}}}" for name, value in fields.items())
    return f"@misc{{{key},\n{body}\n}}"
