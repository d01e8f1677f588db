"""Shared fixtures: a real Zenoh router on a free loopback port, service processes, settings."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hri.router import free_port, wait_for_port
from hri.settings import load

ROOT = Path(__file__).resolve().parents[1]


class Proc:
    """A child process started by a test; SIGINT then SIGKILL on cleanup. Output goes to a file."""

    def __init__(self, argv: list[str], env: dict[str, str], log_path: Path) -> None:
        self.argv = argv
        self.log_path = log_path
        self._log = open(log_path, "wb")
        self.popen = subprocess.Popen(argv, env=env, stdout=self._log, stderr=subprocess.STDOUT,
                                      stdin=subprocess.DEVNULL, start_new_session=True, cwd=ROOT)

    @property
    def pid(self) -> int:
        return self.popen.pid

    def output(self) -> str:
        self._log.flush()
        return self.log_path.read_text(errors="replace")

    def stop(self, sig: int = signal.SIGINT, timeout: float = 10.0) -> int:
        if self.popen.poll() is None:
            try:
                os.killpg(self.popen.pid, sig)
            except ProcessLookupError:
                pass
            try:
                self.popen.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                os.killpg(self.popen.pid, signal.SIGKILL)
                self.popen.wait(timeout=5)
        self._log.close()
        return self.popen.returncode


class Stack:
    """Settings, env and process spawning for one test's Zenoh network."""

    def __init__(self, tmp_path: Path, port: int, namespace: str = "hri") -> None:
        self.port = port
        self.endpoint = f"tcp/127.0.0.1:{port}"
        self.tmp = tmp_path
        self.settings = load(connect=[self.endpoint], listen=[self.endpoint], namespace=namespace,
                             data_dir=tmp_path / "var")
        self.env = {**os.environ, **self.settings.child_env(), "PYTHONUNBUFFERED": "1"}
        self.procs: list[Proc] = []

    def spawn(self, *args: str, name: str | None = None, env: dict[str, str] | None = None) -> Proc:
        name = name or args[0]
        p = Proc([sys.executable, "-m", "hri.cli", *args], {**self.env, **(env or {})},
                 self.tmp / f"{name}-{len(self.procs)}.log")
        self.procs.append(p)
        return p

    def service(self, name: str, *extra: str, env: dict[str, str] | None = None) -> Proc:
        return self.spawn("service", name, *extra, name=name, env=env)

    def wait_alive(self, bus, names: set[str], timeout: float = 20.0) -> set[str]:
        deadline = time.monotonic() + timeout
        alive: set[str] = set()
        while time.monotonic() < deadline:
            alive = bus.alive_services(timeout=0.5)
            if names <= alive:
                return alive
            time.sleep(0.1)
        raise AssertionError(f"services not alive after {timeout}s: {sorted(names - alive)}; alive: {sorted(alive)}")

    def close(self) -> None:
        for p in reversed(self.procs):
            p.stop()


@pytest.fixture
def router(tmp_path):
    """A real router (separate process) on a free loopback port; yields a :class:`Stack`."""
    port = free_port()
    stack = Stack(tmp_path, port)
    stack.spawn("router", name="router")
    assert wait_for_port(stack.endpoint, timeout=15), "router did not start"
    yield stack
    stack.close()


@pytest.fixture
def bus_of(router):
    """Factory of ZenohBus clients connected to the test router; closed after the test."""
    from hri.bus import ZenohBus

    buses = []

    def make(service: str = "test"):
        b = ZenohBus(service, router.settings)
        buses.append(b)
        return b

    yield make
    for b in buses:
        b.close()
