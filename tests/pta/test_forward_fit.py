"""Fitting the forward models (pta/forward_fit.py, paper Sect. 3.2): known coefficients come back
from synthetic examples, and the executed step from the simulated camera's geometry (docs/simulated-world.md)."""
import math

import numpy as np
import pytest

from pta.forward import ForwardModel, GeometricFM, PaperFM
from pta.forward_fit import fit_geometric, fit_paper, fit_y_of_w

K = 1571 / (2 * math.pi)  # 250.03 px/rad: the paper's panorama width over a full turn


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
    """End to end: a noise-free synthetic dataset from the simulated camera's geometry (executed step
    0.077 m) -> learning examples -> fit: the step comes back."""
    from robot.datasets.fm import learning_examples, load_dataset, observed_segments
    from tools.fm.synth import write_dataset

    write_dataset(tmp_path / "ds", 16, seed=3, noise_sd=0.0, motion_noise=0.0, step_m=0.077)
    d = load_dataset(tmp_path / "ds")
    s, m, ds = learning_examples(d)
    geo, _ = fit_geometric(s, m, ds, observed_segments(d)[:, [0, 3]])
    assert geo.step_m == pytest.approx(0.077, abs=0.002)
    paper, _ = fit_paper(s, m, ds)
    assert paper.left[1] == pytest.approx(13.7 * K * math.pi / 180, abs=0.6)   # 59.8 px per 13.7 deg
