"""The experiment of paper Sect. 4: 24 conditions x (arrangements x repetitions) simulation runs.

``python -m tools.experiment`` (``make experiment``) runs the grid (:mod:`tools.experiment.grid`)
and writes the paper's three tables beside ours and the per-run records
(:mod:`tools.experiment.tables`); ``python -m tools.experiment.fig7`` draws one run from a
bird's eye view (paper Fig. 7; :mod:`tools.experiment.birdseye`).
"""
