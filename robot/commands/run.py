"""`run [--config F] [--world F] [--cycles N] [--out DIR] [--json]`: the supervisor (robot/supervisor/).

With the default config (``robot.port: sim://``) the robot is the simulated Pioneer standing in
``--world F`` (default ``world.arrangement``), served on a real pseudo-terminal and driven
through the real driver (``supervisor.sim_link``), seen by the rendered camera; with a real
port (``--port /dev/ttyUSB0``, ``camera.source: 0``) it is the robot.  It loops capture ->
unfold -> segment -> correct -> simulate -> act for ``--cycles`` cycles (0: until SIGTERM),
then prints a short summary: the affordances, the executed moves and, in the simulated
world, whether the body touched an obstacle and whether it got through (the world's ground
truth), the peak memory and the path of a bird's-eye picture of the run.  ``--json``: the
summary as one JSON object on the last line (docs/design.md).  ``--liveview`` (``liveview.enabled``)
serves the live view (robot/liveview/) and prints its address before the first cycle;
``--keep-serving S`` keeps it up S s after a finite run (the summary printed first).

Transitions are logged to stdout as one JSON line each (stderr carries only an error's one
line); a robot that does not answer at start-up is exit 1 (systemd restarts the service with
its rate limit), a fault later is retried with back-off.  Anything written at run time goes
under the data folder: ``--out DIR``, else systemd's ``$STATE_DIRECTORY``, else
``supervisor.data_dir``.  The models (FM, tactile threshold, IM, correction) are all read at start,
under the shared lock that ``refit --install`` waits for (robot/modelfiles/installed.py), so a start never
mixes two installs' files; an install takes effect at the next start.
"""
from __future__ import annotations

import json
import logging
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from robot.errors import BadInputError

CONFIG_FLAGS = {"--port": "robot.port", "--im": "im.model", "--act": "supervisor.act",
                "--record": "supervisor.record", "--liveview": "liveview.enabled", "--liveview-port": "liveview.port",
                "--keep-serving": "liveview.keep_serving_s"}      # flag -> config key it overrides (robot/__main__.py)


def add_arguments(p) -> None:
    p.add_argument("--world", default=None, help="arrangement YAML for the simulated robot (default: world.arrangement)")
    p.add_argument("--cycles", type=int, default=None, help="cycles to run, 0 = until stopped (default supervisor.cycles)")
    p.add_argument("--out", default=None, help="data folder (recordings, the bird's-eye picture)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object on the last line")
    p.add_argument("--seed", type=int, default=0, help="seed of the simulated world and of the simulation runs")
    p.add_argument("--port", default=None, help="override robot.port (pyserial URL)")
    p.add_argument("--im", default=None, help="override im.model (IM file)")
    p.add_argument("--act", default=None, choices=("none", "drive"), help="override supervisor.act")
    p.add_argument("--record", action="store_const", const=True, default=None,
                   help="save every cycle's frame, obstacles, label and moves (supervisor.record)")
    p.add_argument("--liveview", action="store_const", const=True, default=None,
                   help="serve the live view (liveview.enabled); its address is printed before the first cycle")
    p.add_argument("--liveview-port", type=int, default=None, help="override liveview.port (0: any free port)")
    p.add_argument("--keep-serving", type=float, default=None, metavar="S",
                   help="keep the live view up S s after the run ends (liveview.keep_serving_s; Ctrl-C ends it)")


def data_folder(args, cfg) -> Path:
    """--out, else $STATE_DIRECTORY (its first entry), else supervisor.data_dir: created, and
    checked writable before the robot moves (BadInputError naming where it came from)."""
    state = os.environ.get("STATE_DIRECTORY", "").split(":")[0]
    named = "--out" if args.out else "$STATE_DIRECTORY" if state else "supervisor.data_dir"
    out = Path(args.out or state or cfg.supervisor.data_dir)
    if out.exists() and not out.is_dir():
        raise BadInputError(f"{named}: {out} is a file, not a folder (recordings and pictures go in a folder)")
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as err:
        raise BadInputError(f"{named}: {out}: cannot write there ({err.strerror or err})") from err
    return out


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("pta-robot")
    except PackageNotFoundError:
        return "(not installed)"


def _logging() -> None:
    root = logging.getLogger()
    if not root.handlers:
        h = logging.StreamHandler(sys.stdout)     # stderr is for the one line of an error (docs/design.md)
        h.setFormatter(logging.Formatter("%(message)s"))
        root.addHandler(h)
        root.setLevel(logging.INFO)


def run(args, cfg) -> int:
    from robot.camera import open_camera
    from robot.connect import open_robot, sim_robot_name
    from robot.perception import Perception
    from robot.supervisor.loop import Supervisor, summary
    from robot.supervisor.recorder import Recorder
    from robot.supervisor.signals import SignalQueue
    from robot.supervisor.loop import supervisor_simulation
    from robot.modelfiles.installed import reading_models

    cycles = cfg.supervisor.cycles if args.cycles is None else args.cycles
    if cycles < 0:
        raise BadInputError(f"--cycles {cycles}: must be >= 0")
    out = data_folder(args, cfg)                     # before anything moves: a bad folder costs no run
    _logging()
    signals = SignalQueue().install()
    link = live = None
    try:
        simulated = sim_robot_name(cfg.robot.port) is not None
        if simulated:
            from robot.supervisor.simlink import SimLink, simulated_world

            world = simulated_world(cfg, args.world or cfg.world.arrangement, args.seed)
            link = SimLink(cfg, world)
            connect = link.open
            camera = lambda: open_camera(cfg, world=world)      # noqa: E731
            print(f"simulated Pioneer on {link.port} in {world.arrangement.name} "
                  f"({len(world.obstacles)} obstacles, label {world.arrangement.label})", flush=True)
        else:
            if args.world:
                raise BadInputError(f"--world: {cfg.robot.port!r} is a real robot; a simulated world needs sim://")
            connect = lambda: open_robot(cfg)      # noqa: E731
            camera = lambda: open_camera(cfg)      # noqa: E731
        with reading_models(cfg):         # one install's whole set: refit --install waits for this
            simulation = supervisor_simulation(cfg)
            perception = Perception(cfg)
            perception.correction            # read now, not at the first frame
        recorder = None
        if cfg.supervisor.record:
            meta = {"software": f"pta-robot {_version()}", "robot_port": cfg.robot.port,
                    "step_mm": cfg.robot.step_mm, "turn_deg": cfg.robot.turn_deg,
                    "frame_size": f"{cfg.camera.width}x{cfg.camera.height}", "pan_w": cfg.perception.pan_w}
            if simulated:
                meta["arrangement"] = link.world.arrangement.name
            recorder = Recorder(out, cfg.supervisor.record_max_mb, meta=meta, still_s=cfg.supervisor.record_still_s)
        sup = Supervisor(cfg, connect, camera, simulation, perception, np.random.default_rng(args.seed),
                         cycles=cycles, referee=link, signals=signals, recorder=recorder)
        signals.on_request = sup.interrupt
        if cfg.liveview.enabled:
            from robot.liveview.session import RunView

            live = RunView(cfg, sup)
            print(f"live view: {live.url}  (open it in a browser)", flush=True)
        record = sup.run()
        summ = summary(record, link)
        summ["recording"] = None if recorder is None else {
            "files": [str(f) for f in recorder.files], "frames": recorder.frames,
            "frames_skipped": recorder.skipped, "files_deleted": recorder.deleted}
        if link is not None:
            from robot.supervisor.birdseye import save_run_picture

            world = link.world
            counts = ", ".join(f"{n} {k}" for k, n in summ["affordances"].items()) or "no affordance"
            title = f"{world.arrangement.name}: {counts}; collided {summ['collided']}, through {summ['through']}"
            pic = save_run_picture(out / f"birdseye-{world.arrangement.name}.png", world.arrangement,
                                   record.true_path, cfg.world, title, cfg.supervisor.birdseye_px_per_m)
            summ["birdseye"] = str(pic)
    except BaseException:
        if live is not None:
            live.close()
        raise
    finally:
        signals.finished()
        if link is not None:
            link.close()
    if live is not None and live.linger_note():
        print(live.linger_note(), flush=True)
    print(f"affordances: {summ['affordances'] or 'none'} ({' '.join(summ['labels']) or '-'})")
    print(f"moves: {summ['moves'] or '-'} ({len(summ['moves'])}); faults: {summ['faults']}")
    if summ["collided"] is not None:
        print(f"collided: {summ['collided']}; through: {summ['through']} (the simulated world's ground truth)")
        print(f"bird's-eye picture: {summ['birdseye']}")
    if summ["recording"] is not None:
        r = summ["recording"]
        print(f"recording: {', '.join(r['files']) or 'nothing written'} ({r['frames']} frame(s)"
              + (f", {r['frames_skipped']} left out" if r["frames_skipped"] else "")
              + (f"; stopped: {summ['recording_stopped']}" if summ["recording_stopped"] else "") + ")")
    print(f"peak memory (RSS): {summ['peak_rss_mb']:.0f} MB")
    if args.json:
        print(json.dumps(summ), flush=True)
    if live is not None:
        live.serve_on()          # liveview.keep_serving_s, then closed
    return 0
