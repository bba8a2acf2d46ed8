"""The passability referee on hand-made arrangements.

Every expected label below is reasoned from gap widths, not taken from the code: the
disc of 0.70 m passes a gap (free space between obstacle surfaces = centre distance - 0.40)
only if the gap is at least 0.70 m; the U below has walls at x = +-1.1 m, a back row at
y = 2.4 m, and closed wall spacings of 0.6 m (gaps 0.2 m) unless a case opens one.
"""
import numpy as np
import pytest

from robot.sim.groundtruth import convex_hull, gap_widths, hull_and_entrance, passable, reachable_exit
from robot.sim.arrangement import Arrangement, Obstacle, Pose

W, H = 1.1, 2.4
WALL = (0.0, 0.6, 1.2, 1.8, 2.4)          # gaps 0.2
BACK = (-0.55, 0.0, 0.55)                  # with the corners at +-1.1: spacing 0.55, gaps 0.15


def u_shape(left=WALL, right=WALL, back=BACK, robot=(0.0, 0.0, 90.0), extra=()):
    obs = [(-W, y) for y in left] + [(x, H) for x in back] + [(W, y) for y in right] + list(extra)
    return Arrangement("hand", None, Pose(*robot), tuple(Obstacle(x, y, "red") for x, y in obs))


IN_MOUTH = (0.0, 0.0, 90.0)     # level with the first obstacle of each side (on the hull edge)
INSIDE = (0.0, 0.5, 90.0)       # 0.5 m inside the mouth
BEFORE = (0.0, -0.6, 90.0)      # before the mouth: the start is a corner of the hull

CASES = [
    # (name, arrangement, expected passable)
    ("closed U, in the mouth", u_shape(), False),
    ("closed U, inside", u_shape(robot=INSIDE), False),
    ("closed U, before the mouth", u_shape(robot=BEFORE), False),
    # left wall 0, 0.6, 1.9, 2.4: centre distance 1.3 -> a 0.90 m gap in the side wall
    ("side gap 0.90", u_shape(left=(0.0, 0.6, 1.9, 2.4)), True),
    ("side gap 0.90, before the mouth", u_shape(left=(0.0, 0.6, 1.9, 2.4), robot=BEFORE), True),
    # left wall 0, 0.5, 1.5, 1.95, 2.4: 1.0 apart -> 0.60 m gap < 0.70 m disc (others 0.1, 0.05, 0.05)
    ("side gap 0.60", u_shape(left=(0.0, 0.5, 1.5, 1.95, 2.4)), False),
    ("side gap 0.60, inside", u_shape(left=(0.0, 0.5, 1.5, 1.95, 2.4), robot=INSIDE), False),
    # back row -0.65, 0.65: 1.3 apart -> 0.90 m gap at the far end (corner gaps 0.05)
    ("far gap 0.90", u_shape(back=(-0.65, 0.65)), True),
    ("far gap 0.90, inside", u_shape(back=(-0.65, 0.65), robot=INSIDE), True),
    ("far gap 0.90, before the mouth", u_shape(back=(-0.65, 0.65), robot=BEFORE), True),
    # back row -0.5, 0.5: 1.0 apart -> 0.60 m gap at the far end (corner gaps 0.2)
    ("far gap 0.60", u_shape(back=(-0.5, 0.5)), False),
    # thresholds: 0.75 m (1.15 apart) passes the 0.70 m disc, 0.65 m (1.05 apart) does not
    ("far gap 0.75", u_shape(back=(-0.575, 0.575)), True),
    ("far gap 0.65", u_shape(back=(-0.525, 0.525)), False),
    # left wall 0, 1.3, 1.85, 2.4: the first gap, right beside the robot, is 0.90 m
    ("side gap 0.90 near the entrance", u_shape(left=(0.0, 1.3, 1.85, 2.4)), True),
    ("side gap 0.90 near the entrance, inside", u_shape(left=(0.0, 1.3, 1.85, 2.4), robot=INSIDE), True),
    # a 0.90 m far gap that only leads into a pocket: a second closed row at y = 3.0 (0.6 behind
    # the back row, so the disc needing 0.55 m from both rows cannot even sit between them)
    ("far gap into a closed pocket",
     u_shape(back=(-0.65, 0.65), extra=[(x, 3.0) for x in (-1.1, -0.55, 0.0, 0.55, 1.1)]), False),
]


@pytest.mark.parametrize("name,arr,expected", CASES, ids=[c[0] for c in CASES])
def test_hand_made_cases(name, arr, expected):
    assert passable(arr) is expected


def test_exit_point_lies_in_the_gap():
    # far gap between (-0.65, 2.4) and (0.65, 2.4): the exit must be at the top edge, |x| <= 0.65 - 0.55
    ok, exit_pt = reachable_exit(u_shape(back=(-0.65, 0.65)))
    assert ok
    assert abs(exit_pt[1] - H) <= 0.02 and abs(exit_pt[0]) <= 0.10 + 0.01


def test_disc_size_decides():
    # the 0.60 m far gap passes a 0.50 m disc but not the 0.70 m one
    arr = u_shape(back=(-0.5, 0.5))
    assert passable(arr, disc_d=0.50) and not passable(arr, disc_d=0.70)


def test_entrance_in_the_mouth_is_the_mouth_line():
    hull, entrance = hull_and_entrance(u_shape(robot=INSIDE))
    assert len(entrance) == 1
    a, b = hull[entrance[0]], hull[(entrance[0] + 1) % len(hull)]
    assert a[1] == pytest.approx(0.0) and b[1] == pytest.approx(0.0)      # the mouth line y = 0


def test_entrance_before_the_mouth_is_the_two_edges_at_the_start():
    hull, entrance = hull_and_entrance(u_shape(robot=BEFORE))
    k = len(hull)
    ends = {tuple(hull[e]) for e in entrance} | {tuple(hull[(e + 1) % k]) for e in entrance}
    assert (0.0, -0.6) in ends and (-W, 0.0) in ends and (W, 0.0) in ends


def test_start_where_the_disc_does_not_fit_is_not_passable():
    # two obstacles 0.50 m from the start: the disc needs 0.55 m clearance there
    arr = Arrangement("tight", None, Pose(0, 0, 90), (Obstacle(-0.5, 0, "red"), Obstacle(0.5, 0, "red"),
                                                       Obstacle(0, 2.0, "red")))
    assert not passable(arr)


def test_degenerate_hull_is_refused():
    arr = Arrangement("one", None, Pose(0, 0, 90), (Obstacle(0, 1.0, "red"),))
    with pytest.raises(ValueError):
        passable(arr)


def test_convex_hull_drops_interior_and_collinear_points():
    pts = np.array([[0, 0], [1, 0], [2, 0], [2, 2], [0, 2], [1, 1]], dtype=float)
    hull = convex_hull(pts)
    assert {tuple(p) for p in hull} == {(0, 0), (2, 0), (2, 2), (0, 2)}


def test_gap_widths():
    arr = u_shape(back=(-0.65, 0.65))
    g = gap_widths(arr)
    i, j = 5, 6   # the two back-row obstacles come after the five left-wall ones
    assert g[i, j] == pytest.approx(0.90)
    assert np.isinf(g[0, 0])


@pytest.mark.parametrize("gap", [0.62, 0.66, 0.68, 0.72, 0.74, 0.78])
def test_far_gap_threshold_is_the_disc_diameter(gap):
    # back row at +-(gap + 0.40)/2: the far gap is `gap` wide; corner gaps stay 0.11-0.19 m
    half = (gap + 0.40) / 2
    assert passable(u_shape(back=(-half, half))) is (gap > 0.70)
    assert passable(u_shape(back=(-half, half), robot=BEFORE)) is (gap > 0.70)


# --------------------------------------------------------------------------- hand-placed starts (issue 22)
# A robot placed by hand stands from well before the mouth to inside it, its heading some degrees
# off the axis.  The entrance of a start inside the hull is the edge behind the robot.
FAR_GAP = dict(back=(-0.65, 0.65))               # a 0.90 m gap at the far end (see above)
SIDE_GAP = dict(left=(0.0, 0.6, 1.9, 2.4))       # a 0.90 m gap in the left wall
FAR_BEFORE = (0.0, -1.0, 90.0)                   # 1 m before the mouth

HAND_CASES = [
    # the mouth (y = 0, 1.8 m wide) is behind the robot whatever its heading within +-15 deg
    ("closed U, 0.5 m inside, heading 75", u_shape(robot=(0.0, 0.5, 75.0)), False),
    ("closed U, 0.5 m inside, heading 105", u_shape(robot=(0.0, 0.5, 105.0)), False),
    ("far gap, 0.5 m inside, heading 75", u_shape(robot=(0.0, 0.5, 75.0), **FAR_GAP), True),
    ("side gap, 0.5 m inside, heading 105", u_shape(robot=(0.0, 0.5, 105.0), **SIDE_GAP), True),
    ("closed U, 1 m before the mouth", u_shape(robot=FAR_BEFORE), False),
    ("closed U, 1 m before the mouth, heading 75", u_shape(robot=(0.1, -1.0, 75.0)), False),
    ("far gap, 1 m before the mouth, heading 105", u_shape(robot=(-0.1, -1.0, 105.0), **FAR_GAP), True),
    ("side gap, 1 m before the mouth", u_shape(robot=FAR_BEFORE, **SIDE_GAP), True),
    # inside, nearer the left wall (0.65 m) than the mouth (1.2 m): the mouth behind it is still the
    # entrance, so the open mouth is no way out of the closed U
    ("closed U, inside near the left wall", u_shape(robot=(-0.45, 1.2, 90.0)), False),
    ("far gap, inside near the left wall", u_shape(robot=(-0.45, 1.2, 90.0), **FAR_GAP), True),
    # facing the mouth from 0.9 m inside (the mouth line is its nearest edge): the closed back row is
    # behind it, the 1.8 m mouth ahead is a way out
    ("closed U, inside, facing the mouth", u_shape(robot=(0.0, 0.9, -90.0)), True),
]


@pytest.mark.parametrize("name,arr,expected", HAND_CASES, ids=[c[0] for c in HAND_CASES])
def test_hand_placed_starts(name, arr, expected):
    assert passable(arr) is expected


@pytest.mark.parametrize("theta", [75.0, 82.0, 90.0, 98.0, 105.0])
def test_entrance_inside_the_mouth_is_the_mouth_for_headings_off_the_axis(theta):
    hull, entrance = hull_and_entrance(u_shape(robot=(0.0, 0.5, theta)))
    assert len(entrance) == 1
    a, b = hull[entrance[0]], hull[(entrance[0] + 1) % len(hull)]
    assert a[1] == pytest.approx(0.0) and b[1] == pytest.approx(0.0)      # the mouth line y = 0


def test_entrance_inside_is_behind_the_robot_not_the_nearest_edge():
    # 0.65 m from the left wall's line x = -1.1, 1.2 m from the mouth line: the edge behind is the mouth
    hull, entrance = hull_and_entrance(u_shape(robot=(-0.45, 1.2, 90.0)))
    a, b = hull[entrance[0]], hull[(entrance[0] + 1) % len(hull)]
    assert a[1] == pytest.approx(0.0) and b[1] == pytest.approx(0.0)
    # heading +x (0 deg): the left wall is behind it, so that is the entrance
    hull, entrance = hull_and_entrance(u_shape(robot=(-0.45, 1.2, 0.0)))
    a, b = hull[entrance[0]], hull[(entrance[0] + 1) % len(hull)]
    assert a[0] == pytest.approx(-W) and b[0] == pytest.approx(-W)


def test_entrance_before_the_mouth_does_not_depend_on_the_heading():
    edges = [hull_and_entrance(u_shape(robot=(0.0, -1.0, th)))[1] for th in (75.0, 90.0, 105.0, -90.0)]
    assert edges[0] == edges[1] == edges[2] == edges[3] and len(edges[0]) == 2
