"""A synthetic IM dataset whose labels follow a rule a linear IM can learn (tests only).

Rule (the 'right' move): among the obstacles ahead (|x| < 250 px) and near (w > 80 px),
take the nearest (largest w); none -> F; on the robot's left (x < 0) -> turn R; on its
right -> turn L.  Obstacles drift from step to step, so neighbouring frames look alike.
"""
import numpy as np
import yaml


def rule(state):
    w, x = state[:, 0], state[:, 1]
    ahead = ~np.isnan(w) & (np.abs(x) < 250) & (w > 80)
    if not ahead.any():
        return 0
    j = np.nanargmax(np.where(ahead, w, -np.inf))
    return 2 if x[j] < 0 else 1


def sequence(rng, steps, max_obs=5):
    n = int(rng.integers(1, max_obs + 1))
    w = rng.uniform(20, 220, n)
    x = rng.uniform(-785, 785, n)
    states = np.full((steps, max_obs, 3), np.nan)
    labels = np.zeros(steps, np.uint8)
    for t in range(steps):
        w = np.clip(w + rng.normal(0, 6, n), 15, 230)
        x = (x + rng.normal(0, 25, n) + 785.5) % 1571 - 785.5
        y = 84.6 + 0.328 * w + rng.normal(0, 1.5, n)
        states[t, :n] = np.stack([w, x, y], -1)
        labels[t] = rule(states[t])
    labels[rng.random(steps) < 0.05] = 255
    return states, labels


def first_costs(state, label):
    """(3,) costs for the format 2 ('pta-im-dataset/2'): the rule's move 30 (F: 0), the others
    dearer, except a tie: when the nearest obstacle ahead is within 40 px of straight ahead,
    L and R both cost 30 and F none (inf), so the label becomes L (the smaller move)."""
    if label == 255:
        return np.full(3, np.inf), 255
    w, x = state[:, 0], state[:, 1]
    ahead = ~np.isnan(w) & (np.abs(x) < 250) & (w > 80)
    if ahead.any() and abs(x[np.nanargmax(np.where(ahead, w, -np.inf))]) < 40:
        return np.array([np.inf, 30.0, 30.0]), 1
    fc = np.array([50.0, 60.0, 60.0])
    fc[label] = 0.0 if label == 0 else 30.0
    return fc, label


def make_dataset(folder, rng, n_arrangements=12, starts=3, steps=30, tactile_w=215.0, costs=False):
    """A synthetic IM dataset folder; costs: format 2, with first_costs (:func:`first_costs`)."""
    folder.mkdir(parents=True, exist_ok=True)
    i = 0
    for a in range(n_arrangements):
        for s in range(starts):
            st, lab = sequence(rng, steps)
            extra = {}
            if costs:
                fc, lab = zip(*(first_costs(st[t], lab[t]) for t in range(steps)))
                extra["first_costs"], lab = np.array(fc), np.array(lab, np.uint8)
            np.savez(folder / f"seq-{i:05d}.npz", states=st, labels=lab, arrangement=np.array(a, np.int32),
                     start=np.array(s, np.int32), **extra)
            i += 1
    (folder / "manifest.yaml").write_text(yaml.safe_dump({
        "format": f"pta-im-dataset/{2 if costs else 1}", "meta": {"tactile_w": tactile_w, "fm_model": "models/fm.yaml",
                                                                "mode": "synthetic test"}}))
    return folder


def rule_config(tmp_path, **im) -> str:
    """A config file for training on a synthetic dataset: the defaults, ``im`` overrides, and no
    augmentation (its labels come from :func:`rule`, not from a search that could relabel copies)."""
    from robot.config import DEFAULT_CONFIG

    data = yaml.safe_load(DEFAULT_CONFIG.read_text())
    data["im"].update({"augment_mirror": False, "augment_turns": 0, **im})
    path = tmp_path / "rule-config.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)

