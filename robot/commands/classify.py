"""`python -m robot classify (--image F... | --world F...) [--frame N...] [--condition IM/AO/RS] [--seed N] [--json]`.

One simulation run per input (paper Sect. 3.4): perceive the start frame (a raw frame file,
or with ``--world`` the arrangement's start frame rendered by the simulated camera), correct
it into the initial state s0, simulate, and say corridor or dead end.  Files and folders
(a folder: its ``*.yaml`` for ``--world``, its images and recordings for ``--image``, sorted) may
be mixed; one line per input, in order.  A recording (``*.mcap``, robot/files/recording.py) is
one input per recorded frame, in order, or only frames ``--frame N...`` (numbered 1, 2, ... in
each file); a recording cut short (a kill) gives its complete frames and one line on stderr
saying so.  ``--json`` prints docs/design.md's object per input: ``label``, ``input``, ``frame``
(the recording's frame number, or null), ``trials``, ``fm_invocations``, ``im_invocations``,
``sequence`` (the last trial's moves), ``obstacles`` (the corrected s0), ``condition``,
``seconds`` (simulation only, perception excluded), and ``seed``, ``frame_seed``, ``truth`` (the
arrangement's label, or null).

Seeds: the run draws from ``numpy.random.default_rng(--seed)`` (default ``simulate.seed``); a
rendered frame's noise from ``default_rng(--frame-seed)`` (default: the run's seed).  The
experiment (tools/experiment) records both per run, so any of its runs can be replayed here.

Every input is checked to exist before anything runs; a bad frame or model stops with one
line (exit 2) after the lines of the inputs before it, which are already printed.
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from robot.errors import BadInputError

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm")
RECORDING_SUFFIX = ".mcap"


def add_arguments(parser) -> None:
    src = parser.add_mutually_exclusive_group(required=True)
    src.add_argument("--image", nargs="+", metavar="F",
                     help="raw camera frames: image files, recordings (.mcap: every recorded frame), or folders of them")
    parser.add_argument("--frame", nargs="+", type=int, metavar="N",
                        help="of each recording given to --image, only these frames (numbered 1, 2, ... per file)")
    src.add_argument("--world", nargs="+", metavar="F",
                     help="arrangement YAML files or folders: render each start frame with the simulated camera")
    parser.add_argument("--condition", default=None,
                        help="IM/ANTI-OSCILLATION/RESTART, e.g. DET/FORWARD-CONTINUE/PARTIAL (default simulate.condition)")
    parser.add_argument("--seed", type=int, default=None, help="seed of the run (default simulate.seed)")
    parser.add_argument("--frame-seed", type=int, default=None,
                        help="seed of a rendered frame's noise (--world; default: --seed)")
    parser.add_argument("--json", action="store_true", help="one JSON object per input (docs/design.md)")


def expand_inputs(items: list[str], world: bool) -> list[Path]:
    """Files as given, folders as their sorted arrangement or image files; BadInputError if missing or empty."""
    out: list[Path] = []
    for item in items:
        p = Path(item)
        if p.is_dir():
            found = sorted(f for f in p.iterdir() if f.is_file() and not f.name.startswith(".") and (
                f.suffix in (".yaml", ".yml") if world else f.suffix.lower() in IMAGE_SUFFIXES + (RECORDING_SUFFIX,)))
            if not found:
                kind = "arrangement (.yaml)" if world else "image or recording (.mcap)"
                raise BadInputError(f"{p}: folder holds no {kind} files")
            out.extend(found)
        elif p.is_file():
            out.append(p)
        else:
            raise BadInputError(f"{p}: {'arrangement' if world else 'image'} file not found")
    return out


def record(source: str, s0: np.ndarray, result, condition, seconds: float, seed: int,
           frame_seed: int | None, truth: str | None, frame: int | None = None) -> dict:
    """docs/design.md's classify object for one input."""
    return {"label": result.label, "input": source, "frame": frame, "trials": result.trials,
            "fm_invocations": result.fm_invocations, "im_invocations": result.im_invocations,
            "sequence": result.sequence,
            "obstacles": [[round(float(w), 3), round(float(x), 3), round(float(y), 3)] for w, x, y in s0],
            "condition": str(condition), "seconds": round(seconds, 6), "seed": seed, "frame_seed": frame_seed,
            "truth": truth}


def frames_of(path: Path, numbers: list[int] | None):
    """(frame number, raw frame) of a recording file, in order: all its frames, or ``numbers``;
    BadInputError (one line naming the file) for a bad recording, a missing frame, or a frame in
    which nothing can be seen.  A recording cut short says so on stderr and gives what it holds."""
    from robot.camera import frame_problem
    from robot.files.recording import read_recording

    rec = read_recording(path)
    if rec.cut_short:
        print(f"{path}: {rec.cut_short}", file=sys.stderr, flush=True)
    for n in numbers if numbers else [f.number for f in rec.frames]:
        raw = rec.image(n)
        problem = frame_problem(raw)
        if problem:
            raise BadInputError(f"{path} frame {n}: {problem}; nothing can be seen in it")
        yield n, raw


def run(args, cfg) -> int:
    from robot.camera import read_frame_file
    from robot.perception import Perception
    from robot.simulation import parse_condition, perceive_start, simulation_from_config

    condition = parse_condition(args.condition) if args.condition is not None else None
    world = args.world is not None
    inputs = expand_inputs(args.world if world else args.image, world)
    if args.frame:
        if world or not any(p.suffix == RECORDING_SUFFIX for p in inputs):
            raise BadInputError(f"--frame {' '.join(map(str, args.frame))}: picks frames of recordings "
                                f"(--image F{RECORDING_SUFFIX}), and none was given")
        if min(args.frame) < 1:
            raise BadInputError(f"--frame {min(args.frame)}: frames are numbered from 1")
    sim = simulation_from_config(cfg, condition)
    perception = Perception(cfg)
    seed = cfg.simulate.seed if args.seed is None else args.seed
    frame_seed = (seed if args.frame_seed is None else args.frame_seed) if world else None
    sim.run(np.zeros((0, 3)), np.random.default_rng(0))   # load the compiled code outside `seconds`
    def starts():
        """(path, frame number or None, s0, truth) of each input, in order."""
        for path in inputs:
            if world:
                start = perceive_start(path, cfg, np.random.default_rng(frame_seed), perception)
                yield path, None, start.s0, start.arrangement.label
            elif path.suffix == RECORDING_SUFFIX:
                for n, raw in frames_of(path, args.frame):
                    _, s0 = perception.perceive(raw, f"{path} frame {n}")
                    yield path, n, np.asarray(s0, np.float64).reshape(-1, 3), None
            else:
                _, s0 = perception.perceive(read_frame_file(path), str(path))
                yield path, None, np.asarray(s0, np.float64).reshape(-1, 3), None

    for path, n, s0, truth in starts():
        t0 = time.perf_counter()
        result = sim.run(s0, np.random.default_rng(seed))
        seconds = time.perf_counter() - t0
        rec = record(str(path), s0, result, sim.condition, seconds, seed, frame_seed, truth, n)
        if args.json:
            print(json.dumps(rec), flush=True)
        else:
            where = f"{path} frame {n}" if n is not None else f"{path}"
            print(f"{where}: {result.label} ({sim.condition}, {result.trials} trial(s), "
                  f"{result.fm_invocations} FM / {result.im_invocations} IM invocations, "
                  f"{len(s0)} obstacle(s), {seconds * 1e3:.1f} ms)", flush=True)
    sys.stdout.flush()
    return 0
