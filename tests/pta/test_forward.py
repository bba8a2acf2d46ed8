"""Visual and tactile forward models (pta/forward.py, paper Sect. 3.2): hand-computed values, the
batched model against its scalar twin (fitting: test_forward_fit.py; the range test:
tests/tools/fm/test_evaluation.py)."""
import math

import numpy as np
import pytest

from pta.forward import (CorrectionStep, ForwardModel, GeometricFM, PaperFM, tactile, tactile_one,
                         wrap_x)
from pta.moves import Move

IW = 1571
K = IW / (2 * math.pi)  # 250.03 px/rad
F, L, R = Move.FORWARD, Move.LEFT, Move.RIGHT


# --------------------------------------------------------------------------- hand-computed values
@pytest.mark.parametrize("x, move, x_next", [
    (760.0, L, 760 + 60 - 1571),     # a left turn moves x right; past the seam it comes back at -751
    (-760.0, R, -760 - 60 + 1571),   # and a right turn the other way: +751
    (-760.0, L, -700.0),             # no wrap
    (725.5, L, -785.5),              # 785.5 is outside [-785.5, 785.5): it is -785.5
    (-785.5, R, 725.5),
])
def test_rotation_is_constant_and_wraps_x(x, move, x_next):
    for params in (PaperFM(), GeometricFM()):
        out = ForwardModel(params).predict(np.array([[120.0, x, 110.0]]), move)
        assert out[0].tolist() == pytest.approx([120.0, x_next, 110.0])  # paper: (0, +-60, 0)


def test_paper_forward_against_hand_computation():
    m = ForwardModel(PaperFM())
    s = np.array([[50.0, 0.0, 120.0],         # straight ahead: cos = 1, sin = 0
                  [50.0, IW / 4, 120.0],      # abeam right: cos = 0, sin = 1
                  [50.0, -IW / 4, 120.0],     # abeam left: sin = -1
                  [50.0, -IW / 2, 120.0]])    # straight behind: cos = -1
    d = m.delta(s, F)
    dw = 0.00501 * 120 ** 2 - 0.482 * 120     # 14.304 (docs/simulated-world.md Sect. 7: 14.3)
    dx = 0.00555 * 120 ** 2 - 0.473 * 120     # 23.16 (23.2)
    dy = 0.00123 * 120 ** 2 - 0.118 * 120     # 3.552 (3.6)
    assert d[0] == pytest.approx([dw, 0.0, dy], abs=1e-9)
    assert d[1] == pytest.approx([0.0, dx, 0.0], abs=1e-9)
    assert d[2] == pytest.approx([0.0, -dx, 0.0], abs=1e-9)
    assert d[3] == pytest.approx([-dw, 0.0, -dy], abs=1e-9)


def test_geometric_forward_against_world_geometry():
    """Place the obstacle in the world, move the robot 0.1 m ahead, measure again."""
    geo = GeometricFM(radius_m=0.2, step_m=0.1, y_of_w=(87.0, 0.265, 0.0))
    for d, alpha in ((2.0, 0.0), (2.0, math.pi / 2), (1.0, -0.7), (3.5, 2.5)):
        ox, oy = d * math.cos(alpha), d * math.sin(alpha)   # robot frame: X ahead, Y left
        ox2 = ox - 0.1
        d2, alpha2 = math.hypot(ox2, oy), math.atan2(oy, ox2)
        w, w2 = 2 * K * math.asin(0.2 / d), 2 * K * math.asin(0.2 / d2)
        x, x2 = -K * alpha, -K * alpha2                      # x positive to the right
        out = ForwardModel(geo).predict(np.array([[w, x, 100.0]]), F)[0]
        assert out == pytest.approx([w2, x2, 100.0 + 0.265 * (w2 - w)], abs=1e-9)


def test_forward_moves_follow_the_sign_conventions():
    s = np.array([[60.0, 0.0, 110.0], [60.0, 300.0, 110.0], [60.0, -300.0, 110.0]])
    for params in (PaperFM(), GeometricFM()):
        d = ForwardModel(params).delta(s, F)
        assert d[0, 0] > 0 and d[0, 2] > 0          # an obstacle ahead grows and comes down
        assert d[1, 1] > 0 and d[2, 1] < 0          # side obstacles drift rearwards (towards |x| = 785)


def test_correction_step_against_hand_computation():
    # w' = 3.68 * 110 - 318.2 = 86.6; w_corr = (100 + 86.6) / 2 = 93.3; y_corr = 0.265 * 93.3 + 87.0
    out = CorrectionStep().apply(np.array([[100.0, -42.0, 110.0]]))
    assert out[0] == pytest.approx([93.3, -42.0, 111.7245])
    m = ForwardModel(PaperFM(), CorrectionStep())
    # after a left turn (0, +60, 0) the same correction applies to the predicted state
    assert m.predict(np.array([[100.0, -42.0, 110.0]]), L)[0] == pytest.approx([93.3, 18.0, 111.7245])
    assert ForwardModel(PaperFM(), None).predict(np.array([[100.0, -42.0, 110.0]]), L)[0] == \
        pytest.approx([100.0, 18.0, 110.0])


def test_tactile_fires_above_215_only():
    s = np.array([[[216.0, 0, 140], [np.nan] * 3],
                  [[214.0, 0, 140], [30.0, 100, 95]],
                  [[215.0, 0, 140], [np.nan] * 3],
                  [[np.nan] * 3, [np.nan] * 3]])
    assert tactile(s, 215.0).tolist() == [True, False, False, False]
    assert [tactile_one(row[:, 0], 215.0) for row in s] == [True, False, False, False]


# --------------------------------------------------------------------------- batched == scalar
def _random_states(rng, shape):
    s = np.stack([rng.uniform(10, 230, shape), rng.uniform(-785.5, 785.5, shape), rng.uniform(86, 150, shape)], -1)
    s[rng.random(shape) < 0.2] = np.nan     # absent obstacles
    return s


@pytest.mark.parametrize("params", [PaperFM(), PaperFM(dw=(0.006, -0.5), left=(1, 59, -1), right=(-1, -61, 2)),
                                    GeometricFM(), GeometricFM(step_m=0.09, w_offset=3.0,
                                                               y_of_w=(85.0, 0.31, -0.0002))])
@pytest.mark.parametrize("correction", [None, CorrectionStep()])
def test_batched_equals_scalar_loop(params, correction, rng):
    model = ForwardModel(params, correction)
    s = _random_states(rng, (4, 5, 3))                        # (batch, trials, obstacles)
    moves = rng.integers(0, 3, 5)                             # one per trial, broadcast over batch
    out = model.predict(s, moves)
    assert out.shape == s.shape
    for a in range(4):
        for t in range(5):
            for i in range(3):
                ref = model.predict_one(tuple(s[a, t, i]), int(moves[t]))
                np.testing.assert_allclose(out[a, t, i], ref, rtol=1e-12, atol=1e-9)
    assert np.array_equal(np.isnan(out), np.isnan(s))          # absent stays absent
    assert np.all((out[..., 1] >= -785.5) | np.isnan(out[..., 1]))
    assert np.all((out[..., 1] < 785.5) | np.isnan(out[..., 1]))


def test_rollout_iterates_predict(rng):
    model = ForwardModel(PaperFM(), CorrectionStep())
    s0 = _random_states(rng, (6, 2))
    moves = rng.integers(0, 3, (10, 6))
    path = model.rollout(s0, moves)
    s = s0
    for t in range(10):
        s = np.array([[model.predict_one(tuple(s[j, i]), moves[t, j]) for i in range(2)] for j in range(6)])
        np.testing.assert_allclose(path[t + 1], s, rtol=1e-10, atol=1e-8)


def test_bad_moves_and_bad_parameters_raise():
    with pytest.raises(ValueError, match="moves"):
        ForwardModel().delta(np.zeros((1, 3)), 3)
    with pytest.raises(ValueError, match="radius_m"):
        GeometricFM(radius_m=0.0)
    with pytest.raises(ValueError, match="y_of_w"):
        GeometricFM(y_of_w=(80.0, -0.1, 0.0))
    with pytest.raises(ValueError, match="dx"):
        PaperFM(dx=(1.0, float("nan")))


def test_wrap_x_range():
    x = np.array([-785.5, 785.5, 0.0, 1571.0, -1e-13 - 785.5, 2000.0])
    np.testing.assert_allclose(wrap_x(x), [-785.5, -785.5, 0.0, 0.0, -785.5, 2000.0 - 1571.0], atol=1e-9)
