"""The robot's edge (robot/connect.py): one decision sim:// vs real, the simulated robot attached
with the config's sim section, the driver's timeouts scaled by sim.time_scale."""
import dataclasses
import time

import numpy as np
import pytest

from robot.config import Config
from robot.connect import open_robot, sim_robot_name
from robot.errors import BadInputError
from robot.sim import transports
from robot.sim.arrangement import Arrangement, Obstacle, Pose
from robot.sim.transports import serve_tcp
from robot.sim.world import World

CFG = Config()


@pytest.mark.parametrize("port, name", [
    ("sim://", "default"), ("sim://arm", "arm"), ("SIM://arm", "arm"), ("Sim://", "default"), ("sim:///", "default"),
    ("/dev/ttyUSB0", None), ("/dev/pts/3", None), ("socket://127.0.0.1:8101", None), ("simulator", None),
    ("sim:/x", None),               # no "://": pyserial opens it as a device path, so do we
])
def test_a_port_is_the_in_process_robot_only_for_a_sim_url_in_any_case(port, name):
    assert sim_robot_name(port) == name


@pytest.mark.parametrize("port", ["sim://a?faults=drop", "sim://a/b", "SIM://a#x"])
def test_a_sim_url_with_options_is_bad_input_naming_the_port(port):
    with pytest.raises(BadInputError, match="robot.port") as err:
        sim_robot_name(port)
    assert port in str(err.value) and "\n" not in str(err.value)


def test_a_world_with_a_real_port_is_bad_input():
    world = World(Arrangement("e", None, Pose(0.0, 0.0, 90.0), ()), CFG.world, CFG.sim, np.random.default_rng(0))
    with pytest.raises(BadInputError, match="real robot"):
        open_robot(CFG, "socket://127.0.0.1:1", world=world)


def test_an_upper_case_sim_port_drives_the_world_with_the_configs_sim_section_and_scaled_timeouts():
    # the config's sim section, not the defaults: 11.5 V and true forward 0.5 of odometry; its clock 10 x faster
    cfg = dataclasses.replace(CFG, sim=dataclasses.replace(CFG.sim, battery_v=11.5, forward_fraction=0.5,
                                                           forward_noise=0.0, time_scale=10.0))
    world = World(Arrangement("e", None, Pose(0.0, 0.0, 90.0), (Obstacle(2.0, 2.0, "red"),)), cfg.world, cfg.sim,
                  np.random.default_rng(0))
    with open_robot(cfg, "SIM://edge-test", world=world) as conn:
        assert conn.simulated and conn.world is world
        assert conn.robot.cfg.keepalive_s == pytest.approx(CFG.robot.keepalive_s / 10)
        assert conn.robot.cfg.motion_timeout_s == pytest.approx(CFG.robot.motion_timeout_s / 10)
        st = conn.robot.move(200)
        assert abs(st.x_mm - 200) <= CFG.robot.move_tolerance_mm and st.battery_v == pytest.approx(11.5)
        assert world.true_pose.y == pytest.approx(0.100, abs=0.006)     # 0.5 x ~200 mm, executed in the world
        server = conn.sim
    # closed: the simulated robot is detached (the name now gives a new robot)
    fresh = transports.lookup("edge-test")
    try:
        assert fresh is not server
    finally:
        transports.detach("edge-test")


def test_a_real_port_gets_the_robot_section_unchanged():
    cfg = dataclasses.replace(CFG, sim=dataclasses.replace(CFG.sim, time_scale=10.0))   # not for a real port
    with serve_tcp(CFG.sim, "127.0.0.1", 0) as srv:
        with open_robot(cfg, srv.url) as conn:
            assert not conn.simulated and conn.sim is None
            assert conn.robot.cfg == cfg.robot
            assert conn.robot.state.battery_v == pytest.approx(CFG.sim.battery_v)


def test_a_real_port_to_a_faster_robot_gets_the_driver_timeouts_divided_by_robot_time_scale():
    """A simulated Pioneer behind a socket, its clock 10x the wall (make soak): robot.time_scale 10
    scales the driver as sim:// scales it; at 1 (a real robot) nothing changes (above)."""
    from robot.sim.clock import ScaledClock
    from robot.sim.pioneer import SimPioneer

    sim = dataclasses.replace(CFG.sim, time_scale=10.0)
    cfg = dataclasses.replace(CFG, robot=dataclasses.replace(CFG.robot, time_scale=10.0))
    with serve_tcp(sim, "127.0.0.1", 0, robot=SimPioneer(sim, clock=ScaledClock(10.0))) as srv:
        with open_robot(cfg, srv.url) as conn:
            assert not conn.simulated
            assert conn.robot.cfg.keepalive_s == pytest.approx(CFG.robot.keepalive_s / 10)
            assert conn.robot.cfg.reconnect_max_s == pytest.approx(CFG.robot.reconnect_max_s / 10)
            time.sleep(1.0)                 # 10 robot s: the keep-alive beat the robot's 2 s watchdog
            assert conn.robot.link_up and conn.robot.state.battery_v == pytest.approx(CFG.sim.battery_v)
