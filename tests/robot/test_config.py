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
    # calibrations of our camera come from model files (rule: they belong to the camera)
    assert cfg.correction.model == "models/correction.yaml"
    assert cfg.forward.y_from_w == (0.265, 87.0) and cfg.forward.w_from_y == (3.68, -318.2)
    assert cfg.forward.tactile_w is None and cfg.forward.tactile_clearance_m == 0.35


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
    ({"correction": {"far": [1, 2, 3]}}, "correction.far: unknown key (known: model, occlusion_touch_px, merged_ratio)"),
    ({"forward": {"y_from_w": [1, 2, 3]}}, "forward.y_from_w: expected 2 numbers"),
    ({"forward": {"tactile_w": 0.5}}, "forward.tactile_w: 0.5 is below the minimum 1.0"),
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


# --------------------------------------------------------------------------- overrides (command-line flags)
def test_overrides_replace_file_values_and_are_checked_like_them():
    from robot.config import with_overrides

    cfg = load_config(None, {"collect_fm": {"steps_min": 3, "time_scale": 5}})
    assert cfg.collect_fm.steps_min == 3 and cfg.collect_fm.time_scale == 5.0
    assert cfg.collect_fm.steps_max == Config().collect_fm.steps_max and cfg.robot == Config().robot
    assert with_overrides(Config(), {"sim": {"seed": 4}}).sim == Config().sim.__class__(seed=4)
    for over, needle in (({"collect_fm": {"steps_min": 0}}, "override collect_fm.steps_min: 0 is below the minimum 1"),
                         ({"collect_fm": {"steps_mn": 3}}, "override collect_fm.steps_mn: unknown key"),
                         ({"sim": {"seed": "x"}}, "override sim.seed: expected an integer, got 'x'"),
                         ({"robot": {"baud": 1}}, "override robot.baud: 1 is not one of")):
        for load in (lambda o: load_config(None, o), lambda o: with_overrides(Config(), o)):
            with pytest.raises(ConfigError) as e:
                load(over)
            assert str(e.value) == needle or str(e.value).startswith(needle), str(e.value)


def test_a_bad_file_is_named_even_with_good_overrides(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"robot": {"link_timeout_s": -1}}))
    with pytest.raises(ConfigError, match="bad.yaml: robot.link_timeout_s"):
        load_config(bad, {"collect_fm": {"steps_min": 3}})


@pytest.mark.parametrize("argv, needle", [
    (["collect-fm", "--steps-min", "0"], "--steps-min: 0 is below the minimum 1"),
    (["collect-fm", "--steps-max", "20000"], "--steps-max: 20000 is above the maximum 10000"),
    (["collect-fm", "--time-scale", "500"], "--time-scale: 500.0 is above the maximum 100.0"),
    (["collect-fm", "--time-scale", "0.01"], "--time-scale: 0.01 is below the minimum 0.1"),
    (["sim-robot", "--pty", "--seed", "-1"], "--seed: -1 is below the minimum 0"),
    (["render", "--world", "x.yaml", "-o", "x.png", "--seed", "-2"], "--seed: -2 is below the minimum 0"),
    # a good override reaches the command: the collection refuses steps_min above the file's steps_max
    (["collect-fm", "--steps-min", "70"], "collect_fm.steps_min: 70 is above steps_max 65"),
])
def test_a_bad_flag_gets_the_configs_one_line_error_and_exit_2(argv, needle, capsys, tmp_path):
    from robot.__main__ import main

    extra = ["--out", str(tmp_path / "ds")] if argv[0] == "collect-fm" else []
    assert main(argv + extra) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err, err
    assert not (tmp_path / "ds").exists()            # nothing started
