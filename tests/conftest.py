"""Shared test fixtures, and the numba cache compiled once before the tests start."""
import numpy as np
import pytest


def pytest_sessionstart(session):
    """Compile pta/simulate_fast.py's numba code into its on-disk cache (``cache=True``) once.

    Under ``pytest -n auto`` (make test) this runs in the controller before xdist starts its
    workers (xdist's own sessionstart comes last), so the workers load the cache instead of each
    compiling the same code at once (tens of seconds of both cores) and racing to write the same
    index files.  Only then: the workers skip it, and a serial run (no ``-n``, e.g. one test file)
    leaves it to whichever of its tests first needs the compiled code.
    One run is enough: the suite compiles ``_run`` with one signature (its callees with it).
    """
    if not session.config.pluginmanager.has_plugin("dsession"):    # not xdist's controller
        return
    from robot.config import load_config
    from robot.simulation import simulation_from_config

    sim = simulation_from_config(load_config(None))
    sim.run(np.zeros((0, 3)), np.random.default_rng(0))


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
