"""The settings table reaches every reader: a key added to a copy of the table is in the config's
simulate section, in CorridorCriterion, in the --criterion keys and in the array the compiled run
receives; the packed values; the fast path's fallback warning and its layout guard."""
import logging
import math
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import pta.simulate_fast as fast
from pta.forward import ForwardModel, PaperFM
from pta.simulate import Condition, CorridorCriterion, Limits, simulate_run
from pta.simulate_settings import SLOTS, by_key, pack

ROOT = Path(__file__).resolve().parents[2]

# Run in a fresh interpreter (the derived classes are built at import), with the JIT off (the
# compiled code and its cache stay untouched; _run runs as Python and receives the same arguments).
NEW_KEY = textwrap.dedent('''
    import importlib.util, sys
    from pathlib import Path
    import numpy as np
    src = Path("pta/simulate_settings.py").read_text()
    anchor = "\\n)\\n\\n\\ndef by_key("
    assert src.count(anchor) == 1
    row = ('    Setting("max_foo_px", float | None, 42.5, "a new criterion key", CRITERION, lo=0.0, hi=100.0),')
    spec = importlib.util.spec_from_loader("pta.simulate_settings", loader=None)
    table = importlib.util.module_from_spec(spec)
    table.__file__ = "pta/simulate_settings.py"
    sys.modules["pta.simulate_settings"] = table
    exec(compile(src.replace(anchor, "\\n" + row + anchor), "pta/simulate_settings.py", "exec"), table.__dict__)

    from pta.simulate import CorridorCriterion
    import pta.simulate_fast as fast
    from robot.config import load_config
    from robot.errors import ConfigError
    from robot.simulation import simulation_from_config
    from tools.experiment.runner import CRITERION_KEYS, criterion_overrides

    assert CorridorCriterion().max_foo_px == 42.5                       # the table's default
    cfg_path = sys.argv[1]
    Path(cfg_path).write_text("simulate:\\n  condition: RANDOM/NONE/FULL\\n  max_foo_px: 12.5\\n")
    cfg = load_config(cfg_path)
    assert cfg.simulate.max_foo_px == 12.5                              # the config parse
    try:
        load_config(cfg_path, overrides={"simulate": {"max_foo_px": 150.0}})
        raise SystemExit("out of range accepted")
    except ConfigError as err:
        assert "simulate.max_foo_px: 150.0 is above the maximum 100.0" in str(err), err
    assert "max_foo_px" in CRITERION_KEYS and criterion_overrides(["max_foo_px=3"])[0] == {
        "simulate": {"max_foo_px": 3}}
    sim = simulation_from_config(cfg)
    assert sim.criterion.max_foo_px == 12.5 and sim.fast               # the criterion
    seen = []
    run = fast._run
    def spy(s0, fm, im, st, rng, out):
        seen.append(st.cr.copy())
        return run(s0, fm, im, st, rng, out)
    fast._run = spy
    sim.run(np.zeros((0, 3)), np.random.default_rng(0))
    (cr,) = seen                                                        # the compiled run's array
    slot = table.SLOTS["max_foo_px"]
    assert slot == len(table.SLOTS) - 1 and cr.shape == (len(table.SLOTS) + 10,) and cr[slot] == 12.5, cr
    assert cr[fast._S_LAYOUT] == table.layout_code() != table.layout_code(table.SETTINGS[:-1])
    print("reached")
''')


def test_a_key_added_to_a_copy_of_the_table_reaches_config_criterion_and_the_compiled_run(tmp_path):
    env = {"NUMBA_DISABLE_JIT": "1", "PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    r = subprocess.run([sys.executable, "-c", NEW_KEY, str(tmp_path / "c.yaml")], capture_output=True, text=True,
                       timeout=300, cwd=ROOT, env=env)
    assert r.returncode == 0 and r.stdout.strip() == "reached", r.stderr[-3000:]


def test_pack_gives_numbers_nan_for_off_bools_and_choice_indices():
    lim = Limits(max_trials=4, collision_veto=True, partial_from="previous", partial_turns="alternate",
                 partial_rotations=(2, 5))
    crit = CorridorCriterion(max_w_px=None, min_progress_m=-0.25, trials_to_agree=2)
    cr = pack(crit, lim)
    assert cr.shape == (len(SLOTS),) and cr.dtype == np.float64
    assert cr[SLOTS["max_trials"]] == 4.0 and cr[SLOTS["collision_veto"]] == 1.0
    assert cr[SLOTS["partial_rotations_min"]] == 2.0 and cr[SLOTS["partial_rotations_max"]] == 5.0
    assert math.isnan(cr[SLOTS["max_w_px"]]) and cr[SLOTS["min_progress_m"]] == -0.25
    assert cr[SLOTS["trials_to_agree"]] == 2.0
    # choices: their index in the table's choices ("first", "previous") and ("alternate", "random")
    assert cr[SLOTS["partial_from"]] == 1.0 and cr[SLOTS["partial_turns"]] == 0.0
    assert "partial_schedule" not in SLOTS                  # a tuple: the compiled run gets it as two arrays
    assert by_key()["partial_from"].choices == ("first", "previous")


class PlainIM:
    """An IM with only qhat (no circle-span arrays): constant module outputs that favour F."""

    def qhat(self, s):
        return np.tile([0.9, 0.9, 0.5], (np.asarray(s).shape[0], 1))


def test_an_im_the_fast_path_cannot_compile_runs_the_reference_with_one_warning_line(caplog, monkeypatch):
    monkeypatch.setattr(fast, "_warned_fallback", set())
    fm = ForwardModel(PaperFM(), None)
    s0 = np.array([[60.0, 300.0, 100.0]])
    cond = Condition.parse("DET/NONE/FULL")
    with caplog.at_level(logging.WARNING, logger="pta.simulate_fast"):
        a = fast.simulate_run_fast(s0, fm, PlainIM(), cond, np.random.default_rng(3))
        b = fast.simulate_run_fast(s0, fm, PlainIM(), cond, np.random.default_rng(3))
    assert a == b == simulate_run(s0, fm, PlainIM(), cond, np.random.default_rng(3))
    records = [r for r in caplog.records if r.name == "pta.simulate_fast"]
    assert len(records) == 1 and records[0].levelno == logging.WARNING
    msg = records[0].getMessage()
    assert "\n" not in msg and "PlainIM" in msg and "scalar reference" in msg


def test_a_compiled_run_built_for_another_table_layout_refuses_to_run(monkeypatch):
    fm = ForwardModel(PaperFM(), None)
    cond = Condition.parse("RANDOM/NONE/FULL")
    fast.simulate_run_fast(np.zeros((0, 3)), fm, None, cond, np.random.default_rng(0))     # compiled, layout ok
    monkeypatch.setattr(fast, "LAYOUT_CODE", fast.LAYOUT_CODE + 1.0)    # the array packed for another layout
    with pytest.raises(RuntimeError, match="numba's cache"):
        fast.simulate_run_fast(np.zeros((0, 3)), fm, None, cond, np.random.default_rng(0))
