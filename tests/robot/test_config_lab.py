"""data/config-lab.yaml: the lab camera and robot with the models fitted on them (models/lab/)."""
from pathlib import Path

import pytest

from robot.config import load_config, project_path
from robot.modelfiles.correction import load_correction
from robot.modelfiles.fm import load_model, tactile_w_from_config
from robot.modelfiles.im import inverse_model_from_config

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def lab():
    return load_config(ROOT / "data" / "config-lab.yaml")


def test_the_lab_profile_names_the_lab_camera_and_robot_and_its_own_models(lab):
    clean = load_config()
    assert (lab.sim.profile, lab.camera.sim.profile) == ("lab", "lab")
    assert (clean.sim.profile, clean.camera.sim.profile) == ("clean", "clean")
    for key in ("forward", "correction", "im"):
        path = getattr(lab, key).model
        assert Path(path).parent == Path("models/lab") and project_path(path).is_file(), path
        assert path != getattr(clean, key).model
    # nothing else differs from config.yaml: the method's settings are the defaults'
    assert lab.simulate == clean.simulate and lab.supervisor == clean.supervisor


def test_the_lab_models_belong_together_and_to_the_lab_robot(lab):
    params, _ = load_model(project_path(lab.forward.model))
    clean, _ = load_model(project_path(load_config().forward.model))
    # the lab's wheels slip: its fitted step is shorter than the clean robot's (commanded 0.10 m both)
    assert params.step_m < clean.step_m
    # the IM was labelled by the search with the lab FM's tactile threshold
    im, meta = inverse_model_from_config(lab)
    assert im.tactile_w == pytest.approx(tactile_w_from_config(lab))
    assert im.tactile_w != pytest.approx(tactile_w_from_config(load_config()))
    _, prov = load_correction(project_path(lab.correction.model))
    assert "config-lab.yaml" in str(prov)          # fitted on frames of the lab camera
