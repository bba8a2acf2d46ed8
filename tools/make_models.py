"""`make models`: the entry ``python -m tools.make_models``; the tool is tools/fm/make_models.py."""
import sys

from tools.fm.make_models import main

if __name__ == "__main__":
    sys.exit(main())
