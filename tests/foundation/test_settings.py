from __future__ import annotations

import pytest

from hri.settings import SettingsError, load


def test_defaults_are_loopback():
    s = load()
    assert s.connect == ["tcp/127.0.0.1:7447"] and s.namespace == "hri" and s.web_host == "127.0.0.1"


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"listen": ["tcp/0.0.0.0:7447"]}, "not on loopback"),
        ({"connect": ["tcp/10.0.0.3:7447"]}, "HRI_ALLOW_REMOTE"),
        ({"connect": ["127.0.0.1:7447"]}, "not a Zenoh endpoint"),
        ({"connect": ["tcp/127.0.0.1:99999"]}, "out of range"),
        ({"namespace": "HRI Robot"}, "lower snake case"),
        ({"web_host": "0.0.0.0"}, "not loopback"),
        ({"web_host": "0.0.0.0", "allow_remote": True}, "HRI_WEB_TOKEN"),
        ({"web_host": "0.0.0.0", "allow_remote": True, "web_token": "short"}, "16 characters"),
        ({"web_port": 0}, "web_port"),
    ],
)
def test_unsafe_or_malformed_settings_are_refused(overrides, message):
    with pytest.raises(SettingsError, match=message):
        load(**overrides)


def test_remote_needs_explicit_opt_in_and_token_is_secret(monkeypatch):
    monkeypatch.setenv("HRI_WEB_TOKEN", "0123456789abcdef0123")
    s = load(web_host="0.0.0.0", allow_remote=True, listen=["tcp/0.0.0.0:7447"])
    assert "0123456789abcdef" not in repr(s)
    assert s.child_env()["HRI_WEB_TOKEN"] == "0123456789abcdef0123"


def test_environment_lists_parse_as_json(monkeypatch):
    monkeypatch.setenv("HRI_CONNECT", '["tcp/127.0.0.1:7500"]')
    monkeypatch.setenv("HRI_NAMESPACE", "lab/pr2")
    s = load()
    assert s.connect == ["tcp/127.0.0.1:7500"] and s.namespace == "lab/pr2"
