"""Runtime of the supervision system: settings, the typed Zenoh bus, services, launcher, CLI."""

__version__ = "0.1.0"
