"""The IM training augmentation (tools/im/augment.py): mirror images and turned copies of the
perceived states, relabelled, kept with their originals' groups, never in the held-out part.

Expected values come from the geometry: a mirror image's blob image is the original's flipped
left to right (pta.blob.draw on both); a turn moves every obstacle by the same panorama angle.
The search labeller itself is checked against a real collection in tests/collect/test_im.py."""
import math

import numpy as np
import pytest

from pta.blob import BlobMapping, draw
from robot.datasets.im import NO_LABEL
from tests.helpers.im_synth import make_dataset
from tools.im import train_im
from tools.im.augment import Augmentation, augment, mirrored, turned, wrap_x
from tools.im.examples import Examples, load_examples

PAN_W = 1571
MAP = BlobMapping((-2.239, 0.6501, -0.001803))


def _states(rng, n, k=6):
    s = np.stack([rng.uniform(25, 220, (n, k)), rng.uniform(-785.5, 785.5, (n, k)), rng.uniform(85, 125, (n, k))], -1)
    s[rng.random((n, k)) < 0.2] = np.nan          # absent obstacles (NaN padding)
    return s


def test_a_mirror_image_is_the_blob_image_flipped_left_to_right():
    s = _states(np.random.default_rng(0), 400)
    s[0, 0, 1], s[1, 0, 1], s[2, 0, 1] = -785.5, 0.0, 785.0     # the border, straight ahead, just inside
    m = mirrored(s, PAN_W)
    assert np.all((m[..., 1] >= -785.5) & (m[..., 1] < 785.5) | np.isnan(m[..., 1]))
    assert m[0, 0, 1] == -785.5 and m[1, 0, 1] == 0.0 and m[2, 0, 1] == -785.0
    np.testing.assert_array_equal(np.isnan(m), np.isnan(s))
    np.testing.assert_array_equal(m[..., [0, 2]], s[..., [0, 2]])
    np.testing.assert_array_equal(draw(m, MAP), draw(s, MAP)[..., ::-1])
    np.testing.assert_array_equal(mirrored(m, PAN_W), s)                  # twice: the original


def test_a_turn_moves_every_obstacle_by_the_same_angle_around_the_panorama():
    s = _states(np.random.default_rng(1), 50)
    dx = np.random.default_rng(2).uniform(-300, 300, 50)
    t = turned(s, dx, PAN_W)
    moved = np.mod(t[..., 1] - s[..., 1] - dx[:, None] + PAN_W / 2, PAN_W) - PAN_W / 2
    ok = ~np.isnan(s[..., 1])
    assert np.abs(moved[ok]).max() < 1e-9
    assert np.all((t[ok][:, 1] >= -785.5) & (t[ok][:, 1] < 785.5))
    np.testing.assert_allclose(turned(t, -dx, PAN_W)[ok], s[ok], atol=1e-9)
    assert wrap_x(np.array([785.5, -785.5, 1571.0 + 3.0]), PAN_W).tolist() == [-785.5, -785.5, 3.0]


def _examples(rng, n=60):
    s = _states(rng, n)
    labels = rng.integers(0, 3, n)
    optimal = np.eye(3, dtype=bool)[labels]
    return Examples(s, labels, np.arange(n) // 10, np.arange(n) // 5, {"m": 1}, 7, optimal)


def _label_by_nearest_side(states):
    """A stand-in search: F when nothing is within 100 px of ahead, else turn away from the nearest obstacle
    (L when it is right of ahead, x > 0); no label when an obstacle is wider than 215 px."""
    w, x = states[..., 0], states[..., 1]
    near = np.where(np.isnan(w), -np.inf, w)
    i = np.argmax(near, axis=1)
    xi = x[np.arange(len(x)), i]
    lab = np.where(np.abs(xi) < 100, 0, np.where(xi > 0, 1, 2)).astype(np.uint8)
    lab[np.nanmax(np.where(np.isnan(w), 0, w), axis=1) > 215] = NO_LABEL
    return lab, np.eye(3, dtype=bool)[np.minimum(lab, 2)] & (lab != NO_LABEL)[:, None]


def test_augment_relabels_every_copy_keeps_groups_and_drops_the_unlabelled():
    ex = _examples(np.random.default_rng(3))
    aug = Augmentation(mirror=True, turns=2, turn_deg=7.5)
    out, info = augment(ex, _label_by_nearest_side, aug, PAN_W, np.random.default_rng(4))
    n = len(ex.labels)
    # the collected examples first, unchanged
    np.testing.assert_array_equal(out.states[:n], ex.states)
    np.testing.assert_array_equal(out.labels[:n], ex.labels)
    # then the mirror images, labelled by the labeller (not copied from the originals)
    m = mirrored(ex.states, PAN_W)
    lab, _ = _label_by_nearest_side(m)
    keep = lab != NO_LABEL
    k = int(keep.sum())
    assert info["mirror"] == {"added": k, "no_label": n - k,
                              "swapped_label": pytest.approx(np.mean(lab[keep] == np.array([0, 2, 1])[ex.labels[keep]]))}
    np.testing.assert_array_equal(out.states[n:n + k], m[keep])
    np.testing.assert_array_equal(out.labels[n:n + k], lab[keep])
    np.testing.assert_array_equal(out.arrangement[n:n + k], ex.arrangement[keep])
    np.testing.assert_array_equal(out.sequence[n:n + k], ex.sequence[keep])
    # two rounds of turned copies of the originals and mirror images, each within +-7.5 deg
    base = n + k
    assert info["turn_1"]["added"] + info["turn_1"]["no_label"] == base
    assert info["turn_2"]["added"] + info["turn_2"]["no_label"] == base
    assert len(out.labels) == base + info["turn_1"]["added"] + info["turn_2"]["added"]
    assert info["examples"] == {"collected": n, "trained_on": len(out.labels)}
    lab_all, opt_all = _label_by_nearest_side(out.states)
    np.testing.assert_array_equal(out.labels, np.where(np.arange(len(out.labels)) < n, out.labels, lab_all))
    np.testing.assert_array_equal(out.optimal[n:], opt_all[n:])
    assert np.all(out.labels != NO_LABEL)
    # a turned copy differs from some earlier example by one shift of all its obstacles, at most 7.5 deg
    t1 = out.states[base:base + info["turn_1"]["added"]]
    src = np.concatenate([ex.states, m[keep]])
    limit = math.radians(7.5) * PAN_W / (2 * math.pi)
    shift = np.mod(t1[..., 1] - src[:len(t1)][..., 1] + PAN_W / 2, PAN_W) - PAN_W / 2 if len(t1) == base else None
    if shift is not None:                          # every turned copy kept: row i is source i turned
        d = np.nanmax(shift, axis=1)
        assert np.all(np.abs(d) <= limit + 1e-9) and np.nanstd(shift, axis=1).max() < 1e-9
        assert np.abs(d).max() > 0.5 * limit       # drawn across the range, not a fixed small shift
    # the same seed, the same copies; another seed, other turns
    again, _ = augment(ex, _label_by_nearest_side, aug, PAN_W, np.random.default_rng(4))
    np.testing.assert_array_equal(again.states, out.states)
    other, _ = augment(ex, _label_by_nearest_side, aug, PAN_W, np.random.default_rng(5))
    assert not np.array_equal(np.nan_to_num(other.states[base:base + 20]), np.nan_to_num(out.states[base:base + 20]))


def test_turned_copies_are_drawn_from_the_uniform_range():
    ex = _examples(np.random.default_rng(6), n=400)
    ex = Examples(np.nan_to_num(ex.states[:, :1], nan=100.0), ex.labels, ex.arrangement, ex.sequence, {}, 0, None)
    aug = Augmentation(mirror=False, turns=1, turn_deg=10.0)
    out, info = augment(ex, lambda s: (np.zeros(len(s), np.uint8), np.eye(3, dtype=bool)[np.zeros(len(s), int)]),
                        aug, PAN_W, np.random.default_rng(7))
    assert "mirror" not in info and info["turn_1"]["added"] == 400
    d = np.mod(out.states[400:, 0, 1] - ex.states[:, 0, 1] + PAN_W / 2, PAN_W) - PAN_W / 2
    limit = math.radians(10.0) * PAN_W / (2 * math.pi)
    assert np.abs(d).max() <= limit + 1e-9
    assert abs(np.mean(d)) < 0.1 * limit and np.std(d) == pytest.approx(limit / math.sqrt(3), rel=0.1)
    assert out.optimal is None                     # a dataset without first costs stays without


def test_only_the_training_part_is_augmented(tmp_path):
    ds = make_dataset(tmp_path / "ds", np.random.default_rng(8), n_arrangements=8, starts=2, steps=10)
    ex = load_examples(ds)
    seen = []

    def recording(fit):
        seen.append(fit)
        return augment(fit, _label_by_nearest_side, Augmentation(True, 1, 7.5), PAN_W, np.random.default_rng(0))

    model, sc = train_im.train(ex, MAP, 215.0, max_k=4, folds=3, test_fraction=0.25, rng=np.random.default_rng(0),
                               targets="labels", components="min-mse", augment=recording)
    (fit,) = seen
    test = set(sc["test_arrangements"])
    assert test and not test & set(fit.arrangement.tolist())
    assert len(fit.labels) == sc["train_examples"] == int((~np.isin(ex.arrangement, list(test))).sum())
    assert sc["test_examples"] == int(np.isin(ex.arrangement, list(test)).sum())
    a = sc["augmentation"]
    assert a["examples"]["collected"] == sc["train_examples"] < a["examples"]["trained_on"]
    # the modules were fitted on the augmented examples: their counts are the copies' too
    n_f = sum(t["n_examples"][0] for name, t in sc["modules"].items() if name.startswith("forward"))
    trained, _ = augment(fit, _label_by_nearest_side, Augmentation(True, 1, 7.5), PAN_W, np.random.default_rng(0))
    assert n_f == 2 * int(np.sum(trained.labels == 0))
