"""MkDocs hook: Sphinx-style roles in docstrings as code, linked where the target exists.

The docstrings name other objects with Sphinx roles (``:func:`chutedyn.linear.analysis.analyze```),
which Markdown shows as the role's text followed by a code span. This hook rewrites each
into the code span alone, wrapped in an optional cross-reference: the autorefs plugin turns
it into a link when the object is documented on the site and leaves plain code otherwise.
A relative or unqualified target (``.kinematics``, ``linear_analysis``) is looked up in
the module that the page documents (its first ``::: module`` directive).

On the other pages, a code span that is a full ``chutedyn`` path (``chutedyn.core.pivot``,
the equation map's functions) becomes an optional cross-reference as well, and so do the
short names after it in the same table cell (``b3_in_n`` after
``chutedyn.core.kinematics.b1_in_n``: ``chutedyn.core.kinematics.b3_in_n``).
"""

from __future__ import annotations

import html
import re

ROLE = re.compile(r":(?:py:)?(?:func|class|mod|data|meth|attr|exc|obj|const):"
                  r"<code>(?P<target>[^<]+)</code>")
PATH = re.compile(r"<code>(?P<target>chutedyn(?:\.\w+)+)</code>")
CELL = re.compile(r"<td>(?P<cell>.*?)</td>", re.S)
SHORT = re.compile(r"<code>(?P<name>[A-Za-z_]\w*(?:\.\w+)?)</code>")
DIRECTIVE = re.compile(r"^::: +(?P<module>[\w.]+)", re.MULTILINE)

#: The module each API page documents, by page source path.
_PAGE_MODULE: dict[str, str] = {}


def _target(text: str, module: str | None) -> str | None:
    """The full path ``text`` names from ``module``'s page, or None outside chutedyn."""
    if text.startswith("chutedyn.") or text == "chutedyn":
        return text
    if module is None or not re.fullmatch(r"\.?\w+(\.\w+)*", text):
        return None
    return f"{module}.{text.lstrip('.')}"


def on_page_markdown(markdown: str, page, **kwargs) -> str:
    """Remember the module an API page documents."""
    found = DIRECTIVE.search(markdown)
    if found:
        _PAGE_MODULE[page.file.src_uri] = found["module"]
    return markdown


def on_page_content(html_text: str, page, **kwargs) -> str:
    """Rewrite the roles of one page's HTML."""
    module = _PAGE_MODULE.get(page.file.src_uri)

    def replace(match: re.Match) -> str:
        text = html.unescape(match["target"]).strip()
        short = text.startswith("~")
        text = text.lstrip("~")
        shown = text.rsplit(".", 1)[-1] if short else text.lstrip(".")
        code = f"<code>{html.escape(shown)}</code>"
        target = _target(text, module)
        if target is None:
            return code
        return f'<autoref identifier="{html.escape(target)}" optional>{code}</autoref>'

    html_text = ROLE.sub(replace, html_text)
    if page.file.src_uri.startswith("api/"):
        return html_text

    def link(match: re.Match) -> str:
        before = html_text[:match.start()]
        if before.rfind("<a ") > before.rfind("</a>") or before.endswith("<pre>"):
            return match[0]  # already a link, or a code block
        return f'<autoref identifier="{match["target"]}" optional>{match[0]}</autoref>'

    html_text = PATH.sub(link, html_text)
    return CELL.sub(_link_short_names, html_text)


def _link_short_names(match: re.Match) -> str:
    """In one table cell, link the short names that follow a full path, from its module
    (``name``) or its package (``module.name``)."""
    cell = match["cell"]
    full = PATH.search(cell)
    if full is None:
        return match[0]
    module = full["target"].rsplit(".", 1)[0]
    package = module.rsplit(".", 1)[0]

    def link(m: re.Match) -> str:
        if m["name"].startswith("chutedyn"):
            return m[0]
        base = package if "." in m["name"] else module
        return f'<autoref identifier="{base}.{m["name"]}" optional>{m[0]}</autoref>'

    return f"<td>{cell[:full.end()]}{SHORT.sub(link, cell[full.end():])}</td>"
