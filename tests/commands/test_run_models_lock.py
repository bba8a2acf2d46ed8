"""robot/commands/run.py reads every model (FM, tactile threshold, IM, correction) at start, under the
shared lock refit --install waits for (robot/modelfiles/installed.py)."""
import argparse
import contextlib

import pytest

from robot.config import load_config


def test_run_reads_every_model_under_the_shared_lock(monkeypatch, tmp_path):
    import robot.modelfiles.installed as installed
    import robot.perception as perception_mod
    import robot.supervisor.loop as loop
    from robot.commands import run as run_cmd

    state = {"inside": False, "sim": None, "corr": None}

    @contextlib.contextmanager
    def spy(cfg):
        state["inside"] = True
        try:
            yield
        finally:
            state["inside"] = False

    class Stop(Exception):
        pass

    real_sim = loop.supervisor_simulation

    def sim(cfg, im=None):
        state["sim"] = state["inside"]
        return real_sim(cfg, im)

    def corr(cfg):
        state["corr"] = state["inside"]
        raise Stop()

    monkeypatch.setattr(installed, "reading_models", spy)
    monkeypatch.setattr(loop, "supervisor_simulation", sim)
    monkeypatch.setattr(perception_mod, "correction_from_config", corr)
    p = argparse.ArgumentParser()
    run_cmd.add_arguments(p)
    with pytest.raises(Stop):
        run_cmd.run(p.parse_args(["--cycles", "1", "--out", str(tmp_path)]), load_config(None))
    assert state["sim"] is True and state["corr"] is True
