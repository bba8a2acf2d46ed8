"""`make models` = ``python -m tools.make_models``: the forward models, then the inverse model.

    python -m tools.make_models [--config F] [--seed N] [--skip-fm] [--skip-im] [--plots DIR | --no-plots]
                                [--im-dataset DIR] [--heldout-seed N | --no-heldout] [FM options...]

1. ``python -m tools.fm.make_models`` with every option not listed here (collect-fm into
   runs/models-<seed>/fm, resumed; fit, test, choose; models/fm*.yaml).  ``--skip-fm`` keeps
   the FM files as they are (no recollection), e.g. when only the IM is to be rebuilt.
2. ``python -m tools.im.make_im`` (collect-im into runs/models-<seed>/im with the FM the
   config names, resumed; train models/im.npz; provenance), with ``--im-dataset`` to train on
   an existing IM dataset.  Held out: 6 more IM set-ups generated with another seed
   (``python -m tools.gen_arrangements --seed 1`` into runs/heldout-seed1,
   never used for training or tuning) are collected the same way, the IM is trained on
   every arrangement of its own data and checked there (``--no-heldout``: train_im's own
   split of the 6 arrangements instead).  ``--skip-im`` stops after step 1.

The paper's figures of the models go to ``--plots DIR`` (default ``docs/``): Fig. 5 (the visual
FM's data and fitted surfaces: fig5-surfaces.png, fig5-slices.png) from step 1, Fig. 6 (the IM's
blob image, each module's mean and beta image: fig6-im.png) from step 2; ``--no-plots`` draws none.

Each step is a command line of its own and runs as one; the first that fails ends the run
with its exit code (2 bad input, 1 interrupted or failed).
"""
from __future__ import annotations

import argparse
import subprocess
import sys


def _im_elsewhere(config: str | None, out: str | None) -> str | None:
    """Why the IM step would not follow ``--out-models DIR`` (None when it would): the FM step writes into DIR,
    but the IM step collects with the config's forward.model and correction.model and writes its im.model, so a
    config that names other files would train the IM against the old FM and overwrite those models."""
    if out is None:
        return None
    from pathlib import Path

    from robot.config import load_config, project_path

    cfg = load_config(config)
    other = [f"{key}.model {getattr(cfg, key).model}" for key in ("forward", "correction", "im")
             if project_path(getattr(cfg, key).model).parent != project_path(out)]
    if not other:
        return None
    return (f"--out-models {out}: the IM step collects with and writes the config's models, and "
            f"{config or 'config.yaml'} names {', '.join(other)}: give a config naming {Path(out)}/ for all three, "
            f"or --skip-im")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.make_models", description=__doc__.splitlines()[0],
                                 epilog="other options go to python -m tools.fm.make_models (see its --help)")
    ap.add_argument("--config", default=None)
    ap.add_argument("--seed", type=int, default=0, help="seed of every collection (default 0)")
    ap.add_argument("--skip-fm", action="store_true", help="keep models/fm*.yaml, do not collect or fit FMs")
    ap.add_argument("--skip-im", action="store_true", help="no IM collection or training")
    ap.add_argument("--im-dataset", default=None, metavar="DIR", help="train the IM on this existing IM dataset")
    ap.add_argument("--heldout-seed", type=int, default=1, metavar="N",
                    help="IM check on 6 set-ups made by python -m tools.gen_arrangements --seed N (default 1; "
                         "never trained or tuned on), the IM trained on every arrangement of its own data")
    ap.add_argument("--no-heldout", action="store_true", help="no extra held-out set: train_im's own split only")
    ap.add_argument("--plots", default="docs", metavar="DIR",
                    help="write the paper's Fig. 5 (FM) and Fig. 6 (IM) PNGs into DIR (default docs)")
    ap.add_argument("--no-plots", action="store_true", help="draw no figures")
    ap.add_argument("--out-models", default=None, metavar="DIR",
                    help="the FM step's folder for fm.yaml, its siblings and correction.yaml (default models); the "
                         "config must name DIR's files for the IM step to follow")
    args, fm_args = ap.parse_known_args(argv)
    if args.out_models is not None:
        fm_args = ["--out-models", args.out_models, *fm_args]
    if not args.skip_im and (why := _im_elsewhere(args.config, args.out_models)):
        print(f"make_models: {why}", file=sys.stderr)
        return 2
    common = ["--seed", str(args.seed)] + (["--config", args.config] if args.config else [])
    plots = [] if args.no_plots else ["--plots", args.plots]
    if not args.skip_fm:
        rc = subprocess.run([sys.executable, "-m", "tools.fm.make_models", *common, *plots, *fm_args]).returncode
        if rc != 0:
            return rc
    elif fm_args:
        print(f"make_models: {' '.join(fm_args)}: FM options given with --skip-fm", file=sys.stderr)
        return 2
    if args.skip_im:
        return 0
    im = common + plots + (["--dataset", args.im_dataset] if args.im_dataset else [])
    if not args.no_heldout:
        if args.heldout_seed == 0:
            print("make_models: --heldout-seed: 0 makes the committed set-ups, not held-out ones", file=sys.stderr)
            return 2
        out = f"runs/heldout-seed{args.heldout_seed}"
        rc = subprocess.run([sys.executable, "-m", "tools.gen_arrangements", "--seed", str(args.heldout_seed),
                             "--out", out], stdout=subprocess.DEVNULL).returncode
        if rc != 0:
            return rc
        im += ["--heldout-set", f"{out}/im", "--train-all"]
    return subprocess.run([sys.executable, "-m", "tools.im.make_im", *im]).returncode
