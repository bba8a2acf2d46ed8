"""A simulated lab day: the service, as systemd runs it, through arrangement after arrangement and fault after fault.

This process is the lab: the world (robot/supervisor/referee.py RefereeWorld) and the simulated
Pioneer on a real pseudo-terminal (robot/sim/transports.py), its clock ``--time-scale`` times
faster than the wall (robot/sim/clock.py), and the camera, served on a Unix socket
(robot/sim/camserver.py).  The supervisor is a child process started as the unit in systemd/
starts it -- ``python -m robot run --cycles 0 --out DATA`` with ``$NOTIFY_SOCKET`` -- over that pty
(``robot.port: /dev/pts/N``, ``robot.time_scale``) with ``camera.source: unix:PATH``.

Time-scaled runs equal real-time ones when every wall-clock setting is divided by the time
scale: the driver's (``robot.time_scale`` does it: keep-alive, link and motion timeouts,
reconnection back-offs) and the supervisor's (``supervisor.idle_s``, ``fault_backoff_initial_s``,
``fault_backoff_max_s``, ``reconnect_wait_s``, ``camera.read_timeout_s``; :func:`child_overrides`
writes them).  The supervisor's own computing is not scaled: at scale k one wall second of
thinking is k robot seconds of standing still, which the robot's clock counts.

The world moves the robot to the next arrangement's start each time it waits after a decision
(arrangements from ``tools.gen_arrangements`` sets of seeds used nowhere else).  One fault at a
time, at seeded random robot times, kinds taken in seeded rounds (:data:`KINDS`); each must be
recovered from: the supervisor perceives a frame again after the fault is over.  The motors'
stop is watched from the robot's side: the time from the fault to no motion commanded (a stop,
the ARCOS watchdog) and to standstill.

Output (``--out``, default runs/soak): report.json, report.txt (the table printed at the end),
resources.csv (RSS, open files, threads of the supervisor over robot time), resources.png,
arrangements.csv (each arrangement's decision against its ground truth), faults.csv, the
child's stdout/stderr logs, and data/ (its recordings).
"""
from __future__ import annotations

import csv
import dataclasses
import json
import os
import resource
import signal
import socket
import subprocess
import sys
import threading
import time
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[2]

SIGNAL_KINDS = ("sigterm", "sigkill_write", "sigkill_moving")
KINDS = ("link_cut", "noise", "stall", "battery", "camera_stall", "camera_black", "camera_size",
         "camera_truncated", "camera_frozen", "disk_full") + SIGNAL_KINDS
# faults that leave the robot blind or deaf: its motors must stop within the ARCOS watchdog's 2 s
BLIND_OR_DEAF = {"link_cut", "camera_stall", "camera_black", "camera_size", "camera_truncated",
                 "camera_frozen", "sigterm", "sigkill_write", "sigkill_moving"}
SIGTERM_STATES = ("STARTING", "CONNECTING", "CAPTURING", "PERCEIVING", "SIMULATING", "ACTING", "WAITING",
                  "FAULT")
LOW_BATTERY_V = 10.5          # the sag: below the robot's 11.0 V LowBattery
RECOVER_LIMIT_S = 300.0       # robot s after a fault's end: not recovered by then counts as not recovered
ARRANGEMENT_LIMIT_S = 900.0   # robot s in one arrangement before the world moves the robot on anyway
WATCHDOG_FLOOR_S = 10.0
UNIT = {"RestartSec": 5.0, "TimeoutStopSec": 5.0, "WatchdogSec": 30.0}   # systemd/pta-robot.service


def _die_with_parent() -> None:
    """In the child: SIGKILL when the soak dies (no supervisor left talking on a reused pty)."""
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)     # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def unit_settings(path: Path = ROOT / "systemd/pta-robot.service") -> dict:
    """RestartSec, TimeoutStopSec, WatchdogSec of the unit file (seconds)."""
    out = dict(UNIT)
    for line in path.read_text().splitlines():
        k, _, v = line.partition("=")
        if k.strip() in out and v.strip():
            out[k.strip()] = float(v.strip())
    return out


def child_overrides(k: float, port: str, camera: str, record_max_mb: float) -> dict:
    """The config the child runs with: the robot over the pty at time scale ``k``, the camera on the
    socket, every wall-clock wait of the supervisor divided by ``k`` (module docstring)."""
    from robot.config import SupervisorConfig, CameraConfig

    sup, cam = SupervisorConfig(), CameraConfig()
    return {"robot": {"port": port, "time_scale": k},
            "camera": {"source": camera, "read_timeout_s": max(0.05, cam.read_timeout_s / k)},
            "supervisor": {"cycles": 0, "record": True, "record_max_mb": record_max_mb,
                           "idle_s": sup.idle_s / k, "record_still_s": sup.record_still_s / k, "fault_backoff_initial_s": sup.fault_backoff_initial_s / k,
                           "fault_backoff_max_s": sup.fault_backoff_max_s / k,
                           "reconnect_wait_s": max(0.1, sup.reconnect_wait_s / k)}}


def _merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for key, v in over.items():
        out[key] = _merge(out.get(key) or {}, v) if isinstance(v, dict) else v
    return out


def make_arrangements(seeds, folder: Path, world_cfg):
    """The experiment sets of ``tools.gen_arrangements --seed N`` for each seed, loaded."""
    from robot.sim.arrangement import load_arrangement

    arrs = []
    for seed in seeds:
        out = folder / f"seed-{seed}"
        if not (out / "experiment").is_dir():
            subprocess.run([sys.executable, "-m", "tools.gen_arrangements", "--seed", str(seed), "--out", str(out)],
                           cwd=ROOT, check=True, capture_output=True, text=True)
        for p in sorted((out / "experiment").glob("*.yaml")):
            a = load_arrangement(p, world_cfg)
            arrs.append((f"seed-{seed}/{a.name}", a))
    return arrs


class Notify:
    """$NOTIFY_SOCKET for the child: READY=1, WATCHDOG=1, STATUS= as systemd receives them."""

    def __init__(self, path: Path):
        self.path = str(path)
        if os.path.exists(self.path):
            os.unlink(self.path)
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.sock.bind(self.path)
        self.sock.settimeout(0.2)
        self.last_watchdog = None
        self.ready = False
        self.max_gap = 0.0
        self._stop = False
        threading.Thread(target=self._run, daemon=True, name="notify").start()

    def reset(self) -> None:
        self.last_watchdog, self.ready = None, False

    def _run(self):
        while not self._stop:
            try:
                msg = self.sock.recv(4096).decode(errors="replace")
            except (socket.timeout, TimeoutError):
                continue
            except OSError:
                return
            now = time.monotonic()
            for line in msg.splitlines():
                if line == "READY=1":
                    self.ready = True
                    self.last_watchdog = now
                elif line == "WATCHDOG=1":
                    if self.last_watchdog is not None:
                        self.max_gap = max(self.max_gap, now - self.last_watchdog)
                    self.last_watchdog = now

    def close(self):
        self._stop = True
        self.sock.close()
        if os.path.exists(self.path):
            os.unlink(self.path)


@dataclasses.dataclass
class Fault:
    kind: str
    t_inject: float                      # robot s
    t_end: float | None = None           # robot s: the fault is over (the child restarted, the window ended)
    t_recovered: float | None = None
    t_stop_cmd: float | None = None      # robot s: no motion commanded any more
    t_standstill: float | None = None
    t_first_effect: float | None = None  # camera faults: the first frame request that met it
    moving_at_inject: bool = False
    detail: str = ""

    def row(self):
        def d(t):
            return None if t is None else round(t - self.t_inject, 3)
        end = self.t_end if self.t_end is not None else self.t_inject
        return {"kind": self.kind, "t_inject_s": round(self.t_inject, 2), "duration_s": d(self.t_end),
                "recovered": self.t_recovered is not None,
                "recover_s": None if self.t_recovered is None else round(self.t_recovered - end, 3),
                "moving_at_inject": self.moving_at_inject, "stop_cmd_s": d(self.t_stop_cmd),
                "standstill_s": d(self.t_standstill),
                "stop_after_effect_s": (None if self.t_first_effect is None or self.t_stop_cmd is None
                                        else round(max(0.0, self.t_stop_cmd - self.t_first_effect), 3)),
                "detail": self.detail}


class Day:
    """One soak (see the module docstring); :meth:`run` -> the report dict."""

    def __init__(self, args):
        from robot.config import load_config
        from robot.sim.clock import ScaledClock
        from robot.sim.omnicam import OmniCamera
        from robot.sim.pioneer import SimPioneer
        from robot.sim.transports import serve_pty
        from robot.sim.camserver import CameraServer
        from robot.supervisor.referee import RefereeWorld

        self.args = args
        self.active: Fault | None = None
        self.k = float(args.time_scale)
        self.out = Path(args.out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.data = self.out / "data"
        if self.data.exists():
            import shutil

            shutil.rmtree(self.data)
        self.data.mkdir()
        self.cfg = cfg = load_config(args.config)
        self.rng = np.random.default_rng(args.seed)
        seeds = [args.arrangement_seed + i for i in range(args.sets)]
        arrs = make_arrangements(seeds, self.out / "arrangements", cfg.world)
        order = self.rng.permutation(len(arrs))
        self.arrangements = [arrs[i] for i in order]
        if args.arrangements:
            self.arrangements = self.arrangements[:args.arrangements]
        self.unit = unit_settings()
        # systemd's WatchdogSec in robot time, but never below WATCHDOG_FLOOR_S of the wall: the
        # supervisor's computing is not scaled, and this machine's 2 cores are shared
        self.watchdog_wall_s = max(self.unit["WatchdogSec"] / self.k, WATCHDOG_FLOOR_S)
        self.clock = ScaledClock(self.k)
        sim_cfg = dataclasses.replace(cfg.sim, time_scale=self.k, seed=args.seed)
        first = self.arrangements[0][1]
        self.world = RefereeWorld(first, cfg.world, sim_cfg, np.random.default_rng(args.seed + 1))
        self.robot = SimPioneer(sim_cfg, body=self.world, clock=self.clock)
        self.server = serve_pty(sim_cfg, robot=self.robot)
        self.lock = self.server.lock
        self._hook_drive()
        self.cam = CameraServer(self.out / "camera.sock", self.world, OmniCamera.from_config(cfg),
                                np.random.default_rng(args.seed + 2), lock=self.lock)
        self.notify = Notify(self.out / "notify.sock")
        over = child_overrides(self.k, self.server.path, f"unix:{self.cam.path}", args.record_max_mb)
        base = yaml.safe_load(Path(args.config).read_text()) if args.config else {}
        self.child_cfg = self.out / "child-config.yaml"
        self.child_cfg.write_text(yaml.safe_dump(_merge(base or {}, over), sort_keys=False))
        # state of the day
        self.proc = None
        self.life = 0
        self.state = None
        self.transitions = Counter()
        self.events: list = []            # (robot t, pid, record) of the child's JSON lines, this life
        self._ev_lock = threading.Lock()
        self.unasked_exits: list = []
        self.watchdog_trips = 0
        self.stop_timeouts = 0
        self.sigterm_states = Counter()
        self.faults: list[Fault] = []
        self.arr_rows: list = []
        self.res_rows: list = []
        self.kill_checks = {"checked": 0, "mid_write": 0, "detected_incomplete": 0, "bad_as_good": 0,
                            "corrupt_inside": 0}
        self.recording_stops = []
        self._rec_checked = 0                # recording files read back after an exit, up to this number
        self.max_record_bytes = 0
        self.cap_bytes = int(args.record_max_mb * 1024 * 1024)
        self._stdout_log = open(self.out / "child-stdout.log", "w")
        self._stderr_log = open(self.out / "child-stderr.log", "w")
        self._in_arr = False
        self._warm_up()
        self.t0 = self.clock()
        self.wall0 = time.monotonic()

    def _warm_up(self) -> None:
        """Compile the simulation's numba code (cached on disk) before the day: a fresh checkout's
        first cycle would otherwise compile it in the child (the service's first cycle after
        an install does the same, once)."""
        from tools.soak.report import reference_decisions

        reference_decisions(self.cfg, self.arrangements[:1], self.args.seed)

    def _hook_drive(self) -> None:
        """Watch the motors from the robot's side, in its own time: after every kinematics step (in
        the robot's thread, at the step's simulated time) note when the active fault's robot first
        has no motion commanded, and when it first stands still."""
        drive = self.robot.drive
        step = drive.step

        def watched(dt):
            r = step(dt)
            f = self.active
            if f is not None:
                t = self.robot._t - self.t0
                if t >= f.t_inject:
                    if f.t_stop_cmd is None and not (drive.has_goal or abs(drive.v_target) > 1e-6
                                                     or abs(drive.w_target) > 1e-6):
                        f.t_stop_cmd = t
                    if f.t_standstill is None and not drive.moving:
                        f.t_standstill = t
            return r

        drive.step = watched

    # ------------------------------------------------------------------ time
    def now(self) -> float:
        """Robot seconds since the day began."""
        return self.clock() - self.t0

    def sleep_robot(self, s: float) -> None:
        end = self.now() + s
        while self.now() < end:
            self.tick()
            time.sleep(0.005)

    # ------------------------------------------------------------------ the child
    def start_child(self) -> None:
        env = dict(os.environ, NOTIFY_SOCKET=self.notify.path, PYTHONUNBUFFERED="1")
        self.notify.reset()
        self.life += 1
        self.state = "STARTING"
        with self._ev_lock:
            self.events = []
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "robot", "run", "--config", str(self.child_cfg), "--cycles", "0",
             "--out", str(self.data), "--seed", str(self.args.seed)],
            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=self._stderr_log, text=True,
            preexec_fn=_die_with_parent)
        self.life_t0 = self.now()
        self.expected_exit = False
        threading.Thread(target=self._read, args=(self.proc,), daemon=True).start()

    def _read(self, proc) -> None:
        for line in iter(proc.stdout.readline, ""):
            self._stdout_log.write(line)
            if not line.startswith("{"):
                continue
            try:
                rec = json.loads(line)
            except ValueError:
                continue
            t = self.now()
            if "state" in rec and "from" in rec:
                if proc is self.proc:
                    self.state = rec["state"]
                self.transitions[rec["state"]] += 1
            elif rec.get("event") == "recording_stopped":
                self.recording_stops.append((round(t, 1), proc.pid, rec.get("why")))
            with self._ev_lock:
                if proc is self.proc:
                    self.events.append((t, rec))

    def stop_child(self, sig=signal.SIGTERM, restart_delay: float = 0.0) -> int | None:
        """Send ``sig`` (expected), wait for the exit (TimeoutStopSec, then SIGKILL as systemd), restart
        after ``restart_delay`` robot s.  Returns the exit code."""
        proc = self.proc
        self.expected_exit = True
        proc.send_signal(sig)
        end = time.monotonic() + self.unit["TimeoutStopSec"]
        while proc.poll() is None and time.monotonic() < end:
            self.tick(check_exit=False)
            time.sleep(0.005)
        if proc.poll() is None:
            self.stop_timeouts += 1
            proc.kill()
        rc = proc.wait()
        self.after_exit()
        self.sleep_robot(restart_delay)
        self.start_child()
        return rc

    def after_exit(self) -> None:
        """The recording as a dead service left it: every file it wrote reads back, its complete
        frames decoded (cv2, apart from the reader) to the camera's size; a file cut short (a kill) is
        detected, never taken for a whole one."""
        import cv2

        from robot.errors import BadInputError
        from robot.files.recording import read_recording
        from robot.supervisor.recorder import FILE_RE

        self.kill_checks["checked"] += 1
        folder = self.data / "record"
        files = sorted((int(m.group(1)), p) for p in folder.glob("rec-*.mcap") if (m := FILE_RE.match(p.name))) \
            if folder.is_dir() else []
        for num, path in files:
            if num <= self._rec_checked:
                continue
            try:
                rec = read_recording(path)
            except BadInputError:
                self.kill_checks["corrupt_inside"] += 1
                continue
            self.kill_checks["detected_incomplete"] += int(rec.cut_short is not None)
            for f in rec.frames[-20:]:                 # independent of the reader: cv2 itself, the keys
                img = cv2.imdecode(np.frombuffer(f.data, np.uint8), cv2.IMREAD_COLOR)
                bad = img is None or img.shape[:2] != (self.cfg.camera.height, self.cfg.camera.width)
                bad = bad or (f.decision is not None and not {"cycle", "label", "executed"} <= set(f.decision))
                self.kill_checks["bad_as_good"] += int(bad)
        if files:
            self._rec_checked = max(self._rec_checked, files[-1][0])

    # ------------------------------------------------------------------ the lab, every few ms
    def tick(self, check_exit: bool = True) -> None:
        t = self.now()
        with self.lock:
            d = self.robot.drive
            commanded = d.has_goal or abs(d.v_target) > 1e-6 or abs(d.w_target) > 1e-6
            moving = d.moving
            pose = self.world.true_pose
        self._moving, self._commanded = moving, commanded
        if self.path and (abs(pose[0] - self.path[-1][0]) + abs(pose[1] - self.path[-1][1]) > 0.005
                          or abs(pose[2] - self.path[-1][2]) > 1.0):
            self.path.append(tuple(pose))
        f = self.active
        if f is not None:
            if f.kind.startswith("camera_") and f.t_first_effect is None and self.cam.hits:
                f.t_first_effect = t
        if t >= self._next_sample:
            self._sample(t)
            self._next_sample = t + self.args.sample_s
        if check_exit and self.proc is not None and self.proc.poll() is not None and not self.expected_exit:
            rc = self.proc.returncode
            self.unasked_exits.append({"t_s": round(t, 1), "rc": rc, "life": self.life})
            self.expected_exit = True                         # seen: restarted once, below
            self.after_exit()
            self.sleep_robot(self.unit["RestartSec"])        # Restart=on-failure, RestartSec
            self.start_child()
        if not self._in_arr:
            self._in_arr = True
            try:
                self.arrangement_step()
            finally:
                self._in_arr = False
        nw = self.notify.last_watchdog
        if (self.notify.ready and nw is not None and time.monotonic() - nw > self.watchdog_wall_s
                and self.proc.poll() is None):
            self.watchdog_trips += 1                          # systemd would abort and restart it
            self.notify.reset()
            self.stop_child(signal.SIGABRT, self.unit["RestartSec"])

    def _sample(self, t: float) -> None:
        pid = self.proc.pid if self.proc is not None else None
        rss = fds = threads = None
        try:
            status = Path(f"/proc/{pid}/status").read_text()
            for line in status.splitlines():
                if line.startswith("VmRSS:"):
                    rss = int(line.split()[1]) / 1024.0
                elif line.startswith("Threads:"):
                    threads = int(line.split()[1])
            fds = len(os.listdir(f"/proc/{pid}/fd"))
        except (OSError, TypeError):
            pass
        size = sum(p.stat().st_size for p in (self.data / "record").glob("*") if p.is_file()) \
            if (self.data / "record").is_dir() else 0
        self.max_record_bytes = max(self.max_record_bytes, size)
        if rss is not None:
            self.res_rows.append({"robot_s": round(t, 1), "wall_s": round(time.monotonic() - self.wall0, 1),
                                  "life": self.life, "life_s": round(t - self.life_t0, 1), "pid": pid,
                                  "rss_mb": round(rss, 2), "open_files": fds, "threads": threads,
                                  "record_mb": round(size / 1048576, 2),
                                  "soak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)})

    # ------------------------------------------------------------------ waiting for the child
    def wait_for(self, pred, limit_s: float) -> bool:
        end = self.now() + limit_s
        while self.now() < end:
            if pred():
                return True
            self.tick()
            time.sleep(0.002)
        return False

    def _recording_grows(self) -> bool:
        """Whether the newest recording file grew since the last look (a cycle's chunk being written)."""
        files = sorted((self.data / "record").glob("rec-*.mcap")) if (self.data / "record").is_dir() else []
        now = (files[-1], files[-1].stat().st_size) if files else None
        grew = now is not None and self._grow_seen is not None and now[0] == self._grow_seen[0] \
            and now[1] > self._grow_seen[1]
        self._grow_seen = now
        return grew

    def _perceived_since(self, t: float) -> float | None:
        with self._ev_lock:
            for te, rec in self.events:
                if te >= t and rec.get("state") == "PERCEIVING":
                    return te
        return None

    # ------------------------------------------------------------------ arrangements
    def place(self, i: int) -> None:
        name, arr = self.arrangements[i % len(self.arrangements)]
        with self.lock:
            self.world.set_arrangement(arr)
            self.world.reset(arr.robot)
            self.world.collided = False
            self.world.min_clearance_m = float("inf")
            self.robot.clear_contact()
        self.arr_i, self.arr_name, self.arr = i, name, arr
        self.arr_t0 = self.now()
        self.path = [tuple(arr.robot)]
        self.decision, self.decision_t = None, None

    def arrangement_step(self) -> None:
        """The child waits after a decision: note the arrangement's outcome and carry the robot on."""
        from robot.supervisor.referee import left_through

        with self._ev_lock:
            evs = [(te, rec) for te, rec in self.events if te >= self.arr_t0]
        t = self.now()
        if self.decision is None:        # the entrance decision: the first SIMULATING -> ACTING here
            for te, rec in evs:
                if rec.get("event") == "simulated":
                    self.decision, self.decision_t = rec["cause"].split(":")[0], te
                    break
        idle = [te for te, rec in evs if rec.get("event") == "idle"]
        done = self.decision is not None and any(te > self.decision_t for te in idle)
        never = self.decision is None and idle and t - self.arr_t0 > 120.0
        timed_out = t - self.arr_t0 > ARRANGEMENT_LIMIT_S
        if not (done or never or timed_out):
            return
        with self.lock:
            collided, clear = self.world.collided, self.world.min_clearance_m
        through = left_through(self.arr, self.path)
        truth = self.arr.label
        self.arr_rows.append({
            "i": self.arr_i, "arrangement": self.arr_name, "truth": truth, "decision": self.decision,
            "correct": self.decision == truth, "through": through,
            "outcome_ok": (through is True) if truth == "corridor" else (through is False),
            "collided": collided, "min_clearance_m": None if clear == float("inf") else round(clear, 3),
            "robot_s": round(t - self.arr_t0, 1), "timed_out": bool(timed_out and not done)})
        self.place(self.arr_i + 1)

    # ------------------------------------------------------------------ faults
    def next_kind(self) -> str | None:
        t_h = self.now() / 3600.0
        quiet = self.args.quiet_from_h <= t_h < self.args.quiet_to_h
        for j, kind in enumerate(self._queue):
            if quiet and (kind in SIGNAL_KINDS or kind == "disk_full"):
                continue
            return self._queue.pop(j)
        return None

    def _refill(self) -> None:
        done = Counter(f.kind for f in self.faults)
        if self.args.faults_each and all(done[k] >= self.args.faults_each for k in KINDS):
            return
        if not self._queue:   # every kind once a round; in a day without a count, SIGTERM twice: each of
            # its 8 states is hit in 4 rounds
            self._queue = [KINDS[i] for i in self.rng.permutation(len(KINDS))]
            if not self.args.faults_each:
                self._queue.append("sigterm")

    def inject(self, kind: str) -> None:
        """Inject one fault and see it through to recovery (or the limit)."""
        rng = self.rng
        self.wait_for(lambda: self.robot._first_open is not None and self.state not in (None, "STARTING"), 120.0)
        t = self.now()
        f = Fault(kind, t, moving_at_inject=bool(self._moving))
        self.active = f if kind not in SIGNAL_KINDS else None
        self.faults.append(f)
        self.cam.hits = 0
        since_open = lambda: self.robot._since_open(self.robot.clock())   # noqa: E731
        if kind in ("link_cut", "noise", "stall", "battery"):
            d = {"link_cut": rng.uniform(3, 10), "noise": rng.uniform(1, 4), "stall": rng.uniform(2, 6),
                 "battery": rng.uniform(20, 60)}[kind]
            spec = {"link_cut": f"cut={d:.2f}@{{t}}", "noise": f"burst={d:.2f}@{{t}}",
                    "stall": f"stall=both@{{t}}+{d:.2f}", "battery": f"battery={LOW_BATTERY_V}@{{t}}+{d:.2f}"}[kind]
            with self.lock:
                self.robot.faults.add(spec.format(t=f"{since_open():.3f}"), f"soak {kind}")
            f.detail = spec.format(t="now")
            self.sleep_robot(d)
            f.t_end = self.now()
        elif kind.startswith("camera_"):
            d = rng.uniform(2, 8)
            self.cam.fault(kind[len("camera_"):], d / self.k)
            f.detail = f"{kind[7:]} for {d:.1f} s"
            self.sleep_robot(d)
            f.t_end = self.now()
        elif kind == "disk_full":
            d = rng.uniform(30, 90)
            pid = self.proc.pid
            try:
                resource.prlimit(pid, resource.RLIMIT_FSIZE, (0, resource.RLIM_INFINITY))
                f.detail = f"RLIMIT_FSIZE 0 for {d:.0f} s (writes fail with EFBIG, as on a full disk)"
            except (OSError, ValueError) as err:
                f.detail = f"could not limit the child: {err}"
            n0 = len(self.recording_stops)
            self.sleep_robot(d)
            try:
                resource.prlimit(pid, resource.RLIMIT_FSIZE, (resource.RLIM_INFINITY, resource.RLIM_INFINITY))
            except (OSError, ValueError):
                pass
            f.t_end = self.now()
            f.detail += f"; warnings: {len(self.recording_stops) - n0}"
        else:
            self._inject_signal(f, kind)
        end = f.t_end
        got = self.wait_for(lambda: self._perceived_since(end) is not None, RECOVER_LIMIT_S)
        if got:
            f.t_recovered = self._perceived_since(end)
        self.wait_for(lambda: f.t_stop_cmd is not None and f.t_standstill is not None, 10.0)
        self.active = None

    def _inject_signal(self, f: Fault, kind: str) -> None:
        """SIGTERM in a chosen state then a restart (systemctl restart); SIGKILL mid-write or mid-motion
        then a restart after RestartSec (Restart=on-failure)."""
        rng = self.rng
        if kind == "sigterm":
            target = SIGTERM_STATES[self._sigterm_i % len(SIGTERM_STATES)]
            self._sigterm_i += 1
            if target == "STARTING":
                self.stop_child(signal.SIGTERM)          # a fresh child, then stopped before its first transition
                self.sleep_robot(float(rng.uniform(0.0, 0.3)) * self.k)
                reached = self.state == "STARTING"
            elif target == "CONNECTING":
                # a robot that does not answer (switched off, its cable out) keeps a starting service
                # in CONNECTING: cut the link, restart the service (systemctl restart) and stop it there
                with self.lock:
                    self.robot.faults.add(f"cut=8.00@{self.robot._since_open(self.robot.clock()):.3f}",
                                          "soak: SIGTERM in CONNECTING")
                self.stop_child(signal.SIGTERM)
                reached = self.wait_for(lambda: self.state == "CONNECTING", 60.0)
            elif target == "FAULT":
                self.cam.fault("stall", 3.0 / self.k)
                reached = self.wait_for(lambda: self.state == "FAULT", 60.0)
            else:
                reached = self.wait_for(lambda: self.state == target, 120.0)
            state = self.state
            f.moving_at_inject = bool(self._moving)
            f.t_inject = self.now()
            self.active = f
            self.sigterm_states[state] += 1
            rc = self.stop_child(signal.SIGTERM)
            f.detail = f"in {state} (aimed at {target}{'' if reached else ', not reached'}); exit {rc}"
            f.t_end = self.now()
        elif kind == "sigkill_write":
            self._grow_seen = None
            mid = self.wait_for(self._recording_grows, 300.0)
            f.t_inject = self.now()
            f.moving_at_inject = bool(self._moving)
            self.active = f
            self.kill_checks["mid_write"] += int(mid)
            self.stop_child(signal.SIGKILL, self.unit["RestartSec"])
            f.detail = ("as the recording grew (a cycle's chunk written)" if mid
                        else "no write seen in 300 s: killed anyway")
            f.t_end = self.now()
        elif kind == "sigkill_moving":
            reached = self.wait_for(lambda: self.state == "ACTING" and self._moving, 300.0)
            f.t_inject = self.now()
            f.moving_at_inject = bool(self._moving)
            self.active = f
            self.stop_child(signal.SIGKILL, self.unit["RestartSec"])
            f.detail = "mid-motion" if reached else "no motion seen in 300 s: killed anyway"
            f.t_end = self.now()

    # ------------------------------------------------------------------ the day
    def run(self) -> dict:
        self.active = None
        self._moving = self._commanded = False
        self._queue: list = []
        self._sigterm_i = 0
        self._next_sample = 0.0
        self.path = []
        self.cam.hits = 0
        self.place(0)
        self.start_child()
        hours_s = self.args.hours * 3600.0
        next_fault = self.now() + float(self.rng.exponential(self.args.fault_gap_s)) + 30.0
        try:
            while True:
                t = self.now()
                if t >= hours_s:
                    break
                if self.args.arrangements and len(self.arr_rows) >= self.args.arrangements and not self._queue \
                        and self._faults_done():
                    break
                self.tick()
                self.arrangement_step()
                if t >= next_fault:
                    self._refill()
                    kind = self.next_kind()
                    if kind is not None:
                        self.inject(kind)
                        self.arrangement_step()
                    next_fault = self.now() + float(self.rng.exponential(self.args.fault_gap_s)) + 5.0
                time.sleep(0.005)
        finally:
            self.finish()
        return self.report()

    def _faults_done(self) -> bool:
        if not self.args.faults_each:
            return True
        done = Counter(f.kind for f in self.faults)
        return all(done[k] >= self.args.faults_each for k in KINDS)

    def finish(self) -> None:
        self.wall_s = time.monotonic() - self.wall0
        self.robot_s = self.now()
        if self.proc is not None and self.proc.poll() is None:
            self.expected_exit = True
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.final_rc = self.proc.wait(self.unit["TimeoutStopSec"])
            except subprocess.TimeoutExpired:
                self.stop_timeouts += 1
                self.proc.kill()
                self.final_rc = self.proc.wait()
        self.after_exit()
        time.sleep(0.3)
        self.cam.close()
        self.server.stop()
        self.notify.close()
        self._stdout_log.close()
        self._stderr_log.close()

    # ------------------------------------------------------------------ the report
    def report(self) -> dict:
        from tools.soak.report import build_report

        return build_report(self)
