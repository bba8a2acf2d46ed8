""":class:`Supervisor`: the state machine of robot/supervisor/states.py at work.

One cycle: CAPTURING (a fresh frame, robot/supervisor/frames.py) -> PERCEIVING (unfold,
segment, correct: paper Sect. 2.2) -> SIMULATING (``runs_per_cycle`` long-term simulation runs: paper
Sect. 3.4, and the plan of robot/supervisor/policy.py) -> ACTING (``supervisor.act``):

* at the entrance, the affordance decides (the paper's classification): a corridor commits the
  robot and it drives the way on's first ``steps_per_cycle`` moves; a dead end turns it away
  (``turn_away_deg``, in the executed turn of one L, about 180 deg), reported;
* once in, each cycle navigates from where the robot really is, so the forward model's errors
  do not accumulate along the drive: a way on's moves, else the best collision-free prefix;
  it turns away only after ``dead_end_cycles`` dead-end cycles in a row.

With nothing ahead, an endless run (``cycles`` 0, the service) WAITs: motors stopped, a look every
``idle_s``; the first wait after a decision ends that arrangement, and the next one that appears
ahead gets a fresh entrance decision.  A battery at ``low_battery_v`` waits the same way, keeping
the arrangement, until it is charged.  A frame in which nothing can be seen (robot/camera.py
:func:`frame_problem`) is a camera fault, never an empty world; a recording that cannot be
written (a full disk) stops with one warning, never the robot.

Between any two moves the loop checks for a stop request; a stall, a bumper, the e-stop
(robot/p2os/driver.py raises RobotMotionError and has stopped the robot) or a lost link
(RobotConnectionError) ends the plan at once.  Every exception of a stage goes to one
handler, :meth:`Supervisor._fault`: motors stopped, FAULT, a back-off (doubling from
``fault_backoff_initial_s`` to ``fault_backoff_max_s``, reset after a healthy cycle), then the
failing part is retried: the link (CONNECTING: wait for the driver's reconnection, or reopen),
the camera (reopened), a motion (perceive again).  The loop never acts on a frame older than
the end of the last motion; when frames stop coming it faults and the robot stands.

systemd (robot/sdnotify.py): READY=1 after the first handshake, WATCHDOG=1 from healthy states
(every transition into one, every executed move), STATUS= with the state and the last
affordance, STOPPING=1 at the end.  Nothing is pinged from a thread: a loop that hangs
stops the pings and systemd's watchdog restarts the service.
"""
from __future__ import annotations

import json
import logging
import math
import resource
import threading
import time
import zlib
from dataclasses import dataclass, field

import numpy as np

from robot.camera import frame_problem
from robot.errors import (CameraError, ProtocolError, PtaError, RobotConnectionError, RobotMotionError,
                          RobotTimeoutError, cause_chain)
from robot.sdnotify import notify as sd_notify
from robot.snapshot import CycleSnapshot
from robot.supervisor.frames import fresh_frame
from robot.supervisor.policy import DrivePolicy
from robot.supervisor.recorder import Item, RecordingError, pose_of, segments_of
from robot.supervisor.states import Machine, State

log = logging.getLogger("robot.supervisor")

# exception type -> the part a FAULT retries (first match wins)
FAULT_PARTS: tuple[tuple[type, str], ...] = (
    (RobotConnectionError, "link"),
    (ProtocolError, "link"),
    (CameraError, "camera"),
    (RobotMotionError, "motion"),
    (RobotTimeoutError, "motion"),
)
# the part -> the event that leaves FAULT to retry it
RETRY_EVENT = {"link": "retry_link", "camera": "retry", "motion": "retry"}


class GiveUp(RobotConnectionError):
    """Too many faults in a row (supervisor.max_faults): the process exits 1 and systemd restarts it."""


RECORD_KEEP = 4096     # an endless run keeps its newest labels, moves, poses, faults and plans only


class Kept(list):
    """A list that keeps its newest items: past 2 x RECORD_KEEP it drops all but the newest RECORD_KEEP."""

    def append(self, item) -> None:
        super().append(item)
        if len(self) > 2 * RECORD_KEEP:
            del self[:len(self) - RECORD_KEEP]


def _kept():
    return Kept()


@dataclass
class RunRecord:
    """What a run did: the summary's material (docs/design.md, ``run --json``).  The sequences keep
    their newest :data:`RECORD_KEEP` items at least, 2 x RECORD_KEEP at most (``moves`` its newest characters): an endless run
    must not grow without bound; the counters count everything."""

    labels: list = field(default_factory=_kept)
    moves: str = ""
    true_path: list | None = None
    faults: list = field(default_factory=_kept)
    cycles: int = 0
    turned_away: int = 0
    turn_away_cycles: list = field(default_factory=_kept)
    plans: list = field(default_factory=_kept)
    arrangements: int = 0          # arrangements finished: waits after a decision (an endless run)
    recording_stopped: str | None = None   # why the recording stopped (a full disk), else None


class Supervisor:
    """The supervisor loop.

    cfg : robot.config.Config.
    connect : () -> robot.connect.Connection (opens and handshakes the robot).
    open_camera : () -> a frame source (robot/camera.py interface).
    simulation : has ``run(s0, rng) -> pta.simulate.RunResult`` and ``criterion`` (turn_deg, step_m);
        ``supervisor.runs_per_cycle`` runs per cycle.
    perception : robot.perception.Perception.
    rng : numpy.random.Generator of the simulation runs (one run after another, in order).
    cycles : cycles to run (0: until stopped); default ``supervisor.cycles``.
    referee : the SimLink of a simulated robot (``true_pose()``, ``world``), or None on a real robot.
    signals : robot.supervisor.signals.SignalQueue or None; its ``requested`` is checked between stages.
    watchers : robot.snapshot.Watcher objects; each gets every cycle's snapshot.
    recorder : robot.supervisor.recorder.Recorder or None.
    notify : sd_notify(state) (robot/sdnotify.py).
    """

    def __init__(self, cfg, connect, open_camera, simulation, perception, rng: np.random.Generator, *,
                 cycles: int | None = None, referee=None, signals=None, watchers=(), recorder=None,
                 notify=sd_notify, listeners=()):
        self.cfg, self.sup = cfg, cfg.supervisor
        self._connect_fn, self._open_camera = connect, open_camera
        self.simulation, self.perception, self.rng = simulation, perception, rng
        self.cycles = self.sup.cycles if cycles is None else int(cycles)
        self.referee, self.signals, self.watchers, self.recorder = referee, signals, list(watchers), recorder
        self.notify = notify
        self.machine = Machine(list(listeners))
        self.conn = None
        self.camera = None
        self.record = RunRecord(true_path=Kept() if referee is not None else None)
        self._last_frame_key = None
        self._ready_sent = False
        self._warmed = False                          # the simulation compiled (before READY=1)
        self._motion_end: float | None = None
        self._backoff = self.sup.fault_backoff_initial_s
        self._in_a_row = 0
        self._conn_lock = threading.Lock()
        self._estop = threading.Event()
        self._cycle = 0
        self._timings: dict = {}
        self._frame = None
        self._segs = None
        self._s0 = None
        self._result = None
        self._plan = None
        self._label = None
        self._frame_t_ns = 0                          # the frame's wall-clock time, ns (recordings)
        self._frame_pose = None                       # the odometry when it was taken (recordings)
        self._frame_true = None                       # the simulated world's true pose then, or None
        self._cycle_moves: list = []                  # this cycle's executed moves, for the recording
        self._sim_stats: dict = {}                    # this cycle's runs, trials, FM invocations (recording)
        crit = simulation.criterion
        fmp = getattr(getattr(simulation, "fm", None), "params", None)
        radius = float(getattr(fmp, "radius_m", cfg.world.obstacle_diameter_m / 2.0))
        self.policy = DrivePolicy(self.sup, crit.step_m, crit.turn_deg, radius_m=radius, pan_w=cfg.perception.pan_w,
                                  w_offset=float(getattr(fmp, "w_offset", 0.0)), fm=getattr(simulation, "fm", None),
                                  w_max=float(getattr(getattr(simulation, "limits", None), "w_max", math.inf)))
        self._clear = False
        self._handlers = {State.STARTING: lambda: ("started", "supervisor up"),
                          State.CONNECTING: self._connecting, State.CAPTURING: self._capturing,
                          State.PERCEIVING: self._perceiving, State.SIMULATING: self._simulating,
                          State.ACTING: self._acting, State.WAITING: self._waiting, State.FAULT: self._retrying}
        self._engaged = False          # a decision was made on the present arrangement (cleared by a wait)
        self._low_battery = False      # waiting for a charge (not for the next arrangement)
        self._fault_part = None
        pan_w = cfg.perception.pan_w
        self._ahead_px = self.sup.clear_ahead_deg / 360.0 * pan_w

    # ------------------------------------------------------------------ the loop
    @property
    def state(self) -> State:
        return self.machine.state

    def _stop_requested(self) -> bool:
        return self._estop.is_set() or (self.signals is not None and self.signals.requested.is_set())

    def _go(self, event: str, cause: str = "") -> None:
        st = self.machine.go(event, cause, self._cycle, self._timings)
        label = self._label or "none yet"
        why = f" ({cause})" if st in (State.WAITING, State.FAULT) and cause else ""
        self.notify(f"STATUS={st.value}{why}; cycle {self._cycle}; last affordance: {label}")
        if st.healthy:
            self.notify("WATCHDOG=1")

    def run(self) -> RunRecord:
        """Run until the cycles are done, the arrangement is behind, or a stop is requested."""
        if self.referee is not None:
            self.record.true_path.append(list(self.referee.true_pose()))
        try:
            while self.state is not State.STOPPING:
                if self._stop_requested():
                    self._go("stop", "operator e-stop" if self._estop.is_set() else f"signal {self.signals.signum}")
                    break
                try:
                    event, cause = self._handlers[self.state]()
                except GiveUp:
                    raise
                except (RobotConnectionError, ProtocolError, CameraError, RobotMotionError,
                        RobotTimeoutError) as err:
                    if self._stop_requested():
                        continue
                    if self.state is State.CONNECTING and not self._ready_sent:
                        raise            # no robot at start-up: exit 1, systemd restarts with its rate limit
                    self._fault(err)
                    continue
                self._go(event, cause)
        finally:
            self._shutdown()
        return self.record

    # ------------------------------------------------------------------ states
    def _connecting(self):
        if not self._ready_sent and not self._warmed:
            # compile the simulation before READY=1: systemd's watchdog counts from READY, and a first
            # start after an update compiles for seconds (from numba's cache: milliseconds)
            warm = getattr(self.simulation, "warm_up", None)
            if callable(warm):
                warm()
            self._warmed = True
        t0 = time.monotonic()
        with self._conn_lock:
            conn = self.conn
        if conn is None or getattr(conn.robot, "_closed", False):
            if conn is not None:
                self._close_conn()
            conn = self._connect_fn()
            with self._conn_lock:
                self.conn = conn
        else:
            end = time.monotonic() + self.sup.reconnect_wait_s
            while not conn.robot.link_up:
                if self._stop_requested():
                    return "stop", "signal while reconnecting"
                if time.monotonic() > end:
                    raise RobotConnectionError(f"the link to {conn.port} did not come back within "
                                               f"{self.sup.reconnect_wait_s:g} s (supervisor.reconnect_wait_s)")
                time.sleep(0.02)
        self._timings["connect"] = (time.monotonic() - t0) * 1000
        if not self._ready_sent:
            self.notify("READY=1")
            self._ready_sent = True
        ident = conn.robot.identity
        return "connected", f"robot on {conn.port}: {ident.name if ident else '?'}"

    def _capturing(self):
        low = self._battery_low()
        if low:
            self._halt_motors()
            self._low_battery = True
            return "low_battery", low
        self._cycle += 1
        self._timings = {}
        t0 = time.monotonic()
        if self.camera is None:
            self.camera = self._open_camera()
        frame, ts, dropped = fresh_frame(self.camera, self._motion_end, self.sup.fresh_frame_tries,
                                         self.sup.drop_after_move)
        name = getattr(self.camera, "name", "camera")
        want = (self.cfg.camera.height, self.cfg.camera.width)
        if frame.ndim != 3 or frame.shape[:2] != want:   # another video standard: the calibration does not fit
            raise CameraError(f"{name}: a frame of {frame.shape[1] if frame.ndim > 1 else 0} x {frame.shape[0]} px, "
                              f"not {want[1]} x {want[0]} (camera.width, camera.height)")
        problem = frame_problem(frame)
        if problem:                                    # blind: a camera fault (motors stopped), never an empty world
            raise CameraError(f"{name}: {problem}")
        key = zlib.crc32(np.ascontiguousarray(frame[::2, ::2]).data)
        if key == self._last_frame_key and not getattr(self.camera, "still", False):
            raise CameraError(f"{name}: the same frame as the last one (a frozen camera: a live sensor's noise "
                              f"makes every frame differ)")
        self._last_frame_key = key
        self._frame = frame
        if self.recorder is not None:
            self._frame_t_ns, self._frame_pose, self._frame_true = time.time_ns(), self._odometry(), self._true_pose()
        self._cycle_moves = []
        self._timings["capture"] = (time.monotonic() - t0) * 1000
        return "frame", f"frame at {ts:.3f}, {dropped} stale dropped"

    def _perceiving(self):
        t0 = time.monotonic()
        self._segs, self._s0 = self.perception.perceive(self._frame, "camera frame")
        self._timings["perceive"] = (time.monotonic() - t0) * 1000
        n = len(self._segs)
        ahead = np.abs(self._segs["x"]) <= self._ahead_px
        if not ahead.any():
            self._publish(clear=True)
            if self.sup.stop_when_clear and self.cycles > 0:
                return "clear", f"no obstacle within {self.sup.clear_ahead_deg:g} deg of ahead: arrangement behind"
            if self.cycles == 0:
                self.record.cycles = self._cycle
                return "idle", f"no obstacle within {self.sup.clear_ahead_deg:g} deg of ahead: waiting"
        return "perceived", f"{n} obstacle(s)"

    def _battery_low(self) -> str:
        """Why the robot must stand, or the empty string while the battery is good (or unknown).
        The threshold: ``supervisor.low_battery_v``, else the robot's own LowBattery (its CONFIG
        packet), else 11.0 V; once low, it stays low until the battery is 0.2 V above it."""
        with self._conn_lock:
            conn = self.conn
        if conn is None:
            return ""
        volts = conn.robot.state.battery_v
        limit = next(v for v in (self.sup.low_battery_v, conn.robot.low_battery_v, 11.0) if v is not None)
        if volts <= 0.0:                                # no SIP yet: unknown, not empty
            return ""
        if volts <= limit + (0.2 if self._low_battery else 0.0):
            return f"low battery: {volts:.1f} V (at most {limit:.1f} V): motors stopped, waiting for a charge"
        if self._low_battery:
            self._low_battery = False
            log.info('{"event": "battery_ok", "battery_v": %.1f}', volts)
        return ""

    def _waiting(self):
        """Nothing ahead in an endless run: the arrangement (if any) is done.  Motors stopped, the
        drive policy back at a fresh entrance (the next arrangement that appears ahead -- the robot
        carried to it, obstacles placed -- is decided anew), then look again after ``idle_s``.
        A low battery waits the same way, the arrangement kept (:meth:`_battery_low`)."""
        if self._low_battery:
            self._wait(self.sup.idle_s)
            return "look", "low battery: looking at the battery again"
        if self._engaged:
            self._engaged = False
            self.record.arrangements += 1
            self._halt_motors()
            self.policy.reset()
            log.info('{"event": "arrangement_done", "cycle": %d, "arrangements": %d}', self._cycle,
                     self.record.arrangements)
        self._wait(self.sup.idle_s)
        return "look", f"looking again after {self.sup.idle_s:g} s"

    def _simulating(self):
        self._engaged = True
        t0 = time.monotonic()
        sim = self.simulation                           # inside, every restart draws (supervisor.schedule_inside)
        if self.policy.committed and not self.sup.schedule_inside:
            sim = sim.drawn_restarts()
        n_runs = self.sup.runs_per_cycle
        if not self.policy.committed and not self.policy.leaving and self.sup.entrance_runs is not None:
            n_runs = self.sup.entrance_runs                 # the entrance decision (supervisor.entrance_runs)
        runs = [sim.run(self._s0, self.rng) for _ in range(n_runs)]
        self._plan = plan = self.policy.decide(runs, self._s0)
        self._result = runs[max(plan.run, 0)]
        self._label = plan.label
        self.record.labels.append(self._label)
        self.record.plans.append(plan.kind)
        self._timings["simulate"] = (time.monotonic() - t0) * 1000
        trials = sum(r.trials for r in runs)
        fm = sum(r.fm_invocations for r in runs)
        self._sim_stats = {"runs": len(runs), "trials": int(trials), "fm_invocations": int(fm)}
        shown = self._result                                   # the run the plan (and the live view) draws on
        return "simulated", (f"{plan.label}: {plan.ways_on} of {len(runs)} run(s) found a way on "
                             f"({trials} trial(s), {fm} FM invocations in all); plan {plan.kind} "
                             f"{plan.moves or '-'}; shown: run {max(plan.run, 0) + 1} after {shown.trials} "
                             f"trial(s), {shown.fm_invocations} FM invocations")

    def _acting(self):
        t0 = time.monotonic()
        plan = self._plan.moves
        done = ""
        try:
            for m in plan:
                if self._stop_requested():
                    break
                self._execute(m)
                done += m
        finally:
            self.policy.executed(done)
            self._timings["act"] = (time.monotonic() - t0) * 1000
            if self._plan.turn_away and plan and done == plan:
                self.record.turned_away += 1
                self.record.turn_away_cycles.append(self._cycle)
                log.info('{"event": "dead_end", "cycle": %d, "turned_away_deg": %.0f}', self._cycle,
                         len(done) * float(self.simulation.criterion.turn_deg))
            if done or not plan:
                self._publish()
            elif self._cycle_moves:                   # the first move broke off: recorded all the same
                self._record(False)
        self.record.cycles = self._cycle
        self._in_a_row = 0
        self._backoff = self.sup.fault_backoff_initial_s
        if self.cycles and self._cycle >= self.cycles:
            return "stop", f"{self.cycles} cycle(s) done"
        what = "turned away" if self._plan.turn_away else "drove"
        return "acted", f"{what} {done or '(nothing)'}"

    def _execute(self, m: str) -> None:
        robot = self.conn.robot
        rc = self.cfg.robot
        commanded = rc.step_mm if m == "F" else rc.turn_deg if m == "L" else -rc.turn_deg
        st = None
        try:
            if m == "F":
                st = robot.move(rc.step_mm)
            else:
                st = robot.turn(commanded)
        finally:
            self._motion_end = time.monotonic()
            if self.recorder is not None:             # also a move broken off: the robot moved some way
                bumped = st is not None and bool(st.bumpers_front or st.bumpers_rear)
                self._cycle_moves.append({"move": m, "commanded": float(commanded), "ok": st is not None and not bumped,
                                          "odometry": pose_of(st) if st is not None else self._odometry(),
                                          "true_pose": self._true_pose(), "t_ns": time.time_ns()})
        if st.bumpers_front or st.bumpers_rear:
            robot.stop()
            raise RobotMotionError(f"bumper pressed after {m} (front 0x{st.bumpers_front:02X}, "
                                   f"rear 0x{st.bumpers_rear:02X}); robot stopped")
        self.record.moves = (self.record.moves + m)[-RECORD_KEEP:]
        if self.referee is not None:
            self.record.true_path.append(list(self.referee.true_pose()))
        self.notify("WATCHDOG=1")

    # ------------------------------------------------------------------ faults
    def _fault(self, err: Exception) -> None:
        part = next(p for t, p in FAULT_PARTS if isinstance(err, t))
        self._halt_motors()
        self._in_a_row += 1
        self.record.faults.append({"cycle": self._cycle, "part": part, "error": str(err)})
        self._fault_part = part
        self._go("fault", f"{part}: {type(err).__name__}: {err}{cause_chain(err)}")
        if part == "camera" and self.camera is not None:
            try:
                self.camera.close()
            finally:
                self.camera = None
        if self.sup.max_faults and self._in_a_row > self.sup.max_faults:
            raise GiveUp(f"{self._in_a_row} faults in a row (supervisor.max_faults {self.sup.max_faults}); "
                         f"last: {part}: {err}")

    def _wait(self, seconds: float) -> None:
        """Sleep, woken early by a stop request."""
        if self.signals is not None:
            self.signals.requested.wait(seconds)
        else:
            time.sleep(seconds)

    def _retrying(self):
        wait = self._backoff
        self._backoff = min(max(self._backoff * 2, 0.01), self.sup.fault_backoff_max_s)
        self._wait(wait)
        if self._stop_requested():
            return "stop", "signal during back-off"
        self._motion_end = time.monotonic()   # the robot was stopped: perceive only what comes after
        return RETRY_EVENT[self._fault_part], f"retry {self._fault_part} after {wait:.2f} s"

    def _halt_motors(self) -> None:
        with self._conn_lock:
            conn = self.conn
        if conn is None:
            return
        try:
            conn.robot.stop()
        except Exception as err:   # noqa: BLE001 - a dead link cannot take VEL 0; the robot's watchdog stops it
            log.warning("stop after a fault failed: %s (the robot's watchdog stops it)", err)

    # ------------------------------------------------------------------ the end
    def e_stop(self) -> None:
        """The operator's e-stop (the live view's button, another thread): E_STOP now, then the run
        ends as on SIGTERM (motors disabled, link closed); the robot stays put until restarted."""
        self._estop.set()
        with self._conn_lock:
            conn = self.conn
        if conn is not None:
            try:
                conn.robot.e_stop()
            except Exception as err:   # noqa: BLE001 - the close below still stops it
                log.warning("E_STOP failed: %s", err)
        self.interrupt()

    def interrupt(self, signum: int = 0) -> None:
        """From the signal watcher thread: stop the robot and close the link now (a motion in
        progress then ends with RobotConnectionError and the loop stops)."""
        self._halt_motors()
        self._close_conn()

    def _close_conn(self) -> None:
        with self._conn_lock:
            conn, self.conn = self.conn, None
        if conn is not None:
            conn.close()   # ENABLE 0, CLOSE, port closed (robot/p2os/driver.py)

    def _shutdown(self) -> None:
        self.notify("STOPPING=1")
        self._halt_motors()
        pose = self._odometry() if self.recorder is not None else None
        try:
            self._close_conn()
            self._closing_frame(pose)
        finally:
            if self.camera is not None:
                self.camera.close()
                self.camera = None
            for w in self.watchers:
                w.close()
            if self.recorder is not None:
                self._recorder_call(self.recorder.close)
                self.recorder = None

    def _segments_of(self) -> tuple:
        return () if self._segs is None else tuple(
            {"w": float(s["w"]), "h": float(s["h"]), "x": float(s["x"]), "y": float(s["y"]), "color": str(s["color"]),
             "merged": int(s["merged"])} for s in self._segs)

    # ------------------------------------------------------------------ the recording
    def _odometry(self) -> dict | None:
        with self._conn_lock:
            conn = self.conn
        return pose_of(conn.robot.state) if conn is not None else None

    def _true_pose(self) -> list | None:
        return [round(float(v), 5) for v in self.referee.true_pose()] if self.referee is not None else None

    def _record(self, clear: bool) -> None:
        """Hand the cycle to the recorder: the frame, the odometry then, the segments, the decision,
        the moves executed.  A failing recording (a full disk) stops with one warning, never the robot."""
        if self.recorder is None or self._frame is None:
            return
        plan = None if clear else self._plan
        stats = {} if clear else self._sim_stats
        decision = {"state": self.state.value, "label": None if clear else self._label,
                    "plan": plan.kind if plan is not None else None,
                    "plan_moves": plan.moves if plan is not None else "",
                    "executed": "".join(m["move"] for m in self._cycle_moves),
                    "turn_away": bool(plan is not None and plan.turn_away), "clear": bool(clear),
                    "ways_on": int(plan.ways_on) if plan is not None else 0, "runs": stats.get("runs", 0),
                    "trials": stats.get("trials", 0), "fm_invocations": stats.get("fm_invocations", 0),
                    "frame_skipped": None}
        item = Item(self._cycle, self._frame_t_ns, self._frame, self._frame_pose, self._frame_true,
                    segments_of(self._segs), np.asarray(self._s0 if self._s0 is not None else np.empty((0, 3)),
                                                        float).round(3).tolist(),
                    decision, list(self._cycle_moves))
        self._cycle_moves = []
        self._recorder_call(self.recorder.cycle, item)

    def _recorder_call(self, fn, *args) -> None:
        try:
            fn(*args)
        except (OSError, PtaError) as err:           # a full disk: the recording stops, never the robot
            self._recording_stopped(err)

    def _recording_stopped(self, err: Exception) -> None:
        cycle = getattr(err, "cycle", self._cycle)
        why = str(err) if isinstance(err, RecordingError) else f"cycle {cycle}: {err}"
        log.warning('{"event": "recording_stopped", "cycle": %d, "why": %s}', cycle,
                    json.dumps(f"{err}{'' if isinstance(err, RecordingError) else cause_chain(err)}"))
        self.record.recording_stopped = why
        rec, self.recorder = self.recorder, None
        try:
            rec.close()
        except (OSError, PtaError):
            pass

    def _closing_frame(self, pose: dict | None) -> None:
        """At the end of a run: the frame after the last moves, perceived, for the recording (``pose``:
        the odometry at the end, read before the link was closed)."""
        if self.recorder is None or not self.recorder.needs_closing_frame or self.camera is None:
            return
        try:
            frame, _, _ = fresh_frame(self.camera, self._motion_end, self.sup.fresh_frame_tries,
                                      self.sup.drop_after_move)
            segs, s0 = self.perception.perceive(frame, "camera frame")
            item = Item(self._cycle + 1, time.time_ns(), frame, pose, self._true_pose(),
                        segments_of(segs), np.asarray(s0, float).round(3).tolist(), None)
        except Exception as err:      # noqa: BLE001 - the end of a run: a camera gone is no fault now
            log.warning('{"event": "recording_no_closing_frame", "why": %s}', json.dumps(f"{type(err).__name__}: {err}"))
            return
        self._recorder_call(self.recorder.closing, item)

    def _publish(self, clear: bool = False) -> None:
        r = self._result if not clear else None
        segs = self._segments_of()
        self._record(clear)
        if not self.watchers:
            return
        st = self.conn.robot.state if self.conn is not None else None
        crit = self.simulation.criterion
        snap = CycleSnapshot(
            state=self.state.value, cycle=self._cycle, label=self._label,
            trials=r.trials if r else 0, fm_invocations=r.fm_invocations if r else 0,
            im_invocations=r.im_invocations if r else 0, sequences=r.sequences if r else (),
            success=bool(r and r.trial_results and r.trial_results[-1].end == 0),
            condition=str(getattr(self.simulation, "condition", "")),
            obstacles=np.asarray(self._s0 if self._s0 is not None else np.empty((0, 3)), float),
            raw=self._frame, segments=segs, step_m=float(crit.step_m), turn_deg=float(crit.turn_deg),
            moves=self.record.moves,
            link={"up": bool(st.link_up), "packets_ok": st.packets_ok, "packets_bad": st.packets_bad} if st else {},
            battery_v=st.battery_v if st else None, timings_ms=dict(self._timings))
        for w in self.watchers:
            w.publish(snap)


def supervisor_simulation(cfg, im=None):
    """The one builder's simulation (robot/simulation.py: the ``simulate`` section as it is, the
    configured FM and IM, ``im`` instead of the IM file when given).  The supervisor adds no
    criterion to it: its own check (``supervisor.min_headway_m``, in the entrance frame the
    simulation does not know of) is the policy's (robot/supervisor/policy.py)."""
    from robot.simulation import simulation_from_config

    return simulation_from_config(cfg, im=im)


def peak_rss_mb() -> float:
    """Peak resident set size of this process so far, MB (getrusage: kB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def summary(record: RunRecord, referee=None) -> dict:
    """The run's summary (docs/design.md ``run --json``): labels, moves, collided, through, true_path, ..."""
    from collections import Counter

    out = {"labels": list(record.labels), "moves": record.moves, "collided": None, "through": None,
           "true_path": None, "cycles": record.cycles, "affordances": dict(Counter(record.labels)),
           "turned_away": record.turned_away, "turn_away_cycles": list(record.turn_away_cycles),
           "plans": list(record.plans), "faults": len(record.faults), "arrangements": record.arrangements,
           "recording_stopped": record.recording_stopped}
    if referee is not None:
        from robot.supervisor.referee import left_through

        world = referee.world
        out["collided"] = bool(world.collided)
        out["min_clearance_m"] = None if math.isinf(world.min_clearance_m) else round(world.min_clearance_m, 3)
        out["through"] = left_through(world.arrangement, record.true_path)
        out["true_path"] = [[round(v, 4) for v in p] for p in record.true_path]
        out["arrangement"] = world.arrangement.name
    out["peak_rss_mb"] = round(peak_rss_mb(), 1)
    return out
