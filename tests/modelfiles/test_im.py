"""IM files (robot/modelfiles/im.py): round trip, and one clear line for every kind of bad file."""
import logging
import pickle

import numpy as np
import pytest
import yaml

from pta.blob import BlobMapping
from pta.inverse import InverseModel
from robot.errors import BadInputError
from robot.modelfiles.im import IMFileError, load_im, save_im, sidecar

MAP = BlobMapping((-2.239, 0.6501, -0.001803), radius_scale=1.1)


def make_model(tactile_w=215.0):
    rng = np.random.default_rng(0)
    return InverseModel(means=rng.uniform(0, 1, (3, 8274)), betas=rng.normal(0, 0.01, (3, 8274)), blob=MAP,
                        tactile_w=tactile_w, n_components=(4, 6, 3))


META = {"fm_model": "models/fm.yaml", "scores": {"heldout_accuracy": 0.93, "cv_mse": [0.1, 0.09]},
        "provenance": {"dataset": "runs/im", "seed": np.int64(3)}}


def saved(tmp_path, model=None):
    p = tmp_path / "im.npz"
    save_im(p, model or make_model(), META)
    return p


def arrays_of(p):
    with np.load(p, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def rewrite(p, **changes):
    a = arrays_of(p)
    a.update(changes)
    for k, v in changes.items():
        if v is None:
            del a[k]
    np.savez(p, **a)


def test_round_trip_keeps_every_number(tmp_path):
    m = make_model()
    p = saved(tmp_path, m)
    got, meta = load_im(p, expect_tactile_w=215.0)
    np.testing.assert_array_equal(got.means, m.means)
    np.testing.assert_array_equal(got.betas, m.betas)
    assert got.blob == MAP and got.tactile_w == 215.0 and got.n_components == (4, 6, 3)
    s = np.array([[120.0, -30.0, 125.0], [60.0, 700.0, 105.0]])
    np.testing.assert_array_equal(got.qhat(s), m.qhat(s))
    assert meta["fm_model"] == "models/fm.yaml" and meta["provenance"]["seed"] == 3
    assert meta["n_components"] == {"forward-left": 4, "forward-right": 6, "left-right": 3}
    assert meta["scores"]["heldout_accuracy"] == 0.93
    # plain arrays only: loadable without pickle, the sidecar plain YAML
    assert all(v.dtype.kind in "fi" for v in arrays_of(p).values())
    assert yaml.safe_load(sidecar(p).read_text())["tactile_w"] == 215.0


def one_line_error(p, match, **kw):
    with pytest.raises(IMFileError) as err:
        load_im(p, **kw)
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith(str(p)), msg
    assert match in msg[len(str(p)):], msg
    assert isinstance(err.value, BadInputError)
    return msg


def test_truncated_and_corrupt_files(tmp_path):
    p = saved(tmp_path)
    data = p.read_bytes()
    p.write_bytes(data[: len(data) // 2])
    one_line_error(p, "truncated")
    p.write_bytes(b"PK\x03\x04" + b"\x00" * 100)
    one_line_error(p, "corrupt")
    p.write_bytes(b"this is not an npz file at all")
    one_line_error(p, "not an .npz archive")
    one_line_error(tmp_path / "absent.npz", "not found")


def test_flipped_bytes_inside_a_compressed_array(tmp_path):
    p = saved(tmp_path)
    data = bytearray(p.read_bytes())
    mid = len(data) // 3
    data[mid:mid + 64] = bytes(64)
    p.write_bytes(bytes(data))
    one_line_error(p, "corrupt")


UNPICKLED = []


def _mark():
    UNPICKLED.append(1)
    return 0.0


class Trap:
    """Unpickling a Trap calls _mark: proof that a loader unpickled."""

    def __reduce__(self):
        return (_mark, ())


def test_pickled_object_arrays_are_refused(tmp_path):
    p = saved(tmp_path)
    a = arrays_of(p)
    a["betas"] = np.array([Trap()] * 3, dtype=object)
    np.savez(p, **a)
    one_line_error(p, "pickled (object) array")
    assert UNPICKLED == []
    p.write_bytes(pickle.dumps({"means": 1}))
    one_line_error(p, "pickle")


@pytest.mark.parametrize("key,value,match", [
    ("betas", np.zeros((3, 8000)), "betas: expected shape (3, 8274)"),
    ("means", np.zeros((2, 8274)), "means: expected shape"),
    ("blob", np.zeros(5), "blob: expected shape (8,)"),
    ("tactile_w", np.array([215.0, 1.0]), "tactile_w: expected a single number"),
    ("version", np.array(7, np.int32), "version: 7"),
    ("n_components", np.array([1, 2]), "n_components"),
    ("betas", None, "betas: missing"),
    ("means", np.array(["a"] * 3), "means: dtype"),
])
def test_wrong_shapes_and_keys(tmp_path, key, value, match):
    p = saved(tmp_path)
    rewrite(p, **{key: value})
    one_line_error(p, match)


def test_nan_values_are_refused(tmp_path):
    p = saved(tmp_path)
    a = arrays_of(p)
    a["betas"][2, 100] = np.nan
    rewrite(p, betas=a["betas"])
    msg = one_line_error(p, "betas: 1 non-finite")
    assert "left-right" in msg and "pixel 100" in msg


def test_sidecar_missing_or_disagreeing(tmp_path):
    p = saved(tmp_path)
    side = sidecar(p)
    text = side.read_text()
    side.write_text(text.replace("tactile_w: 215.0", "tactile_w: 200.0"))
    with pytest.raises(IMFileError, match=r"im\.yaml: tactile_w: 200.0 differs from im\.npz's 215.0$"):
        load_im(p)
    side.write_text("format: [unclosed")
    with pytest.raises(IMFileError, match="not valid YAML"):
        load_im(p)
    side.unlink()
    with pytest.raises(IMFileError, match="not found"):
        load_im(p)


def test_other_tactile_threshold_warns_or_refuses(tmp_path, caplog):
    p = saved(tmp_path, make_model(tactile_w=200.0))
    with caplog.at_level(logging.WARNING, logger="robot.modelfiles.im"):
        model, _ = load_im(p, expect_tactile_w=215.0)
    assert model.tactile_w == 200.0
    lines = [r.getMessage() for r in caplog.records]
    assert len(lines) == 1 and "200" in lines[0] and "215" in lines[0] and str(p) in lines[0]
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="robot.modelfiles.im"):
        load_im(p, expect_tactile_w=200.0)
        load_im(p)
    assert not caplog.records
    msg = one_line_error(p, "215", expect_tactile_w=215.0, strict=True)
    assert "200" in msg


def test_save_replaces_atomically_and_leaves_no_temporary(tmp_path):
    p = saved(tmp_path)
    save_im(p, make_model(tactile_w=190.0), META)
    assert load_im(p)[0].tactile_w == 190.0
    assert sorted(f.name for f in tmp_path.iterdir()) == ["im.npz", "im.yaml"]


def test_blob_mapping_from_config_takes_the_im_and_panorama_sections():
    import dataclasses

    from robot.config import Config
    from robot.modelfiles.im import blob_mapping_from_config

    cfg = Config()
    cfg = dataclasses.replace(cfg, im=dataclasses.replace(cfg.im, blob_h_of_w=(1.0, 0.5, 0.0), blob_radius_scale=0.9),
                              perception=dataclasses.replace(cfg.perception, pan_w=1200, pan_h=160))
    m = blob_mapping_from_config(cfg)
    assert (tuple(m.h_of_w), m.radius_scale, m.pan_w, m.pan_h) == ((1.0, 0.5, 0.0), 0.9, 1200, 160)
