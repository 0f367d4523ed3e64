"""Reading one XML document of the SSP standard (an ``.ssd`` or ``.ssv``): its root element,
or an :class:`InputError` of one line naming the document and what is wrong with it (empty,
not well-formed, another root element)."""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree

from ..errors import InputError


def document_root(text: str | bytes, where: str, kind: str, tag: str, shown: str) -> ElementTree.Element:
    """The root of ``text``, which must be a ``kind`` (e.g. "parameter set") whose root element
    is ``tag`` (namespace-qualified, shown as ``shown``); ``where`` names it in errors."""
    if not text.strip():
        raise InputError(f"{where}: the {kind} is empty")
    try:
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError as error:
        raise InputError(f"{where}: not a well-formed {kind} ({error})") from None
    if root.tag != tag:
        raise InputError(f"{where}: the root element is {root.tag!r}, not {shown}")
    return root
