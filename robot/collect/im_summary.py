"""What an IM collection produced, counted from the dataset on disk, beside the paper's figures."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robot.datasets.im import load_im_dataset

PAPER_LABELS = {"F": 1300, "L": 2400, "R": 1100}      # paper Sect. 3.3.2, "ca."
PAPER_STARTS, PAPER_STEPS = 48, 100


@dataclass
class ImSummary:
    """Labels, infeasible steps, stalls and the walk's decisions over the whole dataset."""

    out_dir: Path
    starts: int = 0                    # complete starts in the dataset
    collected: int = 0                 # of which recorded by this run
    steps: int = 0
    labels: dict = field(default_factory=lambda: {"F": 0, "L": 0, "R": 0})
    infeasible: int = 0                # steps where every sequence collided (label 255)
    start_contact: int = 0             # perceived states already inside the ring
    stalls: int = 0                    # starts ended by a contact in the world
    moves: dict = field(default_factory=lambda: {"F": 0, "L": 0, "R": 0})
    why: dict = field(default_factory=lambda: {"random": 0, "seek": 0, "backoff": 0})
    predictions: int = 0               # FM predictions over all searches
    tied: int | None = 0               # labelled steps with several equally cheap optimal first moves (None: unknown)
    tie_break: str = "prefix"          # the search's tie-break (manifest meta search.tie_break; absent: prefix)
    seconds: float = 0.0
    interrupted: bool = False

    def lines(self) -> list[str]:
        """The printed summary, beside the paper's figures."""
        n = sum(self.labels.values())
        out = [f"collect-im: {self.out_dir}: {self.starts} starts ({self.collected} recorded now, {self.seconds:.0f} s), "
               f"{self.steps} steps (paper {PAPER_STARTS} starts of {PAPER_STEPS})",
               f"  labels: {n} (paper ca. {sum(PAPER_LABELS.values())})"]
        for m in ("F", "L", "R"):
            share = self.labels[m] / n if n else 0.0
            out.append(f"    {m}: {self.labels[m]:6d}  {100 * share:5.1f} %   (paper ca. {PAPER_LABELS[m]}, "
                       f"{100 * PAPER_LABELS[m] / sum(PAPER_LABELS.values()):.1f} %)")
        out.append(f"  no label (every sequence collided): {self.infeasible}; perceived inside the ring: "
                   f"{self.start_contact}; stalls (contact in the world): {self.stalls}")
        out.append(f"  real moves F {self.moves['F']} L {self.moves['L']} R {self.moves['R']}; by the walk: random "
                   f"{self.why['random']}, seek {self.why['seek']}, backoff {self.why['backoff']}; "
                   f"FM predictions {self.predictions} ({self.predictions / max(self.steps, 1):.0f} per search)")
        if self.tied is not None:
            rule = "least clearance cost" if self.tie_break == "clearance" else "F < L < R"
            out.append(f"  tied: {self.tied} of the {n} labels have another equally cheap optimal first move (the "
                       f"search's tie-break, {rule}, chose)")
        if self.interrupted:
            out.append("  interrupted: rerun the same command to resume")
        return out


def summarize_im(out_dir: str | Path) -> ImSummary:
    """Count an IM dataset's labels, infeasible steps, stalls and moves from its files."""
    ds = load_im_dataset(out_dir)
    s = ImSummary(out_dir=Path(out_dir), starts=len(ds),
                  tie_break=str(((ds.meta or {}).get("search") or {}).get("tie_break", "prefix")))
    for seq in ds:
        c = seq.label_counts()
        for m in ("F", "L", "R"):
            s.labels[m] += c[m]
        s.infeasible += c["none"]
        s.steps += seq.n_steps
        s.start_contact += int(seq.start_contact.sum())
        s.stalls += int(seq.info.get("end") == "stall")
        mc = np.bincount(seq.moves, minlength=3)
        for i, m in enumerate("FLR"):
            s.moves[m] += int(mc[i])
        for w in s.why:
            s.why[w] += int(seq.info.get(f"moves_{w}", "0"))
        s.predictions += int(seq.n_predictions.sum())
        if s.tied is not None:
            s.tied = s.tied + int(np.sum(seq.optimal().sum(axis=1) > 1)) if seq.has_first_costs else None
    return s
