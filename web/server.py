"""Runs the FastAPI app with uvicorn in a background thread of the ``web`` service process.

The socket is bound before uvicorn starts, so a port already in use fails at once with a clear
error instead of killing the server thread. uvicorn's own access log is off (it would print query
strings, where a WebSocket token travels); the app logs method and path only.
"""

from __future__ import annotations

import logging
import socket
import threading
import time

log = logging.getLogger("web.server")


class WebServer:
    """``with WebServer(app, host, port) as srv:`` — serving until the block exits."""

    def __init__(self, app, host: str = "127.0.0.1", port: int = 8000) -> None:
        self.app = app
        self.host = host
        self.port = port
        self._server = None
        self._thread: threading.Thread | None = None
        self._sock: socket.socket | None = None

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"http://{host}:{self.port}"

    def start(self, timeout: float = 10.0) -> "WebServer":
        import uvicorn

        family = socket.AF_INET6 if ":" in self.host else socket.AF_INET
        sock = socket.socket(family, socket.SOCK_STREAM)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            sock.bind((self.host, self.port))
        except OSError as exc:
            sock.close()
            raise RuntimeError(f"web: cannot listen on {self.host}:{self.port}: {exc.strerror or exc}") from None
        sock.listen(128)
        self.port = sock.getsockname()[1]
        self._sock = sock
        config = uvicorn.Config(self.app, log_config=None, access_log=False, lifespan="off",
                                ws_ping_interval=20.0, timeout_graceful_shutdown=1)
        self._server = uvicorn.Server(config)
        self._thread = threading.Thread(target=self._server.run, kwargs={"sockets": [sock]},
                                        name="web-uvicorn", daemon=True)
        self._thread.start()
        deadline = time.monotonic() + timeout
        while not self._server.started:
            if not self._thread.is_alive() or time.monotonic() > deadline:
                raise RuntimeError(f"web: uvicorn did not start on {self.host}:{self.port}")
            time.sleep(0.02)
        log.info("tablet at %s/tablet, dashboard at %s/dashboard", self.url, self.url)
        return self

    def stop(self, timeout: float = 2.0) -> bool:
        """Stop serving within ``timeout`` seconds: half of it for the open connections to close
        (uvicorn's graceful shutdown; a browser that does not read its WebSocket never closes),
        then uvicorn is told to exit at once and gets the rest. A server thread still running then
        (a request stuck in the thread pool) is left to the process's exit (a daemon thread):
        the service's stop deadline must not be spent here. Returns True if the thread ended."""
        srv, thread = self._server, self._thread
        if srv is not None:
            srv.config.timeout_graceful_shutdown = max(0.1, timeout / 2)
            srv.should_exit = True
        ended = True
        if thread is not None:
            thread.join(timeout / 2 + 0.2)
            if thread.is_alive() and srv is not None:
                srv.force_exit = True
                thread.join(max(0.0, timeout / 2 - 0.2))
            ended = not thread.is_alive()
            if not ended:
                log.warning("uvicorn still running %.1f s after the stop; left to the process exit", timeout)
        if self._sock is not None:
            self._sock.close()
        self._server = self._thread = self._sock = None
        return ended

    def __enter__(self) -> "WebServer":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()
