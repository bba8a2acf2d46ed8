"""The supervisor wired as `run` wires it, over the simulated Pioneer's pty, for tests.

``rig(cfg, world_file, ...)`` -> (Supervisor, SimLink); the caller runs ``sup.run()`` and
closes the link.  The IM is the hand-set one of tools/im/hand_im.py (good for the straight
arrangements in data/supervisor only; the trained IM is not used here).
"""
from pathlib import Path

import numpy as np

from pta.blob import BlobMapping
from robot.camera import open_camera
from robot.config import load_config, with_overrides
from robot.modelfiles.fm import tactile_w_from_config
from robot.perception import Perception
from robot.supervisor.loop import Supervisor
from robot.supervisor.simlink import SimLink, simulated_world
from robot.supervisor.loop import supervisor_simulation
from tools.im.hand_im import hand_im

ROOT = Path(__file__).resolve().parents[2]
CORRIDOR = ROOT / "data/supervisor/corridor-straight.yaml"
DEAD_END = ROOT / "data/supervisor/dead_end-straight.yaml"


def fast_config(**supervisor):
    """The default config, the simulated robot 10x faster than the wall, quick back-offs."""
    over = {"supervisor": {"sim_time_scale": 10.0, "fault_backoff_initial_s": 0.05, "fault_backoff_max_s": 0.2,
                           **supervisor}}
    return with_overrides(load_config(), over)


def rig(cfg, world_file=CORRIDOR, seed=0, camera=None, cycles=None, **kw):
    world = simulated_world(cfg, world_file, seed)
    link = SimLink(cfg, world)
    im = hand_im(BlobMapping(cfg.im.blob_h_of_w, cfg.im.blob_radius_scale), tactile_w_from_config(cfg))
    sim = supervisor_simulation(cfg, im=im)
    cam = camera if camera is not None else (lambda: open_camera(cfg, world=world))
    sup = Supervisor(cfg, link.open, cam, sim, Perception(cfg), np.random.default_rng(seed), cycles=cycles,
                     referee=link, **kw)
    return sup, link
