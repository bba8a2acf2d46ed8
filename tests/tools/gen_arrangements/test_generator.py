"""The committed arrangements: regenerated bit for bit, and every rule checked independently.

The checks here do not reuse the generator's helpers: gaps come from sorting the obstacles
by bearing from the robot (the wall appears in order from left to right), visibility from
ray sampling, the labels from the ground-truth referee.
"""
import math
from pathlib import Path

import numpy as np
import pytest

from robot.config import Config
from robot.sim.arrangement import Pose, load_arrangement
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


# --------------------------------------------------------------------------- reproducibility
@pytest.fixture(scope="module")
def seed0():
    return generate_all(seed=0)[0]


def test_generator_reproduces_committed_files_bit_for_bit(tmp_path, seed0):
    write_files(seed0, tmp_path)
    made = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*.yaml"))
    committed = sorted(p.relative_to(ROOT) for p in ROOT.rglob("*.yaml"))
    assert made == committed
    for rel in made:
        assert (tmp_path / rel).read_bytes() == (ROOT / rel).read_bytes(), rel


def test_another_seed_gives_other_arrangements(seed0):
    a = seed0
    b, _ = generate_all(seed=1)
    assert a["experiment/corridor-01.yaml"] != b["experiment/corridor-01.yaml"]
    assert a["fm/fm-001.yaml"] == b["fm/fm-001.yaml"]       # the FM grid is systematic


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


def test_rarely_two_exits():
    n_two = sum(sum(g > 0.55 for g in bearing_sorted_gaps(a)) == 2 for a in EXPERIMENT if a.label == "corridor")
    assert 1 <= n_two <= 12


@pytest.mark.parametrize("arr", EXPERIMENT + IM, ids=lambda a: a.name)
def test_angular_neighbours_differ_in_colour(arr):
    # same-coloured obstacles that touch in the panorama would be segmented as one
    c = centres(arr)
    d = np.hypot(c[:, 0], c[:, 1])
    b = np.degrees(np.arctan2(c[:, 1], c[:, 0]))
    half = np.degrees(np.arcsin(R / d))
    for i in range(len(c)):
        for j in range(i + 1, len(c)):
            if abs(b[i] - b[j]) < half[i] + half[j]:
                assert arr.obstacles[i].color != arr.obstacles[j].color, (arr.name, i, j)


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
