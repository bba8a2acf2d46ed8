"""Fit the visual forward models to a dataset, print them beside the paper's, draw Fig. 5.

    python -m tools.fm.fit_fm --dataset DIR [--out models/fm-paperfit.yaml]
                           [--out-geometric models/fm-geometric.yaml] [--plots docs]

Writes the paper's forms (all nine coefficients: three pairs for forward moves, the two
rotation deltas) to ``--out`` and the range-correct geometric model to
``--out-geometric``, each with its fit statistics and provenance (dataset, date, examples),
and, with ``--plots``, fig5-surfaces.png and fig5-slices.png (the committed ones are
docs/fig5-*.png, from the full simulated collection).  ``models/fm.yaml``, the default
model, is written by tools/fm/make_models.py (make models), which chooses between the two by their tests.
"""
from __future__ import annotations

import argparse
import sys

from pta.forward import ForwardModel
from robot.datasets.fm import load_dataset
from tools.fm.fitting import fit_dataset, print_table, provenance


def main(argv: list[str] | None = None) -> int:
    from robot.config import load_config, project_path
    from robot.errors import BadInputError, report_error
    from robot.modelfiles.fm import save_model

    ap = argparse.ArgumentParser(prog="python -m tools.fm.fit_fm", description=__doc__.splitlines()[0])
    ap.add_argument("--dataset", required=True, help="dataset folder (collect-fm output)")
    ap.add_argument("--out", default="models/fm-paperfit.yaml",
                    help="fitted paper forms (relative to the project root)")
    ap.add_argument("--out-geometric", default="models/fm-geometric.yaml", help="fitted geometric model")
    ap.add_argument("--plots", default=None, help="folder for the Fig. 5 PNGs (the committed ones: docs)")
    ap.add_argument("--config", default=None)
    args = ap.parse_args(argv)
    try:
        cfg = load_config(args.config)
        ds_ = load_dataset(args.dataset)
        fit = fit_dataset(ds_, radius_m=cfg.world.obstacle_diameter_m / 2)
    except BadInputError as err:
        return report_error("fit_fm", err)
    except ValueError as err:
        print(f"fit_fm: {args.dataset}: {err}", file=sys.stderr)
        return 2
    paper, pstats, geo, gstats = fit.paper, fit.paper_stats, fit.geometric, fit.geometric_stats
    print_table(paper, geo, pstats, gstats, fit.wy_lin)
    s, m, ds = fit.examples
    n = fit.n_examples
    try:
        p1 = save_model(project_path(args.out), paper, pstats, provenance(ds_, n, "tools.fit_fm (paper forms)"),
                        header="Visual FM, the paper's forms (Sect. 3.2.1), fitted by tools/fm/fit_fm.py.")
        p2 = save_model(project_path(args.out_geometric), geo, gstats,
                        provenance(ds_, n, "tools.fit_fm (geometric)"),
                        header="Visual FM, range-correct geometric model (pta/forward.py), "
                               "fitted by tools/fm/fit_fm.py.")
        print(f"wrote {p1}\nwrote {p2}")
        if args.plots:
            from tools.fm.plot_fm import fig5

            models = [("paper form (fit)", ForwardModel(paper)), ("geometric (fit)", ForwardModel(geo))]
            for p in fig5(s, m, ds, models, project_path(args.plots), pan_w=ds_.pan_w):
                print(f"wrote {p}")
    except BadInputError as err:
        return report_error("fit_fm", err)
    return 0


if __name__ == "__main__":
    sys.exit(main())
