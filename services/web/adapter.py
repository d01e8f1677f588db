"""Bus adapter of `web`: the tablet and dashboard (thesis 6.3.2, 10.5, 13.2.2).

Subscribes (as feedback, outside the lockstep barrier) to every key :mod:`hri.dataflow` lists for
`web`, folds them into a :class:`web.bridge.Bridge`, watches service liveliness, and serves the
pages and HTTP API with uvicorn on ``settings.web_host:web_port`` in a background thread. Commands
from the browser are published by :class:`web.commands.Commander`.
"""

from __future__ import annotations

import logging

from hri import dataflow
from hri.service import Service
from web.app import create_app
from web.bridge import Bridge
from web.commands import Commander
from web.context import load_context
from web.security import check_binding, install_redaction
from web.server import WebServer

log = logging.getLogger("web")


class WebService(Service):
    name = "web"

    def __init__(self, settings) -> None:
        super().__init__(settings)
        self.token = settings.web_token.get_secret_value() if settings.web_token is not None else None
        check_binding(settings.web_host, self.token)
        install_redaction(self.token)
        self.bridge = Bridge()
        self.server: WebServer | None = None

    def setup(self, bus) -> None:
        super().setup(bus)
        context = load_context(self.settings.scenario, services=list(dataflow.NAMES))
        self.commander = Commander(bus, context)
        for template in dataflow.spec(self.name).subscribes + dataflow.spec(self.name).feedback:
            bus.subscribe(template, self._on_message)
        for name in dataflow.NAMES:  # liveliness history reports the alive ones; the rest are down
            self.bridge.state["health"].setdefault(name, False)
        if hasattr(bus, "watch_alive"):
            bus.watch_alive(self.bridge.set_alive)
        app = create_app(self.bridge, self.commander, context, token=self.token, host=self.settings.web_host)
        self.server = WebServer(app, self.settings.web_host, self.settings.web_port).start()

    def _on_message(self, msg, where) -> None:
        self.bridge.handle(where.template, where.params, msg)

    def terminate(self) -> None:
        """Stop the HTTP server within :func:`stop_budget` seconds."""
        if self.server is not None:
            self.server.stop(stop_budget())
            self.server = None


STOP_SHARE = 0.25
"""The share of the service's stop deadline (``HRI_STOP_DEADLINE``, :data:`hri.service.STOP_DEADLINE`)
the HTTP server's stop may take: the input's drain, the bus's close and the process's exit need
the rest, and a forced exit (code 70) is a bug."""
STOP_MAX = 2.0
"""Seconds the HTTP server's stop takes at most (uvicorn waited 2 s for the connections to close,
then up to 5 s for its thread: about 7 s with a browser connected)."""


def stop_budget() -> float:
    import os

    from hri.service import STOP_DEADLINE

    try:
        deadline = float(os.environ.get("HRI_STOP_DEADLINE", STOP_DEADLINE))
    except ValueError:
        deadline = STOP_DEADLINE
    return min(STOP_MAX, STOP_SHARE * deadline)


SERVICE = WebService
