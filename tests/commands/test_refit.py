"""robot/commands/refit.py: the command line -- --from runs tools.refit and --install follows the
scores, --install of a refit folder follows its refit.yaml, --rollback; bad input is exit 2."""
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tests.helpers.model_set import copy_models, model_bytes

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.xdist_group("refit")


def _robot(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "robot", "refit", *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, timeout=600)


@pytest.fixture
def models_config(tmp_path):
    """(config file, models folder): the project's config with its models in a folder of their own."""
    m = copy_models(tmp_path / "models")
    text = (ROOT / "config.yaml").read_text()
    for key, name in (("model: models/fm.yaml", "fm.yaml"), ("model: models/correction.yaml", "correction.yaml"),
                      ("model: models/im.npz", "im.npz")):
        assert key in text
        text = text.replace(key, f"model: {m / name}")
    (tmp_path / "config.yaml").write_text(text)
    return tmp_path / "config.yaml", m


def test_nothing_usable_left_is_exit_2_with_one_line_per_file(tmp_path):
    (tmp_path / "a.mcap").write_bytes(b"not a recording at all")
    (tmp_path / "b.mcap").write_bytes(b"\x89MCAP0\r\n")
    p = _robot("--from", tmp_path, "--out", tmp_path / "out", "--no-progress")
    assert p.returncode == 2
    err = p.stderr.strip().splitlines()
    assert len(err) == 3, err
    assert "a.mcap" in err[0] and "b.mcap" in err[1] and "nothing usable" in err[2]
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("args, message", [
    (["--rollback", "--install"], "--rollback: given with"),
    (["--force"], "--force: only with --install"),
    ([], "give --from"),
])
def test_bad_usage_is_exit_2_with_one_line(args, message, tmp_path):
    p = _robot(*args)
    assert p.returncode == 2 and message in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_from_with_install_installs_a_better_set_and_rollback_brings_the_old_one_back(models_config, tmp_path):
    """A walk of a robot whose step is 15 % longer: the refit is better held out, --install puts it in
    place, --rollback restores the shipped files byte for byte."""
    from robot.config import load_config, with_overrides
    from tools.refit.walk import record_walk

    cfg_file, models = models_config
    record_walk(with_overrides(load_config(None), {"sim": {"forward_fraction": 0.77 * 1.15}}), tmp_path / "rec",
                5, 6, seed=3)
    before = model_bytes(models)
    p = _robot("--config", cfg_file, "--from", tmp_path / "rec", "--out", tmp_path / "new", "--install",
               "--no-progress")
    assert p.returncode == 0, p.stderr
    assert "installed" in p.stdout and "better" in p.stdout
    assert model_bytes(models) == model_bytes(tmp_path / "new") != before
    p = _robot("--config", cfg_file, "--rollback")
    assert p.returncode == 0, p.stderr
    assert model_bytes(models) == before


def test_install_of_a_refit_folder_follows_its_decision(models_config, tmp_path):
    cfg_file, models = models_config
    out = tmp_path / "out"
    out.mkdir()
    copy_models(out)
    with open(out / "fm.yaml", "a") as fh:
        fh.write("# another set\n")
    (out / "refit.yaml").write_text(yaml.safe_dump({"format": "pta-refit/1", "decision": {
        "install": False, "why": "not installed: no held-out score better beyond noise"}}))
    before = model_bytes(models)
    p = _robot("--config", cfg_file, "--install", "--out", out)
    assert p.returncode == 0, p.stderr
    assert "nothing installed" in p.stdout and model_bytes(models) == before
    p = _robot("--config", cfg_file, "--install", "--force", "--out", out)
    assert p.returncode == 0, p.stderr
    assert model_bytes(models) == model_bytes(out)
