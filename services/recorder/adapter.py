"""Bus adapter of ``recorder``: every message on ``{ns}/**`` and every liveliness change into MCAP.

The output file comes from ``hri service recorder --output FILE`` / ``hri record FILE`` / ``hri up
--record FILE`` (handed over as ``HRI_RECORD_OUTPUT``), else ``{data_dir}/recordings/recording.mcap``.
Tuning: ``HRI_RECORD_FLUSH`` (seconds, default 1) and ``HRI_RECORD_CHUNK_KIB`` (default 256) bound
what a SIGKILL can lose: the unfinished chunk only. The scenario, seed, namespace, time mode and
lockstep participants go into the file's ``hri.recording`` metadata, for ``hri replay --check``.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

from hri.service import Service
from schemas.enums import Severity

from .recorder import Recorder

log = logging.getLogger("hri.recorder")


def output_path(settings) -> Path:
    out = os.environ.get("HRI_RECORD_OUTPUT")
    return Path(out) if out else Path(settings.data_dir) / "recordings" / "recording.mcap"


class RecorderService(Service):
    name = "recorder"

    def __init__(self, settings) -> None:
        super().__init__(settings)
        self.path = output_path(settings)
        self.flush_interval = float(os.environ.get("HRI_RECORD_FLUSH", "1.0"))
        self.chunk_size = int(float(os.environ.get("HRI_RECORD_CHUNK_KIB", "256")) * 1024)
        self.recorder: Recorder | None = None
        self._reported_drops = 0

    def metadata(self) -> dict:
        s = self.settings
        env = s.child_env()
        env.pop("HRI_WEB_TOKEN", None)
        return {"scenario": s.scenario, "seed": s.seed, "time_mode": s.time_mode,
                "participants": os.environ.get("HRI_PARTICIPANTS", ""), "settings": env}

    def setup(self, bus) -> None:
        super().setup(bus)
        self.recorder = Recorder(self.path, bus.ns, metadata=self.metadata(), chunk_size=self.chunk_size,
                                 flush_interval=self.flush_interval)
        bus.subscribe_raw(f"{bus.ns}/**", self.recorder.on_sample)
        if hasattr(bus, "watch_alive"):
            bus.watch_alive(self.recorder.on_alive)
        log.info("recording %s/** into %s", bus.ns, self.path)

    def on_tick(self, clock) -> None:
        r = self.recorder
        if r is not None and r.dropped > self._reported_drops and self.bus is not None:
            self._reported_drops = r.dropped
            self.bus.diagnose("recorder queue full: messages dropped", severity=Severity.ERROR,
                              counts={"dropped": r.dropped, "received": r.received})

    def terminate(self) -> None:
        if self.recorder is not None:
            summary = self.recorder.close()
            log.info("recorded %d messages (%d dropped) into %s", summary["recorded"], summary["dropped"], self.path)
            self.recorder = None


SERVICE = RecorderService
