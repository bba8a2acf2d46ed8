"""`make models`: the entry ``python -m tools.make_models``; the steps are in tools/pipeline.py."""
import sys

from tools.pipeline import main

if __name__ == "__main__":
    sys.exit(main())
