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
