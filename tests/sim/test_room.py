"""The simulated lab's textures (robot/sim/room.py)."""
import numpy as np

from robot.sim.room import _add_noise


def test_noise_drawn_a_block_of_rows_at_a_time_equals_one_draw():
    img = np.full((150, 37, 3), 100.0, np.float32)
    _add_noise(img, np.random.default_rng(4), 2.5, chunk=64)          # 64 + 64 + 22 rows
    want = np.full((150, 37, 3), 100.0, np.float32)
    want += np.random.default_rng(4).normal(0.0, 2.5, (150, 37, 1)).astype(np.float32)
    np.testing.assert_array_equal(img, want)
    other = np.full((150, 37, 3), 100.0, np.float32)
    _add_noise(other, np.random.default_rng(5), 2.5)
    assert not np.array_equal(other, want)
