"""Config loading: the shipped file is the defaults, and bad values are named precisely."""
import subprocess
import sys

import pytest
import yaml

from robot.config import DEFAULT_CONFIG, Config, from_dict, load_config
from robot.errors import ConfigError


def test_shipped_config_equals_paper_defaults():
    cfg = load_config(DEFAULT_CONFIG)
    assert cfg == Config()
    # spot-check paper values (paper Sect. 2.2.1, 2.2.2, 3.2.3)
    assert (cfg.perception.pan_w, cfg.perception.pan_h) == (1571, 214)
    assert cfg.perception.min_area == 150 and cfg.perception.min_fill == 0.4
    assert cfg.correction.far == (2.12, 1.35, -197.6)
    assert cfg.correction.y_from_w == (0.265, 87.0)
    assert cfg.forward.tactile_w == 215.0


def test_every_key_in_file_has_a_comment():
    for line in DEFAULT_CONFIG.read_text().splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            assert "  # " in line, f"config.yaml line without a comment: {line!r}"


@pytest.mark.parametrize("data, needle", [
    ({"robot": {"bogus": 1}}, "robot.bogus: unknown key"),
    ({"robot": {"baud": 1234}}, "robot.baud: 1234 is not one of"),
    ({"robot": {"keepalive_s": "fast"}}, "robot.keepalive_s: expected a number, got 'fast'"),
    ({"robot": {"sync_tries": 0}}, "robot.sync_tries: 0 is below the minimum 1"),
    ({"camera": {"calibration": {"r_out": 5000}}}, "camera.calibration.r_out: 5000.0 is above the maximum"),
    ({"correction": {"far": [1, 2]}}, "correction.far: expected 3 numbers"),
    ({"forward": {"correction_step": "yes"}}, "forward.correction_step: expected true or false"),
    ({"perception": {"colors": {"red": [[0, 200]]}}}, "perception.colors.red"),
    ({"sim": {"seed": True}}, "sim.seed: expected an integer, got True"),
    ([1, 2], "top level must be a mapping"),
])
def test_bad_values_are_named(data, needle):
    with pytest.raises(ConfigError) as e:
        from_dict(data, "x.yaml")
    assert needle in str(e.value)
    assert str(e.value).startswith("x.yaml")


def test_cli_reports_bad_config_in_one_line_with_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"robot": {"link_timeout_s": -1}}))
    r = subprocess.run([sys.executable, "-m", "robot", "drive", "--config", str(bad), "--port", "loop://"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "robot.link_timeout_s" in lines[0] and str(bad) in lines[0]


def test_broken_yaml_names_line(tmp_path):
    bad = tmp_path / "broken.yaml"
    bad.write_text("robot:\n  port: [unclosed\n")
    with pytest.raises(ConfigError) as e:
        load_config(bad)
    assert "broken.yaml" in str(e.value) and "line" in str(e.value)
