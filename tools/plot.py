"""Small scatter / line plots drawn with OpenCV (matplotlib is not a dependency).

    fig = Figure(title="y vs h", xlabel="h [px]", ylabel="y [px]")
    fig.scatter(h, y, color=RED, label="y <= 135")
    fig.line(xs, ys, color=BLACK, label="fit")
    fig.save("fig4-y-h.png")                       # or fig.render() -> BGR uint8 image

Axes limits come from the data (with a margin) unless given; ticks are "nice" numbers
(1, 2, 5 x 10^k).  Several figures can be put side by side with :func:`hstack`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from robot.files.imagefile import write_image

# BGR colours
BLACK = (0, 0, 0)
GREY = (150, 150, 150)
RED = (40, 40, 220)
GREEN = (40, 160, 40)
BLUE = (200, 90, 30)
ORANGE = (0, 140, 255)
PURPLE = (160, 60, 140)
PALETTE = (RED, GREEN, BLUE, ORANGE, PURPLE, BLACK)

_FONT = cv2.FONT_HERSHEY_SIMPLEX


def nice_ticks(lo: float, hi: float, n: int = 6) -> np.ndarray:
    """About n tick positions within [lo, hi], spaced by 1, 2 or 5 x 10^k."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return np.array([lo])
    raw = (hi - lo) / max(n - 1, 1)
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 5, 10) if m * mag >= raw)
    first = math.ceil(lo / step - 1e-9) * step
    ticks = np.arange(first, hi + step * 1e-9, step)
    return np.round(ticks, 10)


def _fmt(v: float, step: float) -> str:
    if step >= 1 or v == 0:
        return f"{v:.0f}"
    digits = max(0, -int(math.floor(math.log10(step))))
    return f"{v:.{digits}f}"


@dataclass
class _Series:
    x: np.ndarray
    y: np.ndarray
    color: tuple
    label: str
    kind: str          # "scatter" or "line"
    size: int


@dataclass
class Figure:
    """One plot: axes, ticks, labels, a legend; scatter and line series."""

    title: str = ""
    xlabel: str = ""
    ylabel: str = ""
    width: int = 640
    height: int = 480
    xlim: tuple[float, float] | None = None
    ylim: tuple[float, float] | None = None
    legend: str = "upper right"    # or "upper left", "lower right", "lower left"
    series: list = field(default_factory=list)

    def scatter(self, x, y, color=BLUE, label: str = "", size: int = 1) -> "Figure":
        """Add points (x, y); size = marker radius in px (0 = single pixel)."""
        self.series.append(_Series(np.asarray(x, float).ravel(), np.asarray(y, float).ravel(),
                                   color, label, "scatter", size))
        return self

    def line(self, x, y, color=BLACK, label: str = "", size: int = 2) -> "Figure":
        """Add a polyline through (x, y) in the given order; size = thickness in px."""
        self.series.append(_Series(np.asarray(x, float).ravel(), np.asarray(y, float).ravel(),
                                   color, label, "line", size))
        return self

    def _limits(self):
        xs = [s.x[np.isfinite(s.x)] for s in self.series]
        ys = [s.y[np.isfinite(s.y)] for s in self.series]
        xs = np.concatenate(xs) if xs else np.zeros(0)
        ys = np.concatenate(ys) if ys else np.zeros(0)

        def lim(v, given):
            if given is not None:
                return float(given[0]), float(given[1])
            if v.size == 0:
                return 0.0, 1.0
            lo, hi = float(v.min()), float(v.max())
            if hi == lo:
                lo, hi = lo - 1.0, hi + 1.0
            pad = 0.04 * (hi - lo)
            return lo - pad, hi + pad
        return lim(xs, self.xlim), lim(ys, self.ylim)

    def render(self) -> np.ndarray:
        """The figure as a (height, width, 3) uint8 BGR image."""
        W, H = self.width, self.height
        img = np.full((H, W, 3), 255, np.uint8)
        left, right, top, bottom = 70, 15, 34, 50
        (x0, x1), (y0, y1) = self._limits()
        pw, ph = W - left - right, H - top - bottom

        def to_px(x, y):
            u = left + (np.asarray(x, float) - x0) / (x1 - x0) * pw
            v = top + ph - (np.asarray(y, float) - y0) / (y1 - y0) * ph
            return u, v

        # ticks and grid
        xt, yt = nice_ticks(x0, x1), nice_ticks(y0, y1)
        xstep = xt[1] - xt[0] if len(xt) > 1 else 1.0
        ystep = yt[1] - yt[0] if len(yt) > 1 else 1.0
        for t in xt:
            u = int(round(float(to_px(t, y0)[0])))
            cv2.line(img, (u, top), (u, top + ph), (235, 235, 235), 1)
            cv2.line(img, (u, top + ph), (u, top + ph + 5), BLACK, 1)
            s = _fmt(t, xstep)
            (tw, _), _ = cv2.getTextSize(s, _FONT, 0.4, 1)
            cv2.putText(img, s, (u - tw // 2, top + ph + 19), _FONT, 0.4, BLACK, 1, cv2.LINE_AA)
        for t in yt:
            v = int(round(float(to_px(x0, t)[1])))
            cv2.line(img, (left, v), (left + pw, v), (235, 235, 235), 1)
            cv2.line(img, (left - 5, v), (left, v), BLACK, 1)
            s = _fmt(t, ystep)
            (tw, th), _ = cv2.getTextSize(s, _FONT, 0.4, 1)
            cv2.putText(img, s, (left - 8 - tw, v + th // 2), _FONT, 0.4, BLACK, 1, cv2.LINE_AA)

        # data, clipped to the plot area
        plot = img[top:top + ph + 1, left:left + pw + 1]
        for s in self.series:
            u, v = to_px(s.x, s.y)
            ok = np.isfinite(u) & np.isfinite(v)
            u, v = u[ok] - left, v[ok] - top
            if s.kind == "scatter":
                inside = (u >= 0) & (u <= pw) & (v >= 0) & (v <= ph)
                ui, vi = np.round(u[inside]).astype(int), np.round(v[inside]).astype(int)
                if s.size <= 0:
                    plot[vi, ui] = s.color
                else:
                    for a, b in zip(ui.tolist(), vi.tolist()):
                        cv2.circle(plot, (a, b), s.size, s.color, -1, cv2.LINE_AA)
            elif len(u) >= 2:
                pts = np.round(np.stack([u, v], 1) * 16).astype(np.int32)  # 4 fractional bits
                cv2.polylines(plot, [pts], False, s.color, s.size, cv2.LINE_AA, shift=4)

        # frame, labels, title, legend
        cv2.rectangle(img, (left, top), (left + pw, top + ph), BLACK, 1)
        (tw, _), _ = cv2.getTextSize(self.xlabel, _FONT, 0.5, 1)
        cv2.putText(img, self.xlabel, (left + (pw - tw) // 2, H - 10), _FONT, 0.5, BLACK, 1, cv2.LINE_AA)
        (tw, th), _ = cv2.getTextSize(self.ylabel, _FONT, 0.5, 1)
        lab = np.full((th + 8, tw + 4, 3), 255, np.uint8)
        cv2.putText(lab, self.ylabel, (2, th + 2), _FONT, 0.5, BLACK, 1, cv2.LINE_AA)
        lab = cv2.rotate(lab, cv2.ROTATE_90_COUNTERCLOCKWISE)
        v0 = max(0, top + (ph - lab.shape[0]) // 2)
        hh = min(lab.shape[0], H - v0)
        img[v0:v0 + hh, 4:4 + lab.shape[1]] = lab[:hh]
        (tw, _), _ = cv2.getTextSize(self.title, _FONT, 0.55, 1)
        cv2.putText(img, self.title, ((W - tw) // 2, 22), _FONT, 0.55, BLACK, 1, cv2.LINE_AA)
        labelled = [s for s in self.series if s.label]
        if labelled:
            lw = max(cv2.getTextSize(s.label, _FONT, 0.42, 1)[0][0] for s in labelled) + 34
            lh = 6 + 17 * len(labelled)
            lx = left + 10 if "left" in self.legend else left + pw - lw - 6
            ly0 = top + ph - lh - 6 if "lower" in self.legend else top + 4
            cv2.rectangle(img, (lx - 4, ly0), (lx + lw - 2, ly0 + lh), (255, 255, 255), -1)
            cv2.rectangle(img, (lx - 4, ly0), (lx + lw - 2, ly0 + lh), GREY, 1)
            ly = ly0 + 16
        for s in labelled:
            if s.kind == "scatter":
                cv2.circle(img, (lx + 10, ly - 4), 4, s.color, -1, cv2.LINE_AA)
            else:
                cv2.line(img, (lx + 2, ly - 4), (lx + 20, ly - 4), s.color, 2, cv2.LINE_AA)
            cv2.putText(img, s.label, (lx + 26, ly), _FONT, 0.42, BLACK, 1, cv2.LINE_AA)
            ly += 17
        return img

    def save(self, path: str | Path) -> Path:
        """Render and write a PNG; returns the path."""
        return save_png(path, self.render())


def hstack(images: list[np.ndarray]) -> np.ndarray:
    """Images side by side (padded with white to the tallest)."""
    h = max(im.shape[0] for im in images)
    padded = [cv2.copyMakeBorder(im, 0, h - im.shape[0], 0, 0, cv2.BORDER_CONSTANT, value=(255, 255, 255))
              for im in images]
    return np.hstack(padded)


def save_png(path: str | Path, img: np.ndarray) -> Path:
    """Write an image; a path that cannot be written raises BadInputError naming it."""
    return write_image(path, img)
