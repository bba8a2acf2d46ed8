"""Transports for the simulated Pioneer: a pseudo-terminal, a TCP server, and the in-process link.

Each one runs a :class:`robot.sim.pioneer.SimPioneer` in a background thread that ticks it
(at least every SIP cycle, and at once when bytes arrive) and moves bytes between it and the
line.  The robot runs whether or not anyone listens: a robot left OPEN keeps sending SIPs
into the void, and its watchdog stops a motion 2 s after the last command, exactly like a
Pioneer whose serial cable was pulled.

* :func:`serve_pty` -- ``os.openpty()``; the slave is put in raw mode and kept open by the
  server (so a client closing it does not hang the line up); a client opens the slave path
  (``/dev/pts/N``, :attr:`PtyServer.path`) with pyserial like any serial port.
* :func:`serve_tcp` -- a TCP server (SO_REUSEADDR) that serves one client after another;
  port 0 picks a free port (:attr:`TcpServer.port`); :attr:`TcpServer.url` is the pyserial URL.
* :class:`InProcessRobot` and the registry (:func:`attach`, :func:`detach`) behind the
  ``sim://NAME`` pyserial URL (robot/sim/urlhandler/protocol_sim.py): robot NAME lives as
  long as the process (or until detached), and successive opens of ``sim://NAME`` talk to
  the same robot.  ``sim://`` is the robot named ``default``.  To put a world behind it,
  call ``attach(name, sim_cfg, body=world)`` before opening the URL.

Every server has ``stop()`` (joins the thread, closes its fds or sockets), is a context
manager, and a ``lock`` to hold while reading the robot's state from another thread.
"""
from __future__ import annotations

import atexit
import errno
import os
import select
import socket
import threading
import time
import tty

from robot.sim.body import Body
from robot.sim.clock import ScaledClock
from robot.sim.pioneer import SimPioneer

MAX_WAIT_S = 0.02     # longest sleep of a server loop (also how fast stop() is noticed)
READ_CHUNK = 4096


def _sim_cfg(cfg):
    """A SimRobotConfig from a SimRobotConfig or a whole Config."""
    return getattr(cfg, "sim", cfg)


class _Server:
    """A SimPioneer and the thread that runs it; subclasses do the IO."""

    name = "sim"

    def __init__(self, cfg, body: Body | None = None, robot: SimPioneer | None = None):
        self.robot = robot if robot is not None else SimPioneer(_sim_cfg(cfg), body=body)
        self.lock = threading.RLock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=f"{self.name}-robot", daemon=True)
        self.error: BaseException | None = None

    def start(self):
        self._thread.start()
        return self

    def stop(self, timeout: float = 2.0) -> None:
        """Stop the thread and close everything (idempotent)."""
        self._stop.set()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout)
        self._close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()

    def clear_contact(self) -> None:
        """Forget the robot's last contact (its stall bits), as when it is lifted off the obstacle."""
        with self.lock:
            self.robot.clear_contact()

    def _wait_s(self) -> float:
        nxt = self.robot.next_deadline()
        if nxt is None:
            return MAX_WAIT_S
        scale = getattr(self.robot.clock, "time_scale", 1.0)    # simulated s per wall s (robot/sim/clock.py)
        return max(0.0, min(MAX_WAIT_S, (nxt - self.robot.clock()) / scale))

    def _run(self) -> None:
        try:
            while not self._stop.is_set():
                self._step(self._wait_s())
        except BaseException as err:  # noqa: BLE001 - kept for the owner to inspect
            self.error = err
            raise

    def _exchange(self, data: bytes) -> bytes:
        """Hand the bytes received to the robot, advance it, return what it sends now."""
        with self.lock:
            if data:
                self.robot.receive(data)
            self.robot.tick()
            return self.robot.pop_output()

    def _step(self, wait_s: float) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def _close(self) -> None:  # pragma: no cover - abstract
        raise NotImplementedError


# ====================================================================== pseudo-terminal
class PtyServer(_Server):
    """The simulated robot on a pseudo-terminal; clients open :attr:`path`."""

    name = "pty"

    def __init__(self, cfg, body: Body | None = None, robot: SimPioneer | None = None):
        super().__init__(cfg, body, robot)
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)                    # 8 bits, no echo, no line discipline
        os.set_blocking(self.master, False)
        self.path = os.ttyname(self.slave)
        self.dropped_out = 0                      # bytes nobody read (tty buffer full)

    def _step(self, wait_s: float) -> None:
        try:
            ready, _, _ = select.select([self.master], [], [], wait_s)
        except (OSError, ValueError):
            return
        data = b""
        if ready:
            try:
                data = os.read(self.master, READ_CHUNK)
            except BlockingIOError:
                pass
            except OSError as err:
                if err.errno != errno.EIO:   # EIO: no slave side open, nothing to read
                    raise
                time.sleep(wait_s)
        out = self._exchange(data)
        if out:
            self._write(out)

    def _write(self, out: bytes) -> None:
        try:
            n = os.write(self.master, out)
        except (BlockingIOError, OSError):
            n = 0
        self.dropped_out += len(out) - n         # a serial line loses what nobody reads

    def _close(self) -> None:
        for fd in ("master", "slave"):
            f = getattr(self, fd, None)
            if f is not None:
                try:
                    os.close(f)
                except OSError:
                    pass
                setattr(self, fd, None)


def serve_pty(cfg, body: Body | None = None, robot: SimPioneer | None = None) -> PtyServer:
    """Start a simulated robot on a new pseudo-terminal; ``.path`` is its ``/dev/pts/N``."""
    return PtyServer(cfg, body, robot).start()


# ====================================================================== TCP
class TcpServer(_Server):
    """The simulated robot behind a TCP port, serving one client after another."""

    name = "tcp"

    def __init__(self, cfg, host: str = "127.0.0.1", port: int = 8101, body: Body | None = None,
                 robot: SimPioneer | None = None):
        super().__init__(cfg, body, robot)
        self.listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            self.listener.bind((host, port))
        except OSError:
            self.listener.close()
            raise
        self.listener.listen(4)
        self.host, self.port = self.listener.getsockname()[:2]
        self.url = f"socket://{self.host}:{self.port}"
        self.client: socket.socket | None = None
        self.clients_served = 0

    def _step(self, wait_s: float) -> None:
        data = b""
        if self.client is None:
            ready, _, _ = select.select([self.listener], [], [], wait_s)
            if ready:
                try:
                    self.client, _ = self.listener.accept()
                except OSError:
                    self.client = None
                else:
                    with self.lock:
                        self.robot.new_client()       # nothing half-sent by the last client survives
                    self.client.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                    self.client.settimeout(1.0)
                    self.clients_served += 1
        else:
            ready, _, _ = select.select([self.client], [], [], wait_s)
            if ready:
                try:
                    data = self.client.recv(READ_CHUNK)
                except OSError:
                    data = b""
                if not data:                      # the client left (with or without CLOSE)
                    self._drop_client()
        out = self._exchange(data)
        if out and self.client is not None:
            try:
                self.client.sendall(out)
            except OSError:
                self._drop_client()

    def _drop_client(self) -> None:
        if self.client is not None:
            try:
                self.client.close()
            except OSError:
                pass
            self.client = None

    def _close(self) -> None:
        self._drop_client()
        try:
            self.listener.close()
        except OSError:
            pass


def serve_tcp(cfg, host: str = "127.0.0.1", port: int = 8101, body: Body | None = None,
              robot: SimPioneer | None = None) -> TcpServer:
    """Start a simulated robot on TCP ``host:port`` (0 = any free port); ``.url`` for pyserial."""
    return TcpServer(cfg, host, port, body, robot).start()


# ====================================================================== in-process (sim://)
class InProcessRobot(_Server):
    """A simulated robot for the ``sim://`` pyserial URL: at most one open port at a time.

    Its clock runs ``sim.time_scale`` times faster than the wall (robot/sim/clock.py); a
    client must then scale its timeouts (robot.sim.clock.client_robot_config).
    """

    name = "inproc"

    def __init__(self, cfg, body: Body | None = None, robot: SimPioneer | None = None):
        sim_cfg = _sim_cfg(cfg)
        if robot is None and sim_cfg.time_scale != 1.0:
            robot = SimPioneer(sim_cfg, body=body, clock=ScaledClock(sim_cfg.time_scale))
        super().__init__(cfg, body, robot)
        self._inbox = bytearray()                 # client -> robot
        self._wake = threading.Event()
        self.rx = threading.Condition()           # guards the port's receive buffer
        self.port = None                          # the open port (protocol_sim.Serial) or None

    # called by the port (client threads)
    def connect(self, port) -> bytearray:
        """Attach an opening port; returns its receive buffer (guarded by :attr:`rx`)."""
        with self.rx:
            if self.port is not None:
                raise OSError(errno.EBUSY, "already open")
            self.port = port
            self._rxbuf = bytearray()             # the port reads it, the robot thread appends to it
        with self.lock:                           # (never inside rx: the robot thread takes them in turn)
            self.robot.new_client()
        return self._rxbuf

    def disconnect(self, port) -> None:
        with self.rx:
            if self.port is port:
                self.port = None
            self.rx.notify_all()

    def feed(self, data: bytes) -> None:
        with self.rx:
            self._inbox += data
        self._wake.set()

    # the robot thread
    def _step(self, wait_s: float) -> None:
        self._wake.wait(wait_s)
        self._wake.clear()
        with self.rx:
            data = bytes(self._inbox)
            self._inbox.clear()
        out = self._exchange(data)
        if out:
            with self.rx:
                if self.port is not None:
                    self._rxbuf += out
                    self.rx.notify_all()

    def _close(self) -> None:
        with self.rx:
            self.port = None
            self.rx.notify_all()


_REGISTRY: dict[str, InProcessRobot] = {}
_REGISTRY_LOCK = threading.Lock()
_DEFAULT_CFG = {"sim": None}


def set_default_config(sim_cfg) -> None:
    """The SimRobotConfig of ``sim://`` robots created on first open (default: SimRobotConfig())."""
    _DEFAULT_CFG["sim"] = _sim_cfg(sim_cfg) if sim_cfg is not None else None


def attach(name: str = "default", cfg=None, body: Body | None = None,
           robot: SimPioneer | None = None) -> InProcessRobot:
    """Create (or replace) the in-process robot ``sim://NAME``, with a world ``body``; started."""
    from robot.config import SimRobotConfig

    sim_cfg = _sim_cfg(cfg) if cfg is not None else (_DEFAULT_CFG["sim"] or SimRobotConfig())
    new = InProcessRobot(sim_cfg, body, robot).start()
    with _REGISTRY_LOCK:
        old = _REGISTRY.pop(name, None)
        _REGISTRY[name] = new
    if old is not None:
        old.stop()
    return new


def lookup(name: str) -> InProcessRobot:
    """The robot ``sim://NAME``, created with the default config if it does not exist yet."""
    from robot.config import SimRobotConfig

    with _REGISTRY_LOCK:
        found = _REGISTRY.get(name)
        if found is None:
            found = _REGISTRY[name] = InProcessRobot(_DEFAULT_CFG["sim"] or SimRobotConfig()).start()
    return found


def detach(name: str = "default") -> None:
    """Stop and forget the robot ``sim://NAME`` (an open port then reads nothing more)."""
    with _REGISTRY_LOCK:
        old = _REGISTRY.pop(name, None)
    if old is not None:
        old.stop()


def detach_all() -> None:
    for name in list(_REGISTRY):
        detach(name)


atexit.register(detach_all)
