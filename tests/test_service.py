"""The systemd unit (systemd/pta-robot.service) and `make install-service`.

``systemd-analyze`` must be installed (Debian: ``apt-get install -y systemd``); without it these
tests SKIP with that instruction -- systemd is part of the test environment here.
"""
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
UNIT = ROOT / "systemd/pta-robot.service"
ANALYZE = shutil.which("systemd-analyze")
needs_systemd = pytest.mark.skipif(ANALYZE is None, reason="LOUD: systemd-analyze not installed: "
                                   "apt-get install -y systemd, else the unit is NOT verified")


def _directives(text):
    out = {}
    for line in text.splitlines():
        if "=" in line and not line.lstrip().startswith("#"):
            k, _, v = line.partition("=")
            out.setdefault(k.strip(), []).append(v.strip())
    return out


def _installed(tmp_path):
    """The unit as make install-service writes it for this checkout (PREFIX = the project root)."""
    unit_dir = tmp_path / "units"
    unit_dir.mkdir()
    p = subprocess.run(["make", "-s", "install-service", f"PREFIX={ROOT}", f"UNIT_DIR={unit_dir}"], cwd=ROOT,
                       capture_output=True, text=True, timeout=60)
    return p, unit_dir / "pta-robot.service"


def test_the_unit_says_what_the_issue_asks():
    d = _directives(UNIT.read_text())
    one = {k: v[-1] for k, v in d.items()}
    assert one["Type"] == "notify" and one["Restart"] == "on-failure" and int(one["WatchdogSec"]) > 0
    assert int(one["StartLimitBurst"]) >= 1 and int(one["StartLimitIntervalSec"]) > 0
    assert one.get("DynamicUser") == "yes" or one.get("User") not in (None, "root")
    assert set(one["SupplementaryGroups"].split()) >= {"dialout", "video"}
    for k, v in {"NoNewPrivileges": "yes", "ProtectSystem": "strict", "PrivateTmp": "yes", "ProtectHome": "yes",
                 "DevicePolicy": "closed", "StateDirectory": "pta-robot", "CacheDirectory": "pta-robot"}.items():
        assert one[k] == v, k
    allowed = " ".join(d["DeviceAllow"])
    assert "ttyUSB" in allowed and "video4linux" in allowed
    env = " ".join(d["Environment"])
    assert "NUMBA_CACHE_DIR=/var/cache/pta-robot/" in env and "PYTHONPYCACHEPREFIX=/var/cache/pta-robot/" in env
    # ExecStart: the supervisor, forever, writing under the StateDirectory only
    assert re.search(r"-m robot run .*--cycles 0 .*--out /var/lib/pta-robot", one["ExecStart"])


def test_install_service_needs_the_venv_it_names(tmp_path):
    p = subprocess.run(["make", "-s", "install-service", f"PREFIX={tmp_path}/nowhere", f"UNIT_DIR={tmp_path}"],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert p.returncode != 0
    assert f"no venv at {tmp_path}/nowhere/.venv" in p.stdout + p.stderr
    assert not (tmp_path / "pta-robot.service").exists()


@needs_systemd
def test_systemd_analyze_verifies_the_installed_unit_and_scores_it(tmp_path):
    if not (ROOT / ".venv/bin/python").exists():
        pytest.skip("no .venv in the checkout: make venv")
    p, unit = _installed(tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    text = unit.read_text()
    assert "/opt/pta-robot" not in text and f"{ROOT}/.venv/bin/python -m robot run" in text
    v = subprocess.run([ANALYZE, "verify", str(unit)], capture_output=True, text=True, timeout=60)
    assert v.returncode == 0 and "pta-robot.service" not in v.stderr, v.stderr
    s = subprocess.run([ANALYZE, "security", "--offline=yes", str(unit)], capture_output=True, text=True,
                       timeout=60)
    m = re.search(r"Overall exposure level for pta-robot.service: ([0-9.]+)", s.stdout)
    assert m, s.stdout[-500:] + s.stderr
    print(f"systemd-analyze security: {m.group(1)}", file=sys.stderr)
    assert float(m.group(1)) <= 2.5                      # 'OK' on systemd's scale (root with no hardening: 9.6)


@needs_systemd
def test_verify_catches_a_broken_unit(tmp_path):
    bad = tmp_path / "pta-robot.service"
    bad.write_text(UNIT.read_text().replace("Type=notify", "Type=notifyy"))
    v = subprocess.run([ANALYZE, "verify", str(bad)], capture_output=True, text=True, timeout=60)
    assert "notifyy" in v.stderr
