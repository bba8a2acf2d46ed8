"""tools/drive_share.py: how a run is judged, and the arrangement selection (no drive here)."""
from tools.drive_share import judge, main


def summ(**kw):
    base = {"collided": False, "through": False, "turn_away_cycles": []}
    return {**base, **kw}


def test_a_corridor_counts_only_when_driven_through_without_touching():
    assert judge("corridor", summ(through=True)) == (True, "through")
    assert judge("corridor", summ(through=True, collided=True)) == (False, "collided")
    assert judge("corridor", summ(through=False, turn_away_cycles=[4])) == (False, "not through")


def test_a_dead_end_counts_when_turned_away_from_at_the_entrance_or_inside_never_through_never_touching():
    assert judge("dead_end", summ(turn_away_cycles=[1])) == (True, "entrance")
    assert judge("dead_end", summ(turn_away_cycles=[5, 9])) == (True, "inside")
    assert judge("dead_end", summ()) == (False, "never turned away")
    assert judge("dead_end", summ(turn_away_cycles=[1], collided=True)) == (False, "collided")
    assert judge("dead_end", summ(turn_away_cycles=[3], through=True)) == (False, "through a dead end")


def test_only_names_arrangements_of_the_folder_and_a_missing_one_is_exit_2(tmp_path, capsys):
    (tmp_path / "corridor-01.yaml").write_text("name: corridor-01\n")
    assert main(["--folder", str(tmp_path), "--only", "corridor-01,corridor-99"]) == 2
    assert "--only: no corridor-99 in" in capsys.readouterr().err
    assert main(["--folder", str(tmp_path), "--limit", "0"]) == 0
    assert "0 arrangement(s) in" in capsys.readouterr().out


def test_merged_pair_in_view_is_two_of_one_colour_overlapping_the_far_one_showing_beyond():
    from types import SimpleNamespace

    from robot.sim.arrangement import Obstacle
    from tools.drive_share import merged_pair_in_view

    def world(*obs):
        return SimpleNamespace(arrangement=SimpleNamespace(obstacles=tuple(Obstacle(*o) for o in obs)))

    pose = (0.0, 0.0, 90.0)
    # near at 1 m straight ahead, far 2 m ahead and 0.3 m aside: it shows asin(.2/2) + atan(.3/2) -
    # asin(.2/1) = 5.7 + 8.5 - 11.5 = 2.7 deg = 11.8 columns beyond the near one
    assert merged_pair_in_view(world((0.0, 1.0, "red"), (0.3, 2.0, "red")), pose, 0.2, 1571)
    assert not merged_pair_in_view(world((0.0, 1.0, "red"), (0.3, 2.0, "green")), pose, 0.2, 1571)   # two colours
    assert not merged_pair_in_view(world((0.0, 1.0, "red"), (0.0, 2.0, "red")), pose, 0.2, 1571)     # hidden behind
    assert not merged_pair_in_view(world((0.0, 1.0, "red"), (1.5, 2.0, "red")), pose, 0.2, 1571)     # apart in view
    # seen from a robot facing the other way the same pair is as merged (bearings are relative)
    assert merged_pair_in_view(world((0.0, 1.0, "red"), (0.3, 2.0, "red")), (0.0, 0.0, -90.0), 0.2, 1571)


def test_a_bad_set_is_one_line_and_exit_2(capsys):
    assert main(["--set", "perception.no_such_key=1", "--limit", "0"]) == 2
    assert main(["--set", "nodot=1", "--limit", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "no_such_key" in err[0] and "expected SECTION.KEY=VALUE" in err[1]
