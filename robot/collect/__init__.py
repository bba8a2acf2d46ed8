"""Training-collection modes and the parts they share.

* walk.py -- the random-walk policy: draw a motor sequence, keep each step collision-free;
* tracker.py -- the segment tracker (association t -> t+1; FM only);
* stage.py -- where: the simulated world or a real robot an operator sets up (robot and camera open);
* recorder.py -- the dataset loop: seeded Generators per sequence, perceive, write, resume;
* summary.py -- what an FM collection produced, beside the paper's figures;
* fm.py -- :func:`collect_fm`, the forward-model random walks (paper Sect. 3.2.1; command ``collect-fm``);
* im_walk.py -- the IM collection's walk: random moves kept among the obstacles, backing off at the ring;
* im_summary.py -- what an IM collection produced (labels, infeasible steps, stalls) beside the paper's;
* im.py -- :func:`collect_im`, the IM labels by short-term search (paper Sect. 3.3.2; command ``collect-im``).
"""
from robot.collect.fm import collect_fm, record_sequence
from robot.collect.im import collect_im
from robot.collect.im_summary import ImSummary
from robot.collect.im_walk import ImWalkParams
from robot.collect.recorder import sequence_rngs
from robot.collect.stage import RealStage, SimStage, ask_operator, load_set_ups, open_stage, operator_instructions
from robot.collect.summary import END_REASONS, PAPER_EXAMPLES, PAPER_SEQUENCES, FmSummary, summarize
from robot.collect.tracker import Tracker
from robot.collect.walk import WalkParams, draw_plan, execute, safe_move

__all__ = ["collect_fm", "record_sequence", "collect_im", "ImSummary", "ImWalkParams", "sequence_rngs", "RealStage", "SimStage", "ask_operator",
           "load_set_ups", "open_stage", "operator_instructions", "END_REASONS", "PAPER_EXAMPLES",
           "PAPER_SEQUENCES", "FmSummary", "summarize", "Tracker", "WalkParams", "draw_plan", "execute", "safe_move"]
