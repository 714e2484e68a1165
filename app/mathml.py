"""LaTeX formulas as MathML Core, converted on the server (``latex2mathml``) so that the browser
draws them natively, without MathJax.

The converter copies ``\\text{...}`` verbatim and turns ``\\href`` into an attribute, so its
output is parsed and written out again from an allowlist of MathML elements and attributes:
what reaches the page is markup generated here, with every character of text escaped.
"""

from __future__ import annotations

import functools
import re
import xml.etree.ElementTree as ET

from latex2mathml.converter import convert

NAMESPACE = "{http://www.w3.org/1998/Math/MathML}"
ELEMENTS = frozenset(
    "math mrow mi mn mo mtext mspace msub msup msubsup mfrac msqrt mroot mover munder "
    "munderover mtable mtr mtd mstyle mpadded mphantom".split()
)
ATTRIBUTES = frozenset(
    "display mathvariant stretchy accent accentunder width height depth fence separator "
    "lspace rspace movablelimits minsize maxsize symmetric largeop form columnalign "
    "rowspacing columnspacing columnlines displaystyle scriptlevel linethickness".split()
)
#: Characters that LaTeX reads as commands or grouping, and those that would be markup.
_TEX_SPECIAL = re.compile(r"[\\{}$#^_%~&<>*]")


def tex_text(text: object) -> str:
    r"""``text`` (a user's value) as a LaTeX ``\text{}`` that draws its characters literally:
    LaTeX's special characters and the markup characters ``<>&`` become XML character
    references, which the converter copies and the allowlist writes out as escaped text."""
    words = " ".join(str(text).split())  # no line breaks: a blank line would end the HTML block
    escaped = _TEX_SPECIAL.sub(lambda match: f"&#{ord(match.group())};", words)
    return rf"\text{{{escaped}}}"


def _clean(element: ET.Element) -> ET.Element:
    """A copy of ``element`` without namespace, holding allowlisted elements and attributes
    only (ValueError otherwise)."""
    tag = element.tag.removeprefix(NAMESPACE)
    if tag not in ELEMENTS:
        raise ValueError(f"MathML element {tag!r} is not allowed")
    unknown = set(element.attrib) - ATTRIBUTES
    if unknown:
        raise ValueError(f"MathML attributes {sorted(unknown)} are not allowed")
    copy = ET.Element(tag, dict(element.attrib))
    copy.text, copy.tail = element.text, element.tail
    copy.extend(_clean(child) for child in element)
    return copy


@functools.lru_cache(maxsize=512)
def to_mathml(tex: str, display: bool = False) -> str | None:
    """``tex`` as a ``<math>`` element (a line break after its opening tag, so that Markdown
    takes it as one raw HTML block), or None where it does not convert to allowlisted MathML."""
    try:
        markup = convert(tex, display="block" if display else "inline")
        tree = _clean(ET.fromstring(markup))
    except Exception:  # noqa: BLE001  (latex2mathml raises many types on malformed LaTeX)
        return None
    text = ET.tostring(tree, encoding="unicode", short_empty_elements=False)
    opening, rest = text.split(">", 1)
    return f"{opening}>\n{rest}"
