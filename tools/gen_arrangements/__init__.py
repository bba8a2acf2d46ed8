"""The generator of the committed arrangements under data/arrangements/ (generator.py) and its
command line, ``python -m tools.gen_arrangements`` (__main__.py)."""
from tools.gen_arrangements.generator import generate_all, write_files

__all__ = ["generate_all", "write_files"]
