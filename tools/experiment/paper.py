"""The paper's three result tables (Sect. 4.3, Tabs. 1-3), copied from its LaTeX source, as data.

Rows are the anti-oscillation modes in the paper's order, columns the (IM, restart) pairs in
the paper's order; each cell is a pair of numbers.
"""
from __future__ import annotations

from pta.simulate import AntiOscillation as AO
from pta.simulate import Condition, IMType, Restart

ROWS = (AO.NONE, AO.FORWARD, AO.FORWARD_CONTINUE, AO.CONTINUE)
COLUMNS = tuple((im, rs) for im in (IMType.DET, IMType.PROB, IMType.RANDOM) for rs in (Restart.FULL, Restart.PARTIAL))

# Tab. 1: success rates, % (corridors, dead ends)
_T1 = (
    ((32.5, 100.0), (65.5, 100.0), (31.3, 100.0), (12.8, 100.0), (21.0, 100.0), (5.3, 100.0)),
    ((60.0, 100.0), (90.0, 100.0), (88.3, 98.0), (76.5, 100.0), (76.5, 95.5), (49.3, 100.0)),
    ((65.0, 100.0), (91.3, 100.0), (88.0, 98.0), (71.3, 100.0), (56.3, 99.5), (32.0, 100.0)),
    ((45.0, 100.0), (65.8, 97.5), (27.0, 100.0), (8.5, 100.0), (27.5, 100.0), (4.8, 100.0)),
)
# Tab. 2: trials over the successful corridor runs, mean (s.d.)
_T2 = (
    ((1.00, 0.00), (3.82, 4.79), (8.14, 7.87), (6.37, 8.14), (13.73, 8.55), (10.95, 8.20)),
    ((1.00, 0.00), (2.36, 3.28), (4.59, 5.75), (5.03, 6.99), (8.56, 7.29), (8.27, 8.18)),
    ((1.00, 0.00), (2.45, 3.85), (4.26, 5.08), (5.08, 7.02), (11.28, 7.85), (11.08, 8.65)),
    ((1.00, 0.00), (2.89, 4.21), (9.76, 8.43), (8.00, 7.62), (13.99, 8.99), (13.68, 9.25)),
)
# Tab. 3: FM invocations per run over all 600 runs, mean (s.d.)
_T3 = (
    ((1144, 612), (777, 524), (1359, 539), (1236, 356), (1587, 375), (1304, 185)),
    ((2936, 5217), (1406, 2378), (1338, 1550), (1256, 1130), (3698, 2436), (2864, 1433)),
    ((967, 870), (686, 663), (929, 774), (1047, 731), (1795, 785), (1525, 490)),
    ((1011, 690), (641, 457), (1225, 436), (1037, 248), (1523, 408), (1293, 171)),
)


def _by_condition(table) -> dict[str, tuple[float, float]]:
    return {str(Condition(im, ao, rs)): table[i][j] for i, ao in enumerate(ROWS)
            for j, (im, rs) in enumerate(COLUMNS)}


SUCCESS = _by_condition(_T1)        # condition text -> (corridor %, dead-end %)
TRIALS = _by_condition(_T2)         # condition text -> (mean, s.d.)
FM_INVOCATIONS = _by_condition(_T3)  # condition text -> (mean, s.d.)
