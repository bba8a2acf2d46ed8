"""A simulated lab day for the service (``make soak``, ``python -m tools.soak``): tools/soak/day.py."""
