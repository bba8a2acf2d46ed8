"""The default world is the lab camera and robot with the models fitted on them (models/); the clean
camera and robot with theirs (models/clean/) is data/config-clean.yaml."""
from pathlib import Path

import pytest

from robot.config import load_config, project_path
from robot.modelfiles.correction import load_correction
from robot.modelfiles.fm import load_model, tactile_w_from_config
from robot.modelfiles.im import inverse_model_from_config

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def clean():
    return load_config(ROOT / "data" / "config-clean.yaml")


def test_the_default_is_the_lab_and_the_clean_profile_names_its_own_models(clean):
    lab = load_config()
    assert (lab.sim.profile, lab.camera.sim.profile) == ("lab", "lab")
    assert (clean.sim.profile, clean.camera.sim.profile) == ("clean", "clean")
    for key in ("forward", "correction", "im"):
        path = getattr(clean, key).model
        assert Path(path).parent == Path("models/clean") and project_path(path).is_file(), path
        assert Path(getattr(lab, key).model).parent == Path("models")
    # nothing else differs from config.yaml: the method's settings are the defaults'
    assert lab.simulate == clean.simulate and lab.supervisor == clean.supervisor


def test_each_profile_s_models_belong_together_and_to_its_robot_and_camera(clean):
    lab = load_config()
    params, _ = load_model(project_path(lab.forward.model))
    clean_params, _ = load_model(project_path(clean.forward.model))
    # the lab's wheels slip: its fitted step is shorter than the clean robot's (commanded 0.10 m both)
    assert params.step_m < clean_params.step_m
    # each IM was labelled by the search with its own FM's tactile threshold
    for cfg, other in ((lab, clean), (clean, lab)):
        im, _ = inverse_model_from_config(cfg)
        assert im.tactile_w == pytest.approx(tactile_w_from_config(cfg))
        assert im.tactile_w != pytest.approx(tactile_w_from_config(other))
    # the correction fitted on the lab camera's near obstacles (partly under the chassis, interlaced,
    # shaded) explains less than the clean camera's, as the paper's (R^2 0.80) does
    (_, fit_lab), (_, fit_clean) = (load_correction(project_path(c.correction.model)) for c in (lab, clean))
    assert fit_lab["fit"]["near"]["r2"] < 0.95 < 0.99 < fit_clean["fit"]["near"]["r2"]


def test_each_profile_s_calibration_is_where_its_camera_s_mirror_is(clean):
    """camera.calibration belongs to the camera: the default's is where the lab camera's mirror really is (3 px
    off its nominal centre), the clean profile's the nominal centre; found in a rendered frame of each."""
    import numpy as np

    from pta.mirror import find_mirror
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera

    for cfg in (load_config(), clean):
        arr = load_arrangement(ROOT / "data/arrangements/experiment/corridor-01.yaml", cfg.world)
        m = find_mirror(OmniCamera.from_config(cfg).render(arr.obstacles, arr.robot, np.random.default_rng(0)))
        cal = cfg.camera.calibration
        assert np.hypot(m.cx - cal.cx, m.cy - cal.cy) < 0.25, (cfg.camera.sim.profile, m, cal)
        assert abs(m.r_out - cal.r_out) < 0.5 and abs(m.r_in - cal.r_in) < 0.5
    assert (clean.camera.calibration.cx, clean.camera.calibration.cy) == (360.0, 288.0)
