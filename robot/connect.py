"""The robot's edge: :func:`open_robot` opens the robot a config and a port name, deciding ONCE whether it is real.

A port is the in-process simulated Pioneer when it is a ``sim://[NAME]`` URL (scheme in any
case, as pyserial reads schemes; the grammar is the URL handler's,
robot/sim/urlhandler/protocol_sim.py :func:`robot_name`); anything else (``/dev/ttyUSB0``,
``socket://host:8101``, ``/dev/pts/N``) is a real robot, or a simulated one behind a real
pty or socket, which the driver cannot tell from a real one (one whose clock runs faster,
make soak, says so with ``robot.time_scale``: the driver's timeouts are scaled by it, 1 for a
real robot).  For ``sim://NAME`` the edge

* registers the ``sim://`` scheme with pyserial (``serial.protocol_handler_packages``),
* attaches a fresh simulated robot NAME with the config's ``sim`` section (not built-in
  defaults), in ``world`` when one is given (robot/sim/world.py), detached again on close,
* scales the driver's keep-alive and timeouts by ``sim.time_scale``
  (robot.sim.clock.client_robot_config), since that robot's clock runs that much faster.

Every command that drives the robot opens it here; robot/p2os knows nothing of robot/sim.
"""
from __future__ import annotations

import dataclasses

from robot.errors import BadInputError

URL_HANDLER_PACKAGE = "robot.sim.urlhandler"     # pyserial finds protocol_sim.py there


def sim_robot_name(port: str) -> str | None:
    """NAME of the in-process simulated robot a port names (``sim://`` -> ``default``), None for a real port.

    A ``sim://`` URL with a path or options raises BadInputError naming ``robot.port``.
    """
    from robot.sim.urlhandler.protocol_sim import robot_name

    try:
        return robot_name(port)
    except ValueError as err:
        raise BadInputError(f"robot.port: {err}") from err


def register_sim_scheme() -> None:
    """Make ``serial.serial_for_url("sim://[NAME]")`` open an in-process simulated robot (idempotent)."""
    import serial

    if URL_HANDLER_PACKAGE not in serial.protocol_handler_packages:
        serial.protocol_handler_packages.append(URL_HANDLER_PACKAGE)


class Connection:
    """An open robot: the driver (:attr:`robot`, a robot.p2os.driver.Pioneer) and, on ``sim://``,
    the in-process simulated robot behind it (:attr:`sim`: its ``lock`` guards the world and the
    robot's state against the robot thread; None on a real port).  A context manager; closing
    closes the driver, then detaches the simulated robot."""

    def __init__(self, robot, port: str, sim=None, sim_name: str | None = None, world=None):
        self.robot, self.port, self.sim, self.world = robot, port, sim, world
        self._sim_name = sim_name

    @property
    def simulated(self) -> bool:
        """True for the in-process simulated robot."""
        return self.sim is not None

    def close(self) -> None:
        try:
            self.robot.close()
        finally:
            if self._sim_name is not None:
                from robot.sim import transports

                transports.detach(self._sim_name)

    def __enter__(self) -> "Connection":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def open_robot(cfg, port: str | None = None, world=None, *, time_scale: float | None = None) -> Connection:
    """Connect to the robot ``port`` names (default ``cfg.robot.port``) with the whole config ``cfg``.

    world : robot.sim.world.World the simulated robot drives in (``sim://`` only; default: no
        world, the robot moves freely).  A world with a real port is BadInputError.
    time_scale : ``sim://`` only: this run's sim.time_scale (default ``cfg.sim.time_scale``),
        already validated by the caller (e.g. ``collect_fm.time_scale``).
    Returns a connected :class:`Connection` (RobotConnectionError when the robot does not answer;
    the simulated robot is then detached again).
    """
    from robot.p2os.driver import Pioneer

    port = cfg.robot.port if port is None else port
    name = sim_robot_name(port)
    if name is None:
        if world is not None:
            raise BadInputError(f"robot.port: {port!r} is a real robot; a simulated world needs sim://")
        from robot.sim.clock import client_robot_config

        return Connection(Pioneer(client_robot_config(cfg.robot, cfg.robot.time_scale), port=port), port)
    from robot.sim import transports
    from robot.sim.clock import client_robot_config

    sim_cfg = cfg.sim if time_scale is None else dataclasses.replace(cfg.sim, time_scale=float(time_scale))
    register_sim_scheme()
    server = transports.attach(name, sim_cfg, body=world)
    try:
        robot = Pioneer(client_robot_config(cfg.robot, sim_cfg.time_scale), port=port)
    except BaseException:
        transports.detach(name)
        raise
    return Connection(robot, port, server, name, world)
