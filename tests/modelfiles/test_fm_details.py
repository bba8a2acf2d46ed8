"""Model-file defaults (robot/modelfiles/fm.py), by hand: the correction step built from the config's
constants, a model file without pan_w is the paper's panorama."""
import yaml

from robot.config import Config, ForwardConfig
from robot.modelfiles.fm import forward_model_from_config, load_model, save_model
from pta.forward import PaperFM


def test_correction_step_takes_the_configs_constants(tmp_path):
    save_model(tmp_path / "m.yaml", PaperFM())
    cfg = Config(forward=ForwardConfig(correction_step=True, w_from_y=(3.5, -300.0), y_from_w=(0.25, 90.0)))
    fm = forward_model_from_config(cfg, path=tmp_path / "m.yaml")
    assert fm.correction.w_from_y == (3.5, -300.0) and fm.correction.y_from_w == (0.25, 90.0)


def test_model_file_without_pan_w_is_the_papers_panorama(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump({"kind": "paper",
                                    "forward": {"dw": [0.005, -0.48], "dx": [0.0055, -0.47], "dy": [0.0012, -0.12]},
                                    "rotation": {"left": [0, 60, 0], "right": [0, -60, 0]}}))
    params, _ = load_model(path)
    assert params.pan_w == 1571                                   # paper Sect. 2.2.1: iw = 1571
