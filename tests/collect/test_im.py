"""collect-im: the IM training collection by short-term search in the simulated world (robot/collect/im.py).

Expected values come from elsewhere than the collector: labels from pta.search run again on
the stored states with the FM file loaded here and the paper's costs written out here; the
walk's rules from hand-built states; the start poses from the set-up file's obstacle
coordinates; the stored states from the world's geometry (true pose -> bearing -> panorama x).
"""
import dataclasses
import math
import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pta.forward import CorrectionStep, ForwardModel
from pta.moves import Move
from pta.search import SearchCosts, short_term_search
from robot.collect.im import collect_im, start_pose
from robot.collect.im_walk import ImWalkParams, next_move
from robot.collect.recorder import sequence_rngs
from robot.config import load_config
from robot.datasets.im import NO_LABEL, load_im_dataset
from robot.modelfiles.fm import load_model
from robot.sim.arrangement import load_arrangement
from tests.helpers.kill_resume import assert_untouched, kill_when_written, sequence_files

ROOT = Path(__file__).resolve().parents[2]
IM = ROOT / "data" / "arrangements" / "im"
PAN_W = 1571
N_STARTS, STEPS, SEED = 3, 10, 3
TACTILE_W = 212.0          # not the default 215: the collection must use the configured threshold


def _cfg(port="sim://collect-im-test", **im):
    cfg = load_config()
    return dataclasses.replace(cfg, robot=dataclasses.replace(cfg.robot, port=port),
                               forward=dataclasses.replace(cfg.forward, tactile_w=TACTILE_W),
                               collect_im=dataclasses.replace(cfg.collect_im, steps=STEPS, **im))


@pytest.fixture(scope="module")
def set_up_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("im-setups")
    for name in ("im-01.yaml", "im-04.yaml"):
        shutil.copy(IM / name, d / name)
    return d


@pytest.fixture(scope="module")
def collection(set_up_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("im") / "ds"
    summary = collect_im(_cfg(), out, N_STARTS, seed=SEED, progress=False, set_ups=set_up_dir)
    return out, summary, load_im_dataset(out)


def _fm_as_configured():
    """The configured FM, built here from the file: correction per the file (config leaves it null)."""
    cfg = load_config()
    assert cfg.forward.correction_step is None
    params, meta = load_model(ROOT / cfg.forward.model)
    on = True if meta["correction_step"] is None else meta["correction_step"]
    step = CorrectionStep(w_from_y=tuple(cfg.forward.w_from_y), y_from_w=tuple(cfg.forward.y_from_w))
    return ForwardModel(params, step if on else None), on


# the paper's costs and the configured tie-break (clearance: config.yaml's collect_im.tie_break)
CONFIG_COSTS = SearchCosts(forward=0.0, rotation=20.0, switch=10.0, reversal=1000.0, depth=7, tie_break="clearance")


# ---------------------------------------------------------------------------- labels
def test_each_stored_label_is_the_search_on_the_stored_state(collection):
    _, _, ds = collection
    fm, _ = _fm_as_configured()
    n_turn = 0
    for seq in ds:
        assert seq.n_steps == STEPS
        for t in range(seq.n_steps):
            s = seq.states[t][~np.isnan(seq.states[t, :, 0])]
            r = short_term_search(s, fm, TACTILE_W, CONFIG_COSTS, first_costs=True)
            want = NO_LABEL if r.first_move is None else int(r.first_move)
            assert seq.labels[t] == want, (seq.info["set_up"], t)
            assert seq.best[t] == r.letters and seq.feasible[t] == r.feasible
            assert seq.cost[t] == r.cost and seq.start_contact[t] == r.start_contact
            assert seq.n_predictions[t] == r.n_predictions
            assert tuple(seq.first_costs[t]) == r.first_costs           # each first move's least cost
            # the first costs are each first move's own search: the label's is the least
            assert seq.first_costs[t].min() == r.cost
            n_turn += int(want in (Move.LEFT, Move.RIGHT))
    assert n_turn > 0     # the check covered turn labels, not only F


def test_the_dataset_records_the_threshold_and_the_fm_file_it_used(collection):
    _, _, ds = collection
    cfg = load_config()
    _, on = _fm_as_configured()
    m = ds.meta
    assert m["tactile_w"] == TACTILE_W and m["fm_model"] == cfg.forward.model
    assert m["fm_sha256"] == hashlib.sha256((ROOT / cfg.forward.model).read_bytes()).hexdigest()
    assert m["fm_correction"] is on
    assert m["search"] == {"forward": 0.0, "rotation": 20.0, "switch": 10.0, "reversal": 1000.0, "depth": 7,
                           "tie_break": "clearance"}


def test_the_training_augmentation_relabels_with_the_search_the_dataset_names(collection, tmp_path):
    # tools/im/augment.py's labeller, built from the manifest alone, gives the stored labels and
    # optimal first moves back on the stored states (threshold 212, not the default: from the meta)
    import yaml

    from tools.im.augment import search_labeller
    from tools.im.examples import IMDatasetError, load_examples

    out, _, _ = collection
    ex = load_examples(out)
    label = search_labeller(ex.meta, "manifest", ex.meta["tactile_w"])
    lab, opt = label(ex.states)
    np.testing.assert_array_equal(lab, ex.labels)
    np.testing.assert_array_equal(opt, ex.optimal)
    # a mirror image is searched, not copied: with the FM the collection used, as the search gives it
    fm, _ = _fm_as_configured()
    m = ex.states[:5].copy()
    m[..., 1] = np.where(-m[..., 1] >= PAN_W / 2, -m[..., 1] - PAN_W, -m[..., 1])
    want = [short_term_search(s[~np.isnan(s[:, 0])], fm, TACTILE_W, CONFIG_COSTS).first_move for s in m]
    assert label(m)[0].tolist() == [NO_LABEL if w is None else int(w) for w in want]
    # the FM file is no longer the one that labelled the dataset, or the meta lacks the search: refused, one line
    for change, needle in ((lambda meta: meta.update(fm_sha256="0" * 64), "meta.fm_sha256: .* has changed"),
                           (lambda meta: meta.pop("search"), "meta.search: missing"),
                           (lambda meta: meta["search"].update(depth=0), "meta.search: SearchCosts.depth"),
                           (lambda meta: meta.update(fm_model="models/none.yaml"), "meta.fm_model: .* does not exist")):
        meta = yaml.safe_load(yaml.safe_dump(ex.meta))
        change(meta)
        with pytest.raises(IMDatasetError, match=needle) as err:
            search_labeller(meta, "manifest", 212.0)
        assert "\n" not in str(err.value) and str(err.value).startswith("manifest: ")


def test_stored_states_are_the_raw_segments_of_the_frames_the_camera_saw(collection):
    """Each frame re-rendered here from the stored true pose with the start's own camera
    Generator (sequence_rngs(seed, i)[2]) and segmented gives exactly the stored (w, x, y)
    and h: the raw segments, not the corrected state (which differs on these frames)."""
    from robot.perception import Perception
    from robot.sim.arrangement import Pose
    from robot.sim.omnicam import OmniCamera

    _, _, ds = collection
    cfg = load_config()
    # perception follows the mirror from frame to frame: the corrected state comes from a Perception of its own
    cam, perception, corrector = OmniCamera.from_config(cfg), Perception(cfg), Perception(cfg)
    corrected_differs = 0
    for index, seq in ds.sequences:
        arr = load_arrangement(IM / seq.info["set_up_file"], cfg.world)
        rng = sequence_rngs(SEED, index)[2]
        cam.frame_index = index * (STEPS + 1)     # each start's first frame number (the lab light's time of day)
        perception.restart(), corrector.restart()  # and each start's first frame perceived as a first frame
        for t in range(seq.n_steps):
            raw = cam.render(arr.obstacles, Pose(*seq.true_pose[t]), rng)
            segs = perception.segments(raw)
            n = len(segs)
            want = np.stack([segs["w"], segs["x"], segs["y"]], axis=-1).astype(float)
            np.testing.assert_array_equal(seq.states[t, :n], want)
            np.testing.assert_array_equal(seq.heights[t, :n], segs["h"].astype(float))
            assert np.isnan(seq.states[t, n:]).all()
            corrected_differs += int(not np.allclose(corrector.perceive(raw)[1], want))
    assert corrected_differs > 0


# ---------------------------------------------------------------------------- starts
def test_starts_stand_at_the_obstacles_centroid_facing_eight_directions(collection):
    _, _, ds = collection
    cfg = load_config()
    arr = load_arrangement(IM / "im-01.yaml", cfg.world)
    cx = sum(o.x for o in arr.obstacles) / len(arr.obstacles)
    cy = sum(o.y for o in arr.obstacles) / len(arr.obstacles)
    for k, seq in enumerate(ds):                     # starts 0, 1, 2: im-01 directions 0, 1, 2
        assert seq.arrangement == 0 and seq.start == k
        assert np.allclose(seq.true_pose[0, :2], (cx, cy), atol=1e-5)
        assert abs((seq.true_pose[0, 2] - (90.0 + 45.0 * k) + 180.0) % 360.0 - 180.0) < 1e-5
    p = start_pose(arr, 5, 8, 0.5)
    assert (p.x, p.y) == pytest.approx((cx / 2, cy / 2), abs=1e-6) and p.theta_deg == pytest.approx(-45.0)   # 90 + 5 * 45 = 315


# ---------------------------------------------------------------------------- the walk as it ran
def test_the_walk_executes_what_its_rules_decide_at_every_step(collection):
    """Replayed with the start's own Generator: each executed move is next_move of the stored
    state, and no F was executed with an obstacle ahead inside the margin."""
    _, _, ds = collection
    params = ImWalkParams.from_config(_cfg())
    assert params.near_w == TACTILE_W - load_config().collect_im.ring_margin_px
    for index, seq in ds.sequences:
        rng = sequence_rngs(SEED, index)[0]
        whys = {"random": 0, "seek": 0, "backoff": 0}
        for t in range(seq.n_steps):
            s = seq.states[t][~np.isnan(seq.states[t, :, 0])]
            m, why = next_move(rng, s, params)
            assert seq.moves[t] == m, (index, t)
            whys[why] += 1
            ahead = (s[:, 0] > params.near_w) & (np.abs(s[:, 1]) <= params.ahead_px)
            assert not (ahead.any() and m == Move.FORWARD)
        assert whys == {w: int(seq.info[f"moves_{w}"]) for w in whys}


# ---------------------------------------------------------------------------- summary, files
def test_summary_counts_from_the_files(collection):
    out, summary, _ = collection
    lab = np.concatenate([np.load(p, allow_pickle=False)["labels"] for p in sorted(out.glob("seq-*.npz"))])
    assert summary.labels == {"F": int(np.sum(lab == 0)), "L": int(np.sum(lab == 1)), "R": int(np.sum(lab == 2))}
    assert summary.infeasible == int(np.sum(lab == NO_LABEL)) and summary.steps == len(lab) == N_STARTS * STEPS
    text = "\n".join(summary.lines())
    assert "1300" in text and "2400" in text and "1100" in text and f"F: {summary.labels['F']:6d}" in text
    assert summary.stalls == 0
    # ties: labelled steps whose first costs have the least value more than once, counted from the files
    fc = np.concatenate([np.load(p, allow_pickle=False)["first_costs"] for p in sorted(out.glob("seq-*.npz"))])
    tied = int(np.sum((np.sum(fc == fc.min(axis=1, keepdims=True), axis=1) > 1) & (lab != NO_LABEL)))
    assert summary.tied == tied and f"tied: {tied} of the" in text
    assert summary.tie_break == "clearance" and "least clearance cost, chose" in text   # the configured rule


# ---------------------------------------------------------------------------- resume
def test_killed_halfway_and_rerun_it_resumes_with_the_same_dataset(collection, set_up_dir, tmp_path):
    out = tmp_path / "ds"
    cfg_file = tmp_path / "config.yaml"
    cfg_file.write_text(f"forward: {{tactile_w: {TACTILE_W}}}\n", encoding="utf-8")
    cmd = [sys.executable, "-m", "robot", "collect-im", "--config", str(cfg_file), "--out", str(out),
           "--starts", str(N_STARTS), "--steps", str(STEPS), "--seed", str(SEED), "--world-set", str(set_up_dir),
           "--no-progress"]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    kill_when_written(cmd, out / "seq-00001.npz", ROOT, env)
    before = sequence_files(out)
    assert {"seq-00000.npz", "seq-00001.npz"} <= set(before) and len(before) < N_STARTS
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in out.iterdir()) == ["manifest.yaml", "seq-00000.npz", "seq-00001.npz",
                                                     "seq-00002.npz"]
    assert_untouched(out, before)
    assert f"{N_STARTS} starts ({N_STARTS - len(before)} recorded now" in done.stdout
    _, _, ref = collection                        # the uninterrupted in-process run, same seed
    resumed = load_im_dataset(out)
    assert [i for i, _ in ref.sequences] == [i for i, _ in resumed.sequences] == list(range(N_STARTS))
    for (i, a), (j, b) in zip(ref.sequences, resumed.sequences):
        for key in ("states", "heights", "colors", "labels", "cost", "best", "moves"):
            np.testing.assert_array_equal(getattr(a, key), getattr(b, key))
        np.testing.assert_allclose(a.true_pose, b.true_pose, rtol=0, atol=1e-9)


def test_resuming_with_other_parameters_is_refused(collection, set_up_dir):
    from robot.errors import BadInputError

    out, _, _ = collection
    with pytest.raises(BadInputError, match="meta"):
        collect_im(_cfg(p_seek=0.5), out, N_STARTS, seed=SEED, progress=False, set_ups=set_up_dir)


# ---------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("args, config, needle", [
    (["--starts", "99"], None, "--starts: 99 is outside 0..16"),
    (["--steps", "0"], None, "--steps: 0 is below the minimum 1"),
    (["--seed", "-1"], None, "--seed: -1"),
    (["--time-scale", "1000"], None, "--time-scale: 1000.0 is above the maximum"),
    (["--world-set", "/nonexistent/im"], None, "/nonexistent/im: set-up folder not found (--world-set)"),
    ([], "collect_im: {set_ups: /nonexistent/im2}\n", "/nonexistent/im2: set-up folder not found (collect_im.set_ups)"),
    ([], "collect_im: {p_seek: 2}\n", "collect_im.p_seek: 2.0 is above the maximum 1.0"),
    (["--world-set", "CROWDED"], None, "robot starts inside obstacles[2]"),
])
def test_bad_flags_and_config_exit_2_with_one_line(tmp_path, set_up_dir, args, config, needle):
    if "CROWDED" in args:       # a set-up whose obstacle centroid is an obstacle's centre: no room to stand
        (tmp_path / "w").mkdir()
        (tmp_path / "w" / "crowded.yaml").write_text(
            "name: crowded\nrobot: {x: 0.0, y: 0.0, theta_deg: 90.0}\nobstacles:\n"
            "  - {x: -1.0, y: 1.0, color: red}\n  - {x: 1.0, y: 1.0, color: red}\n"
            "  - {x: 0.0, y: 1.0, color: green}\n", encoding="utf-8")
        args = ["--world-set", str(tmp_path / "w")]
    cmd = [sys.executable, "-m", "robot", "collect-im", "--out", str(tmp_path / "ds"), "--no-progress"]
    if "--world-set" not in args and "set_ups" not in (config or ""):
        cmd += ["--world-set", str(set_up_dir)]
    if config is not None:
        (tmp_path / "c.yaml").write_text(config, encoding="utf-8")
        cmd += ["--config", str(tmp_path / "c.yaml")]
    r = subprocess.run(cmd + args, cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)), capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], r.stderr
    assert not list((tmp_path / "ds").glob("seq-*.npz")) if (tmp_path / "ds").exists() else True


# ---------------------------------------------------------------------------- the operator
def test_real_robot_path_asks_the_operator_before_each_start(tmp_path, set_up_dir):
    """A real port (TCP to a simulated Pioneer) and an image-file camera: the operator is told,
    before each start, where each obstacle goes relative to the robot as that start faces
    (the centroid start, heading turned by 45 deg per direction); no true pose is recorded."""
    from robot.files.imagefile import write_image
    from robot.sim.omnicam import OmniCamera
    from robot.sim.transports import serve_tcp
    from robot.sim.world import World

    cfg0 = load_config()
    arr = load_arrangement(IM / "im-01.yaml", cfg0.world)
    image = tmp_path / "frame.png"
    write_image(image, OmniCamera.from_config(cfg0).render(arr.obstacles, arr.robot, np.random.default_rng(0)))
    world = World(arr, cfg0.world, cfg0.sim, np.random.default_rng(0))
    asked = []
    with serve_tcp(cfg0.sim, "127.0.0.1", 0, body=world) as srv:
        cfg = _cfg(port=srv.url)
        cfg = dataclasses.replace(cfg, camera=dataclasses.replace(cfg.camera, source=str(image)),
                                  collect_im=dataclasses.replace(cfg.collect_im, steps=1))
        collect_im(cfg, tmp_path / "ds", 2, seed=0, operator=asked.append, progress=False, set_ups=set_up_dir)
    assert len(asked) == 2 and all("im-01" in a for a in asked)
    cx = sum(o.x for o in arr.obstacles) / len(arr.obstacles)
    cy = sum(o.y for o in arr.obstacles) / len(arr.obstacles)
    for k, text in enumerate(asked):            # the first obstacle, from the start of direction k
        o = arr.obstacles[0]
        d = math.hypot(o.x - cx, o.y - cy)
        b = (math.degrees(math.atan2(o.y - cy, o.x - cx)) - (90.0 + 45.0 * k) + 180.0) % 360.0 - 180.0
        line = text.splitlines()[1]
        assert f"{d:.2f} m" in line and f"{abs(b):.0f} deg to the {'LEFT' if b > 0 else 'RIGHT'}" in line
    ds = load_im_dataset(tmp_path / "ds")
    assert ds.meta["world"] == "real" and len(ds) == 2
    for seq in ds:
        assert np.isnan(seq.true_pose).all() and seq.n_steps == 1
