"""`refit --from DIR... [--out DIR] [--install [--force]] | --install [--out DIR] | --rollback`: the models
again from the supervisor's own recordings (docs/design.md "Refit").

``--from`` takes recording files (``*.mcap``) and folders of them (a data folder: its ``record/``).
From those alone (no ground truth) it refits the visual FM and the tactile threshold, the
correction and the IM, scores the new set against the current one on the newest ``--holdout`` of
the recordings (by time), and writes the set with its provenance (``refit.yaml``) into ``--out``
(default ``models-new``, relative to the current folder).  The fitting is the lab tools'
(tools/refit/, which reuses tools/fm, tools/perception and tools/im); the robot package imports
nothing from tools, so this command runs it as ``python -m tools.refit`` and passes its exit code
on.  A recording that cannot be read is refused with one line naming it and the rest go on;
nothing usable left is exit 2.

``--install``: and install the set into the models folder when it is better beyond noise
(tools/refit/scores.py), the current set kept in ``previous/`` (robot/modelfiles/installed.py);
without ``--from``, install the set already in ``--out`` by its refit.yaml's decision.
``--force`` installs whatever the decision.  ``--rollback``: bring the previous set back, byte for
byte.  Progress (tqdm) goes to stderr; ``--json``: the provenance record as one JSON object on the
last line.
"""
from __future__ import annotations

import json
import subprocess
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
    from robot.config import DEFAULT_CONFIG
    from robot.files.yamlfile import read_yaml
    from robot.modelfiles import installed

    if args.rollback:
        if args.sources or args.install:
            raise BadInputError("--rollback: given with --from or --install")
        for p in installed.rollback(cfg):
            print(f"restored {p}")
        return 0
    if args.force and not args.install:
        raise BadInputError("--force: only with --install")
    if not args.sources and not args.install:
        raise BadInputError("give --from DIR... (recordings), --install or --rollback")
    out = Path(args.out).resolve()
    if args.sources:
        cmd = [sys.executable, "-m", "tools.refit", "--from", *[str(Path(s).resolve()) for s in args.sources],
               "--out", str(out), "--holdout", str(args.holdout), "--seed", str(args.seed),
               "--correction-frames", str(args.correction_frames)]
        cmd += (["--config", str(Path(args.config).resolve())] if args.config else []) + \
            (["--no-progress"] if args.no_progress else [])
        rc = subprocess.run(cmd, cwd=DEFAULT_CONFIG.parent).returncode
        if rc != 0:
            return rc
    record = read_yaml(out / "refit.yaml", "refit provenance (is --out a refit output folder?)")
    if not isinstance(record, dict) or not isinstance(record.get("decision"), dict):
        raise BadInputError(f"{out / 'refit.yaml'}: decision: missing (not a refit output folder)")
    if args.install:
        maybe_install(cfg, out, record, args.force)
    if args.json:
        print(json.dumps(record))
    return 0


def maybe_install(cfg, out: Path, record: dict, force: bool = False) -> bool:
    """Install the set in ``out`` when its record's decision says so (or ``force``); whether it did."""
    from robot.modelfiles import installed

    decision = record["decision"]
    if not (decision.get("install") or force):
        print(f"refit: nothing installed ({decision.get('why')})")
        return False
    prev = installed.install(cfg, out, {"refit": str(out / "refit.yaml"), "why": decision.get("why")})
    print(f"installed {out}/ into {installed.models_folder(cfg)}/ (the previous set in {prev}/; "
          f"python -m robot refit --rollback brings it back)")
    return True
