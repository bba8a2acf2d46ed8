"""Who may bind the live view where, and which requests it answers.

"Local" means exactly 127.0.0.1 and ::1 (and ::ffff:127.0.0.1, IPv4 on an IPv6 socket), not the
whole of 127.0.0.0/8: every other client address, other loopback addresses included, is
treated as remote and needs the token.  That is stricter than "loopback", and it lets the tests
make real remote-looking requests from 127.0.0.2 without leaving the machine.
"""
from __future__ import annotations

import hmac
import ipaddress

from robot.errors import ConfigError

LOCAL_HOSTS = ("127.0.0.1", "::1", "localhost")
TOKEN_HEADER = "X-Liveview-Token"


def is_local(client_ip: str) -> bool:
    """True for a request from 127.0.0.1 or ::1 (an IPv4-mapped 127.0.0.1 too)."""
    try:
        ip = ipaddress.ip_address(client_ip.split("%", 1)[0])
    except ValueError:
        return False
    if isinstance(ip, ipaddress.IPv6Address) and ip.ipv4_mapped is not None:
        ip = ip.ipv4_mapped
    return ip in (ipaddress.ip_address("127.0.0.1"), ipaddress.ip_address("::1"))


def check_bind(host: str, token: str) -> None:
    """Refuse (ConfigError, naming the key) to bind anything but a local address without a token."""
    if host not in LOCAL_HOSTS and not token:
        raise ConfigError(f"liveview.token: must be set to bind liveview.host {host!r} "
                          f"(without a token the live view serves 127.0.0.1 / ::1 only)")


def token_ok(given: str | None, token: str) -> bool:
    """True when a token is configured and ``given`` equals it (constant-time compare)."""
    return bool(token) and given is not None and hmac.compare_digest(given.encode(), token.encode())


def may_read(client_ip: str, given: str | None, token: str) -> bool:
    """A read (page, status, pictures): local clients always, others with the token."""
    return is_local(client_ip) or token_ok(given, token)


def may_act(given: str | None, token: str) -> bool:
    """An action on the robot (the e-stop): the token, from anywhere, local clients included."""
    return token_ok(given, token)
