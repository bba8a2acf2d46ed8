"""make models (tools/fm/make_models.py): the rule that chooses the default visual FM, and the
files it writes, on synthetic data from the camera geometry (tools/fm/synth.py)."""
import math
import re

import pytest

from pta.forward import ForwardModel
from robot.datasets.fm import load_dataset
from robot.modelfiles.fm import load_model
from tools.fm import make_models
from tools.fm.evaluation import RangeResult, fifty_step_error, fifty_step_pairs
from tools.fm.make_models import Candidate, choose, range_ok, relative_error
from tools.fm.camera import Camera
from tools.fm.synth import write_dataset


def _r(d, steps, real, monotone=True):
    return RangeResult(d, steps, real, monotone, None if monotone else 1, ())


APPROACH = (_r(2.0, 20, 20), _r(3.0, 33, 33), _r(4.0, 46, 46))
RECEDES = (_r(2.0, 20, 20), _r(3.0, 36, 33), _r(4.0, None, 46, monotone=False))


# --------------------------------------------------------------------------- the rule
def test_range_ok_needs_monotone_contact_within_the_tolerance():
    assert range_ok(APPROACH) and not range_ok(RECEDES)
    # 15 % of 46 real steps = 6.9: 40 and 52 pass, 39 and 53 do not; 15 % of 20 = 3 steps
    assert range_ok([_r(4.0, 40, 46)]) and range_ok([_r(4.0, 52, 46)])
    assert not range_ok([_r(4.0, 39, 46)]) and not range_ok([_r(4.0, 53, 46)])
    assert range_ok([_r(2.0, 23, 20)]) and not range_ok([_r(2.0, 24, 20)])
    # 15 % of 4 real steps = 0.6, below the floor of 2 steps: 6 passes, 7 does not
    assert range_ok([_r(0.8, 6, 4)]) and not range_ok([_r(0.8, 7, 4)])
    assert not range_ok([_r(4.0, 46, 46, monotone=False)])
    assert not range_ok([])


def test_range_correct_model_is_chosen_when_the_paper_forms_recede_even_with_lower_50_step_errors():
    paper = Candidate("paperfit", False, {"x": 5.0, "y": 1.0, "w": 3.0, "n": 9}, RECEDES)
    paper_c = Candidate("paperfit", True, {"x": 6.0, "y": 1.1, "w": 3.5, "n": 9}, RECEDES)
    geo = Candidate("geometric", False, {"x": 9.0, "y": 2.0, "w": 6.0, "n": 9}, APPROACH)
    geo_c = Candidate("geometric", True, {"x": 8.0, "y": 2.5, "w": 7.0, "n": 9}, RECEDES)
    chosen, why = choose([paper, paper_c, geo, geo_c])
    assert chosen is geo and "only candidate" in why


def test_among_passing_models_the_one_lowest_in_x_y_and_w_wins_else_the_paper_relative_sum():
    a = Candidate("paperfit", True, {"x": 30.0, "y": 4.0, "w": 15.0, "n": 9}, APPROACH)
    b = Candidate("geometric", False, {"x": 20.0, "y": 3.0, "w": 10.0, "n": 9}, APPROACH)
    assert choose([a, b])[0] is b
    # b lower in x only: 30/35.5 + 4/4.75 + 15/17 = 2.5679 vs 20/35.5 + 5/4.75 + 16/17 = 2.5584
    b2 = Candidate("geometric", False, {"x": 20.0, "y": 5.0, "w": 16.0, "n": 9}, APPROACH)
    assert relative_error(a) == pytest.approx(30 / 35.5 + 4 / 4.75 + 15 / 17)
    chosen, why = choose([a, b2])
    assert chosen is b2 and "x/35.5" in why
    b3 = Candidate("geometric", False, {"x": 20.0, "y": 5.0, "w": 17.0, "n": 9}, APPROACH)  # 2.6172
    assert choose([a, b3])[0] is a
    # nobody passes: the 50-step rule alone, with a warning; a NaN error never wins
    c = Candidate("geometric", False, {"x": math.nan, "y": 0.1, "w": 0.1, "n": 0}, RECEDES)
    d = Candidate("paperfit", False, {"x": 40.0, "y": 5.0, "w": 20.0, "n": 9}, RECEDES)
    chosen, why = choose([c, d])
    assert chosen is d and "WARNING" in why


# --------------------------------------------------------------------------- end to end
def _fifty_rows(text):
    """{(label, correction): (x, y, w)} from the printed 50-step table."""
    rows = {}
    table = text[text.index("50-step test"):text.index("range test:")]
    for m in re.finditer(r"^  (.+?)\s+(on|off)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)$", table, re.M):
        rows[(m.group(1).strip(), m.group(2) == "on")] = tuple(float(v) for v in m.group(3, 4, 5))
    return rows


@pytest.fixture(scope="module")
def synth(tmp_path_factory):
    root = tmp_path_factory.mktemp("mm")
    write_dataset(root / "ds", 24, seed=5, mean_len=60)
    return root


def test_make_models_picks_the_geometric_model_on_data_where_the_paper_forms_recede(synth, capsys):
    out = synth / "models"
    assert make_models.main(["--dataset", str(synth / "ds"), "--out-models", str(out), "--correction-n", "0"]) == 0
    text = capsys.readouterr().out
    paper, _ = load_model(out / "fm-paperfit.yaml")
    # the constructed case: an obstacle 4 m straight ahead sits above the horizon row at which the
    # fitted dy = a y^2 + b y changes sign (y = -b / a), so the paper's forms move it away
    y4 = Camera.from_config().segment(4.0, 0.0)[3]
    assert y4 < -paper.dy[1] / paper.dy[0]
    params, meta = load_model(out / "fm.yaml")
    assert params.kind == "geometric" and params == load_model(out / "fm-geometric.yaml")[0]
    choice = meta["provenance"]["choice"]
    assert choice["model"] == "geometric" and choice["correction_step"] is False
    assert "default: geometric, correction off" in text
    assert "35.50" in text and "40.60" in text                       # the paper's figures beside

    # the file reproduces the printed 50-step figures
    printed = _fifty_rows(text)
    pairs = fifty_step_pairs(load_dataset(synth / "ds"))
    assert len(pairs[0]) > 0
    e = fifty_step_error(ForwardModel(params), *pairs)
    assert printed[("geometric, fitted", False)] == tuple(round(e[k], 2) for k in ("x", "y", "w"))
    stored = meta["fit"]["fifty_step_mae_px"]["without_correction"]
    assert stored["n"] == e["n"] and all(stored[k] == pytest.approx(e[k], abs=1e-4) for k in ("x", "y", "w"))
    e_paper = fifty_step_error(ForwardModel(paper), *pairs)
    assert printed[("paper's forms, fitted", False)] == tuple(round(e_paper[k], 2) for k in ("x", "y", "w"))
    assert meta["fit"]["range_test"]["without_correction"]["4 m"]["monotone"] is True
    assert meta["correction_step"] is False
    # the paper forms' own correction setting: both settings fail the range test here, so the
    # lower x/35.5 + y/4.75 + w/17.0 of the printed rows decides
    rel = {c: sum(v / p for v, p in zip(printed[("paper's forms, fitted", c)], (35.5, 4.75, 17.0)))
           for c in (False, True)}
    pmeta = load_model(out / "fm-paperfit.yaml")[1]
    assert [pmeta["fit"]["range_test"][k]["4 m"]["monotone"] for k in ("without_correction", "with_correction")] \
        == [False, False]
    assert pmeta["correction_step"] is min(rel, key=rel.get)
    assert meta["provenance"]["n_examples"] > 0 and meta["provenance"]["dataset"].endswith("ds")


def test_without_dataset_it_collects_into_the_seeded_run_folder(synth, tmp_path, monkeypatch, capsys):
    calls = []

    class Summary:
        interrupted = False

    def fake_collect(cfg, path, sequences, seed, time_scale):
        calls.append((path, sequences, seed))
        write_dataset(path, 12, seed=seed, mean_len=60)
        return Summary()

    monkeypatch.setattr(make_models, "collect", fake_collect)
    rc = make_models.main(["--seed", "7", "--sequences", "12", "--out", str(tmp_path / "fm"),
                           "--out-models", str(tmp_path / "models"), "--correction-n", "0"])
    assert rc == 0 and calls == [(tmp_path / "fm", 12, 7)]
    assert load_model(tmp_path / "models" / "fm.yaml")[1]["provenance"]["seed"] == 7
    Summary.interrupted = True
    assert make_models.main(["--out", str(tmp_path / "fm2"), "--out-models", str(tmp_path / "m2"),
                            "--correction-n", "0"]) == 1
    assert not (tmp_path / "m2").exists()
    capsys.readouterr()
    assert make_models.main(["--dataset", str(tmp_path / "none")]) == 2
    assert make_models.main(["--dataset", str(synth / "ds"), "--sequences", "3"]) == 2


# --------------------------------------------------------------------------- calibrations of our camera
def _run(ds, out, *extra):
    return make_models.main(["--dataset", str(ds), "--out-models", str(out), *extra])


def test_make_models_writes_the_correction_file_deterministically_and_the_tactile_block(synth, tmp_path, capsys):
    from robot.modelfiles.correction import load_correction

    out = tmp_path / "m"
    assert _run(synth / "ds", out, "--correction-n", "200", "--seed", "3") == 0
    first = (out / "correction.yaml").read_bytes()
    assert _run(synth / "ds", out, "--correction-n", "200", "--seed", "3") == 0
    assert (out / "correction.yaml").read_bytes() == first                  # same seed, same file
    model, meta = load_correction(out / "correction.yaml")
    prov = meta["provenance"]
    assert prov["seed"] == 3 and prov["n"] == 200 and "--correction-n 200" in prov["command"]
    assert all(0.0 < meta["fit"][k]["r2"] <= 1.0 and meta["fit"][k]["n"] > 0 for k in ("far", "near", "y_from_w"))
    assert meta["fit"]["far"]["n"] + meta["fit"]["near"]["n"] == 200
    assert _run(synth / "ds", out, "--correction-n", "200", "--seed", "4") == 0
    assert load_correction(out / "correction.yaml")[0] != model              # another seed, other obstacles
    # the tactile block: 2K asin(R / (r_clear + R)) + the geometric fit's w_offset, in every fitted file
    geo, _ = load_model(out / "fm-geometric.yaml")
    want = 2 * 1571 / (2 * math.pi) * math.asin(0.2 / 0.55) + geo.w_offset
    for name in ("fm.yaml", "fm-geometric.yaml", "fm-paperfit.yaml"):
        t = load_model(out / name)[1]["tactile"]
        assert t["w"] == pytest.approx(want, abs=1e-3) and t["clearance_m"] == 0.35, name
        assert (out / name).read_text().rstrip().splitlines()[-1].startswith("  ")   # appended last
    assert f"tactile threshold: {want:.2f} px" in capsys.readouterr().out


def test_the_fm_does_not_depend_on_the_derived_threshold(synth, tmp_path):
    """The FM's range test ends at --range-contact-w (the paper's 215 px), not at the threshold
    derived from the FM: another clearance changes only the tactile block."""
    import yaml

    cfg = tmp_path / "config.yaml"
    cfg.write_text(yaml.safe_dump({"forward": {"tactile_clearance_m": 0.6}}))
    assert _run(synth / "ds", tmp_path / "a", "--correction-n", "0") == 0
    assert _run(synth / "ds", tmp_path / "b", "--correction-n", "0", "--config", str(cfg)) == 0
    a, b = (yaml.safe_load((tmp_path / d / "fm.yaml").read_text()) for d in "ab")
    ta, tb = a.pop("tactile"), b.pop("tactile")
    a["provenance"].pop("date"), b["provenance"].pop("date")
    assert a == b and tb["w"] < ta["w"]
