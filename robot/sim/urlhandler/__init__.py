"""pyserial protocol handlers of pta-robot: ``sim://`` (protocol_sim.py).

Registered by :func:`robot.sim.register_url_handler`, which appends this package to
``serial.protocol_handler_packages``; ``serial.serial_for_url("sim://")`` then works.
"""
