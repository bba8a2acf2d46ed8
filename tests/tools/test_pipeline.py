"""make models' steps (tools/pipeline.py): which parts run, and its options' errors in one line."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("argv, code, needle", [
    (["--skip-fm", "--skip-im"], 0, None),
    (["--skip-fm", "--skip-im", "--dataset", "runs/fm"], 2, "FM options given with --skip-fm"),
    (["--skip-fm", "--heldout-seed", "0"], 2, "--heldout-seed: 0 makes the committed set-ups"),
])
def test_make_models_options(argv, code, needle):
    r = subprocess.run([sys.executable, "-m", "tools.make_models", *argv], cwd=ROOT, capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=60)
    assert r.returncode == code, r.stderr
    if needle:
        assert len(r.stderr.strip().splitlines()) == 1 and needle in r.stderr
