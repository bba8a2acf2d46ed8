"""Visual and tactile forward models (paper Sect. 3.2), batched over trials and obstacles.

The visual FM predicts, for each obstacle i, the change of its sensory state
s_i = (w, x, y) (panorama px; x from the forward column, positive to the robot's right,
wrapped to [-iw/2, iw/2)) under a motor command m_t; the next state is
s_{i,t+1} = s_{i,t} + ds_i (paper Sect. 3.1).  Two forms sit behind one interface:

* :class:`PaperFM` (``kind = "paper"``): the paper's analytic functions (Sect. 3.2.1).
  Rotations are constant, (0, +60, 0) left and (0, -60, 0) right; forward moves are
  dw = cos(2 pi x/iw)(a_w y^2 + b_w y), dx = sin(2 pi x/iw)(a_x y^2 + b_x y),
  dy = cos(2 pi x/iw)(a_y y^2 + b_y y).  These forms have no constant term and cross
  zero at y ~ 96 (an obstacle ~3 m away): beyond that an obstacle straight ahead
  shrinks and recedes while the robot drives at it (the paper's "extrapolation").
* :class:`GeometricFM` (``kind = "geometric"``): right at every range.  It back-projects
  the obstacle by its width, d = R / sin((w - w0) / (2K)) with K = iw / (2 pi) px/rad,
  and its bearing from x, moves it by the executed step (s metres along the heading),
  and re-projects: w' = w0 + 2K asin(R / d'), x' from the new bearing, and
  y' = y + Y(w') - Y(w) through a fitted monotone relation Y(w) = c0 + c1 w + c2 w^2.
  Only s / R matters for w and x (the geometry is scale free); R is kept at the
  obstacle's true radius so that s reads as the executed step in metres.

The correction step (paper Sect. 3.2.2) is optional: w' = a y + b (3.68, -318.2),
w_corr = (w + w') / 2, y_corr = c w_corr + d (0.265, 87.0).  The tactile FM
(Sect. 3.2.3) signals a collision when any predicted w exceeds 215 px.

Absent obstacles are rows of NaN: they stay NaN through every prediction, never
trigger the tactile FM, and let trials with different obstacle counts share one array.

Every batched function has a scalar twin (``*_one``, plain Python floats, one obstacle)
that the tests hold it to.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Union

import numpy as np

from pta.geometry import PAN_W, distance_at, px_per_rad, wrap_x, wrap_x_one
from pta.moves import Move

__all__ = ["PAN_W", "wrap_x", "wrap_x_one", "PaperFM", "GeometricFM", "CorrectionStep",
           "ForwardModel", "tactile", "tactile_one", "KINDS"]


# --------------------------------------------------------------------------- helpers
def _pair(v, name: str) -> tuple[float, ...]:
    t = tuple(float(a) for a in v)
    if not all(math.isfinite(a) for a in t):
        raise ValueError(f"{name}: coefficients must be finite, got {t}")
    return t


def _check_rot(left, right) -> None:
    for name, v in (("left", left), ("right", right)):
        if len(v) != 3:
            raise ValueError(f"{name}: a rotation delta is (dw, dx, dy), got {v}")
        _pair(v, name)


# --------------------------------------------------------------------------- the paper's FM
@dataclass(frozen=True)
class PaperFM:
    """The paper's visual FM (Sect. 3.2.1); defaults are the paper's coefficients.

    dw, dx, dy : (a, b) of the forward forms  cos|sin(2 pi x / iw) (a y^2 + b y), px.
    left, right : constant (dw, dx, dy) of a rotation, px.
    pan_w : panorama width iw, px.
    """

    dw: tuple[float, float] = (0.00501, -0.482)
    dx: tuple[float, float] = (0.00555, -0.473)
    dy: tuple[float, float] = (0.00123, -0.118)
    left: tuple[float, float, float] = (0.0, 60.0, 0.0)
    right: tuple[float, float, float] = (0.0, -60.0, 0.0)
    pan_w: int = PAN_W
    kind: str = field(default="paper", init=False)

    def __post_init__(self):
        for name in ("dw", "dx", "dy"):
            v = getattr(self, name)
            if len(v) != 2:
                raise ValueError(f"{name}: the paper's form has two coefficients (a, b), got {v}")
            object.__setattr__(self, name, _pair(v, name))
        _check_rot(self.left, self.right)
        object.__setattr__(self, "left", _pair(self.left, "left"))
        object.__setattr__(self, "right", _pair(self.right, "right"))
        if self.pan_w < 2:
            raise ValueError(f"pan_w: must be at least 2, got {self.pan_w}")

    def forward_delta(self, w: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """ds of a forward move (paper Sect. 3.2.1, Eqs. 2-3).  w, x, y: (...) px -> (..., 3) px."""
        g = (2.0 * np.pi / self.pan_w) * x
        c, sn = np.cos(g), np.sin(g)
        (aw, bw), (ax, bx), (ay, by) = self.dw, self.dx, self.dy
        return np.stack([c * y * (aw * y + bw), sn * y * (ax * y + bx), c * y * (ay * y + by)], axis=-1)

    def forward_delta_one(self, w: float, x: float, y: float) -> tuple[float, float, float]:
        """Scalar twin of :meth:`forward_delta`."""
        g = 2.0 * math.pi * x / self.pan_w
        c, sn = math.cos(g), math.sin(g)
        return (c * (self.dw[0] * y * y + self.dw[1] * y),
                sn * (self.dx[0] * y * y + self.dx[1] * y),
                c * (self.dy[0] * y * y + self.dy[1] * y))


# --------------------------------------------------------------------------- a range-correct FM
@dataclass(frozen=True)
class GeometricFM:
    """Back-project by width, step, re-project: a visual FM that is right at any range.

    radius_m : obstacle radius R, m (only step_m / radius_m enters the maths).
    step_m : executed forward step s, m (docs/simulated-world.md Sect. 8: ~0.077 for a 0.10 m command).
    w_offset : w0, px; the width of a segment is w0 + 2K asin(R / d) (pixel sampling, blur).
    y_of_w : (c0, c1, c2) of Y(w) = c0 + c1 w + c2 w^2, px, held constant beyond its vertex
        so that Y never decreases with w (requires c1 >= 0).
    left, right : constant (dw, dx, dy) of a rotation, px.
    pan_w : panorama width iw, px.
    """

    radius_m: float = 0.20
    step_m: float = 0.077
    w_offset: float = 0.0
    y_of_w: tuple[float, float, float] = (87.0, 0.265, 0.0)
    left: tuple[float, float, float] = (0.0, 60.0, 0.0)
    right: tuple[float, float, float] = (0.0, -60.0, 0.0)
    pan_w: int = PAN_W
    kind: str = field(default="geometric", init=False)

    def __post_init__(self):
        for name in ("radius_m", "step_m", "w_offset"):
            v = float(getattr(self, name))
            if not math.isfinite(v):
                raise ValueError(f"{name}: must be finite, got {v}")
            object.__setattr__(self, name, v)
        if self.radius_m <= 0:
            raise ValueError(f"radius_m: must be positive, got {self.radius_m}")
        if len(self.y_of_w) != 3:
            raise ValueError(f"y_of_w: expected (c0, c1, c2), got {self.y_of_w}")
        object.__setattr__(self, "y_of_w", _pair(self.y_of_w, "y_of_w"))
        if self.y_of_w[1] < 0:
            raise ValueError(f"y_of_w: c1 must be >= 0 (y grows as an obstacle nears), got {self.y_of_w[1]}")
        _check_rot(self.left, self.right)
        object.__setattr__(self, "left", _pair(self.left, "left"))
        object.__setattr__(self, "right", _pair(self.right, "right"))
        if self.pan_w < 2:
            raise ValueError(f"pan_w: must be at least 2, got {self.pan_w}")

    @property
    def px_per_rad(self) -> float:
        """K = iw / (2 pi): 250.03 px/rad for 1571 px."""
        return px_per_rad(self.pan_w)

    def w_vertex(self) -> float | None:
        """The w of the vertex of Y(w) = c0 + c1 w + c2 w^2, px; None when Y is a line."""
        c0, c1, c2 = self.y_of_w
        return None if c2 == 0.0 else -c1 / (2.0 * c2)

    def y_rel(self, w):
        """Y(w), px, non-decreasing in w >= 0 (held at the vertex of the parabola)."""
        c0, c1, c2 = self.y_of_w
        w = np.asarray(w, np.float64)
        wv = self.w_vertex()
        if wv is not None:
            w = np.minimum(w, wv) if c2 < 0 else np.maximum(w, wv)
        return c0 + w * (c1 + c2 * w)

    def y_rel_one(self, w: float) -> float:
        c0, c1, c2 = self.y_of_w
        wv = self.w_vertex()
        if wv is not None:
            w = min(w, wv) if c2 < 0 else max(w, wv)
        return c0 + c1 * w + c2 * w * w

    def distance(self, w):
        """Back-projection d = R / sin((w - w0) / (2K)), m; w past a half turn means touching (d = R)."""
        return distance_at(w, self.radius_m, self.pan_w, self.w_offset)

    def forward_delta(self, w: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """ds of a forward move.  w, x, y: (...) px -> (..., 3) px."""
        k = self.px_per_rad
        u = np.clip((w - self.w_offset) / (2.0 * k), 1e-6, np.pi / 2)
        sin_u = np.sin(u)
        q = (self.step_m / self.radius_m) * sin_u          # s / d
        alpha = -x / k                                      # bearing, rad, + = left
        fx = np.cos(alpha) - q                              # new position / d, robot frame (X ahead)
        fy = np.sin(alpha)                                  # (Y left)
        ratio = np.hypot(fx, fy)                            # d' / d
        with np.errstate(divide="ignore", invalid="ignore"):
            w2 = self.w_offset + 2.0 * k * np.arcsin(np.clip(sin_u / ratio, 0.0, 1.0))  # R / d' = sin u / ratio
        x2 = -k * np.arctan2(fy, fx)
        dx = wrap_x(x2 - x, self.pan_w)
        dy = self.y_rel(w2) - self.y_rel(w)
        return np.stack([w2 - w, dx, dy], axis=-1)

    def forward_delta_one(self, w: float, x: float, y: float) -> tuple[float, float, float]:
        """Scalar twin of :meth:`forward_delta` (written in metres, without the scale trick)."""
        k = self.px_per_rad
        u = min(max((w - self.w_offset) / (2.0 * k), 1e-6), math.pi / 2)
        d = self.radius_m / math.sin(u)
        alpha = -x / k
        px, py = d * math.cos(alpha) - self.step_m, d * math.sin(alpha)
        d2 = math.hypot(px, py)
        w2 = self.w_offset + 2.0 * k * (math.pi / 2 if d2 <= self.radius_m else math.asin(self.radius_m / d2))
        x2 = -k * math.atan2(py, px)
        return (w2 - w, wrap_x_one(x2 - x, self.pan_w), self.y_rel_one(w2) - self.y_rel_one(w))


FMParams = Union[PaperFM, GeometricFM]
KINDS: dict[str, type] = {"paper": PaperFM, "geometric": GeometricFM}


# --------------------------------------------------------------------------- correction, tactile
@dataclass(frozen=True)
class CorrectionStep:
    """The correction step of long-term simulation (paper Sect. 3.2.2).

    w_from_y : (a, b) of w' = a y + b (paper: 3.68, -318.2).
    y_from_w : (c, d) of y = c w + d (paper Eq. 1: 0.265, 87.0).
    """

    w_from_y: tuple[float, float] = (3.68, -318.2)
    y_from_w: tuple[float, float] = (0.265, 87.0)

    def apply(self, s: np.ndarray) -> np.ndarray:
        """(..., 3) predicted (w, x, y) -> corrected copy (x untouched)."""
        out = np.array(s, np.float64, copy=True)
        a, b = self.w_from_y
        c, d = self.y_from_w
        w_corr = 0.5 * (out[..., 0] + (a * out[..., 2] + b))  # w_corr = (w + w') / 2
        out[..., 0] = w_corr
        out[..., 2] = c * w_corr + d                           # y_corr = 0.265 w_corr + 87.0
        return out

    def apply_one(self, w: float, x: float, y: float) -> tuple[float, float, float]:
        w_corr = (w + (self.w_from_y[0] * y + self.w_from_y[1])) / 2.0
        return w_corr, x, self.y_from_w[0] * w_corr + self.y_from_w[1]


def tactile(s: np.ndarray, w_max: float = 215.0) -> np.ndarray:
    """Tactile FM (paper Sect. 3.2.3): a collision when any obstacle's w exceeds ``w_max`` px.

    s : (..., n_obstacles, 3) predicted states (NaN rows = absent, never collide).
    Returns (...) bool.
    """
    return np.any(np.asarray(s)[..., 0] > w_max, axis=-1)


def tactile_one(ws, w_max: float = 215.0) -> bool:
    """Scalar twin of :func:`tactile`: ``ws`` is the predicted widths of one trial."""
    return any(w > w_max for w in ws)  # NaN > w_max is False


# --------------------------------------------------------------------------- the model
@dataclass(frozen=True)
class ForwardModel:
    """The visual FM behind one interface: :meth:`delta` and :meth:`predict`.

    params : :class:`PaperFM` or :class:`GeometricFM` (``kind`` says which).
    correction : the correction step applied after every prediction, or None (off).
    """

    params: FMParams = field(default_factory=PaperFM)
    correction: CorrectionStep | None = None

    @property
    def kind(self) -> str:
        return self.params.kind

    @property
    def pan_w(self) -> int:
        return self.params.pan_w

    def with_correction(self, correction: CorrectionStep | None) -> "ForwardModel":
        return replace(self, correction=correction)

    def _rotation_table(self) -> np.ndarray:
        t = np.zeros((3, 3))
        t[Move.LEFT] = self.params.left
        t[Move.RIGHT] = self.params.right
        return t

    def delta(self, s: np.ndarray, moves) -> np.ndarray:
        """The FM's raw output ds (no correction step).

        s : (..., n_obstacles, 3) float, (w, x, y) px; NaN rows for absent obstacles.
        moves : int array (Move values) broadcastable to s.shape[:-2] (one move per trial).
        Returns (..., n_obstacles, 3) float, px; dx is the wrapped change of x.
        """
        s = np.asarray(s, np.float64)
        m = np.asarray(moves)
        if m.size and (m.min() < 0 or m.max() > 2):
            raise ValueError(f"moves must be 0 (F), 1 (L) or 2 (R), got values in [{m.min()}, {m.max()}]")
        m = m.astype(np.intp)[..., None]                   # broadcast over obstacles
        fwd = self.params.forward_delta(s[..., 0], s[..., 1], s[..., 2])
        rot = self._rotation_table()[m]                    # (..., 1, 3)
        return np.where((m == Move.FORWARD)[..., None], fwd, rot)

    def predict(self, s: np.ndarray, moves) -> np.ndarray:
        """s_{t+1} = s_t + ds (x wrapped), then the correction step if enabled.

        Shapes as :meth:`delta`; returns (..., n_obstacles, 3) float, px.
        """
        s = np.asarray(s, np.float64)
        out = s + self.delta(s, moves)
        out[..., 1] = wrap_x(out[..., 1], self.pan_w)
        if self.correction is not None:
            out = self.correction.apply(out)
        return out

    def predict_one(self, s: tuple[float, float, float], move: int) -> tuple[float, float, float]:
        """Scalar reference of :meth:`predict` for one obstacle (plain floats, NaN-propagating)."""
        w, x, y = (float(v) for v in s)
        move = Move(int(move))
        if move == Move.FORWARD:
            dw, dx, dy = self.params.forward_delta_one(w, x, y)
        else:
            dw, dx, dy = self.params.left if move == Move.LEFT else self.params.right
        w, x, y = w + dw, wrap_x_one(x + dx, self.pan_w), y + dy
        if self.correction is not None:
            w, x, y = self.correction.apply_one(w, x, y)
        return w, x, y

    def rollout(self, s0: np.ndarray, moves) -> np.ndarray:
        """Iterate :meth:`predict` (each step's input is the previous output, paper Sect. 3.2.1).

        s0 : (..., n_obstacles, 3); moves : (T, ...) with moves[t] broadcastable to s0.shape[:-2].
        Returns (T + 1, ..., n_obstacles, 3): states[0] = s0, states[t + 1] after moves[t].
        """
        moves = np.asarray(moves)
        s = np.asarray(s0, np.float64)
        out = np.empty((len(moves) + 1,) + s.shape)
        out[0] = s
        for t in range(len(moves)):
            s = self.predict(s, moves[t])
            out[t + 1] = s
        return out
