"""robot/liveview/access.py: who is local, who may bind, which token opens what."""
import pytest

from robot.errors import ConfigError
from robot.liveview import access


@pytest.mark.parametrize("ip", ["127.0.0.1", "::1", "::ffff:127.0.0.1"])
def test_local_clients(ip):
    assert access.is_local(ip)


@pytest.mark.parametrize("ip", ["127.0.0.2", "127.1.2.3", "::ffff:127.0.0.2", "", "not-an-address"])
def test_other_clients_are_remote(ip):
    assert not access.is_local(ip)


@pytest.mark.parametrize("host", ["0.0.0.0", "127.0.0.2", "::", "lab-robot.local"])
def test_binding_elsewhere_without_a_token_names_the_key(host):
    with pytest.raises(ConfigError, match=r"^liveview\.token: must be set to bind liveview\.host"):
        access.check_bind(host, "")
    access.check_bind(host, "s3cret")                   # with a token it may


@pytest.mark.parametrize("host", ["127.0.0.1", "::1", "localhost"])
def test_binding_loopback_needs_no_token(host):
    access.check_bind(host, "")


def test_tokens():
    assert access.token_ok("s3cret", "s3cret")
    assert not access.token_ok("s3cre", "s3cret")
    assert not access.token_ok("s3cret0", "s3cret")     # a longer token is another token, not this one
    assert not access.token_ok("s3cret ", "s3cret")
    assert not access.token_ok("S3CRET", "s3cret")
    assert not access.token_ok(None, "s3cret")
    assert not access.token_ok("", "")                  # no token configured opens nothing
    assert not access.may_act("", "")
    assert access.may_read("127.0.0.1", None, "")
    assert not access.may_read("127.0.0.2", None, "s3cret")
    assert not access.may_read("127.0.0.2", "", "")
    assert access.may_read("127.0.0.2", "s3cret", "s3cret")
