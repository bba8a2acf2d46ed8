"""The IM part of `make models`: collect IM data by short-term search, train models/im.npz, check it.

    python -m tools.im.make_im [--config F] [--seed N] [--dataset DIR | --out DIR] [--model F]
                               [--heldout-set DIR [--heldout-out DIR] [--train-all]] [--plots DIR]

1. Data: a simulated IM collection (robot.collect.im.collect_im, the ``collect-im`` mode,
   with the configured FM and tactile threshold) with ``--seed`` into ``--out`` (default
   runs/models-<seed>/im), resumed if that folder already holds part of it; or, with
   ``--dataset``, an existing IM dataset.
2. Training: ``python -m tools.im.train_im`` on it (one PLS module per pair of moves; the
   held-out arrangements and the scores are that tool's), writing ``--model`` (default the
   config's im.model) and its sidecar.
   With ``--train-all`` (needs ``--heldout-set``) on every arrangement of it (a copy of the
   config with im.test_fraction 0).
3. With ``--heldout-set DIR``: an IM collection on those set-ups (e.g. made by
   ``python -m tools.gen_arrangements --seed 1 --out runs/heldout``, so never used for
   training or tuning) into ``--heldout-out`` (default runs/models-<seed>/im-heldout), and
   the trained IM's agreement with the short-term search on every labelled frame there, per
   module (the examples of its two moves) and overall (IM-DET), added to the sidecar under
   ``heldout_set``.
4. Provenance in the sidecar: the dataset folder, its seed, label counts and what the
   search used (threshold, FM file and its sha256).

Exit 0 on success, 2 on bad input, 1 when a collection was interrupted (rerun to resume) or
the training failed.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

TRAIN_MODULE = "tools.im.train_im"


def collect(cfg, out: Path, seed: int, set_ups=None, time_scale: float | None = None):
    """Run (or resume) a simulated IM collection; print and return its summary."""
    from robot.collect.im import collect_im

    summary = collect_im(cfg, out, seed=seed, set_ups=set_ups, time_scale=time_scale)
    for line in summary.lines():
        print(line, flush=True)
    return summary


def heldout_scores(model, dataset_dir: Path) -> dict:
    """The IM's agreement with the search labels on every labelled frame of an IM dataset:
    per module (frames labelled with either of its moves, q-hat > 0.5 meaning m1) and IM-DET,
    strict (``accuracy``, ``accuracy_det``: the search's own label) and, when the dataset records
    each first move's least cost (format 2), with any equally cheap optimal first move
    (``any_optimal``, ``any_optimal_det``; tools.im.examples.agreement, module_agreement)."""
    from pta.inverse import PAIRS
    from tools.im.examples import agreement, load_examples, module_agreement

    ex = load_examples(dataset_dir)
    s, lab, opt = ex.states, ex.labels, ex.optimal
    known = opt is not None
    q = model.qhat(s)
    a = agreement(q, lab, opt)
    out = {"dataset": _relative(dataset_dir), "examples": int(len(lab)), "label_counts": np.bincount(lab, minlength=3)
           .tolist(), "accuracy_det": a["accuracy"], "modules": {}}
    if known:
        out.update(any_optimal_det=a["any_optimal"], ties=a["ties"])
    else:
        out["any_optimal_det"] = "not known: the dataset (format 1) does not record each first move's cost"
    for j, (m1, m2) in enumerate(PAIRS):
        out["modules"][f"{m1.name.lower()}-{m2.name.lower()}"] = module_agreement(q, lab, opt, j)
    return out


def train(dataset: Path, model: Path, config: str | None, seed: int, plots: str | None,
          test_fraction: float | None = None) -> int:
    """``python -m tools.im.train_im`` (a command line of its own: run, not imported).

    test_fraction : if given, the training runs on a copy of the config with this
        im.test_fraction (0: every arrangement of the dataset is trained on).
    """
    import tempfile

    import yaml

    from robot.config import DEFAULT_CONFIG, load_config
    from robot.files.yamlfile import read_yaml

    root = DEFAULT_CONFIG.parent        # run from the project root: the provenance names the dataset relative to it
    cmd = [sys.executable, "-m", TRAIN_MODULE, _relative(dataset), "--out", str(Path(model).resolve()),
           "--seed", str(seed)]
    cmd += ["--plots", str(Path(plots).resolve())] if plots else []
    config = str(Path(config).resolve()) if config else None
    if test_fraction is None:
        return subprocess.run(cmd + (["--config", config] if config else []), cwd=root).returncode
    data = read_yaml(Path(config) if config else DEFAULT_CONFIG, "config file") or {}
    data.setdefault("im", {})["test_fraction"] = float(test_fraction)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "config.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
        load_config(path)                       # the same checks as any config
        return subprocess.run(cmd + ["--config", str(path)], cwd=root).returncode


def add_provenance(model_path: Path, dataset: Path, extra: dict) -> None:
    """Rewrite the sidecar with the collection's provenance (and held-out scores) added."""
    from robot.modelfiles.im import load_im, save_im

    model, meta = load_im(model_path)
    meta = {k: v for k, v in meta.items() if k not in ("format", "tactile_w", "n_components")}
    meta.update(extra)
    save_im(model_path, model, meta)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m tools.im.make_im", description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=None)
    ap.add_argument("--seed", type=int, default=0, help="seed of the collections and the held-out draw (default 0)")
    ap.add_argument("--dataset", default=None, help="use this existing IM dataset folder, do not collect")
    ap.add_argument("--out", default=None, help="collection folder (default runs/models-<seed>/im; resumed)")
    ap.add_argument("--model", default=None, help="IM file to write (default the config's im.model)")
    ap.add_argument("--time-scale", type=float, default=None, help="sim clock speed-up (default collect_im.time_scale)")
    ap.add_argument("--heldout-set", default=None, metavar="DIR", help="set-ups never trained on, for the check")
    ap.add_argument("--heldout-out", default=None, metavar="DIR",
                    help="their collection folder (default runs/models-<seed>/im-heldout; resumed)")
    ap.add_argument("--plots", default=None, metavar="DIR", help="also write DIR/fig6-im.png")
    ap.add_argument("--train-all", action="store_true",
                    help="train on every arrangement of the dataset (im.test_fraction 0); the held-out check is "
                         "then --heldout-set's alone")
    return ap


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config, project_path
    from robot.errors import BadInputError, RobotError, report_error
    from robot.datasets.im import load_im_dataset
    from robot.modelfiles.im import load_im

    args = build_parser().parse_args(argv)
    t0 = time.monotonic()
    try:
        cfg = load_config(args.config)
        if args.seed < 0:
            raise BadInputError(f"--seed: {args.seed} is below the minimum 0")
        if args.train_all and args.heldout_set is None:
            raise BadInputError("--train-all: needs --heldout-set (else nothing is held out)")
        if args.dataset is not None and args.out is not None:
            raise BadInputError("--dataset: given with --out (use an existing dataset or collect one)")
        model_path = project_path(args.model or cfg.im.model)
        if args.dataset is not None:
            path = project_path(args.dataset)
        else:
            path = project_path(args.out or f"runs/models-{args.seed}/im")
            if collect(cfg, path, args.seed, time_scale=args.time_scale).interrupted:
                print(f"make_im: collection into {path} interrupted; rerun to resume", file=sys.stderr)
                return 1
        ds = load_im_dataset(path)
        t_collect = time.monotonic() - t0
        rc = train(path, model_path, args.config, args.seed, args.plots, 0.0 if args.train_all else None)
        if rc != 0:
            return rc
        extra = {"collection": {"dataset": _relative(path), "seed": ds.meta.get("seed"), "starts": len(ds),
                                "label_counts": _counts(ds), "tactile_w": ds.meta.get("tactile_w"),
                                "fm_model": ds.meta.get("fm_model"), "fm_sha256": ds.meta.get("fm_sha256"),
                                "source": "tools.im.make_im"}}
        if args.heldout_set is not None:
            hpath = project_path(args.heldout_out or f"runs/models-{args.seed}/im-heldout")
            if collect(cfg, hpath, args.seed, set_ups=project_path(args.heldout_set),
                       time_scale=args.time_scale).interrupted:
                print(f"make_im: collection into {hpath} interrupted; rerun to resume", file=sys.stderr)
                return 1
            scores = heldout_scores(load_im(model_path)[0], hpath)
            scores["set_ups"] = str(args.heldout_set)
            extra["heldout_set"] = scores
            for name, m in scores["modules"].items():
                tie = f", any optimal {m['any_optimal']:.3f}" if m.get("any_optimal") is not None else ""
                print(f"held-out set {name:14s} accuracy {m['accuracy']:.3f}{tie} ({m['examples']} ex.)")
            tie = (f", with any equally cheap optimal first move {scores['any_optimal_det']:.3f} "
                   f"({scores['ties']:.1%} of the frames tied)" if "ties" in scores else "")
            print(f"held-out set IM-DET accuracy {scores['accuracy_det']:.3f}{tie} on {scores['examples']} frames")
        add_provenance(model_path, path, extra)
    except KeyboardInterrupt:
        print("make_im: interrupted; rerun the same command to resume the collection", file=sys.stderr)
        return 1
    except BadInputError as err:
        return report_error("make_im", err)
    except RobotError as err:       # e.g. the simulated robot's link lost on a loaded machine
        print(f"make_im: {err}; the complete starts are kept, rerun the same command to resume", file=sys.stderr)
        return 1
    print(f"make_im: collection {t_collect:.0f} s, total {time.monotonic() - t0:.0f} s; wrote {model_path}")
    return 0


def _counts(ds) -> dict:
    out = {"F": 0, "L": 0, "R": 0, "none": 0}
    for seq in ds:
        for k, v in seq.label_counts().items():
            out[k] += v
    return out


def _relative(path: Path) -> str:
    from robot.config import DEFAULT_CONFIG

    try:
        return str(Path(path).resolve().relative_to(DEFAULT_CONFIG.parent.resolve()))
    except ValueError:
        return str(path)


if __name__ == "__main__":
    sys.exit(main())
