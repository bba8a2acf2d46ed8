"""A collection command killed half-way, for the resume tests of collect-fm and collect-im."""
from __future__ import annotations

import signal
import subprocess
import time
from pathlib import Path


def kill_when_written(cmd: list[str], path: Path, cwd: Path, env: dict, timeout_s: float = 120) -> None:
    """Start ``cmd`` and SIGKILL it (no clean-up of any kind) as soon as ``path`` exists; fail when
    the command ends first or ``path`` does not appear within ``timeout_s``."""
    proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + timeout_s
        while not path.exists():
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() < deadline, f"no {path.name} after {timeout_s} s"
            time.sleep(0.005)
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(10)


def sequence_files(out: Path) -> dict[str, tuple[bytes, int]]:
    """name -> (content, mtime in ns) of every complete sequence file in the dataset folder ``out``."""
    return {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in out.glob("seq-*.npz")}


def assert_untouched(out: Path, before: dict[str, tuple[bytes, int]]) -> None:
    """Every file of ``before`` (:func:`sequence_files`) is still in ``out``, byte for byte, not rewritten."""
    for name, (data, mtime) in before.items():
        p = out / name
        assert p.read_bytes() == data and p.stat().st_mtime_ns == mtime, name
