"""Visual and tactile forward models (paper Sect. 3.2): hand-computed values, the batched
model against its scalar twin, fitting on data with known coefficients, the range test."""
import math

import numpy as np
import pytest

from pta.forward import (CorrectionStep, ForwardModel, GeometricFM, PaperFM, tactile, tactile_one,
                         wrap_x)
from pta.forward_fit import fit_geometric, fit_paper, fit_y_of_w
from pta.moves import Move, format_moves, parse_moves

IW = 1571
K = IW / (2 * math.pi)  # 250.03 px/rad
F, L, R = Move.FORWARD, Move.LEFT, Move.RIGHT


# --------------------------------------------------------------------------- moves
def test_move_letters_round_trip_and_bad_letter():
    assert parse_moves("FLR rf").tolist() == [0, 1, 2, 2, 0]
    assert format_moves([0, 1, 2, Move.LEFT]) == "FLRL"
    assert Move.from_letter("r") is Move.RIGHT and Move.LEFT.letter == "L"
    with pytest.raises(ValueError, match="position 2: 'X'"):
        parse_moves("FLX")
    with pytest.raises(ValueError, match="3"):
        format_moves([0, 3])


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


# --------------------------------------------------------------------------- fitting
def _synthetic_examples(rng, model: ForwardModel, n: int, noise: float):
    s = np.stack([rng.uniform(20, 200, n), rng.uniform(-785.5, 785.5, n), rng.uniform(88, 145, n)], -1)
    m = rng.choice(3, n, p=[0.5, 0.25, 0.25])
    ds = model.delta(s[:, None, :], m)[:, 0, :] + rng.normal(0, noise, (n, 3))
    return s, m, ds


def test_fit_paper_recovers_known_coefficients(rng):
    true = PaperFM(dw=(0.0060, -0.55), dx=(0.0062, -0.50), dy=(0.0014, -0.13),
                   left=(0.5, 59.0, -0.2), right=(-0.3, -61.0, 0.1))
    s, m, ds = _synthetic_examples(rng, ForwardModel(true), 6000, noise=1.0)
    fit, stats = fit_paper(s, m, ds)
    for name in ("dw", "dx", "dy"):
        np.testing.assert_allclose(getattr(fit, name), getattr(true, name), rtol=0.03, err_msg=name)
    np.testing.assert_allclose(fit.left, true.left, atol=0.1)
    np.testing.assert_allclose(fit.right, true.right, atol=0.1)
    assert stats["n_forward"] + stats["n_left"] + stats["n_right"] == 6000
    assert stats["rms_dx"] == pytest.approx(1.0, abs=0.1)      # the noise we added


def test_fit_geometric_recovers_step_offset_and_y_relation(rng):
    true = GeometricFM(radius_m=0.2, step_m=0.09, w_offset=2.0, y_of_w=(86.0, 0.30, -0.0002),
                       left=(0.0, 59.8, 0.0), right=(0.0, -59.8, 0.0))
    s, m, ds = _synthetic_examples(rng, ForwardModel(true), 4000, noise=0.5)
    w = rng.uniform(20, 215, 3000)
    wy = np.stack([w, true.y_rel(w) + rng.normal(0, 0.5, w.size)], 1)
    fit, stats = fit_geometric(s, m, ds, wy, radius_m=0.2)
    assert fit.step_m == pytest.approx(0.09, abs=0.002)
    assert fit.w_offset == pytest.approx(2.0, abs=0.5)
    np.testing.assert_allclose(fit.y_rel([30.0, 100.0, 200.0]), true.y_rel([30.0, 100.0, 200.0]), atol=0.2)
    assert "warning" not in stats


def test_fit_y_of_w_falls_back_to_a_line_when_the_parabola_falls():
    w = np.linspace(20, 200, 50)
    y = 150.0 - 0.4 * w + 0.003 * w ** 2          # c1 < 0: falls at small w
    coef, _ = fit_y_of_w(np.stack([w, y], 1))
    assert coef[2] == 0.0 and coef[1] > 0


def test_fit_on_the_camera_geometry_finds_the_executed_step(tmp_path):
    """End to end: a noise-free synthetic dataset from the sim-camera geometry (executed step
    0.077 m) -> learning examples -> fit: the step comes back."""
    from robot.dataset import learning_examples, load_dataset, observed_segments
    from tools.fm.synth import write_dataset

    write_dataset(tmp_path / "ds", 16, seed=3, noise_sd=0.0, motion_noise=0.0, step_m=0.077)
    d = load_dataset(tmp_path / "ds")
    s, m, ds = learning_examples(d)
    geo, _ = fit_geometric(s, m, ds, observed_segments(d)[:, [0, 3]])
    assert geo.step_m == pytest.approx(0.077, abs=0.002)
    paper, _ = fit_paper(s, m, ds)
    assert paper.left[1] == pytest.approx(13.7 * K * math.pi / 180, abs=0.6)   # 59.8 px per 13.7 deg


# --------------------------------------------------------------------------- range test
def test_range_test_geometric_approaches_and_paper_recedes_at_4m():
    from tools.fm.evaluation import range_test
    from tools.fm.camera import Camera

    cam = Camera.from_config()
    geo = range_test(ForwardModel(GeometricFM(step_m=0.077)), cam, (2.0, 3.0, 4.0), step_m=0.077)
    # real robot: contact at w > 215, d = 0.2 / sin(215 / (2 K)) = 0.480 m; floor((d - 0.480) / 0.077) + 1
    assert [r.steps_real for r in geo] == [20, 33, 46]
    for r in geo:
        assert r.monotone and abs(r.steps - r.steps_real) <= 1
    paper = range_test(ForwardModel(PaperFM()), cam, (4.0,), step_m=0.077)[0]
    # y(4 m) ~ 92.7: dy = 0.00123 y^2 - 0.118 y < 0 -- receding from the first step
    assert not paper.monotone and paper.first_bad == 1 and paper.steps is None
