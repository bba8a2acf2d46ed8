"""Shared test fixtures, and the numba cache compiled once before the tests start."""
import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml

from tests.helpers.recorded import recorded_decisions

ROOT = Path(__file__).resolve().parents[1]


# compiles simulate_fast's numba code into its on-disk cache (the same call as classify's warm-up)
WARM_UP = ("import numpy as np; from robot.config import load_config; "
           "from robot.simulation import simulation_from_config; "
           "simulation_from_config(load_config(None)).run(np.zeros((0, 3)), np.random.default_rng(0))")
_warming: list[subprocess.Popen] = []


def pytest_sessionstart(session):
    """Compile pta/simulate_fast.py's numba code into its on-disk cache (``cache=True``) once.

    Under ``pytest -n auto`` (make test) the controller starts it here, before xdist starts its
    workers (xdist's own sessionstart comes last), in a process of its own that compiles while the
    workers collect; no test is handed out before it has finished (below).  So the workers load the
    cache instead of each compiling the same code at once (tens of seconds of both cores) and
    racing to write the same index files.  Only then: a serial run (no ``-n``, e.g. one test file)
    leaves it to whichever of its tests first needs the compiled code.  One run is enough: the
    suite compiles ``_run`` with one signature (its callees with it).
    """
    if session.config.pluginmanager.has_plugin("dsession"):    # xdist's controller (not a worker)
        _warming.append(subprocess.Popen([sys.executable, "-c", WARM_UP], cwd=ROOT, stdout=subprocess.DEVNULL,
                                         stderr=subprocess.PIPE, text=True))


@pytest.hookimpl(optionalhook=True)
def pytest_xdist_node_collection_finished(node, ids):
    """The controller schedules tests only after this hook: wait for the numba warm-up here."""
    while _warming:
        proc = _warming.pop()
        _, err = proc.communicate(timeout=600)
        if proc.returncode != 0:                   # the tests that need the compiled code will say more
            node.config.pluginmanager.get_plugin("terminalreporter").write_line(
                f"tests/conftest.py: the numba warm-up failed (exit {proc.returncode}): "
                f"{(err.strip().splitlines() or [''])[-1]}")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@dataclass(frozen=True)
class CorridorRun:
    """One finished ``run`` process: its exit code, its output, its --out folder."""

    returncode: int
    stdout: str
    stderr: str
    out: Path

    @property
    def summary(self) -> dict:
        """The --json summary: the last line of stdout."""
        return json.loads(self.stdout.strip().splitlines()[-1])

    def records(self) -> list[dict]:
        """The recording's decisions (record/rec-*.mcap, read by the mcap package alone): one per cycle,
        its label and its executed moves."""
        return recorded_decisions(self.out)


@pytest.fixture(scope="session")
def corridor_run(tmp_path_factory) -> CorridorRun:
    """``python -m robot run`` as make run runs it (a separate process, from the project root, the
    project's config.yaml) in the straight corridor with the hand-set IM, ``--json --record``,
    until it is through; only the simulated clock runs 10 x the wall (supervisor.sim_time_scale,
    which changes no result).  Run once for the end-to-end tests that judge it (test_integration.py
    and commands/test_run.py; they are marked ``xdist_group("corridor_run")`` so that make test
    starts it on one worker only).  Wrapped to print whether scikit-learn was imported."""
    tmp = tmp_path_factory.mktemp("corridor-run")
    conf = tmp / "fast.yaml"
    data = yaml.safe_load((ROOT / "config.yaml").read_text())
    data.setdefault("supervisor", {})["sim_time_scale"] = 10.0
    conf.write_text(yaml.safe_dump(data))
    code = ("import sys; from robot.__main__ import main; rc = main(sys.argv[1:]); "
            "print('sklearn imported:', 'sklearn' in sys.modules, file=sys.stderr); sys.exit(rc)")
    p = subprocess.run([sys.executable, "-c", code, "run", "--config", str(conf),
                        "--world", str(ROOT / "data/supervisor/corridor-straight.yaml"),
                        "--im", str(ROOT / "models/im-hand.npz"), "--out", str(tmp / "out"), "--json", "--record"],
                       cwd=ROOT, capture_output=True, text=True, timeout=120)
    return CorridorRun(p.returncode, p.stdout, p.stderr, tmp / "out")
