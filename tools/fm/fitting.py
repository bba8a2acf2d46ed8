"""Fitting both visual forward models to a dataset and printing them beside the paper's
(used by the command lines tools/fm/fit_fm.py and tools/fm/make_models.py)."""
from __future__ import annotations

import datetime as _dt
import sys
from dataclasses import dataclass

import numpy as np

from pta.forward import GeometricFM, PaperFM
from pta.forward_fit import fit_geometric, fit_paper
from robot.datasets.fm import learning_examples, observed_segments

PAPER = PaperFM()


@dataclass(frozen=True)
class FitResult:
    """Both fits of one dataset (see :func:`fit_dataset`)."""

    paper: PaperFM
    paper_stats: dict
    geometric: GeometricFM
    geometric_stats: dict
    wy_lin: tuple[float, float, float, float]   # y = a1 w + b1 and w = a2 y + b2 of the data
    n_examples: int
    examples: tuple                             # (s, m, ds) as robot.datasets.fm.learning_examples


def fit_dataset(dataset, radius_m: float) -> FitResult:
    """Fit the paper's forms and the geometric model to a loaded dataset (ValueError if it cannot)."""
    s, m, ds = learning_examples(dataset)
    seg = observed_segments(dataset)
    paper, pstats = fit_paper(s, m, ds, pan_w=dataset.pan_w)
    geo, gstats = fit_geometric(s, m, ds, seg[:, [0, 3]], radius_m=radius_m, pan_w=dataset.pan_w)
    w, y = seg[:, 0], seg[:, 3]
    a1, b1 = np.polyfit(w, y, 1)
    a2, b2 = np.polyfit(y, w, 1)
    pstats |= {"y_from_w": [float(a1), float(b1)], "w_from_y": [float(a2), float(b2)]}
    return FitResult(paper, pstats, geo, gstats, (float(a1), float(b1), float(a2), float(b2)), len(s), (s, m, ds))


def provenance(dataset, n: int, what: str) -> dict:
    return {"source": what, "dataset": str(dataset.path), "dataset_meta": dataset.meta,
            "sequences": len(dataset), "date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "n_examples": n}


def print_table(paper: PaperFM, geo, paper_stats: dict, geo_stats: dict, wy_lin: tuple, out=None) -> None:
    out = out if out is not None else sys.stdout
    print(f"examples: {paper_stats['n_forward']} forward, {paper_stats['n_left']} left, "
          f"{paper_stats['n_right']} right (paper: ca. 6300, 3100, 3600)", file=out)
    print("paper's forms, forward moves: trig(2 pi x / iw) (a y^2 + b y)", file=out)
    print(f"  {'':4s} {'a (fit)':>10s} {'a (paper)':>10s} {'b (fit)':>9s} {'b (paper)':>10s} {'R^2':>6s} {'RMS px':>7s}",
          file=out)
    for name in ("dw", "dx", "dy"):
        (a, b), (pa, pb) = getattr(paper, name), getattr(PAPER, name)
        print(f"  {name:4s} {a:10.5f} {pa:10.5f} {b:9.4f} {pb:10.3f} {paper_stats['r2_' + name]:6.3f} "
              f"{paper_stats['rms_' + name]:7.2f}", file=out)
    for side in ("left", "right"):
        v, p = getattr(paper, side), getattr(PAPER, side)
        sd = paper_stats[side + "_sd"]
        print(f"  {side:5s} (dw, dx, dy) = ({v[0]:+.2f}, {v[1]:+.2f}, {v[2]:+.2f})  s.d. ({sd[0]:.2f}, {sd[1]:.2f}, "
              f"{sd[2]:.2f})   paper ({p[0]:+.0f}, {p[1]:+.0f}, {p[2]:+.0f})", file=out)
    for name in ("dw", "dx", "dy"):
        (a, b) = getattr(paper, name)
        if a:
            print(f"  {name}: a y^2 + b y changes sign at y = {-b / a:.1f} (paper {-getattr(PAPER, name)[1] / getattr(PAPER, name)[0]:.1f})",
                  file=out)
    print("geometric model: back-project by w, step, re-project", file=out)
    print(f"  step_m {geo.step_m:.4f} (docs/simulated-world.md: 0.077 for the paper's FM), "
          f"w_offset {geo.w_offset:+.2f} px, "
          f"radius_m {geo.radius_m:.3f}", file=out)
    c0, c1, c2 = geo.y_of_w
    print(f"  Y(w) = {c0:.2f} + {c1:.4f} w {c2:+.3g} w^2 (R^2 {geo_stats['r2_y_of_w']:.3f}, RMS "
          f"{geo_stats['rms_y_of_w']:.2f} px, {geo_stats['n_segments']} segments)", file=out)
    print("  forward R^2 / RMS px: " + ", ".join(f"{n} {geo_stats['r2_' + n]:.3f} / {geo_stats['rms_' + n]:.2f}"
                                                for n in ("dw", "dx", "dy")), file=out)
    if "warning" in geo_stats:
        print(f"  warning: {geo_stats['warning']}", file=out)
    a1, b1, a2, b2 = wy_lin
    print(f"linear w-y relation of the data (correction step): y = {a1:.3f} w {b1:+.1f} (paper 0.265 w + 87.0), "
          f"w = {a2:.2f} y {b2:+.1f} (paper 3.68 y - 318.2)", file=out)
