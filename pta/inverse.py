"""The inverse model's decision rules (paper Sects. 3.3.1 and 4.1.1).

The IM has three regression modules, one per pair of moves (``PAIRS``): forward-left,
forward-right and left-right.  Module k outputs q-hat(m1, m2) for its pair (m1, m2)
(paper Eq. 4: q-hat = 0.5 + beta . (x - x-bar)), and q-hat(m2, m1) = 1 - q-hat(m1, m2).
Everything below works on the three module outputs ``q`` of shape (..., 3) in the order of
``PAIRS``, whatever produced them.

* :func:`goodness`: g(m1) = min over m2 != m1 of q-hat(m1, m2) (paper Eq. 5).
* :func:`decide_det` (IM-DET): the move of largest goodness.  Ties go to the lower Move value
  (F before L before R): the IM's strategy favours forward movement as long as possible
  (paper Sect. 3.1), and a fixed rule keeps DET deterministic.
* :func:`probabilities` / :func:`decide_prob` (IM-PROB, Sect. 4.1.1): each q-hat clamped to
  [0, 1], p~(m_i) = q-hat(m_i, m_j) q-hat(m_i, m_k), normalised.  When all three p~ are 0
  (each move is ruled out by one module: a cyclic preference, so the modules carry no usable
  preference), p is uniform.  NaN outputs (no module output) are treated the same way.
* :func:`decide_random` (IM-RANDOM): forward 2/3, left 1/6, right 1/6.

:class:`InverseModel` holds the three modules themselves (means x-bar and coefficients beta
over the 8274 pixels of the blob image, :mod:`pta.blob`) and gives their outputs q: from
images (:meth:`InverseModel.qhat_images`, Eq. 4 as written) or from states
(:meth:`InverseModel.qhat`, from the circles' per-row runs and row prefix sums of beta,
without drawing; equal to drawing then Eq. 4 to float rounding).

Drawing consumes exactly one ``rng.random()`` value per decision (the move is the first i
with u < cumsum(p)[i]), so a batched caller and a scalar one fed the same generator in the
same order draw the same moves.  Every batched function has a scalar twin (``*_one``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pta.blob import BlobMapping, row_prefix, row_spans, span_dot
from pta.blob import draw as draw_blobs
from pta.moves import Move

F, L, R = Move.FORWARD, Move.LEFT, Move.RIGHT
PAIRS: tuple[tuple[Move, Move], ...] = ((F, L), (F, R), (L, R))  # module k: q-hat(m1, m2)
RANDOM_P = (2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0)  # IM-RANDOM (paper Sect. 4.1.1)


def q_matrix(q) -> np.ndarray:
    """Module outputs (..., 3) -> Q (..., 3, 3) with Q[..., i, j] = q-hat(m_i, m_j).

    The diagonal (a move against itself) is NaN.
    """
    q = np.asarray(q, np.float64)
    out = np.full(q.shape[:-1] + (3, 3), np.nan)
    for k, (a, b) in enumerate(PAIRS):
        out[..., a, b] = q[..., k]
        out[..., b, a] = 1.0 - q[..., k]
    return out


def goodness(q) -> np.ndarray:
    """g(m) = min over the other two moves of q-hat(m, m') (paper Eq. 5): (..., 3) -> (..., 3)."""
    q = np.asarray(q, np.float64)
    q_fl, q_fr, q_lr = q[..., 0], q[..., 1], q[..., 2]
    return np.stack([np.minimum(q_fl, q_fr),              # g(F) = min(q(F,L), q(F,R))
                     np.minimum(1.0 - q_fl, q_lr),        # g(L) = min(q(L,F), q(L,R))
                     np.minimum(1.0 - q_fr, 1.0 - q_lr)],  # g(R) = min(q(R,F), q(R,L))
                    axis=-1)


def goodness_one(q) -> tuple[float, float, float]:
    """Scalar twin of :func:`goodness` for one triple of module outputs."""
    q_fl, q_fr, q_lr = (float(v) for v in q)
    return min(q_fl, q_fr), min(1.0 - q_fl, q_lr), min(1.0 - q_fr, 1.0 - q_lr)


def decide_det(q) -> np.ndarray:
    """IM-DET: argmax of the goodness, ties to the lower Move value.  (..., 3) -> (...) int.

    NaN goodness never wins over a number; all NaN gives F.
    """
    g = goodness(q)
    g = np.where(np.isnan(g), -np.inf, g)
    return np.argmax(g, axis=-1)  # argmax returns the first maximum: F before L before R


def decide_det_one(q) -> Move:
    """Scalar twin of :func:`decide_det`."""
    best, best_g = Move.FORWARD, -math.inf
    for m, g in zip(Move, goodness_one(q)):
        if g == g and g > best_g:  # g == g is False for NaN
            best, best_g = m, g
    return best


def probabilities(q) -> np.ndarray:
    """IM-PROB probabilities p(m) (paper Sect. 4.1.1): (..., 3) -> (..., 3), rows sum to 1."""
    c = np.clip(np.asarray(q, np.float64), 0.0, 1.0)
    c_fl, c_fr, c_lr = c[..., 0], c[..., 1], c[..., 2]
    pt = np.stack([c_fl * c_fr,                    # p~(F) = q(F,L) q(F,R)
                   (1.0 - c_fl) * c_lr,            # p~(L) = q(L,F) q(L,R)
                   (1.0 - c_fr) * (1.0 - c_lr)],   # p~(R) = q(R,F) q(R,L)
                  axis=-1)
    total = pt.sum(axis=-1, keepdims=True)
    ok = np.isfinite(total) & (total > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ok, pt / np.where(ok, total, 1.0), 1.0 / 3.0)


def probabilities_one(q) -> tuple[float, float, float]:
    """Scalar twin of :func:`probabilities`."""
    c_fl, c_fr, c_lr = (min(max(float(v), 0.0), 1.0) for v in q)
    pt = (c_fl * c_fr, (1.0 - c_fl) * c_lr, (1.0 - c_fr) * (1.0 - c_lr))
    total = sum(pt)
    if not (total > 0 and math.isfinite(total)):
        return (1.0 / 3.0,) * 3
    return tuple(p / total for p in pt)


def draw(p, u) -> np.ndarray:
    """The move for probabilities p (..., 3) and uniform draws u (...): first i with u < cumsum(p)[i]."""
    cum = np.cumsum(np.asarray(p, np.float64), axis=-1)
    u = np.asarray(u, np.float64)[..., None]
    return np.minimum(np.sum(u >= cum[..., :2], axis=-1), 2)


def draw_one(p, u: float) -> Move:
    """Scalar twin of :func:`draw`."""
    acc = 0.0
    for m, pm in zip((F, L), p[:2]):
        acc += pm
        if u < acc:
            return m
    return R


def decide_prob(q, rng: np.random.Generator) -> np.ndarray:
    """IM-PROB: draw each decision from :func:`probabilities` (one ``rng.random()`` each, in C order)."""
    p = probabilities(q)
    return draw(p, rng.random(p.shape[:-1]))


def decide_prob_one(q, rng: np.random.Generator) -> Move:
    """Scalar twin of :func:`decide_prob`."""
    return draw_one(probabilities_one(q), float(rng.random()))


def decide_random(shape, rng: np.random.Generator) -> np.ndarray:
    """IM-RANDOM: F 2/3, L 1/6, R 1/6 (one ``rng.random()`` per decision, in C order)."""
    u = rng.random(shape)
    return draw(np.broadcast_to(RANDOM_P, np.shape(u) + (3,)), u)


def decide_random_one(rng: np.random.Generator) -> Move:
    """Scalar twin of :func:`decide_random`."""
    return draw_one(RANDOM_P, float(rng.random()))


# --------------------------------------------------------------------------- the modules
@dataclass(frozen=True, eq=False)
class InverseModel:
    """The IM's three regression modules (paper Sect. 3.3.1), in the order of ``PAIRS``.

    means : (3, blob_h * blob_w) float64, x-bar(m1, m2) of paper Eq. 4 (blob pixels, 0..1).
    betas : (3, blob_h * blob_w) float64, beta(m1, m2) of paper Eq. 4.
    blob : the blob-image mapping the modules were trained with.
    tactile_w : the tactile threshold (px) of the short-term search that made the training
        labels (paper Sect. 3.2.3); a model is only meaningful with the same threshold.
    n_components : PLS components per module (metadata; 0 = unknown).
    """

    means: np.ndarray
    betas: np.ndarray
    blob: BlobMapping
    tactile_w: float
    n_components: tuple[int, int, int] = (0, 0, 0)
    _offset: np.ndarray = field(init=False, repr=False)
    _prefix: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        n = self.blob.n_pixels
        arrays = {}
        for name in ("means", "betas"):
            a = np.array(getattr(self, name), dtype=np.float64)
            if a.shape != (3, n):
                raise ValueError(f"{name}: expected shape (3, {n}), got {a.shape}")
            if not np.all(np.isfinite(a)):
                raise ValueError(f"{name}: contains NaN or infinite values")
            a.setflags(write=False)
            arrays[name] = a
        if not (math.isfinite(self.tactile_w) and self.tactile_w > 0):
            raise ValueError(f"tactile_w: expected a positive number, got {self.tactile_w!r}")
        object.__setattr__(self, "means", arrays["means"])
        object.__setattr__(self, "betas", arrays["betas"])
        object.__setattr__(self, "tactile_w", float(self.tactile_w))
        object.__setattr__(self, "n_components", tuple(int(k) for k in self.n_components))
        # Eq. 4 as 0.5 - beta . x-bar + beta . x: the constant once, beta's row prefix sums once
        object.__setattr__(self, "_offset", 0.5 - np.einsum("kp,kp->k", self.betas, self.means))
        object.__setattr__(self, "_prefix", row_prefix(self.betas, self.blob))

    def qhat_images(self, x) -> np.ndarray:
        """Module outputs of images x (..., 8274) or (..., 42, 197) -> q (..., 3).

        q-hat(m1, m2) = 0.5 + beta(m1, m2) . (x - x-bar(m1, m2)) (paper Eq. 4).
        """
        x = np.asarray(x, np.float64)
        if x.shape[-2:] == (self.blob.blob_h, self.blob.blob_w):
            x = x.reshape(x.shape[:-2] + (self.blob.n_pixels,))
        if x.shape[-1] != self.blob.n_pixels:
            raise ValueError(f"images: expected (..., {self.blob.n_pixels}) or (..., {self.blob.blob_h}, "
                             f"{self.blob.blob_w}), got {x.shape}")
        return 0.5 + np.einsum("...kp,kp->...k", x[..., None, :] - self.means, self.betas)  # paper Eq. 4

    def qhat_drawn(self, s) -> np.ndarray:
        """Module outputs of states s (..., n, 3) by drawing the blob images: (..., 3)."""
        return self.qhat_images(draw_blobs(s, self.blob))

    def qhat(self, s) -> np.ndarray:
        """Module outputs of states s (..., n, 3) (w, x, y) px, NaN rows absent -> q (..., 3).

        Paper Eq. 4 summed over the circles' runs (pta.blob.row_spans) with row prefix sums
        of beta: equal to :meth:`qhat_drawn` to float rounding.
        """
        start, end = row_spans(s, self.blob)
        return self._offset + span_dot(start, end, self._prefix)

    def decide(self, s) -> np.ndarray:
        """IM-DET moves of states s (..., n, 3) -> (...) int (Move values)."""
        return decide_det(self.qhat(s))
