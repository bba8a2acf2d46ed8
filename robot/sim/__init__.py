"""The simulated world and the simulated Pioneer (robot side of P2OS); imports nothing from pta/."""
from __future__ import annotations

URL_HANDLER_PACKAGE = "robot.sim.urlhandler"


def register_url_handler(sim_cfg=None) -> None:
    """Make ``serial.serial_for_url("sim://[NAME]")`` open the in-process simulated Pioneer.

    Idempotent.  ``sim_cfg`` (a SimRobotConfig or a whole Config), if given, becomes the
    config of ``sim://`` robots created on their first open; to give one a world, use
    ``robot.sim.transports.attach(NAME, sim_cfg, body=world)`` before opening it.
    """
    import serial

    if URL_HANDLER_PACKAGE not in serial.protocol_handler_packages:
        serial.protocol_handler_packages.append(URL_HANDLER_PACKAGE)
    if sim_cfg is not None:
        from robot.sim import transports

        transports.set_default_config(sim_cfg)


def driver_config(cfg, port: str):
    """The driver's RobotConfig for ``port``: for ``sim://`` the in-process simulated Pioneer is
    registered with the config's sim section (not the built-in defaults), and since its clock runs
    ``sim.time_scale`` times faster, the driver's keep-alive and timeouts are scaled to match.
    A real port gets ``cfg.robot`` unchanged."""
    if not port.lower().startswith("sim://"):
        return cfg.robot
    from robot.sim.clock import client_robot_config

    register_url_handler(cfg.sim)
    return client_robot_config(cfg.robot, cfg.sim.time_scale)
