"""Benchmarks (`make bench`, `python -m tools.bench`); the harness is tools.bench.core."""
