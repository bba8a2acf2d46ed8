"""The supervisor runs from a read-only code tree (as under ProtectSystem=strict) and writes nothing into it.

The project (code, config, models, arrangements; not the venv) is copied into a tmp dir and
made read-only (chmod -R a-w); `python -m robot run --cycles 1 --out <writable dir>` is run from
it with NUMBA_CACHE_DIR and PYTHONPYCACHEPREFIX pointing to a writable cache dir, as the unit
sets them.  As root, chmod does not stop writes, so the process is also run as ``nobody`` when
setpriv exists, and in every case the tree's listing (paths, sizes, mtimes) must be unchanged.
"""
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PARTS = ["robot", "pta", "tools", "models", "data/supervisor", "config.yaml", "pyproject.toml"]


def _listing(tree: Path) -> dict:
    return {str(p.relative_to(tree)): (p.stat().st_size, p.stat().st_mtime_ns) for p in sorted(tree.rglob("*"))}


def _copy(dst: Path) -> None:
    for part in PARTS:
        src = ROOT / part
        if src.is_dir():
            shutil.copytree(src, dst / part, ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
        else:
            shutil.copy2(src, dst / part)


@pytest.fixture
def open_tmp():
    """A tmp dir that another user can enter (pytest's tmp_path is under a 0700 dir)."""
    d = Path(tempfile.mkdtemp(prefix="pta-readonly-"))
    d.chmod(0o755)
    yield d
    subprocess.run(["chmod", "-R", "u+w", str(d)], check=False)
    shutil.rmtree(d, ignore_errors=True)


# numba compiles into the empty NUMBA_CACHE_DIR (tens of seconds, more while make test's other worker
# runs): above the suite's 120 s, so that the run's own 180 s timeout, which says more, comes first
@pytest.mark.timeout(300)
def test_run_writes_nothing_into_a_read_only_project_tree(open_tmp):
    tmp_path = open_tmp
    tree = tmp_path / "project"
    tree.mkdir()
    _copy(tree)
    out, cache = tmp_path / "state", tmp_path / "cache"
    out.mkdir()
    cache.mkdir()
    subprocess.run(["chmod", "-R", "a-w", str(tree)], check=True)
    before = _listing(tree)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache / "numba"), "PYTHONPYCACHEPREFIX": str(cache / "pycache"),
           "PYTHONPATH": str(tree)}
    code = ("import sys, robot; print('robot from', robot.__file__, file=sys.stderr); "
            "from robot.__main__ import main; sys.exit(main(sys.argv[1:]))")
    cmd = [sys.executable, "-c", code, "run", "--cycles", "1", "--im", "models/im-hand.npz",
           "--world", "data/supervisor/corridor-straight.yaml", "--record", "--out", str(out)]
    nobody = ["setpriv", "--reuid=nobody", "--regid=nogroup", "--clear-groups"]
    as_nobody = os.geteuid() == 0 and shutil.which("setpriv") is not None
    if as_nobody:
        # nobody must reach the venv's packages: a checkout under a 0700 dir (mktemp -d) hides them;
        # then the run stays root and the unchanged listing below is what proves nothing was written
        probe = subprocess.run([*nobody, sys.executable, "-c", "import numpy, cv2, yaml, serial"],
                               capture_output=True, text=True, timeout=60)
        as_nobody = probe.returncode == 0
        if not as_nobody:
            print(f"read-only tree: the venv of {sys.executable} is not readable by nobody; "
                  "running as root, judged by the unchanged listing")
    if as_nobody:
        for d in (out, cache, tmp_path):
            d.chmod(0o777)
        cmd = [*nobody, *cmd]
        env["HOME"] = str(out)
    try:
        p = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True, timeout=180)
    finally:
        subprocess.run(["chmod", "-R", "u+w", str(tree)], check=True)
    assert p.returncode == 0, p.stderr[-3000:]
    assert f"robot from {tree}/robot/__init__.py" in p.stderr      # the read-only copy ran, not the checkout
    assert "affordances: {'corridor': 1}" in p.stdout
    assert _listing(tree) == before                          # nothing written, nothing touched
    assert (out / "record/rec-000001.mcap").is_file()        # what it writes goes to --out
    assert any((cache / "numba").rglob("*.nbi"))             # numba's cache went to NUMBA_CACHE_DIR
