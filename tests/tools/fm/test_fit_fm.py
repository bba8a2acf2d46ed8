"""The fit-fm and fm-eval command lines (tools/fm/fit_fm.py, tools/fm/fm_eval.py) on a small
synthetic dataset: model files written, figures printed, bad input exit 2."""
from robot.modelfiles.fm import load_model


def test_fit_and_eval_commands_on_a_small_synthetic_dataset(tmp_path, capsys):
    from tools.fm import fit_fm, fm_eval
    from tools.fm.synth import write_dataset

    write_dataset(tmp_path / "ds", 8, seed=1, mean_len=55)
    out, geo = tmp_path / "fm.yaml", tmp_path / "fm-geo.yaml"
    assert fit_fm.main(["--dataset", str(tmp_path / "ds"), "--out", str(out), "--out-geometric", str(geo),
                        "--plots", str(tmp_path / "png")]) == 0
    assert load_model(out)[0].kind == "paper" and load_model(geo)[0].kind == "geometric"
    assert load_model(geo)[1]["provenance"]["dataset"] == str(tmp_path / "ds")
    assert (tmp_path / "png" / "fig5-surfaces.png").stat().st_size > 0
    capsys.readouterr()
    assert fm_eval.main(["--dataset", str(tmp_path / "ds"), "--model", str(out), "--model", str(geo)]) == 0
    text = capsys.readouterr().out
    assert "50-step test" in text and "range test" in text and "35.50" in text   # the paper's figures beside
    assert fit_fm.main(["--dataset", str(tmp_path / "nothing")]) == 2
    assert fm_eval.main(["--model", str(tmp_path / "none.yaml")]) == 2
