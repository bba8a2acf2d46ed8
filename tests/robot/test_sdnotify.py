"""sd_notify (robot/sdnotify.py) against a real AF_UNIX datagram socket standing in for systemd:
the exact bytes arrive at $NOTIFY_SOCKET (a path, or '@' for the abstract namespace); outside
systemd (no variable, an empty one, nobody listening) it says False and raises nothing."""
import os
import socket

import pytest

from robot.sdnotify import notify


@pytest.fixture
def listener(tmp_path, monkeypatch):
    """A datagram socket bound in a tmp dir, NOTIFY_SOCKET pointing at it (as systemd sets it)."""
    path = tmp_path / "notify"
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    sock.bind(str(path))
    sock.settimeout(2.0)
    monkeypatch.setenv("NOTIFY_SOCKET", str(path))
    yield sock
    sock.close()


def test_each_state_arrives_as_one_datagram_of_exactly_its_bytes(listener):
    for state in ("READY=1", "WATCHDOG=1", "STOPPING=1"):
        assert notify(state) is True
        assert listener.recv(4096) == state.encode("ascii")     # no newline, no terminator
    listener.settimeout(0.05)
    with pytest.raises(socket.timeout):                          # nothing more was sent
        listener.recv(4096)


def test_a_leading_at_sign_is_the_abstract_namespace(monkeypatch):
    name = f"pta-robot-test-{os.getpid()}"
    with socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM) as sock:
        sock.bind("\0" + name)                                   # abstract: no file anywhere
        sock.settimeout(2.0)
        monkeypatch.setenv("NOTIFY_SOCKET", "@" + name)
        assert notify("READY=1") is True
        assert sock.recv(4096) == b"READY=1"


@pytest.mark.parametrize("value", [None, ""])
def test_silent_outside_systemd(monkeypatch, value):
    if value is None:
        monkeypatch.delenv("NOTIFY_SOCKET", raising=False)
    else:
        monkeypatch.setenv("NOTIFY_SOCKET", value)
    assert notify("READY=1") is False


def test_nobody_listening_is_false_not_an_error(tmp_path, monkeypatch):
    monkeypatch.setenv("NOTIFY_SOCKET", str(tmp_path / "gone"))
    assert notify("WATCHDOG=1") is False
