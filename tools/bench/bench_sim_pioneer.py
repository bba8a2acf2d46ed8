"""Benchmarks of the simulated Pioneer (robot/sim/pioneer.py).

The transports tick the robot in real time on a 2-core machine next to the renderer and the
supervisor, so one second of robot time (100 kinematics substeps, 10 SIPs, a MOVE in
progress) must cost a small fraction of a second; a command must be handled in well under
the 3-5 ms the AROS manual allows between commands.
"""
from __future__ import annotations

from robot.p2os.commands import Cmd
from robot.p2os.packet import command
from robot.sim.pioneer import SimPioneer
from tools.bench import Bench


class _Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def _open_robot(cfg):
    clock = _Clock()
    robot = SimPioneer(cfg.sim, clock=clock)
    for c in (Cmd.PULSE, Cmd.OPEN, Cmd.CLOSE):
        robot.receive(command(c))
    robot.receive(command(Cmd.OPEN, 1) + command(Cmd.ENABLE, 1))
    robot.pop_output()
    return robot, clock


def benchmarks(cfg) -> list[Bench]:
    robot, clock = _open_robot(cfg)
    move = command(Cmd.MOVE, 100)
    pulse = command(Cmd.PULSE)

    def one_second_of_motion():
        robot.receive(move)
        for _ in range(50):                    # the transport loop wakes every ~20 ms
            clock.t += 0.02
            robot.tick()
        robot.receive(pulse)
        robot.pop_output()

    def one_command():
        robot.receive(pulse)

    return [
        Bench("sim pioneer: 1 s robot time, MOVE, 10 SIPs", one_second_of_motion, n=50, budget_ms=20.0),
        Bench("sim pioneer: receive one command", one_command, n=500, budget_ms=0.5),
    ]
