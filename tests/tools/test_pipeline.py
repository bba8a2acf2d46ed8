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


@pytest.mark.parametrize("argv, plots", [
    ([], ["--plots", "docs"]),                          # make models draws Fig. 5 and Fig. 6 into docs/
    (["--plots", "out/figs"], ["--plots", "out/figs"]),
    (["--no-plots"], []),
])
def test_each_step_gets_the_figures_folder(monkeypatch, argv, plots):
    from tools import pipeline

    calls = []
    monkeypatch.setattr(pipeline.subprocess, "run",
                        lambda cmd, **kw: calls.append(cmd) or subprocess.CompletedProcess(cmd, 0))
    assert pipeline.main(argv + ["--no-heldout"]) == 0
    fm, im = calls
    assert fm[1:3] == ["-m", "tools.fm.make_models"] and im[1:3] == ["-m", "tools.im.make_im"]
    for cmd in (fm, im):
        got = cmd[cmd.index("--plots"):cmd.index("--plots") + 2] if "--plots" in cmd else []
        assert got == plots, cmd


def test_out_models_elsewhere_than_the_config_s_models_is_refused_before_anything_runs(monkeypatch, tmp_path):
    """The IM step collects with the config's FM and writes the config's im.model: with --out-models naming
    another folder it would train against the old FM and overwrite the shipped IM, so it is refused, one line,
    exit 2, before any step runs; a config naming the folder for all three models, or --skip-im, passes."""
    from tools import pipeline

    calls = []
    monkeypatch.setattr(pipeline.subprocess, "run",
                        lambda cmd, **kw: calls.append(cmd) or subprocess.CompletedProcess(cmd, 0))
    out = tmp_path / "new-models"
    assert pipeline.main(["--out-models", str(out), "--no-heldout"]) == 2
    assert pipeline.main([f"--out-models={out}", "--no-heldout"]) == 2
    assert calls == []
    assert pipeline.main(["--out-models", str(out), "--skip-im"]) == 0 and len(calls) == 1
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(f"forward: {{model: {out}/fm.yaml}}\ncorrection: {{model: {out}/correction.yaml}}\n"
                   f"im: {{model: {out}/im.npz}}\n")
    assert pipeline.main(["--config", str(cfg), "--out-models", str(out), "--no-heldout"]) == 0 and len(calls) == 3
    fm = calls[1]
    assert fm[fm.index("--out-models") + 1] == str(out)          # the FM step writes where the check looked
    cfg.write_text(f"forward: {{model: {out}/fm.yaml}}\ncorrection: {{model: {out}/correction.yaml}}\n")
    assert pipeline.main(["--config", str(cfg), "--out-models", str(out), "--no-heldout"]) == 2 and len(calls) == 3


def test_out_models_elsewhere_says_so_in_one_line():
    r = subprocess.run([sys.executable, "-m", "tools.make_models", "--out-models", "runs/elsewhere"], cwd=ROOT,
                       capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=60)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "--out-models runs/elsewhere" in lines[0] and "im.model models/im.npz" in lines[0]
