"""The arrangement file format (robot/sim/arrangement.py): load, save, validate against the config's sizes."""
from dataclasses import replace

import pytest

from robot.config import Config
from robot.errors import BadInputError
from robot.sim.arrangement import Arrangement, Obstacle, Pose, dump_arrangement, load_arrangement, save_arrangement

CFG = Config()


# --------------------------------------------------------------------------- files
ARR = Arrangement("corridor-07", "corridor", Pose(0.0, 0.0, 90.0),
                  (Obstacle(-0.62, 1.2, "red"), Obstacle(0.85, 1.3125, "green"), Obstacle(0.0, 2.5, "yellow")))


def test_load_save_round_trip(tmp_path):
    p = tmp_path / "a.yaml"
    save_arrangement(ARR, p)
    back = load_arrangement(p, CFG.world)
    assert back.name == ARR.name and back.label == "corridor" and back.robot == ARR.robot
    assert [o.color for o in back.obstacles] == ["red", "green", "yellow"]
    # saved to the millimetre: 1.3125 -> 1.312 or 1.313
    assert back.obstacles[1].y == pytest.approx(1.3125, abs=0.0005)
    save_arrangement(back, tmp_path / "b.yaml")
    assert (tmp_path / "b.yaml").read_bytes() == p.read_bytes()


def test_saved_text_is_fixed():
    text = dump_arrangement(Arrangement("x", None, Pose(0.0, -0.0001, 90.0), (Obstacle(-0.0002, 1.0, "red"),)))
    assert text == ("name: x\n"
                    "robot: {x: 0.000, y: 0.000, theta_deg: 90.000}\n"
                    "obstacles:\n"
                    "  - {x: 0.000, y: 1.000, color: red}\n")


def test_design_md_example_loads(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("name: corridor-07\nlabel: corridor            # optional\n"
                 "robot: {x: 0.0, y: 0.0, theta_deg: 90.0}\nobstacles:\n"
                 "  - {x: -0.62, y: 1.20, color: red}\n  - {x: 0.85, y: 1.31, color: green}\n")
    arr = load_arrangement(p, CFG.world)
    assert arr.obstacles[1] == Obstacle(0.85, 1.31, "green")


BAD = [
    ("obstacles:\n  - {x: 0.5, y: 1.0, color: blue}\n", "color", "blue"),
    ("obstacles:\n  - {x: abc, y: 1.0, color: red}\n", "obstacles[0].x", "abc"),
    ("obstacles:\n  - {x: 0.5, y: 1.0}\n", "obstacles[0].color", "missing"),
    ("label: maybe\nobstacles: []\n", "label", "maybe"),
    ("robot: {x: 0, y: 0}\nobstacles: []\n", "robot.theta_deg", "missing"),
    ("obstacle: []\n", "obstacle", "unknown"),
    ("obstacles: [\n", "not valid YAML", "line"),
    ("obstacles:\n  - {x: 0.0, y: 1.0, color: red}\n  - {x: 0.3, y: 1.0, color: green}\n", "overlap", "0.300"),
    ("obstacles:\n  - {x: 0.0, y: 0.4, color: red}\n", "inside", "0.400"),
]


@pytest.mark.parametrize("text,key,value", BAD)
def test_bad_arrangement_names_file_key_and_value(tmp_path, text, key, value):
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(BadInputError) as err:
        load_arrangement(p, CFG.world)
    msg = str(err.value)
    assert str(p) in msg and key in msg and value in msg
    assert "\n" not in msg


def test_missing_file(tmp_path):
    with pytest.raises(BadInputError, match="not found"):
        load_arrangement(tmp_path / "nope.yaml", CFG.world)


def test_checks_use_the_config_world_sizes_not_built_in_ones(tmp_path):
    """0.45 m between centres is fine for 0.40 m obstacles, an overlap for 0.50 m ones; a start
    0.50 m from a centre is free for a 0.25 m robot (needs 0.45), not for a 0.35 m one (needs 0.55)."""
    gap = tmp_path / "gap.yaml"
    gap.write_text("obstacles:\n  - {x: 0.0, y: 1.0, color: red}\n  - {x: 0.45, y: 1.0, color: green}\n")
    assert len(load_arrangement(gap, CFG.world).obstacles) == 2
    with pytest.raises(BadInputError, match="overlap"):
        load_arrangement(gap, replace(CFG.world, obstacle_diameter_m=0.50))
    near = tmp_path / "near.yaml"
    near.write_text("obstacles:\n  - {x: 0.0, y: 0.5, color: red}\n")
    assert len(load_arrangement(near, CFG.world).obstacles) == 1
    with pytest.raises(BadInputError, match="needs at least 0.55 m"):
        load_arrangement(near, replace(CFG.world, robot_radius_m=0.35))


def test_the_world_section_is_required(tmp_path):
    p = tmp_path / "a.yaml"
    save_arrangement(ARR, p)
    with pytest.raises(TypeError):
        load_arrangement(p)            # no silent fall-back to built-in sizes
