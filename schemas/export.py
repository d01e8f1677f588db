"""Export one JSON Schema per message model (``hri schema export DIR``)."""

from __future__ import annotations

import json
from pathlib import Path

from .keys import all_models


def schema_documents() -> dict[str, dict]:
    """File name -> JSON Schema document, for every message model of the key table."""
    docs = {}
    for model in all_models():
        doc = model.model_json_schema(by_alias=True)
        doc["$id"] = f"hri/{model.__name__}/v{model.SCHEMA_VERSION}"
        doc["x-schema-version"] = model.SCHEMA_VERSION
        docs[f"{model.__name__}.json"] = doc
    return docs


def render(doc: dict) -> str:
    return json.dumps(doc, indent=2, sort_keys=True) + "\n"


def export(directory: Path) -> list[Path]:
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for name, doc in schema_documents().items():
        path = directory / name
        path.write_text(render(doc))
        written.append(path)
    return written


def stale(directory: Path) -> list[str]:
    """Names of schema files missing or different from what the models export."""
    docs = schema_documents()
    bad = [n for n, d in docs.items() if not (directory / n).exists() or (directory / n).read_text() != render(d)]
    extra = [p.name for p in directory.glob("*.json") if p.name not in docs]
    return sorted(bad + extra)
