"""The experiment's results: per-condition aggregates of the run records, the paper's three
tables with its value beside ours in every cell (Markdown), the records as CSV.

Aggregates of one condition (paper Sect. 4.3):
  Tab. 1  corridor success = % of the runs on corridors labelled corridor; dead-end success =
          % of the runs on dead ends labelled dead_end;
  Tab. 2  trials: mean and s.d. over the successful corridor runs;
  Tab. 3  FM invocations per run: mean and s.d. over all runs.
Standard deviations are sample ones (n - 1); with fewer than two values there is none ("-").
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from pta.simulate import Condition
from tools.experiment import paper
from tools.experiment.grid import RECORD_FIELDS

_ROW_NAMES = {"NONE": "NONE", "FORWARD": "FORWARD", "FORWARD-CONTINUE": "FORW.-CONTINUE", "CONTINUE": "CONTINUE"}


def _mean_sd(v) -> tuple[float, float]:
    v = np.asarray(v, np.float64)
    if v.size == 0:
        return math.nan, math.nan
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else math.nan


def aggregate(records: list[dict]) -> dict[str, dict]:
    """condition text -> {corridor_pct, dead_end_pct, n_corridor, n_dead_end, trials (mean, sd),
    n_success, fm (mean, sd), n}: the three tables' numbers."""
    out: dict[str, dict] = {}
    for cond in sorted({r["condition"] for r in records}):
        rs = [r for r in records if r["condition"] == cond]
        cor = [r for r in rs if r["truth"] == "corridor"]
        dead = [r for r in rs if r["truth"] == "dead_end"]
        ok = [r for r in cor if r["label"] == "corridor"]
        out[cond] = {
            "corridor_pct": 100.0 * len(ok) / len(cor) if cor else math.nan,
            "dead_end_pct": 100.0 * sum(r["label"] == "dead_end" for r in dead) / len(dead) if dead else math.nan,
            "n_corridor": len(cor), "n_dead_end": len(dead), "n_success": len(ok),
            "trials": _mean_sd([int(r["trials"]) for r in ok]),
            "fm": _mean_sd([int(r["fm_invocations"]) for r in rs]), "n": len(rs)}
    return out


def _num(v: float, digits: int) -> str:
    return "-" if v is None or not math.isfinite(v) else f"{v:.{digits}f}"


def cell(table: str, agg: dict | None, ref: tuple[float, float]) -> str:
    """One Markdown cell: ours, then the paper's value in brackets."""
    if table == "success":
        theirs = f"{ref[0]:.1f} / {ref[1]:.1f}"
        ours = "-" if agg is None else f"{_num(agg['corridor_pct'], 1)} / {_num(agg['dead_end_pct'], 1)}"
    elif table == "trials":
        theirs = f"{ref[0]:.2f} ({ref[1]:.2f})"
        ours = "-" if agg is None else f"{_num(agg['trials'][0], 2)} ({_num(agg['trials'][1], 2)})"
    else:
        theirs = f"{ref[0]:.0f} ({ref[1]:.0f})"
        ours = "-" if agg is None else f"{_num(agg['fm'][0], 0)} ({_num(agg['fm'][1], 0)})"
    return f"{ours} [paper {theirs}]"


TITLES = {
    "success": ("Table 1: success rates, % (corridors / dead ends)", paper.SUCCESS),
    "trials": ("Table 2: trials over the successful corridor runs, mean (s.d.)", paper.TRIALS),
    "fm": ("Table 3: FM invocations per run over all runs, mean (s.d.)", paper.FM_INVOCATIONS),
}


def markdown(table: str, aggs: dict[str, dict], header: str) -> str:
    """One of the paper's tables (``success``, ``trials``, ``fm``) with ours beside the paper's."""
    title, ref = TITLES[table]
    cols = [f"{im.value} {rs.value}" for im, rs in paper.COLUMNS]
    lines = [header, "", f"## {title}", "", "Each cell: ours [paper's].", "",
             "| anti-oscillation | " + " | ".join(cols) + " |", "|---" * (len(cols) + 1) + "|"]
    for ao in paper.ROWS:
        cells = []
        for im, rs in paper.COLUMNS:
            key = str(Condition(im, ao, rs))
            cells.append(cell(table, aggs.get(key), ref[key]))
        lines.append(f"| {_ROW_NAMES[ao.value]} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_csv(path: Path, records: list[dict], header: str) -> None:
    """The run records, one row each; the header's lines as leading '# ' comments."""
    with open(path, "w", newline="", encoding="utf-8") as fh:
        for line in header.splitlines():
            fh.write(f"# {line.lstrip('# ').rstrip()}\n")
        w = csv.DictWriter(fh, fieldnames=RECORD_FIELDS)
        w.writeheader()
        for r in records:
            w.writerow({k: (f"{r[k]:.6f}" if k == "seconds" else r[k]) for k in RECORD_FIELDS})


def read_csv(path: Path) -> list[dict]:
    """Records back from :func:`write_csv` (numbers as int where they are counts)."""
    with open(path, encoding="utf-8") as fh:
        rows = [line for line in fh if not line.startswith("#")]
    out = []
    for r in csv.DictReader(rows):
        for k in ("repetition", "seed", "frame_seed", "trials", "fm_invocations", "im_invocations", "n_obstacles"):
            r[k] = int(r[k])
        r["seconds"] = float(r["seconds"])
        out.append(r)
    return out


def summary_line(cond: str, a: dict) -> str:
    """One line per condition: ours against the paper's."""
    p1, p2, p3 = paper.SUCCESS[cond], paper.TRIALS[cond], paper.FM_INVOCATIONS[cond]
    return (f"{cond:32s} corridors {_num(a['corridor_pct'], 1):>5s} % [{p1[0]:.1f}]  dead ends "
            f"{_num(a['dead_end_pct'], 1):>5s} % [{p1[1]:.1f}]  trials {_num(a['trials'][0], 2):>5s} [{p2[0]:.2f}]  "
            f"FM {_num(a['fm'][0], 0):>5s} [{p3[0]:.0f}]  ({a['n']} runs)")
