"""What the dashboard's web server checks and sends on every request (docs/security.md).

* The ``Host`` header must name one of the allowed hosts (the loopback names, the served
  interface and ``--allowed-host``): a page on another site cannot drive a local server by DNS
  rebinding.
* With a password (``workbench serve --auth``) every request needs HTTP Basic credentials; the
  password is kept only as a salted scrypt hash.
* Every response says ``X-Frame-Options: DENY`` and carries a Content-Security-Policy (scripts
  only from the server itself plus Dash's own inline loader, by hash; no frames, no plugins).
* Request bodies are capped at :data:`MAX_REQUEST_BYTES`.
"""

from __future__ import annotations

import base64
import binascii
import hashlib
import hmac
import ipaddress
import secrets
from collections.abc import Iterable
from dataclasses import dataclass, field

LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "::1")
#: Largest request body [bytes] (an upload is refused with a message above 64 kB; this caps
#: what a client can make the server read at all).
MAX_REQUEST_BYTES = 8 * 2**20
USER = "workbench"


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def host_name(header: str) -> str:
    """The host of a ``Host`` header, without the port (``[::1]:8050`` -> ``::1``)."""
    header = header.strip().lower()
    if header.startswith("["):
        return header[1:].split("]", 1)[0]
    return header.rsplit(":", 1)[0] if header.count(":") == 1 else header


@dataclass
class PasswordCheck:
    """A password kept as a salted scrypt hash; credentials once verified are remembered by
    their SHA-256 so each request does not pay for scrypt."""

    salt: bytes
    digest: bytes
    known: set[bytes] = field(default_factory=set)

    @staticmethod
    def _hash(password: str, salt: bytes) -> bytes:
        return hashlib.scrypt(password.encode(), salt=salt, n=2**14, r=8, p=1)

    @classmethod
    def of(cls, password: str) -> PasswordCheck:
        salt = secrets.token_bytes(16)
        return cls(salt, cls._hash(password, salt))

    def accepts(self, authorization: str | None) -> bool:
        """Whether an ``Authorization: Basic ...`` header carries the password."""
        if not authorization or not authorization.startswith("Basic "):
            return False
        fingerprint = hashlib.sha256(authorization.encode()).digest()
        if fingerprint in self.known:
            return True
        try:
            user, _, password = base64.b64decode(authorization[6:]).decode().partition(":")
        except (binascii.Error, UnicodeDecodeError):
            return False
        if user != USER or not hmac.compare_digest(self._hash(password, self.salt), self.digest):
            return False
        self.known.add(fingerprint)
        return True


def content_security_policy(script_hashes: Iterable[str]) -> str:
    scripts = " ".join(["'self'", *script_hashes])
    return (
        f"default-src 'self'; script-src {scripts}; style-src 'self' 'unsafe-inline'; "
        "img-src 'self' data: blob:; font-src 'self' data:; connect-src 'self'; "
        "frame-ancestors 'none'; object-src 'none'; base-uri 'self'; form-action 'self'"
    )


def secure(dash_app, allowed_hosts: Iterable[str] = (), password: PasswordCheck | None = None):
    """Install the checks and headers of the module doc on ``dash_app``'s Flask server."""
    from flask import Response, request

    server = dash_app.server
    server.config["MAX_CONTENT_LENGTH"] = MAX_REQUEST_BYTES
    allowed = {host_name(h) for h in (*LOOPBACK_HOSTS, *allowed_hosts) if h}
    state = {"policy": None}

    def check_request():
        if host_name(request.host or "") not in allowed:
            return Response("host not allowed (workbench serve --allowed-host)\n", 400)
        if password is not None and not password.accepts(request.headers.get("Authorization")):
            return Response(
                "login required\n", 401, {"WWW-Authenticate": 'Basic realm="workbench"'}
            )
        return None

    def add_headers(response):
        if state["policy"] is None:
            state["policy"] = content_security_policy(dash_app.csp_hashes())
        response.headers["X-Frame-Options"] = "DENY"
        response.headers["Content-Security-Policy"] = state["policy"]
        response.headers["X-Content-Type-Options"] = "nosniff"
        response.headers["Referrer-Policy"] = "no-referrer"
        return response

    server.before_request(check_request)
    server.after_request(add_headers)
    dash_app.allowed_hosts = sorted(allowed)
    return dash_app
