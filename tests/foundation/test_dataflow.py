"""The dataflow table and the source agree with the key table."""

from __future__ import annotations

import re
from pathlib import Path

from hri import dataflow
from schemas import keys as K

ROOT = Path(__file__).resolve().parents[2]
CALL = re.compile(r"""\.(publish|subscribe)\(\s*["']([a-z_/{}]+)["']""")


def test_every_dataflow_key_is_in_the_key_table():
    for s in dataflow.SERVICES:
        for t in s.publishes + s.subscribes + s.feedback:
            assert t in K.BY_TEMPLATE, f"{s.name} uses '{t}', not in schemas/keys.py"


def test_barrier_graph_is_acyclic():
    dataflow.check_acyclic()


def test_every_service_package_exists_with_an_adapter():
    for s in dataflow.SERVICES:
        folder = ROOT / s.module.replace(".", "/")
        assert (folder / "adapter.py").exists(), s.name
        assert (folder / "__main__.py").exists(), s.name


def test_services_publish_and_subscribe_only_declared_keys():
    """Scan each service's source for bus.publish/subscribe literals; each must be declared."""
    problems = []
    for s in dataflow.SERVICES:
        folder = ROOT / s.module.replace(".", "/")
        allowed_pub = set(s.publishes) | {"diagnostics/{service}", "sync/ack/{service}"}
        allowed_sub = set(s.subscribes) | set(s.feedback) | {"clock", "sync/ack/{service}"}
        for path in folder.rglob("*.py"):
            for kind, template in CALL.findall(path.read_text()):
                if template not in K.BY_TEMPLATE:
                    problems.append(f"{path.relative_to(ROOT)}: '{template}' not in the key table")
                elif kind == "publish" and template not in allowed_pub:
                    problems.append(f"{path.relative_to(ROOT)}: publishes '{template}' not declared in hri/dataflow.py")
                elif kind == "subscribe" and template not in allowed_sub:
                    problems.append(f"{path.relative_to(ROOT)}: subscribes '{template}' not declared in hri/dataflow.py")
    assert not problems, "\n".join(problems)


def test_upstream_respects_participants():
    everyone = set(dataflow.NAMES)
    assert dataflow.upstream("belief_management", everyone) == {"situation_assessment"}
    assert dataflow.upstream("belief_management", {"belief_management"}) == set()
