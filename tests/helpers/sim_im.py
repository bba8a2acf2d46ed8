"""A small hand-set inverse model and a config that uses it (tests of the simulation edge only).

The IM turns away from obstacles ahead: module forward-left (q(F, L)) and forward-right
(q(F, R)) lose by every white pixel in the central columns of the blob image, and the
left-right module prefers the side with fewer white pixels near the centre.  A little seeded
noise on beta keeps two moves from ever tying exactly (a tie would be decided by float rounding).  It is not a
trained IM; it only has to make DET, PROB and the anti-oscillation modes do something.
"""
from pathlib import Path

import numpy as np

from pta.blob import BlobMapping
from pta.inverse import InverseModel


def hand_im(tactile_w: float = 215.0) -> InverseModel:
    blob = BlobMapping(h_of_w=(-2.239, 0.6501, -0.001803))
    cols = np.arange(blob.blob_w) + 0.5 - blob.blob_w / 2      # 0 = straight ahead
    beta = np.zeros((3, blob.blob_h, blob.blob_w))
    beta[0][:, np.abs(cols) < 30] = -1 / 200                   # an obstacle ahead: not F over L
    beta[1][:, np.abs(cols) < 30] = -1 / 200                   # ... nor F over R
    beta[2][:, (cols > 0) & (cols < 60)] = 1 / 400             # obstacle on the right: L over R
    beta[2][:, (cols < 0) & (cols > -60)] = -1 / 400
    beta += np.random.default_rng(0).normal(0.0, 2e-5, beta.shape)  # no exact ties between moves
    means = np.zeros((3, blob.n_pixels))
    means[0] = means[1] = -0.2 * 200 / blob.n_pixels            # q = 0.7 for a black image
    return InverseModel(means=means, betas=beta.reshape(3, -1), blob=blob, tactile_w=tactile_w)


def write_config(folder: Path, im_path: Path | None = None, extra: str = "") -> Path:
    """A config file whose IM is ``im_path`` (a hand IM written there if it does not exist)."""
    from robot.modelfiles.im import save_im

    folder = Path(folder)
    im_path = Path(im_path) if im_path is not None else folder / "im.npz"
    if not im_path.exists():
        save_im(im_path, hand_im(), {"fm_model": "models/fm.yaml"})
    cfg = folder / "config.yaml"
    cfg.write_text(f"im:\n  model: {im_path}\n{extra}")
    return cfg
