"""A hand-set inverse model for one simple straight corridor: ``python -m tools.im.hand_im [-o FILE]``.

Not trained: its betas are set by hand (paper Eq. 4, q-hat = 0.5 + beta . (x - x-bar)) so
that the supervisor can be run and tested before a trained IM (models/im.npz, made by
tools/im/train_im.py from collect-im data) exists.  The rule, in blob-image pixels
(pta/blob.py; column 98 looks straight ahead):

* danger d = (white pixels within ``half_width`` columns of straight ahead) / ``pixels_to_turn``
  x 0.1;  q-hat(F, L) = q-hat(F, R) = 0.6 - d: forward until an obstacle ahead covers about
  ``pixels_to_turn`` pixels of that window (about 0.8 m away for a 0.40 m cylinder);
* q-hat(L, R) = 0.5 + (right-half pixels - left-half pixels) / ``pixels_to_side``: turn away
  from the side the obstacle ahead is on (x > 0 is the robot's right, docs/design.md), ties left.

It is good for a straight corridor and a straight dead end (data/supervisor),
nothing more; the experiment uses the trained IM.
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

from pta.blob import BlobMapping
from pta.inverse import InverseModel

DEFAULT_OUT = "models/im-hand.npz"


def hand_im(blob: BlobMapping, tactile_w: float, half_width: int = 8, pixels_to_turn: float = 120.0,
            pixels_to_side: float = 200.0) -> InverseModel:
    """The hand-set IM described above, for blob images of ``blob`` (columns around blob_w // 2)."""
    h, w = blob.blob_h, blob.blob_w
    c = w // 2                                        # column 98: straight ahead (x = 0 -> u = 98.5)
    ahead = np.zeros((h, w))
    ahead[:, c - half_width:c + half_width + 1] = 1.0
    left = np.zeros((h, w))
    left[:, c - half_width:c] = 1.0                   # x < 0: the robot's left
    right = np.zeros((h, w))
    right[:, c + 1:c + half_width + 1] = 1.0
    b_f = -0.1 * ahead.ravel() / pixels_to_turn
    b_lr = (right - left).ravel() / pixels_to_side
    betas = np.stack([b_f, b_f, b_lr])
    # x-bar chosen so that 0.5 - beta . x-bar is 0.6 for the forward modules and 0.5 for L-R
    means = np.zeros_like(betas)
    means[0] = means[1] = -0.1 / b_f.sum()
    return InverseModel(means=means, betas=betas, blob=blob, tactile_w=float(tactile_w))


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config, project_path
    from robot.modelfiles.im import blob_mapping_from_config, save_im
    from robot.modelfiles.fm import tactile_w_from_config

    p = argparse.ArgumentParser(prog="python -m tools.im.hand_im", description=__doc__.splitlines()[0])
    p.add_argument("--config", default=None)
    p.add_argument("-o", "--out", default=DEFAULT_OUT)
    args = p.parse_args(argv)
    cfg = load_config(args.config)
    im = hand_im(blob_mapping_from_config(cfg), tactile_w_from_config(cfg))
    path = save_im(project_path(args.out), im, {"source": "tools/im/hand_im.py (hand-set, not trained)"})
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
