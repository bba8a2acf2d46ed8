"""The paper's Fig. 5 as PNG: forward-move data and fitted forward models over (x, y).

* ``fig5-surfaces.png``: for dw, dx and dy of forward moves, heat maps over the
  panorama position (x across, y down as in the panorama): the data (mean per bin), the
  fitted paper forms and the fitted geometric model (evaluated with w = Y^-1(y)).
  One diverging colour scale per row (blue < 0 < red).
* ``fig5-slices.png``: the same as scatter slices with the fitted curves: dx against x
  for two bands of y, and dy and dw against y for obstacles ahead (|x| < 100 px).
"""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from pta.forward import ForwardModel, GeometricFM
from pta.moves import Move
from tools.plot import BLACK, BLUE, GREEN, GREY, RED, Figure, hstack

_FONT = cv2.FONT_HERSHEY_SIMPLEX

COMPONENTS = ("dw", "dx", "dy")


def save_png(path: str | Path, img: np.ndarray) -> Path:
    """Write a PNG at the strongest zlib level (the committed docs/fig5-*.png stay about half
    the size of cv2's default); BadInputError naming the path when it cannot be written."""
    from robot.errors import BadInputError

    path = Path(path)
    ok, buf = cv2.imencode(".png", img, [cv2.IMWRITE_PNG_COMPRESSION, 9])
    try:
        if not ok:
            raise OSError("encoding failed")
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(buf.tobytes())
    except OSError as err:
        raise BadInputError(f"{path}: cannot write the image ({err})") from err
    return path


def diverging(v: np.ndarray, vmax: float) -> np.ndarray:
    """Values -> BGR uint8: blue (-vmax) .. white (0) .. red (+vmax); NaN -> light grey."""
    t = np.clip(np.nan_to_num(v / max(vmax, 1e-9)), -1, 1)[..., None]
    blue, red, white = np.array([200.0, 60, 20]), np.array([30.0, 30, 210]), np.array([255.0, 255, 255])
    img = np.where(t < 0, white + (blue - white) * -t, white + (red - white) * t)
    img[np.isnan(v)] = (225, 225, 225)
    return img.astype(np.uint8)


def heatmap(values: np.ndarray, x_edges: np.ndarray, y_edges: np.ndarray, vmax: float, title: str,
            width: int = 420, height: int = 250) -> np.ndarray:
    """One panel: values (ny, nx) over bins; x across, y downwards; axes ticks and a title."""
    left, right, top, bottom = 48, 12, 26, 34
    pw, ph = width - left - right, height - top - bottom
    img = np.full((height, width, 3), 255, np.uint8)
    img[top:top + ph, left:left + pw] = cv2.resize(diverging(values, vmax), (pw, ph),
                                                     interpolation=cv2.INTER_NEAREST)
    cv2.rectangle(img, (left, top), (left + pw, top + ph), BLACK, 1)
    half = int(x_edges[-1])                      # 785 for the 1571 px panorama
    for xv in (-half, -(half // 2), 0, half // 2, half):
        u = int(round(left + (xv - x_edges[0]) / (x_edges[-1] - x_edges[0]) * pw))
        cv2.line(img, (u, top + ph), (u, top + ph + 4), BLACK, 1)
        (tw, _), _ = cv2.getTextSize(str(xv), _FONT, 0.35, 1)
        cv2.putText(img, str(xv), (u - tw // 2, top + ph + 16), _FONT, 0.35, BLACK, 1, cv2.LINE_AA)
    y0, y1 = y_edges[0], y_edges[-1]
    for yv in np.arange(np.ceil(y0 / 10) * 10, y1 + 1e-9, 10):
        v = int(round(top + (yv - y0) / (y1 - y0) * ph))
        cv2.line(img, (left - 4, v), (left, v), BLACK, 1)
        cv2.putText(img, f"{yv:.0f}", (left - 30, v + 4), _FONT, 0.35, BLACK, 1, cv2.LINE_AA)
    cv2.putText(img, title, (left, 18), _FONT, 0.45, BLACK, 1, cv2.LINE_AA)
    cv2.putText(img, "x [px]", (left + pw // 2 - 18, height - 4), _FONT, 0.38, BLACK, 1, cv2.LINE_AA)
    cv2.putText(img, "y", (6, top + ph // 2), _FONT, 0.4, BLACK, 1, cv2.LINE_AA)
    return img


def colorbar(vmax: float, label: str, height: int = 250) -> np.ndarray:
    img = np.full((height, 80, 3), 255, np.uint8)
    top, bottom = 26, 34
    ph = height - top - bottom
    vals = np.linspace(vmax, -vmax, ph)[:, None].repeat(14, 1)
    img[top:top + ph, 8:22] = diverging(vals, vmax)
    cv2.rectangle(img, (8, top), (22, top + ph), BLACK, 1)
    for v, row in ((vmax, top), (0.0, top + ph // 2), (-vmax, top + ph)):
        cv2.putText(img, f"{v:+.1f}" if v else "0", (26, row + 4), _FONT, 0.35, BLACK, 1, cv2.LINE_AA)
    cv2.putText(img, label, (8, 18), _FONT, 0.4, BLACK, 1, cv2.LINE_AA)
    return img


def binned_mean(x, y, v, x_edges, y_edges, min_count: int = 2) -> np.ndarray:
    """Mean of v per (y, x) bin, (ny, nx); NaN where fewer than min_count points."""
    ix = np.clip(np.digitize(x, x_edges) - 1, 0, len(x_edges) - 2)
    iy = np.digitize(y, y_edges) - 1
    ok = (iy >= 0) & (iy < len(y_edges) - 1)
    shape = (len(y_edges) - 1, len(x_edges) - 1)
    s = np.zeros(shape)
    n = np.zeros(shape)
    np.add.at(s, (iy[ok], ix[ok]), v[ok])
    np.add.at(n, (iy[ok], ix[ok]), 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n >= min_count, s / n, np.nan)


def w_of_y(geo: GeometricFM, y: np.ndarray) -> np.ndarray:
    """Inverse of the geometric model's Y(w) (monotone), by interpolation."""
    ws = np.linspace(0.0, 400.0, 4001)
    return np.interp(y, geo.y_rel(ws), ws)


def model_surface(model: ForwardModel, xc: np.ndarray, yc: np.ndarray, geo: GeometricFM | None) -> np.ndarray:
    """Forward-move ds of ``model`` on the grid of bin centres: (ny, nx, 3)."""
    xx, yy = np.meshgrid(xc, yc)
    ref = model.params if isinstance(model.params, GeometricFM) else geo
    ww = w_of_y(ref, yy) if ref is not None else np.full_like(yy, 60.0)
    s = np.stack([ww, xx, yy], -1).reshape(-1, 1, 3)
    return model.delta(s, np.full(len(s), Move.FORWARD))[:, 0, :].reshape(yy.shape + (3,))


def fig5(s: np.ndarray, m: np.ndarray, ds: np.ndarray, models: list[tuple[str, ForwardModel]],
         out_dir: str | Path, pan_w: int) -> list[Path]:
    """Write fig5-surfaces.png and fig5-slices.png into ``out_dir``; returns the paths.

    s, ds : (n, 3) states and deltas (w, x, y) px; m : (n,) moves; pan_w : panorama width, px.
    """
    out_dir = Path(out_dir)
    fwd = m == Move.FORWARD
    sf, dsf = s[fwd], ds[fwd]
    y_lo, y_hi = np.floor(np.percentile(sf[:, 2], 0.5)), np.ceil(np.percentile(sf[:, 2], 99.5))
    x_edges = np.linspace(-pan_w / 2, pan_w / 2, 33)
    y_edges = np.arange(y_lo, y_hi + 2, 2.0)
    xc, yc = (x_edges[:-1] + x_edges[1:]) / 2, (y_edges[:-1] + y_edges[1:]) / 2
    geo = next((mm.params for _, mm in models if isinstance(mm.params, GeometricFM)), None)
    rows = []
    surfaces = [model_surface(mm, xc, yc, geo) for _, mm in models]
    for j, name in enumerate(COMPONENTS):
        data = binned_mean(sf[:, 1], sf[:, 2], dsf[:, j], x_edges, y_edges)
        vmax = float(np.nanpercentile(np.abs(data), 98)) if np.isfinite(data).any() else 1.0
        panels = [heatmap(data, x_edges, y_edges, vmax, f"{name} forward: data (bin means)")]
        panels += [heatmap(surf[..., j], x_edges, y_edges, vmax, f"{name}: {label}")
                   for (label, _), surf in zip(models, surfaces)]
        rows.append(hstack(panels + [colorbar(vmax, f"{name} px")]))
    width = max(r.shape[1] for r in rows)
    rows = [cv2.copyMakeBorder(r, 0, 0, 0, width - r.shape[1], cv2.BORDER_CONSTANT, value=(255, 255, 255))
            for r in rows]
    p1 = save_png(out_dir / "fig5-surfaces.png", np.vstack(rows))

    colors = (RED, BLUE, GREEN, BLACK)
    figs = []
    xs = np.linspace(-pan_w / 2, pan_w / 2, 400)
    for band in ((98, 104), (118, 126)):
        sel = (sf[:, 2] >= band[0]) & (sf[:, 2] < band[1])
        f = Figure(title=f"dx, forward moves, {band[0]} <= y < {band[1]}", xlabel="x [px]", ylabel="dx [px]",
                   legend="upper left")
        f.scatter(sf[sel, 1], dsf[sel, 1], color=GREY, label="data", size=1)
        yb = np.full_like(xs, np.mean(band))
        for (label, mm), c in zip(models, colors):
            ref = mm.params if isinstance(mm.params, GeometricFM) else geo
            ww = w_of_y(ref, yb) if ref is not None else np.full_like(yb, 60.0)
            pred = mm.delta(np.stack([ww, xs, yb], -1)[:, None, :], np.zeros(len(xs), int))[:, 0, 1]
            f.line(xs, pred, color=c, label=label)
        figs.append(f.render())
    ahead = np.abs(sf[:, 1]) < 100
    ys = np.linspace(y_lo, y_hi, 200)
    for j, name in ((2, "dy"), (0, "dw")):
        f = Figure(title=f"{name}, forward moves, obstacle ahead (|x| < 100)", xlabel="y [px]",
                   ylabel=f"{name} [px]", legend="upper left")
        f.scatter(sf[ahead, 2], dsf[ahead, j], color=GREY, label="data", size=1)
        for (label, mm), c in zip(models, colors):
            ref = mm.params if isinstance(mm.params, GeometricFM) else geo
            ww = w_of_y(ref, ys) if ref is not None else np.full_like(ys, 60.0)
            pred = mm.delta(np.stack([ww, np.zeros_like(ys), ys], -1)[:, None, :], np.zeros(len(ys), int))
            f.line(ys, pred[:, 0, j], color=c, label=label)
        f.line([y_lo, y_hi], [0, 0], color=GREY, size=1)
        figs.append(f.render())
    p2 = save_png(out_dir / "fig5-slices.png", np.vstack([hstack(figs[:2]), hstack(figs[2:])]))
    return [p1, p2]
