"""Schemathesis against the running web service (uvicorn + the real Zenoh bus), not only in-process:
no operation of /openapi.json answers 5xx, and every answer matches the document.

(``schemathesis.pytest.from_fixture`` does not run under this pytest version, so each operation's
Hypothesis strategy is driven directly.)"""

from __future__ import annotations

import pytest
import schemathesis
from schemathesis import GenerationMode
from hypothesis import HealthCheck, given, settings
from hypothesis.errors import Unsatisfiable

from .conftest import start_web

pytestmark = [pytest.mark.slow, pytest.mark.integration, pytest.mark.timeout(300)]


def test_live_service_fuzz_finds_no_server_error(router, bus_of):
    web = start_web(router, bus_of, scenario="sally_anne")
    schema = schemathesis.openapi.from_url(f"{web.url}/openapi.json")
    operations = [r.ok() for r in schema.get_all_operations()]
    assert {op.label for op in operations} >= {"POST /api/goals", "POST /api/stop", "POST /api/answers", "GET /api/state"}
    seen: dict[str, set[int]] = {}
    for op, mode in ((op, mode) for op in operations for mode in GenerationMode):

        @given(case=op.as_strategy(generation_mode=mode))
        @settings(max_examples=15, deadline=None, suppress_health_check=list(HealthCheck), database=None)
        def check(case):
            response = case.call_and_validate()
            seen.setdefault(op.label, set()).add(response.status_code)
            assert response.status_code < 500

        try:
            check()
        except Unsatisfiable:
            assert mode is GenerationMode.NEGATIVE  # an operation without inputs has no invalid request
    assert 202 in seen["POST /api/goals"] and 422 in seen["POST /api/goals"] | seen["POST /api/answers"]
    assert web.proc.popen.poll() is None, "the service must survive the fuzzing"
