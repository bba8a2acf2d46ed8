"""What an FM collection produced, counted from the dataset on disk, beside the paper's figures."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pta.moves import Move
from robot.datasets.fm import load_dataset

PAPER_EXAMPLES = {"F": 6300, "L": 3100, "R": 3600}     # paper Sect. 3.2.1
PAPER_SEQUENCES = 120
END_REASONS = ("length", "stall", "empty")


@dataclass
class FmSummary:
    """What a collection produced (the whole dataset, resumed parts included)."""

    out_dir: Path
    sequences: int = 0                 # complete sequences in the dataset
    collected: int = 0                 # of which recorded by this run
    steps: int = 0                     # moves over all sequences
    examples: dict = field(default_factory=lambda: {"F": 0, "L": 0, "R": 0})
    moves: dict = field(default_factory=lambda: {"F": 0, "L": 0, "R": 0})
    dropped: int = 0                   # ambiguous associations dropped
    ends: dict = field(default_factory=lambda: {r: 0 for r in END_REASONS})
    overridden: int = 0                # drawn F replaced by a turn near an obstacle
    seconds: float = 0.0               # wall-clock time of this run
    interrupted: bool = False

    def lines(self) -> list[str]:
        """The printed summary, beside the paper's figures."""
        ex, n = self.examples, sum(self.examples.values())
        out = [f"collect-fm: {self.out_dir}: {self.sequences} sequences ({self.collected} recorded now, "
               f"{self.seconds:.0f} s), {self.steps} steps "
               f"({self.steps / max(self.sequences, 1):.1f} per sequence; paper 120 sequences of 55 on average)",
               f"  learning examples: {n} (paper ca. 13000)"]
        for m in ("F", "L", "R"):
            out.append(f"    {m}: {ex[m]:6d}   (paper ca. {PAPER_EXAMPLES[m]})   moves {self.moves[m]}")
        out.append(f"  dropped (ambiguous) associations: {self.dropped}")
        out.append(f"  sequences ended by length {self.ends['length']}, stall {self.ends['stall']}, "
                   f"nothing visible {self.ends['empty']}; drawn F turned away from an obstacle: {self.overridden}")
        if self.interrupted:
            out.append("  interrupted: rerun the same command to resume")
        return out


def summarize(out_dir: str | Path) -> FmSummary:
    """Count a dataset's learning examples per motor command, steps, drops and end reasons."""
    ds = load_dataset(out_dir)
    s = FmSummary(out_dir=Path(out_dir), sequences=len(ds))
    for seq in ds:
        seen = ~np.isnan(seq.tracks[..., 0])
        pairs = (seen[:-1] & seen[1:]).sum(axis=1)            # (T,) examples per step
        for m in Move:
            s.examples[m.letter] += int(pairs[seq.moves == m].sum())
            s.moves[m.letter] += int(np.sum(seq.moves == m))
        s.steps += seq.n_steps
        s.dropped += int(seq.dropped.sum())
        end = seq.info.get("end", "length")
        s.ends[end] = s.ends.get(end, 0) + 1
        s.overridden += int(seq.info.get("overridden", "0"))
    return s
