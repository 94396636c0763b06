"""Reading a kestrel job (the XML Pyomo's NEOS client submits) as data only.

Input: the job XML (``<document>`` with ``category``, ``solver``, ``inputType``,
``solver_options`` and ``<nlfile><base64>`` holding the gzip-compressed ``.nl``), the
names of the solvers the server offers and the largest ``.nl`` size accepted.
Output: a :class:`JobSpec` (solver name from the offered list, validated ``key=value``
option words, the ``.nl`` bytes) or a :class:`JobError` whose message names the field and
the fix.  Nothing in the XML is executed or used as a path: documents with a DTD or
entities are refused, the solver name must be one offered, and an option word must be
``name=value`` with a plain name and a value of letters, digits and ``_ . + -`` (no
quotes, spaces or slashes); options that name files are refused.
"""
from __future__ import annotations

import base64
import binascii
import re
import shlex
import xml.etree.ElementTree as ET
import zlib
from dataclasses import dataclass

_WORD = re.compile(r"[A-Za-z][A-Za-z0-9_.]*=[A-Za-z0-9_.+-]+\Z")
_FILE_OPTION = re.compile(r"file|dir|path", re.IGNORECASE)


class JobError(ValueError):
    """The job cannot be run; the message becomes the job's final result."""


@dataclass(frozen=True)
class JobSpec:
    """A validated job: solver program, option words and the ``.nl`` file contents."""

    solver: str
    words: tuple[str, ...]
    nl: bytes
    email: str


def _show(text: str, limit: int = 60) -> str:
    """``text`` quoted and shortened for an error message."""
    return repr(text if len(text) <= limit else text[:limit] + "...")


def _field(root: ET.Element, name: str, required: bool = True) -> str:
    """The stripped text of ``<name>``; a required field that is missing is an error."""
    node = root.find(name)
    if node is None or node.text is None or not node.text.strip():
        if required:
            raise JobError(f"job XML: <{name}> is missing or empty (fix: submit with Pyomo's "
                           "NEOS client or give the field)")
        return ""
    return node.text.strip()


def _document(xml: str) -> ET.Element:
    """Parse the job XML; DTDs and entity declarations are refused before parsing."""
    if "<!DOCTYPE" in xml or "<!ENTITY" in xml:
        raise JobError("job XML: DTDs and entity declarations are not accepted")
    try:
        root = ET.fromstring(xml.strip())
    except ET.ParseError as err:
        raise JobError(f"job XML is malformed: {err}") from None
    if root.tag != "document":
        raise JobError(f"job XML: the root element is <{root.tag}>, expected <document>")
    return root


def _solver(root: ET.Element, offered: list[str]) -> str:
    """The offered solver named in ``<solver>`` (case-insensitive)."""
    name = _field(root, "solver")
    match = next((s for s in offered if s.lower() == name.lower()), None)
    if match is None:
        raise JobError(f"job XML: <solver> {_show(name)} is not offered here "
                       f"(fix: one of {', '.join(offered)})")
    return match


def _nl(root: ET.Element, max_bytes: int) -> bytes:
    """The ``.nl`` file: base64, then gzip, at most ``max_bytes`` once decompressed."""
    node = root.find("nlfile/base64")
    if node is None or not (node.text or "").strip():
        raise JobError("job XML: <nlfile><base64> is missing or empty")
    try:
        packed = base64.b64decode("".join(node.text.split()), validate=True)
    except (binascii.Error, ValueError):
        raise JobError("job XML: <nlfile> is not valid base64") from None
    inflater = zlib.decompressobj(16 + zlib.MAX_WBITS)
    try:
        nl = inflater.decompress(packed, max_bytes + 1)
    except zlib.error as err:
        raise JobError(f"job XML: <nlfile> is not gzip data ({err})") from None
    if len(nl) > max_bytes:
        raise JobError(f"job too large: the .nl file exceeds the limit of {max_bytes} bytes")
    if not inflater.eof:
        raise JobError("job XML: <nlfile> holds truncated gzip data")
    if not nl.startswith(b"g"):
        raise JobError("job XML: <nlfile> is not a text-format .nl file (write it with "
                       "Pyomo's NL writer; binary .nl is not supported)")
    return nl


def option_words(text: str, solver: str) -> tuple[str, ...]:
    """The validated ``key=value`` words of the ``<solver>_options:`` line of ``text``."""
    prefix = f"{solver.lower()}_options:"
    lines = [ln.strip() for ln in text.splitlines() if ln.strip().lower().startswith(prefix)]
    try:
        words = [w for ln in lines for w in shlex.split(ln[len(prefix):])]
    except ValueError as err:
        raise JobError(f"job XML: <solver_options> for {solver}: {err}") from None
    for word in words:
        if not _WORD.match(word):
            raise JobError(f"job XML: option {_show(word)} refused (fix: key=value, the value "
                           "made of letters, digits and _ . + - only)")
        if _FILE_OPTION.search(word.split("=", 1)[0]):
            raise JobError(f"job XML: option {_show(word)} refused: options naming files "
                           "are not accepted by this server")
    return tuple(words)


def parse_job(xml: str, offered: list[str], max_nl_bytes: int) -> JobSpec:
    """Validate a kestrel job; raise :class:`JobError` naming the field and the fix."""
    root = _document(xml)
    category = _field(root, "category")
    if category.lower() != "kestrel":
        raise JobError(f"job XML: <category> is {_show(category)}; this server runs "
                       "'kestrel' (AMPL .nl) jobs only")
    input_type = _field(root, "inputType", required=False)
    if input_type and input_type.upper() != "AMPL":
        raise JobError(f"job XML: <inputType> is {_show(input_type)}; only AMPL is accepted")
    solver = _solver(root, offered)
    words = option_words(_field(root, "solver_options", required=False), solver)
    return JobSpec(solver=solver, words=words, nl=_nl(root, max_nl_bytes),
                   email=_field(root, "email", required=False))
