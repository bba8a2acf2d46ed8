"""Forward-model details that the main tests leave open (pta/forward.py): Y(w) held at its
vertex of a falling parabola, by hand (fitting details: test_forward_fit_details.py)."""
import pytest

from pta.forward import GeometricFM


def test_y_of_w_is_held_at_the_vertex_of_a_falling_parabola():
    geo = GeometricFM(y_of_w=(85.0, 0.31, -0.0002))
    # vertex w = 0.31 / 0.0004 = 775: Y = 85 + 0.31 * 775 - 0.0002 * 775^2 = 85 + 240.25 - 120.125
    assert geo.y_rel(775.0) == pytest.approx(205.125)
    assert geo.y_rel(1000.0) == pytest.approx(205.125)             # held, not falling to 195
    assert geo.y_rel(100.0) == pytest.approx(85 + 31 - 2.0)
    assert geo.y_rel_one(1000.0) == pytest.approx(205.125) and geo.y_rel_one(100.0) == pytest.approx(114.0)
    # a rising parabola (c2 > 0) has its vertex at negative w: nothing is held for w >= 0
    up = GeometricFM(y_of_w=(85.0, 0.2, 0.001))
    assert up.y_rel(100.0) == pytest.approx(85 + 20 + 10) and up.y_rel_one(0.0) == pytest.approx(85.0)
