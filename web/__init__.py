"""The tablet and dashboard (thesis 6.3.2, 10.5, 13.2.2): a FastAPI app bridging Zenoh and the browser.

* :mod:`web.context` — the scenario's world, agents, goals and destinations; goal checking.
* :mod:`web.bridge` — what the pages show, folded from bus messages; fan-out to browsers.
* :mod:`web.commands` — goals, pause / resume / stop and answers as bus messages.
* :mod:`web.security` — loopback by default; a token beyond; never logged.
* :mod:`web.app` — the FastAPI app factory :func:`web.app.create_app`; :mod:`web.server` runs it.
* ``web/static/`` — the pages: plain HTML / JS / CSS, no build step, no CDN.
"""
