"""Fitting the visual forward models to learning examples (paper Sect. 3.2.1).

A learning example is [(s_t, m_t) -> ds] with ds = s_{t+1} - s_t (dx wrapped), as
``robot.datasets.fm.learning_examples`` returns them.  Both fits are ordinary least squares:

* :func:`fit_paper`: the paper's nine coefficients -- for each forward component the
  pair (a, b) of trig(2 pi x / iw)(a y^2 + b y), linear in (a, b); for each rotation the
  mean (dw, dx, dy).
* :func:`fit_geometric`: the range-correct model -- Y(w) = c0 + c1 w + c2 w^2 from all
  observed (w, y) pairs, the rotations as above, and the executed step s and width
  offset w0 by non-linear least squares on the dw and dx residuals of forward moves.
"""
from __future__ import annotations

import numpy as np

from pta.forward import PAN_W, ForwardModel, GeometricFM, PaperFM
from pta.moves import Move

COMPONENTS = ("dw", "dx", "dy")


def _r2(target: np.ndarray, pred: np.ndarray) -> float:
    ss = float(np.sum((target - target.mean()) ** 2)) if target.size else 0.0
    return float("nan") if ss == 0.0 else 1.0 - float(np.sum((target - pred) ** 2)) / ss


def _rms(r: np.ndarray) -> float:
    return float(np.sqrt(np.mean(r ** 2))) if r.size else float("nan")


def _check(s, m, ds):
    s = np.asarray(s, np.float64)
    m = np.asarray(m)
    ds = np.asarray(ds, np.float64)
    if s.ndim != 2 or s.shape[1] != 3 or ds.shape != s.shape or m.shape != (len(s),):
        raise ValueError(f"expected s (N, 3), m (N,), ds (N, 3); got {s.shape}, {m.shape}, {ds.shape}")
    ok = np.isfinite(s).all(1) & np.isfinite(ds).all(1)
    return s[ok], m[ok].astype(np.intp), ds[ok]


def rotation_means(m: np.ndarray, ds: np.ndarray) -> dict:
    """Mean (dw, dx, dy) of left and right turns (paper: (0, +60, 0) and (0, -60, 0))."""
    out = {}
    for name, move in (("left", Move.LEFT), ("right", Move.RIGHT)):
        sel = ds[m == move]
        if len(sel) == 0:
            raise ValueError(f"no {name}-turn examples to fit the rotation")
        out[name] = tuple(float(v) for v in sel.mean(0))
        out[name + "_sd"] = tuple(float(v) for v in sel.std(0))
    return out


def _move_counts(m: np.ndarray) -> dict:
    return {f"n_{mv.name.lower()}": int(np.sum(m == mv)) for mv in Move}


def component_stats(model: ForwardModel, s: np.ndarray, m: np.ndarray, ds: np.ndarray) -> dict:
    """R^2 and RMS residual (px) of each forward component of ``model`` on forward examples."""
    fwd = m == Move.FORWARD
    pred = model.delta(s[fwd][:, None, :], np.zeros(int(fwd.sum()), np.intp))[:, 0, :]
    out = {}
    for j, name in enumerate(COMPONENTS):
        out[f"r2_{name}"] = _r2(ds[fwd, j], pred[:, j])
        out[f"rms_{name}"] = _rms(ds[fwd, j] - pred[:, j])
    return out


def fit_paper(s, m, ds, pan_w: int = PAN_W) -> tuple[PaperFM, dict]:
    """Least-squares fit of the paper's forms (paper Sect. 3.2.1).

    s : (N, 3) (w, x, y) px at t; m : (N,) Move values; ds : (N, 3) px.  Rows with NaN are dropped.
    Returns (PaperFM, stats) with stats = move counts, R^2 and RMS per forward component,
    the s.d. of the rotation deltas.
    """
    s, m, ds = _check(s, m, ds)
    fwd = m == Move.FORWARD
    if fwd.sum() < 2:
        raise ValueError("need at least two forward examples to fit the forward forms")
    x, y = s[fwd, 1], s[fwd, 2]
    g = 2.0 * np.pi * x / pan_w
    trig = {"dw": np.cos(g), "dx": np.sin(g), "dy": np.cos(g)}  # Eqs. 2-3: dx goes with sin
    coef = {}
    for j, name in enumerate(COMPONENTS):
        a = np.column_stack([trig[name] * y ** 2, trig[name] * y])
        c, *_ = np.linalg.lstsq(a, ds[fwd, j], rcond=None)
        coef[name] = (float(c[0]), float(c[1]))
    rot = rotation_means(m, ds)
    params = PaperFM(dw=coef["dw"], dx=coef["dx"], dy=coef["dy"], left=rot["left"], right=rot["right"],
                     pan_w=pan_w)
    stats = _move_counts(m) | component_stats(ForwardModel(params), s, m, ds)
    stats |= {"left_sd": list(rot["left_sd"]), "right_sd": list(rot["right_sd"])}
    return params, stats


def fit_y_of_w(wy: np.ndarray) -> tuple[tuple[float, float, float], dict]:
    """Y(w) = c0 + c1 w + c2 w^2 from observed (w, y) pairs (N, 2); linear if the quadratic
    would fall at w = 0 (c1 < 0).  Returns (c0, c1, c2) and {r2_y_of_w, rms_y_of_w, n_segments}."""
    wy = np.asarray(wy, np.float64)
    wy = wy[np.isfinite(wy).all(1)]
    if len(wy) < 3:
        raise ValueError("need at least three observed segments to fit y(w)")
    w, y = wy[:, 0], wy[:, 1]
    c, *_ = np.linalg.lstsq(np.column_stack([np.ones_like(w), w, w ** 2]), y, rcond=None)
    if c[1] < 0:
        c1, *_ = np.linalg.lstsq(np.column_stack([np.ones_like(w), w]), y, rcond=None)
        c = np.array([c1[0], c1[1], 0.0])
    if c[1] < 0:
        raise ValueError(f"y does not grow with w in the data (slope {c[1]:.3g}): no monotone y(w)")
    coef = (float(c[0]), float(c[1]), float(c[2]))
    pred = GeometricFM(y_of_w=coef).y_rel(w)
    return coef, {"r2_y_of_w": _r2(y, pred), "rms_y_of_w": _rms(y - pred), "n_segments": int(len(w))}


def _geo_residuals(p: np.ndarray, s: np.ndarray, ds: np.ndarray, radius_m: float, pan_w: int) -> np.ndarray:
    """dw and dx residuals (2N,) px of forward examples for p = (step_m, w_offset)."""
    fm = GeometricFM(radius_m=radius_m, step_m=float(p[0]), w_offset=float(p[1]), pan_w=pan_w)
    pred = fm.forward_delta(s[:, 0], s[:, 1], s[:, 2])
    return np.concatenate([pred[:, 0] - ds[:, 0], pred[:, 1] - ds[:, 1]])


def levenberg_marquardt(fun, p0: np.ndarray, lo: np.ndarray, hi: np.ndarray, iters: int = 100,
                         rel_step: float = 1e-6) -> tuple[np.ndarray, float]:
    """Minimise sum(fun(p)^2) within the box [lo, hi] (numeric Jacobian by central differences)."""
    p = np.clip(np.asarray(p0, np.float64), lo, hi)
    r = fun(p)
    cost = float(r @ r)
    lam = 1e-3
    for _ in range(iters):
        jac = np.empty((len(r), len(p)))
        for j in range(len(p)):
            h = rel_step * max(1.0, abs(p[j]))
            e = np.zeros_like(p)
            e[j] = h
            jac[:, j] = (fun(p + e) - fun(p - e)) / (2 * h)
        jtj, jtr = jac.T @ jac, jac.T @ r
        improved = False
        while lam < 1e12:
            step = np.linalg.solve(jtj + lam * np.diag(np.diag(jtj) + 1e-12), -jtr)
            p_new = np.clip(p + step, lo, hi)
            r_new = fun(p_new)
            c_new = float(r_new @ r_new)
            if c_new < cost:
                improved = True
                converged = cost - c_new <= 1e-12 * max(cost, 1e-300)
                p, r, cost, lam = p_new, r_new, c_new, max(lam / 10.0, 1e-12)
                break
            lam *= 10.0
        if not improved or converged:
            break
    return p, cost


def fit_geometric(s, m, ds, wy, radius_m: float = 0.20, pan_w: int = PAN_W,
                  step_range: tuple[float, float] = (0.0, 0.5),
                  w0_range: tuple[float, float] = (-10.0, 15.0)) -> tuple[GeometricFM, dict]:
    """Fit the geometric FM.

    s, m, ds : learning examples as for :func:`fit_paper`; wy : (M, 2) observed (w, y) pairs
    (every segment seen, moved or not) for Y(w).  radius_m : the obstacles' true radius, m.
    The executed step s (m, within step_range) and the width offset w0 (px, within
    w0_range) minimise the squared dw and dx residuals of forward moves: Levenberg-Marquardt
    started from the best point of a coarse grid (s and w0 trade off along a narrow valley).
    Returns (GeometricFM, stats) with stats as :func:`fit_paper` plus the y(w) fit and the cost.
    """
    s, m, ds = _check(s, m, ds)
    fwd = m == Move.FORWARD
    if fwd.sum() < 2:
        raise ValueError("need at least two forward examples to fit the forward step")
    y_of_w, ystats = fit_y_of_w(wy)
    sf, dsf = s[fwd], ds[fwd]

    def fun(p):
        return _geo_residuals(p, sf, dsf, radius_m, pan_w)

    lo, hi = np.array([step_range[0], w0_range[0]]), np.array([step_range[1], w0_range[1]])
    grid = [(a, b) for a in np.linspace(lo[0], hi[0], 11)[1:] for b in np.linspace(lo[1], hi[1], 6)]
    p0 = min(grid, key=lambda p: float(np.sum(fun(np.array(p)) ** 2)))
    p, cost = levenberg_marquardt(fun, np.array(p0), lo, hi)
    best = (float(p[0]), float(p[1]), cost)
    rot = rotation_means(m, ds)
    params = GeometricFM(radius_m=radius_m, step_m=best[0], w_offset=best[1], y_of_w=y_of_w,
                         left=rot["left"], right=rot["right"], pan_w=pan_w)
    stats = _move_counts(m) | component_stats(ForwardModel(params), s, m, ds) | ystats
    stats |= {"left_sd": list(rot["left_sd"]), "right_sd": list(rot["right_sd"]),
              "rms_dw_dx": float(np.sqrt(best[2] / (2 * len(sf))))}
    at_edge = [name for name, v, (lo, hi) in (("step_m", best[0], step_range), ("w_offset", best[1], w0_range))
               if np.isclose(v, lo) or np.isclose(v, hi)]
    if at_edge:
        stats["warning"] = f"{', '.join(at_edge)} at the edge of its search range"
    return params, stats
