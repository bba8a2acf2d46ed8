"""``python -m tools.refit``: the models again from the supervisor's recordings (the fitting of
``python -m robot refit``, robot/commands/refit.py; pipeline.py), and tools.refit.synth, recordings of a
simulated walk in the supervisor's format."""
