"""Perception measured against the simulated world's truth (issue: perception, Measure).

    python -m tools.perception.measure_perception [--seed 0] [--n-fit 2000] [--dir data/arrangements/experiment ...]
                                                  [--correction models/correction-paper.yaml]
                                                  [--profile clean|lab] [--effects-seed N] [--vary-effects]

--profile sets camera.sim.profile and sim.profile; --effects-seed the lab effects' seed (distractors,
the mirror offset's and the tilt's direction, paint); --vary-effects renders each arrangement with a
camera of its own, effects seed N + k for the k-th, perceived by a perception of its own (each frame
another lab: other distractors, another offset).

On the start frame of each arrangement (rendered with the world's true geometry, noise from
--seed), segments are matched to the true obstacles by colour and nearest bearing.  Reports

* detection: every obstacle within 4 m with at least half of its angular width unoccluded
  by nearer obstacles must be detected; segments that match no obstacle are false detections
  (a piece of an obstacle cut in two by a nearer one is counted apart, as "split");
* bearing: median |x - x_true| (x_true from the true bearing), fully visible and all;
* distance: d(w) = R / sin(w / 2K) (pta.geometry.distance_at) from the measured w and the corrected w~,
  median relative error for obstacles up to 3 m, fully visible and partly hidden apart;
* y = a w + b on collected single fully visible obstacles (target a in [0.24, 0.29],
  R^2 >= 0.95) and on the fully visible obstacles of the arrangements;
* the three figures of issue 23's goals: recall of the required obstacles, false obstacles per 100
  frames (segments matching no obstacle and pieces of one, both an obstacle the robot would believe in)
  and the median bearing error of the fully visible ones.
"""
from __future__ import annotations

import argparse
import glob
import sys
from dataclasses import dataclass, field

import numpy as np

from robot.config import load_config, project_path, with_overrides
from pta.correct import correct
from pta import geometry
from tools.perception.correction_fit import SPLIT_Y
from tools.perception.matching import collect, fit_all, linfit, match, truth_of

DETECT_RANGE_M = 4.0
DIST_RANGE_M = 3.0
VISIBLE_FULL = 0.98        # unoccluded fraction counted as "fully visible"


@dataclass
class Tally:
    """Per-obstacle rows over all arrangements (numpy arrays after :meth:`arrays`)."""

    rows: list = field(default_factory=list)     # (arr, d, vis, detected, dx, w, wt, y, h, x_true)
    required: int = 0
    missed: list = field(default_factory=list)   # (arrangement, colour, d, vis)
    extra: list = field(default_factory=list)    # (arrangement, colour, x) matching no obstacle
    split: int = 0
    frames: int = 0


def measure_arrangement(name, arr, cam, perception, rng, tally: Tally, radius: float, pan_w: int) -> None:
    """Render one start frame, match, and add its obstacles to the tally."""
    pose = arr.robot
    raw = cam.render(arr.obstacles, pose, rng)
    segs, corr = perception.perceive(raw, name)
    tally.frames += 1
    dx = np.array([o.x - pose.x for o in arr.obstacles])
    dy = np.array([o.y - pose.y for o in arr.obstacles])
    d = np.hypot(dx, dy)
    b = np.arctan2(dy, dx)
    vis = geometry.unoccluded_fraction(d, b, radius)
    truth = [truth_of(float(a), float(c), pose.theta_deg, o.color, radius, pan_w)
             for o, a, c in zip(arr.obstacles, dx, dy)]
    pairs, miss, extra = match(segs, truth, pan_w)
    seg_of = dict(pairs)
    for t, o in enumerate(arr.obstacles):
        need = d[t] <= DETECT_RANGE_M and vis[t] >= 0.5
        tally.required += int(need)
        if t in seg_of:
            s = segs[seg_of[t]]
            ex = geometry.wrap_x_one(s["x"] - truth[t][1], pan_w)
            tally.rows.append((d[t], vis[t], 1, abs(ex), s["w"], corr[seg_of[t], 0], s["y"], s["h"]))
        else:
            tally.rows.append((d[t], vis[t], 0, np.nan, np.nan, np.nan, np.nan, np.nan))
            if need:
                tally.missed.append((name, o.color, float(d[t]), float(vis[t])))
    for s_idx in extra:
        s = segs[s_idx]
        # inside the angular extent of an obstacle of its colour: a piece of a split obstacle
        inside = any(col == s["color"] and abs(geometry.wrap_x_one(s["x"] - xt, pan_w)) <= half + 4
                     for col, xt, half in truth)
        if inside:
            tally.split += 1
        else:
            tally.extra.append((name, str(s["color"]), float(s["x"])))


def _median(v) -> float:
    v = np.asarray(v, float)
    v = v[np.isfinite(v)]
    return float(np.median(v)) if v.size else float("nan")


@dataclass
class Measured:
    """The tally's rows as arrays (n,) with the masks and distance errors the report uses."""

    d: np.ndarray       # true centre distance [m]
    vis: np.ndarray     # unoccluded fraction of the angular extent
    det: np.ndarray     # detected (bool)
    ex: np.ndarray      # |x - x_true| [px] (NaN if not detected)
    w: np.ndarray       # measured segment width [px]
    wt: np.ndarray      # corrected width w~ [px]
    y: np.ndarray       # top row [px]
    h: np.ndarray       # segment height [px]
    radius: float
    pan_w: int

    @classmethod
    def of(cls, tally: Tally, radius: float, pan_w: int) -> "Measured":
        d, vis, det, ex, w, wt, y, h = np.array(tally.rows, float).reshape(-1, 8).T
        return cls(d, vis, det > 0, ex, w, wt, y, h, radius, pan_w)

    def dist(self, w: np.ndarray) -> np.ndarray:
        """d(w) = R / sin(w / 2K), m (pta.geometry.distance_at)."""
        return geometry.distance_at(w, self.radius, self.pan_w)

    def rel(self, w: np.ndarray) -> np.ndarray:
        """|d(w) - d| / d."""
        return np.abs(self.dist(w) - self.d) / self.d

    @property
    def full(self) -> np.ndarray:
        return self.vis >= VISIBLE_FULL

    @property
    def part(self) -> np.ndarray:
        return (self.vis < VISIBLE_FULL) & (self.vis >= 0.5)

    @property
    def near3(self) -> np.ndarray:
        return self.d <= DIST_RANGE_M


def arrangement_rows(m: Measured, tally: Tally) -> list[tuple[str, str, str]]:
    """(measure, value, target) rows of the arrangements' start frames."""
    d, vis, det, ex, w, wt, y = m.d, m.vis, m.det, m.ex, m.w, m.wt, m.y
    full, part, near3 = m.full, m.part, m.near3
    rel_w, rel_t = m.rel(w), m.rel(wt)
    n_det_req = tally.required - len(tally.missed)
    required = (d <= DETECT_RANGE_M) & (vis >= 0.5)
    n_frames = max(tally.frames, 1)
    rows = [
        ("recall: required obstacles detected", f"{100 * n_det_req / max(tally.required, 1):.1f} %", ">= 98 %"),
        ("false obstacles per 100 frames (none + pieces)",
         f"{100 * (len(tally.extra) + tally.split) / n_frames:.1f}", "<= 1"),
        ("detection: obstacles <= 4 m, >= 50 % unoccluded, detected",
         f"{n_det_req}/{tally.required}", "all"),
        ("  detected among the more hidden / farther ones",
         f"{int(det[~required].sum())}/{int((~required).sum())}", "-"),
        ("false detections (segments matching no obstacle)", f"{len(tally.extra)}", "0"),
        ("split pieces (second segment inside an obstacle)", f"{tally.split}", "-"),
        ("bearing: median |x - x_true|, fully visible [px]", f"{_median(ex[det & full]):.2f}", "<= 3"),
        ("bearing: median |x - x_true|, all detected [px]", f"{_median(ex[det]):.2f}", "<= 3"),
        ("  95th percentile, fully visible [px]",
         f"{np.nanpercentile(ex[det & full], 95):.2f}" if (det & full).any() else "nan", "-"),
        ("distance d(w) <= 3 m, fully visible: median rel. error, w",
         f"{100 * _median(rel_w[det & full & near3]):.1f} % (n={int((det & full & near3).sum())})", "<= 10 %"),
        ("distance d(w) <= 3 m, fully visible: median rel. error, w~",
         f"{100 * _median(rel_t[det & full & near3]):.1f} %", "<= 10 %"),
        ("distance d(w) <= 3 m, partly hidden: median rel. error, w",
         f"{100 * _median(rel_w[det & part & near3]):.1f} % (n={int((det & part & near3).sum())})", "-"),
        ("distance d(w) <= 3 m, partly hidden: median rel. error, w~",
         f"{100 * _median(rel_t[det & part & near3]):.1f} %", "<= 10 %"),
        ("distance d(w) <= 3 m, all detected: median rel. error, w~",
         f"{100 * _median(rel_t[det & near3]):.1f} % (n={int((det & near3).sum())})", "<= 10 %"),
        ("  partly hidden placed > 10 % too far, w / w~",
         f"{int((det & part & near3 & (m.dist(w) > 1.1 * d)).sum())} / "
         f"{int((det & part & near3 & (m.dist(wt) > 1.1 * d)).sum())}", "-"),
    ]
    sel = det & full
    if sel.sum() >= 3:
        (a, b), r2 = linfit([w[sel]], y[sel])
        rows.append(("y = a w + b, fully visible obstacles of the arrangements", f"{a:.3f}, {b:.1f}, R2 {r2:.3f}",
                     "a .24-.29"))
    return rows


def collected_rows(m: Measured, c, split_y: float) -> list[tuple[str, str, str]]:
    """Rows of the y = a w + b fit on collected single obstacles ``c`` (tools.perception.matching
    .Collected), and of the arrangements' distances with the correction models refit on them."""
    det, full, part, near3 = m.det, m.full, m.part, m.near3
    (a, b), r2 = linfit([c.w], c.y)
    ok = 0.24 <= a <= 0.29 and r2 >= 0.95
    rows = [(f"y = a w + b, {len(c.w)} collected single obstacles", f"{a:.3f}, {b:.1f}, R2 {r2:.3f}",
             "a .24-.29 R2.95"),
            ("  within target", "yes" if ok else "NO", "")]
    # the same correction with its models refitted on the collected segments (fit_correction)
    fits = fit_all(c, split_y)
    if all(np.all(np.isfinite(fits[k][0])) for k in ("far", "near")):
        wr, _ = correct(m.w, m.h, m.y, tuple(fits["far"][0]), tuple(fits["near"][0]), tuple(fits["y_from_w"][0]),
                        split_y)
        rel_r = m.rel(wr)
        rows.append(("with correction models refit on those segments (bbox y, h):", "", ""))
        rows.append(("  distance <= 3 m, fully visible: median rel. error, w~",
                     f"{100 * _median(rel_r[det & full & near3]):.1f} %", "<= 10 %"))
        rows.append(("  distance <= 3 m, partly hidden: median rel. error, w~",
                     f"{100 * _median(rel_r[det & part & near3]):.1f} %", "<= 10 %"))
        rows.append(("  partly hidden placed > 10 % too far, w~",
                     f"{int((det & part & near3 & (m.dist(wr) > 1.1 * m.d)).sum())}", "-"))
    return rows


def print_report(rows: list[tuple[str, str, str]], tally: Tally) -> None:
    print(f"{'measure':58s} {'value':>14s} {'target':>12s}")
    for name, val, tgt in rows:
        print(f"{name:58s} {val:>14s} {tgt:>12s}")
    for name, col, dd, vv in tally.missed:
        print(f"missed: {name} {col} at {dd:.2f} m, {100 * vv:.0f} % unoccluded")
    for name, col, xx in tally.extra:
        print(f"false detection: {name} {col} segment at x = {xx:.1f}")


def main(argv: list[str] | None = None) -> int:
    from robot.errors import BadInputError, report_error

    try:
        return _main(argv)
    except BadInputError as err:
        return report_error("measure_perception", err)


def _main(argv: list[str] | None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.perception.measure_perception",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=None)
    ap.add_argument("--dir", nargs="+", default=["data/arrangements/experiment"],
                    help="folder(s) of arrangement YAML files")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--n-fit", type=int, default=2000, help="single obstacles collected for the y = a w + b fit")
    ap.add_argument("--correction", default=None, metavar="FILE",
                    help="correction-model file for w~ (default: the config's correction.model)")
    ap.add_argument("--profile", choices=("clean", "lab"), default=None,
                    help="camera.sim.profile and sim.profile (default: the config's)")
    ap.add_argument("--effects-seed", type=int, default=None, help="camera.sim.effects.seed (default: the config's)")
    ap.add_argument("--vary-effects", action="store_true",
                    help="a camera and perception of their own for each arrangement, effects seed + k")
    args = ap.parse_args(argv)

    from robot.perception import Perception
    from robot.sim.omnicam import OmniCamera
    from robot.sim.arrangement import load_arrangement

    overrides: dict = {"correction": {"model": args.correction}} if args.correction else {}
    sim_cam: dict = {}
    if args.profile:
        sim_cam["profile"] = args.profile
        overrides["sim"] = {"profile": args.profile}
    if args.effects_seed is not None:
        sim_cam["effects"] = {"seed": args.effects_seed}
    if sim_cam:
        overrides["camera"] = {"sim": sim_cam}
    cfg = load_config(args.config, overrides or None, {"correction.model": "--correction"})
    rng = np.random.default_rng(args.seed)
    radius = cfg.world.obstacle_diameter_m / 2
    pan_w = cfg.perception.pan_w
    cam = OmniCamera.from_config(cfg)
    perception = Perception(cfg)
    paths = [p for d in args.dir for p in sorted(glob.glob(str(project_path(d) / "*.yaml")))]
    if not paths:
        print(f"no arrangements in {' '.join(args.dir)}", file=sys.stderr)
        return 2
    tally = Tally()
    seed0 = cfg.camera.sim.effects.seed
    for k, p in enumerate(paths):
        arr = load_arrangement(p, cfg.world)
        if args.vary_effects:
            c = with_overrides(cfg, {"camera": {"sim": {"effects": {"seed": seed0 + k}}}})
            cam, perception = OmniCamera.from_config(c), Perception(c, perception.correction)
        measure_arrangement(arr.name, arr, cam, perception, rng, tally, radius, pan_w)

    m = Measured.of(tally, radius, pan_w)
    print(f"{len(paths)} arrangements, {len(m.d)} obstacles, seed {args.seed}, correction {cfg.correction.model}, "
          f"profile {cfg.camera.sim.profile}, effects seed {seed0}{' + k' if args.vary_effects else ''}")
    rows = arrangement_rows(m, tally)
    if args.n_fit > 0:
        rows += collected_rows(m, collect(cfg, args.n_fit, rng), SPLIT_Y)
    print_report(rows, tally)
    return 0

if __name__ == "__main__":
    sys.exit(main())
