"""The live view: a read-only web page of what the robot perceives and imagines (issue 12).

* :mod:`robot.liveview.access`   who may bind and who may ask (loopback, token);
* :mod:`robot.liveview.pictures` the pictures of one :class:`robot.snapshot.CycleSnapshot` (OpenCV);
* :mod:`robot.liveview.renderer` renders them in its own thread, at most ``max_fps``, only when watched;
* :mod:`robot.liveview.page`     the HTML page that polls the status and reloads the pictures;
* :mod:`robot.liveview.server`   :class:`LiveView`, the HTTP server and the supervisor's watcher.
"""
from robot.liveview.server import LiveView

__all__ = ["LiveView"]
