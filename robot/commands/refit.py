"""`refit --from DIR... [--out DIR] [--install] | --install [--out DIR] | --rollback`: the models again
from the supervisor's own recordings (robot/refit/, docs/design.md "Refit").

``--from`` takes recording files (``*.mcap``) and folders of them (a data folder: its ``record/``).
From those alone (no ground truth) it refits the visual FM and the tactile threshold, the
correction and the IM, scores the new set against the current one on the newest ``--holdout`` of
the recordings (by time), and writes the set with its provenance (``refit.yaml``) into ``--out``
(default ``models-new``).  A recording that cannot be read is refused with one line naming it and
the rest go on; nothing usable left is exit 2.  ``--install``: and install the set into the models
folder when it is better beyond noise (robot/refit/scores.py), the current set kept in
``previous/``; without ``--from``, install the set already in ``--out`` by its refit.yaml's
decision.  ``--force`` installs whatever the decision.  ``--rollback``: bring the previous set back,
byte for byte.  Progress (tqdm) goes to stderr; ``--json``: the provenance record as one JSON
object on the last line.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from robot.errors import BadInputError


def add_arguments(p) -> None:
    p.add_argument("--from", dest="sources", nargs="+", default=None, metavar="DIR",
                   help="recordings: .mcap files or folders of them (a data folder: its record/)")
    p.add_argument("--out", default="models-new", help="folder for the new model set (default models-new)")
    p.add_argument("--holdout", type=float, default=0.2,
                   help="newest fraction of the recorded frames held out for the scores (default 0.2)")
    p.add_argument("--seed", type=int, default=0, help="seed of the bootstrap and the IM's cross-validation")
    p.add_argument("--correction-frames", type=int, default=400,
                   help="frames segmented again for the correction's fit (evenly spaced; default 400)")
    p.add_argument("--install", action="store_true", help="install the set when better beyond noise")
    p.add_argument("--force", action="store_true", help="with --install: install whatever the scores say")
    p.add_argument("--rollback", action="store_true", help="bring back the set the last install replaced")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.add_argument("--json", action="store_true", help="the provenance record as JSON on the last line")


def run(args, cfg) -> int:
    from robot.config import project_path
    from robot.refit import install as inst
    from robot.refit.pipeline import print_report, refit

    if args.rollback:
        if args.sources or args.install:
            raise BadInputError("--rollback: given with --from or --install")
        for p in inst.rollback(cfg):
            print(f"restored {p}")
        return 0
    if args.force and not args.install:
        raise BadInputError("--force: only with --install")
    out = project_path(args.out)
    if args.sources:
        record = refit(cfg, args.sources, out, args.holdout, args.seed, progress=not args.no_progress,
                       warn=lambda line: print(line, file=sys.stderr, flush=True),
                       correction_frames=args.correction_frames)
        print_report(record)
        print(f"wrote {out}/ (fm.yaml, correction.yaml, im.npz, im.yaml, refit.yaml)")
    elif args.install:
        from robot.files.yamlfile import read_yaml

        record = read_yaml(out / "refit.yaml", "refit provenance (is --out a refit output folder?)")
        if not isinstance(record, dict) or not isinstance(record.get("decision"), dict):
            raise BadInputError(f"{out / 'refit.yaml'}: decision: missing (not a refit output folder)")
    else:
        raise BadInputError("refit: give --from DIR... (recordings), --install or --rollback")
    if args.install:
        maybe_install(cfg, out, record, args.force)
    if args.json:
        print(json.dumps(record))
    return 0


def maybe_install(cfg, out: Path, record: dict, force: bool = False) -> bool:
    """Install the set in ``out`` when its record's decision says so (or ``force``); whether it did."""
    from robot.refit import install as inst

    decision = record["decision"]
    if not (decision.get("install") or force):
        print(f"refit: nothing installed ({decision.get('why')})")
        return False
    prev = inst.install(cfg, out, {"refit": str(out / "refit.yaml"), "why": decision.get("why")})
    print(f"installed {out}/ into {inst.models_folder(cfg)}/ (the previous set in {prev}/; "
          f"python -m robot refit --rollback brings it back)")
    return True
