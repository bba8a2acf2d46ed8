"""Fit details that the main tests leave open (pta/forward_fit.py): the rotation means and s.d.
by hand; fit statistics (R^2, rms) on data whose residuals are known; NaN rows dropped; the edge
warning; too few forward examples."""
import math

import numpy as np
import pytest

from pta.forward import ForwardModel, GeometricFM, PaperFM
from pta.forward_fit import fit_geometric, fit_paper, rotation_means
from pta.moves import Move


def test_rotation_means_and_sd_by_hand():
    m = np.array([Move.LEFT, Move.LEFT, Move.RIGHT, Move.RIGHT, Move.FORWARD])
    ds = np.array([[0.0, 58.0, 1.0], [2.0, 62.0, -1.0], [0.0, -59.0, 0.0], [0.0, -61.0, 0.0], [9.0, 9.0, 9.0]])
    r = rotation_means(m, ds)
    assert r["left"] == pytest.approx((1.0, 60.0, 0.0)) and r["right"] == pytest.approx((0.0, -60.0, 0.0))
    # population s.d.: |58 - 60| = |62 - 60| = 2 -> 2; w: 1; y: 1
    assert r["left_sd"] == pytest.approx((1.0, 2.0, 1.0)) and r["right_sd"] == pytest.approx((0.0, 1.0, 0.0))
    with pytest.raises(ValueError, match="no right-turn"):
        rotation_means(m[:2], ds[:2])


def _exact_paper_examples(n=400, seed=0):
    rng = np.random.default_rng(seed)
    true = PaperFM(dw=(0.006, -0.55), dx=(0.0062, -0.50), dy=(0.0014, -0.13))
    s = np.stack([rng.uniform(20, 200, n), rng.uniform(-785, 785, n), rng.uniform(88, 145, n)], -1)
    m = np.resize([Move.FORWARD, Move.FORWARD, Move.LEFT, Move.RIGHT], n)
    return true, s, m, ForwardModel(true).delta(s[:, None, :], m)[:, 0, :]


def test_fit_paper_on_exact_data_with_nan_rows_dropped():
    true, s, m, ds = _exact_paper_examples()
    ds[5] = np.nan                                                 # a lost track: not an example
    s[9, 1] = np.nan
    fit, stats = fit_paper(s, m, ds)
    for name in ("dw", "dx", "dy"):
        np.testing.assert_allclose(getattr(fit, name), getattr(true, name), rtol=1e-9)
    assert stats["n_forward"] + stats["n_left"] + stats["n_right"] == 398
    assert stats["r2_dx"] == pytest.approx(1.0) and stats["rms_dx"] == pytest.approx(0.0, abs=1e-9)


def test_fit_statistics_on_residuals_known_by_hand():
    true, s, m, ds = _exact_paper_examples()
    fwd = m == Move.FORWARD
    signs = np.where(np.arange(fwd.sum()) % 2 == 0, 1.0, -1.0)
    ds_noisy = ds.copy()
    # a residual of +-2 px in dx, orthogonal enough to the forms that the fit keeps them (checked:
    # the fitted coefficients stay within 1 %); rms 2, R^2 = 1 - 4 / var(dx)
    ds_noisy[fwd, 1] += 2.0 * signs
    fit, stats = fit_paper(s, m, ds_noisy)
    res = ds_noisy[fwd, 1] - ForwardModel(fit).delta(s[fwd][:, None, :], np.zeros(fwd.sum(), int))[:, 0, 1]
    assert stats["rms_dx"] == pytest.approx(math.sqrt(np.mean(res ** 2)))
    assert stats["rms_dx"] == pytest.approx(2.0, abs=0.05)
    assert stats["r2_dx"] == pytest.approx(1.0 - np.mean(res ** 2) / np.var(ds_noisy[fwd, 1]))
    assert 0.9 < stats["r2_dx"] < 1.0


def test_fit_needs_two_forward_examples():
    m = np.array([Move.FORWARD, Move.LEFT, Move.RIGHT])
    s = np.array([[50.0, 0.0, 110.0]] * 3)
    with pytest.raises(ValueError, match="two forward"):
        fit_paper(s, m, np.zeros((3, 3)))
    with pytest.raises(ValueError, match="two forward"):
        fit_geometric(s, m, np.zeros((3, 3)), np.array([[30.0, 95.0], [60.0, 103.0], [90.0, 111.0]]))


def test_fit_geometric_rms_and_a_step_at_the_edge_of_its_range():
    rng = np.random.default_rng(3)
    n = 1500
    true = GeometricFM(step_m=0.08)
    s = np.stack([rng.uniform(20, 200, n), rng.uniform(-785, 785, n), rng.uniform(88, 145, n)], -1)
    m = np.resize([Move.FORWARD, Move.LEFT, Move.RIGHT], n)
    ds = ForwardModel(true).delta(s[:, None, :], m)[:, 0, :]
    noise = np.where(rng.random((n, 3)) < 0.5, -0.5, 0.5)          # +-0.5 px exactly: rms 0.5
    w = np.linspace(20, 215, 50)
    wy = np.stack([w, true.y_rel(w)], 1)
    fit, stats = fit_geometric(s, m, ds + noise, wy)
    assert fit.step_m == pytest.approx(0.08, abs=0.002)
    assert stats["rms_dw_dx"] == pytest.approx(0.5, abs=0.03)      # over dw and dx residuals together
    assert "warning" not in stats
    # the data's step 0.08 lies outside a search range ending at 0.06: the fit says so
    fit, stats = fit_geometric(s, m, ds, wy, step_range=(0.0, 0.06))
    assert fit.step_m == pytest.approx(0.06)
    assert "step_m" in stats["warning"] and "at the edge" in stats["warning"]
