"""The contract: key table, models, headers, JSON Schemas."""

from __future__ import annotations

from pathlib import Path

import pytest
from pydantic import ValidationError

import schemas
from hri.bus import encode_stamped
from schemas import keys as K
from schemas.export import schema_documents, stale

ROOT = Path(__file__).resolve().parents[2]


def test_every_key_template_has_a_message_model():
    for spec in K.KEYS:
        assert issubclass(spec.model, schemas.Message), spec.template
        assert spec.model.SCHEMA_VERSION >= 1


def test_concrete_keys_resolve_to_their_templates():
    cases = {
        "hri/beliefs/sally": "beliefs/{agent}",
        "hri/beliefs/sally/divergences": "beliefs/{agent}/divergences",
        "hri/intentions/greg/warnings": "intentions/{human}/warnings",
        "hri/tasks/status/t42": "tasks/status/{task}",
        "hri/clock": "clock",
    }
    for key, template in cases.items():
        spec, params = K.match("hri", key)
        assert spec.template == template
    assert K.match("hri", "hri/nope/x") is None
    assert K.match("hri", "other/clock") is None
    assert K.match("lab/pr2", "lab/pr2/clock")[0].template == "clock"


def test_key_rejects_bad_ids_and_missing_params():
    assert K.key("hri", "beliefs/{agent}", agent="sally") == "hri/beliefs/sally"
    with pytest.raises(ValueError, match="valid id"):
        K.key("hri", "beliefs/{agent}", agent="Sally Smith")
    with pytest.raises(ValueError, match="needs agent"):
        K.key("hri", "beliefs/{agent}")
    with pytest.raises(K.UnknownKey):
        K.spec("beliefs")


def test_header_round_trip_and_fast_encoding_agree():
    msg = schemas.BeliefModel(agent="sally", facts=[schemas.Fact(subject="ball", predicate="isIn", value="basket")])
    stamped = msg.stamped("belief_management", 7, 3.5)
    assert encode_stamped(msg, "belief_management", 7, 3.5) == stamped.to_json()
    back = schemas.BeliefModel.from_json(stamped.to_json())
    assert back.header.schema_name == "BeliefModel" and back.header.seq == 7 and back.header.stamp == 3.5
    assert back.facts[0].triple == ("ball", "isIn", "basket")


def test_unknown_is_a_legal_value_and_confidence_is_bounded():
    f = schemas.Fact(subject="glasses", predicate="isOn", value=schemas.UNKNOWN, model="greg")
    assert f.value == "unknown"
    with pytest.raises(ValidationError):
        schemas.Fact(subject="a", predicate="b", value="c", confidence=1.5)


def test_extra_fields_are_refused():
    with pytest.raises(ValidationError, match="Extra inputs"):
        schemas.GoalRequest.model_validate({"goal_id": "g", "name": "x", "colour": "red"})


def test_ui_answer_needs_question():
    with pytest.raises(ValidationError, match="question_id"):
        schemas.UiCommand(command_id="c", kind="answer", answer="yes")


def test_closed_vocabularies_are_enums_with_docs():
    for enum in (schemas.KnowledgeLevel, schemas.Modality, schemas.Observability, schemas.DistanceClass,
                 schemas.Commitment, schemas.TaskState):
        assert len(list(enum)) >= 2
        assert all(member.__doc__ for member in enum)
    assert [k.value for k in schemas.KnowledgeLevel] == ["new", "beginner", "intermediate", "expert"]


def test_exported_json_schemas_are_current():
    d = ROOT / "schemas" / "json"
    assert stale(d) == [], "run: hri schema export schemas/json"
    assert set(schema_documents()) >= {f"{s.model.__name__}.json" for s in K.KEYS}
