"""The generator of the committed obstacle arrangements under data/arrangements/ (deterministic per seed).

The command line is tools/gen_arrangements/__main__.py (``python -m tools.gen_arrangements``).

* ``experiment/`` -- the paper's test set (Sect. 4.2): 20 dead ends (``dead_end-01..20``) and
  40 corridors (``corridor-01..40``), 10 obstacles each.  Every arrangement is a wall of 10
  obstacles (a chain) running from the obstacle level with the robot on its left, around, to the
  one level with it on its right; the robot stands IN the entrance at (0, 0, 90).  Shapes:
  straight, funnel, bent, offset (cycled).  Gaps (free space between surfaces) along the chain
  are 0.08-0.55 m, except for corridors' one (p = 0.15: two) exit gaps of 0.85-1.10 m.
  Obstacle centres lie at most 3 m ahead of the robot, within 4 m across and 4 m of the robot;
  every obstacle keeps >= 55 % of its angular width unoccluded by nearer ones (the rule is
  >= 50 %; the margin guards perception); the chain is star-shaped from the robot (bearings
  strictly decrease along it, so it appears in order from left to right); angularly adjacent
  obstacles get different colours (segmentation would merge them).  A candidate whose ground
  truth (robot/sim/groundtruth.py) disagrees with its intended label is redrawn.
* ``fm/`` -- forward-model collection set-ups (Sect. 3.2): 120 set-ups on a systematic grid of
  8 distances (0.5-4 m) x 15 initial orientations (24 deg steps); half of them (checkerboard)
  with a second obstacle at another distance and 75 deg away.  No randomness.
* ``im/`` -- inverse-model collection set-ups (Sect. 3.3.2): 6 arrangements of 10 obstacles,
  corridors and dead ends alternating, with wider mouths to leave room for 100 random steps.

Coordinates are rounded to millimetres before every check, so the files hold exactly what
was checked.  Each file starts with a comment naming the shape and its chain gaps.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robot.config import WorldConfig
from robot.sim.groundtruth import passable
from robot.sim.arrangement import COLORS, Arrangement, Obstacle, Pose, dump_arrangement, rounded

N_OBSTACLES = 10
FAMILIES = ("straight", "funnel", "bent", "offset")
WALL_GAP = (0.08, 0.55)          # m, free space between neighbours in a wall
EXIT_GAP = (0.85, 1.10)          # m, a corridor's exit
TWO_EXITS_P = 0.15               # "one (or rarely two) gaps"
MAX_DEPTH = 3.0                  # m ahead of the robot (centres)
MAX_ACROSS = 4.0                 # m across (centres)
MAX_RANGE = 4.0                  # m from the robot (centres)
MIN_VISIBLE = 0.55               # fraction of the angular width not hidden by nearer obstacles
COLOR_MARGIN_DEG = 3.0           # obstacles closer than this in bearing get different colours
START = Pose(0.0, 0.0, 90.0)
MAX_TRIES = 20000                # per arrangement
COLOR_MODES = ("free", "separated")


@dataclass(frozen=True)
class Profile:
    """The ranges an arrangement is drawn from (m, degrees); the arrangement frame has the mouth
    line at y = 0 (the two mouth obstacles level with it) and the arrangement's axis along +y.

    n_obstacles : (lo, hi) obstacles, both included.
    wall_gap, exit_gap : (lo, hi) free space between neighbours in the wall / at a corridor's exit.
    max_depth : centres at most this far ahead of the mouth line; max_across : their x spread;
        max_range : centres at most this far from the start.
    mouth, roomy_mouth : (lo, hi) distance of each mouth obstacle from the axis (experiment / IM sets).
    start_ahead : (lo, hi) the start along the axis from the mouth line (- = before the mouth);
        start_across : (lo, hi) sideways from the axis; heading_off_deg : the start heading is
        90 deg + U(-heading_off_deg, heading_off_deg).
    min_visible : fraction of each obstacle's angular width that nearer ones may not hide, from the start.
    """

    name: str
    n_obstacles: tuple = (N_OBSTACLES, N_OBSTACLES)
    wall_gap: tuple = WALL_GAP
    exit_gap: tuple = EXIT_GAP
    max_depth: float = MAX_DEPTH
    max_across: float = MAX_ACROSS
    max_range: float = MAX_RANGE
    mouth: tuple = (0.62, 1.15)
    roomy_mouth: tuple = (0.9, 1.2)
    start_ahead: tuple = (0.0, 0.0)
    start_across: tuple = (0.0, 0.0)
    heading_off_deg: float = 0.0
    min_visible: float = MIN_VISIBLE

    @property
    def fixed_start(self) -> bool:
        """Every start is START (the paper's set-up: the robot in the mouth, along the axis)."""
        return self.start_ahead == (0.0, 0.0) and self.start_across == (0.0, 0.0) and self.heading_off_deg == 0.0


PAPER = Profile("paper")
# The camera resolves an obstacle (area >= 150 px) out to about 6 m and the FM was collected out
# to 4 m: centres stay within 5 m of the start, 4.5 m deep and 5 m across.
WIDE = Profile("wide", n_obstacles=(8, 14), wall_gap=(0.08, 0.60), exit_gap=(0.80, 1.20),
               max_depth=4.5, max_across=5.0, max_range=5.0, mouth=(0.62, 1.8), roomy_mouth=(0.9, 1.8),
               start_ahead=(-1.0, 0.5), start_across=(-0.1, 0.1), heading_off_deg=15.0, min_visible=0.5)
PROFILES = {p.name: p for p in (PAPER, WIDE)}


@dataclass
class Stats:
    """Candidates drawn and why they were rejected, per set."""

    accepted: int = 0
    rejected: dict = field(default_factory=dict)
    groundtruth_calls: int = 0
    groundtruth_s: float = 0.0

    def reject(self, why: str) -> None:
        self.rejected[why] = self.rejected.get(why, 0) + 1


# --------------------------------------------------------------------------- geometry helpers
def rel_bearings(pts: np.ndarray, pose: Pose = START) -> np.ndarray:
    """Bearing of each point relative to the robot's heading, degrees, + = left, in (-180, 180]."""
    b = np.degrees(np.arctan2(pts[:, 1] - pose.y, pts[:, 0] - pose.x)) - pose.theta_deg
    return (b + 180.0) % 360.0 - 180.0


def visible_fractions(pts: np.ndarray, radius: float, pose: Pose = START) -> np.ndarray:
    """Fraction of each obstacle's angular interval (seen from the robot) not covered by nearer ones.

    pts: (n, 2) centres in m.  Returns (n,) in [0, 1].
    """
    d = np.hypot(pts[:, 0] - pose.x, pts[:, 1] - pose.y)
    b = rel_bearings(pts, pose)
    half = np.degrees(np.arcsin(np.clip(radius / d, 0.0, 1.0)))
    out = np.ones(len(pts))
    for i in range(len(pts)):
        covers = []
        for j in np.flatnonzero(d < d[i]):
            c = (b[j] - b[i] + 180.0) % 360.0 - 180.0          # j's centre relative to i's
            lo, hi = max(c - half[j], -half[i]), min(c + half[j], half[i])
            if hi > lo:
                covers.append((lo, hi))
        covered, end = 0.0, -math.inf
        for lo, hi in sorted(covers):                           # length of the union
            lo = max(lo, end)
            if hi > lo:
                covered += hi - lo
                end = hi
        out[i] = 1.0 - covered / (2 * half[i])
    return out


def assign_colors(pts: np.ndarray, radius: float, rng: np.random.Generator, pose: Pose = START) -> list | None:
    """Colours such that obstacles whose angular intervals overlap (within a margin) differ.

    Interval-graph greedy colouring in order of the intervals' left ends: any free colour
    works, so it is drawn at random.  None if three colours do not suffice.
    """
    d = np.hypot(pts[:, 0] - pose.x, pts[:, 1] - pose.y)
    b = rel_bearings(pts, pose)
    half = np.degrees(np.arcsin(np.clip(radius / d, 0.0, 1.0))) + COLOR_MARGIN_DEG / 2
    lo, hi = b - half, b + half
    colors: list = [None] * len(pts)
    for i in np.argsort(lo, kind="stable"):
        taken = {colors[j] for j in range(len(pts)) if colors[j] is not None and lo[j] < hi[i] and lo[i] < hi[j]}
        free = [c for c in COLORS if c not in taken]
        if not free:
            return None
        colors[i] = free[int(rng.integers(len(free)))]
    return colors


def polyline_points(path: np.ndarray, arc: np.ndarray) -> np.ndarray:
    """Points at arc-length positions ``arc`` (m) along polyline ``path`` ((m, 2))."""
    seg = np.diff(path, axis=0)
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(seg[:, 0], seg[:, 1]))])
    x = np.interp(arc, cum, path[:, 0])
    y = np.interp(arc, cum, path[:, 1])
    return np.stack([x, y], axis=1)


def path_length(path: np.ndarray) -> float:
    seg = np.diff(path, axis=0)
    return float(np.sum(np.hypot(seg[:, 0], seg[:, 1])))


# --------------------------------------------------------------------------- shape families
def wall_path(family: str, q: float, p: dict) -> np.ndarray:
    """The wall's polyline from the left mouth obstacle to the right one; ``q`` is its free length (m).

    Every family's length is L(0) + 2 q (q lengthens both side walls).
    """
    al, ar = p["al"], p["ar"]
    if family == "straight":
        return np.array([(-al, 0), (-al, q), (ar, q), (ar, 0)], float)
    if family == "funnel":       # side walls converge or diverge towards the far end
        cl, cr = p["cl"], p["cr"]
        # q is the wall length; depth follows from the lateral change
        hl = math.sqrt(max(q * q - (cl - al) ** 2, 0.0))
        hr = math.sqrt(max(q * q - (cr - ar) ** 2, 0.0))
        h = min(hl, hr)
        return np.array([(-al, 0), (-cl, h), (cr, h), (ar, 0)], float)
    if family == "bent":         # straight to d1, then the corridor turns by phi (+ = to the right)
        d1, phi = p["d1"], math.radians(p["phi"])
        u = np.array([math.sin(phi), math.cos(phi)])
        lt, rt = np.array([-al, d1]), np.array([ar, d1])
        return np.array([(-al, 0), lt, lt + q * u, rt + q * u, rt, (ar, 0)], float)
    if family == "offset":       # straight to d1, a diagonal jog by o sideways over t, straight on
        d1, o, t = p["d1"], p["o"], p["t"]
        return np.array([(-al, 0), (-al, d1), (-al + o, d1 + t), (-al + o, d1 + t + q),
                         (ar + o, d1 + t + q), (ar + o, d1 + t), (ar, d1), (ar, 0)], float)
    raise ValueError(family)


def draw_shape(family: str, rng: np.random.Generator, roomy: bool, profile: Profile = PAPER) -> dict:
    """Random parameters of a shape family (m, degrees)."""
    mouth = profile.roomy_mouth if roomy else profile.mouth
    p = {"al": rng.uniform(*mouth), "ar": rng.uniform(*mouth)}
    if family == "funnel":
        # converge (narrow far end) or diverge (wide far end), each side on its own
        p["cl"] = rng.uniform(0.3, 0.45) + (rng.random() < 0.6) * rng.uniform(0.6, 1.5)
        p["cr"] = rng.uniform(0.3, 0.45) + (rng.random() < 0.6) * rng.uniform(0.6, 1.5)
    elif family == "bent":
        p["d1"] = rng.uniform(0.6, 1.4)
        p["phi"] = rng.choice([-1.0, 1.0]) * rng.uniform(12.0, 30.0)
    elif family == "offset":
        p["d1"] = rng.uniform(0.5, 1.2)
        p["o"] = rng.choice([-1.0, 1.0]) * rng.uniform(0.35, 0.8)
        p["t"] = rng.uniform(0.6, 1.0)
    return p


def draw_gaps(label: str, rng: np.random.Generator, n: int = N_OBSTACLES,
              profile: Profile = PAPER) -> tuple[np.ndarray, list[int]]:
    """The n - 1 chain gaps (m) and the indices of the exit gaps (corridors)."""
    gaps = rng.uniform(0.15, profile.wall_gap[1] - 0.02, n - 1)
    exits: list[int] = []
    if label == "corridor":
        weights = np.array([0.5] + [1.0] * (n - 3) + [0.5])
        n_exits = 2 if rng.random() < TWO_EXITS_P else 1
        exits = sorted(int(i) for i in rng.choice(n - 1, n_exits, replace=False, p=weights / weights.sum()))
        gaps[exits] = rng.uniform(profile.exit_gap[0] + 0.02, profile.exit_gap[1] - 0.02, n_exits)
    return gaps, exits


def draw_start(rng: np.random.Generator, profile: Profile) -> Pose:
    """The robot's start pose, arrangement frame (mm and milli-degrees, as the file holds it)."""
    if profile.fixed_start:
        return START                                                 # no draws: the paper's set-up
    y = rng.uniform(*profile.start_ahead)
    x = rng.uniform(*profile.start_across)
    theta = 90.0 + rng.uniform(-profile.heading_off_deg, profile.heading_off_deg)
    return Pose(round(float(x), 3), round(float(y), 3), round(float(theta), 3))


def draw_colors(pts: np.ndarray, radius: float, rng: np.random.Generator, pose: Pose, mode: str) -> list | None:
    """'free': each obstacle's colour uniform from COLORS, whatever stands beside it (a lab's way);
    'separated': :func:`assign_colors` (obstacles overlapping in view from the start differ)."""
    if mode == "separated":
        return assign_colors(pts, radius, rng, pose)
    if mode == "free":
        return [COLORS[int(i)] for i in rng.integers(len(COLORS), size=len(pts))]
    raise ValueError(f"colours {mode!r}: expected one of {', '.join(COLOR_MODES)}")


# --------------------------------------------------------------------------- candidates
def check_candidate(pts: np.ndarray, exits: list[int], obstacle_d: float, disc_d: float,
                    robot_r: float, start: Pose = START, profile: Profile = PAPER) -> str | None:
    """Why the chain ``pts`` ((n, 2), in chain order, mm-rounded) breaks a rule, or None.

    The rules that look from the robot (start blocked, range, star-shaped, occluded) look from
    ``start``; depth, across and 'behind the mouth' are the arrangement's own (mouth line y = 0).
    """
    r = obstacle_d / 2
    g = np.hypot(*np.diff(pts, axis=0).T) - obstacle_d
    wall = np.ones(len(g), bool)
    wall[exits] = False
    if np.any(g[wall] < profile.wall_gap[0]) or np.any(g[wall] > profile.wall_gap[1]):
        return "wall gap out of range"
    if np.any(g[~wall] < profile.exit_gap[0]) or np.any(g[~wall] > profile.exit_gap[1]):
        return "exit gap out of range"
    pair = np.hypot(pts[:, None, 0] - pts[None, :, 0], pts[:, None, 1] - pts[None, :, 1])
    np.fill_diagonal(pair, np.inf)
    if np.min(pair) < obstacle_d + profile.wall_gap[0]:
        return "obstacles too close"
    d = np.hypot(pts[:, 0] - start.x, pts[:, 1] - start.y)
    if np.min(d) < disc_d / 2 + r + 0.03 or np.min(d) < robot_r + r + 0.05:
        return "start blocked"
    if (np.max(pts[:, 1]) > profile.max_depth or np.ptp(pts[:, 0]) > profile.max_across
            or np.max(d) > profile.max_range):
        return "too large"
    if np.min(pts[:, 1]) < -0.03:
        return "behind the mouth"
    if np.any(np.diff(rel_bearings(pts, start)) >= 0):
        return "not star-shaped"
    if np.min(visible_fractions(pts, r, start)) < profile.min_visible:
        return "occluded"
    return None


def chain_candidate(family: str, label: str, rng: np.random.Generator, roomy: bool,
                    cfg: WorldConfig, profile: Profile = PAPER,
                    n: int = N_OBSTACLES) -> tuple[np.ndarray | None, list[int], str]:
    """Draw one chain of ``n`` obstacle centres ((n, 2), chain order) or (None, [], why not)."""
    p = draw_shape(family, rng, roomy, profile)
    gaps, exits = draw_gaps(label, rng, n, profile)
    spacing = gaps + cfg.obstacle_diameter_m
    total = float(np.sum(spacing))
    l0 = path_length(wall_path(family, 0.0, p))
    l1 = path_length(wall_path(family, 1.0, p))
    q = (total - l0) / (l1 - l0) if l1 != l0 else -1.0
    # the funnel's length is not affine in q near q = |c - a|: refine by a few secant steps
    for _ in range(6):
        path = wall_path(family, q, p)
        err = path_length(path) - total
        if abs(err) < 1e-6 or q <= 0:
            break
        q -= err / 2.0
    if q < 0.3:
        return None, [], "shape too short"
    path = wall_path(family, q, p)
    arc = np.concatenate([[0.0], np.cumsum(spacing)])
    arc[-1] = path_length(path)
    pts = polyline_points(path, arc)
    pts[1:-1] += rng.normal(0.0, 0.03, (n - 2, 2))                   # placement jitter
    pts[[0, -1], 1] += rng.uniform(-0.02, 0.02, 2)                   # "level with" the mouth line, by eye
    pts = np.round(pts, 3)
    return pts, exits, ""


def make_arrangement(name: str, label: str, family: str, rng: np.random.Generator, stats: Stats,
                     cfg: WorldConfig, roomy: bool = False, profile: Profile = PAPER,
                     colors: str = "separated") -> tuple[Arrangement, str]:
    """Draw candidates until one passes every rule and its ground truth from its start equals ``label``.

    The number of obstacles is drawn once per arrangement (uniform over the profile's range, so
    the rules do not thin out the long chains); shape, gaps and start anew for every candidate.
    """
    lo, hi = profile.n_obstacles
    n = int(rng.integers(lo, hi + 1)) if hi > lo else lo
    for _ in range(MAX_TRIES):
        pts, exits, why = chain_candidate(family, label, rng, roomy, cfg, profile, n)
        if pts is None:
            stats.reject(why)
            continue
        start = draw_start(rng, profile)
        why = check_candidate(pts, exits, cfg.obstacle_diameter_m, cfg.passage_disc_m, cfg.robot_radius_m,
                              start, profile)
        if why:
            stats.reject(why)
            continue
        cols = draw_colors(pts, cfg.obstacle_diameter_m / 2, rng, start, colors)
        if cols is None:
            stats.reject("three colours do not suffice")
            continue
        arr = rounded(Arrangement(name, label, start, tuple(Obstacle(float(x), float(y), c)
                                                           for (x, y), c in zip(pts, cols))))
        t0 = time.perf_counter()
        ok = passable(arr, cfg.passage_disc_m, cfg.obstacle_diameter_m)
        stats.groundtruth_s += time.perf_counter() - t0
        stats.groundtruth_calls += 1
        if ok != (label == "corridor"):
            stats.reject("ground truth disagrees")
            continue
        stats.accepted += 1
        gaps = np.hypot(*np.diff(pts, axis=0).T) - cfg.obstacle_diameter_m
        made = ([f"profile {profile.name}"] if profile is not PAPER else []) + \
               ([f"colours {colors}"] if colors != "separated" else [])
        header = (f"# {family}; chain gaps (m): {' '.join(f'{g:.2f}' for g in gaps)}"
                  + (f"; exit gap(s) at {', '.join(str(e + 1) for e in exits)}" if exits else "")
                  + "".join(f"; {m}" for m in made) + "\n")
        return arr, header
    raise RuntimeError(f"{name}: no {family} {label} found in {MAX_TRIES} candidates")


# --------------------------------------------------------------------------- the three sets
def experiment_set(rng: np.random.Generator, stats: Stats, cfg: WorldConfig, profile: Profile = PAPER,
                   colors: str = "separated") -> list[tuple[Arrangement, str]]:
    """20 dead ends then 40 corridors (Sect. 4.2), shapes cycled through FAMILIES."""
    out = []
    for label, n in (("dead_end", 20), ("corridor", 40)):
        for i in range(n):
            out.append(make_arrangement(f"{label}-{i + 1:02d}", label, FAMILIES[i % len(FAMILIES)], rng, stats, cfg,
                                        profile=profile, colors=colors))
    return out


def im_set(rng: np.random.Generator, stats: Stats, cfg: WorldConfig, profile: Profile = PAPER,
           colors: str = "separated") -> list[tuple[Arrangement, str]]:
    """6 roomy arrangements for the IM collection (Sect. 3.3.2), labels alternating."""
    out = []
    for i in range(6):
        label = ("corridor", "dead_end")[i % 2]
        arr, header = make_arrangement(f"im-{i + 1:02d}", label, FAMILIES[i % len(FAMILIES)], rng, stats, cfg,
                                       roomy=True, profile=profile, colors=colors)
        out.append((arr, header))
    return out


FM_DISTANCES = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)   # m (paper Sect. 3.2: varied systematically)
FM_ORIENTATIONS = tuple(range(0, 360, 24))                # deg, 15 initial orientations
FM_SECOND_OFFSET = 75.0                                   # deg between the two obstacles' bearings


def fm_set() -> list[tuple[Arrangement, str]]:
    """120 FM collection set-ups: every (distance, orientation) pair once; checkerboard of 1 / 2 obstacles.

    Obstacle 1 stands at (0, d) m; the robot at the origin is turned by the orientation o
    (theta = 90 + o, wrapped to [-180, 180)), so it sees obstacle 1 at relative bearing -o.  Obstacle 2 stands at the
    distance four grid steps further along (cyclically) and 75 deg to the left or right of it.
    """
    out = []
    nd = len(FM_DISTANCES)
    for k in range(nd * len(FM_ORIENTATIONS)):
        i_d, i_o = k % nd, k // nd
        d1, o = FM_DISTANCES[i_d], FM_ORIENTATIONS[i_o]
        obs = [Obstacle(0.0, d1, COLORS[k % 3])]
        if (i_d + i_o) % 2 == 1:
            d2 = FM_DISTANCES[(i_d + 4) % nd]
            a = math.radians(90.0 + (FM_SECOND_OFFSET if (k // 2) % 2 == 0 else -FM_SECOND_OFFSET))
            obs.append(Obstacle(d2 * math.cos(a), d2 * math.sin(a), COLORS[(k + 1) % 3]))
        theta = (90.0 + o + 180.0) % 360.0 - 180.0
        arr = rounded(Arrangement(f"fm-{k + 1:03d}", None, Pose(0.0, 0.0, theta), tuple(obs)))
        header = f"# FM set-up: {len(obs)} obstacle(s), distance {d1:.1f} m, orientation {o} deg\n"
        out.append((arr, header))
    return out


SETS = ("experiment", "fm", "im")


def generate_all(seed: int, cfg: WorldConfig | None = None, profile: Profile | str = PAPER, colors: str = "free",
                 sets=SETS) -> tuple[dict[str, str], dict[str, Stats]]:
    """Every file's relative path -> its text, and the per-set statistics, for the ``sets`` named.

    Each set draws from its own generator ([seed, 1] experiment, [seed, 3] IM), so a set does
    not depend on which others are made.  ``profile`` and ``colors`` apply to the drawn sets
    (experiment, IM); the FM grid is systematic.
    """
    cfg = cfg or WorldConfig()
    profile = PROFILES[profile] if isinstance(profile, str) else profile
    if colors not in COLOR_MODES:
        raise ValueError(f"colours {colors!r}: expected one of {', '.join(COLOR_MODES)}")
    unknown = [s for s in sets if s not in SETS]
    if unknown or not sets:
        raise ValueError(f"sets {','.join(sets)!r}: expected some of {', '.join(SETS)}")
    makers = {
        "experiment": lambda st: experiment_set(np.random.default_rng([seed, 1]), st, cfg, profile, colors),
        "fm": lambda st: fm_set(),
        "im": lambda st: im_set(np.random.default_rng([seed, 3]), st, cfg, profile, colors),
    }
    stats = {name: Stats() for name in SETS if name in sets and name != "fm"}
    files: dict[str, str] = {}
    for folder in SETS:
        if folder not in sets:
            continue
        for arr, header in makers[folder](stats.get(folder, Stats())):
            files[f"{folder}/{arr.name}.yaml"] = header + dump_arrangement(arr)
    return files, stats


def write_files(files: dict[str, str], out: Path) -> list[Path]:
    """Write ``files`` under ``out``; remove stale *.yaml in the folders the generator owns."""
    out = Path(out)
    removed = []
    for folder in sorted({Path(rel).parent for rel in files}):
        (out / folder).mkdir(parents=True, exist_ok=True)
        keep = {Path(rel).name for rel in files if Path(rel).parent == folder}
        for old in sorted((out / folder).glob("*.yaml")):
            if old.name not in keep:
                old.unlink()
                removed.append(old)
    for rel, text in files.items():
        (out / rel).write_text(text, encoding="utf-8")
    return removed
