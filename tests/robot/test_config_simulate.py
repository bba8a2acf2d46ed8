"""The simulate section's criterion and limits keys: the table's defaults pinned to config.yaml
and to the paper's text, and every key's type and range checked with one line naming file and key."""
import math
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from pta.simulate import CorridorCriterion, Limits
from pta.simulate_settings import SETTINGS, by_key, split_values
from robot.config import DEFAULT_CONFIG, load_config
from robot.errors import BadInputError

ROOT = Path(__file__).resolve().parents[2]


def _tuples(v):
    return tuple(_tuples(x) for x in v) if isinstance(v, (list, tuple)) else v


def test_table_defaults_are_config_yamls_values_read_independently():
    shipped = yaml.safe_load(DEFAULT_CONFIG.read_text(encoding="utf-8"))["simulate"]
    for s in SETTINGS:
        assert s.key in shipped, f"simulate.{s.key} is not in config.yaml"
        assert _tuples(s.default) == _tuples(shipped[s.key]), s.key
    # the pta objects without a config: config.yaml's values (its nulls for the dead reckoning
    # are resolved from the FM file; without one CorridorCriterion keeps the table's unset values)
    crit, lim = CorridorCriterion(), Limits()
    want_crit, want_lim = split_values({k: _tuples(v) for k, v in shipped.items()})
    want_crit.update(step_m=0.0767, turn_deg=13.7)
    assert {k: getattr(crit, k) for k in want_crit} == want_crit
    assert {k: getattr(lim, k) for k in want_lim if k not in ("partial_from", "partial_turns")} == {
        k: v for k, v in want_lim.items() if k not in ("partial_from", "partial_turns")}
    assert (lim.partial_from.value, lim.partial_turns.value) == (want_lim["partial_from"], want_lim["partial_turns"])
    assert (lim.max_trials, lim.max_steps, lim.max_im_invocations) == (13, 90, 300)    # config.yaml, by eye


def test_the_paper_profile_carries_the_papers_values_as_printed():
    paper = yaml.safe_load((ROOT / "data" / "config-paper.yaml").read_text(encoding="utf-8"))["simulate"]
    # every criterion and limits key but the dead reckoning (a calibration of the robot, not the method)
    assert set(paper) == {s.key for s in SETTINGS} - {"step_m", "turn_deg"}
    # paper Sect. 3.4: up to 30 trials, 60 steps, up to 20 turns, |L - R| <= 10; Sect. 4.1.2: 300 IM invocations
    assert (paper["max_trials"], paper["max_steps"], paper["max_im_invocations"]) == (30, 60, 300)
    assert (paper["max_turns"], paper["max_turn_imbalance"], paper["trials_to_agree"]) == (20, 10, 1)
    # Sect. 4.1.3: from the previous trial, 3 rotations in a random direction; no extras, no veto
    assert (paper["partial_from"], paper["partial_turns"]) == ("previous", "random")
    assert (paper["partial_rotations_min"], paper["partial_rotations_max"], paper["partial_schedule"]) == (3, 3, [])
    assert paper["collision_veto"] is False
    assert all(paper[k] is None for k in ("max_w_px", "max_retreat_m", "min_progress_m", "max_net_rotation_deg",
                                          "clear_ahead_deg"))
    # Sect. 3.2.3: 215 px at 0.30 m; not a simulate key (the config's forward.tactile_w or the FM file's)
    assert Limits().w_max == 215.0
    sim = load_config(ROOT / "data" / "config-paper.yaml").simulate
    assert (sim.max_trials, sim.max_steps, sim.max_im_invocations, sim.max_turns) == (30, 60, 300, 20)


def _bad_values(s):
    """Values of the wrong type and values just outside the range of setting ``s``."""
    base = s.type if s.type in (int, float, bool, str) else (float if s.type == (float | None) else None)
    out = []
    if base is int:
        out += [2.5, "3", True]
    elif base is float:
        out += ["abc", True, math.inf]
    elif base is bool:
        out += ["yes", 1]
    elif base is str:
        out += [3, "no-such-choice"]
    else:
        out += ["abc", [[0.5]], [[0.5, 1.5]], [[1.5, 2]], [[0.5, 0]], 7]      # partial_schedule
    if s.lo is not None:
        out.append(s.lo - 1 if base is int else s.lo - 0.5)
    if s.hi is not None:
        out.append(s.hi + 1 if base is int else s.hi + 0.5)
    return out


def test_every_numeric_setting_has_a_range_that_holds_its_default():
    for s in SETTINGS:
        if s.type in (int, float, float | None):
            assert s.lo is not None and s.hi is not None, s.key
            assert s.default is None or s.lo <= s.default <= s.hi, s.key
        if s.type is str:
            assert s.choices and s.default in s.choices, s.key


@pytest.mark.parametrize("key", [s.key for s in SETTINGS])
def test_every_key_refuses_a_bad_value_in_one_line_naming_file_and_key(key, tmp_path):
    s = by_key()[key]
    for bad in _bad_values(s):
        p = tmp_path / "c.yaml"
        p.write_text(yaml.safe_dump({"simulate": {key: bad}}) if bad != math.inf else f"simulate:\n  {key}: .inf\n")
        with pytest.raises(BadInputError) as err:
            load_config(p)
        msg = str(err.value)
        assert "\n" not in msg and msg.startswith(f"{p}: simulate.{key}"), (bad, msg)


@pytest.mark.parametrize("value", ["0", "2.5"])
def test_max_trials_0_or_not_an_integer_is_refused_by_the_cli_with_exit_2(value, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"simulate:\n  max_trials: {value}\n")
    r = subprocess.run([sys.executable, "-m", "tools.experiment", "--config", str(bad), "--no-progress",
                        "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and str(bad) in lines[0] and "simulate.max_trials" in lines[0], lines
    assert not (tmp_path / "out").exists()
