"""The simulated world and the simulated Pioneer (robot side of P2OS); imports nothing from pta/.

The ``sim://`` pyserial scheme (robot/sim/urlhandler) is registered, and its robot attached
with the config's sim section, by the edge that opens robots: robot/connect.py.
"""
