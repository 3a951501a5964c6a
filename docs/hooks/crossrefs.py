"""MkDocs hook: Sphinx-style roles in docstrings as code, linked where the target exists.

The docstrings name other objects with Sphinx roles (``:func:`chutedyn.analysis.analyze```),
which Markdown shows as the role's text followed by a code span. This hook rewrites each
into the code span alone and, when the target is a full ``chutedyn`` path, into an
optional cross-reference that the autorefs plugin turns into a link if that object is
documented on the site (and leaves as plain code otherwise).
"""

from __future__ import annotations

import html
import re

ROLE = re.compile(r":(?:py:)?(?:func|class|mod|data|meth|attr|exc|obj|const):"
                  r"<code>(?P<target>[^<]+)</code>")


def _replace(match: re.Match) -> str:
    target = html.unescape(match["target"]).strip()
    short = target.startswith("~")
    target = target.lstrip("~")
    text = target.rsplit(".", 1)[-1] if short else target
    code = f"<code>{html.escape(text)}</code>"
    if re.fullmatch(r"chutedyn(\.\w+)+", target):
        return f'<autoref identifier="{target}" optional>{code}</autoref>'
    return code


def on_page_content(html_text: str, **kwargs) -> str:
    """Rewrite the roles of one page's HTML."""
    return ROLE.sub(_replace, html_text)
