"""The IM collection's walk (robot/collect/im_walk.py): each knob does what it says, on hand-built states."""
import dataclasses

import numpy as np

from pta.moves import Move
from robot.collect.im_walk import ImWalkParams, next_move

P = ImWalkParams(p_forward=0.5, near_w=180.0, ahead_px=392.75, seek_w=150.0, p_seek=1.0, aim_px=32.7)


def test_no_forward_move_inside_the_ring_margin_ahead():
    rng = np.random.default_rng(0)
    close_right = np.array([[185.0, 100.0, 140.0], [90.0, -300.0, 110.0]])
    close_left = np.array([[185.0, -390.0, 140.0]])
    moves = [next_move(rng, close_right, P) for _ in range(300)]
    assert all(m != Move.FORWARD for m, _ in moves)
    assert any(why == "backoff" and m == Move.LEFT for m, why in moves)      # turned away from the right
    assert all(m != Move.FORWARD for m, _ in (next_move(rng, close_left, P) for _ in range(300)))
    # just outside the margin (w 179 < 180) or behind (|x| > 392.75): F is drawn again
    for s in (np.array([[179.0, 0.0, 140.0]]), np.array([[200.0, 400.0, 140.0]])):
        ms = [next_move(rng, s, P)[0] for _ in range(300)]
        assert 100 < ms.count(Move.FORWARD) < 200


def test_seek_heads_for_the_widest_obstacle_when_none_is_near():
    rng = np.random.default_rng(1)
    far = lambda x: np.array([[120.0, x, 120.0], [80.0, -x, 110.0]])   # widest at x
    for x, want in ((-200.0, Move.LEFT), (200.0, Move.RIGHT), (30.0, Move.FORWARD), (-700.0, Move.LEFT)):
        assert all(next_move(rng, far(x), P) == (want, "seek") for _ in range(50))
    # one obstacle at seek_w or wider: no seeking, random moves with p_forward
    ms = [next_move(rng, np.array([[150.0, -200.0, 130.0]]), P) for _ in range(600)]
    assert all(why == "random" for _, why in ms)
    freq = np.bincount([m for m, _ in ms], minlength=3) / 600
    assert abs(freq[0] - 0.5) < 0.07 and abs(freq[1] - 0.25) < 0.07
    # p_seek 0.3: about 30 % seek
    p = dataclasses.replace(P, p_seek=0.3)
    whys = [next_move(rng, far(-200.0), p)[1] for _ in range(1000)]
    assert abs(whys.count("seek") / 1000 - 0.3) < 0.05
