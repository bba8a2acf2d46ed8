"""tools/refit/pipeline.fit_reassociated: transitions of many turns not fitted on, and the obstacles
associated again with each fit's FM.

The recordings are made in memory, no rendering: same-coloured obstacles around a robot whose turn is
12 deg (or 9) where the current FM (models/fm.yaml) turns about 14, moved by a "true" FM (the current one
with the true turns and a 15 % longer step), a little noise on each segment.  A cycle of 13 left turns (a
turn away) predicted with the current FM lands ~110 px past the obstacles, next to a neighbour: fitted on,
it pulls the left turn back towards the current one (what refit did on the changed robot's recordings,
docs/results.md "Refit on a changed robot").
"""
import dataclasses

import numpy as np
import pytest

from pta.forward import ForwardModel
from pta.geometry import wrap_x

PX_PER_DEG = 1571 / 360.0
SHORT = ("LF", "RF", "LL", "FR", "L", "R", "FL", "RR")
WITH_TURN_AWAYS = SHORT + ("L" * 13,) + SHORT + ("L" * 13,) + SHORT
THREE_TURNS = ("LLL", "RRR", "FLL", "RRF", "LLF", "FRR") * 3


def _current():
    from robot.config import DEFAULT_CONFIG
    from robot.modelfiles.fm import load_model

    return load_model(DEFAULT_CONFIG.parent / "models" / "fm.yaml")[0]


def _recording(true_params, cycles, n, seed):
    """A robot.files.recording.Recording of len(cycles) + 1 frames of n red obstacles 2-3 m away."""
    from robot.files.recording import Frame, Recording

    rng = np.random.default_rng(seed)
    fm = ForwardModel(true_params)
    x = np.sort(rng.uniform(-785.0, 785.0, n))
    w = rng.uniform(38.0, 55.0, n)
    c0, c1, c2 = true_params.y_of_w
    s = np.column_stack([w, x, c0 + c1 * w + c2 * w * w])
    frames = []
    for i in range(len(cycles) + 1):
        seen = s + rng.normal(0.0, [0.5, 1.0, 0.3], s.shape)
        segs = [{"color": "red", "w": float(a), "h": 20.0, "x": float(wrap_x(b, 1571)), "y": float(c)}
                for a, b, c in seen]
        moves = [] if i == len(cycles) else [{"move": m, "ok": True, "index": j} for j, m in enumerate(cycles[i])]
        frames.append(Frame(i + 1, i + 1, 10**18 + i * 10**9, {}, {"segments": segs}, {}, moves))
        for m in (cycles[i] if i < len(cycles) else ""):
            s = fm.predict(s, "FLR".index(m))
    return Recording(None, 1, {}, frames)


def _fit(true_deg, cycles, n=9, seed=0, **kw):
    """(true params, fitted params, stats) of fit_reassociated on one such recording."""
    from tools.refit.fitting import fit_fm
    from tools.refit.pipeline import fit_reassociated
    from tools.refit.recordings import Loaded, chains_of

    cur = _current()
    dx = true_deg * PX_PER_DEG
    true = dataclasses.replace(cur, step_m=cur.step_m * 1.15, left=(0.0, dx, 0.0), right=(0.0, -dx, 0.0))
    assert cur.left[1] - dx > 5.0                       # the set-up: the current FM turns too far
    rec = _recording(true, cycles, n, seed)
    chains, frames = chains_of(rec, 0, {"red": 0}, ForwardModel(cur))   # as load_recordings associates
    loaded = Loaded(recordings=[rec], chains=chains, frames=frames)
    wy = np.concatenate([f[3][:, [0, 3]] for f in frames])
    params, stats, _, _ = fit_reassociated(loaded, 2 * 10**18, cur, ["red"], wy, fit_fm, **kw)
    return true, params, stats


def test_fitted_on_turn_aways_once_the_left_turn_stays_too_far():
    """The bug: every transition fitted on, associated once, the left turn is more than 5 px too far."""
    true, params, _ = _fit(12.0, WITH_TURN_AWAYS, rounds=1, max_turns=None)
    assert params.left[1] - true.left[1] > 5.0


def test_turn_aways_left_out_the_turns_and_step_are_recovered():
    true, params, stats = _fit(12.0, WITH_TURN_AWAYS)
    assert params.left[1] == pytest.approx(true.left[1], abs=1.0)
    assert params.right[1] == pytest.approx(true.right[1], abs=1.0)
    assert params.step_m == pytest.approx(true.step_m, rel=0.03)
    assert 1 < stats["association_rounds"] < 8          # it stopped because a fit changed nothing


def test_reassociation_recovers_a_turn_three_turns_cannot_associate_once():
    """A robot turning 9 deg: after three turns the current FM is ~60 px off, so even the short cycles are
    associated wrongly at first; fitted once they give a turn near the current one, associated again with
    each fit they give the true one."""
    true, once, _ = _fit(9.0, THREE_TURNS, rounds=1)
    assert abs(once.left[1] - true.left[1]) > 5.0
    true, params, stats = _fit(9.0, THREE_TURNS)
    assert params.left[1] == pytest.approx(true.left[1], abs=1.0)
    assert params.right[1] == pytest.approx(true.right[1], abs=1.0)
    assert stats["association_rounds"] > 2
