"""Utterances of the robot (``speech``)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from .base import Message


class Utterance(Message):
    """Something the robot says; questions carry an id the tablet answers (10.5)."""

    text: str = Field(min_length=1)
    addressee: str | None = None
    kind: Literal["inform", "warning", "explanation", "question", "greeting"] = "inform"
    question_id: str | None = None
    options: list[str] = Field(default_factory=list)
