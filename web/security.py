"""Access control of the tablet: loopback by default, a token for anything beyond.

* Bound to a loopback address, the tablet needs no token (only this machine reaches it).
* Bound elsewhere, :func:`check_binding` refuses to start without a token of at least
  :data:`MIN_TOKEN` characters (``HRI_WEB_TOKEN``; ``hri.settings`` enforces the same).
* With a token configured, every command and every read of the robot's state requires it:
  ``Authorization: Bearer TOKEN`` on HTTP, ``?token=TOKEN`` on the WebSocket (browsers cannot set
  headers there). Comparison is constant-time.
* The token is never logged: request logs carry the path only, never the query string or
  headers, and :class:`RedactFilter` scrubs it from any log record that would contain it.
"""

from __future__ import annotations

import hmac
import logging

from hri.settings import is_loopback

MIN_TOKEN = 16


class InsecureBinding(RuntimeError):
    """The web service was asked to listen beyond loopback without an access token."""


def check_binding(host: str, token: str | None) -> None:
    if is_loopback(host):
        return
    if not token or len(token) < MIN_TOKEN:
        raise InsecureBinding(
            f"refusing to serve the tablet on '{host}' (not loopback) without an access token: "
            f"set HRI_WEB_TOKEN to at least {MIN_TOKEN} characters (and HRI_ALLOW_REMOTE=1)"
        )


def token_ok(expected: str | None, given: str | None) -> bool:
    """True when no token is configured, or ``given`` equals it."""
    if expected is None:
        return True
    if not given:
        return False
    return hmac.compare_digest(given.encode("utf-8", "surrogatepass"), expected.encode("utf-8", "surrogatepass"))


def bearer(header: str | None) -> str | None:
    """The token of an ``Authorization: Bearer TOKEN`` header value."""
    if not header:
        return None
    scheme, _, value = header.partition(" ")
    return value.strip() if scheme.lower() == "bearer" and value.strip() else None


class RedactFilter(logging.Filter):
    """Replaces the token by ``***`` in every record passing through a handler or logger."""

    def __init__(self, token: str) -> None:
        super().__init__()
        self.token = token

    def filter(self, record: logging.LogRecord) -> bool:
        try:
            text = record.getMessage()
        except Exception:
            return True
        if self.token and self.token in text:
            record.msg = text.replace(self.token, "***")
            record.args = None
        return True


def install_redaction(token: str | None) -> None:
    """Attach :class:`RedactFilter` to every handler of the root logger and of uvicorn's loggers."""
    if not token:
        return
    f = RedactFilter(token)
    for name in ("", "uvicorn", "uvicorn.error", "uvicorn.access", "web", "hri"):
        lg = logging.getLogger(name)
        lg.addFilter(f)
        for h in lg.handlers:
            h.addFilter(f)
