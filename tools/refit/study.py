"""The refit study (docs/results.md "Refit on a changed robot", issue 24 item 4): the lab robot changed away
from its shipped models, measured with them, with models refitted from the supervisor's recordings of its
own work (from the first quarter, half and all of them), and with models from a fresh collection.

    python -m tools.refit.study check [--config data/config-changed.yaml]
    python -m tools.refit.study all --work DIR [--seed 661] [--config data/config-changed.yaml] [--jobs 2]
    python -m tools.refit.study unchanged --work DIR [--config config.yaml] [--runs 8]
    python -m tools.refit.study hours DATA...
    python -m tools.refit.study plot --work DIR [--out docs/refit-study.png]

``check`` measures, in the simulated world, the executed step and turn of the configured robot against
what its shipped FM (``forward.model``) knows, and the rendered mirror's offset from camera.calibration
(:func:`executed_motion`, :func:`mirror_offset`).  ``all`` runs every step into ``--work``, each
skipped when its output is there (rerun to resume):

1. arrangement sets (tools.gen_arrangements, ``experiment`` set): seed S wide and S+1 paper to
   measure on, S+2 wide and S+3 paper for the supervisor to work through (the refit never sees
   the worlds it is measured on);
2. the recordings: ``python -m robot run --record`` on :data:`PLAN` (30 arrangements of the
   learning sets), one data folder each, ``supervisor.sim_time_scale`` ``--time-scale``;
3. an FM test collection of the changed robot (``robot collect-fm`` among the IM set-ups, seed
   ``--eval-seed``: walks none of the model sets was fitted on);
4. refits (``python -m tools.refit``) from the first 1/4, 1/2 and all of the recordings;
5. the fresh models: ``tools.make_models`` (FM, correction) + ``robot collect-im`` + ``tools.im.train_im``;
6. each model set measured (:func:`measure`): the FM 50-step errors on the test collection (the
   errors of tools.fm.fm_eval, correction step as the FM file says), the experiment's default
   condition on both measuring sets (``tools.experiment --reps 10 --frames once``) and the
   supervisor's drive-through share (``tools.drive_share`` on :data:`DRIVE_ONLY`);
7. ``study.json`` and ``study.txt`` (the table, Markdown) in ``--work``.

``unchanged`` is the never-worse check on the robot the models were made for: the first ``--runs``
arrangements of the plan recorded on ``--config``'s robot, a refit with --install into a copy, the
verdicts (work/unchanged.json).

The robot's own time of a recording (:func:`robot_hours`) is its wall-clock span with the motions
put back to the robot's speed: the supervisor drives the simulated Pioneer ``time_scale`` times
faster than a robot, so every move's wall time (the median time between two moves of a cycle, by
kind) is counted ``time_scale`` times; perceiving and simulating count as they ran.
"""
from __future__ import annotations

import argparse
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_CONFIG = "data/config-changed.yaml"
MODEL_FILES = ("fm.yaml", "correction.yaml", "im.npz", "im.yaml")
CONDITION = "DET/FORWARD-CONTINUE/PARTIAL"
DRIVE_ONLY = ",".join([f"corridor-{i:02d}" for i in range(1, 11)] + [f"dead_end-{i:02d}" for i in range(1, 5)])
PARTS = (4, 2, 1)                       # refit from the first 1/4, 1/2 and all of the recordings


def plan(seed: int) -> list[tuple[str, str]]:
    """(set folder name, arrangement stem) of the recordings, in order: the two learning sets
    interleaved, corridors 01-14 of each, and after every even corridor number up to 12 a dead end of
    each: 40 arrangements, 28 corridors and 12 dead ends."""
    wide, paper = f"wide{seed + 2}", f"paper{seed + 3}"
    out = []
    for k in range(1, 15):
        out += [(wide, f"corridor-{k:02d}"), (paper, f"corridor-{k:02d}")]
        if k % 2 == 0 and k <= 12:
            out += [(wide, f"dead_end-{k // 2:02d}"), (paper, f"dead_end-{k // 2:02d}")]
    return out


# --------------------------------------------------------------------------- the changed robot
def executed_motion(cfg, n: int = 20000, seed: int = 0) -> dict:
    """Mean executed forward step (m) of a commanded ``robot.step_mm`` and turn (deg) of a commanded
    ``robot.turn_deg``, in the simulated world with the config's motion (robot/sim/world.py: its
    fractions, noise, the profile's bias and slip), over ``n`` motions each, in the open."""
    from robot.sim.arrangement import Arrangement, Pose
    from robot.sim.world import World

    empty = Arrangement(name="open floor", label="corridor", robot=Pose(0.0, 0.0, 0.0), obstacles=())
    world = World(empty, cfg.world, cfg.sim, np.random.default_rng(seed))
    step, turn = np.empty(n), np.empty(n)
    for i in range(n):
        world.reset(Pose(0.0, 0.0, 0.0))
        world.begin_motion()
        world.apply(cfg.robot.step_mm / 1000.0, 0.0)
        step[i] = world.true_pose.x
        world.reset(Pose(0.0, 0.0, 0.0))
        world.begin_motion()
        world.apply(0.0, float(cfg.robot.turn_deg))
        turn[i] = world.true_pose.theta_deg
    return {"step_m": float(step.mean()), "step_se": float(step.std() / math.sqrt(n)),
            "turn_deg": float(turn.mean()), "turn_se": float(turn.std() / math.sqrt(n))}


def known_motion(cfg) -> dict:
    """What the config's FM file knows: its step_m and its left turn as degrees (dx / (pan_w / 360))."""
    from robot.config import project_path
    from robot.modelfiles.fm import load_model

    params, _ = load_model(project_path(cfg.forward.model))
    return {"step_m": float(params.step_m), "turn_deg": float(params.left[1]) * 360.0 / params.pan_w}


def mirror_offset(cfg) -> float:
    """How far (px) the rendered camera's mirror centre is from camera.calibration's."""
    from robot.sim.omnicam import OmniCamera

    cam = OmniCamera.from_config(cfg)
    return float(math.hypot(cam.mirror_cx - cfg.camera.calibration.cx, cam.mirror_cy - cfg.camera.calibration.cy))


def check(cfg, n: int = 20000) -> dict:
    ex, kn = executed_motion(cfg, n), known_motion(cfg)
    return {"executed": ex, "known": kn, "step_ratio": ex["step_m"] / kn["step_m"],
            "mirror_offset_px": mirror_offset(cfg)}


# --------------------------------------------------------------------------- the robot's time
def robot_seconds(recording, time_scale: float) -> float:
    """The robot's own time of one recording (robot.files.recording.Recording), s: see the module docstring."""
    frames = [f for f in recording.frames if f.t_ns]
    if len(frames) < 2:
        return 0.0
    span = (frames[-1].t_ns - frames[0].t_ns) / 1e9
    gaps: dict[str, list] = {}
    letters = []
    for f in frames[:-1]:                      # the last frame's moves lead to no frame of this file
        ms = f.moves
        letters += [m.get("move", "F") for m in ms]
        for a, b in zip(ms, ms[1:]):
            ta, tb = a.get("timestamp"), b.get("timestamp")
            if ta and tb:
                gaps.setdefault("F" if b["move"] == "F" else "T", []).append(
                    (tb["sec"] - ta["sec"]) + (tb["nsec"] - ta["nsec"]) / 1e9)
    every = [g for v in gaps.values() for g in v]
    med = {k: float(np.median(v)) for k, v in gaps.items()}
    fallback = float(np.median(every)) if every else 0.0
    motion = sum(med.get("F" if m == "F" else "T", fallback) for m in letters)
    return span + (time_scale - 1.0) * motion


def robot_hours(data_dirs, time_scale: float) -> tuple[float, int]:
    """(hours of the robot's own time, bytes) of the recordings in the data folders."""
    from robot.files.recording import read_recording
    from tools.refit.recordings import recording_paths

    secs, size = 0.0, 0
    for p in recording_paths(data_dirs):
        secs += robot_seconds(read_recording(p), time_scale)
        size += p.stat().st_size
    return secs / 3600.0, size


# --------------------------------------------------------------------------- measuring
def model_config(base: Path, models: Path, out: Path) -> Path:
    """An overlay config: ``base``'s content with forward/correction/im naming ``models``'s files."""
    import yaml

    data = yaml.safe_load(Path(base).read_text(encoding="utf-8")) or {}
    for section, name in (("forward", "fm.yaml"), ("correction", "correction.yaml"), ("im", "im.npz")):
        data.setdefault(section, {})["model"] = str(Path(models).resolve() / name)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(f"# {base} with the model set {models} (tools.refit.study)\n"
                   + yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return out


def fifty_step(cfg, dataset: Path) -> dict:
    """The FM's 50-step mean absolute errors (px) on ``dataset`` as tools.fm.fm_eval computes them, with
    the correction step as the FM file (or the config) says, and x/35.5 + y/4.75 + w/17."""
    from robot.datasets.fm import load_dataset
    from robot.modelfiles.fm import forward_model_from_config
    from tools.fm.evaluation import PAPER_50, fifty_step_error, fifty_step_pairs

    ds = load_dataset(dataset)
    s0, mv, se = fifty_step_pairs([seq for _, seq in ds.sequences])
    e = fifty_step_error(forward_model_from_config(cfg), s0, mv, se)
    e["relative"] = sum(e[k] / PAPER_50[False][k] for k in ("x", "y", "w"))
    return e


def experiment_figures(runs_csv: Path) -> dict:
    """The default condition's figures of an experiment's runs.csv, as its tables count them."""
    from tools.experiment.tables import aggregate, read_csv

    a = aggregate(read_csv(runs_csv))[CONDITION]
    return {"corridor_pct": a["corridor_pct"], "dead_end_pct": a["dead_end_pct"], "trials": a["trials"][0],
            "runs": a["n"]}


def drive_figures(text: str) -> dict:
    """The shares of tools.drive_share's closing lines."""
    import re

    out = {}
    for kind in ("corridor", "dead_end"):
        m = re.search(rf"^{kind}: (\d+)/(\d+) =", text, re.M)
        if m:
            out[kind] = [int(m.group(1)), int(m.group(2))]
    m = re.search(r"^collisions: (\d+) of (\d+)", text, re.M)
    if m:
        out["collisions"] = int(m.group(1))
    return out


def _py(args, log: Path, check_rc: bool = True) -> str:
    cmd = [sys.executable] + [str(a) for a in args]
    print("$ " + " ".join(cmd[1:]), flush=True)
    with open(log, "w", encoding="utf-8") as fh:
        rc = subprocess.run(cmd, cwd=ROOT, stdout=fh, stderr=subprocess.STDOUT).returncode
    text = log.read_text(encoding="utf-8", errors="replace")
    if check_rc and rc != 0:
        raise RuntimeError(f"{' '.join(cmd[1:3])}: exit {rc} (see {log})")
    return text


def measure(cfg_path: Path, work: Path, name: str, seed: int, jobs: int, what=("fm", "exp", "drive")) -> dict:
    """The three figures of one model set (named by ``cfg_path``), cached in work/measure/<name>.json."""
    from robot.config import load_config

    out = work / "measure" / f"{name}.json"
    res = json.loads(out.read_text()) if out.is_file() else {}
    cfg = load_config(cfg_path)
    if "fm" in what and "fm" not in res:
        res["fm"] = fifty_step(cfg, work / "eval-fm")
    for set_name in (f"wide{seed}", f"paper{seed + 1}"):
        arr = work / "sets" / set_name / "experiment"
        d = work / "measure" / f"{name}-{set_name}"
        d.mkdir(parents=True, exist_ok=True)
        if "exp" in what and f"exp_{set_name}" not in res:
            _py(["-m", "tools.experiment", "--reps", 10, "--frames", "once", "--conditions", CONDITION,
                 "--arrangements", arr, "--config", cfg_path, "--jobs", jobs, "--no-progress", "--seed", 1,
                 "--out", d], d / "experiment.log")
            res[f"exp_{set_name}"] = experiment_figures(d / "runs.csv")
        if "drive" in what and f"drive_{set_name}" not in res:
            text = _py(["-m", "tools.drive_share", "--folder", arr, "--only", DRIVE_ONLY, "--config", cfg_path],
                       d / "drive_share.log")
            res[f"drive_{set_name}"] = drive_figures(text)
        out.write_text(json.dumps(res, indent=1))
    return res


# --------------------------------------------------------------------------- the steps
def make_sets(work: Path, seed: int) -> None:
    for s, prof in ((seed, "wide"), (seed + 1, "paper"), (seed + 2, "wide"), (seed + 3, "paper")):
        d = work / "sets" / f"{prof}{s}"
        if not (d / "experiment").is_dir():
            _py(["-m", "tools.gen_arrangements", "--seed", s, "--profile", prof, "--sets", "experiment",
                 "--out", d], work / f"gen-{prof}{s}.log")


def record(work: Path, config: Path, seed: int, time_scale: float, sub: str = "rec", n: int | None = None) -> list[Path]:
    """The supervisor through the first ``n`` (default all) arrangements of :func:`plan` with recording on,
    ``python -m robot run --record``, one data folder each under work/``sub``."""
    import yaml

    rec_cfg = work / "cfg" / f"{sub}.yaml"
    data = yaml.safe_load(Path(config).read_text(encoding="utf-8")) or {}
    data.setdefault("supervisor", {})["sim_time_scale"] = float(time_scale)
    rec_cfg.parent.mkdir(parents=True, exist_ok=True)
    rec_cfg.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    (work / sub).mkdir(parents=True, exist_ok=True)
    dirs = []
    for i, (set_name, stem) in enumerate(plan(seed)[:n]):
        d = work / sub / f"{i:02d}-{set_name}-{stem}"
        if not (d / "summary.json").is_file():
            text = _py(["-m", "robot", "run", "--config", rec_cfg, "--world",
                        work / "sets" / set_name / "experiment" / f"{stem}.yaml", "--out", d, "--record",
                        "--seed", i, "--json"], work / sub / f"{d.name}.log")
            (d / "summary.json").write_text(text.strip().splitlines()[-1] + "\n")
        dirs.append(d)
    return dirs


def refit_part(work: Path, config: Path, dirs: list[Path], part: int, name: str | None = None) -> tuple[Path, dict]:
    """``python -m robot refit --install`` from the first 1/part of the recordings, into a copy of the
    config's model set (work/installed-<name>); returns (the refit's output folder, its record)."""
    import yaml

    from robot.config import load_config
    from robot.modelfiles.installed import model_targets

    name = name or str(part)
    out, inst = work / f"refit-{name}", work / f"installed-{name}"
    if not (out / "refit.yaml").is_file():
        inst.mkdir(parents=True, exist_ok=True)
        for fname, p in model_targets(load_config(config)).items():
            shutil.copyfile(p, inst / fname)
        icfg = model_config(config, inst, work / "cfg" / f"installed-{name}.yaml")
        first = dirs[:max(1, round(len(dirs) / part))]
        _py(["-m", "robot", "refit", "--from", *first, "--config", icfg, "--out", out, "--install",
             "--no-progress"], work / f"refit-{name}.log")
    return out, yaml.safe_load((out / "refit.yaml").read_text(encoding="utf-8"))


def unchanged(work: Path, config: Path, seed: int, time_scale: float, n: int) -> dict:
    """The never-worse check on the robot the models were made for: the supervisor's recordings of the first
    ``n`` arrangements of the plan on ``config``'s robot, a refit with --install into a copy; the verdicts."""
    dirs = record(work, config, seed, time_scale, "rec-unchanged", n)
    out, rec = refit_part(work, config, dirs, 1, "unchanged")
    hours, size = robot_hours(dirs, time_scale)
    installed = all((out / f).read_bytes() == (work / "installed-unchanged" / f).read_bytes()
                    for f in ("fm.yaml", "correction.yaml", "im.npz"))
    return {"hours": hours, "bytes": size, "runs": len(dirs), "decision": rec["decision"], "scores": rec["scores"],
            "counts": rec["counts"], "installed": installed}


def fresh(work: Path, config: Path, collect_seed: int) -> Path:
    """The upper bound, ``make models`` on the changed robot into work/models-fresh: the FM part
    (tools.fm.make_models: collect-fm, fit, choose; the correction) with a config naming that folder (seeded
    with the config's set: make models reads the correction file named before it writes), then collect-im
    with the new FM and train_im on every set-up (im.test_fraction 0, as make models' --train-all; its
    extra held-out IM collection is not made)."""
    import yaml

    from robot.config import load_config
    from robot.modelfiles.installed import model_targets

    out = work / "models-fresh"
    fcfg = model_config(config, out, work / "cfg" / "fresh.yaml")
    if not (work / "make_models.done").is_file():
        out.mkdir(parents=True, exist_ok=True)
        for name, p in model_targets(load_config(config)).items():
            shutil.copyfile(p, out / name)
        _py(["-m", "tools.fm.make_models", "--config", fcfg, "--seed", collect_seed, "--out", work / "fresh-fm",
             "--out-models", out], work / "make_models.log")
        (work / "make_models.done").write_text("")
    if not (work / "train_im.done").is_file():
        _py(["-m", "robot", "collect-im", "--config", fcfg, "--out", work / "fresh-im", "--seed", collect_seed,
             "--no-progress"], work / "collect-im.log")
        tcfg = work / "cfg" / "fresh-train-all.yaml"
        data = yaml.safe_load(fcfg.read_text(encoding="utf-8"))
        data.setdefault("im", {})["test_fraction"] = 0.0
        tcfg.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
        _py(["-m", "tools.im.train_im", work / "fresh-im", "--out", out / "im.npz", "--config", tcfg,
             "--seed", collect_seed, "--no-progress"], work / "train-im.log")
        (work / "train_im.done").write_text("")
    return out


def eval_collection(work: Path, config: Path, eval_seed: int, sequences: int) -> Path:
    out = work / "eval-fm"
    if not (work / "eval-fm.done").is_file():
        _py(["-m", "robot", "collect-fm", "--config", config, "--out", out, "--seed", eval_seed, "--sequences",
             sequences, "--world-set", "data/arrangements/im", "--no-progress"], work / "eval-fm.log")
        (work / "eval-fm.done").write_text("")
    return out


# --------------------------------------------------------------------------- table and plot
def rows(work: Path) -> list[dict]:
    """The study's rows, in order of hours of recording (shipped first, fresh last), from work/study.json."""
    return json.loads((work / "study.json").read_text())["rows"]


def _pct(share) -> str:
    return "-" if not share else f"{share[0]}/{share[1]}"


def table(study: dict) -> str:
    seed = study["seed"]
    sets = (f"wide{seed}", f"paper{seed + 1}")
    head = ["models", "recording, h", "refit's decision", "FM 50-step x / y / w px", "x/35.5+y/4.75+w/17"]
    head += [f"experiment {s}: corridors / dead ends %, trials" for s in sets]
    head += [f"supervisor {s}: corridors / dead ends, collisions" for s in sets]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for r in study["rows"]:
        m = r["measure"]
        fm = m.get("fm") or {}
        dec = r.get("decision")
        cells = [r["name"], "-" if r["hours"] is None else f"{r['hours']:.2f}",
                 "-" if not dec else ("installed" if dec["install"] else "not installed"),
                 f"{fm['x']:.1f} / {fm['y']:.2f} / {fm['w']:.2f}" if fm else "-",
                 f"{fm['relative']:.3f}" if fm else "-"]
        for s in sets:
            e = m.get(f"exp_{s}")
            cells.append("-" if not e else f"{e['corridor_pct']:.1f} / {e['dead_end_pct']:.1f}, {e['trials']:.2f}")
        for s in sets:
            d = m.get(f"drive_{s}")
            cells.append("-" if not d else f"{_pct(d.get('corridor'))} / {_pct(d.get('dead_end'))}, "
                                           f"{d.get('collisions', '-')}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def plot(study: dict, out: Path, width: int = 1200, height: int = 420) -> Path:
    """Each figure against the hours of recording (OpenCV; matplotlib is not a dependency): three panels,
    the FM's relative 50-step error, the experiment's corridor and dead-end shares and the supervisor's
    (both measuring sets pooled), the refits as points joined by a line from the shipped models (0 h),
    the fresh collection a dashed level, the goals red lines."""
    import cv2

    seed = study["seed"]
    sets = (f"wide{seed}", f"paper{seed + 1}")
    refits = [r for r in study["rows"] if r["kind"] in ("shipped", "refit")]
    fresh_row = next((r for r in study["rows"] if r["kind"] == "fresh"), None)

    def fm(m):
        return (m.get("fm") or {}).get("relative")

    def exp(kind):                           # both measuring sets pooled (each holds 40 corridors, 20 dead ends)
        def f(m):
            v = [(m.get(f"exp_{s}") or {}).get(f"{kind}_pct") for s in sets]
            return None if None in v else float(np.mean(v))
        return f

    def drive(kind):
        def f(m):
            v = [(m.get(f"drive_{s}") or {}).get(kind) for s in sets]
            return None if None in v else 100.0 * sum(a for a, _ in v) / sum(n for _, n in v)
        return f

    fresh_fm = fm(fresh_row["measure"]) if fresh_row else None
    panels = [("FM 50-step error, x/35.5+y/4.75+w/17", [("", fm)],
               [(1.2 * fresh_fm, "1.2 x fresh")] if fresh_fm else []),
              ("experiment: classified right, %", [("corridors", exp("corridor")), ("dead ends", exp("dead_end"))],
               [(97.0, "goal 97"), (100.0, "goal 100")]),
              ("supervisor: driven through / turned away, %",
               [("corridors", drive("corridor")), ("dead ends", drive("dead_end"))], [(95.0, "goal 95")])]
    img = np.full((height, width, 3), 255, np.uint8)
    colors = [(200, 90, 30), (40, 140, 40)]
    font = cv2.FONT_HERSHEY_SIMPLEX
    hmax = max([r["hours"] or 0.0 for r in refits] + [0.1]) * 1.1
    pw = width // len(panels)
    for i, (title, series, goals) in enumerate(panels):
        x0, x1, y0, y1 = i * pw + 60, (i + 1) * pw - 20, 40, height - 60
        vals = [f(r["measure"]) for _, f in series for r in refits + ([fresh_row] if fresh_row else [])]
        vals = [v for v in vals if v is not None] + [g for g, _ in goals]
        if not vals:
            continue
        lo, hi = min(vals), max(vals)
        pad = max((hi - lo) * 0.15, 0.05 * max(abs(hi), 1e-6))
        lo, hi = lo - pad, hi + pad
        sx = lambda h: int(x0 + (x1 - x0) * h / hmax)                       # noqa: E731
        sy = lambda v: int(y1 - (y1 - y0) * (v - lo) / (hi - lo))           # noqa: E731
        cv2.rectangle(img, (x0, y0), (x1, y1), (0, 0, 0), 1)
        cv2.putText(img, title, (x0 - 40, y0 - 15), font, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
        for t in np.linspace(lo, hi, 5):
            cv2.putText(img, f"{t:.3g}", (x0 - 55, sy(t) + 4), font, 0.35, (0, 0, 0), 1, cv2.LINE_AA)
        for t in np.linspace(0, hmax, 5):
            cv2.putText(img, f"{t:.2f}", (sx(t) - 12, y1 + 15), font, 0.35, (0, 0, 0), 1, cv2.LINE_AA)
        cv2.putText(img, "hours of recording", (x0 + (x1 - x0) // 2 - 60, y1 + 35), font, 0.4, (0, 0, 0), 1,
                    cv2.LINE_AA)
        for g, text in goals:
            cv2.line(img, (x0, sy(g)), (x1, sy(g)), (0, 0, 220), 1, cv2.LINE_AA)
            cv2.putText(img, text, (x1 - 75, sy(g) - 4), font, 0.35, (0, 0, 220), 1, cv2.LINE_AA)
        for j, (label, f) in enumerate(series):
            c = colors[j % len(colors)]
            pts = [(sx(r["hours"] or 0.0), sy(v)) for r in refits if (v := f(r["measure"])) is not None]
            for a, b in zip(pts, pts[1:]):
                cv2.line(img, a, b, c, 2, cv2.LINE_AA)
            for p in pts:
                cv2.circle(img, p, 4, c, -1, cv2.LINE_AA)
            v = f(fresh_row["measure"]) if fresh_row else None
            if v is not None:
                for xs in range(x0, x1, 12):
                    cv2.line(img, (xs, sy(v)), (min(xs + 6, x1), sy(v)), c, 1, cv2.LINE_AA)
            text = (label + ": " if label else "") + "refit (line), fresh collection (dashes)"
            cv2.putText(img, text, (x0 + 5, y0 + 15 + 14 * j), font, 0.35, c, 1, cv2.LINE_AA)
    out.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(out), img)
    return out


# --------------------------------------------------------------------------- command line
def run_all(args) -> int:
    from robot.config import load_config, project_path
    from tools.refit.recordings import recording_paths

    work, config = Path(args.work).resolve(), Path(args.config)
    work.mkdir(parents=True, exist_ok=True)
    make_sets(work, args.seed)
    dirs = record(work, config, args.seed, args.time_scale)
    eval_collection(work, config, args.eval_seed, args.eval_sequences)
    cfg = load_config(config)
    study = {"seed": args.seed, "config": str(config), "check": check(cfg, 20000), "rows": []}
    shipped = model_config(config, project_path(cfg.forward.model).parent, work / "cfg" / "shipped.yaml")
    study["rows"].append({"name": "shipped", "kind": "shipped", "hours": 0.0, "bytes": 0,
                          "measure": measure(shipped, work, "shipped", args.seed, args.jobs)})
    for part in PARTS:
        out, record_ = refit_part(work, config, dirs, part)
        first = dirs[:max(1, round(len(dirs) / part))]
        hours, size = robot_hours(first, args.time_scale)
        held = record_["counts"]
        what = ("fm", "exp", "drive") if part == 1 else tuple(args.partial.split(","))
        rcfg = model_config(config, out, work / "cfg" / f"refit-{part}.yaml")
        study["rows"].append({"name": f"refit from {len(first)} runs", "kind": "refit", "hours": hours,
                              "bytes": size, "files": len(recording_paths(first)), "counts": held,
                              "decision": record_["decision"], "scores": record_["scores"],
                              "measure": measure(rcfg, work, f"refit-{part}", args.seed, args.jobs, what)})
        (work / "study.json").write_text(json.dumps(study, indent=1))
    if not args.no_fresh:
        out = fresh(work, config, args.collect_seed)
        fcfg = model_config(config, out, work / "cfg" / "fresh.yaml")
        study["rows"].append({"name": "fresh collection", "kind": "fresh", "hours": None, "bytes": 0,
                              "measure": measure(fcfg, work, "fresh", args.seed, args.jobs)})
    (work / "study.json").write_text(json.dumps(study, indent=1))
    (work / "study.txt").write_text(table(study))
    print(table(study))
    return 0


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config

    ap = argparse.ArgumentParser(prog="python -m tools.refit.study", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("check", help="the configured robot's executed step and turn, and its mirror's offset")
    c.add_argument("--config", default=DEFAULT_CONFIG)
    c.add_argument("--n", type=int, default=20000, help="motions of each kind")
    a = sub.add_parser("all", help="the whole study into --work (resumed)")
    a.add_argument("--work", required=True)
    a.add_argument("--config", default=DEFAULT_CONFIG)
    a.add_argument("--seed", type=int, default=661, help="first arrangement seed (S, S+1 measure; S+2, S+3 learn)")
    a.add_argument("--collect-seed", type=int, default=0, help="seed of the fresh collection (make models')")
    a.add_argument("--eval-seed", type=int, default=1, help="seed of the FM test collection")
    a.add_argument("--eval-sequences", type=int, default=80)
    a.add_argument("--time-scale", type=float, default=10.0, help="supervisor.sim_time_scale of the recordings")
    a.add_argument("--jobs", type=int, default=2)
    a.add_argument("--partial", default="fm,exp", help="figures measured for the partial refits (fm,exp,drive)")
    a.add_argument("--no-fresh", action="store_true", help="skip the fresh collection (about 45 min)")
    h = sub.add_parser("hours", help="the robot's own time and the size of recordings")
    h.add_argument("dirs", nargs="+")
    h.add_argument("--time-scale", type=float, default=10.0)
    u = sub.add_parser("unchanged", help="never worse: a refit from recordings of the robot the models were made for")
    u.add_argument("--work", required=True)
    u.add_argument("--config", default="config.yaml")
    u.add_argument("--seed", type=int, default=661)
    u.add_argument("--runs", type=int, default=8, help="arrangements of the plan recorded")
    u.add_argument("--time-scale", type=float, default=10.0)
    p = sub.add_parser("plot", help="the figures against the hours of recording")
    p.add_argument("--work", required=True)
    p.add_argument("--out", default="docs/refit-study.png")
    args = ap.parse_args(argv)
    if args.cmd == "check":
        r = check(load_config(args.config), args.n)
        print(f"executed step {r['executed']['step_m']:.5f} m (se {r['executed']['step_se']:.5f}), the FM knows "
              f"{r['known']['step_m']:.5f} m: x {r['step_ratio']:.4f}; executed turn {r['executed']['turn_deg']:.3f} "
              f"deg, the FM knows {r['known']['turn_deg']:.3f} deg; mirror {r['mirror_offset_px']:.2f} px off "
              f"camera.calibration")
        return 0
    if args.cmd == "hours":
        hours, size = robot_hours(args.dirs, args.time_scale)
        print(f"{hours:.3f} h of the robot's own time, {size / 1e6:.1f} MB")
        return 0
    if args.cmd == "unchanged":
        work = Path(args.work).resolve()
        make_sets(work, args.seed)
        r = unchanged(work, Path(args.config), args.seed, args.time_scale, args.runs)
        (work / "unchanged.json").write_text(json.dumps(r, indent=1))
        print(f"{r['runs']} runs, {r['hours']:.3f} h, {r['bytes'] / 1e6:.1f} MB; installed: {r['installed']}; "
              f"{r['decision']['why']}")
        for k, v in r["scores"].items():
            print(f"  {k}: current {v.get('current')}, new {v.get('new')}, interval {v.get('interval')}: {v['verdict']}")
        return 0
    if args.cmd == "plot":
        print(f"wrote {plot(json.loads((Path(args.work) / 'study.json').read_text()), Path(args.out))}")
        return 0
    return run_all(args)


if __name__ == "__main__":
    sys.exit(main())
