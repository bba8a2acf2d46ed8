"""The IM's modules (paper Eq. 4): by hand on fixed betas, and the span path against drawing."""
import numpy as np
import pytest

from pta.blob import BlobMapping, draw
from pta.inverse import InverseModel, decide_det

MAP = BlobMapping((-2.239, 0.6501, -0.001803))
N = 42 * 197


def model(means, betas, tactile_w=215.0):
    return InverseModel(means=means, betas=betas, blob=MAP, tactile_w=tactile_w)


def test_eq4_by_hand_on_fixed_betas():
    means = np.zeros((3, N))
    betas = np.zeros((3, N))
    # module 0: +0.25 on pixel (10, 50), mean 0.2 there; module 1: -0.1 on every pixel of row 0;
    # module 2: 0.05 on pixel 7 and 0.03 on pixel 8, means 1 and 0.5
    betas[0, 10 * 197 + 50] = 0.25
    means[0, 10 * 197 + 50] = 0.2
    betas[1, :197] = -0.1
    betas[2, 7], betas[2, 8] = 0.05, 0.03
    means[2, 7], means[2, 8] = 1.0, 0.5
    im = model(means, betas)
    x = np.zeros((42, 197))
    x[10, 50] = 1.0      # module 0: 0.5 + 0.25 * (1 - 0.2) = 0.7
    x[0, :20] = 1.0      # module 1: 0.5 - 0.1 * 20 = -1.5
    x[0, 8] = 1.0        # (inside row 0 already) module 2: 0.5 + 0.05 * (0 - 1) + 0.03 * (1 - 0.5) = 0.465
    x[0, 7] = 0.0
    want = (0.7, 0.5 - 0.1 * 19, 0.465)
    np.testing.assert_allclose(im.qhat_images(x), want)
    np.testing.assert_allclose(im.qhat_images(x.reshape(-1)), want)
    np.testing.assert_allclose(im.qhat_images(np.stack([x, np.zeros_like(x)])),
                               [want, (0.5 - 0.25 * 0.2, 0.5, 0.5 - 0.05 - 0.015)])


def test_empty_state_gives_half_minus_beta_dot_mean():
    rng = np.random.default_rng(0)
    means, betas = rng.uniform(0, 1, (3, N)), rng.normal(0, 0.01, (3, N))
    im = model(means, betas)
    want = 0.5 - np.sum(means * betas, axis=1)
    np.testing.assert_allclose(im.qhat(np.full((2, 3), np.nan)), want, rtol=1e-12)
    np.testing.assert_allclose(im.qhat_drawn(np.full((2, 3), np.nan)), want, rtol=1e-12)
    # no rows at all (the scalar simulation drops NaN rows, so an empty perception arrives so)
    np.testing.assert_allclose(im.qhat(np.zeros((0, 3))), want, rtol=1e-12)
    np.testing.assert_allclose(im.qhat(np.zeros((1, 0, 3))), [want], rtol=1e-12)
    np.testing.assert_allclose(im.qhat_drawn(np.zeros((0, 3))), want, rtol=1e-12)


@pytest.mark.parametrize("seed", [1, 2])
def test_spans_equal_draw_then_dot(seed):
    rng = np.random.default_rng(seed)
    means, betas = rng.uniform(0, 1, (3, N)), rng.normal(0, 0.02, (3, N))
    im = model(means, betas)
    n = 200
    w = rng.uniform(15, 240, (n, 10))
    x = rng.uniform(-785.5, 785.5, (n, 10))
    x[:60] = rng.uniform(690, 880, (60, 10))          # crowd at the seam, overlapping
    x[60:100] = rng.normal(0, 40, (40, 10))           # crowd straight ahead, overlapping
    y = 84.6 + 0.33 * w + rng.normal(0, 5, w.shape)
    s = np.stack([w, x, y], -1)
    s[rng.random((n, 10)) < 0.2] = np.nan
    q_span = im.qhat(s)
    q_draw = im.qhat_images(draw(s, MAP))
    assert q_span.shape == (n, 3)
    np.testing.assert_allclose(q_span, q_draw, rtol=0, atol=1e-12)
    # one state at a time gives the same as the batch; DET on top of it
    for i in (0, 61, 150):
        np.testing.assert_allclose(im.qhat(s[i]), q_span[i], rtol=0, atol=1e-13)
    np.testing.assert_array_equal(im.decide(s), decide_det(q_draw))
    # a batch of batches
    np.testing.assert_allclose(im.qhat(s.reshape(4, 50, 10, 3)), q_span.reshape(4, 50, 3), atol=1e-13)


def test_rejects_bad_arrays():
    z = np.zeros((3, N))
    with pytest.raises(ValueError, match="betas"):
        model(z, np.zeros((3, N - 1)))
    bad = z.copy()
    bad[1, 5] = np.nan
    with pytest.raises(ValueError, match="means"):
        model(bad, z)
    with pytest.raises(ValueError, match="tactile_w"):
        model(z, z, tactile_w=float("nan"))
    with pytest.raises(ValueError):
        model(z, z).qhat_images(np.zeros(100))


def test_model_arrays_are_read_only_copies():
    means, betas = np.zeros((3, N)), np.zeros((3, N))
    im = model(means, betas)
    betas[0, 0] = 1.0                      # the caller's array changes later
    assert im.betas[0, 0] == 0.0
    with pytest.raises(ValueError):
        im.betas[0, 0] = 2.0
