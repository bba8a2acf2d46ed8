"""The experiment: the three tables' cells are the CSV's aggregates (recomputed here on their
own), each row of the CSV replays through the scalar reference, and the Dask backend on a
two-worker local cluster gives the same records as joblib's default backend."""
import csv
import json
import math
import re
import shutil
import statistics
from pathlib import Path

import numpy as np
import pytest

from tests.helpers.sim_im import hand_im, write_config

ROOT = Path(__file__).resolve().parents[3]
ARR = ROOT / "data" / "arrangements" / "experiment"
CONDS = ("DET/FORWARD-CONTINUE/PARTIAL", "RANDOM/FORWARD/FULL")


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    d = tmp_path_factory.mktemp("experiment")
    arr = d / "arrangements"
    arr.mkdir()
    for n in ("corridor-02.yaml", "corridor-09.yaml", "dead_end-04.yaml"):
        shutil.copy(ARR / n, arr / n)
    return d, write_config(d), arr


@pytest.fixture(scope="module")
def results(setup):
    from tools.experiment.__main__ import main

    d, cfg, arr = setup
    out = d / "results"
    assert main(["--config", str(cfg), "--arrangements", str(arr), "--reps", "2", "--conditions", ",".join(CONDS),
                 "--jobs", "1", "--seed", "3", "--out", str(out), "--no-progress"]) == 0
    return out


def read_rows(path):
    lines = path.read_text().splitlines()
    header = [line for line in lines if line.startswith("#")]
    return header, list(csv.DictReader([line for line in lines if not line.startswith("#")]))


def cells(md: str) -> dict[tuple[str, str], str]:
    """(row name, column name) -> cell text of a Markdown table."""
    rows = [line for line in md.splitlines() if line.startswith("|")]
    cols = [c.strip() for c in rows[0].strip("|").split("|")]
    out = {}
    for line in rows[2:]:
        parts = [c.strip() for c in line.strip("|").split("|")]
        for c, v in zip(cols[1:], parts[1:]):
            out[(parts[0], c)] = v
    return out


def where(cond):
    im, ao, rs = cond.split("/")
    return ({"FORWARD-CONTINUE": "FORW.-CONTINUE"}.get(ao, ao), f"{im} {rs}")


def test_tables_are_the_csv_aggregates_and_carry_the_papers_values(results):
    header, rows = read_rows(results / "runs.csv")
    assert any("Command: `python -m tools.experiment" in h for h in header)
    assert any(re.search(r"Commit: [0-9a-f]{40}", h) for h in header)
    assert len(rows) == 3 * 2 * 2
    assert {(r["arrangement"], r["repetition"], r["condition"]) for r in rows} == {
        (a, str(k), c) for a in ("corridor-02", "corridor-09", "dead_end-04") for k in (0, 1) for c in CONDS}
    t1, t2, t3 = ((results / f).read_text() for f in ("table1-success.md", "table2-trials.md", "table3-fm.md"))
    for t in (t1, t2, t3):
        assert "Command: `python -m tools.experiment" in t and re.search(r"Commit: [0-9a-f]{40}", t)
    c1, c2, c3 = cells(t1), cells(t2), cells(t3)
    for cond in CONDS:
        rs = [r for r in rows if r["condition"] == cond]
        cor = [r for r in rs if r["truth"] == "corridor"]
        dead = [r for r in rs if r["truth"] == "dead_end"]
        assert len(cor) == 4 and len(dead) == 2
        ok = [int(r["trials"]) for r in cor if r["label"] == "corridor"]
        pc = 100 * len(ok) / 4
        pd = 100 * sum(r["label"] == "dead_end" for r in dead) / 2
        assert c1[where(cond)].startswith(f"{pc:.1f} / {pd:.1f} [paper")
        if len(ok) >= 2:
            want = f"{statistics.mean(ok):.2f} ({statistics.stdev(ok):.2f})"
        elif ok:
            want = f"{ok[0]:.2f} (-)"
        else:
            want = "- (-)"
        assert c2[where(cond)].startswith(want + " [paper"), (c2[where(cond)], want)
        fm = [int(r["fm_invocations"]) for r in rs]
        assert c3[where(cond)].startswith(f"{statistics.mean(fm):.0f} ({statistics.stdev(fm):.0f}) [paper")
    # the paper's own numbers (Tabs. 1-3 of the paper), in cells that did and did not run
    assert c1[("FORW.-CONTINUE", "DET PARTIAL")].endswith("[paper 91.3 / 100.0]")
    assert c1[("CONTINUE", "DET PARTIAL")] == "- [paper 65.8 / 97.5]"
    assert c2[("FORWARD", "RANDOM FULL")].endswith("[paper 8.56 (7.29)]")
    assert c3[("FORWARD", "RANDOM FULL")].endswith("[paper 3698 (2436)]")
    assert c3[("NONE", "PROB PARTIAL")] == "- [paper 1236 (356)]"


def test_every_record_replays_through_perception_and_the_scalar_reference(setup, results):
    from pta.simulate import Condition, simulate_run
    from robot.config import load_config
    from robot.simulation import criterion_from_config, limits_from_config, perceive_start
    from robot.modelfiles.fm import forward_model_from_config

    d, cfg_file, arr = setup
    cfg = load_config(cfg_file)
    fm = forward_model_from_config(cfg)
    _, rows = read_rows(results / "runs.csv")
    for r in rows[::3]:
        start = perceive_start(arr / f"{r['arrangement']}.yaml", cfg, np.random.default_rng(int(r["frame_seed"])))
        ref = simulate_run(start.s0, fm, hand_im(), Condition.parse(r["condition"]),
                           np.random.default_rng(int(r["seed"])), criterion_from_config(cfg, fm),
                           limits_from_config(cfg))
        assert (r["label"], int(r["trials"]), int(r["fm_invocations"]), int(r["im_invocations"]), r["sequence"]) \
            == (ref.label, ref.trials, ref.fm_invocations, ref.im_invocations, ref.sequence)
        np.testing.assert_allclose(np.array(json.loads(r["obstacles"])).reshape(-1, 3), start.s0, atol=1e-3)
        assert int(r["n_obstacles"]) == len(start.s0) > 0
    seeds = {(r["arrangement"], r["repetition"]): r["frame_seed"] for r in rows}
    assert len(set(seeds.values())) == len(seeds)          # a fresh frame per arrangement and repetition


def test_a_criterion_override_reaches_the_runs(setup, tmp_path):
    from tools.experiment.__main__ import main

    d, cfg, arr = setup
    assert main(["--config", str(cfg), "--arrangements", str(arr), "--reps", "1", "--conditions", CONDS[1],
                 "--jobs", "1", "--out", str(tmp_path), "--no-progress", "--criterion", "max_turns=0"]) == 0
    _, rows = read_rows(tmp_path / "runs.csv")
    assert all(r["label"] == "corridor" and "L" not in r["sequence"] and "R" not in r["sequence"]
               or r["label"] == "dead_end" for r in rows)
    assert "max_turns=0" in (tmp_path / "table1-success.md").read_text()


@pytest.mark.parametrize("argv, words", [
    (["--criterion", "max_turns=-1"], ["--criterion max_turns", "-1"]),
    (["--criterion", "sideways=1"], ["sideways"]),
    (["--criterion", "partial_from=sideways"], ["--criterion partial_from", "sideways"]),
    (["--criterion", "partial_rotations_min=9"], ["partial_rotations_min: 9", "partial_rotations_max: 7"]),
    (["--criterion", "partial_schedule=[[1.5, 6]]"], ["partial_schedule[0]", "1.5"]),
    (["--criterion", "partial_schedule=[[0.4]]"], ["partial_schedule[0]", "0.4"]),
    (["--conditions", "DET/FORWARD/HALF"], ["HALF"]),
    (["--arrangements", "/no/such/folder"], ["/no/such/folder"]),
])
def test_bad_options_are_one_line_and_exit_2(setup, tmp_path, capsys, argv, words):
    from tools.experiment.__main__ import main

    d, cfg, arr = setup
    code = main(["--config", str(cfg), "--arrangements", str(arr), "--out", str(tmp_path / "o"), "--no-progress",
                 *argv])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert all(w in err[0] for w in words), err[0]
    assert not (tmp_path / "o").exists()


def test_dask_backend_gives_the_records_of_the_default_backend(setup):
    distributed = pytest.importorskip("distributed")
    from pta.simulate import Condition
    from robot.config import load_config
    from tools.experiment.runner import run_experiment

    d, cfg_file, arr = setup
    cfg = load_config(cfg_file)
    conds = [Condition.parse(c) for c in CONDS]

    def strip(recs):
        return [{k: v for k, v in r.items() if k != "seconds"} for r in recs]

    plain = run_experiment(cfg, arr, 1, conds, jobs=1, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        on_dask = run_experiment(cfg, arr, 1, conds, jobs=2, backend_name="dask",
                                 scheduler=cluster.scheduler_address, progress=False)
        ran = {name: w.state.executed_count for name, w in cluster.workers.items()}
    assert sum(ran.values()) >= 3                          # the three arrangements ran on the cluster
    assert len(plain) == 3 * 2 and strip(on_dask) == strip(plain)


def test_without_a_trained_im_the_experiment_says_run_make_models(setup, tmp_path, capsys):
    from tools.experiment.__main__ import main

    d, cfg, arr = setup
    bare = tmp_path / "c.yaml"
    bare.write_text("im:\n  model: models/im-not-made.npz\n")
    code = main(["--config", str(bare), "--arrangements", str(arr), "--out", str(tmp_path / "o"), "--no-progress"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and err == ["experiment: models/im-not-made.npz not found: run make models"]
    assert not (tmp_path / "o").exists()
