"""Pyomo's own NEOS client (``pyomo.neos``), pointed at NEOS or at a ``pyamplify neos-serve``.

Inputs (environment): ``NEOS_EMAIL`` (required by NEOS and by Pyomo's client),
``PYAMPLIFY_NEOS_URL`` (default: Pyomo's NEOS address, https://neos-server.org:3333),
``PYAMPLIFY_NEOS_TOKEN`` (the token of a ``pyamplify neos-serve`` server; sent as the
password of HTTP basic authentication, which Pyomo's XML-RPC transport takes from the URL).
Outputs: :func:`configure` sets ``pyomo.neos.kestrel.NEOS.scheme/host/port``; nothing of
Pyomo's client is changed.
"""
from __future__ import annotations

import os
import re
from urllib.parse import quote, urlsplit

from pyamplify.errors import AmplifyError

URL_VAR, TOKEN_VAR, EMAIL_VAR = "PYAMPLIFY_NEOS_URL", "PYAMPLIFY_NEOS_TOKEN", "NEOS_EMAIL"

#: The address check of Pyomo's client (pyomo.neos.kestrel), which NEOS also applies.
_EMAIL = re.compile(r"([^@]+@[^@]+\.[a-zA-Z0-9]+)$")


def require_email() -> str:
    """``NEOS_EMAIL``, or an AmplifyError saying how to set it."""
    email = os.environ.get(EMAIL_VAR, "")
    if not _EMAIL.match(email):
        found = f"it is {email!r}" if email else "it is not set"
        raise AmplifyError(f"the NEOS route needs a valid e-mail address in {EMAIL_VAR} "
                           f"({found}); fix: export {EMAIL_VAR}=you@example.org")
    return email


def _split(url: str) -> tuple[str, str, str]:
    """(scheme, host, port) of an ``http(s)://host:port`` URL, or an AmplifyError."""
    parts = urlsplit(url)
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme not in ("http", "https") or not parts.hostname or port is None:
        raise AmplifyError(f"{URL_VAR}: {url!r} is not an http(s)://HOST:PORT address "
                           "(fix: e.g. http://127.0.0.1:8765)")
    return parts.scheme, parts.hostname, str(port)


def configure(url: str | None = None, token: str | None = None) -> None:
    """Point Pyomo's NEOS client at ``url`` (default ``PYAMPLIFY_NEOS_URL``) with ``token``.

    Without a URL anywhere, Pyomo's own NEOS address is kept.
    """
    url = url or os.environ.get(URL_VAR)
    token = token if token is not None else os.environ.get(TOKEN_VAR)
    if not url:
        return
    from pyomo.neos.kestrel import NEOS

    NEOS.scheme, host, NEOS.port = _split(url)
    NEOS.host = f"neos:{quote(token, safe='')}@{host}" if token else host


def server_address() -> str:
    """The address Pyomo's client uses now, without the token (for messages)."""
    from pyomo.neos.kestrel import NEOS

    return f"{NEOS.scheme}://{NEOS.host.rpartition('@')[2]}:{NEOS.port}"
