"""tools/refit/scores.py: the correction's range bands, and the rule that takes a refitted correction."""
import numpy as np
import pytest

from tools.refit import scores as sc


def test_a_segment_falls_in_the_band_of_the_range_its_width_gives():
    """Widths of a 0.2 m radius obstacle at 0.8, 1.5, 2.5 and 3.5 m (2 asin(r / d) x 1571 / 2 pi, worked by
    hand: 126.4, 66.9, 40.0, 28.6 px) land one in each band, and every width in exactly one."""
    w = np.array([126.4, 66.9, 40.0, 28.6])
    bands = sc.range_bands(w, 0.2, 1571)
    assert list(bands) == ["correction_0-1m", "correction_1-2m", "correction_2-3m", "correction_3m+"]
    assert np.array_equal(np.array(list(bands.values())), np.eye(4, dtype=bool))
    many = np.linspace(5, 300, 500)
    assert (np.array(list(sc.range_bands(many, 0.2, 1571).values())).sum(0) == 1).all()
    # the band edges, by hand: 100.69 px at 1 m, 50.09 at 2, 33.36 at 3
    edge = sc.range_bands(np.array([100.6, 100.8, 33.3, 33.4]), 0.2, 1571)
    assert edge["correction_1-2m"].tolist() == [True, False, False, False]
    assert edge["correction_3m+"].tolist() == [False, False, True, False]
    from pta.geometry import width_at

    at = np.array([float(width_at(d, 0.2, 1571)) for d in (1.0, 2.0, 3.0)])     # exactly at 1, 2, 3 m: the nearer
    exact = sc.range_bands(at, 0.2, 1571)                                         # band's far end
    assert [exact[k].tolist() for k in ("correction_1-2m", "correction_2-3m", "correction_3m+")] == \
        [[True, False, False], [False, True, False], [False, False, True]]


def verdicts(**v):
    names = dict(zip(("correction_0-1m", "correction_1-2m", "correction_2-3m", "correction_3m+"), "abcd"))
    out = {"fm_1": {"verdict": "worse"}}                 # not the correction's: take_correction ignores it
    out |= {n: {"verdict": v.get(k, "within noise")} for n, k in names.items()}
    return out


@pytest.mark.parametrize("v, taken", [
    (dict(a="better", b="better", c="better", d="better"), True),
    (dict(a="better", b="better", c="worse", d="better"), False),     # better near, worse at 2-3 m: kept
    (dict(a="better", b="better", c="within noise", d="better"), False),   # not shown better at 2-3 m: kept
    (dict(a="better", b="better", c="better", d="unknown"), False),   # too little held out beyond 3 m: kept
    (dict(), False),                                                  # all within noise
])
def test_a_refitted_correction_is_taken_only_when_better_in_every_range_band(v, taken):
    ok, why = sc.take_correction(verdicts(**v))
    assert ok is taken
    if not taken and v:
        assert next(k for k, x in v.items() if x != "better") in "abcd"
        assert {"c": "2-3m", "d": "3m+"}.get(next(k for k, x in v.items() if x != "better"), "") in why


def test_without_its_bands_the_correction_is_not_taken():
    assert sc.take_correction({"fm_1": {"verdict": "better"}})[0] is False


def test_the_refitted_correction_fits_relative_errors_and_keeps_the_colour_factors():
    """Recordings hold no true widths: the colour factors stay the current model's; the far and near models are
    fitted as make models fits them, for the distance's relative error (tools.perception.correction_fit)."""
    import numpy as np

    from robot.modelfiles.correction import CorrectionModel
    from tools.perception.matching import Collected, fit_all
    from tools.refit.fitting import fit_correction

    rng = np.random.default_rng(2)
    n = 800
    y = np.concatenate([rng.uniform(90, 135, n // 2), rng.uniform(136, 170, n // 2)])
    h = rng.uniform(8, 60, n)
    w = np.where(y <= 135, 1.5 * y + 1.3 * h - 130.0, 3.6 * y + 1.9 * h - 440.0) * (1 + rng.normal(0, 0.03, n))
    c = Collected(d=np.full(n, np.nan), x_true=np.full(n, np.nan), w=w, h=h, x=np.zeros(n), y=y, n_placed=0,
                  n_missed=0, n_extra=0)
    current = CorrectionModel(far=(1.0, 1.0, -100.0), near=(3.0, 1.0, -400.0), y_from_w=(0.28, 86.0),
                              color_scale=(("green", 1.02), ("red", 0.99)))
    m, _ = fit_correction(c, current)
    assert m.color_scale == current.color_scale
    np.testing.assert_allclose(m.far, fit_all(c, 135.0, "bbox", "relative")["far"][0], rtol=1e-5)
    assert not np.allclose(m.far, fit_all(c, 135.0, "bbox", "px")["far"][0], rtol=1e-5)
