"""Replies of the fact Database queryable (``db/**``; thesis 2.3)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from .base import Message
from .facts import Fact


class DbReply(Message):
    """A successful answer: a model (current or at a past time), or the history of one fact."""

    query: Literal["model", "history", "agents"]
    agent: str | None = None
    at: float | None = None
    facts: list[Fact] = Field(default_factory=list)
    agents: list[str] = Field(default_factory=list)


class DbError(Message):
    """An error answer, sent with ``reply_err``: what was wrong with the query."""

    selector: str
    error: str
