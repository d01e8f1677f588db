"""One package per service: ``adapter.py`` (bus adapter exposing ``SERVICE``), pure-logic modules
that import nothing from Zenoh, and ``__main__.py`` (``python -m services.NAME``)."""
