"""The committed arrangements: regenerated bit for bit, and every rule checked independently.

The checks here do not reuse the generator's helpers: gaps come from sorting the obstacles
by bearing from the robot (the wall appears in order from left to right), visibility from
ray sampling, the labels from the ground-truth referee.
"""
import hashlib
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from robot.config import Config
from robot.sim.arrangement import Pose, arrangement_from_dict, load_arrangement
from robot.sim.groundtruth import passable
from tools.gen_arrangements import generate_all, write_files

ROOT = Path(__file__).resolve().parents[3] / "data" / "arrangements"
R = 0.20          # obstacle radius, m
D = 0.40          # obstacle diameter, m


def load_set(folder):
    return [load_arrangement(p, Config().world) for p in sorted((ROOT / folder).glob("*.yaml"))]


EXPERIMENT = load_set("experiment")
IM = load_set("im")
FM = load_set("fm")


def centres(arr):
    return np.array([(o.x, o.y) for o in arr.obstacles])


def bearing_sorted_gaps(arr):
    """Gaps (m) between obstacles that are neighbours in bearing seen from the robot, left to right."""
    r = arr.robot
    b = [math.atan2(o.y - r.y, o.x - r.x) - math.radians(r.theta_deg) for o in arr.obstacles]
    b = [(x + math.pi) % (2 * math.pi) - math.pi for x in b]
    order = sorted(range(len(b)), key=lambda i: -b[i])
    obs = [arr.obstacles[i] for i in order]
    return [math.hypot(a.x - c.x, a.y - c.y) - D for a, c in zip(obs, obs[1:])]


def visible_fraction_by_rays(arr, i, n=2000):
    """Fraction of rays from the robot through obstacle i that no nearer obstacle intercepts."""
    r = arr.robot
    c = centres(arr) - (r.x, r.y)
    d = np.hypot(c[:, 0], c[:, 1])
    half = math.asin(R / d[i])
    b = math.atan2(c[i, 1], c[i, 0])
    alpha = b + half * (2 * (np.arange(n) + 0.5) / n - 1)
    ux, uy = np.cos(alpha), np.sin(alpha)
    blocked = np.zeros(n, bool)
    for j in np.flatnonzero(d < d[i]):
        along = c[j, 0] * ux + c[j, 1] * uy
        perp = np.abs(c[j, 0] * uy - c[j, 1] * ux)
        blocked |= (along > 0) & (perp < R)
    return 1.0 - blocked.mean()


def overlapping_same_colour_pairs(arr):
    """Pairs (i, j) of same-coloured obstacles whose angular intervals, seen from the start, overlap."""
    r = arr.robot
    c = centres(arr) - (r.x, r.y)
    d = np.hypot(c[:, 0], c[:, 1])
    b = np.degrees(np.arctan2(c[:, 1], c[:, 0]))
    half = np.degrees(np.arcsin(R / d))
    out = []
    for i in range(len(c)):
        for j in range(i + 1, len(c)):
            db = (b[i] - b[j] + 180.0) % 360.0 - 180.0
            if abs(db) < half[i] + half[j] and arr.obstacles[i].color == arr.obstacles[j].color:
                out.append((i, j))
    return out


# --------------------------------------------------------------------------- reproducibility
@pytest.fixture(scope="module")
def seed0():
    """The committed tree: the experiment set with free colours, the collection sets with separated ones."""
    exp = generate_all(seed=0, profile="paper", colors="free", sets=("experiment",))[0]
    coll = generate_all(seed=0, profile="paper", colors="separated", sets=("fm", "im"))[0]
    return {**exp, **coll}


def test_generator_reproduces_committed_files_bit_for_bit(tmp_path, seed0):
    write_files(seed0, tmp_path)
    made = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*.yaml"))
    committed = sorted(p.relative_to(ROOT) for p in ROOT.rglob("*.yaml"))
    assert made == committed
    for rel in made:
        assert (tmp_path / rel).read_bytes() == (ROOT / rel).read_bytes(), rel


# sha256 of the experiment set committed before issue 22 (main fdc0de8, separated colours): the 60
# files' bytes in sorted name order, each preceded by its name and a NUL
OLD_EXPERIMENT_SHA256 = "15a5ac0d47675dcd5618e0c3f46c8315fe83757636fa8d36aab22cbfeefe8b51"


def set_digest(files, folder):
    h = hashlib.sha256()
    for rel in sorted(r for r in files if r.startswith(folder + "/")):
        h.update(rel.encode() + b"\0" + files[rel].encode())
    return h.hexdigest()


def test_paper_profile_separated_colours_remakes_the_old_experiment_set():
    files = generate_all(seed=0, profile="paper", colors="separated", sets=("experiment",))[0]
    assert len(files) == 60
    assert set_digest(files, "experiment") == OLD_EXPERIMENT_SHA256


def test_another_seed_gives_other_arrangements(seed0):
    a = seed0
    b, _ = generate_all(seed=1, colors="separated")
    assert a["im/im-01.yaml"] != b["im/im-01.yaml"]
    assert a["fm/fm-001.yaml"] == b["fm/fm-001.yaml"]       # the FM grid is systematic
    c, _ = generate_all(seed=1, sets=("experiment",))
    assert all(a[k] != c[k] for k in c)


# --------------------------------------------------------------------------- the experiment set
def test_experiment_counts_names_and_labels():
    names = [a.name for a in EXPERIMENT]
    assert sorted(names) == sorted([f"dead_end-{i:02d}" for i in range(1, 21)]
                                   + [f"corridor-{i:02d}" for i in range(1, 41)])
    for arr, path in zip(EXPERIMENT, sorted((ROOT / "experiment").glob("*.yaml"))):
        assert arr.name == path.stem
        assert arr.label == arr.name.split("-")[0]
        assert len(arr.obstacles) == 10
        assert arr.robot == Pose(0.0, 0.0, 90.0)


@pytest.mark.parametrize("arr", EXPERIMENT + IM, ids=lambda a: a.name)
def test_label_equals_ground_truth(arr):
    assert passable(arr) is (arr.label == "corridor")


@pytest.mark.parametrize("arr", EXPERIMENT, ids=lambda a: a.name)
def test_extent(arr):
    c = centres(arr)
    assert c[:, 1].max() <= 3.0                     # at most 3 m deep from the robot
    assert c[:, 0].max() - c[:, 0].min() <= 4.0     # at most 4 m across
    assert np.hypot(c[:, 0], c[:, 1]).max() <= 4.0  # within 4 m of the robot
    # the robot stands in the entrance: the outermost obstacles left and right are level with it
    left, right = c[np.argmin(c[:, 0])], c[np.argmax(c[:, 0])]
    level = c[np.abs(c[:, 1]) < 0.05]
    assert np.any(level[:, 0] < 0) and np.any(level[:, 0] > 0)
    assert left[1] >= -0.05 and right[1] >= -0.05


@pytest.mark.parametrize("arr", EXPERIMENT, ids=lambda a: a.name)
def test_every_obstacle_at_least_half_visible(arr):
    for i in range(len(arr.obstacles)):
        assert visible_fraction_by_rays(arr, i) >= 0.5, (arr.name, i)


@pytest.mark.parametrize("arr", EXPERIMENT, ids=lambda a: a.name)
def test_gap_constraints(arr):
    gaps = bearing_sorted_gaps(arr)
    assert len(gaps) == 9 and min(gaps) > 0.0
    exits = [g for g in gaps if g > 0.55]
    if arr.label == "dead_end":
        assert exits == []                           # dead ends: every gap at most 0.55 m
    else:
        assert 1 <= len(exits) <= 2                  # one, rarely two, exits
        assert all(0.85 <= g <= 1.10 for g in exits)


def test_rarely_two_exits(wide):
    # over the committed set's 40 corridors and a wide set's 40: one exit, a few with two
    n_two = sum(sum(g > 0.60 for g in bearing_sorted_gaps(a)) == 2 for a in EXPERIMENT + wide if a.label == "corridor")
    assert 1 <= n_two <= 16


@pytest.mark.parametrize("arr", IM, ids=lambda a: a.name)
def test_separated_colours_angular_neighbours_differ(arr):
    # the IM set keeps the old rule: same-coloured obstacles that touch in the panorama differ
    assert overlapping_same_colour_pairs(arr) == []


def test_free_colours_put_same_coloured_obstacles_side_by_side_in_view():
    # a lab paints its obstacles without looking where the robot stands: with 10 obstacles and 3
    # colours most sets have many such pairs (60 arrangements: dozens); some are dead ends
    with_pair = [a for a in EXPERIMENT if overlapping_same_colour_pairs(a)]
    assert len(with_pair) >= 10
    assert any(a.label == "dead_end" for a in with_pair)
    colours = [o.color for a in EXPERIMENT for o in a.obstacles]
    for c in ("red", "green", "yellow"):                      # uniform: 200 each, give or take
        assert 150 <= colours.count(c) <= 250


def test_shapes_are_varied():
    heads = [p.read_text().splitlines()[0] for p in sorted((ROOT / "experiment").glob("*.yaml"))]
    for family in ("straight", "funnel", "bent", "offset"):
        assert sum(h.startswith(f"# {family};") for h in heads) >= 10


# --------------------------------------------------------------------------- collection set-ups
def test_im_set():
    assert [a.name for a in IM] == [f"im-{i:02d}" for i in range(1, 7)]
    assert all(8 <= len(a.obstacles) <= 12 for a in IM)
    assert {a.label for a in IM} == {"corridor", "dead_end"}


def test_fm_set_is_a_systematic_grid():
    assert len(FM) == 120
    seen = set()
    counts = {1: 0, 2: 0}
    for arr in FM:
        assert 1 <= len(arr.obstacles) <= 2
        counts[len(arr.obstacles)] += 1
        c = centres(arr)
        d = np.hypot(c[:, 0] - arr.robot.x, c[:, 1] - arr.robot.y)
        assert np.all((d >= 0.5 - 1e-3) & (d <= 4.0 + 1e-3))      # files hold millimetres
        # the first obstacle's distance and its bearing relative to the robot's heading
        bearing = (math.degrees(math.atan2(c[0, 1], c[0, 0])) - arr.robot.theta_deg) % 360.0
        seen.add((round(float(d[0]), 3), round(bearing) % 360))
    assert len(seen) == 120                              # every (distance, orientation) once
    assert len({s[0] for s in seen}) == 8 and len({s[1] for s in seen}) == 15
    assert counts[1] == 60 and counts[2] == 60


# --------------------------------------------------------------------------- the wide profile
WIDE_SEED = 22


def arrangements_of(files, world):
    out = []
    for rel in sorted(files):
        data = yaml.safe_load(files[rel])
        out.append(arrangement_from_dict(data, rel, world))
    return out


@pytest.fixture(scope="module")
def wide_files():
    return generate_all(seed=WIDE_SEED, profile="wide", sets=("experiment",))[0]


@pytest.fixture(scope="module")
def wide(wide_files):
    return arrangements_of(wide_files, Config().world)


def test_wide_counts_names_labels(wide):
    assert sorted(a.name for a in wide) == sorted([f"dead_end-{i:02d}" for i in range(1, 21)]
                                                 + [f"corridor-{i:02d}" for i in range(1, 41)])
    n = [len(a.obstacles) for a in wide]
    assert min(n) >= 8 and max(n) <= 14
    assert len(set(n)) >= 5 and 8 in n and 14 in n          # spread over the range, not one count


def test_wide_start_poses(wide):
    # the arrangement frame: the mouth obstacles (the chain's first and last) level with y = 0
    ys = np.array([a.robot.y for a in wide])
    xs = np.array([a.robot.x for a in wide])
    off = np.array([a.robot.theta_deg - 90.0 for a in wide])
    assert ys.min() >= -1.0 and ys.max() <= 0.5
    assert np.abs(xs).max() <= 0.1
    assert np.abs(off).max() <= 15.0
    # the whole range is used: well before the mouth, inside it, headings well off the axis both ways
    assert (ys < -0.6).sum() >= 3 and (ys > 0.2).sum() >= 3
    assert (off < -10).sum() >= 3 and (off > 10).sum() >= 3


@pytest.mark.parametrize("i", range(60))
def test_wide_label_equals_ground_truth_from_its_start(wide, i):
    arr = wide[i]
    assert passable(arr) is (arr.label == "corridor")


def test_wide_gaps(wide):
    # gaps between neighbours in bearing seen from the file's start pose (the chain is star-shaped from it)
    for arr in wide:
        gaps = bearing_sorted_gaps(arr)
        assert len(gaps) == len(arr.obstacles) - 1 and min(gaps) > 0.0, arr.name
        exits = [g for g in gaps if g > 0.60]
        if arr.label == "dead_end":
            assert exits == [], arr.name                      # dead ends: every gap at most 0.60 m
        else:
            assert 1 <= len(exits) <= 2, arr.name
            assert all(0.80 <= g <= 1.20 for g in exits), (arr.name, exits)
    # the new ranges are reached: dead-end gaps above the paper's 0.55 m, exits below its 0.85 m
    all_gaps = [g for a in wide for g in bearing_sorted_gaps(a)]
    assert any(0.55 < g <= 0.60 for g in all_gaps)
    assert any(0.80 <= g < 0.85 for g in all_gaps)


def test_wide_extent_and_visibility(wide):
    depth, across, rng_ = [], [], []
    for arr in wide:
        c = centres(arr)
        r = arr.robot
        depth.append(c[:, 1].max())
        across.append(np.ptp(c[:, 0]))
        rng_.append(np.hypot(c[:, 0] - r.x, c[:, 1] - r.y).max())
        assert c[:, 1].min() >= -0.03, arr.name                 # nothing behind the mouth line
        # star-shaped from the start: the wall (the file's order) appears from left to right
        b = np.degrees(np.arctan2(c[:, 1] - r.y, c[:, 0] - r.x)) - r.theta_deg
        assert np.all(np.diff((b + 180.0) % 360.0 - 180.0) < 0), arr.name
        for i in range(len(arr.obstacles)):                     # at least half of each visible from the start
            assert visible_fraction_by_rays(arr, i, n=400) >= 0.5 - 0.01, (arr.name, i)
    assert max(depth) <= 4.5 and max(across) <= 5.0 and max(rng_) <= 5.0
    assert max(depth) > 3.0 and max(across) > 3.5 and max(rng_) > 4.0   # beyond the paper's set-up


def test_wide_free_and_separated_colours():
    free = arrangements_of(generate_all(seed=WIDE_SEED + 1, profile="wide", colors="free", sets=("im",))[0],
                           Config().world)
    sep = arrangements_of(generate_all(seed=WIDE_SEED + 1, profile="wide", colors="separated",
                                       sets=("experiment",))[0], Config().world)
    assert any(overlapping_same_colour_pairs(a) for a in free)
    assert all(overlapping_same_colour_pairs(a) == [] for a in sep)


def test_wide_same_seed_same_files_another_seed_other_files(wide_files):
    again = generate_all(seed=WIDE_SEED, profile="wide", sets=("experiment",))[0]
    assert again == wide_files
    other = generate_all(seed=WIDE_SEED + 2, profile="wide", sets=("experiment",))[0]
    assert other.keys() == wide_files.keys() and all(other[k] != wide_files[k] for k in other)


def test_command_line_makes_only_the_sets_asked(tmp_path, wide_files):
    from tools.gen_arrangements.__main__ import main

    assert main(["--seed", str(WIDE_SEED), "--out", str(tmp_path), "--profile", "wide", "--sets", "experiment"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["experiment"]
    for rel, text in wide_files.items():
        assert (tmp_path / rel).read_text(encoding="utf-8") == text
    with pytest.raises(SystemExit) as e:
        main(["--out", str(tmp_path), "--sets", "experiment,walls"])
    assert e.value.code == 2
