"""Benchmarks (`make bench`, `python -m tools.bench`); the harness is tools.bench.core."""
from tools.bench.core import Bench

__all__ = ["Bench"]
