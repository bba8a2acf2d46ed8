"""Forward-model files (robot/modelfiles/fm.py): the shipped model's coefficients, the config's choice,
round trips, errors that name the file and key."""
import pytest
import yaml

from pta.forward import GeometricFM, PaperFM
from robot.config import DEFAULT_CONFIG, Config, ForwardConfig
from robot.errors import BadInputError
from robot.modelfiles.fm import forward_model_from_config, load_model, save_model


MODELS = DEFAULT_CONFIG.parent / "models"


# --------------------------------------------------------------------------- model files
def test_shipped_paper_model_has_the_papers_coefficients():
    params, meta = load_model(MODELS / "fm-paper.yaml")
    assert isinstance(params, PaperFM)
    # paper Sect. 3.2.1, typed from the paper
    assert params.dw == (0.00501, -0.482) and params.dx == (0.00555, -0.473) and params.dy == (0.00123, -0.118)
    assert params.left == (0.0, 60.0, 0.0) and params.right == (0.0, -60.0, 0.0)
    assert params.pan_w == 1571


def test_config_default_is_the_chosen_model_and_the_correction_step_follows_the_model_file(tmp_path):
    # models/fm.yaml is what make models chose (the geometric model, its file says correction off)
    fm = forward_model_from_config(Config())
    assert fm.kind == "geometric" and fm.correction is None
    assert load_model(MODELS / "fm.yaml")[1]["correction_step"] is False
    # the paper's file asks for the correction step, with the paper's constants from the config
    paper = forward_model_from_config(Config(), path=MODELS / "fm-paper.yaml")
    assert paper.kind == "paper" and paper.correction is not None
    assert paper.correction.w_from_y == (3.68, -318.2) and paper.correction.y_from_w == (0.265, 87.0)
    # forward.correction_step true/false overrides the file; the argument overrides both
    on = Config(forward=ForwardConfig(correction_step=True))
    off = Config(forward=ForwardConfig(correction_step=False))
    assert forward_model_from_config(on).correction is not None
    assert forward_model_from_config(off, path=MODELS / "fm-paper.yaml").correction is None
    assert forward_model_from_config(on, correction=False).correction is None
    # a file that does not say: on, as the paper
    save_model(tmp_path / "m.yaml", PaperFM())
    assert load_model(tmp_path / "m.yaml")[1]["correction_step"] is None
    assert forward_model_from_config(Config(), path=tmp_path / "m.yaml").correction is not None


@pytest.mark.parametrize("params", [
    PaperFM(dw=(0.0041, -0.39), left=(0.01, 59.8, -0.02)),
    GeometricFM(step_m=0.0773, w_offset=0.11, y_of_w=(85.2, 0.3085, -0.000197)),
])
def test_model_yaml_round_trip(tmp_path, params):
    fit = {"n_forward": 4536, "r2_dx": 0.98, "left_sd": [2.0, 2.0, 1.5]}
    prov = {"dataset": "/data/fm-01", "date": "2024-05-01T10:00:00+00:00", "n_examples": 9923}
    tactile = {"w": 186.25, "clearance_m": 0.35}
    path = save_model(tmp_path / "m.yaml", params, fit, prov, header="a test model", correction_step=False,
                      tactile=tactile)
    back, meta = load_model(path)
    assert back == params
    assert meta == {"correction_step": False, "tactile": tactile, "fit": fit, "provenance": prov}
    assert load_model(save_model(tmp_path / "n.yaml", params))[1]["tactile"] is None
    assert not (tmp_path / "m.yaml.tmp").exists()


def _paper_dict():
    return {"kind": "paper", "pan_w": 1571,
            "forward": {"dw": [0.00501, -0.482], "dx": [0.00555, -0.473], "dy": [0.00123, -0.118]},
            "rotation": {"left": [0, 60, 0], "right": [0, -60, 0]}}


def _edit(path, fn):
    d = _paper_dict()
    fn(d)
    path.write_text(yaml.safe_dump(d))


@pytest.mark.parametrize("edit, needle", [
    (lambda d: d.update(kind="mlp"), "kind: 'mlp' is not one of paper, geometric"),
    (lambda d: d["forward"].pop("dx"), "forward.dx: missing"),
    (lambda d: d["forward"].update(dx=[0.1]), "forward.dx: expected a list of 2 numbers, got [0.1]"),
    (lambda d: d["forward"].update(dy=[0.1, "a"]), "forward.dy[1]: expected a finite number, got 'a'"),
    (lambda d: d["forward"].update(dy=[0.1, float("nan")]), "forward.dy[1]: expected a finite number"),
    (lambda d: d["forward"].update(dw=[True, 1.0]), "forward.dw[0]: expected a finite number, got True"),
    (lambda d: d["forward"].update(step_m=0.1), "forward.step_m: unknown key for kind paper"),
    (lambda d: d.update(comment="x"), "comment: unknown key"),
    (lambda d: d["rotation"].pop("right"), "rotation.right: missing"),
    (lambda d: d["rotation"].update(forward=[0, 0, 0]), "rotation.forward: unknown key"),
    (lambda d: d.update(pan_w=0), "pan_w: expected an integer >= 2, got 0"),
    (lambda d: d.update(correction_step="yes"), "correction_step: expected true or false, got 'yes'"),
    (lambda d: d.update(kind="geometric", forward={"radius_m": -0.2, "step_m": 0.077, "w_offset": 0,
                                                   "y_of_w": [87, 0.265, 0]}), "radius_m: must be positive"),
])
def test_bad_model_files_are_named(tmp_path, edit, needle):
    path = tmp_path / "fm.yaml"
    _edit(path, edit)
    with pytest.raises(BadInputError) as e:
        load_model(path)
    msg = str(e.value)
    assert msg.startswith(str(path)) and needle in msg and "\n" not in msg


def test_unreadable_model_files(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("kind: [paper\n")
    with pytest.raises(BadInputError, match=r"bad.yaml: not valid YAML at line"):
        load_model(bad)
    bad.write_text("- 1\n- 2\n")
    with pytest.raises(BadInputError, match="top level must be a mapping"):
        load_model(bad)
    bad.write_text("!!python/object:os.system {}\n")         # safe_load refuses objects
    with pytest.raises(BadInputError, match="not valid YAML"):
        load_model(bad)
    with pytest.raises(BadInputError, match="model file not found"):
        load_model(tmp_path / "none.yaml")
