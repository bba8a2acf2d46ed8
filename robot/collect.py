"""Training-collection modes.  :func:`collect_fm`: the forward-model random walks (paper Sect. 3.2.1).

For each movement sequence the robot is put in front of a set-up of one or two obstacles
(data/arrangements/fm, cycled in sorted order; distance and initial orientation vary
systematically between sequences), then executes a random motor sequence, perceiving after
every step.  Each obstacle is associated between perception t and t+1 (pta.associate: same
colour, nearest after the move's expected shift; ambiguous matches are dropped and counted),
and the sequence is stored with robot.dataset (crash-safe, resumable): raw segments per
track -- the paper applies no correction (Sect. 2.2.2) to the FM's training data --, moves,
dropped counts, odometry from the driver and, in the simulated world, the true pose.

Motor sequence: its length is drawn uniformly from collect_fm.steps_min..steps_max (paper:
55 steps on average), each move F with p_forward, L and R with (1 - p_forward) / 2 each
(paper: ca. 6300 F, 3100 L, 3600 R examples), all from one Generator per sequence seeded by
(seed, sequence number) -- so a resumed collection records what an uninterrupted one would.
Collisions are avoided: a drawn F becomes a turn away from the obstacle when an obstacle
within ahead_deg of straight ahead is wider than forward.tactile_w - near_margin_px (one
more step could touch it; measured on the rendered camera, w is 187 px at 0.55 m, 205 at
0.50, 229 at contact, 0.45 m centre to centre, whatever the bearing).  "Ahead" is the whole
front half by default: the robot's body (0.25 m radius) grazes an obstacle passing 0.45 m
or closer, so a close obstacle 70 deg aside is still in the way.  A sequence ends early on
a stall (contact) or when nothing has been seen for empty_steps perceptions in a row.
Resumed or not, at any time scale, a seed gives the same moves and segments (measured:
191 steps at time scale 1 and 20 identical; poses agree to 1e-12, the summation order of
the kinematics ticks).

Where the obstacles come from:

* the simulated world (robot.port ``sim://[NAME]``): collect_fm places each set-up itself
  (World.set_arrangement), the in-process simulated Pioneer drives in it with its clock
  ``time_scale`` times faster than the wall (robot/sim/clock.py), and the rendered camera
  looks from the world's true pose;
* a real robot (any other port): the operator is told where to put each obstacle (colour,
  distance, bearing from the set-up file) and presses Enter; the camera is ``camera.source``.
"""
from __future__ import annotations

import dataclasses
import math
import sys
import threading
import time
import urllib.parse
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from pta.associate import associate
from pta.moves import Move, format_moves
from robot.config import Config, project_path
from robot.dataset import DatasetWriter, SequenceBuilder, load_dataset
from robot.errors import BadInputError, ConfigError, RobotMotionError

PAPER_EXAMPLES = {"F": 6300, "L": 3100, "R": 3600}     # paper Sect. 3.2.1
PAPER_SEQUENCES = 120
END_REASONS = ("length", "stall", "empty")


# ====================================================================== the random walk
@dataclass(frozen=True)
class WalkParams:
    """How the random motor sequences are drawn and kept collision-free (config collect_fm)."""

    steps_min: int = 45
    steps_max: int = 65
    p_forward: float = 0.5
    near_w: float = 185.0          # px: an obstacle ahead wider than this blocks F
    ahead_px: float = 392.75       # px: |x| within this is "ahead" (90 deg: the front half)
    empty_steps: int = 3

    @classmethod
    def from_config(cls, cfg: Config) -> "WalkParams":
        c = cfg.collect_fm
        if c.steps_min > c.steps_max:
            raise ConfigError(f"collect_fm.steps_min: {c.steps_min} is above steps_max {c.steps_max}")
        return cls(steps_min=c.steps_min, steps_max=c.steps_max, p_forward=c.p_forward,
                   near_w=cfg.forward.tactile_w - c.near_margin_px,
                   ahead_px=c.ahead_deg * cfg.perception.pan_w / 360.0, empty_steps=c.empty_steps)


def draw_plan(rng: np.random.Generator, params: WalkParams) -> np.ndarray:
    """A random motor sequence: (T,) uint8 Move values, T uniform in steps_min..steps_max,
    P(F) = p_forward, P(L) = P(R) = (1 - p_forward) / 2."""
    n = int(rng.integers(params.steps_min, params.steps_max + 1))
    p_turn = (1.0 - params.p_forward) / 2.0
    return rng.choice(np.array([Move.FORWARD, Move.LEFT, Move.RIGHT], np.uint8), size=n,
                      p=[params.p_forward, p_turn, p_turn])


def safe_move(proposed: int, states: np.ndarray, params: WalkParams) -> int:
    """The move to execute: ``proposed``, unless it is F and an obstacle ahead is too close.

    states : (n, 3) (w, x, y) px of the current perception (x positive to the right).
    Then the robot turns away from the widest such obstacle: LEFT when it is on the right
    (x >= 0), else RIGHT.
    """
    if proposed != Move.FORWARD or len(states) == 0:
        return int(proposed)
    w, x = states[:, 0], states[:, 1]
    near = (w > params.near_w) & (np.abs(x) <= params.ahead_px)
    if not near.any():
        return int(proposed)
    k = int(np.argmax(np.where(near, w, -np.inf)))
    return int(Move.LEFT if x[k] >= 0 else Move.RIGHT)


class Tracker:
    """Track ids across the perceptions of one sequence (association t -> t+1, pta.associate)."""

    def __init__(self):
        self._prev = np.empty((0, 3))
        self._prev_color = np.empty(0, int)
        self._prev_ids = np.empty(0, int)
        self._next_id = 0

    def update(self, states: np.ndarray, colors: np.ndarray, move: int | None) -> tuple[np.ndarray, int]:
        """Ids of this perception's segments and the ambiguous associations dropped.

        states : (k, 3) (w, x, y) px; colors : (k,) colour indices; move : the move since the
        previous perception (None for the first).  A segment not associated gets a new id.
        """
        states = np.asarray(states, float).reshape(-1, 3)
        colors = np.asarray(colors, int).reshape(-1)
        ids = np.full(len(states), -1, int)
        dropped = 0
        if move is not None:
            match, dropped = associate(self._prev, self._prev_color, states, colors, int(move))
            for i, j in enumerate(match):
                if j >= 0:
                    ids[j] = self._prev_ids[i]
        for j in np.flatnonzero(ids < 0):
            ids[j] = self._next_id
            self._next_id += 1
        self._prev, self._prev_color, self._prev_ids = states, colors, ids
        return ids, int(dropped)


def sequence_rngs(seed: int, index: int) -> tuple[np.random.Generator, ...]:
    """Three independent Generators of sequence ``index``: motor sequence, execution noise, camera noise."""
    return tuple(np.random.default_rng(s) for s in np.random.SeedSequence([int(seed), int(index)]).spawn(3))


# ====================================================================== set-ups
def load_set_ups(folder: str | Path, cfg: Config) -> list:
    """The set-ups of a folder, sorted by file name: list of (path, Arrangement)."""
    from robot.sim.world import load_arrangement

    folder = project_path(folder)
    if not folder.is_dir():
        raise BadInputError(f"{folder}: set-up folder not found (collect_fm.set_ups / --world-set)")
    files = sorted(folder.glob("*.yaml"))
    if not files:
        raise BadInputError(f"{folder}: no set-up files (*.yaml) in this folder")
    return [(p, load_arrangement(p, cfg.world.obstacle_diameter_m, cfg.world.robot_radius_m)) for p in files]


def operator_instructions(arr, index: int) -> str:
    """What the operator must do before sequence ``index``: each obstacle's colour, distance
    and bearing from the robot (the set-up's start pose), in the robot's own terms."""
    r = arr.robot
    lines = [f"sequence {index}: set-up {arr.name} -- place {len(arr.obstacles)} obstacle(s) around the robot:"]
    for k, o in enumerate(arr.obstacles, 1):
        dx, dy = o.x - r.x, o.y - r.y
        dist = math.hypot(dx, dy)
        bearing = (math.degrees(math.atan2(dy, dx)) - r.theta_deg + 180.0) % 360.0 - 180.0   # + = CCW = left
        side = "straight ahead" if abs(bearing) < 0.5 else \
            f"{abs(bearing):.0f} deg to the {'LEFT' if bearing > 0 else 'RIGHT'} of straight ahead"
        lines.append(f"  {k}. {o.color:6s} centre {dist:.2f} m from the robot's centre, {side}")
    return "\n".join(lines)


def ask_operator(text: str) -> None:
    """The default operator: print the instructions and wait for Enter on stdin."""
    print(text, file=sys.stderr, flush=True)
    input("press Enter when the obstacles are in place (Ctrl-C to stop) ")


# ====================================================================== where the robot is
class _SimStage:
    """The simulated world behind an in-process robot: places set-ups, knows the true pose."""

    real = False

    def __init__(self, cfg: Config, world, own_rng: np.random.Generator | None, server, camera):
        self.cfg, self.world, self.own_rng, self.server, self.camera = cfg, world, own_rng, server, camera

    def place(self, arr, index: int, world_rng: np.random.Generator, camera_rng: np.random.Generator) -> None:
        with self.server.lock:           # the robot thread must not move the body meanwhile
            self.world.set_arrangement(arr)
            self.server.robot.contact_bits = 0          # the robot was lifted off the last contact
            if self.own_rng is not None:                # this sequence's execution noise
                self.own_rng.bit_generator.state = world_rng.bit_generator.state
        self.camera.rng = camera_rng

    def true_pose(self):
        with self.server.lock:
            p = self.world.true_pose
        return (p.x, p.y, p.theta_deg)


class _RealStage:
    """A real robot: the operator places each set-up; the true pose is unknown."""

    real = True

    def __init__(self, operator: Callable[[str], None]):
        self.operator = operator

    def place(self, arr, index: int, world_rng, camera_rng) -> None:
        self.operator(operator_instructions(arr, index))

    def true_pose(self):
        return None


# ====================================================================== the collection
@dataclass
class FmSummary:
    """What a collection produced (the whole dataset, resumed parts included)."""

    out_dir: Path
    sequences: int = 0                 # complete sequences in the dataset
    collected: int = 0                 # of which recorded by this run
    steps: int = 0                     # moves over all sequences
    examples: dict = field(default_factory=lambda: {"F": 0, "L": 0, "R": 0})
    moves: dict = field(default_factory=lambda: {"F": 0, "L": 0, "R": 0})
    dropped: int = 0                   # ambiguous associations dropped
    ends: dict = field(default_factory=lambda: {r: 0 for r in END_REASONS})
    overridden: int = 0                # drawn F replaced by a turn near an obstacle
    seconds: float = 0.0               # wall-clock time of this run
    interrupted: bool = False

    def lines(self) -> list[str]:
        """The printed summary, beside the paper's figures."""
        ex, n = self.examples, sum(self.examples.values())
        out = [f"collect-fm: {self.out_dir}: {self.sequences} sequences ({self.collected} recorded now, "
               f"{self.seconds:.0f} s), {self.steps} steps "
               f"({self.steps / max(self.sequences, 1):.1f} per sequence; paper 120 sequences of 55 on average)",
               f"  learning examples: {n} (paper ca. 13000)"]
        for m in ("F", "L", "R"):
            out.append(f"    {m}: {ex[m]:6d}   (paper ca. {PAPER_EXAMPLES[m]})   moves {self.moves[m]}")
        out.append(f"  dropped (ambiguous) associations: {self.dropped}")
        out.append(f"  sequences ended by length {self.ends['length']}, stall {self.ends['stall']}, "
                   f"nothing visible {self.ends['empty']}; drawn F turned away from an obstacle: {self.overridden}")
        if self.interrupted:
            out.append("  interrupted: rerun the same command to resume")
        return out


def summarize(out_dir: str | Path) -> FmSummary:
    """Count a dataset's learning examples per motor command, steps, drops and end reasons."""
    ds = load_dataset(out_dir)
    s = FmSummary(out_dir=Path(out_dir), sequences=len(ds))
    for seq in ds:
        seen = ~np.isnan(seq.tracks[..., 0])
        pairs = (seen[:-1] & seen[1:]).sum(axis=1)            # (T,) examples per step
        for m in Move:
            s.examples[m.letter] += int(pairs[seq.moves == m].sum())
            s.moves[m.letter] += int(np.sum(seq.moves == m))
        s.steps += seq.n_steps
        s.dropped += int(seq.dropped.sum())
        end = seq.info.get("end", "length")
        s.ends[end] = s.ends.get(end, 0) + 1
        s.overridden += int(seq.info.get("overridden", "0"))
    return s


def _sim_name(port: str) -> str | None:
    """NAME of a ``sim://[NAME]`` port, or None for a real port."""
    if not port.lower().startswith("sim://"):
        return None
    return urllib.parse.urlsplit(port).netloc or "default"


def collect_fm(cfg: Config, out_dir: str | Path, n_sequences: int | None = None, seed: int = 0, world=None,
               operator: Callable[[str], None] | None = None, progress: bool = True, *,
               set_ups: str | Path | None = None, time_scale: float | None = None,
               stop: threading.Event | None = None) -> FmSummary:
    """Record the FM training data into the dataset folder ``out_dir`` (created or resumed).

    Parameters
    ----------
    cfg : the configuration (robot.port decides simulated world vs real robot; collect_fm section).
    n_sequences : sequences the dataset must hold (default collect_fm.sequences); those already
        complete in ``out_dir`` are skipped (robot.dataset: the files are the truth).
    seed : seeds every sequence's draws (motor sequence, execution and camera noise) with (seed, index).
    world : a robot.sim.world.World to drive in (simulated port only; default: one built here,
        whose execution noise is then reseeded per sequence).
    operator : real robot only: called with the placement instructions; must return when the
        obstacles are in place (default :func:`ask_operator`: print, wait for Enter).
    set_ups : folder of set-up files (default collect_fm.set_ups).
    time_scale : simulated world only: sim.time_scale for this run (default collect_fm.time_scale).
    stop : when set (e.g. by a SIGTERM handler), the sequence in progress is abandoned and
        the function returns with ``interrupted``.  Ctrl-C (KeyboardInterrupt) propagates after
        closing the robot; in both cases every complete sequence stays on disk.
    """
    from tqdm import tqdm

    from robot.p2os.driver import Pioneer
    from robot.perception import Perception

    t_start = time.monotonic()
    n_sequences = cfg.collect_fm.sequences if n_sequences is None else int(n_sequences)
    if n_sequences < 0 or n_sequences > 99999:
        raise BadInputError(f"--sequences: {n_sequences} is outside 0..99999")
    params = WalkParams.from_config(cfg)
    set_up_dir = set_ups if set_ups is not None else cfg.collect_fm.set_ups
    setups = load_set_ups(set_up_dir, cfg)
    sim_name = _sim_name(cfg.robot.port)
    colors = list(cfg.perception.colors)
    meta = {"mode": "collect-fm", "world": "real" if sim_name is None else "simulated", "seed": int(seed),
            "set_ups": str(set_up_dir), "set_up_count": len(setups),
            "steps_min": params.steps_min, "steps_max": params.steps_max, "p_forward": params.p_forward,
            "near_w": params.near_w, "ahead_px": round(params.ahead_px, 3), "empty_steps": params.empty_steps,
            "step_mm": cfg.robot.step_mm, "turn_deg": cfg.robot.turn_deg,
            "segments": "raw (w, h, x, y), no correction (paper Sect. 2.2.2)"}
    writer = DatasetWriter(out_dir, colors, meta, cfg.perception.pan_w)
    todo = writer.pending(n_sequences)
    perception = Perception(cfg)
    color_index = {c: i for i, c in enumerate(colors)}
    collected, interrupted = 0, False

    if todo:
        with _StageSetup(cfg, setups[todo[0] % len(setups)][1], sim_name, world, operator, time_scale) as (
                stage, drv_cfg, port, camera):
            with Pioneer(drv_cfg, port=port) as robot:
                bar = tqdm(total=n_sequences, initial=n_sequences - len(todo), desc="collect-fm", unit="seq",
                           disable=not progress, file=sys.stderr, dynamic_ncols=True)
                examples = 0
                try:
                    for index in todo:
                        path, arr = setups[index % len(setups)]
                        seq = _record_sequence(index, seed, path, arr, stage, robot, camera, perception,
                                               color_index, params, cfg, stop)
                        if seq is None:
                            interrupted = True
                            break
                        writer.write(index, seq)
                        collected += 1
                        examples += seq.n_examples()
                        bar.set_postfix_str(f"{arr.name}, {seq.n_steps} steps, {examples} examples", refresh=False)
                        bar.update(1)
                finally:
                    bar.close()
    summary = summarize(out_dir)
    summary.collected = collected
    summary.interrupted = interrupted
    summary.seconds = time.monotonic() - t_start
    return summary


class _StageSetup:
    """Context manager: the stage, the driver config, the port URL and the camera, torn down after."""

    def __init__(self, cfg: Config, first_arr, sim_name, world, operator, time_scale):
        self.cfg, self.first_arr, self.sim_name = cfg, first_arr, sim_name
        self.world, self.operator, self.time_scale = world, operator, time_scale
        self.camera = None

    def __enter__(self):
        from robot.camera import open_camera

        cfg = self.cfg
        if self.sim_name is None:
            if self.world is not None:
                raise BadInputError(f"robot.port: {cfg.robot.port!r} is a real robot; a simulated world needs sim://")
            self.camera = open_camera(cfg.camera, obstacle_d=cfg.world.obstacle_diameter_m,
                                      obstacle_h=cfg.world.obstacle_height_m)
            return _RealStage(self.operator or ask_operator), cfg.robot, cfg.robot.port, self.camera
        from robot.sim import transports
        from robot.sim.clock import client_robot_config
        from robot.sim.world import World

        scale = cfg.collect_fm.time_scale if self.time_scale is None else float(self.time_scale)
        if not 0.1 <= scale <= 100.0:
            raise BadInputError(f"--time-scale: {scale} is outside 0.1..100")
        sim_cfg = dataclasses.replace(cfg.sim, time_scale=scale)
        world, own_rng = self.world, None
        if world is None:
            own_rng = np.random.default_rng(0)          # reseeded for every sequence
            world = World(self.first_arr, cfg.world, sim_cfg, own_rng)
        server = transports.attach(self.sim_name, sim_cfg, body=world)
        cam_cfg = dataclasses.replace(cfg.camera, source="sim")
        self.camera = open_camera(cam_cfg, world=world, rng=np.random.default_rng(0),
                                  obstacle_d=cfg.world.obstacle_diameter_m, obstacle_h=cfg.world.obstacle_height_m)
        stage = _SimStage(cfg, world, own_rng, server, self.camera)
        return stage, client_robot_config(cfg.robot, scale), f"sim://{self.sim_name}", self.camera

    def __exit__(self, *exc):
        if self.camera is not None:
            self.camera.close()
        if self.sim_name is not None:
            from robot.sim import transports

            transports.detach(self.sim_name)
        return False


def _perceive(camera, perception, color_index) -> tuple[np.ndarray, np.ndarray]:
    """Raw segments (k, 4) (w, h, x, y) px and their colour indices (k,)."""
    raw, _ = camera.read()
    segs = perception.segments(raw, camera.name)
    seg4 = np.stack([segs["w"], segs["h"], segs["x"], segs["y"]], axis=-1).astype(float).reshape(-1, 4)
    colors = np.array([color_index[str(c)] for c in segs["color"]], int)
    return seg4, colors


def _odometry(robot) -> tuple[float, float, float]:
    s = robot.state
    return (s.x_mm, s.y_mm, s.theta_deg)


def _record_sequence(index, seed, path, arr, stage, robot, camera, perception, color_index, params, cfg, stop):
    """One movement sequence, or None when ``stop`` was set before it ended."""
    move_rng, world_rng, camera_rng = sequence_rngs(seed, index)
    plan = draw_plan(move_rng, params)
    stage.place(arr, index, world_rng, camera_rng)
    info = {"set_up": arr.name, "set_up_file": path.name, "seed": str(seed), "index": str(index),
            "planned": format_moves(plan)}
    builder = SequenceBuilder(info)
    tracker = Tracker()

    def observe(move):
        """Perceive; associate with the last perception (after ``move``); record both."""
        seg4, colors = _perceive(camera, perception, color_index)
        ids, dropped = tracker.update(seg4[:, [0, 2, 3]], colors, move)
        if move is not None:
            builder.move(move, dropped)
        builder.observe(seg4, colors, ids, _odometry(robot), stage.true_pose())
        return seg4

    seg4 = observe(None)
    empty = 0 if len(seg4) else 1
    end, overridden = "length", 0
    for proposed in plan:
        if stop is not None and stop.is_set():
            return None
        if empty >= params.empty_steps:
            end = "empty"
            break
        m = safe_move(int(proposed), seg4[:, [0, 2, 3]], params)
        overridden += int(m != proposed)
        try:
            if m == Move.FORWARD:
                robot.move(cfg.robot.step_mm)
            else:
                robot.turn(cfg.robot.turn_deg if m == Move.LEFT else -cfg.robot.turn_deg)
        except RobotMotionError:
            if robot.state.e_stop:
                raise
            end = "stall"                     # contact: the move is not a clean example; the sequence ends
            break
        seg4 = observe(m)
        empty = 0 if len(seg4) else empty + 1
    builder.info.update(end=end, overridden=str(overridden))
    return builder.build()
