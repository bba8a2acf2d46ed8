"""Fixtures of the live view's tests: a config, and a feed of snapshots of the simulated world."""
import dataclasses

import pytest

from robot.config import load_config
from tests.helpers.liveview_feed import Feed


@pytest.fixture(scope="session")
def cfg():
    return load_config()


@pytest.fixture(scope="session")
def feed(cfg):
    return Feed(cfg)


@pytest.fixture
def lv_cfg(cfg):
    """The live view section on a free loopback port, fast refresh."""
    return dataclasses.replace(cfg.liveview, port=0, max_fps=10.0)
