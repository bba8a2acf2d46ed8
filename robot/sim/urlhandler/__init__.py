"""pyserial protocol handlers of pta-robot: ``sim://`` (protocol_sim.py).

Registered by :func:`robot.connect.register_sim_scheme`, which appends this package to
``serial.protocol_handler_packages``; ``serial.serial_for_url("sim://")`` then works.
"""
