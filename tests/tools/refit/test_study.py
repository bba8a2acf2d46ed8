"""tools/refit/study.py: the changed robot is what docs/results.md says it is (measured in the simulated
world: a step 15 % longer than its shipped FM knows, turns of 12 deg, the mirror 4 px further off), the
robot's own time of a recording, the overlay configs and the figures read from the tools' outputs."""
import math
from pathlib import Path

import pytest

from robot.config import load_config, with_overrides

ROOT = Path(__file__).resolve().parents[3]
CHANGED = ROOT / "data" / "config-changed.yaml"
LAB = ROOT / "config.yaml"            # the default: the lab camera and robot with their models


def test_changed_robot_step_is_15_percent_longer_than_its_fm_knows():
    from robot.config import project_path
    from robot.modelfiles.fm import load_model
    from tools.refit.study import executed_motion

    cfg = load_config(CHANGED)
    known = load_model(project_path(cfg.forward.model))[0].step_m
    ex = executed_motion(cfg, n=4000, seed=1)
    assert ex["step_m"] / known == pytest.approx(1.15, abs=0.006)
    assert ex["turn_deg"] == pytest.approx(12.0, abs=0.1)


def test_changed_robot_is_the_lab_robot_otherwise():
    """The same lab profiles and models as the default (config.yaml); only the fractions and the mirror differ."""
    ch, lab = load_config(CHANGED), load_config(LAB)
    assert (ch.sim.profile, ch.camera.sim.profile) == ("lab", "lab")
    assert (ch.forward.model, ch.correction.model, ch.im.model) == (lab.forward.model, lab.correction.model,
                                                                    lab.im.model)
    assert ch.sim.forward_noise == lab.sim.forward_noise and ch.sim.effects == lab.sim.effects


def test_changed_mirror_is_4_px_from_the_lab_mirror_and_its_calibration():
    from robot.sim.omnicam import OmniCamera
    from tools.refit.study import mirror_offset

    ch, lab = OmniCamera.from_config(load_config(CHANGED)), OmniCamera.from_config(load_config(LAB))
    assert math.hypot(ch.mirror_cx - lab.mirror_cx, ch.mirror_cy - lab.mirror_cy) == pytest.approx(4.0, abs=1e-6)
    # camera.calibration is the lab camera's (3 px off the nominal centre, rounded to 0.1 px): 4 px from it
    assert mirror_offset(load_config(CHANGED)) == pytest.approx(4.0, abs=0.1)


def test_executed_motion_of_a_noiseless_clean_robot():
    """By hand: with no noise and no effects, a 100 mm command goes 0.1 x forward_fraction, a 15 deg one
    15 x turn_fraction."""
    from tools.refit.study import executed_motion

    cfg = with_overrides(load_config(None), {"sim": {"profile": "clean", "forward_noise": 0.0, "turn_noise": 0.0,
                                                     "forward_fraction": 0.9, "turn_fraction": 0.6}})
    ex = executed_motion(cfg, n=20)
    assert ex["step_m"] == pytest.approx(0.09, abs=1e-9)
    assert ex["turn_deg"] == pytest.approx(9.0, abs=1e-9)


def _stamp(t):
    return {"sec": int(t), "nsec": int(round((t - int(t)) * 1e9))}


def test_robot_seconds_counts_the_moves_at_the_robots_speed():
    """Frames at 0, 10 and 20 s wall; F F F at 1, 2, 3 s (1 s apart), L R at 11, 11.5 s (0.5 s apart);
    the last frame's moves lead nowhere in this file. At time_scale 10 each move counts 10 times its
    wall time: 20 s + 9 x (3 x 1 + 2 x 0.5) s = 56 s."""
    from robot.files.recording import Frame, Recording
    from tools.refit.study import robot_seconds

    def moves(letters, times):
        return [{"move": m, "timestamp": _stamp(t)} for m, t in zip(letters, times)]

    frames = [Frame(1, t_ns=0 * 10**9 + 1, moves=moves("FFF", (1, 2, 3))),
              Frame(2, t_ns=10 * 10**9 + 1, moves=moves("LR", (11, 11.5))),
              Frame(3, t_ns=20 * 10**9 + 1, moves=moves("FFFF", (21, 21.1, 21.2, 21.3)))]
    rec = Recording(Path("x.mcap"), 1, {}, frames)
    assert robot_seconds(rec, 10.0) == pytest.approx(56.0, abs=1e-6)
    assert robot_seconds(rec, 1.0) == pytest.approx(20.0, abs=1e-6)


def test_plan_learns_on_other_sets_than_it_measures_on():
    from tools.refit.study import plan

    p = plan(661)
    assert len(p) == 40 and len(set(p)) == 40
    assert {s for s, _ in p} == {"wide663", "paper664"}
    assert sum(a.startswith("corridor") for _, a in p) == 28


def test_model_config_names_the_set_and_keeps_the_robot(tmp_path):
    from tools.refit.study import model_config

    out = model_config(CHANGED, tmp_path / "set", tmp_path / "c.yaml")
    cfg = load_config(out)
    assert Path(cfg.forward.model) == (tmp_path / "set" / "fm.yaml").resolve()
    assert Path(cfg.im.model) == (tmp_path / "set" / "im.npz").resolve()
    assert Path(cfg.correction.model) == (tmp_path / "set" / "correction.yaml").resolve()
    assert cfg.sim == load_config(CHANGED).sim and cfg.camera == load_config(CHANGED).camera


def test_figures_read_from_the_tools_outputs(tmp_path):
    from tools.refit.study import CONDITION, drive_figures, experiment_figures

    text = ("corridor-01 ...\ncorridor: 19/20 = 95 % driven through without a collision\n"
            "dead_end: 4/4 = 100 % turned away from without a collision (4 at the entrance, 0 after entering)\n"
            "collisions: 1 of 24 run(s); 24 arrangement(s) in 300 s\n")
    assert drive_figures(text) == {"corridor": [19, 20], "dead_end": [4, 4], "collisions": 1}
    rows = ["# Command: x", "arrangement,truth,condition,label,trials"] + [
        f"{a},{t},{c},{lab},{n}" for a, t, c, lab, n in (
            ("corridor-01", "corridor", CONDITION, "corridor", 1), ("corridor-02", "corridor", CONDITION, "corridor", 3),
            ("corridor-03", "corridor", CONDITION, "dead_end", 13), ("corridor-03", "corridor", "DET/NONE/FULL", "corridor", 1),
            ("dead_end-01", "dead_end", CONDITION, "dead_end", 13), ("dead_end-02", "dead_end", CONDITION, "corridor", 2))]
    # the columns runs.csv has besides (tools.experiment.tables.write_csv), their values not read here
    rows = [rows[0], rows[1] + ",repetition,seed,frame_seed,fm_invocations,im_invocations,n_obstacles,seconds"] + \
        [r + ",0,0,0,100,50,12,0.01" for r in rows[2:]]
    (tmp_path / "runs.csv").write_text("\n".join(rows) + "\n")
    e = experiment_figures(tmp_path / "runs.csv")
    assert e["corridor_pct"] == pytest.approx(200 / 3) and e["dead_end_pct"] == 50.0
    assert e["trials"] == 2.0 and e["runs"] == 5
