"""The short soak (tools/soak): a dozen arrangements and one fault of each kind, the service a child
process over the simulated Pioneer's pty as systemd runs it; the report's figures are checked
against what the soak left behind (the arrangement files, the recording folder), not only read."""
import base64
import csv
import json
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml
from mcap.reader import NonSeekingReader

from tools.soak.day import BLIND_OR_DEAF, KINDS

ROOT = Path(__file__).resolve().parents[3]
CAP_MB = 4.0


@pytest.fixture(scope="module")
def soak(tmp_path_factory):
    out = tmp_path_factory.mktemp("soak")
    p = subprocess.run([sys.executable, "-m", "tools.soak", "--out", str(out), "--arrangements", "12",
                        "--faults-each", "1", "--sets", "1", "--arrangement-seed", "7901", "--time-scale", "10",
                        "--fault-gap-s", "5", "--record-max-mb", str(CAP_MB), "--hours", "2",
                        "--quiet-from-h", "99", "--quiet-to-h", "99", "--sample-s", "5"],
                       cwd=ROOT, capture_output=True, text=True, timeout=280)
    return p, out, json.loads((out / "report.json").read_text())


@pytest.mark.xdist_group("soak")
@pytest.mark.timeout(300)
def test_the_short_soak_meets_its_goals(soak):
    p, out, rep = soak
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert "goals: all met" in p.stdout and "| faults injected / recovered | 13 / 13 |" in p.stdout
    assert not rep["unasked_exits"] and rep["watchdog_restarts"] == 0 and rep["collisions"] == 0
    # one fault of each kind, each recovered; the motors stopped within 2 s of every blinding one
    assert {k: (f["injected"], f["recovered"]) for k, f in rep["faults"].items()} == {k: (1, 1) for k in KINDS}
    rows = list(csv.DictReader(open(out / "faults.csv")))
    assert sorted(r["kind"] for r in rows) == sorted(KINDS)
    stops = [float(r["stop_cmd_s"]) for r in rows if r["kind"] in BLIND_OR_DEAF]
    assert len(stops) == len(BLIND_OR_DEAF) and max(stops) <= 2.0
    assert "aimed at" in next(r["detail"] for r in rows if r["kind"] == "sigterm")


@pytest.mark.xdist_group("soak")
def test_the_short_soak_decisions_are_counted_against_the_arrangement_files(soak):
    _, out, rep = soak
    rows = list(csv.DictReader(open(out / "arrangements.csv")))
    assert len(rows) == rep["arrangements"]["handled"] >= 12
    correct = 0
    for r in rows:                                # the label from the arrangement file itself
        seed, name = r["arrangement"].split("/")
        truth = yaml.safe_load((out / "arrangements" / seed / "experiment" / f"{name}.yaml").read_text())["label"]
        assert r["truth"] == truth
        correct += r["decision"] == truth
    assert correct == rep["arrangements"]["correct"] and correct >= 8          # the IM's ~90 %, loosely
    assert rep["arrangements"]["reference_pct"] is not None


@pytest.mark.xdist_group("soak")
def test_the_short_soak_recordings_stay_under_their_cap_and_read_back_whole(soak):
    _, out, rep = soak
    folder = out / "data/record"
    size = sum(f.stat().st_size for f in folder.iterdir())
    assert size <= CAP_MB * 1024 * 1024 and rep["recordings"]["folder_mb_max"] <= CAP_MB
    files = sorted(folder.glob("rec-*.mcap"))
    assert rep["recordings"]["files_written"] == int(files[-1].name[4:10]) > len(files)   # rotated
    assert rep["recordings"]["bad_as_good"] == 0 and rep["recordings"]["corrupt_inside"] == 0
    assert rep["recordings"]["mid_write"] == 1 and rep["recordings"]["detected_incomplete"] >= 1
    assert not list(folder.glob(".rec-*"))
    images = []                                           # the newest frame, by the mcap package and cv2 alone
    with open(files[-1], "rb") as fh:                     # streamed: a file a kill or a full disk cut short too
        try:
            for _, ch, m in NonSeekingReader(fh).iter_messages(log_time_order=False):
                images += [m] if ch.topic == "/camera/image" else []
        except Exception:                      # noqa: BLE001 - the cut: the complete chunks were read
            pass
    img = cv2.imdecode(np.frombuffer(base64.b64decode(json.loads(images[-1].data)["data"]), np.uint8),
                       cv2.IMREAD_COLOR)
    assert img.shape == (576, 720, 3)
    res = list(csv.DictReader(open(out / "resources.csv")))
    assert len(res) >= 10 and {"rss_mb", "open_files", "threads"} <= set(res[0])
    assert cv2.imread(str(out / "resources.png")) is not None
