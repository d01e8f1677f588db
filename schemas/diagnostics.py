"""Diagnostics: rejected input, errors, health (``diagnostics/{service}``)."""

from __future__ import annotations

from pydantic import Field

from .base import Message
from .enums import Severity


class Diagnostic(Message):
    service: str
    severity: Severity = Severity.WARNING
    reason: str
    key: str | None = Field(default=None, description="Key of the offending input, if any.")
    counts: dict[str, int] = Field(default_factory=dict, description="Running counters, e.g. dropped inputs.")
