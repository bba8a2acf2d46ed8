"""`make models`: collect, fit both visual FMs, test them, choose the default, write models/.

    python -m tools.make_models [--config F] [--seed N] [--sequences N]
                                [--dataset DIR | --out DIR] [--out-models DIR] [--plots DIR]

1. Data: a fresh simulated FM collection (robot.collect.collect_fm, the ``collect-fm``
   mode) with ``--seed`` into ``--out`` (default runs/models-<seed>/fm), resumed if that
   folder already holds part of it; or, with ``--dataset``, an existing dataset.
2. Fits (tools.fm.fitting.fit_dataset): the paper's forms (nine coefficients) and the
   range-correct geometric model.
3. Tests (tools.fm.evaluation), each model with and without the correction step (the step's
   constants from the config: forward.w_from_y, correction.y_from_w): the paper's 50-step
   test on the dataset, and the range test (an obstacle straight ahead at 2, 3 and 4 m).
4. Choice of the default (:func:`choose`), among the four candidates
   (paper forms | geometric) x (correction off | on):

   a. keep the candidates that pass the range test at every distance: w grows and y does
      not fall at every step until the tactile FM fires, and the number of steps is within
      ``--range-tolerance`` (relative, at least 2 steps) of what the real robot needs;
      if none passes, all stay in (and a warning is printed and recorded);
   b. of those, the candidate whose 50-step errors are lowest in all three components
      (x, y and w) at once; if no candidate is, the one with the lowest sum of errors
      relative to the paper's figures, x / 35.5 + y / 4.75 + w / 17.0.

5. Files, in ``--out-models`` (default models/): fm-paperfit.yaml (the fitted paper
   forms), fm-geometric.yaml (the geometric model) and fm.yaml (the chosen one), each with
   its fit statistics, its 50-step and range results and provenance (dataset, seed, date,
   examples), and ``correction_step``: the chosen setting in fm.yaml, and for a sibling
   the better of its own two by the same rule (robot.modelfiles.fm.forward_model_from_config uses
   it unless the config's forward.correction_step overrides it); fm.yaml also records the
   choice and its rule.  Each also gets a ``tactile`` block, the tactile threshold for our
   camera (:func:`make_tactile`, tools/fm/tactile.py: the width of an obstacle at the
   imagined robot's clearance, forward.tactile_clearance_m, plus its radius), appended so the
   FM's own lines are what they were.  The range test ends at ``--range-contact-w`` (the
   paper's 215 px), not at that threshold, so the FM's choice does not depend on it.
6. The correction model of paper Sect. 2.2.2 for our camera (:func:`make_correction`,
   tools/perception/correction_fit.py): ``--correction-n`` obstacles rendered with a
   Generator from ``--seed``, written to correction.yaml in ``--out-models`` (no date: the
   same seed gives the same file).

It prints one report: the coefficients beside the paper's, the 50-step errors beside the
paper's (x 35.5, y 4.75, w 17.0 px without the correction step; 40.6, 4.16, 16.3 with it),
the range test, and the choice.  Exit 0 on success, 2 on bad input, 1 when the collection
was interrupted (rerun the same command to resume).
"""
from __future__ import annotations

import argparse
import datetime as _dt
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from pta.forward import CorrectionStep, ForwardModel
from tools.fm.evaluation import PAPER_50

COMPONENTS = ("x", "y", "w")
NAMES = {"paper": "paperfit", "geometric": "geometric"}   # kind -> file stem suffix (fm-<suffix>.yaml)
RULE = ("range test passed at every distance (monotone approach to contact, steps within the tolerance of "
        "the real robot's), then the lowest 50-step errors in x, y and w at once; failing that, the lowest "
        "x / 35.5 + y / 4.75 + w / 17.0")


# --------------------------------------------------------------------------- the choice
@dataclass(frozen=True)
class Candidate:
    """One model with one correction setting and its test results.

    name : "paperfit" or "geometric".  fifty : {"x", "y", "w", "n"} mean absolute 50-step
    errors, px.  range : the range test, one :class:`tools.fm.evaluation.RangeResult` per distance.
    """

    name: str
    correction: bool
    fifty: dict
    range: tuple

    @property
    def label(self) -> str:
        return f"{self.name}, correction {'on' if self.correction else 'off'}"


def range_ok(results, tolerance: float = 0.15, min_steps: int = 2) -> bool:
    """The range test passed: at every distance a monotone approach that reaches contact in
    |steps - steps_real| <= max(min_steps, tolerance * steps_real) steps."""
    return bool(results) and all(
        r.monotone and r.steps is not None and abs(r.steps - r.steps_real) <= max(min_steps, tolerance * r.steps_real)
        for r in results)


def _err(c: Candidate, k: str) -> float:
    v = c.fifty.get(k, math.nan)
    return math.inf if v is None or not math.isfinite(v) else float(v)


def relative_error(c: Candidate) -> float:
    """x / 35.5 + y / 4.75 + w / 17.0: the 50-step errors in units of the paper's (no correction)."""
    return sum(_err(c, k) / PAPER_50[False][k] for k in COMPONENTS)


def choose(candidates: list[Candidate], tolerance: float = 0.15, min_steps: int = 2) -> tuple[Candidate, str]:
    """The default model by the documented rule (module docstring, step 4).

    Returns (chosen candidate, one-line reason).  Ties keep the order of ``candidates``.
    """
    if not candidates:
        raise ValueError("no candidate models to choose from")
    passing = [c for c in candidates if range_ok(c.range, tolerance, min_steps)]
    pool = passing or list(candidates)
    why = ("passes the range test" if passing else
           "WARNING: no candidate passes the range test; chosen by the 50-step errors alone")
    if len(passing) == 1:
        return passing[0], "the only candidate that passes the range test"
    best = {k: min(_err(c, k) for c in pool) for k in COMPONENTS}
    for c in pool:
        if all(_err(c, k) <= best[k] for k in COMPONENTS):
            return c, f"{why}; lowest 50-step errors in x, y and w" + (
                f" of the {len(pool)} that pass" if passing else "")
    c = min(pool, key=relative_error)
    return c, (f"{why}; no candidate lowest in all of x, y and w, lowest x/35.5 + y/4.75 + w/17.0 "
               f"({relative_error(c):.3f})")


def model_correction(cands: dict, name: str, tolerance: float = 0.15, min_steps: int = 2) -> bool:
    """The correction setting of model ``name`` by the same rule between its two candidates."""
    return choose([cands[(name, False)], cands[(name, True)]], tolerance, min_steps)[0].correction


# --------------------------------------------------------------------------- records for the files
def _range_record(results) -> dict:
    return {f"{r.distance_m:g} m": {"steps": r.steps, "steps_real": r.steps_real, "monotone": r.monotone,
                                    "first_bad_step": r.first_bad} for r in results}


def _fifty_record(e: dict) -> dict:
    return {k: round(float(e[k]), 4) if math.isfinite(e[k]) else None for k in COMPONENTS} | {"n": int(e["n"])}


def results_record(cands: dict, name: str) -> dict:
    """The 50-step and range results of model ``name`` with and without the correction step."""
    out = {"fifty_step_mae_px": {}, "range_test": {}}
    for corr in (False, True):
        c = cands[(name, corr)]
        key = "with_correction" if corr else "without_correction"
        out["fifty_step_mae_px"][key] = _fifty_record(c.fifty)
        out["range_test"][key] = _range_record(c.range)
    return out


# --------------------------------------------------------------------------- the steps
def collect(cfg, out: Path, sequences: int | None, seed: int, time_scale: float | None):
    """Run (or resume) the simulated collection; returns robot.collect's summary."""
    from robot.collect import collect_fm

    summary = collect_fm(cfg, out, n_sequences=sequences, seed=seed, time_scale=time_scale)
    for line in summary.lines():
        print(line)
    return summary


def evaluate(fit, cfg, dataset, distances, tolerance: float, min_steps: int, out=None, contact_w: float = 215.0):
    """Both tests for the two fitted models and the paper's; returns {(name, corr): Candidate}.

    contact_w : px, where the range test's drive ends (the paper's 215 px by default: fixed, so the
    choice of the FM does not depend on the tactile threshold that is derived from it)."""
    from robot.modelfiles.fm import load_model
    from robot.config import project_path
    from tools.fm.evaluation import report
    from tools.fm.camera import Camera

    paper_ref = ForwardModel(load_model(project_path("models/fm-paper.yaml"))[0])
    models = [("paper's forms, fitted", ForwardModel(fit.paper)),
              ("geometric, fitted", ForwardModel(fit.geometric)),
              ("paper's coefficients (reference)", paper_ref)]
    correction = CorrectionStep(w_from_y=tuple(cfg.forward.w_from_y), y_from_w=tuple(cfg.forward.y_from_w))
    figures = report(models, Camera.from_config(cfg), correction, dataset, distances,
                     step_m=cfg.robot.step_mm / 1000 * cfg.sim.forward_fraction, w_max=contact_w,
                     out=out)
    cands = {}
    for (label, _), name in zip(models[:2], ("paperfit", "geometric")):
        for corr in (False, True):
            cands[(name, corr)] = Candidate(name, corr, figures["fifty_step"][(label, corr)],
                                            tuple(figures["range"][(label, corr)]))
    return cands


def print_choice(cands: dict, chosen: Candidate, reason: str, tolerance: float, min_steps: int, out=None) -> None:
    out = out if out is not None else sys.stdout
    print(f"choice of the default (rule: {RULE}; range tolerance {tolerance:g} x real steps, at least "
          f"{min_steps}):", file=out)
    print(f"  {'candidate':30s} {'range test':>10s} {'x/35.5+y/4.75+w/17':>19s}", file=out)
    for c in cands.values():
        mark = "  <- default" if c is chosen else ""
        print(f"  {c.label:30s} {'pass' if range_ok(c.range, tolerance, min_steps) else 'FAIL':>10s} "
              f"{relative_error(c):19.3f}{mark}", file=out)
    print(f"  default: {chosen.label} -- {reason}", file=out)


def _relative(path: Path) -> str:
    """A path as written into model files: relative to the project root when inside it."""
    from robot.config import DEFAULT_CONFIG

    try:
        return str(Path(path).resolve().relative_to(DEFAULT_CONFIG.parent.resolve()))
    except ValueError:
        return str(path)


def write_models(out_dir: Path, fit, dataset, cands: dict, chosen: Candidate, reason: str, seed, tolerance: float,
                 min_steps: int, tactile: dict | None = None) -> list[Path]:
    """fm-paperfit.yaml, fm-geometric.yaml and fm.yaml (the chosen one) with provenance, and each
    with the ``tactile`` block (:func:`make_tactile`) when given."""
    from robot.modelfiles.fm import save_model

    date = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    base = {"source": "tools.make_models", "dataset": _relative(dataset.path), "seed": seed,
            "dataset_meta": dataset.meta, "sequences": len(dataset), "date": date, "n_examples": fit.n_examples}
    params = {"paperfit": (fit.paper, fit.paper_stats, "the paper's forms (Sect. 3.2.1)"),
              "geometric": (fit.geometric, fit.geometric_stats, "range-correct geometric model (pta/forward.py)")}
    written = []
    for name, (p, stats, what) in params.items():
        fitrec = dict(stats) | results_record(cands, name)
        corr = chosen.correction if name == chosen.name else model_correction(cands, name, tolerance, min_steps)
        written.append(save_model(out_dir / f"fm-{name}.yaml", p, fitrec, base | {"model": name},
                                  header=f"Visual FM, {what}, fitted by tools/make_models.py (make models);\n"
                                         f"correction step {'on' if corr else 'off'} by the same tests.",
                                  correction_step=corr, tactile=tactile))
    p, stats, what = params[chosen.name]
    choice = {"model": chosen.name, "file": f"fm-{chosen.name}.yaml", "correction_step": chosen.correction,
              "reason": reason, "rule": RULE, "range_tolerance": tolerance, "range_min_steps": min_steps,
              "candidates": {c.label: {"range_test_passed": range_ok(c.range, tolerance, min_steps),
                                       "relative_error": round(relative_error(c), 4)} for c in cands.values()}}
    header = (f"The default visual FM, chosen by tools/make_models.py (make models): {what},\n"
              f"correction step {'on' if chosen.correction else 'off'} ({reason}).")
    written.append(save_model(out_dir / "fm.yaml", p, dict(stats) | results_record(cands, chosen.name),
                              base | {"model": chosen.name, "choice": choice}, header=header,
                              correction_step=chosen.correction, tactile=tactile))
    return written


# --------------------------------------------------------------------------- calibrations of our camera
def make_tactile(cfg, fit) -> dict:
    """The tactile threshold for our camera (tools/fm/tactile.py), from the geometric fit's width
    offset (the camera's, whichever FM is chosen); printed beside the paper's 215 px."""
    from tools.fm.tactile import tactile_record

    rec = tactile_record(cfg, fit.geometric.w_offset, fit.geometric.pan_w)
    print(f"tactile threshold: {rec['w']:.2f} px = obstacle centre {rec['distance_m']:g} m away (clearance "
          f"{rec['clearance_m']:g} m + obstacle radius {rec['radius_m']:g} m, w_offset {rec['w_offset']:.3f} px); "
          f"paper 215 px")
    return rec


def make_correction(cfg, out_dir: Path, seed: int, n: int, command: str) -> Path:
    """Fit the correction models of paper Sect. 2.2.2 on our camera (n obstacles, seeded) and write
    ``out_dir``/correction.yaml (tools/perception/correction_fit.py); prints R^2 beside the paper's."""
    from tools.perception.correction_fit import fit_correction_file

    path, model, rec = fit_correction_file(cfg, Path(out_dir) / "correction.yaml", n, seed, command=command)
    for key in ("far", "near", "y_from_w"):
        coef = getattr(model, key)
        on = f", on {model.features}" if key != "y_from_w" else ""
        print(f"correction {key:8s}: {', '.join(f'{v:.4g}' for v in coef)}  R2 {rec[key]['r2']:.3f} "
              f"(paper {rec[key]['paper_r2']:.2f}), n {rec[key]['n']}{on}")
    if model.color_scale:
        print("correction colour factors on w~: " + ", ".join(f"{c} {k:.4f}" for c, k in model.color_scale))
    return path


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m tools.make_models", description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=None)
    ap.add_argument("--seed", type=int, default=0, help="seed of the collection (default 0)")
    ap.add_argument("--sequences", type=int, default=None, help="sequences to collect (default collect_fm.sequences)")
    ap.add_argument("--dataset", default=None, help="use this existing dataset folder, do not collect")
    ap.add_argument("--out", default=None, help="collection folder (default runs/models-<seed>/fm; resumed)")
    ap.add_argument("--time-scale", type=float, default=None, help="sim clock speed-up (default collect_fm.time_scale)")
    ap.add_argument("--out-models", default="models", help="folder for fm.yaml and its siblings (default models)")
    ap.add_argument("--plots", default=None, help="also draw the Fig. 5 PNGs into this folder")
    ap.add_argument("--distances", default="2,3,4", help="range test distances, m (comma-separated)")
    ap.add_argument("--range-tolerance", type=float, default=0.15,
                    help="range test: allowed |steps - real steps| / real steps (at least 2 steps)")
    ap.add_argument("--range-contact-w", type=float, default=215.0,
                    help="range test: contact width, px (default the paper's tactile threshold, 215)")
    ap.add_argument("--correction-n", type=int, default=13000,
                    help="obstacles rendered to fit models/correction.yaml (paper: 13,000; 0 = skip that stage)")
    return ap


def checked_distances(args) -> tuple[float, ...]:
    """The range test distances, m, after checking the options; BadInputError naming the option."""
    from robot.errors import BadInputError

    try:
        distances = tuple(float(v) for v in args.distances.split(","))
    except ValueError as err:
        raise BadInputError(f"--distances: {args.distances!r} is not a comma-separated list of metres") from err
    if not 0.0 <= args.range_tolerance <= 1.0:
        raise BadInputError(f"--range-tolerance: {args.range_tolerance} is outside 0..1")
    if args.correction_n < 0:
        raise BadInputError(f"--correction-n: {args.correction_n} is negative")
    if args.dataset is not None and (args.out is not None or args.sequences is not None):
        raise BadInputError("--dataset: given with --out/--sequences (use an existing dataset or collect one)")
    return distances


def print_notes(cfg, out_models: str, chosen: Candidate) -> None:
    """Where the config does not use what was just written."""
    if cfg.forward.model != str(Path(out_models) / "fm.yaml"):
        print(f"make_models: note: the config uses forward.model {cfg.forward.model}")
    if cfg.correction.model != str(Path(out_models) / "correction.yaml"):
        print(f"make_models: note: the config uses correction.model {cfg.correction.model}")
    if cfg.forward.correction_step not in (None, chosen.correction):
        print(f"make_models: note: the config's forward.correction_step {str(cfg.forward.correction_step).lower()} "
              f"overrides the chosen {str(chosen.correction).lower()}")


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config, project_path
    from robot.datasets.fm import load_dataset
    from robot.errors import BadInputError, report_error
    from tools.fm.fitting import fit_dataset, print_table

    args = build_parser().parse_args(argv)
    t0 = time.monotonic()
    try:
        cfg = load_config(args.config)
        distances = checked_distances(args)
        if args.dataset is not None:
            path = project_path(args.dataset)
        else:
            path = project_path(args.out or f"runs/models-{args.seed}/fm")
            summary = collect(cfg, path, args.sequences, args.seed, args.time_scale)
            if summary.interrupted:
                print(f"make_models: collection into {path} interrupted; rerun the same command to resume",
                      file=sys.stderr)
                return 1
        t_collect = time.monotonic() - t0
        dataset = load_dataset(path)
        seed = args.seed if args.dataset is None else dataset.meta.get("seed")
        fit = fit_dataset(dataset, radius_m=cfg.world.obstacle_diameter_m / 2)
    except KeyboardInterrupt:
        print("make_models: interrupted; rerun the same command to resume the collection", file=sys.stderr)
        return 1
    except BadInputError as err:
        return report_error("make_models", err)
    except ValueError as err:
        print(f"make_models: {args.dataset or args.out or 'dataset'}: {err}", file=sys.stderr)
        return 2
    t_fit = time.monotonic()
    print(f"dataset {dataset.path}: {len(dataset)} sequences, seed {seed}, {fit.n_examples} learning examples")
    print_table(fit.paper, fit.geometric, fit.paper_stats, fit.geometric_stats, fit.wy_lin)
    cands = evaluate(fit, cfg, dataset, distances, args.range_tolerance, 2, contact_w=args.range_contact_w)
    if not any(c.fifty.get("n") for c in cands.values()):
        print(f"make_models: {dataset.path}: no obstacle tracked for 50 steps: no 50-step test, no choice",
              file=sys.stderr)
        return 2
    chosen, reason = choose(list(cands.values()), args.range_tolerance, 2)
    print_choice(cands, chosen, reason, args.range_tolerance, 2)
    t_eval = time.monotonic()
    try:
        for p in write_models(project_path(args.out_models), fit, dataset, cands, chosen, reason, seed,
                              args.range_tolerance, 2, tactile=make_tactile(cfg, fit)):
            print(f"wrote {p}")
        if args.correction_n:
            cmd = "python -m tools.make_models " + " ".join(sys.argv[1:] if argv is None else argv)
            print(f"wrote {make_correction(cfg, project_path(args.out_models), args.seed, args.correction_n, cmd)}")
        if args.plots:
            from tools.fm.plot_fm import fig5

            s, m, ds = fit.examples
            models = [("paper form (fit)", ForwardModel(fit.paper)), ("geometric (fit)", ForwardModel(fit.geometric))]
            for p in fig5(s, m, ds, models, project_path(args.plots), pan_w=dataset.pan_w):
                print(f"wrote {p}")
    except (BadInputError, ValueError) as err:
        print(f"make_models: {err}", file=sys.stderr)
        return 2
    print(f"make_models: collection {t_collect:.0f} s, fit {t_fit - t0 - t_collect:.1f} s, tests "
          f"{t_eval - t_fit:.1f} s, total {time.monotonic() - t0:.0f} s")
    print_notes(cfg, args.out_models, chosen)
    return 0


if __name__ == "__main__":
    sys.exit(main())
