"""Parse untrusted XML with the standard library, refusing what makes it dangerous.

DAVE-ML files start with ``<!DOCTYPE DAVEfunc PUBLIC ... "...DAVEfunc.dtd">``: an
*external* DTD reference, which expat never fetches, so it is harmless and allowed.
What is refused, before ElementTree sees the document: an internal DTD subset
(``<!DOCTYPE x [ ... ]>``), any ``<!ENTITY>`` declaration (general or parameter,
parsed or unparsed: the "billion laughs" and external-entity attacks need one), and
external entity references. The check runs expat itself over the bytes, so it holds
whatever the document's encoding. Namespaces are stripped from the returned tree
(``{http://daveml.org/2010/DAVEML}variableDef`` becomes ``variableDef``).

Examples
--------
>>> parse_xml(b"<a><b>1</b></a>").find("b").text
'1'
>>> parse_xml(b'<!DOCTYPE a [<!ENTITY x "y">]><a>&x;</a>')
Traceback (most recent call last):
...
rigidmotion.daveml.errors.DaveMLError: <input>: refusing an internal DTD subset in <!DOCTYPE a> ...
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import NoReturn
from xml.parsers import expat

from .errors import DaveMLError

__all__ = ["MAX_BYTES", "parse_xml"]

MAX_BYTES = 256 * 1024 * 1024
"""Largest document accepted (the F-16 aero model is 175 kB)."""


def _refuse(source: str, what: str) -> NoReturn:
    raise DaveMLError(f"{source}: refusing {what} (entity declarations are not allowed in DAVE-ML files)")


def _screen(data: bytes, source: str) -> None:
    """Run expat over ``data`` and raise on any DTD internal subset or entity declaration."""
    parser = expat.ParserCreate()

    def doctype(name: str, system_id: str | None, public_id: str | None, internal: int) -> None:
        if internal:
            _refuse(source, f"an internal DTD subset in <!DOCTYPE {name}>")

    def entity(name: str, *args: object) -> None:
        _refuse(source, f"the <!ENTITY {name}> declaration")

    def external(*args: object) -> NoReturn:
        _refuse(source, "an external entity reference")

    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = entity
    parser.UnparsedEntityDeclHandler = entity
    parser.ExternalEntityRefHandler = external
    try:
        parser.Parse(data, True)
    except expat.ExpatError as error:
        raise DaveMLError(f"{source}: not well-formed XML ({error})") from None


def parse_xml(data: bytes, source: str = "<input>") -> ET.Element:
    """Parse ``data`` safely and return the root element with namespaces stripped.

    Raises
    ------
    DaveMLError
        The document is too large, not well-formed, or declares entities or an
        internal DTD subset.
    """
    if len(data) > MAX_BYTES:
        raise DaveMLError(f"{source}: {len(data)} bytes is larger than the {MAX_BYTES} accepted")
    _screen(data, source)
    try:
        root = ET.fromstring(data)
    except ET.ParseError as error:  # pragma: no cover - expat accepted it above
        raise DaveMLError(f"{source}: not well-formed XML ({error})") from None
    for element in root.iter():
        if isinstance(element.tag, str) and "}" in element.tag:
            element.tag = element.tag.rsplit("}", 1)[1]
    return root
