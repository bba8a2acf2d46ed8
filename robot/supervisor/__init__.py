"""The supervisor: one long-running loop capture -> unfold -> segment -> correct -> simulate -> act.

* :mod:`robot.supervisor.states` -- the states (an Enum) and the transitions (one table);
* :mod:`robot.supervisor.loop` -- :class:`Supervisor`, the state machine at work;
* :mod:`robot.supervisor.frames` -- fresh frames only (drop what the camera buffered before a move ended);
* :mod:`robot.supervisor.signals` -- signal handlers that only queue, and the shutdown deadline;
* :mod:`robot.supervisor.simlink` -- the simulated Pioneer behind a real pty (or sim://) with its world;
* :mod:`robot.supervisor.referee` -- the world's truth over a run: collided, through, the true path;
* :mod:`robot.supervisor.recorder`, :mod:`robot.supervisor.birdseye` -- what a run leaves on disk.

The simulation each cycle runs is robot/simulation.py's (the ``simulate`` section).
"""
