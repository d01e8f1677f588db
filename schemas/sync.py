"""Lockstep barrier (``sync/ack/{service}``): an acknowledgement of the last tick processed."""

from __future__ import annotations

from pydantic import Field

from .base import Message


class SyncAck(Message):
    """``service`` finished every input of tick ``tick`` and published what it had to."""

    service: str
    tick: int = Field(ge=0)
