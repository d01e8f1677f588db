"""A service that is wired into the dataflow but does not decide anything yet.

It subscribes to every key its :mod:`hri.dataflow` entry lists (so malformed input is still
validated and reported), counts what it receives, takes part in the lockstep barrier and
announces liveliness. Later issues replace it with the real layer.
"""

from __future__ import annotations

from collections import Counter

from hri import dataflow
from hri.service import Service


class SkeletonService(Service):
    def setup(self, bus) -> None:
        super().setup(bus)
        self.received: Counter = Counter()
        spec = dataflow.spec(self.name)
        for template in spec.subscribes + spec.feedback:
            bus.subscribe(template, self._count)

    def _count(self, msg, where) -> None:
        self.received[where.template] += 1
